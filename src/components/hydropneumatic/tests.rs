//! Tests of the strut component: the variants against their analytic limits (gas-spring
//! stiffness, roll against bounce), each other and a tight reference; failures and saved states.
#![allow(non_snake_case)]

use super::*;
use crate::model::{Severity, Value, VarStore};
use crate::physics::hydropneumatic::HydroParams;
use crate::physics::stiff::StiffSystem;
use std::f64::consts::PI;

const ALL: [i32; 5] = [1, 2, 3, 4, 5];

/// Value reference of a parameter of the block (rows have `vr` constants).
fn p(name: &str) -> u32 {
    HydroVars::vr_of(name).expect(name)
}

/// The model driven as the FMI layer drives it: do_step, inputs advanced along their
/// derivatives, update_outputs.
struct Sim {
    m: HydroPneumaticSuspension,
    t: f64,
    log: Vec<String>,
}

impl Sim {
    fn new(model: i32, params: &[(u32, f64)]) -> Result<Sim, String> {
        Self::configured(model, params, |_| {})
    }
    fn configured(
        model: i32,
        params: &[(u32, f64)],
        configure: impl FnOnce(&mut HydroVars),
    ) -> Result<Sim, String> {
        Self::with_rtol(model, params, configure, 1e-6)
    }
    fn with_rtol(
        model: i32,
        params: &[(u32, f64)],
        configure: impl FnOnce(&mut HydroVars),
        rtol: f64,
    ) -> Result<Sim, String> {
        let mut m = HydroPneumaticSuspension::new();
        assert!(m.v.set(p("suspension_model"), Value::Integer(model)));
        configure(&mut m.v);
        for (r, x) in params {
            assert!(m.v.set(*r, Value::Real(*x)));
        }
        let mut log = Vec::new();
        let mut sink = |_: Severity, s: &str| log.push(s.to_string());
        let mut ctx = Context::new(0.0, 0.0, rtol, &[], &mut sink);
        m.initialize(&mut ctx).map_err(|e| e.0)?;
        m.update_outputs(0.0).map_err(|e| e.0)?;
        Ok(Sim { m, t: 0.0, log })
    }
    /// Set the inputs `(z_l, zdot_l, z_r, zdot_r)` through the variable store.
    fn set(&mut self, u: [f64; 4]) {
        for (k, x) in u.into_iter().enumerate() {
            assert!(self.m.v.set(vr::u::FIRST + k as u32, Value::Real(x)));
        }
    }
    fn step(&mut self, h: f64, du: [f64; 4]) -> Result<(), String> {
        let mut der = vec![0.0; HydroVars::vars().len()];
        for (k, d) in du.into_iter().enumerate() {
            der[vr::u::FIRST as usize + k] = d;
        }
        let mut log = Vec::new();
        let mut sink = |_: Severity, s: &str| log.push(s.to_string());
        // The integrator keeps the tolerance of initialization; this one is not read.
        let mut ctx = Context::new(self.t, h, 1e-6, &der, &mut sink);
        let r = self.m.do_step(&mut ctx);
        self.log.extend(log);
        r.map_err(|e| e.0)?;
        let u = self.u();
        self.set(std::array::from_fn(|i| u[i] + h * du[i]));
        self.t += h;
        self.m.update_outputs(self.t).map_err(|e| e.0)
    }
    fn u(&self) -> [f64; 4] {
        self.m.v.u.to_array()
    }
    fn f(&self) -> [f64; 2] {
        [self.m.v.y.f_l, self.m.v.y.f_r]
    }
    /// Harmonic deflections z_l = a_l sin(w t), z_r = a_r sin(w t) over `n` steps of `h`,
    /// inputs exact at every communication point with their derivatives.
    fn harmonic(&mut self, a: [f64; 2], w: f64, h: f64, n: usize) -> Result<Vec<[f64; 2]>, String> {
        let mut out = Vec::new();
        for _ in 0..n {
            let (s, c) = (w * self.t).sin_cos();
            self.set([a[0] * s, a[0] * w * c, a[1] * s, a[1] * w * c]);
            let du = [
                a[0] * w * c,
                -a[0] * w * w * s,
                a[1] * w * c,
                -a[1] * w * w * s,
            ];
            self.step(h, du)?;
            out.push(self.f());
        }
        Ok(out)
    }
}

/// Forces after ramping to constant deflections (z_l, z_r) over 0.2 s and holding them
/// for 0.5 s (flows settled).
fn held(model: i32, params: &[(u32, f64)], z: [f64; 2]) -> [f64; 2] {
    let mut s = Sim::new(model, params).unwrap();
    let (T, n) = (0.2, 200);
    let rate = [z[0] / T, z[1] / T];
    s.set([0.0, rate[0], 0.0, rate[1]]);
    for _ in 0..n {
        s.step(T / n as f64, [rate[0], 0.0, rate[1], 0.0]).unwrap();
    }
    s.set([z[0], 0.0, z[1], 0.0]);
    for _ in 0..50 {
        s.step(0.01, [0.0; 4]).unwrap();
    }
    s.f()
}

/// Independent formula: absolute static pressure and gas volume, (6.13)-(6.15).
fn independent_gas() -> (f64, f64) {
    let (W, A_c, p_a, V_a, p_at, gamma) =
        (1460.0 * 9.81 / 2.0, 9.5e-3, 12e5, 1.5e-3, 101300.0, 1.4);
    let p = W / A_c + p_at;
    (p, V_a * ((p_a + p_at) / p).powf(1.0 / gamma))
}

/// `conserve_mass` reaches the physics: under a sustained 2 Hz roll input the accumulator
/// gas pressure, sampled at the same phase of each cycle, drifts with the thesis's volume
/// balance (liquid created every cycle) and stays put with the mass balance.
#[test]
fn conserve_mass_stops_the_drift_of_the_compliant_variants() {
    for model in [4, 5] {
        let drift = |conserve_mass: bool| {
            let mut sim = Sim::configured(model, &[], |v| {
                v.params.struts.conserve_mass = conserve_mass
            })
            .unwrap();
            let (w, h, per_cycle) = (2.0 * PI * 2.0, 1e-3, 500);
            sim.harmonic([0.02, -0.02], w, h, 2 * per_cycle).unwrap();
            let before = [sim.m.v.y.p_3l, sim.m.v.y.p_3r];
            sim.harmonic([0.02, -0.02], w, h, 4 * per_cycle).unwrap();
            [sim.m.v.y.p_3l - before[0], sim.m.v.y.p_3r - before[1]]
        };
        let (thesis, mass) = (drift(false), drift(true));
        eprintln!(
            "variant {model}: p_3 drift over 4 cycles {thesis:?} Pa (thesis), {mass:?} Pa (mass)"
        );
        for s in 0..2 {
            assert!(
                thesis[s].abs() > 1e3 && mass[s].abs() < 1e-2 * thesis[s].abs(),
                "variant {model}, side {s}: p_3 drifts by {} Pa (volume balance), {} Pa (mass balance) over 4 cycles",
                thesis[s],
                mass[s]
            );
        }
    }
}

#[test]
fn zero_inputs_give_zero_dynamic_forces_in_every_variant() {
    for model in ALL {
        let mut s = Sim::new(model, &[]).unwrap();
        for _ in 0..20 {
            s.step(1e-3, [0.0; 4]).unwrap();
            assert!(
                s.f().iter().all(|f| f.abs() < 1e-9),
                "variant {model}: {:?}",
                s.f()
            );
        }
        let v = &s.m.v;
        assert!(v.V_0l > 0.0 && v.p_0l > 0.0 && v.X_stl.is_finite());
        // Table 6.2 puts the independent strut's p_0 below p_a: warned, not refused.
        let warned = s
            .log
            .iter()
            .any(|w| w.contains("below the accumulator charge pressure"));
        assert_eq!(warned, model == 1, "variant {model}: {:?}", s.log);
    }
}

#[test]
fn independent_struts_have_the_gas_spring_stiffness_in_bounce_and_roll() {
    let (p, V_0) = independent_gas();
    let k = 1.4 * p * 9.5e-3f64.powi(2) / V_0;
    let d = 1e-4;
    for dir in [[1.0, 1.0], [-1.0, 1.0]] {
        let plus = held(1, &[], [d * dir[0], d * dir[1]]);
        let minus = held(1, &[], [-d * dir[0], -d * dir[1]]);
        for s in 0..2 {
            let k_num = (plus[s] - minus[s]) / (2.0 * d * dir[s]);
            assert!((k_num / k - 1.0).abs() < 1e-5, "{k_num} vs {k}");
        }
    }
}

/// Per strut: bounce gamma p A_r^2 / V_0, roll gamma p (2 A_c - A_r)^2 / V_0, ratio 7.84.
#[test]
fn interconnected_roll_stiffness_exceeds_the_bounce_value() {
    let d = 1e-4;
    let k = |model: i32, dir: [f64; 2]| {
        let (plus, minus) = (
            held(model, &[], [d * dir[0], d * dir[1]]),
            held(model, &[], [-d * dir[0], -d * dir[1]]),
        );
        (plus[1] - minus[1]) / (2.0 * d)
    };
    for model in [2, 3] {
        let (bounce, roll) = (k(model, [1.0, 1.0]), k(model, [-1.0, 1.0]));
        assert!(bounce > 0.0 && roll > bounce, "{bounce} {roll}");
        assert!(
            (roll / bounce - (14.0f64 / 5.0).powi(2)).abs() < 1e-3,
            "{}",
            roll / bounce
        );
    }
}

#[test]
fn tunable_ideal_equals_interconnected_below_the_preset_and_limits_above() {
    let w = 2.0 * PI * 1.5;
    for (a, equal) in [(0.002, true), (0.05, false)] {
        let mut runs = [2, 3].map(|m| Sim::new(m, &[]).unwrap());
        let f = runs
            .each_mut()
            .map(|s| s.harmonic([-a, a], w, 1e-3, 700).unwrap());
        let same = f[0] == f[1];
        assert_eq!(same, equal, "amplitude {a}");
        let p_23_0 = runs[1].m.v.p_23_0l;
        let v = &runs[1].m.v;
        assert!((v.y.p_2l - v.y.p_3l).abs() <= p_23_0 * (1.0 + 1e-12));
    }
}

/// Max force difference relative to the peak force of the reference, same motion.
fn trace_error(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let peak = b.iter().flatten().fold(0.0f64, |m, f| m.max(f.abs()));
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| [(x[0] - y[0]).abs(), (x[1] - y[1]).abs()])
        .fold(0.0, f64::max)
        / peak
}

/// Variant 5 approaches variant 2 as beta_e grows (compared after the first 0.1 s: at
/// t = 0 the incompressible force jumps with the rate, the compliant one builds up).
/// Variant 4 against variant 3: a stiffer fluid, a lighter spool and a wider port bring
/// them closer, but not together: the spool displacement flow 2 a_r ydot is a compliance
/// 2 a_r^2 / k_r (Table 6.4: 2e-10 m^3/Pa, a third of the gas spring's) that the ideal
/// limiter lacks, and a finite port needs a drop above p_23_0 to pass the flow.
#[test]
fn compliant_variants_approach_the_incompressible_ones() {
    let w = 2.0 * PI * 2.0;
    let run = |model: i32, p: &[(u32, f64)]| {
        let f = Sim::new(model, p)
            .unwrap()
            .harmonic([-0.02, 0.02], w, 1e-3, 500)
            .unwrap();
        f[100..].to_vec()
    };
    let (r2, r3) = (run(2, &[]), run(3, &[]));
    let e5 = [6.9e8, 6.9e10].map(|b| trace_error(&run(5, &[(p("beta_e"), b)]), &r2));
    assert!(e5[1] < e5[0] / 5.0 && e5[1] < 2e-3, "{e5:?}");
    let light = [(p("beta_e"), 6.9e10), (p("m_rl"), 5e-4), (p("m_rr"), 5e-4)];
    let wide = [light.as_slice(), &[(p("R_r"), 0.02), (p("L_r"), 0.1)]].concat();
    let e4 = [run(4, &[]), run(4, &wide)].map(|r| trace_error(&r, &r3));
    assert!(e4[1] < 0.6 * e4[0], "{e4:?}");
}

/// Constant opposite deflections held until the flows stop: the valves (variants 3, 4,
/// any tuning) leave the steady forces of their valve-less counterparts (2, 5) unchanged.
/// Fluid compliance softens the steady roll stiffness of 4 and 5 by about 1 % against 2
/// (liquid volume V / beta_e in series with the gas, `physics::hydropneumatic` note 11).
#[test]
fn tuning_valves_do_not_change_the_steady_roll_forces() {
    let z = [-0.01, 0.01];
    let (f2, f5) = (held(2, &[], z), held(5, &[], z));
    assert!(f2[1] > 1000.0 && f2[0] < -1000.0, "{f2:?}");
    let cases: [(i32, &[(u32, f64)], [f64; 2], f64); 5] = [
        (3, &[], f2, 1e-9),
        (3, &[(p("nu"), 0.3)], f2, 1e-9),
        (4, &[], f5, 1e-4),
        (4, &[(p("nu"), 0.4)], f5, 1e-4),
        (4, &[(p("p_23_0_set"), 2e4)], f5, 1e-4),
    ];
    for (model, p, reference, tol) in cases {
        let f = held(model, p, z);
        for s in 0..2 {
            assert!(
                (f[s] / reference[s] - 1.0).abs() < tol,
                "variant {model} {p:?}: {f:?} vs {reference:?}"
            );
            assert!((f5[s] / f2[s] - 1.0).abs() < 2e-2 && f5[s].abs() < f2[s].abs());
        }
    }
}

#[test]
fn bad_parameters_fail_initialization_naming_the_variable() {
    for (r, x, name) in [
        (p("A_cl"), 0.0, "A_cl"),
        (p("A_rr"), -1e-3, "A_rr"),
        (p("D"), 0.0, "D"),
        (p("mu"), -0.006, "mu"),
        (p("V_al"), 0.0, "V_al"),
        (p("p_23_0_set"), -1.0, "p_23_0_set"),
    ] {
        for model in [1, 4] {
            let msg = Sim::new(model, &[(r, x)]).err().unwrap();
            assert!(msg.contains(name), "{msg}");
        }
    }
    // The variant is an enumeration of the parameter block: no other value can be stored.
    let mut m = HydroPneumaticSuspension::new();
    for bad in [0, 6] {
        assert!(!m.v.set(p("suspension_model"), Value::Integer(bad)));
    }
    assert_eq!(
        m.v.params.suspension_model,
        HydroSuspensionParams::default().suspension_model
    );
}

/// Compressing the left strut at 1 m/s collapses its gas volume: the failing step names
/// the cause, time and inputs, and leaves the model at its last good state.
#[test]
fn collapsed_gas_volume_fails_the_step_and_keeps_the_last_good_state() {
    for model in ALL {
        let mut s = Sim::new(model, &[]).unwrap();
        s.set([0.0, -1.0, 0.0, 0.0]);
        let mut failed = None;
        for _ in 0..100 {
            let before = postcard::to_stdvec(&s.m).unwrap();
            if let Err(e) = s.step(5e-3, [-1.0, 0.0, 0.0, 0.0]) {
                assert_eq!(
                    postcard::to_stdvec(&s.m).unwrap(),
                    before,
                    "variant {model}"
                );
                failed = Some(e);
                break;
            }
        }
        let msg = failed.unwrap_or_else(|| panic!("variant {model} never failed"));
        assert!(msg.contains("t = ") && msg.contains("z_l = -"), "{msg}");
        assert!(
            msg.contains("collapsed") || msg.contains("emptied"),
            "{msg}"
        );
        // Back off: the model continues from the last good point.
        s.set([s.u()[0], 1.0, 0.0, 0.0]);
        s.step(1e-3, [1.0, 0.0, 0.0, 0.0]).unwrap();
    }
}

#[test]
fn pipe_reynolds_violation_is_logged_once() {
    let mut s = Sim::new(2, &[]).unwrap();
    s.harmonic([-0.02, 0.02], 2.0 * PI * 2.0, 1e-3, 500)
        .unwrap();
    let n = s.log.iter().filter(|w| w.contains("Reynolds")).count();
    assert_eq!(n, 1, "{:?}", s.log);
    let mut slow = Sim::new(2, &[]).unwrap();
    slow.harmonic([-0.001, 0.001], 2.0 * PI, 1e-3, 500).unwrap();
    assert!(!slow.log.iter().any(|w| w.contains("Reynolds")));
}

/// Variant 4 under the benchmark input `z_l = -z_r = 0.02 sin(2 pi 2 t)`, smooth in time.
#[derive(Clone)]
struct SmoothStrut(HydroStruts);
fn bench_inputs(t: f64) -> StrutInputs {
    let w = 2.0 * PI * 2.0;
    let (s, c) = (w * t).sin_cos();
    StrutInputs {
        z_l: -0.02 * s,
        zdot_l: -0.02 * w * c,
        z_r: 0.02 * s,
        zdot_r: 0.02 * w * c,
    }
}
impl StiffSystem for SmoothStrut {
    fn n_states(&self) -> usize {
        self.0.state_len()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs_total_into(t, y, &bench_inputs(t), dy)
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        self.0.jacobian_into(t, y, &bench_inputs(t), jac)
    }
}

/// ROS34PW2 at rtol 1e-10 against diffsol's BDF at rtol 1e-10 over the first cycle of the
/// benchmark input (valves opening): every state within 1e-6 of its range at every ms.
#[test]
fn rosenbrock_matches_diffsol_bdf_at_tight_tolerance() {
    let struts =
        HydroStruts::new(HydroParams::default(), SuspensionModel::TunableHigherOrder).unwrap();
    let (y0, nominal) = (
        struts.quasi_static_state(0.0, 0.0).unwrap(),
        struts.nominal_magnitudes(),
    );
    let times: Vec<f64> = (1..=500).map(|k| k as f64 * 1e-3).collect();
    crate::physics::stiff::reference::assert_matches_diffsol::<_, 10>(
        SmoothStrut(struts),
        &y0,
        &nominal,
        1e-10,
        &times,
    );
}

/// The accuracy rule (within 1e-3 of an rtol 1e-10 run) on the benchmark run (variant 4, 1 ms communication
/// steps), with input derivatives and with the inputs held: at the default tolerance and
/// method the peak strut force over 1 s and the energy dissipated by both struts in the
/// last cycle (`sum of f dz`) lie within 5e-4 (the 1e-3 rule with a margin of 2) of a run
/// at rtol 1e-10.
#[test]
fn default_tolerance_keeps_peak_force_and_energy_within_1e_3_of_a_tight_run() {
    let h = 1e-3;
    let run = |rtol: f64, derivatives: bool| {
        let mut s = Sim::with_rtol(4, &[], |_| {}, rtol).unwrap();
        let (mut peak, mut energy) = (0.0f64, 0.0);
        let mut prev = (s.u(), s.f());
        for k in 0..1000 {
            let t = k as f64 * h;
            let u = bench_inputs(t);
            s.set([u.z_l, u.zdot_l, u.z_r, u.zdot_r]);
            // d/dt of (z, zdot) = (zdot, -w^2 z) for the harmonic input.
            let w2 = (2.0 * PI * 2.0f64).powi(2);
            let du = [u.zdot_l, -w2 * u.z_l, u.zdot_r, -w2 * u.z_r];
            s.step(h, if derivatives { du } else { [0.0; 4] }).unwrap();
            let now = (s.u(), s.f());
            peak = peak.max(now.1[0].abs()).max(now.1[1].abs());
            if k >= 500 {
                // Trapezoidal sum of f_l dz_l + f_r dz_r between communication points.
                let end = bench_inputs((k + 1) as f64 * h);
                let z_prev = bench_inputs(k as f64 * h);
                energy += 0.5 * (prev.1[0] + now.1[0]) * (end.z_l - z_prev.z_l)
                    + 0.5 * (prev.1[1] + now.1[1]) * (end.z_r - z_prev.z_r);
            }
            prev = now;
        }
        (peak, energy, s.m.integrator_stats())
    };
    for derivatives in [true, false] {
        let (p4, e4, st) = run(DEFAULT_RTOL, derivatives);
        let (p10, e10, _) = run(1e-10, derivatives);
        eprintln!(
            "derivatives {derivatives}: peak {p4} vs {p10} N, energy {e4} vs {e10} J; {st:?}"
        );
        // The rule (1e-3) with the margin of 2 the defaults were chosen with.
        assert!((p4 - p10).abs() < 5e-4 * p10, "peak {p4} vs {p10} N");
        assert!(
            (e4 - e10).abs() < 5e-4 * e10.abs(),
            "energy {e4} vs {e10} J"
        );
    }
}

#[test]
fn saved_state_continues_bit_identically() {
    let w = 2.0 * PI * 2.0;
    let mut a = Sim::new(4, &[]).unwrap();
    a.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap();
    let bytes = postcard::to_stdvec(&a.m).unwrap();
    let mut b = Sim {
        m: postcard::from_bytes(&bytes).unwrap(),
        t: a.t,
        log: vec![],
    };
    let mut c = Sim {
        m: a.m.clone(),
        t: a.t,
        log: vec![],
    };
    let fa = a.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap();
    assert_eq!(b.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap(), fa);
    assert_eq!(c.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap(), fa);
}
