//! TunableDamper through the C API of the shared harness (`tests/support`: the generic FMI
//! layer's functions behind C function pointers, what the exported symbols are): the static
//! equilibrium (3.5)-(3.7), the forces and energies of chapters 3 and 5 against their closed
//! forms, the on-off schemes, the output derivatives against finite differences, the
//! chapter-4 variants against their quasi-static limits and the thesis's trends, bad
//! parameters and the gas collapse (error messages, rollback, serialization), and the model
//! description.
#![allow(non_snake_case)]

mod support;

use std::f64::consts::PI;

use support::{FMI2_ERROR, FMI2_OK, Fmu, fmi2FMUstate, fmi2Status};
use suspension::components::TunableDamper;
use suspension::components::tunable_damper::{TunableDamperVars, vr};
use suspension::model::{Causality, VarStore};
use suspension::params::ParamEnum;
use suspension::physics::damper::{
    DamperParams, StaticEquilibrium, fixed_orifice_energy_per_cycle, gas_spring_processed_energy,
    pressure_limited_energy_per_cycle,
};
use suspension::physics::relief_damper::{
    DEFAULT_RTOL, DamperVariant, ReliefDamperParams, quasi_static_p_12,
};

type D = TunableDamper;

/// Value reference of a parameter of the block (rows have `vr` constants).
fn p(name: &str) -> u32 {
    TunableDamperVars::vr_of(name).expect(name)
}

/// An instance with the tolerance `tol` (when given) in `fmi2SetupExperiment`, `reals` and
/// `ints` set in initialization mode; the status of `fmi2ExitInitializationMode`.
fn damper_with_tolerance(
    reals: &[(u32, f64)],
    ints: &[(u32, i32)],
    tol: Option<f64>,
) -> (Fmu, fmi2Status) {
    let fmu = Fmu::of::<D>();
    assert_eq!(fmu.setup_experiment(tol, 0.0, None), FMI2_OK);
    assert_eq!(fmu.enter_init(), FMI2_OK);
    for &(r, x) in reals {
        assert_eq!(fmu.set_real(r, x), FMI2_OK);
    }
    for &(r, i) in ints {
        assert_eq!(fmu.set_integers(&[r], &[i]), FMI2_OK);
    }
    let status = fmu.exit_init();
    (fmu, status)
}

/// As [`damper_with_tolerance`] at the default tolerance.
fn damper(reals: &[(u32, f64)], ints: &[(u32, i32)]) -> (Fmu, fmi2Status) {
    damper_with_tolerance(reals, ints, None)
}

/// Variant `code` with the chapter-3 system of Table 3.1.
fn variant(code: i32) -> Fmu {
    let (fmu, status) = damper(&t31(&[]), &[(p("damper_model"), code)]);
    assert_eq!(status, FMI2_OK);
    fmu
}

/// The error message initialization fails with, for `reals` and `ints`.
/// The reason a parameter set is refused, at the set call (a value outside the declared
/// bounds) or at `fmi2ExitInitializationMode` (what the physics checks beyond them).
fn refusal(reals: &[(u32, f64)], ints: &[(u32, i32)]) -> String {
    let fmu = Fmu::of::<D>();
    assert_eq!(fmu.setup_experiment(None, 0.0, None), FMI2_OK);
    assert_eq!(fmu.enter_init(), FMI2_OK);
    let refused = ints
        .iter()
        .any(|&(r, i)| fmu.set_integers(&[r], &[i]) != FMI2_OK)
        || reals.iter().any(|&(r, x)| fmu.set_real(r, x) != FMI2_OK)
        || fmu.exit_init() != FMI2_OK;
    assert!(refused, "accepted: {reals:?} {ints:?}");
    fmu.last_error()
}

fn init_error(reals: &[(u32, f64)], ints: &[(u32, i32)]) -> String {
    let (fmu, status) = damper(reals, ints);
    assert_eq!(status, FMI2_ERROR, "{:?}", fmu.messages());
    fmu.last_error()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Table 3.1 in numbers, independent of the code under test.
const TABLE_3_1: (f64, f64, f64, f64, f64, f64, f64, f64) =
    (797.0, 2.03e-3, 1.27e-4, 0.7, 0.7, 1.35e-5, 1.35e-5, 4.0);

/// Table 3.1 as FMU start values (the defaults are Tables 4.1, 4.2), then `extra`.
fn t31(extra: &[(u32, f64)]) -> Vec<(u32, f64)> {
    let (rho, A_p, A_r, C_d1, C_d2, a_1, a_2, _) = TABLE_3_1;
    let mut v = vec![
        (p("m"), 65.0),
        (p("k"), 4000.0),
        (p("rho"), rho),
        (p("A_p"), A_p),
        (p("A_r"), A_r),
        (p("C_d1"), C_d1),
        (p("C_d2"), C_d2),
        (p("a_1"), a_1),
        (p("a_2"), a_2),
        (p("V_a"), 2.8e-4),
    ];
    v.extend_from_slice(extra);
    v
}

/// (3.26) and (3.28) from Table 3.1.
fn c_and_ratio() -> (f64, f64) {
    let (rho, A_p, A_r, C_d1, C_d2, a_1, a_2, n) = TABLE_3_1;
    let C = rho / 2.0
        * (A_p / (n * n * C_d1 * C_d1) * (A_p / a_1).powi(2)
            + A_r / (C_d2 * C_d2) * (A_r / a_2).powi(2));
    (C, (C_d1 * n * a_1 * A_r / (C_d2 * a_2 * A_p)).powi(2))
}

#[test]
fn static_equilibrium_3_5_to_3_7_and_zero_force_at_rest_in_every_variant() {
    for p_at in [101300.0, 0.0] {
        for code in 1..=6 {
            let (fmu, status) = damper(&t31(&[(p("p_at"), p_at)]), &[(p("damper_model"), code)]);
            assert_eq!(status, FMI2_OK);
            let [X_st, p_0, V_0] = fmu.reals(&[vr::X_st, vr::p_0, vr::V_0])[..] else {
                unreachable!()
            };
            let (m, k, g, A_r, p_a, V_a, gamma) = (65.0, 4000.0, 9.81, 1.27e-4, 15e5, 2.8e-4, 1.4);
            assert!(rel(k * X_st + (p_0 - p_at) * A_r, m * g) < 1e-12, "(3.5)");
            assert!(rel(p_0, p_a * (V_a / V_0).powf(gamma)) < 1e-13, "(3.6)");
            assert!(rel(X_st, (V_a - V_0) / A_r) < 1e-13, "(3.7)");
            let at_rest =
                fmu.reals(&[vr::f, vr::f_d, vr::f_a, vr::p_12, vr::y_c, vr::y_e, vr::a_e]);
            assert_eq!(at_rest, vec![0.0; 7], "variant {code}");
            assert_eq!(fmu.reals(&[vr::p_1, vr::p_2, vr::p_3]), vec![p_0; 3]);
        }
    }
    // Table 3.1 reading: X_st = 0.1114 m.
    let fmu = variant(1);
    assert!((fmu.reals(&[vr::X_st])[0] - 0.1114).abs() < 1e-3);
    // The defaults are Tables 4.1 and 4.2, both valves alike.
    let p = TunableDamperVars::default().params;
    let (d, comp) = (&p.damper, &p.compliance);
    assert_eq!(
        [
            d.m, d.k, d.rho, d.A_p, d.A_r, d.C_d1, d.C_d2, d.a_1, d.a_2, d.gamma
        ],
        [
            365.0, 18730.0, 797.0, 2.5e-3, 3.14e-4, 0.7, 0.7, 3.14e-6, 6.28e-6, 1.4
        ]
    );
    assert_eq!(
        [d.p_at, d.p_a, d.V_a, d.n as f64, d.l, d.X_1],
        [101300.0, 15e5, 3.0e-4, 4.0, 0.4, 0.05]
    );
    let c = [
        p.compression.m_r,
        p.compression.k_r,
        p.compression.c_r,
        p.compression.a_r,
        p.compression.R_r,
        p.compression.L_r,
        p.compression.C_dr,
    ];
    let e = [
        p.extension.m_r,
        p.extension.k_r,
        p.extension.c_r,
        p.extension.a_r,
        p.extension.R_r,
        p.extension.L_r,
        p.extension.C_dr,
    ];
    assert_eq!(c, [0.056, 2000.0, 8.5, 2.0e-4, 0.0025, 0.02, 0.7]);
    assert_eq!(
        (c, p.compression.y_max, p.compression.p_12_0_set),
        (e, p.extension.y_max, p.extension.p_12_0_set)
    );
    assert_eq!(
        [comp.beta_e1, comp.beta_e2, comp.V_ro],
        [6.9e8, 6.9e8, 5e-6]
    );
}

/// One cycle of z = Z sin(omega t) through the C API (inputs set and outputs read at each
/// communication point, doStep between): forces (3.23), (3.24), (3.26), (3.31), the
/// constant ratio (3.28) and the energies of (5.16)-(5.21), (5.26)-(5.27).
#[test]
fn harmonic_motion_gives_the_thesis_forces_and_energies() {
    let (C, ratio) = c_and_ratio();
    let (_, A_p, A_r, ..) = TABLE_3_1;
    let alpha = A_p + ratio * A_r; // (3.29), (3.30)
    let Z = 0.05;
    // Onset of limiting: C (Z omega)^2 = alpha (p_12)_0 = k X_1, i.e. omega = 5.86 rad/s.
    for (code, omega) in [(1, 4.0), (1, 20.0), (2, 4.0), (2, 20.0)] {
        let fmu = variant(code);
        let [p_0, V_0, p_12_0] = fmu.reals(&[vr::p_0, vr::V_0, vr::p_12_0])[..] else {
            unreachable!()
        };
        assert!(rel(p_12_0, 4000.0 * 0.05 / alpha) < 1e-12, "(3.36)");
        let (n, period) = (20_000, 2.0 * PI / omega);
        let h = period / n as f64;
        let (mut e_d, mut e_k, mut limited) = (0.0, 0.0, false);
        for i in 0..=n {
            let t = i as f64 * h;
            let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
            assert_eq!(fmu.set_reals(&[vr::z, vr::zdot], &[z, zdot]), FMI2_OK);
            let o = fmu.reals(&[vr::f, vr::f_d, vr::f_a, vr::p_2, vr::p_3, vr::p_12]);
            let (f, f_d, f_a, p_2, p_3, p_12) = (o[0], o[1], o[2], o[3], o[4], o[5]);
            let fixed = C * zdot.abs() * zdot;
            let expected = if code == 2 && fixed.abs() > alpha * p_12_0 {
                limited = true;
                alpha * p_12_0 * zdot.signum()
            } else {
                fixed
            };
            assert!(
                (f_d - expected).abs() <= 1e-12 * expected.abs() + 1e-12,
                "t = {t}: {f_d} vs {expected}"
            );
            let gas = (p_0 - p_0 * (V_0 / (V_0 + A_r * z)).powf(1.4)) * A_r;
            assert!(
                (f_a - gas).abs() <= 1e-9 * gas.abs() + 1e-9,
                "(3.24) t = {t}"
            );
            assert!((f - f_d - f_a).abs() <= 1e-9 * f.abs() + 1e-9);
            if p_12.abs() > 1.0 {
                assert!(rel((p_3 - p_2) / p_12, ratio) < 1e-7, "(3.28) t = {t}");
            }
            let w = if i == 0 || i == n { 0.5 * h } else { h };
            e_d += w * f_d * zdot;
            e_k += w * (f_a * zdot).abs();
            if i < n {
                assert_eq!(fmu.step(t, h), FMI2_OK);
            }
        }
        assert_eq!(limited, code == 2 && omega > 5.86);
        let p = DamperParams::default();
        let closed = if code == 1 {
            let e = fixed_orifice_energy_per_cycle(&p, Z, omega).unwrap();
            assert!(
                rel(e, 8.0 / 3.0 * C * omega * omega * Z.powi(3)) < 1e-12,
                "(5.16)"
            );
            e
        } else {
            pressure_limited_energy_per_cycle(&p, Z, omega).unwrap()
        };
        assert!(
            rel(e_d, closed) < 1e-6,
            "variant {code}, omega = {omega}: {e_d} vs {closed}"
        );
        let eq = StaticEquilibrium {
            X_st: 0.0,
            p_0,
            V_0,
        };
        let e_gas = gas_spring_processed_energy(&eq, &p, Z).unwrap();
        assert!(rel(e_k, e_gas) < 1e-6, "(5.27): {e_k} vs {e_gas}");
    }
}

#[test]
fn on_off_schemes_switch_as_3_25_and_3_27() {
    let (C, _) = c_and_ratio();
    let eps = 0.3;
    for (z, zdot, xdot) in [
        (0.02f64, 0.4f64, 0.1f64),
        (0.02, -0.4, 0.1),
        (-0.02, -0.4, -0.3),
        (-0.02, 0.4, -0.3),
        (0.0, 0.4, 0.0),
    ] {
        let full = C * zdot.abs() * zdot;
        for (code, off) in [(3, z * zdot > 0.0), (4, xdot * zdot < 0.0)] {
            let fmu = variant(code);
            fmu.set_reals(&[vr::z, vr::zdot, vr::xdot], &[z, zdot, xdot]);
            let f_d = fmu.reals(&[vr::f_d])[0];
            let expected = if off { eps * full } else { full };
            assert!(
                rel(f_d, expected) < 1e-12,
                "variant {code} at {z}, {zdot}, {xdot}"
            );
        }
    }
}

#[test]
fn output_derivatives_match_finite_differences_of_the_outputs() {
    let (z, zdot, zddot) = (0.03, 0.5, -4.0);
    for (code, zdot) in [(1, zdot), (2, 0.1), (2, zdot), (3, zdot), (4, zdot)] {
        let fmu = variant(code);
        let at = |s: f64| {
            fmu.set_reals(
                &[vr::z, vr::zdot, vr::xdot],
                &[z + s * zdot, zdot + s * zddot, 0.2],
            );
            fmu.reals(&[vr::f, vr::f_d, vr::f_a])
        };
        let d = 1e-6;
        let (plus, minus) = (at(d), at(-d));
        at(0.0);
        assert_eq!(fmu.set_rates(&[vr::z, vr::zdot], &[zdot, zddot]), FMI2_OK);
        for (i, r) in [vr::f, vr::f_d, vr::f_a].into_iter().enumerate() {
            let numeric = (plus[i] - minus[i]) / (2.0 * d);
            let (st, exact) = fmu.output_derivative(r, 1);
            assert_eq!(st, FMI2_OK);
            assert!(
                (exact - numeric).abs() < 1e-5 * numeric.abs().max(1.0),
                "variant {code} vr {r}: {exact} vs {numeric}"
            );
        }
    }
}

/// omega_n of the Table 4.1 system, sqrt(k/m).
fn omega_n() -> f64 {
    (18730.0f64 / 365.0).sqrt()
}

/// Drive `fmus` in lockstep with `z = Z sin(w t)` (inputs and their derivatives set at
/// each communication point) for `cycles` periods of `n` steps; return the last cycle as
/// `(z, zdot, [f, f_d, f_a, p_12, y_c, y_e, a_e])` per FMU at the step ends.
fn drive(fmus: &[&Fmu], Z: f64, w: f64, cycles: usize, n: usize) -> Vec<Vec<(f64, f64, Vec<f64>)>> {
    let h = 2.0 * PI / w / n as f64;
    let mut out = vec![Vec::new(); fmus.len()];
    for i in 0..cycles * n {
        let t = i as f64 * h;
        let (s, c) = (w * t).sin_cos();
        for (fmu, rec) in fmus.iter().zip(&mut out) {
            assert_eq!(
                fmu.set_reals(&[vr::z, vr::zdot], &[Z * s, Z * w * c]),
                FMI2_OK
            );
            assert_eq!(
                fmu.set_rates(&[vr::z, vr::zdot], &[Z * w * c, -Z * w * w * s]),
                FMI2_OK
            );
            assert_eq!(fmu.step(t, h), FMI2_OK, "t = {t}");
            if i >= (cycles - 1) * n {
                let t1 = t + h;
                let o = [vr::f, vr::f_d, vr::f_a, vr::p_12, vr::y_c, vr::y_e, vr::a_e];
                rec.push((Z * (w * t1).sin(), Z * w * (w * t1).cos(), fmu.reals(&o)));
            }
        }
    }
    out
}

/// Closed integral of `f dz` over the recorded cycle (trapezoidal).
fn loop_energy(s: &[(f64, f64, Vec<f64>)]) -> f64 {
    (0..s.len())
        .map(|i| {
            let (a, b) = (&s[i], &s[(i + 1) % s.len()]);
            0.5 * (a.2[0] + b.2[0]) * (b.0 - a.0)
        })
        .sum()
}

fn peak(s: &[(f64, f64, Vec<f64>)], k: usize) -> f64 {
    s.iter().map(|x| x.2[k].abs()).fold(0.0, f64::max)
}

/// Variant 5 as the fluid stiffens and the spools get lighter approaches the quasi-static
/// valve characteristic: the ideal limiter (3.31) plus the "droop" `k_r s / a_r` a spring-
/// loaded spool needs to open the port by `s`; variant 6 with stiff fluid approaches the
/// fixed orifice (variant 1).
#[test]
fn higher_order_variants_approach_their_quasi_static_limits() {
    let w = 2.0 * omega_n();
    let (Z, n) = (0.05, 400);
    // (3.29), (3.30), (3.36) for Table 4.1: the ideal limit (p_12)_0.
    let (A_p, A_r, a_1, a_2): (f64, f64, f64, f64) = (2.5e-3, 3.14e-4, 3.14e-6, 6.28e-6);
    let ratio = (4.0 * a_1 * A_r / (a_2 * A_p)).powi(2); // C_d1 = C_d2
    let p_12_0 = 18730.0 * 0.05 / (A_p + ratio * A_r);
    let resolved = ReliefDamperParams::default();
    assert!(rel(resolved.compression.p_12_0, p_12_0) < 1e-12);
    let p_qs = quasi_static_p_12(&resolved.damper, &resolved.compression, Z * w);
    let droop = p_qs / p_12_0 - 1.0;
    assert!(droop > 0.05 && droop < 0.6, "droop {droop}");
    let mut errs = Vec::new();
    for (beta, mass) in [(1.0, 1.0), (10.0, 0.1)] {
        let (fmu, st) = damper_with_tolerance(
            &[
                (p("beta_e1"), 6.9e8 * beta),
                (p("beta_e2"), 6.9e8 * beta),
                (p("m_r_c"), 0.056 * mass),
                (p("m_r_e"), 0.056 * mass),
                (p("c_r_c"), 8.5 * mass.sqrt()),
                (p("c_r_e"), 8.5 * mass.sqrt()),
            ],
            &[(p("damper_model"), 5)],
            Some(1e-5),
        );
        assert_eq!(st, FMI2_OK);
        assert!(rel(fmu.reals(&[vr::p_12_0])[0], p_12_0) < 1e-12);
        let s = &drive(&[&fmu], Z, w, 2, n)[0];
        errs.push(rel(peak(s, 3), p_qs));
        assert!(peak(s, 6) > 0.0, "the valves open");
    }
    assert!(
        errs[1] < errs[0] / 10.0 && errs[1] < 2e-3,
        "approach: {errs:?}"
    );

    // Variant 6, beta_e x 100, against variant 1 at omega/omega_n = 0.5 (all of the
    // difference that is left: compliance lag and the laminar term u_t of variant 6).
    let w = 0.5 * omega_n();
    let stiff = [(p("beta_e1"), 6.9e10), (p("beta_e2"), 6.9e10)];
    let (v6, st) = damper_with_tolerance(&stiff, &[(p("damper_model"), 6)], Some(1e-5));
    assert_eq!(st, FMI2_OK);
    let (v1, _) = damper(&[], &[(p("damper_model"), 1)]);
    let r = drive(&[&v6, &v1], Z, w, 2, 200);
    let scale = peak(&r[1], 0);
    let worst = r[0]
        .iter()
        .zip(&r[1])
        .map(|(a, b)| (a.2[0] - b.2[0]).abs() / scale)
        .fold(0.0, f64::max);
    assert!(worst < 0.01, "max deviation {worst} of the {scale} N peak");
    assert!(
        r[0].iter().all(|x| x.2[4] == 0.0 && x.2[6] == 0.0),
        "valves closed"
    );
}

/// Figs. 4.6-4.8: loops at omega/omega_n = 0.5, 2, 5 for beta_e, beta_e/16, beta_e/256
/// under z = X_1 sin(omega t) (imposed here; the thesis loops are SDOF responses). At low
/// frequency compliance hardly matters; at high frequency the energy dissipated per cycle
/// falls as the bulk modulus is reduced.
#[test]
fn energy_per_cycle_falls_with_the_bulk_modulus_at_high_frequency() {
    let mut table = Vec::new();
    for r in [0.5, 2.0, 5.0] {
        let fmus: Vec<Fmu> = [1.0, 16.0, 256.0]
            .iter()
            .map(|div| {
                let b = 6.9e8 / div;
                let (f, st) = damper(
                    &[(p("beta_e1"), b), (p("beta_e2"), b)],
                    &[(p("damper_model"), 5)],
                );
                assert_eq!(st, FMI2_OK);
                f
            })
            .collect();
        let refs: Vec<&Fmu> = fmus.iter().collect();
        let e: Vec<f64> = drive(&refs, 0.05, r * omega_n(), 2, 200)
            .iter()
            .map(|s| loop_energy(s))
            .collect();
        println!("omega/omega_n = {r}: E = {e:?} J");
        assert!(e.iter().all(|&x| x > 0.0), "{e:?}");
        table.push(e);
    }
    let e05 = &table[0];
    assert!(rel(e05[1], e05[0]) < 0.1, "low frequency: {e05:?}");
    for e in &table[1..] {
        assert!(e[0] > e[1] && e[1] > e[2], "{e:?}");
    }
    assert!(
        table[2][2] < 0.7 * table[2][0],
        "considerably: {:?}",
        table[2]
    );
}

#[test]
fn halving_the_tolerance_moves_the_peak_force_by_less_than_0_1_percent() {
    let w = 2.0 * omega_n();
    let peaks: Vec<f64> = [DEFAULT_RTOL, DEFAULT_RTOL / 2.0]
        .iter()
        .map(|&tol| {
            let (f, st) = damper_with_tolerance(&[], &[(p("damper_model"), 5)], Some(tol));
            assert_eq!(st, FMI2_OK);
            peak(&drive(&[&f], 0.05, w, 2, 400)[0], 0)
        })
        .collect();
    assert!(rel(peaks[0], peaks[1]) < 1e-3, "{peaks:?}");
}

#[test]
fn zero_inputs_give_zero_dynamic_force_in_variants_5_and_6() {
    for code in [5, 6] {
        let fmu = variant(code);
        let fmu4 = damper(&[], &[(p("damper_model"), code)]).0;
        for f in [&fmu, &fmu4] {
            for i in 0..100 {
                assert_eq!(f.step(i as f64 * 1e-3, 1e-3), FMI2_OK);
            }
            let o = f.reals(&[vr::f, vr::f_d, vr::f_a, vr::p_12, vr::y_c, vr::y_e, vr::a_e]);
            assert_eq!(o, vec![0.0; 7], "variant {code}");
        }
    }
}

/// A compression stroke that collapses a small gas charge fails with fmi2Error naming the
/// cause, time and values; fmi2SetFMUstate rolls back and the run continues exactly as an
/// unbroken run. A serialized state continues bit-identically in a new instance.
#[test]
fn gas_collapse_fails_naming_the_cause_and_rollback_and_serialization_continue_exactly() {
    let small_gas = [
        (p("V_a"), 2e-5),
        (p("beta_e1"), 6.9e12),
        (p("beta_e2"), 6.9e12),
    ];
    let (fmu, st) = damper(&small_gas, &[(p("damper_model"), 5)]);
    assert_eq!(st, FMI2_OK);
    let outs = [vr::f, vr::p_1, vr::p_2, vr::p_3, vr::y_c];
    let h = 1e-3;
    let mut saved: fmi2FMUstate = std::ptr::null_mut();
    let (mut t, mut good);
    t = 0.0;
    let failed_at = loop {
        assert!(t < 2.0, "the gas never collapsed");
        assert_eq!(fmu.update_state(&mut saved), FMI2_OK);
        good = fmu.reals(&outs);
        fmu.set_reals(&[vr::z, vr::zdot], &[-0.5 * t, -0.5]);
        fmu.set_rates(&[vr::z], &[-0.5]);
        if fmu.step(t, h) != FMI2_OK {
            break t;
        }
        t += h;
    };
    // The message the logger got.
    let msg = fmu.last_error();
    assert!(
        msg.contains("gas volume collapsed")
            && msg.contains("V_3")
            && msg.contains("t = ")
            && msg.contains("p_1 =")
            && msg.contains("damper_model = 5"),
        "{msg}"
    );
    // Rollback to the last good point, then a gentler input continues.
    assert_eq!(
        fmu.step(failed_at, h),
        FMI2_ERROR,
        "no step from the Error state"
    );
    assert_eq!(fmu.set_state(saved), FMI2_OK);
    assert_eq!(fmu.reals(&outs), good);
    // Serialize, deserialize into a second instance, and run both on.
    let other = damper(&small_gas, &[(p("damper_model"), 5)]).0;
    let bytes = fmu.serialize(saved);
    let (st, s2) = other.deserialize(&bytes);
    assert_eq!(st, FMI2_OK);
    assert_eq!(other.set_state(s2), FMI2_OK);
    other.free_state(s2);
    // Continue by slowly extending away from the collapse (holding z there is not safe:
    // the last good point is just above the collapse limit and the valves keep moving).
    let (z_0, rate) = (-0.5 * failed_at, 0.5 * failed_at / (200.0 * h));
    for (which, f) in [&fmu, &other].into_iter().enumerate() {
        for k in 0..50 {
            let t = failed_at + k as f64 * h;
            f.set_reals(&[vr::z, vr::zdot], &[z_0 + rate * k as f64 * h, rate]);
            f.set_rates(&[vr::z], &[rate]);
            assert_eq!(f.step(t, h), FMI2_OK, "instance {which}, k = {k}, t = {t}");
        }
    }
    assert_eq!(
        fmu.reals(&outs),
        other.reals(&outs),
        "bit-identical continuation"
    );
    fmu.free_state(saved);
}

#[test]
fn bad_chapter_4_parameters_name_the_fmu_variable() {
    for (r, x, name) in [
        (p("m_r_e"), -1.0, "m_r_e = -1"),
        (p("C_dr_c"), 1.5, "C_dr_c = 1.5"),
        (p("beta_e2"), 0.0, "beta_e2 = 0"),
        (p("p_12_0_set_c"), -5.0, "p_12_0_set_c = -5"),
        (p("y_max_e"), 0.0, "y_max_e = 0"),
    ] {
        let msg = refusal(&[(r, x)], &[(p("damper_model"), 5)]);
        assert!(msg.contains(name), "{msg}");
    }
    // A per-valve preset moves that valve's overlap only: a higher extension preset
    // limits rebound (p_12 < 0) later than compression.
    let (fmu, st) = damper(&[(p("p_12_0_set_e"), 6e5)], &[(p("damper_model"), 5)]);
    assert_eq!(st, FMI2_OK);
    let s = &drive(&[&fmu], 0.05, 2.0 * omega_n(), 2, 400)[0];
    let p_max = s.iter().map(|x| x.2[3]).fold(f64::MIN, f64::max);
    let p_min = s.iter().map(|x| x.2[3]).fold(f64::MAX, f64::min);
    assert!(-p_min > 1.2 * p_max, "p_12 in [{p_min}, {p_max}]");
}

#[test]
fn bad_parameters_fail_initialization_naming_the_cause() {
    for (r, x, name) in [
        (p("nu"), 0.0, "nu"),
        (p("nu"), -1.0, "nu"),
        (p("A_p"), 0.0, "A_p"),
        (p("A_r"), -1e-4, "A_r"),
        (p("a_1"), 0.0, "a_1"),
        (p("a_2"), -1.0, "a_2"),
        (p("V_a"), 0.0, "V_a"),
        (p("epsilon"), 1.5, "epsilon"),
        (p("C_d1"), 1.2, "C_d1"),
    ] {
        let msg = refusal(&[(r, x)], &[]);
        assert!(msg.contains(&format!("{name} = {x}")), "{msg}");
    }
    let msg = refusal(&[], &[(p("n"), 0)]);
    assert!(msg.contains("n = 0"), "{msg}");
    // An initial input beyond the gas collapse fails at initialization too.
    let msg = init_error(&[(vr::z, -2.5)], &[]);
    assert!(
        msg.contains("t = 0") && msg.contains("z = -2.5") && msg.contains("collapsed"),
        "{msg}"
    );
}

/// z <= -V_0/A_r (about -2.09 m) collapses the gas: an error naming time and values, and
/// the FMU stays at its last good state, to which fmi2SetFMUstate returns.
#[test]
fn gas_collapse_fails_with_time_and_values_and_the_state_rolls_back() {
    let (fmu, status) = damper(&[], &[(p("damper_model"), 1)]);
    assert_eq!(status, FMI2_OK);
    assert_eq!(fmu.step(0.0, 0.01), FMI2_OK);
    assert_eq!(fmu.set_real(vr::z, -2.2), FMI2_OK);
    assert_eq!(fmu.get_real(vr::f).0, FMI2_ERROR);
    let msg = fmu.last_error();
    assert!(
        msg.contains("t = 0.01")
            && msg.contains("z = -2.2 m")
            && msg.contains("V_3")
            && msg.contains("collapsed"),
        "{msg}"
    );

    let (z_1, zdot_1) = (0.03, 0.2);
    for bad in ["input", "derivative"] {
        let fmu = variant(1);
        fmu.set_reals(&[vr::z, vr::zdot], &[z_1, zdot_1]);
        assert_eq!(fmu.step(0.0, 0.01), FMI2_OK);
        let good = fmu.reals(&[vr::f, vr::f_d, vr::f_a, vr::p_3]);
        let saved = fmu.get_state();
        if bad == "input" {
            fmu.set_reals(&[vr::z], &[-2.2]);
        } else {
            // z reaches -2.97 m at the end of the step.
            assert_eq!(fmu.set_rates(&[vr::z], &[-300.0]), FMI2_OK);
        }
        assert_eq!(fmu.step(0.01, 0.01), FMI2_ERROR, "{bad}");
        assert!(fmu.last_error().contains("collapsed"), "{bad}");
        assert_eq!(
            fmu.step(0.01, 0.01),
            FMI2_ERROR,
            "no step from the Error state"
        );
        assert_eq!(fmu.set_state(saved), FMI2_OK);
        assert_eq!(fmu.reals(&[vr::f, vr::f_d, vr::f_a, vr::p_3]), good);
        assert_eq!(fmu.reals(&[vr::z, vr::zdot]), vec![z_1, zdot_1]);
        assert_eq!(fmu.last_successful_time(), (FMI2_OK, 0.01));
        assert_eq!(fmu.step(0.01, 0.01), FMI2_OK);
        fmu.set_reals(&[vr::z], &[-0.1]);
        assert_eq!(fmu.step(0.02, 0.01), FMI2_OK);
        assert!(
            fmu.reals(&[vr::f_a])[0] < 0.0,
            "compression: the gas pushes"
        );
        fmu.free_state(saved);
    }
}

#[test]
fn model_description_declares_the_interface() {
    let xml =
        suspension::description::model_description::<D>(suspension::description::Fmi::V2).unwrap();
    let index = |name: &str| {
        TunableDamperVars::vars()
            .iter()
            .position(|v| v.name == name)
            .unwrap()
            + 1
    };
    let (z, zdot, xdot) = (index("z"), index("zdot"), index("xdot"));
    assert!(xml.contains(&format!(
        "<Unknown index=\"{}\" dependencies=\"{z} {zdot} {xdot}\"",
        index("f")
    )));
    assert!(xml.contains(&format!(
        "<Unknown index=\"{}\" dependencies=\"{z}\"",
        index("f_a")
    )));
    assert!(xml.contains(&format!(
        "<Unknown index=\"{}\" dependencies=\"\"",
        index("y_c")
    )));
    assert_eq!(DamperVariant::TYPE.items.len(), 6);
    for name in ["X_st", "p_0", "V_0", "p_12_0"] {
        let v = &TunableDamperVars::vars()[index(name) - 1];
        assert_eq!(v.causality, Causality::CalculatedParameter);
    }
    // The checked-in copy (written by `cargo xtask descriptions`) is current.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/TunableDamper.xml"
    );
    assert_eq!(
        std::fs::read_to_string(path).unwrap(),
        xml,
        "run `cargo xtask descriptions`"
    );
}
