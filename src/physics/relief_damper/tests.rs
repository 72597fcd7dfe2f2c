//! Tests of the higher-order damper against the thesis, the chapter-3 limits, finite
//! differences and a second integrator.
#![allow(non_snake_case)]

use super::*;
use crate::params::ParamEnum;
use crate::physics::damper::{self, DamperOutputs};
use crate::physics::error::PResult;
use crate::physics::stiff::{Driven, StiffSystem, finite_difference_jacobian};
use std::f64::consts::PI;

fn model(params: ReliefDamperParams) -> ReliefDamperModel {
    ReliefDamperModel::new(params).unwrap()
}

/// The model driven by inputs `z + z_der (t - t_0)`, `zdot + zdot_der (t - t_0)`.
fn driven(
    m: ReliefDamperModel,
    t_0: f64,
    [z, z_der, zdot, zdot_der]: [f64; 4],
) -> Driven<ReliefDamperModel> {
    let (u, du) = (
        DamperInputs { z, zdot },
        DamperInputs {
            z: z_der,
            zdot: zdot_der,
        },
    );
    Driven::new(m, t_0, u, du)
}

/// One communication step of `d` from `t` by `h` with `z + z_der (t' - t)`,
/// `zdot + zdot_der (t' - t)`.
fn advance(
    d: &mut HigherOrderDamper,
    t: f64,
    h: f64,
    [z, z_der, zdot, zdot_der]: [f64; 4],
) -> PResult<()> {
    d.advance(
        t,
        h,
        DamperInputs { z, zdot },
        DamperInputs {
            z: z_der,
            zdot: zdot_der,
        },
    )
}

#[test]
fn static_equilibrium_is_a_rest_point_with_zero_force() {
    let m = model(ReliefDamperParams::default());
    let y = m.equilibrium_state();
    let dy = m.rhs_at(&y, 0.0, 0.0);
    assert!(dy.iter().all(|v| *v == 0.0), "{dy:?}");
    let o = m.outputs(&y);
    assert_eq!((o.f, o.f_d, o.f_a, o.a_e), (0.0, 0.0, 0.0, 0.0));
    // Table 4.1 equilibrium: m g = k X_st + (p_0 - p_at) A_r (3.5).
    let (d, eq) = (&m.params().damper, m.equilibrium());
    assert!((d.m * d.g - d.k * eq.X_st - (eq.p_0 - d.p_at) * d.A_r).abs() < 1e-6);
    // Preset pressure (3.37) for Table 4.1: 3.72e5 Pa; overlap (4.15) 37 mm.
    let v = &m.params().compression;
    assert!((v.p_12_0 - 3.716e5).abs() < 1e3, "{}", v.p_12_0);
    assert!((v.Y_0() - 0.03716).abs() < 1e-4);
}

fn check_jacobian(m: &ReliefDamperModel, y: &[f64], label: &str, rel_step: f64) {
    let m = driven(m.clone(), 0.0, [0.02, 0.0, -0.4, 0.0]);
    let mut jac = vec![0.0; N_STATES * N_STATES];
    m.jacobian(0.0, y, &mut jac);
    let scale = [1e3, 1e3, 1e-9, 1e-6, 1e-4, 1e-6, 1e-4];
    let fd = finite_difference_jacobian(&m, 0.0, y, &scale, rel_step);
    for i in 0..N_STATES {
        let row_max = (0..N_STATES)
            .map(|j| fd[i + N_STATES * j].abs() * scale[j].max(y[j].abs()))
            .fold(0.0, f64::max);
        for j in 0..N_STATES {
            let (a, b) = (jac[i + N_STATES * j], fd[i + N_STATES * j]);
            let tol = 1e-5 * row_max / scale[j].max(y[j].abs()) + 1e-6 * b.abs();
            assert!(
                (a - b).abs() <= tol,
                "{label}: J[{i}][{j}] analytic {a:e} vs fd {b:e}"
            );
        }
    }
}

#[test]
fn analytic_jacobian_matches_finite_differences() {
    let m = model(ReliefDamperParams::default());
    let (p0, Y0) = (m.equilibrium().p_0, m.params().compression.Y_0());
    let y_stop = m.params().compression.y_max;
    // Compression valve open in regime A, extension spool pressed on its seat.
    check_jacobian(
        &m,
        &[p0 + 4.2e5, p0 - 1e4, 2e-6, Y0 + 0.001, 0.3, -1.7e-4, -0.01],
        "open A, seat",
        1e-7,
    );
    // Compression valve in regime B, extension spool off its seat (lagging).
    check_jacobian(
        &m,
        &[p0 + 3e5, p0 + 2e4, -3e-6, Y0 + 0.01, -0.5, 0.002, 0.1],
        "open B",
        1e-7,
    );
    // Regime C and the travel stop.
    check_jacobian(
        &m,
        &[p0 + 6e5, p0, 1e-6, Y0 + 0.021, 0.2, -1e-4, 0.0],
        "open C",
        1e-7,
    );
    check_jacobian(
        &m,
        &[p0 + 7e5, p0, 1e-6, y_stop + 3e-5, 0.05, -1e-4, 0.0],
        "stop",
        1e-7,
    );
    // Small pressure differences (laminar part of the orifice law).
    check_jacobian(
        &m,
        &[p0 + 3.0, p0 - 2.0, 0.0, 1e-6, 1e-3, 2e-7, 0.0],
        "laminar",
        1e-10,
    );
    let mut p = ReliefDamperParams::default();
    p.relief_valves_enabled = false;
    check_jacobian(
        &model(p.clone()),
        &[p0 + 2e6, p0 - 1e5, 1e-5, 0.0, 0.0, 0.0, 0.0],
        "variant 6",
        1e-7,
    );
    // The mass balance, with different bulk moduli in the two chambers.
    p.compliance.conserve_mass = true;
    p.compliance.beta_e2 = 2e8;
    check_jacobian(
        &model(p.clone()),
        &[p0 + 2e6, p0 - 1e5, 1e-5, 0.0, 0.0, 0.0, 0.0],
        "variant 6, mass balance",
        1e-7,
    );
    p.relief_valves_enabled = true;
    check_jacobian(
        &model(p),
        &[p0 + 3e5, p0 + 2e4, -3e-6, Y0 + 0.01, -0.5, 0.002, 0.1],
        "open B, mass balance",
        1e-7,
    );
}

/// The thesis's volume balances (4.21), (4.26) create liquid every dissipative cycle:
/// under a sustained 5 omega_n input of 0.03 m (Table 4.1, variant 6) the mean gas force
/// drifts from 37 to 442 N over 40 cycles and the liquid mass falls by 36 % (it made the
/// ch. 4 sweeps above 1.5 omega_n unsettled). With `conserve_mass` the liquid mass `rho_1 V_1 + rho_2 V_2 - rho(p_0) V_cy`
/// stays constant and the mean gas force with it.
#[test]
fn mass_balance_stops_the_drift_of_the_compliant_damper() {
    let mean_f_a = |conserve_mass: bool| -> (f64, f64, f64) {
        let mut p = ReliefDamperParams::default();
        p.relief_valves_enabled = false;
        p.compliance.conserve_mass = conserve_mass;
        let m = model(p.clone());
        let (p_0, beta_1, beta_2) = (m.equilibrium().p_0, 6.9e8, 6.9e8);
        let mass = |d: &HigherOrderDamper, z: f64| {
            let y = d.y();
            let (V_1, V_2, _) = d.model().volumes(y, z);
            (y[P_1] / beta_1).exp() * V_1 + (y[P_2] / beta_2).exp() * V_2
                - (p_0 / beta_2).exp() * y[V_CY]
        };
        let mut d = HigherOrderDamper::new(p, 0.0, 1e-6).unwrap();
        let (Z, w, n) = (0.03, 5.0 * (18730.0f64 / 365.0).sqrt(), 100);
        let dt = 2.0 * PI / w / n as f64;
        let mut cycle_means = Vec::new();
        let m_start = mass(&d, 0.0);
        for c in 0..40 {
            let mut s = 0.0;
            for k in 0..n {
                let t = (c * n + k) as f64 * dt;
                let (sn, cs) = (w * t).sin_cos();
                advance(
                    &mut d,
                    t,
                    dt,
                    [Z * sn, Z * w * cs, Z * w * cs, -Z * w * w * sn],
                )
                .unwrap();
                s += d.outputs().f_a;
            }
            cycle_means.push(s / n as f64);
        }
        let m_end = mass(&d, 0.0);
        (cycle_means[1], cycle_means[39], (m_end - m_start) / m_start)
    };
    let (thesis_2, thesis_40, dm_thesis) = mean_f_a(false);
    let (mass_2, mass_40, dm) = mean_f_a(true);
    eprintln!(
        "mean f_a, cycle 2 -> 40: {thesis_2:.2} -> {thesis_40:.2} N (volume balance), {mass_2:.2} -> {mass_40:.2} N (mass balance); relative mass change {dm_thesis:.3e} / {dm:.3e}"
    );
    assert!(
        (thesis_40 - thesis_2).abs() > 50.0,
        "volume balance: mean f_a {thesis_2} -> {thesis_40} N (expected a drift)"
    );
    assert!(
        (mass_40 - mass_2).abs() < 0.02 * (thesis_40 - thesis_2).abs(),
        "mass balance: mean f_a {mass_2} -> {mass_40} N against {thesis_2} -> {thesis_40} N"
    );
    // The integrator conserves linear invariants only: the mass, nonlinear in p, moves
    // at the level of its tolerance, 1e-4 of what the volume balance loses.
    assert!(
        dm.abs() < 1e-4 * dm_thesis.abs(),
        "relative mass change {dm:e} against {dm_thesis:e}"
    );
}

/// Run `z = Z sin(w t)` with communication step `dt` for `cycles`; return the force
/// history of the last cycle as (z, zdot, outputs) samples.
fn run_harmonic(
    params: ReliefDamperParams,
    Z: f64,
    w: f64,
    cycles: usize,
    steps_per_cycle: usize,
    rtol: f64,
) -> Vec<(f64, f64, DamperOutputs)> {
    let mut dmp = HigherOrderDamper::new(params, 0.0, rtol).unwrap();
    let dt = 2.0 * PI / w / steps_per_cycle as f64;
    let mut last = Vec::new();
    for k in 0..cycles * steps_per_cycle {
        let t = k as f64 * dt;
        let (s, c) = (w * t).sin_cos();
        advance(
            &mut dmp,
            t,
            dt,
            [Z * s, Z * w * c, Z * w * c, -Z * w * w * s],
        )
        .unwrap();
        if k >= (cycles - 1) * steps_per_cycle {
            let t1 = t + dt;
            last.push((Z * (w * t1).sin(), Z * w * (w * t1).cos(), dmp.outputs()));
        }
    }
    last
}

fn omega_n() -> f64 {
    let d = table_4_1_damper();
    (d.k / d.m).sqrt()
}

/// Energy dissipated in one cycle, E = closed integral of f dz (trapezoidal in time).
fn energy_per_cycle(
    samples: &[(f64, f64, DamperOutputs)],
    force: impl Fn(&DamperOutputs) -> f64,
) -> f64 {
    let n = samples.len();
    (0..n)
        .map(|i| {
            let (a, b) = (&samples[i], &samples[(i + 1) % n]);
            0.5 * (force(&a.2) + force(&b.2)) * (b.0 - a.0)
        })
        .sum()
}

#[test]
fn stiff_fluid_and_fast_valves_approach_the_pressure_limited_damper() {
    // omega/omega_n = 2 (Figs. 4.3-4.4), Z = X_1. As beta_e grows and the spool mass
    // shrinks, the peak p_12 approaches the quasi-static valve characteristic at the peak
    // velocity. (The ideal limiter (3.31) holds p_12 at (p_12)_0 = 3.72e5 Pa exactly; a real
    // valve needs the extra k_r s / a_r to open the port by s: the "droop" that makes the
    // higher-order force "considerably larger" than the ideal one, section 4.3.)
    let w = 2.0 * omega_n();
    let resolved = ReliefDamperParams::default();
    let (d, v) = (&resolved.damper, &resolved.compression);
    let p_qs = quasi_static_p_12(d, v, d.X_1 * w);
    assert!(
        p_qs > v.p_12_0 && p_qs < 1.6 * v.p_12_0,
        "droop {p_qs} vs preset {}",
        v.p_12_0
    );
    let mut errs = Vec::new();
    for (beta_factor, mass_factor) in [(1.0, 1.0), (10.0, 0.1)] {
        let mut p = ReliefDamperParams::default();
        p.compliance.beta_e1 *= beta_factor;
        p.compliance.beta_e2 *= beta_factor;
        for v in [&mut p.compression, &mut p.extension] {
            v.m_r *= mass_factor;
            v.c_r *= mass_factor.sqrt(); // keep the spool damping ratio
            v.c_stop = 2.0 * (v.k_stop * v.m_r).sqrt();
        }
        let s = run_harmonic(p, d.X_1, w, 2, 400, 1e-5);
        let peak = s.iter().map(|x| x.2.p_12).fold(0.0, f64::max);
        errs.push((peak - p_qs).abs() / p_qs);
    }
    // Measured: 2.5e-2 for Tables 4.1/4.2 (spool overshoot), 2.1e-5 for beta_e x 10 and
    // m_r / 10 (tolerance floor; 3.6e-5 for x 100, / 100).
    assert!(errs[1] < errs[0] / 20.0, "approach: {errs:?}");
    assert!(
        errs[0] < 0.05 && errs[1] < 2e-3,
        "{errs:?} (quasi-static peak {p_qs} Pa)"
    );
}

#[test]
fn closed_valves_with_stiff_fluid_approach_the_fixed_orifice_damper() {
    let w = 0.5 * omega_n();
    let d = table_4_1_damper();
    let eq = damper::static_equilibrium(&d).unwrap();
    let mut p = ReliefDamperParams::default();
    p.relief_valves_enabled = false;
    p.compliance.beta_e1 *= 100.0;
    p.compliance.beta_e2 *= 100.0;
    let s = run_harmonic(p, d.X_1, w, 2, 200, 1e-5);
    let mut worst: f64 = 0.0;
    let scale = s.iter().map(|x| x.2.f.abs()).fold(0.0, f64::max);
    for (z, zdot, o) in &s {
        let ideal = damper::fixed_orifice(*z, *zdot, &d, &eq).unwrap();
        worst = worst.max((o.f - ideal.f).abs() / scale);
    }
    // Measured: 0.10 % of the 2.6 kN peak.
    assert!(worst < 0.01, "max deviation {worst} of peak {scale} N");
}

#[test]
fn energy_per_cycle_falls_with_bulk_modulus_at_high_frequency() {
    // Fig. 4.8 trend, omega/omega_n = 5, beta_e vs beta_e/16; relative motion ~ -x_1.
    let w = 5.0 * omega_n();
    let run = |div: f64| {
        let mut p = ReliefDamperParams::default();
        p.compliance.beta_e1 /= div;
        p.compliance.beta_e2 /= div;
        let s = run_harmonic(p, 0.05, w, 2, 200, 1e-5);
        energy_per_cycle(&s, |o| o.f)
    };
    // Measured: 530 J at beta_e = 6.9e8 Pa, 393 J at beta_e/16 (-26 %).
    let (e_1, e_16) = (run(1.0), run(16.0));
    assert!(e_1 > 0.0 && e_16 > 0.0, "{e_1} {e_16}");
    assert!(e_16 < e_1, "E(beta_e) = {e_1} J, E(beta_e/16) = {e_16} J");
}

#[test]
fn halving_the_tolerance_moves_the_peak_force_by_less_than_0_1_percent() {
    let w = 2.0 * omega_n();
    let peak = |rtol: f64| {
        run_harmonic(ReliefDamperParams::default(), 0.05, w, 2, 400, rtol)
            .iter()
            .map(|x| x.2.f.abs())
            .fold(0.0, f64::max)
    };
    // Measured: 1548.003 N vs 1548.034 N (2e-5).
    let (a, b) = (peak(DEFAULT_RTOL), peak(DEFAULT_RTOL / 2.0));
    assert!((a - b).abs() < 1e-3 * b, "peak force {a} N vs {b} N");
}

#[test]
fn gas_collapse_returns_an_error_naming_time_and_values() {
    let mut p = ReliefDamperParams::default();
    // Small gas charge (V_0 = 5.7e-6 m^3, collapses at z ~ -1.8 cm) and a nearly
    // incompressible fluid: with beta_e = 6.9e8 Pa the fluid itself would absorb the rod
    // volume at ~4e7 Pa and the gas would never reach 1 % of V_0.
    p.damper.V_a = 2e-5;
    p.compliance.beta_e1 *= 1e4;
    p.compliance.beta_e2 *= 1e4;
    let mut dmp = HigherOrderDamper::new(p, 0.0, DEFAULT_RTOL).unwrap();
    let mut err = None;
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        if let Err(e) = advance(&mut dmp, t, 1e-3, [-0.5 * t, -0.5, -0.5, 0.0]) {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("compressing the small gas charge must fail").0;
    assert!(
        e.contains("t = ") && e.contains("V_3") && e.contains("p_1 ="),
        "{e}"
    );
}

#[test]
fn save_and_restore_continue_bit_identically() {
    let w = 3.0 * omega_n();
    let dt = 1e-3;
    let step = |d: &mut HigherOrderDamper, k: usize| {
        let t = k as f64 * dt;
        let (s, c) = (w * t).sin_cos();
        advance(
            d,
            t,
            dt,
            [0.05 * s, 0.05 * w * c, 0.05 * w * c, -0.05 * w * w * s],
        )
        .unwrap();
    };
    let mut a = HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, DEFAULT_RTOL).unwrap();
    for k in 0..300 {
        step(&mut a, k);
    }
    let saved = postcard::to_stdvec(&a).unwrap();
    let mut b: HigherOrderDamper = postcard::from_bytes(&saved).unwrap();
    for k in 300..600 {
        step(&mut a, k);
        step(&mut b, k);
    }
    assert_eq!(
        postcard::to_stdvec(&a).unwrap(),
        postcard::to_stdvec(&b).unwrap()
    );
    assert_eq!(a.outputs(), b.outputs());
}

#[test]
fn without_seats_identical_valves_reduce_to_the_thesis_single_spool_4_13() {
    let mut p = ReliefDamperParams::default();
    for v in [&mut p.compression, &mut p.extension] {
        v.k_stop = 0.0;
        v.c_stop = 0.0;
        v.y_max = 1.0;
    }
    let w = 2.0 * omega_n();
    let s = run_harmonic(p, 0.05, w, 1, 200, 1e-6);
    let y_max = s.iter().map(|x| x.2.y_c.abs()).fold(0.0, f64::max);
    for (_, _, o) in &s {
        assert!(
            (o.y_c + o.y_e).abs() < 1e-6 * y_max,
            "y_c = {}, y_e = {}",
            o.y_c,
            o.y_e
        );
    }
    assert!(y_max > 0.03, "spools move: {y_max}");
}

#[test]
fn bad_parameters_are_rejected_with_names() {
    let mut p = ReliefDamperParams::default();
    p.extension.m_r = -1.0;
    assert!(
        ReliefDamperModel::new(p)
            .unwrap_err()
            .0
            .contains("m_r_e = -1")
    );
    let mut p = ReliefDamperParams::default();
    p.compression.y_max = 0.01;
    assert!(ReliefDamperModel::new(p).unwrap_err().0.contains("y_max"));
    let mut p = ReliefDamperParams::default();
    p.damper.u_t = 0.0;
    assert!(ReliefDamperModel::new(p).unwrap_err().0.contains("u_t"));
    let mut p = ReliefDamperParams::default();
    p.compliance.beta_e1 = f64::NAN;
    assert!(ReliefDamperModel::new(p).unwrap_err().0.contains("beta_e1"));
    let mut d = HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, DEFAULT_RTOL).unwrap();
    assert!(
        advance(&mut d, 0.0, 1e-3, [f64::NAN, 0.0, 0.0, 0.0])
            .unwrap_err()
            .0
            .contains("z = NaN")
    );
    assert!(
        advance(&mut d, 1.0, 1e-3, [0.0; 4])
            .unwrap_err()
            .0
            .contains("t = 1")
    );
}

/// A master's clock t_0 + k h and the integrator's sum of intervals differ by rounding
/// (a study run failed at t = 18.69 s on 1.9e-11 s): the damper adopts the master's time
/// within 1e-9 relative, and refuses a real mismatch.
#[test]
fn the_master_clock_wins_within_rounding() {
    let mut d = HigherOrderDamper::new(ReliefDamperParams::default(), 18.69, DEFAULT_RTOL).unwrap();
    advance(&mut d, 18.69, 5e-4, [0.0, 0.01, 0.01, 0.0]).unwrap();
    let t = 18.69 + 5e-4 + 2e-11;
    advance(&mut d, t, 5e-4, [5e-6, 0.01, 0.01, 0.0]).unwrap();
    assert_eq!(d.t(), t + 5e-4);
    let later = d.t() + 1e-6;
    assert!(advance(&mut d, later, 5e-4, [0.0; 4]).is_err());
}

/// The damper of the benchmark (Tables 4.1, 4.2) under `z = 0.05 sin(2 pi 5 t)` as a smooth
/// function of time: one ODE for two integrators.
#[derive(Clone)]
struct Smooth(ReliefDamperModel);
fn bench_input(t: f64) -> (f64, f64) {
    let w = 2.0 * PI * 5.0;
    (0.05 * (w * t).sin(), 0.05 * w * (w * t).cos())
}
impl StiffSystem for Smooth {
    fn n_states(&self) -> usize {
        N_STATES
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (z, zdot) = bench_input(t);
        self.0.evaluate(y, z, zdot, dy, None);
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        let (z, zdot) = bench_input(t);
        self.0.evaluate(y, z, zdot, &mut [0.0; N_STATES], Some(jac));
    }
}

/// ROS34PW2 at rtol 1e-10 against diffsol's BDF at rtol 1e-10 over the first cycle of the
/// benchmark input (valves opening and closing, spools on seat and off): every state
/// within 1e-6 of its range at every millisecond.
#[test]
fn rosenbrock_matches_diffsol_bdf_at_tight_tolerance() {
    let model = model(ReliefDamperParams::default());
    let (y0, nominal) = (model.equilibrium_state(), model.nominal_scales());
    let times: Vec<f64> = (1..=200).map(|k| k as f64 * 1e-3).collect();
    crate::physics::stiff::reference::assert_matches_diffsol::<_, N_STATES>(
        Smooth(model),
        &y0,
        &nominal,
        1e-10,
        &times,
    );
}

/// The accuracy rule (within 1e-3 of an rtol 1e-10 run) on the benchmark run (z = 0.05 sin(2 pi 5 t), 1 ms
/// communication steps), with input derivatives and with the inputs held: at the default
/// tolerance the peak force over 1 s and the energy dissipated in the last cycle lie within
/// 1e-3 of a run at rtol 1e-10.
#[test]
fn default_tolerance_keeps_peak_force_and_energy_within_1e_3_of_a_tight_run() {
    let w = 2.0 * PI * 5.0;
    let run = |rtol: f64, derivatives: bool| {
        let mut d = HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, rtol).unwrap();
        let (dt, n) = (1e-3, 1000);
        let mut peak: f64 = 0.0;
        let mut last = Vec::new();
        for k in 0..n {
            let t = k as f64 * dt;
            let (s, c) = (w * t).sin_cos();
            let (dz, dzdot) = if derivatives {
                (0.05 * w * c, -0.05 * w * w * s)
            } else {
                (0.0, 0.0)
            };
            advance(&mut d, t, dt, [0.05 * s, dz, 0.05 * w * c, dzdot]).unwrap();
            peak = peak.max(d.outputs().f.abs());
            if k >= n - 200 {
                let t1 = t + dt;
                last.push((0.05 * (w * t1).sin(), 0.0, d.outputs()));
            }
        }
        (peak, energy_per_cycle(&last, |o| o.f), d.stats())
    };
    for derivatives in [true, false] {
        let (p4, e4, s) = run(DEFAULT_RTOL, derivatives);
        let (p10, e10, _) = run(1e-10, derivatives);
        eprintln!("derivatives {derivatives}: peak {p4} vs {p10} N, energy {e4} vs {e10} J; {s:?}");
        // The rule (1e-3) with the margin of 2 the defaults were chosen with.
        assert!((p4 - p10).abs() < 5e-4 * p10, "peak {p4} vs {p10} N");
        assert!(
            (e4 - e10).abs() < 5e-4 * e10.abs(),
            "energy {e4} vs {e10} J"
        );
    }
}

/// The structured solve of `W = g I - J` against nalgebra's dense LU with partial pivoting,
/// on random states (valves closed and open in every regime, spools on seat and stop, both
/// volume balances, both variants) and step sizes 1e-8 to 1e-2 s: the Jacobian has the
/// block-arrowhead pattern the solve assumes, and the two solutions agree within 1e-12
/// relative (max norm scaled by the nominal magnitudes; measured 2.5e-15 against the LU
/// refined once, up to 7e-12 against the plain LU, whose residual is the larger).
#[test]
fn structured_solve_matches_dense_lu_on_random_states() {
    use nalgebra::{SMatrix, SVector};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let mut worst: f64 = 0.0;
    for enabled in [true, false] {
        for conserve_mass in [false, true] {
            let mut p = ReliefDamperParams::default();
            p.relief_valves_enabled = enabled;
            p.compliance.conserve_mass = conserve_mass;
            p.compliance.beta_e2 = 4e8;
            let m0 = model(p);
            let (p0, nominal) = (m0.equilibrium().p_0, m0.nominal_scales());
            let scaled = |v: &SVector<f64, N_STATES>| {
                (0..N_STATES)
                    .map(|i| v[i].abs() / nominal[i])
                    .fold(0.0, f64::max)
            };
            for _ in 0..500 {
                let (z, zdot) = (rng.random_range(-0.1..0.04), rng.random_range(-1.5..1.5));
                let m = driven(m0.clone(), 0.0, [z, 0.0, zdot, 0.0]);
                let mut y = [0.0; N_STATES];
                y[P_1] = p0 + rng.random_range(-3e5..1e6);
                y[P_2] = p0 + rng.random_range(-3e5..1e6);
                y[V_CY] = rng.random_range(-1e-5..1e-5);
                for [pos, vel] in ARROWHEAD_SPOOLS {
                    y[pos] = rng.random_range(-1e-4..0.0701);
                    y[vel] = rng.random_range(-2.0..2.0);
                }
                let (mut f, mut jac) = ([0.0; N_STATES], [0.0; N_STATES * N_STATES]);
                m.rhs_and_jacobian(0.0, &y, &mut f, &mut jac);
                for (k, a) in ARROWHEAD_SPOOLS.iter().enumerate() {
                    for &i in a {
                        for &j in &ARROWHEAD_SPOOLS[1 - k] {
                            assert_eq!(jac[i + N_STATES * j], 0.0, "J[{i}][{j}] at {y:?}");
                        }
                    }
                }
                let h = 10f64.powf(rng.random_range(-8.0..-2.0));
                let g = 1.0 / (h * crate::physics::stiff::ROS34PW2.gamma);
                let w = SMatrix::<f64, N_STATES, N_STATES>::from_fn(|i, j| {
                    (if i == j { g } else { 0.0 }) - jac[i + N_STATES * j]
                });
                let b = SVector::<f64, N_STATES>::from_fn(|i, _| {
                    g * nominal[i] * rng.random_range(-1.0..1.0)
                });
                // Dense LU with one step of iterative refinement: W is badly scaled
                // (pressures against volumes, condition ~1e15 unscaled), so the plain LU
                // leaves scaled residuals up to 7e-12, the structured solve 3e-16.
                let lu = w.lu();
                let mut dense = lu.solve(&b).unwrap();
                dense += lu.solve(&(b - w * dense)).unwrap();
                let mut factor = [0.0; N_STATES * N_STATES];
                assert_eq!(m.factor_structured(g, &jac, &mut factor), Some(true));
                let mut x = b;
                assert!(m.solve_structured(&factor, x.as_mut_slice()));
                let e = scaled(&(x - dense)) / scaled(&dense);
                assert!(e < 1e-12, "{e:e} at h = {h:e}, y = {y:?}");
                worst = worst.max(e);
            }
        }
    }
    eprintln!("structured vs dense solve: worst scaled deviation {worst:.1e}");
}

#[test]
fn analytic_time_derivative_matches_a_difference_quotient() {
    let m0 = model(ReliefDamperParams::default());
    let (p0, Y0) = (m0.equilibrium().p_0, m0.params().compression.Y_0());
    let m = driven(m0, 0.0, [0.02, 0.7, -0.4, 30.0]);
    let y = [p0 + 3e5, p0 + 2e4, -3e-6, Y0 + 0.01, -0.5, 0.002, 0.1];
    let t = 1e-4;
    let at = |t: f64| {
        let u = m.inputs_at(t);
        m.model().rhs_at(&y, u.z, u.zdot)
    };
    let f = at(t);
    let mut analytic = [0.0; N_STATES];
    assert_eq!(m.time_derivative(t, &y, &f, &mut analytic), 0);
    let dt = 1e-7;
    let (fp, fm) = (at(t + dt), at(t - dt));
    for i in 0..N_STATES {
        let fd = (fp[i] - fm[i]) / (2.0 * dt);
        assert!(
            (analytic[i] - fd).abs() <= 1e-6 * fd.abs().max(1.0),
            "{i}: {} vs {fd}",
            analytic[i]
        );
    }
    assert!(analytic[P_1] != 0.0 && analytic[P_2] != 0.0);
}

/// The user-facing parameters resolve to what the equations read: `u_t = 0` gives the
/// transition velocity `Re_t nu_k / d` of one piston orifice (`d = sqrt(4 a_1 / pi) = 2 mm`:
/// 0.10 m/s), a valve preset 0 the damper's limiting pressure (3.37), `y_max` counts from
/// the overlap `Y_0` (4.15), the contact damping is critical; errors name the FMU variable.
#[test]
fn user_parameters_resolve_with_their_fmu_meaning() {
    let user = TunableDamperParams {
        damper_model: DamperVariant::HigherOrderTunable,
        ..TunableDamperParams::default()
    };
    let chapter_4 = |p: &TunableDamperParams| match p.resolve() {
        Ok(ResolvedDamper::Chapter4(r)) => Ok(r),
        Ok(other) => panic!("{other:?}"),
        Err(e) => Err(e.0),
    };
    let r = chapter_4(&user).unwrap();
    assert_eq!(r, ReliefDamperParams::default());
    let d = (4.0 * 3.14e-6 / PI).sqrt();
    assert!((r.damper.u_t - 10.0 * 2e-5 / d).abs() < 1e-15 && (r.damper.u_t - 0.1).abs() < 1e-3);
    let c = &r.compression;
    assert_eq!(c.p_12_0, user.damper.p_12_0());
    assert!((c.y_max - c.Y_0() - 0.033).abs() < 1e-15);
    assert_eq!((c.k_stop, c.c_stop), (1e6, 2.0 * (1e6 * 0.056f64).sqrt()));
    assert!(r.relief_valves_enabled);
    // A preset moves one valve; a given u_t is kept; variant 6 closes the valves.
    let mut p = user.clone();
    p.extension.p_12_0_set = 6e5;
    p.damper.u_t = 0.2;
    p.damper_model = DamperVariant::HigherOrderFixedOrifice;
    let r = chapter_4(&p).unwrap();
    assert_eq!((r.extension.p_12_0, r.compression.p_12_0), (6e5, c.p_12_0));
    assert!((r.extension.y_max - 6e5 * 2e-4 / 2000.0 - 0.033).abs() < 1e-15);
    assert_eq!((r.damper.u_t, r.relief_valves_enabled), (0.2, false));
    // Variants 1-4 keep the chapter-3 parameters as given.
    for (code, model) in [
        (1, damper::DamperModel::FixedOrifice),
        (2, damper::DamperModel::PressureLimited),
        (3, damper::DamperModel::OnOffI),
        (4, damper::DamperModel::OnOffII),
    ] {
        let v = DamperVariant::from_index(code).unwrap();
        assert_eq!(v.index(), code);
        let p = TunableDamperParams {
            damper_model: v,
            ..user.clone()
        };
        assert_eq!(p.resolve().unwrap(), ResolvedDamper::Chapter3(model));
    }
    for bad in [0, 7, -1] {
        assert_eq!(DamperVariant::from_index(bad), None);
    }
    // Errors name the FMU variable.
    type Edit = fn(&mut TunableDamperParams);
    let cases: [(Edit, &str); 6] = [
        (|p| p.extension.m_r = -1.0, "m_r_e = -1"),
        (|p| p.compression.C_dr = 1.5, "C_dr_c = 1.5"),
        (|p| p.compression.p_12_0_set = -5.0, "p_12_0_set_c = -5"),
        (|p| p.extension.y_max = 0.0, "y_max_e = 0"),
        (|p| p.compliance.beta_e2 = 0.0, "beta_e2 = 0"),
        (|p| p.damper.n = 0, "n = 0"),
    ];
    for (edit, name) in cases {
        let mut p = user.clone();
        edit(&mut p);
        let e = chapter_4(&p).unwrap_err();
        assert!(e.starts_with(name), "{e}");
    }
}
