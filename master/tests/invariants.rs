//! Invariants the thesis states, checked on the coupled example systems:
//! - the tunable damper behaves like the fixed orifice while its valves stay closed (3.31);
//! - the on-off dampers make the acceleration jump at switching, the tunable damper keeps
//!   it continuous (section 3.7: "the jerk ... can be eliminated");
//! - interconnection reduces the steady roll angle against independent struts, and the
//!   tuning valves leave it unchanged (section 6.7.1, Figs. 6.8-6.12).
//!
//! Needs the FMUs of `cargo xtask fmus` (`cosim::system::workspace_fmu_dir`).

use std::path::PathBuf;

use cosim::{RunOptions, Study, System};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn column(sys: &System, opts: &RunOptions, name: &str) -> Vec<f64> {
    let (rec, res) = sys.run(opts);
    res.unwrap_or_else(|e| panic!("{e}"));
    rec.unwrap().column(name).unwrap()
}

fn set(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

#[test]
fn tunable_damper_with_closed_valves_is_the_fixed_orifice() {
    let sys = System::load(root().join("examples/quarter_car_bump.json")).unwrap();
    let run = |pairs: &[(&str, &str)]| {
        column(
            &sys,
            &RunOptions {
                set: set(pairs),
                stop: Some(1.0),
                ..RunOptions::default()
            },
            "body.x_s",
        )
    };
    let fixed = run(&[("damper.damper_model", "1")]);
    // A limiting pressure no pressure drop reaches: the valves never open.
    let closed = run(&[("damper.damper_model", "2"), ("damper.p_12_0_set", "1e9")]);
    let tuned = run(&[("damper.damper_model", "2")]);
    let peak = fixed.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    assert!(
        diff(&fixed, &closed) <= 1e-12 * peak,
        "{}",
        diff(&fixed, &closed)
    );
    // ... and with the tuning rule the valves do open on the bump (not a vacuous test).
    assert!(diff(&fixed, &tuned) > 0.1 * peak);
}

/// Largest |xddot(t + h) - xddot(t)| / h over the steady state at `f` Hz.
fn max_jerk(sys: &System, model: &str, f: &str, h: f64) -> f64 {
    let opts = RunOptions {
        set: set(&[("damper.damper_model", model), ("road.f_exc", f)]),
        stop: Some(4.0),
        step: Some(h),
        ..RunOptions::default()
    };
    let a = column(sys, &opts, "body.xddot");
    let skip = (2.0 / h) as usize;
    a[skip..]
        .windows(2)
        .fold(0.0f64, |m, w| m.max((w[1] - w[0]).abs() / h))
}

#[test]
fn on_off_dampers_jerk_and_the_tunable_damper_does_not() {
    let sys = System::load(root().join("examples/sdof_damper.json")).unwrap();
    // omega/omega_n = 1 (1.2485 Hz) and 3. The thesis (Figs. 3.8-3.11): both on-off
    // schemes jump at resonance; at omega/omega_n = 3 scheme I does not (its displacement
    // drifts and z no longer changes sign), scheme II does; the tunable damper never does.
    let cases = [
        ("2", "1.2485", false),
        ("2", "3.7455", false),
        ("3", "1.2485", true),
        ("3", "3.7455", false),
        ("4", "1.2485", true),
        ("4", "3.7455", true),
    ];
    for (model, f, jumps) in cases {
        let (j1, j2) = (
            max_jerk(&sys, model, f, 2e-4),
            max_jerk(&sys, model, f, 1e-4),
        );
        // A jump of the acceleration gives a difference quotient that doubles when the
        // step halves; a continuous acceleration gives one that converges.
        let ratio = j2 / j1;
        if jumps {
            assert!(ratio > 1.7, "model {model} at {f} Hz: jerk {j1} -> {j2}");
        } else {
            assert!(ratio < 1.2, "model {model} at {f} Hz: jerk {j1} -> {j2}");
        }
    }
}

#[test]
fn interconnection_stiffens_roll_and_the_tuning_valves_leave_the_steady_roll_unchanged() {
    let study = Study::load(root().join("examples/studies/fig6_8_roll_steady_turn.json"))
        .unwrap_or_else(|e| panic!("{e}"));
    let r = study.run(None, true).unwrap();
    assert_eq!(r.failures(), 0);
    let phi = r.column("phi_s_steady").unwrap();
    // Runs: a_lat = 0.5, 1.0 (slow) x suspension_model 1..4 (fast).
    for (k, a_lat) in [0.5, 1.0].iter().enumerate() {
        let p = &phi[4 * k..4 * k + 4];
        assert!(
            p[1] < 0.5 * p[0],
            "a_lat {a_lat}: independent {} interconnected {}",
            p[0],
            p[1]
        );
        for (m, q) in p.iter().enumerate().skip(2) {
            assert!(
                (q / p[1] - 1.0).abs() < 0.02,
                "a_lat {a_lat}: model {} steady roll {q} vs interconnected {}",
                m + 1,
                p[1]
            );
        }
    }
    // The thesis's steady roll angles of the interconnected suspension: 0.6e-2 rad at
    // 0.5 m/s2 and 1.1e-2 rad at 1.0 m/s2 (section 6.7.1), to the two digits it gives.
    assert!((phi[1] - 0.6e-2).abs() < 0.05e-2, "{}", phi[1]);
    assert!((phi[5] - 1.1e-2).abs() < 0.1e-2, "{}", phi[5]);
}
