//! Coupled systems against independent truths: the analytic steady state of a
//! base-excited SDOF, an RK4 solution of the linear quarter car (convergence order of
//! the coupling), the algebraic-loop equation itself, and the errors of bad files.
//! Needs the FMUs of `cargo xtask fmus` (`cosim::system::workspace_fmu_dir`).

use std::f64::consts::PI;
use std::path::PathBuf;

use cosim::{Recorder, RunOptions, System, SystemFile};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn load_str(json: &str) -> Result<System, cosim::Error> {
    System::new(SystemFile::parse(json)?, root())
}

fn run(sys: &System, opts: &RunOptions) -> Recorder {
    let (rec, res) = sys.run(opts);
    res.unwrap_or_else(|e| panic!("{e}"));
    rec.unwrap()
}

fn col(r: &Recorder, h: &str) -> Vec<f64> {
    r.column(h)
        .unwrap_or_else(|| panic!("no column {h} in {:?}", r.headers()))
}

#[test]
fn sdof_base_excited_matches_the_analytic_steady_state() {
    let sys = System::load(root().join("examples/sdof_base_excited.json")).unwrap();
    let r = run(&sys, &RunOptions::default());
    let (t, x) = (col(&r, "time"), col(&r, "body.x"));
    // |X/Y| = sqrt(k^2 + (c w)^2) / sqrt((k - m w^2)^2 + (c w)^2), from the file's values.
    let (m, k, c, y, w) = (65.0, 4000.0, 200.0, 0.01, 2.0 * PI * 2.0);
    let expected =
        y * (k * k + (c * w) * (c * w)).sqrt() / ((k - m * w * w).powi(2) + (c * w).powi(2)).sqrt();
    let amp = t
        .iter()
        .zip(&x)
        .filter(|(t, _)| **t > 15.0)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max);
    assert!((amp / expected - 1.0).abs() < 1e-3, "{amp} vs {expected}");
}

/// Linear quarter car (QuarterCarBody with c_s, TireRoad harmonic) by RK4 at a fine step:
/// x_s at t = 1 s.
fn quarter_car_reference() -> f64 {
    let (ms, mu, ks, cs, kt, y, w) = (240.0, 36.0, 16000.0, 1000.0, 160000.0, 0.01, 2.0 * PI * 2.0);
    let f = |t: f64, s: [f64; 4]| {
        let (z, zd) = (s[0] - s[2], s[1] - s[3]);
        let ft = kt * (s[2] - y * (w * t).sin());
        [
            s[1],
            -(ks * z + cs * zd) / ms,
            s[3],
            (ks * z + cs * zd - ft) / mu,
        ]
    };
    let (mut s, h) = ([0.0; 4], 1e-5);
    for i in 0..100_000 {
        let t = i as f64 * h;
        let add = |a: [f64; 4], b: [f64; 4], c: f64| std::array::from_fn(|j| a[j] + c * b[j]);
        let k1 = f(t, s);
        let k2 = f(t + h / 2.0, add(s, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(s, k2, h / 2.0));
        let k4 = f(t + h, add(s, k3, h));
        s = std::array::from_fn(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    s[0]
}

fn quarter_car(extrapolation: u8) -> System {
    quarter_car_with(extrapolation, "")
}

fn quarter_car_with(extrapolation: u8, extra: &str) -> System {
    load_str(&format!(
        r#"{{ "components": [
          {{ "name": "body", "fmu": "QuarterCarBody", "parameters": {{ "c_s": 1000 }} }},
          {{ "name": "tire", "fmu": "TireRoad",
             "parameters": {{ "road": 2, "X_1": 0.01, "f_exc": 2, "c_t": 0, "k_t": 160000 }} }} ],
        "connections": [
          {{ "from": "body.x_u", "to": "tire.x_u" }}, {{ "from": "body.xdot_u", "to": "tire.xdot_u" }},
          {{ "from": "tire.f", "to": "body.f_t" }} ],
        "experiment": {{ "stop": 1, "step": 1e-3, "extrapolation": {extrapolation}{extra} }},
        "recording": {{ "variables": [ "body.x_s" ] }} }}"#
    ))
    .unwrap()
}

#[test]
fn quarter_car_error_falls_at_the_order_of_the_extrapolation() {
    let reference = quarter_car_reference();
    for (order, lo, hi) in [(0u8, 1.7, 2.4), (1, 3.2, 5.0)] {
        let sys = quarter_car(order);
        let err: Vec<f64> = [2e-3, 1e-3, 5e-4]
            .iter()
            .map(|&h| {
                let r = run(
                    &sys,
                    &RunOptions {
                        step: Some(h),
                        ..Default::default()
                    },
                );
                (col(&r, "body.x_s").last().unwrap() - reference).abs()
            })
            .collect();
        for w in err.windows(2) {
            let ratio = w[0] / w[1];
            assert!((lo..hi).contains(&ratio), "order {order}: errors {err:?}");
        }
    }
}

#[test]
fn same_system_gives_a_byte_identical_csv() {
    let sys = System::load(root().join("examples/quarter_car_bump.json")).unwrap();
    let opts = RunOptions {
        stop: Some(0.3),
        ..Default::default()
    };
    let csv = |r: Recorder| {
        let mut v = Vec::new();
        r.write_csv(&mut v).unwrap();
        v
    };
    let a = csv(run(&sys, &opts));
    assert_eq!(a, csv(run(&sys, &opts)));
    assert!(a.len() > 100_000);
}

#[test]
fn a_failing_component_stops_the_run_and_keeps_the_rows() {
    // A gain of 1000 on the damper's stroke input drives it past its gas volume.
    let text = std::fs::read_to_string(root().join("examples/quarter_car_bump.json")).unwrap();
    let text = text.replace(
        r#"{ "from": "body.z", "to": "damper.z" }"#,
        r#"{ "from": "body.z", "to": "damper.z", "factor": 1000 }"#,
    );
    let sys = load_str(&text).unwrap();
    let (rec, res) = sys.run(&RunOptions::default());
    let e = res.unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.component, "damper");
    assert!(
        msg.contains("fmi2DoStep") && msg.contains("collapsed"),
        "{msg}"
    );
    let rec = rec.unwrap();
    let t = col(&rec, "time");
    let t_fail = e.time.unwrap();
    assert!(t_fail > 0.0 && t_fail < 2.0);
    assert_eq!(*t.last().unwrap(), t_fail); // every row up to the failing step
    assert_eq!(t.len(), (t_fail / 1e-4).round() as usize + 1);
}

const LOOP: &str = r#"{
  "components": [
    { "name": "act", "fmu": "EmActuator", "parameters": { "control_mode": 2 } },
    { "name": "body", "fmu": "SdofBody" },
    { "name": "road", "fmu": "TireRoad", "parameters": { "road": 2 } } ],
  "connections": [
    { "from": "act.f", "to": "body.f_1" }, { "from": "body.x", "to": "act.x" },
    { "from": "body.xdot", "to": "act.xdot" }, { "from": "body.xddot", "to": "act.xddot" },
    { "from": "body.z", "to": "act.z" }, { "from": "body.zdot", "to": "act.zdot" },
    { "from": "body.zddot", "to": "act.zddot" }, { "from": "road.x_r", "to": "body.x_1" },
    { "from": "road.xdot_r", "to": "body.xdot_1" }, { "from": "road.xddot_r", "to": "body.xddot_1" } ],
  "experiment": { "stop": 0.5, "step": 1e-3, "algebraic_loops": { "method": "METHOD" } },
  "recording": { "variables": [ "body.xddot", "act.xddot", "act.f", "body.f_1" ] } }"#;

#[test]
fn algebraic_loop_is_solved_or_reported() {
    for method in ["newton", "fixed-point"] {
        let sys = load_str(&LOOP.replace("METHOD", method)).unwrap();
        let (rec, res) = sys.run(&RunOptions::default());
        let rec = rec.unwrap();
        match res {
            Ok(stats) => {
                assert!(stats.loop_iterations > 0);
                // The loop equation holds at every recorded point.
                let (a, b) = (col(&rec, "body.xddot"), col(&rec, "act.xddot"));
                let dev = a
                    .iter()
                    .zip(&b)
                    .map(|(a, b)| (a - b).abs() / (1.0 + a.abs()));
                assert!(dev.fold(0.0, f64::max) < 1e-8, "{method}");
                assert!(col(&rec, "body.xddot").iter().any(|x| x.abs() > 0.1));
            }
            // The fixed point may diverge for a strong feedback gain: then it must say so.
            Err(e) => assert!(e.to_string().contains("algebraic loop"), "{e}"),
        }
    }
    let one = LOOP.replace("METHOD", "fixed-point").replace(
        r#""method": "fixed-point""#,
        r#""method": "fixed-point", "max_iterations": 1"#,
    );
    let e = load_str(&one)
        .unwrap()
        .run(&RunOptions::default())
        .1
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("no convergence after 1 iterations") && msg.contains("act.xddot"),
        "{msg}"
    );
}

#[test]
fn malformed_systems_are_rejected_naming_the_problem() {
    let qc = std::fs::read_to_string(root().join("examples/quarter_car_bump.json")).unwrap();
    let cases = [
        (
            qc.replace(r#""to": "damper.z""#, r#""to": "dampr.z""#),
            "$.connections[0].to: \"dampr.z\": unknown component \"dampr\"",
        ),
        (
            qc.replace(r#""to": "damper.z""#, r#""to": "damper.zz""#),
            "$.connections[0].to: \"damper.zz\": damper (TunableDamper) has no variable named \"zz\"",
        ),
        (
            qc.replace(r#""step": 1e-4"#, r#""step": -1e-4"#),
            "$.experiment.step: -0.0001: must be positive",
        ),
        (
            qc.replace(r#""from": "body.z","#, r#""from": "tire.contact","#),
            "$.connections[0].from: type mismatch: tire.contact is Boolean, damper.z is Real",
        ),
        (
            qc.replace(r#""from": "body.z","#, r#""from": "body.f_t","#),
            "not an output",
        ),
        (
            qc.replace(r#""stop": 2"#, r#""stop": 2, "stpo": 3"#),
            "$.experiment.stpo: unknown field `stpo`",
        ),
        (
            qc.replace(r#""algorithm": "gauss-seidel""#, r#""algorithm": "gauss""#),
            "$.experiment.algorithm: unknown variant `gauss`",
        ),
        (
            qc.replace(r#""k_s": 16000"#, r#""k_q": 16000"#),
            "$.components[0].parameters.k_q",
        ),
        (
            qc.replace(r#""to": "body.f_t""#, r#""to": "body.f_s""#),
            "body.f_s is already driven by $.connections[3]",
        ),
        (
            LOOP.replace("METHOD", "off"),
            "algebraic loop (a cycle of direct feedthrough): body.f_1 -> body.xddot -> act.xddot -> act.f -> body.f_1",
        ),
    ];
    for (text, needle) in cases {
        let e = load_str(&text).err().expect(needle).to_string();
        assert!(e.contains(needle), "expected {needle:?} in {e}");
    }
    // Unknown components and negative steps need no FMU at all.
    let bad = qc
        .replace(r#""fmu": "TireRoad""#, r#""fmu": "NoSuchFmu""#)
        .replace(r#""step": 1e-4"#, r#""step": -1"#);
    assert!(
        SystemFile::parse(&bad)
            .unwrap_err()
            .to_string()
            .contains("$.experiment.step")
    );
}

#[test]
fn sums_multi_rate_and_gauss_seidel_order() {
    // The SDOF body's force input as the sum of two copies of the road, scaled: the
    // body then sees f_1 = 2 * 1000 * x_r.
    let text = r#"{ "components": [
        { "name": "road", "fmu": "TireRoad", "parameters": { "road": 2 }, "step_multiple": 2 },
        { "name": "body", "fmu": "SdofBody" } ],
      "connections": [ { "from": ["road.x_r", "road.x_r"], "to": "body.f_1", "factor": 1000, "offset": 5 } ],
      "experiment": { "stop": 0.1, "step": 1e-3, "algorithm": "gauss-seidel" },
      "recording": { "variables": [ "road.x_r", "body.f_1" ], "decimation": 2 } }"#;
    let sys = load_str(text).unwrap();
    assert_eq!(sys.order, vec![0, 1]);
    let r = run(&sys, &RunOptions::default());
    let (x, f, t) = (col(&r, "road.x_r"), col(&r, "body.f_1"), col(&r, "time"));
    assert_eq!(t.len(), 51); // points 0, 2, ..., 98, and the final one
    for i in 0..x.len() {
        // The input recorded at t was set from the road's output at t (the slow road
        // stepped to t two base steps earlier).
        assert!((f[i] - (2000.0 * x[i] + 5.0)).abs() < 1e-9, "{i}");
    }
    assert!(x.iter().any(|x| x.abs() > 1e-3));
}

#[test]
fn schema_lists_exactly_the_fields_the_parser_accepts() {
    let schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("docs/system.schema.json")).unwrap(),
    )
    .unwrap();
    let props = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        k.sort();
        k
    };
    let defs = &schema["$defs"];
    assert_eq!(
        props(&schema),
        ["components", "connections", "experiment", "recording"]
    );
    assert_eq!(
        props(&defs["component"]),
        ["fmi", "fmu", "name", "parameters", "step_multiple"]
    );
    assert_eq!(
        props(&defs["connection"]),
        ["factor", "from", "offset", "to"]
    );
    assert_eq!(
        props(&defs["experiment"]),
        [
            "algebraic_loops",
            "algorithm",
            "coupling",
            "extrapolation",
            "order",
            "start",
            "step",
            "stop",
            "tolerance"
        ]
    );
    assert_eq!(props(&defs["coupling"]), ["max_iterations", "tolerance"]);
    assert_eq!(
        props(&defs["loops"]),
        ["max_iterations", "method", "relaxation", "tolerance"]
    );
    assert_eq!(
        props(&defs["recording"]),
        ["csv", "decimation", "interval", "variables"]
    );
    // Every example parses.
    for f in [
        "quarter_car_bump.json",
        "sdof_base_excited.json",
        "sdof_damper.json",
    ] {
        SystemFile::parse(&std::fs::read_to_string(root().join("examples").join(f)).unwrap())
            .unwrap();
    }
}

#[test]
fn iterative_coupling_with_rollback_removes_most_of_the_coupling_error() {
    let reference = quarter_car_reference();
    let err = |sys: &System| {
        let (rec, res) = sys.run(&RunOptions {
            step: Some(2e-3),
            ..Default::default()
        });
        let stats = res.unwrap_or_else(|e| panic!("{e}"));
        (
            (col(&rec.unwrap(), "body.x_s").last().unwrap() - reference).abs(),
            stats,
        )
    };
    let (plain, _) = err(&quarter_car(1));
    let strong = quarter_car_with(1, r#", "coupling": { "tolerance": 1e-10 }"#);
    let (iterated, stats) = err(&strong);
    assert!(stats.coupling_iterations >= 500, "{stats:?}");
    assert!(iterated < plain / 5.0, "{iterated} vs {plain}");
    let once = quarter_car_with(
        1,
        r#", "coupling": { "tolerance": 1e-14, "max_iterations": 1 }"#,
    );
    let e = once.run(&RunOptions::default()).1.unwrap_err().to_string();
    assert!(
        e.contains("iterative coupling") && e.contains("no convergence"),
        "{e}"
    );
}
