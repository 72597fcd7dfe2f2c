//! The master against the real TireRoad FMU (`<target>/fmus/TireRoad.fmu`, built by
//! `cargo xtask fmus`). Expected values come from the thesis formulas computed here, or
//! from the FMU's documented behaviour; none from the master itself.

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;

use cosim::{Fmu, InputTable, RunConfig, Simulation, Slave, Status, run_single};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fmu_path() -> PathBuf {
    let p = cosim::system::workspace_fmu_dir().join("TireRoad.fmu");
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask fmus` first",
        p.display()
    );
    p
}

fn instantiate(name: &str) -> Slave {
    Fmu::open(fmu_path())
        .unwrap()
        .instantiate(name, false)
        .unwrap()
}

/// Run and parse the CSV: (header, rows).
fn run(cfg: RunConfig) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut out = Vec::new();
    run_single(&cfg, &mut out).unwrap_or_else(|e| panic!("{e}"));
    parse_csv(&String::from_utf8(out).unwrap())
}

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn cfg(set: &[(&str, &str)]) -> RunConfig {
    RunConfig {
        fmu: fmu_path(),
        instance: Some("tire".into()),
        set: set
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        stop: Some(1.0),
        step: Some(0.01),
        ..Default::default()
    }
}

#[test]
fn info_lists_every_variable_of_the_model_description() {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("info")
        .arg(fmu_path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let xml = std::fs::read_to_string(root().join("modelDescription/TireRoad.xml")).unwrap();
    let mut n = 0;
    for chunk in xml.split("<ScalarVariable name=\"").skip(1) {
        let name = &chunk[..chunk.find('"').unwrap()];
        let vr = chunk.split("valueReference=\"").nth(1).unwrap();
        let vr = &vr[..vr.find('"').unwrap()];
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("{name} not listed"));
        assert_eq!(line.split_whitespace().nth(1), Some(vr), "{line}");
        n += 1;
    }
    assert_eq!(n, 33);
    let k_t = text.lines().find(|l| l.starts_with("k_t ")).unwrap();
    for word in ["parameter", "fixed", "Real", "N/m", "160000"] {
        assert!(k_t.contains(word), "{k_t}");
    }
    assert!(
        text.lines()
            .any(|l| l.starts_with("road ") && l.contains("Integer"))
    );
}

#[test]
fn harmonic_road_is_x1_sin_2_pi_f_t() {
    let (h, rows) = run(cfg(&[("road", "2"), ("X_1", "0.02"), ("f_exc", "2.5")]));
    assert_eq!(h[0], "time");
    assert_eq!(rows.len(), 101);
    let (x, v) = (col(&h, "tire.x_r"), col(&h, "tire.xdot_r"));
    for r in &rows {
        let t = r[0];
        assert!(
            (r[x] - 0.02 * (2.0 * PI * 2.5 * t).sin()).abs() < 1e-15,
            "t = {t}"
        );
        assert!(
            (r[v] - 0.02 * 2.0 * PI * 2.5 * (2.0 * PI * 2.5 * t).cos()).abs() < 1e-13,
            "t = {t}"
        );
    }
    assert_eq!(rows[100][0], 1.0);
}

#[test]
fn rounded_step_follows_eq_3_38() {
    let (h, rows) = run(cfg(&[
        ("road", "3"),
        ("X_max", "0.05"),
        ("eta", "4"),
        ("omega_n", "10"),
    ]));
    let x = col(&h, "tire.x_r");
    let f = col(&h, "tire.f");
    for r in &rows {
        // (3.38): x_1 = X_max [1 - e^(-eta omega_n t) (1 + eta omega_n t)]
        let a = 4.0 * 10.0 * r[0];
        let expected = 0.05 * (1.0 - (1.0 + a) * (-a).exp());
        assert!(
            (r[x] - expected).abs() < 1e-15,
            "t = {}: {} vs {expected}",
            r[0],
            r[x]
        );
        // f = k_t (x_u - x_r) with x_u = 0, c_t = 0 (5.2)
        assert!((r[f] + 160000.0 * expected).abs() < 1e-9);
    }
}

const TABLE: &str = "time,x_r_in,xdot_r_in\n0,0,0\n0.1,0.01,0.5\n0.25,0.04,-0.25\n0.4,0.02,0.1\n";
/// The table above, by hand: (t0, t1, x0, x1, v0, v1) of each segment.
const SEGMENTS: [(f64, f64, f64, f64, f64, f64); 3] = [
    (0.0, 0.1, 0.0, 0.01, 0.0, 0.5),
    (0.1, 0.25, 0.01, 0.04, 0.5, -0.25),
    (0.25, 0.4, 0.04, 0.02, -0.25, 0.1),
];

fn external_run(interpolate: bool) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = std::env::temp_dir().join(format!(
        "cosim-test-table-{}-{interpolate}.csv",
        std::process::id()
    ));
    std::fs::write(&path, TABLE).unwrap();
    let mut c = cfg(&[("road", "6")]);
    c.stop = Some(0.5);
    c.step = Some(0.05);
    c.input = Some(path.clone());
    c.interpolate_inputs = interpolate;
    let out = run(c);
    std::fs::remove_file(path).unwrap();
    out
}

#[test]
fn external_road_passes_the_csv_through_and_its_slope_with_input_derivatives() {
    let (h, rows) = external_run(true);
    let (x, v, a) = (
        col(&h, "tire.x_r"),
        col(&h, "tire.xdot_r"),
        col(&h, "tire.xddot_r"),
    );
    assert_eq!(rows.len(), 11);
    for (i, r) in rows.iter().enumerate() {
        let t = r[0];
        let seg = SEGMENTS.iter().find(|s| t <= s.1 + 1e-12);
        let (ex, ev) = match seg {
            Some(&(t0, t1, x0, x1, v0, v1)) => {
                let w = (t - t0) / (t1 - t0);
                (x0 + w * (x1 - x0), v0 + w * (v1 - v0))
            }
            None => (0.02, 0.1), // held after the last row
        };
        assert!(
            (r[x] - ex).abs() < 1e-15 && (r[v] - ev).abs() < 1e-15,
            "t = {t}: {r:?}"
        );
        // xddot_r after the step ending at t is the slope of xdot_r_in over that step.
        if i > 0 {
            let prev = rows[i - 1][0];
            let slope = SEGMENTS
                .iter()
                .find(|s| prev >= s.0 - 1e-12 && t <= s.1 + 1e-12)
                .map_or(0.0, |s| (s.5 - s.4) / (s.1 - s.0));
            assert!(
                (r[a] - slope).abs() < 1e-12,
                "t = {t}: xddot_r = {} vs {slope}",
                r[a]
            );
        }
    }
    // Without input derivatives the FMU sees held inputs: no acceleration.
    let (h, rows) = external_run(false);
    let a = col(&h, "tire.xddot_r");
    assert!(rows.iter().all(|r| r[a] == 0.0));
}

#[test]
fn a_bad_parameter_names_the_variable_and_instance_and_keeps_the_header() {
    let mut out = Vec::new();
    let e = run_single(&cfg(&[("k_t", "-1")]), &mut out).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("k_t") && text.contains("\"tire\""), "{text}");
    assert_eq!(e.time, Some(0.0));
    assert_eq!(e.status, Some(Status::Error));
    assert_eq!(
        String::from_utf8(out).unwrap(),
        "time,tire.f,tire.x_r,tire.xdot_r,tire.xddot_r,tire.contact\n"
    );

    // The same through the CLI: non-zero exit, the error on stderr, the header in the file.
    let csv = std::env::temp_dir().join(format!("cosim-test-bad-{}.csv", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", "--instance", "tire", "--set", "k_t=-1", "--out"])
        .arg(&csv)
        .arg(fmu_path())
        .output()
        .unwrap();
    assert!(!o.status.success());
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert!(
        stderr.contains("\"tire\"") && stderr.contains("k_t") && stderr.contains("t = 0"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 1);
    std::fs::remove_file(csv).unwrap();
}

#[test]
fn bad_values_are_rejected_by_name_before_reaching_the_fmu() {
    let mut s = instantiate("tire");
    for (var, value, needle) in [
        ("nope", "1", "no variable named \"nope\""),
        ("road", "bumpy", "not an integer"),
        ("lift_off", "yes", "true, false"),
        ("n_freq", "1.5", "not an integer"),
        ("k_t", "abc", "not a number"),
    ] {
        let e = s.set_by_name(var, value).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains("\"tire\""), "{e}");
    }
    assert_eq!(s.set_by_name("lift_off", "1").unwrap(), Status::Ok);
    s.set_by_name("road", "5").unwrap();
    s.set_by_name("k_t", " 2e5 ").unwrap();
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    assert_eq!(s.get_by_name("lift_off").unwrap(), 1.0);
    assert_eq!(s.get_by_name("road").unwrap(), 5.0);
    assert_eq!(s.get_by_name("k_t").unwrap(), 2e5);
}

#[test]
fn a_failure_mid_run_keeps_the_rows_recorded_before_it() {
    let s = instantiate("tire");
    let mut sim = Simulation::new(vec![s], None, false, vec![vec!["x_r".into()]]).unwrap();
    sim.initialize(None, 0.0, Some(0.1)).unwrap();
    // The FMU refuses to step past its stopTime 0.1.
    let e = sim.run(0.0, 0.2, 0.01, 1).unwrap_err();
    assert_eq!(
        (e.component.as_str(), e.function.as_str()),
        ("tire", "fmi2DoStep")
    );
    assert!((e.time.unwrap() - 0.1).abs() < 1e-12);
    assert!(e.log.iter().any(|l| l.contains("stopTime")), "{:?}", e.log);
    assert_eq!(sim.recorder.rows(), 11);
}

#[test]
fn csv_is_byte_identical_across_runs_and_honours_record_and_interval() {
    let mut c = cfg(&[("road", "5"), ("seed", "7")]);
    c.record = Some(vec!["x_r".into(), "contact".into(), "road".into()]);
    c.interval = Some(0.05);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    run_single(&c, &mut a).unwrap();
    run_single(&c, &mut b).unwrap();
    assert_eq!(a, b);
    let (h, rows) = parse_csv(&String::from_utf8(a).unwrap());
    assert_eq!(h, ["time", "tire.x_r", "tire.contact", "tire.road"]);
    assert_eq!(rows.len(), 21);
    assert!(rows.iter().all(|r| r[2] == 1.0 && r[3] == 5.0));
    assert!(rows.iter().any(|r| r[1].abs() > 1e-4));
    c.interval = Some(0.015);
    assert!(
        run_single(&c, &mut Vec::new())
            .unwrap_err()
            .to_string()
            .contains("multiple of the step")
    );
}

#[test]
fn input_derivative_extension_drives_the_fmu_interpolation() {
    let mut s = instantiate("ext");
    s.set_by_name("road", "6").unwrap();
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let vr = |n: &str| s.info.variable(n).unwrap().vr;
    let (x_in, v_in, x_r, xdot_r, xddot_r) = (
        vr("x_r_in"),
        vr("xdot_r_in"),
        vr("x_r"),
        vr("xdot_r"),
        vr("xddot_r"),
    );
    s.set_real(&[x_in, v_in], &[0.01, 0.2]).unwrap();
    s.set_real_input_derivatives(&[x_in, v_in], &[1, 1], &[0.2, 3.0])
        .unwrap();
    // Exact output derivatives of a pass-through road: the input slopes.
    let mut d = [0.0; 2];
    s.get_real_output_derivatives(&[x_r, xdot_r], &[1, 1], &mut d)
        .unwrap();
    assert_eq!(d, [0.2, 3.0]);
    s.do_step(0.0, 0.1).unwrap();
    // The FMU moved its inputs along the derivatives over the step: u + h du.
    let mut y = [0.0; 3];
    s.get_real(&[x_r, xdot_r, xddot_r], &mut y).unwrap();
    assert!(
        (y[0] - 0.03).abs() < 1e-15 && (y[1] - 0.5).abs() < 1e-15 && y[2] == 3.0,
        "{y:?}"
    );
    // The FMU rejects what FMI forbids, and the error carries its log.
    let e = s
        .set_real_input_derivatives(&[x_r], &[1], &[1.0])
        .unwrap_err();
    assert!(
        e.log.iter().any(|l| l.contains("x_r is not a Real input")),
        "{e}"
    );
    let e = s
        .set_real_input_derivatives(&[x_in], &[1, 2], &[1.0])
        .unwrap_err();
    assert!(
        e.to_string().contains("1 value references but 2 values"),
        "{e}"
    );
}

#[test]
fn states_restore_and_serialize() {
    let mut s = instantiate("st");
    s.set_by_name("road", "2").unwrap();
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let x_r = s.info.variable("x_r").unwrap().vr;
    let get = |s: &Slave| {
        let mut y = [0.0];
        s.get_real(&[x_r], &mut y).unwrap();
        y[0]
    };
    s.do_step(0.0, 0.1).unwrap();
    let saved = s.get_state().unwrap();
    let bytes = s.serialize_state(saved).unwrap();
    s.do_step(0.1, 0.1).unwrap();
    let at_02 = get(&s);
    s.set_state(saved).unwrap();
    assert!((get(&s) - 0.0186 * (2.0 * PI * 0.1).sin()).abs() < 1e-15);
    s.do_step(0.1, 0.1).unwrap(); // accepted again: the FMU is back at t = 0.1
    assert_eq!(get(&s), at_02);
    s.update_state(saved).unwrap();
    let restored = s.deserialize_state(&bytes).unwrap();
    s.set_state(restored).unwrap();
    s.do_step(0.1, 0.1).unwrap();
    assert_eq!(get(&s), at_02);
    s.set_state(saved).unwrap(); // updated to t = 0.2
    s.do_step(0.2, 0.1).unwrap();
    assert!((get(&s) - 0.0186 * (2.0 * PI * 0.3).sin()).abs() < 1e-15);
    s.terminate().unwrap();
}

#[test]
fn table_columns_must_name_real_inputs() {
    let s = instantiate("tire");
    let e = Simulation::new(
        vec![s],
        Some(InputTable::parse("time,f\n0,1\n").unwrap()),
        false,
        vec![vec![]],
    )
    .err()
    .unwrap();
    assert!(
        e.to_string()
            .contains("column \"f\": f is not a Real input"),
        "{e}"
    );
    let s = instantiate("tire");
    let e = Simulation::new(
        vec![s],
        Some(InputTable::parse("time,zz\n0,1\n").unwrap()),
        false,
        vec![vec![]],
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("zz"), "{e}");
    let s = instantiate("tire");
    let t = InputTable::parse("time,tire.x_u\n0,1\n").unwrap();
    assert!(Simulation::new(vec![s], Some(t), true, vec![vec![]]).is_ok());
}
