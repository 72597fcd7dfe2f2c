//! FMI 3.0 FMUs in the master, against the 2.0 FMUs of the same models as the truth.
//!
//! Both versions are built from the same `Model` code and the same variable table, so
//! under the same inputs they must compute the same numbers. FMI 3.0 Co-Simulation
//! has no input derivatives: the master holds a 3.0 FMU's inputs over each step (with
//! extrapolation 1 at the extrapolated line's mean over the step). The 2.0 run it is
//! compared with is made to do the same ([`RunOptions::hold_inputs`]: no
//! `fmi2SetRealInputDerivatives`, the same mean held), so the two runs give the FMUs
//! identical inputs at every step and the comparison is bit for bit (tolerance 0): the same
//! floating-point operations in the same order, only the C entry points differ. Any
//! difference at all would be a layer bug (a value lost in a type conversion, an input
//! derivative not reset, the time of a step computed differently), not round-off.
//!
//! Needs both sets of FMUs of `cargo xtask fmus`: `target/fmus/<Id>.fmu` and
//! `target/fmus/fmi3/<Id>.fmu`.

use std::path::PathBuf;
use std::process::Command;

use cosim::{FmiVersion, Fmu, Recorder, RunOptions, System, SystemFile};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fmu(v: FmiVersion, id: &str) -> PathBuf {
    let p = cosim::system::workspace_fmu(v, id);
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask fmus`",
        p.display()
    );
    p
}

fn held() -> RunOptions {
    RunOptions {
        hold_inputs: true,
        ..RunOptions::default()
    }
}

fn run(sys: &System, opts: &RunOptions) -> Recorder {
    let (rec, res) = sys.run(opts);
    res.unwrap_or_else(|e| panic!("{e}"));
    rec.unwrap()
}

/// Every value of `a` and `b` bit for bit equal (same headers, same rows); else the first
/// differences, with the largest difference of each column that differs.
fn assert_identical(what: &str, a: &Recorder, b: &Recorder) {
    assert_eq!(a.headers(), b.headers(), "{what}");
    assert_eq!(a.rows(), b.rows(), "{what}: row counts");
    let mut worst: Vec<(String, f64, usize)> = Vec::new();
    for (j, h) in a.headers().iter().enumerate() {
        let mut w = (0.0f64, 0usize, false);
        for i in 0..a.rows() {
            let (x, y) = (a.row(i)[j], b.row(i)[j]);
            if x.to_bits() != y.to_bits() {
                let d = (x - y).abs();
                if !w.2 || d > w.0 {
                    w = (d, i, true);
                }
            }
        }
        if w.2 {
            worst.push((h.clone(), w.0, w.1));
        }
    }
    assert!(
        worst.is_empty(),
        "{what}: 3.0 and 2.0 differ (column, largest |difference|, at row): {worst:?}"
    );
}

/// `cosim ARGS...`: its stdout; asserts it succeeded.
fn cosim(args: &[&std::ffi::OsStr]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cosim {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert!(v.len() >= 7, "examples: {v:?}");
    v
}

#[test]
fn every_example_runs_with_the_3_0_fmus_bit_for_bit_as_with_2_0_holding_inputs() {
    for path in examples() {
        let what = path.file_name().unwrap().to_string_lossy().into_owned();
        let s2 = System::load_with(&path, Some(FmiVersion::V2)).unwrap();
        let s3 = System::load_with(&path, Some(FmiVersion::V3))
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(
            s3.fmus.iter().all(|f| f.version() == FmiVersion::V3),
            "{what}"
        );
        assert!(
            s2.fmus.iter().all(|f| f.version() == FmiVersion::V2),
            "{what}"
        );
        let (r2, r3) = (run(&s2, &held()), run(&s3, &held()));
        assert!(r3.rows() > 100, "{what}: {} rows", r3.rows());
        assert_identical(&what, &r2, &r3);
        // `hold_inputs` changes nothing for 3.0: it never had input derivatives.
        assert_identical(&what, &r3, &run(&s3, &RunOptions::default()));
    }
}

#[test]
fn with_input_derivatives_2_0_differs_from_3_0_by_the_coupling_error_only() {
    // quarter_car_bump.json has extrapolation 1: the 2.0 FMUs get the extrapolated line
    // (value and slope) and follow it over the step, the 3.0 FMUs hold its mean. Both
    // approximate the same coupled solution, so the runs differ by a coupling error that
    // falls with the step: halving the step divides the largest difference of the sprung
    // mass's position by 1.6 to 5 (measured: 1.9, first order at the bump's kinks), and at
    // the file's step each variable differs by less than 2 % of its range (measured, as a
    // fraction of the range: x_s 1.2e-3, xdot_s 2.0e-3, xddot_s 1.1e-2, damper.f 4.3e-3,
    // tire.f 4.6e-4).
    let path = root().join("examples/quarter_car_bump.json");
    let s2 = System::load(&path).unwrap();
    let s3 = System::load_with(&path, Some(FmiVersion::V3)).unwrap();
    let diff = |h: f64, name: &str| {
        let opts = RunOptions {
            step: Some(h),
            ..RunOptions::default()
        };
        let (r2, r3) = (run(&s2, &opts), run(&s3, &opts));
        let (a, b) = (r2.column(name).unwrap(), r3.column(name).unwrap());
        let range =
            a.iter().cloned().fold(f64::MIN, f64::max) - a.iter().cloned().fold(f64::MAX, f64::min);
        let d = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "h = {h:e}, {name}: max |2.0 - 3.0| = {d:.3e}, {:.2e} of its range",
            d / range
        );
        (d, range)
    };
    for name in [
        "body.x_s",
        "body.xdot_s",
        "body.xddot_s",
        "damper.f",
        "tire.f",
    ] {
        let (d, range) = diff(1e-4, name);
        assert!(
            d > 0.0,
            "{name}: input derivatives changed nothing: were they passed?"
        );
        assert!(d <= 2e-2 * range, "{name}: {d:e} of range {range:e}");
    }
    let ratio = diff(2e-4, "body.x_s").0 / diff(1e-4, "body.x_s").0;
    assert!(
        (1.6..5.0).contains(&ratio),
        "halving the step: ratio {ratio}"
    );
}

#[test]
fn a_system_may_mix_versions() {
    // The damper of the quarter car as FMI 3.0, the body and the tire as 2.0.
    let path = root().join("examples/quarter_car_bump.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let mixed = text.replace(
        r#"{ "name": "damper", "fmu": "TunableDamper","#,
        r#"{ "name": "damper", "fmu": "TunableDamper", "fmi": "3.0","#,
    );
    assert_ne!(mixed, text);
    let mixed = System::new(SystemFile::parse(&mixed).unwrap(), root().join("examples")).unwrap();
    let versions: Vec<FmiVersion> = mixed.fmus.iter().map(|f| f.version()).collect();
    assert_eq!(versions, [FmiVersion::V2, FmiVersion::V3, FmiVersion::V2]);
    // The damper's `damper_model` (an Enumeration, set as the integer 1) went through
    // fmi3SetInt64; the run equals the all-2.0 one with held inputs, bit for bit.
    let all2 = System::load(&path).unwrap();
    assert_identical("mixed", &run(&all2, &held()), &run(&mixed, &held()));
    // A path to a .fmu file is used as it is; "fmi" then states what it must be.
    let by_path = text.replace(
        r#""fmu": "TireRoad","#,
        &format!(r#""fmu": "{}","#, fmu(FmiVersion::V3, "TireRoad").display()),
    );
    let sys = System::new(SystemFile::parse(&by_path).unwrap(), root()).unwrap();
    assert_eq!(sys.fmus[2].version(), FmiVersion::V3);
    let wrong = text.replace(
        r#""fmu": "TireRoad","#,
        &format!(
            r#""fmu": "{}", "fmi": "2.0","#,
            fmu(FmiVersion::V3, "TireRoad").display()
        ),
    );
    let e = System::new(SystemFile::parse(&wrong).unwrap(), root())
        .err()
        .expect("a 3.0 file declared 2.0 is rejected")
        .to_string();
    assert!(
        e.contains("$.components[2].fmi") && e.contains("is an FMI 3.0 FMU"),
        "{e}"
    );
    let bad = text.replace(
        r#""fmu": "TireRoad","#,
        r#""fmu": "TireRoad", "fmi": "4.0","#,
    );
    let e = SystemFile::parse(&bad).unwrap_err().to_string();
    assert!(e.contains("components[2].fmi"), "{e}");
}

#[test]
fn a_failing_3_0_step_names_the_component_and_keeps_the_rows() {
    // As in system.rs for 2.0: a gain of 1000 on the damper's stroke drives it past its
    // gas volume; the 3.0 damper's fmi3DoStep fails with the reason in its log.
    let text = std::fs::read_to_string(root().join("examples/quarter_car_bump.json")).unwrap();
    let text = text.replace(
        r#"{ "from": "body.z", "to": "damper.z" }"#,
        r#"{ "from": "body.z", "to": "damper.z", "factor": 1000 }"#,
    );
    let mut file = SystemFile::parse(&text).unwrap();
    file.use_fmi(FmiVersion::V3);
    let sys = System::new(file, root().join("examples")).unwrap();
    let (rec, res) = sys.run(&RunOptions::default());
    let e = res.unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.component, "damper");
    assert_eq!(e.function, "fmi3DoStep");
    assert!(
        msg.contains("collapsed"),
        "the FMU's log is in the error: {msg}"
    );
    let rec = rec.unwrap();
    let t = rec.column("time").unwrap();
    let t_fail = e.time.unwrap();
    assert!(t_fail > 0.0 && t_fail < 2.0);
    assert_eq!(*t.last().unwrap(), t_fail); // every row up to the failing step
    assert_eq!(t.len(), (t_fail / 1e-4).round() as usize + 1);
}

#[test]
fn cosim_info_says_which_version_a_file_is() {
    let info = |p: PathBuf| cosim(&["info".as_ref(), p.as_os_str()]);
    let v2 = info(fmu(FmiVersion::V2, "TunableDamper"));
    let v3 = info(fmu(FmiVersion::V3, "TunableDamper"));
    assert!(v2.starts_with("FMI 2.0 Co-Simulation FMU\n"), "{v2}");
    assert!(v3.starts_with("FMI 3.0 Co-Simulation FMU\n"), "{v3}");
    let row = |text: &str, name: &str| {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no row {name} in\n{text}"))
            .to_owned()
    };
    assert!(row(&v2, "f").contains(" Real "), "{v2}");
    assert!(row(&v3, "f").contains(" Float64 "), "{v3}");
    assert!(
        row(&v3, "damper_model").contains("Enumeration(DamperModel)"),
        "{v3}"
    );
    assert!(row(&v3, "time").contains("independent"), "{v3}");
    assert!(
        v2.lines()
            .all(|l| l.split_whitespace().next() != Some("time"))
    );
    // A system run with --fmi 3.0 from the command line, and its CSV.
    let csv = std::env::temp_dir().join(format!("cosim-fmi3-{}.csv", std::process::id()));
    let system = root().join("examples/sdof_damper.json");
    cosim(&[
        "run".as_ref(),
        "--fmi".as_ref(),
        "3.0".as_ref(),
        "--stop".as_ref(),
        "0.01".as_ref(),
        "--out".as_ref(),
        csv.as_os_str(),
        system.as_os_str(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::remove_file(&csv).unwrap();
    assert_eq!(text.lines().count(), 12, "{text}"); // header, t = 0, 0.001, ..., 0.01
    // --fmi is for systems: an .fmu file is its own version.
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", "--fmi", "3.0"])
        .arg(fmu(FmiVersion::V2, "TireRoad"))
        .output()
        .unwrap();
    assert!(!out.status.success());
}

#[test]
fn enumerations_go_through_int64_and_read_back_as_set() {
    let f = Fmu::open(fmu(FmiVersion::V3, "TunableDamper")).unwrap();
    assert_eq!(f.version(), FmiVersion::V3);
    let mut s = f.instantiate("damper", false).unwrap();
    let start = f.info.variable("damper_model").unwrap().start.clone();
    assert_eq!(start.as_deref(), Some("2"));
    s.set_by_name("damper_model", "on_off_II").unwrap();
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap(); // 3.0 getters need initialization mode
    assert_eq!(s.get_by_name("damper_model").unwrap(), 4.0);
    s.set_by_name("damper_model", "5").unwrap();
    let vr = s.info.variable("damper_model").unwrap().vr;
    let mut x = [0];
    s.get_integer(&[vr], &mut x).unwrap();
    assert_eq!(x, [5]);
    let e = s.set_by_name("damper_model", "no_such_item").unwrap_err();
    assert!(e.to_string().contains("fixed_orifice"), "{e}");
    // The FMU rejects an Enumeration value outside its items through fmi3SetInt64.
    assert!(s.set_integer(&[vr], &[99]).is_err());
    // Mixed Integer and Enumeration value references in one call: an Int32 run and an
    // Int64 run, in the caller's order.
    let ints: Vec<(u32, bool)> = s
        .info
        .variables
        .iter()
        .filter(|v| matches!(v.kind, cosim::Kind::Integer | cosim::Kind::Enumeration))
        .map(|v| (v.vr, v.kind == cosim::Kind::Enumeration))
        .collect();
    let vrs: Vec<u32> = ints.iter().map(|&(vr, _)| vr).collect();
    let mut got = vec![0; vrs.len()];
    s.get_integer(&vrs, &mut got).unwrap();
    for (&vr, &g) in vrs.iter().zip(&got) {
        let mut one = [0];
        s.get_integer(&[vr], &mut one).unwrap();
        assert_eq!(one[0], g, "vr {vr}");
    }
    // The split of a list is planned at its first call and kept by the slave: the same list
    // again, and the list reversed (a plan of its own), give the same values in their order.
    let mut again = vec![0; vrs.len()];
    s.get_integer(&vrs, &mut again).unwrap();
    assert_eq!(again, got);
    let reversed: Vec<u32> = vrs.iter().rev().copied().collect();
    s.get_integer(&reversed, &mut again).unwrap();
    assert!(
        again.iter().eq(got.iter().rev()),
        "{again:?} against {got:?}"
    );
    // Set through the plan (on a fresh instance: the rejected 99 above left this one in the
    // error state): the mixed list written back with the Enumeration changed, read back.
    let mut s = f.instantiate("damper2", false).unwrap();
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.get_integer(&vrs, &mut got).unwrap();
    let mut values = got.clone();
    let k = ints.iter().position(|&(_, e)| e).expect("an Enumeration");
    values[k] = if got[k] == 3 { 4 } else { 3 };
    s.set_integer(&vrs, &values).unwrap();
    s.get_integer(&vrs, &mut again).unwrap();
    assert_eq!(again, values);
}

#[test]
fn states_restore_bit_exactly_and_input_derivatives_are_refused() {
    let f = Fmu::open(fmu(FmiVersion::V3, "QuarterCarBody")).unwrap();
    assert!(f.info.can_get_and_set_fmu_state && f.info.can_serialize_fmu_state);
    assert!(!f.info.can_interpolate_inputs);
    let mut s = f.instantiate("body", false).unwrap();
    let vr = |n: &str| f.info.variable(n).unwrap().vr;
    let (inputs, outputs) = ([vr("f_s"), vr("f_t")], [vr("x_s"), vr("xdot_s"), vr("x_u")]);
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let h = 1e-3;
    let steps = |s: &mut cosim::Slave, from: usize| {
        for k in from..from + 50 {
            let t = k as f64 * h;
            s.set_real(&inputs, &[100.0 * (3.0 * t).sin(), -50.0])
                .unwrap();
            s.do_step(t, h).unwrap();
        }
        let mut y = [0.0; 3];
        s.get_real(&outputs, &mut y).unwrap();
        y
    };
    steps(&mut s, 0);
    let saved = s.get_state().unwrap();
    let a = steps(&mut s, 50);
    s.set_state(saved).unwrap();
    assert_eq!(steps(&mut s, 50).map(f64::to_bits), a.map(f64::to_bits));
    let bytes = s.serialize_state(saved).unwrap();
    let restored = s.deserialize_state(&bytes).unwrap();
    s.set_state(restored).unwrap();
    assert_eq!(steps(&mut s, 50).map(f64::to_bits), a.map(f64::to_bits));
    let e = s
        .set_real_input_derivatives(&inputs, &[1, 1], &[0.0, 0.0])
        .unwrap_err();
    assert!(e.to_string().contains("no input derivatives"), "{e}");
    // The independent variable: its value is the instance's time, and it is not settable.
    let t = f.info.variable("time").unwrap();
    assert_eq!(t.causality, cosim::model::Causality::Independent);
    let mut now = [0.0];
    s.get_real(&[t.vr], &mut now).unwrap();
    assert!((now[0] - 0.1).abs() < 1e-12, "time {}", now[0]);
    assert!(s.set_real(&[t.vr], &[0.0]).is_err());
}
