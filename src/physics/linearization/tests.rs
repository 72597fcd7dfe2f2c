//! Tests of the harmonic linearization against independent truths: the closed-form quarter-car
//! transfer function, the single-input response for the zero / explicit delay, the fixed-point
//! property (5.31) recomputed from the recorded amplitudes, and initial-guess independence.
#![allow(non_snake_case)]

use std::f64::consts::TAU;

use super::cases::*;
use super::*;
use crate::model::{Model, VarStore};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Closed-form quarter car with a viscous suspension damper `c` and tire `k_t`, `c_t`:
/// `(m_s s^2 + a) X_s = a X_u`, `(m_u s^2 + a + b) X_u = a X_s + b X_r`, `a = k_s + c s`,
/// `b = k_t + c_t s`, `s = i omega`; returns `(X_s, X_u)` per unit road.
fn quarter_car_closed_form(p: &QuarterCarParams, c: f64, k_t: f64, c_t: f64, f: f64) -> (C64, C64) {
    let s = C64::new(0.0, TAU * f);
    let a = s * c + p.k_s;
    let b = s * c_t + k_t;
    let (ms, mu) = (s * s * p.m_s + a, s * s * p.m_u + a + b);
    let det = ms * mu - a * a;
    (a * b / det, ms * b / det)
}

#[test]
fn viscous_quarter_car_equals_the_closed_form_psd() {
    let body = QuarterCarParams::default();
    let (c, k_t, c_t) = (1500.0, 160_000.0, 250.0);
    let vehicle = Vehicle::QuarterCar {
        body: body.clone(),
        damper: DamperSite {
            law: DamperLaw::Viscous { c },
            params: DamperParams::default(),
            gas_spring: false,
        },
        tire: TireParams {
            k_t,
            c_t,
            ..Default::default()
        },
    };
    let (road, _) = table_5_3();
    let grid = FrequencyGrid::log_bands(0.3, 40.0, 300).unwrap();
    let r = linearized_psd(&vehicle, &road, &grid, &LinearizationOptions::default()).unwrap();
    assert!(r.converged.iter().all(|c| *c));
    for (j, &f) in grid.f.iter().enumerate() {
        let (Xs, Xu) = quarter_car_closed_form(&body, c, k_t, c_t, f);
        let (w, s) = (TAU * f, road.psd(f));
        let Xr = C64::new(1.0, 0.0);
        let f_t = (Xu - Xr) * C64::new(k_t, w * c_t);
        for (name, h) in [
            ("x_s", Xs),
            ("x_u", Xu),
            ("xdot_s", Xs * C64::new(0.0, w)),
            ("xddot_s", Xs * -w * w),
            ("xddot_u", Xu * -w * w),
            ("z", Xs - Xu),
            ("zdot", (Xs - Xu) * C64::new(0.0, w)),
            ("f_s", (Xs - Xu) * C64::new(0.0, w * c)),
            ("f_t", f_t),
        ] {
            let got = r.psd(name).unwrap()[j];
            assert!(
                rel(got, h.norm_sqr() * s) < 1e-9,
                "{name} at {f} Hz: {got} vs {}",
                h.norm_sqr() * s
            );
        }
    }
    // The band RMS holds each grid value over its band.
    let rms = r.band_rms("xddot_s", 0.3, 40.0).unwrap();
    let direct: f64 = (0..grid.f.len())
        .map(|j| r.psd("xddot_s").unwrap()[j] * (grid.edges[j + 1] - grid.edges[j]))
        .sum();
    assert!(rel(rms * rms, direct) < 1e-12);
    let half = r.band_rms("xddot_s", 0.3, grid.edges[150]).unwrap();
    let first: f64 = (0..150)
        .map(|j| r.psd("xddot_s").unwrap()[j] * (grid.edges[j + 1] - grid.edges[j]))
        .sum();
    assert!(rel(half * half, first) < 1e-12);
    assert!(r.band_rms("nonexistent", 1.0, 2.0).is_none());
}

/// The body's own viscous damper `c_s` and a viscous damper site are the same linear system.
#[test]
fn body_damper_and_viscous_site_agree() {
    let (road, grid) = table_5_3();
    let site = |c| DamperSite {
        law: DamperLaw::Viscous { c },
        params: DamperParams::default(),
        gas_spring: false,
    };
    let a = pitch_plane(site(2000.0), site(1500.0));
    let b = Vehicle::PitchPlane {
        body: PitchPlaneParams {
            c_s1: 2000.0,
            c_s2: 1500.0,
            ..Default::default()
        },
        front: site(0.0),
        rear: site(0.0),
        tire_f: TireParams::in_plane_table_5_2(),
        tire_r: TireParams::in_plane_table_5_2(),
    };
    let o = LinearizationOptions::default();
    let (ra, rb) = (
        linearized_psd(&a, &road, &grid, &o).unwrap(),
        linearized_psd(&b, &road, &grid, &o).unwrap(),
    );
    for name in [
        "xddot_s",
        "thetaddot_p",
        "xddot_1",
        "xddot_2",
        "z_1",
        "z_2",
        "f_t1",
        "f_t2",
    ] {
        for (x, y) in ra.psd(name).unwrap().iter().zip(rb.psd(name).unwrap()) {
            assert!(rel(*x, *y) < 1e-9, "{name}: {x} vs {y}");
        }
    }
}

/// (5.32) with (5.38): zero delay is the single road driving both tires; a delay `tau` is
/// the single road with the rear response delayed, `|H_1 + H_2 e^(-i omega tau)|^2 s`.
#[test]
fn cross_spectrum_reduces_to_the_single_input_case() {
    let (road, grid) = table_5_3();
    let vehicle = table_5_2(DamperVariant::IdealPressureLimited, 1.0, 1.0);
    let names = vehicle.output_names();
    for tau in [0.0, road.tau] {
        let road = RoadInput { tau, ..road };
        let r = linearized_psd(&vehicle, &road, &grid, &LinearizationOptions::default()).unwrap();
        for j in (0..grid.f.len()).step_by(37) {
            let f = grid.f[j];
            let coefficients: Vec<Coefficients> = r
                .sites
                .iter()
                .map(|s| Coefficients {
                    c_eq: s.c_eq[j],
                    k_eq: s.k_eq[j],
                })
                .collect();
            let H = vehicle.frequency_response(&coefficients, f).unwrap();
            let delay = C64::from_polar(1.0, -TAU * f * tau);
            for (k, name) in names.iter().enumerate() {
                let single = (H[(k, 0)] + H[(k, 1)] * delay).norm_sqr() * road.psd(f);
                let got = r.psd(name).unwrap()[j];
                assert!(
                    (got - single).abs() <= 1e-9 * single.max(1e-300),
                    "tau = {tau}, {name} at {f} Hz: {got} vs {single}"
                );
            }
        }
    }
}

/// Every frequency of the Table 5.2 / 5.3 cases converges; at convergence the recorded
/// coefficients are those (5.17), (5.22), (5.28) give at the recorded amplitudes, and those
/// amplitudes are the response of the vehicle with these coefficients ((5.31) = 0, checked
/// without the solver); where other starts converge they reach the same coefficients (one
/// stall, named below, is reported as non-convergence).
#[test]
fn iteration_converges_for_every_frequency_and_any_initial_guess() {
    let (road, grid) = table_5_3();
    let cases = [
        (DamperVariant::FixedOrifice, 1.0, 1.0),
        (DamperVariant::IdealPressureLimited, 0.7, 0.7),
        (DamperVariant::IdealPressureLimited, 1.0, 1.0),
        (DamperVariant::IdealPressureLimited, 1.3, 1.3),
        (DamperVariant::IdealPressureLimited, 1.0, 0.7),
    ];
    for ((model, nu_f, nu_r), band_octaves) in cases.into_iter().flat_map(|c| [(c, 1.0), (c, 0.0)])
    {
        let vehicle = table_5_2(model, nu_f, nu_r);
        let options = LinearizationOptions {
            band_octaves,
            ..Default::default()
        };
        let base = linearized_psd(&vehicle, &road, &grid, &options).unwrap();
        assert!(
            base.non_converged().is_empty(),
            "{model:?} nu = {nu_f}/{nu_r}: no convergence at {:?} Hz",
            base.non_converged()
        );
        let sites = vehicle.sites();
        for j in (0..grid.f.len()).step_by(53) {
            let f = grid.f[j];
            let mut coefficients = vec![];
            for (i, (_, site)) in sites.iter().enumerate() {
                let rec = &base.sites[i];
                let c = site.coefficients(rec.Z[j], TAU * f).unwrap();
                assert!(rel(c.c_eq, rec.c_eq[j]) < 1e-8 && rel(c.k_eq, rec.k_eq[j]) < 1e-8);
                coefficients.push(c);
            }
            let H = vehicle.frequency_response(&coefficients, f).unwrap();
            let delay = C64::from_polar(1.0, -TAU * f * road.tau);
            for (i, z) in ["z_1", "z_2"].iter().enumerate() {
                let k = vehicle.output_names().iter().position(|n| n == z).unwrap();
                let Z = base.X_1[j] * (H[(k, 0)] + H[(k, 1)] * delay).norm();
                assert!(rel(Z, base.sites[i].Z[j]) < 1e-8, "{z} at {f} Hz");
            }
        }
        for (initial, c, k) in [
            (InitialGuess::RoadAmplitude, 0.0, 0.0),
            (InitialGuess::Given, 1.0, 0.0),
            (InitialGuess::Given, 1e5, 1e6),
        ] {
            let o = LinearizationOptions {
                initial,
                initial_c: c,
                initial_k: k,
                ..options.clone()
            };
            let other = linearized_psd(&vehicle, &road, &grid, &o).unwrap();
            let failed: Vec<(f64, f64, u32)> = (0..grid.f.len())
                .filter(|j| !other.converged[*j])
                .map(|j| (grid.f[j], other.error[j], other.iterations[j]))
                .collect();
            // The fixed orifice converges from every start. The pressure-limited damper with
            // the one-octave band has, near the body resonance
            // (1.04-1.33 Hz), a fold of the error (5.31) in which Newton started at
            // Z = X_1 or c = 1 N s/m stalls (error 6-25 %): reported as not converged.
            let allowed = model == DamperVariant::IdealPressureLimited
                && band_octaves == 1.0
                && initial != InitialGuess::Continuation
                && failed.iter().all(|(f, _, _)| (1.0..1.4).contains(f));
            assert!(
                failed.is_empty() || allowed,
                "{model:?} nu {nu_f}/{nu_r} band {band_octaves} {initial:?} c = {c}: (f, error, iterations) {failed:?}"
            );
            for (a, b) in base.sites.iter().zip(&other.sites) {
                for j in (0..grid.f.len()).filter(|j| other.converged[*j]) {
                    assert!(
                        rel(a.c_eq[j], b.c_eq[j]) < 1e-7,
                        "{model:?} nu {nu_f}/{nu_r} {initial:?} c = {c} at {} Hz: {} vs {}",
                        grid.f[j],
                        a.c_eq[j],
                        b.c_eq[j]
                    );
                    assert!(rel(a.k_eq[j], b.k_eq[j]) < 1e-7);
                }
            }
        }
    }
}

/// The output names are the body FMUs' variables.
#[test]
fn output_names_are_body_fmu_variables() {
    let (road, grid) = table_5_3();
    let pp = table_5_2(DamperVariant::FixedOrifice, 1.0, 1.0);
    // The iteration's deflections take the second-order path (checked against the full
    // state-space response by the fixed-point tests).
    assert!(
        super::response::LinearModel::new(&pp)
            .unwrap()
            .has_second_order()
    );
    for name in pp.output_names() {
        assert!(
            <crate::components::PitchPlaneBody as Model>::Vars::vr_of(name).is_some(),
            "{name}"
        );
    }
    let qc = Vehicle::QuarterCar {
        body: QuarterCarParams::default(),
        damper: DamperSite::from_tunable(&TunableDamperParams::default()).unwrap(),
        tire: TireParams::default(),
    };
    for name in qc.output_names() {
        assert!(
            <crate::components::QuarterCarBody as Model>::Vars::vr_of(name).is_some(),
            "{name}"
        );
    }
    assert!(
        super::response::LinearModel::new(&qc)
            .unwrap()
            .has_second_order()
    );
    let r = linearized_psd(
        &qc,
        &RoadInput { tau: 0.0, ..road },
        &grid,
        &LinearizationOptions::default(),
    )
    .unwrap();
    assert!(r.non_converged().is_empty());
    assert_eq!(r.outputs.len(), qc.output_names().len());
}

#[test]
fn unsupported_dampers_and_roads_are_refused_with_the_reason() {
    for model in [
        DamperVariant::OnOffI,
        DamperVariant::OnOffII,
        DamperVariant::HigherOrderTunable,
        DamperVariant::HigherOrderFixedOrifice,
    ] {
        let e = DamperSite::from_tunable(&tunable(true, model, 1.0)).unwrap_err();
        assert!(e.0.starts_with("damper_model = "), "{e}");
    }
    let mut p = tunable(true, DamperVariant::FixedOrifice, 1.0);
    p.damper.u_t = 0.1;
    assert!(
        DamperSite::from_tunable(&p)
            .unwrap_err()
            .0
            .starts_with("u_t")
    );
    let flat = RoadParams::default();
    let e = RoadInput::from_road_params(&flat, None).unwrap_err();
    assert!(e.0.contains("random"), "{e}");
    let front = RoadParams {
        road: RoadKind::Random,
        ..Default::default()
    };
    let rear = RoadParams {
        v: 10.0,
        ..front.clone()
    };
    assert!(
        RoadInput::from_road_params(&front, Some(&rear))
            .unwrap_err()
            .0
            .starts_with("v:")
    );
    assert!(FrequencyGrid::log_bands(2.0, 1.0, 10).is_err());
}

/// The total-RMS rule: one global fixed point. At convergence the amplitudes are `psi`
/// times the RMS values that the recorded PSDs give over the grid (each grid value weighted
/// by its band's road variance, i.e. the variance of the TireRoad-synthesized response), and
/// the coefficients are (5.17)/(5.22), (5.28) at those amplitudes.
#[test]
fn total_rms_rule_is_a_fixed_point_of_the_whole_response() {
    let (road, grid) = table_5_3();
    let o = LinearizationOptions {
        amplitude: AmplitudeRule::TotalRms,
        ..Default::default()
    };
    for model in [
        DamperVariant::FixedOrifice,
        DamperVariant::IdealPressureLimited,
    ] {
        let vehicle = table_5_2(model, 1.0, 1.0);
        let r = linearized_psd(&vehicle, &road, &grid, &o).unwrap();
        assert!(r.non_converged().is_empty(), "{model:?}");
        let sites = vehicle.sites();
        for (i, (z, zdot)) in [("z_1", "zdot_1"), ("z_2", "zdot_2")].iter().enumerate() {
            let sigma = |name: &str| {
                let psd = r.psd(name).unwrap();
                (0..grid.f.len())
                    .map(|j| {
                        psd[j] / r.road_psd[j]
                            * road.band_variance(grid.edges[j], grid.edges[j + 1])
                    })
                    .sum::<f64>()
                    .sqrt()
            };
            let (s_z, s_zdot) = (sigma(z), sigma(zdot));
            for j in (0..grid.f.len()).step_by(41) {
                let omega = TAU * grid.f[j];
                let c = sites[i]
                    .1
                    .coefficients(o.psi * s_zdot / omega, omega)
                    .unwrap();
                let k = sites[i].1.coefficients(o.psi * s_z, omega).unwrap();
                assert!(
                    rel(r.sites[i].c_eq[j], c.c_eq) < 1e-7,
                    "{model:?} {zdot} at {} Hz: {} vs {}",
                    grid.f[j],
                    r.sites[i].c_eq[j],
                    c.c_eq
                );
                assert!(rel(r.sites[i].k_eq[j], k.k_eq) < 1e-7);
            }
        }
    }
}
