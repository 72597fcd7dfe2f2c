//! Studies against independent truths: the analytic transmissibility of a linear SDOF,
//! thread-count independence, failures kept per run, and `cosim compare` against the
//! monolithic reference. Needs the FMUs of `cargo xtask fmus` (`cosim::system::workspace_fmu_dir`).

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;

use cosim::Study;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Write `json` as a study file in a fresh directory (system paths are absolute).
fn study(name: &str, json: &str) -> Study {
    let dir = std::env::temp_dir().join(format!("cosim-study-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("study.json");
    std::fs::write(&p, json).unwrap();
    Study::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn system(file: &str) -> String {
    root().join("examples").join(file).display().to_string()
}

/// |X/X_1| of m xddot + c zdot + k z = 0, z = x - x_1 (the base-excited SDOF).
fn transmissibility(m: f64, k: f64, c: f64, f_hz: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    ((k * k + (c * w).powi(2)) / ((k - m * w * w).powi(2) + (c * w).powi(2))).sqrt()
}

#[test]
fn frequency_sweep_of_a_linear_isolator_is_the_analytic_transmissibility() {
    let s = study(
        "linear",
        &format!(
            r#"{{
  "system": "{}",
  "analysis": {{
    "type": "frequency", "parameter": "road.f_exc",
    "frequencies": {{ "from": 0.4, "to": 5.0, "n": 6, "log": true }},
    "ratios": [ {{ "name": "T", "of": "body.x", "over": "road.x_r" }} ],
    "amplitude": "fundamental",
    "settle": {{ "tolerance": 1e-6 }},
    "steps_per_period": 400
  }},
  "csv": "out.csv",
  "plots": [ {{ "file": "t.png", "title": "T", "x": "road.f_exc", "y": ["T"],
               "log_x": true, "log_y": true }} ]
}}"#,
            system("sdof_base_excited.json")
        ),
    );
    let r = s.run(Some(2), true).unwrap();
    assert_eq!(r.failures(), 0);
    let t = r.column("T").unwrap();
    for (run, t) in r.runs.iter().zip(t) {
        let f: f64 = run.values[0].parse().unwrap();
        let exact = transmissibility(65.0, 4000.0, 200.0, f);
        assert_eq!(run.settled, Some(true), "{f} Hz did not settle");
        assert!((t / exact - 1.0).abs() < 1e-3, "{f} Hz: {t} vs {exact}");
    }
    let written = s.write(&r).unwrap();
    let csv = std::fs::read_to_string(&written[0]).unwrap();
    assert!(
        csv.starts_with("road.f_exc,T,periods,settled,error\n"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 7);
    let png = std::fs::read(&written[1]).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 10_000,
        "{} bytes",
        png.len()
    );
}

fn shock_study(name: &str, extra_axis: &str) -> Study {
    study(
        name,
        &format!(
            r#"{{
  "system": "{}",
  "set": {{ "road.road": 3 }},
  "stop": 1.5, "step": 5e-4,
  "grid": [ {{ "parameter": "damper.damper_model", "values": [1, 2] }} {extra_axis} ],
  "analysis": {{ "type": "shock", "parameter": "road.eta", "values": [2, 10, 30],
    "x": "body.x", "xdot": "body.xdot", "xddot": "body.xddot", "z": "body.z",
    "x_1": "road.x_r", "xdot_1": "road.xdot_r", "xddot_1": "road.xddot_r" }},
  "csv": "shock.csv"
}}"#,
            system("sdof_damper.json")
        ),
    )
}

fn csv_of(s: &Study, threads: usize) -> Vec<u8> {
    let r = s.run(Some(threads), true).unwrap();
    let mut v = Vec::new();
    r.write_csv(&mut v).unwrap();
    v
}

#[test]
fn study_results_do_not_depend_on_the_number_of_threads() {
    let s = shock_study("threads", "");
    let one = csv_of(&s, 1);
    assert_eq!(one, csv_of(&s, 2));
    assert_eq!(one, csv_of(&s, 2));
    // Input order: damper model 1 first, eta ascending.
    let text = String::from_utf8(one).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 6);
    assert!(
        rows[0].starts_with("1,2,") && rows[5].starts_with("2,30,"),
        "{text}"
    );
}

#[test]
fn shock_ratios_follow_their_definitions() {
    let s = shock_study("ratios", "");
    let r = s.run(None, true).unwrap();
    let (sdr, rdr) = (r.column("SDR").unwrap(), r.column("RDR").unwrap());
    for (run, (sdr, rdr)) in r.runs.iter().zip(sdr.iter().zip(&rdr)) {
        assert!(run.error.is_none());
        // z = x - x_1 with |x_1| <= X_max: | |z|max - |x|max | <= X_max.
        assert!((sdr - rdr).abs() <= 1.0 + 1e-9, "{sdr} {rdr}");
        assert!(*sdr > 0.5 && *sdr < 3.0);
    }
    // The thesis: the tunable damper lowers the acceleration ratio at high severity
    // (Fig. 3.26: fixed orifice largest SAR).
    let sar = r.column("SAR").unwrap();
    assert!(
        sar[5] < sar[2],
        "SAR at eta = 30: tunable {} fixed {}",
        sar[5],
        sar[2]
    );
}

#[test]
fn a_failing_run_is_reported_and_the_others_are_kept() {
    // body.m = -1 is rejected by the SdofBody FMU at initialization.
    let s = shock_study("fail", r#", { "parameter": "body.m", "values": [65, -1] }"#);
    let r = s.run(Some(2), true).unwrap();
    assert_eq!(r.runs.len(), 12);
    assert_eq!(r.failures(), 6);
    for run in &r.runs {
        let bad = run.values[1] == "-1";
        assert_eq!(run.error.is_some(), bad, "{:?}", run.values);
        if bad {
            let e = run.error.as_ref().unwrap();
            assert!(e.contains("body"), "{e}");
            // The FMU's own reason reaches the CSV, from the log of this run's instance
            // (instances of parallel runs share the name "body").
            assert!(e.contains("[ERROR]") && e.contains("m = -1"), "{e}");
            assert!(run.numbers.iter().all(|x| x.is_nan()));
        } else {
            assert!(run.numbers.iter().all(|x| x.is_finite()));
        }
    }
    let mut v = Vec::new();
    r.write_csv(&mut v).unwrap();
    assert_eq!(String::from_utf8(v).unwrap().lines().count(), 13);
}

#[test]
fn malformed_study_files_name_what_is_wrong() {
    let dir = std::env::temp_dir().join(format!("cosim-study-{}-bad", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sys = system("sdof_damper.json");
    let cases = [
        (
            r#""grid": [{"parameter": "damper.no_such", "values": [1]}], "analysis": {"type": "transient"}"#,
            "no variable \"no_such\"",
        ),
        (
            r#""analysis": {"type": "frequency", "parameter": "road.f_exc", "frequencies": [0, 1], "ratios": []}"#,
            "not positive",
        ),
        (r#""analysis": {"type": "sweep"}"#, "analysis"),
        (
            r#""analysis": {"type": "transient", "reductions": [{"name": "a", "of": "body.x", "reduce": "peak", "band": 2}]}"#,
            "band",
        ),
    ];
    for (i, (body, want)) in cases.iter().enumerate() {
        let p = dir.join(format!("bad{i}.json"));
        std::fs::write(
            &p,
            format!(r#"{{"system": "{sys}", "csv": "x.csv", {body}}}"#),
        )
        .unwrap();
        let e = Study::load(&p)
            .err()
            .unwrap_or_else(|| panic!("case {i} accepted"));
        assert!(e.to_string().contains(want), "case {i}: {e}");
    }
}

/// `cosim compare`: the Gauss-Seidel, order-1 co-simulation of the quarter car over the
/// bump against the monolithic reference; the error falls with the step (second order).
#[test]
fn cosim_compare_reports_the_coupling_error() {
    let err = |h: &str| -> f64 {
        let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .arg("compare")
            .arg(root().join("examples/quarter_car_bump.json"))
            .args(["--stop", "0.5", "--step", h])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let line = text
            .lines()
            .find(|l| l.starts_with("body.x_s,"))
            .unwrap_or_else(|| panic!("{text}"));
        let cells: Vec<f64> = line
            .split(',')
            .skip(1)
            .map(|c| c.parse().unwrap())
            .collect();
        assert!(cells[1] > 0.02 && cells[1] < 0.03, "peak x_s {}", cells[1]);
        cells[0]
    };
    let (e1, e2) = (err("4e-4"), err("2e-4"));
    assert!(e1 < 5e-4, "{e1}");
    assert!(e1 / e2 > 2.8, "errors {e1} {e2}: not second order");
}

/// Fig. 2.5 (`examples/studies/fig2_5_...json`): SdofBody + EmActuator with absolute
/// velocity feedback, tau' = 0 and 0.3, against the closed-form transmissibility of the
/// linear loop, X/X_1 = (c s + k) / (m s^2 + c s + k + K_a k_2 s / (L s + R)) (2.1, 2.7,
/// 2.15 with k_2 only; the thesis's normalized form is (2.20)).
#[test]
fn hybrid_isolator_study_matches_the_closed_form_transmissibility() {
    use cosim::study::{Frequency, RangeSpec, Values};
    let mut s = Study::load(root().join("examples/studies/fig2_5_hybrid_velocity_feedback.json"))
        .unwrap_or_else(|e| panic!("{e}"));
    let sweep = s
        .file
        .analysis_mut::<Frequency>()
        .expect("a frequency study");
    sweep.frequencies = Values::Range(RangeSpec {
        from: 0.3,
        to: 6.0,
        n: 4,
        log: true,
    });
    let r = s.run(None, true).unwrap();
    assert_eq!(r.failures(), 0);
    let (m, k, c, k_a, res) = (65.0, 4000.0, 305.94117081556707, 100.0, 1.0);
    for (run, t) in r.runs.iter().zip(r.column("T").unwrap()) {
        let v: Vec<f64> = run.values.iter().map(|v| v.parse().unwrap()).collect();
        let (l, k2, f) = (v[0], v[1], v[2]);
        let w = 2.0 * PI * f;
        // Complex arithmetic by hand: s = i w.
        let (fr, fi) = {
            // K_a k_2 s / (L s + R) = K_a k_2 i w (R - i L w) / (R^2 + L^2 w^2)
            let d = res * res + l * l * w * w;
            (k_a * k2 * l * w * w / d, k_a * k2 * w * res / d)
        };
        let (nr, ni) = (k, c * w);
        let (dr, di) = (k - m * w * w + fr, c * w + fi);
        let exact = ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt();
        assert!(
            (t / exact - 1.0).abs() < 3e-3,
            "L {l} k_2 {k2} f {f}: {t} vs {exact}"
        );
    }
}

/// A system file of one TireRoad named `road` with `parameters` (a JSON object).
fn road_system(name: &str, parameters: &str, stop: f64, step: f64) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cosim-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sys = dir.join("road.json");
    let json = format!(
        r#"{{ "components": [ {{ "name": "road", "fmu": "TireRoad", "parameters": {parameters} }} ],
             "connections": [], "experiment": {{ "stop": {stop}, "step": {step} }} }}"#
    );
    std::fs::write(&sys, json).unwrap();
    sys
}

/// `reduce = work` is the loop area: a TireRoad (f = k_t (x_u - x_r) + c_t (xdot_u - xdot_r),
/// x_u = 0) over a harmonic road x_r = X sin(w t) does `-c_t pi w X^2` of work against x_r per
/// period, and its peak force is `X sqrt(k_t^2 + (c_t w)^2)`. A grid axis with `also` sets k_t
/// to the same value as c_t; the phase plot (x = a history variable) is drawn.
#[test]
fn work_reduction_is_the_energy_per_cycle_and_tied_axes_set_both() {
    let sys = road_system(
        "work",
        r#"{ "road": 2, "X_1": 0.02, "f_exc": 2.0 }"#,
        2.0,
        1e-3,
    );
    let s = study(
        "work",
        &format!(
            r#"{{
  "system": "{}",
  "grid": [ {{ "parameter": "road.c_t", "also": ["road.k_t"], "values": [50, 100] }} ],
  "analysis": {{ "type": "transient",
    "reductions": [
      {{ "name": "W", "of": "road.f", "reduce": "work", "against": "road.x_r", "from": 1.5 }},
      {{ "name": "F", "of": "road.f", "reduce": "peak", "from": 1.5 }} ],
    "histories": ["road.x_r", "road.f"] }},
  "csv": "out.csv",
  "plots": [ {{ "file": "loop.png", "title": "loop", "x": "road.x_r", "y": ["road.f"],
               "from": 1.5 }} ]
}}"#,
            sys.display()
        ),
    );
    let r = s.run(Some(2), true).unwrap();
    assert_eq!(r.failures(), 0);
    let (w, f) = (r.column("W").unwrap(), r.column("F").unwrap());
    let (x, omega) = (0.02, 2.0 * PI * 2.0);
    for (k, c) in [50.0, 100.0].into_iter().enumerate() {
        let exact_w = -c * PI * omega * x * x;
        assert!(
            (w[k] / exact_w - 1.0).abs() < 1e-3,
            "W = {} vs {exact_w}",
            w[k]
        );
        let exact_f = x * (c * c + (c * omega).powi(2)).sqrt();
        assert!(
            (f[k] / exact_f - 1.0).abs() < 1e-3,
            "F = {} vs {exact_f}",
            f[k]
        );
    }
    let written = s.write(&r).unwrap();
    let png = written.iter().find(|p| p.ends_with("loop.png")).unwrap();
    assert!(std::fs::read(png).unwrap().starts_with(b"\x89PNG"));
}

/// `type = psd` against the road model: the Welch PSD of the TireRoad random road, integrated
/// over octave bands, gives the variance of the PSD (5.33), (5.34) in each band,
/// `s(f) = s(mu_0) (mu / mu_0)^-w / v`, `mu = f / v`, `mu_0 = 1 / (2 pi)` (Table 5.3).
#[test]
fn psd_of_the_random_road_is_the_road_spectrum() {
    let sys = road_system(
        "psd",
        r#"{ "road": 5, "v": 20, "n_freq": 400 }"#,
        400.0,
        0.01,
    );
    let bands = [[1.0, 2.0], [2.0, 4.0], [4.0, 8.0], [8.0, 16.0]];
    let s = study(
        "psd",
        &format!(
            r#"{{
  "system": "{}",
  "analysis": {{ "type": "psd", "variables": ["road.x_r"], "from": 0.0, "segment": 20.0,
                 "bands": {bands:?} }},
  "csv": "out.csv",
  "plots": [ {{ "file": "psd.png", "title": "road PSD", "x": "frequency",
               "y": ["road.x_r"], "log_x": true, "log_y": true }} ]
}}"#,
            sys.display()
        ),
    );
    let r = s.run(Some(1), true).unwrap();
    assert_eq!(r.failures(), 0, "{:?}", r.runs[0].error);
    let (s_0, w_1, w_2, v) = (252.8e-6, 2.1, 1.4, 20.0);
    let mu_0 = 1.0 / (2.0 * PI);
    let model = |f: f64| {
        let mu = f / v;
        let w = if mu <= mu_0 { w_1 } else { w_2 };
        s_0 * (mu / mu_0).powf(-w) / v
    };
    for b in &bands {
        let n = 20_000;
        let df = (b[1] - b[0]) / n as f64;
        let var: f64 = (0..n)
            .map(|i| model(b[0] + (i as f64 + 0.5) * df) * df)
            .sum();
        let rms = r
            .column(&format!("road.x_r rms {}-{} Hz", b[0], b[1]))
            .unwrap()[0];
        assert!(
            (rms / var.sqrt() - 1.0).abs() < 0.03,
            "{b:?} Hz: Welch rms {rms:e} m against the model's {:e} m",
            var.sqrt()
        );
    }
    let written = s.write(&r).unwrap();
    let psd_csv =
        std::fs::read_to_string(written.iter().find(|p| p.ends_with("out_psd.csv")).unwrap())
            .unwrap();
    assert!(
        psd_csv.starts_with("frequency,road.x_r @ "),
        "{}",
        &psd_csv[..60]
    );
}

/// A recorder that reduces as it records ([`cosim::Recorder::fold`]) gives the same bits
/// as the study's reduction of the stored columns, for every reduction, over the whole run
/// and over a window, on the coupled quarter car over a bump; it stores only the columns
/// kept, and names a column that is not recorded.
#[test]
fn reductions_on_the_fly_are_the_reductions_of_the_stored_columns() {
    use cosim::recorder::{FoldSpec, Folds};
    use cosim::study::{Reduce, Reduction, reduce, work};
    use std::sync::Arc;

    let sys = cosim::System::load(root().join("examples/quarter_car_bump.json")).unwrap();
    let names = ["body.xddot_s", "body.z", "damper.f", "tire.f"];
    let base = cosim::RunOptions {
        stop: Some(0.5),
        record: Some(names.iter().map(|s| s.to_string()).collect()),
        decimation: Some(1),
        ..cosim::RunOptions::default()
    };
    let (rec, res) = sys.run(&base);
    res.unwrap();
    let rec = rec.unwrap();
    let time = rec.column("time").unwrap();
    let kinds = [
        Reduce::Peak,
        Reduce::Max,
        Reduce::Min,
        Reduce::Rms,
        Reduce::Mean,
        Reduce::Final,
        Reduce::PeakToPeak,
        Reduce::Work,
    ];
    // Whole run, a window between samples, a window of one sample, an empty window.
    let windows = [
        (None, None),
        (Some(0.1), Some(0.30005)),
        (Some(0.2), Some(0.2)),
        (Some(0.7), None),
    ];
    let mut specs = Vec::new();
    let mut want = Vec::new();
    for of in names {
        for reduce_as in kinds {
            for (from, to) in windows {
                let against = (reduce_as == Reduce::Work).then(|| "body.z".to_string());
                let r = Reduction {
                    name: "r".into(),
                    of: of.into(),
                    reduce: reduce_as,
                    over: None,
                    against: against.clone(),
                    from,
                    to,
                    band: 0.05,
                    scale: 1.0,
                };
                let v = rec.column(of).unwrap();
                want.push(match &against {
                    Some(x) => work(&time, &v, &rec.column(x).unwrap(), &r),
                    None => reduce(&time, &v, &r),
                });
                specs.push(FoldSpec {
                    of: of.into(),
                    against,
                    reduce: reduce_as,
                    from,
                    to,
                });
            }
        }
    }
    specs.push(FoldSpec {
        of: "body.x_s".into(),
        against: None,
        reduce: Reduce::Peak,
        from: None,
        to: None,
    });
    let folds = Folds {
        reductions: specs,
        keep: vec!["tire.f".into(), "time".into()],
        last: None,
    };
    let (folded, res) = sys.run(&cosim::RunOptions {
        fold: Some(Arc::new(folds)),
        ..base
    });
    res.unwrap();
    let folded = folded.unwrap();
    for (k, w) in want.iter().enumerate() {
        let got = folded.folded(k).unwrap().unwrap();
        assert!(
            got.to_bits() == w.to_bits() || (got.is_nan() && w.is_nan()),
            "reduction {k}: {got} on the fly, {w} from the stored column"
        );
    }
    assert!(want.iter().any(|w| w.is_nan()) && want.iter().any(|w| !w.is_nan()));
    assert_eq!(folded.folded(want.len()).unwrap(), Err("body.x_s"));
    assert_eq!(folded.headers(), ["time", "tire.f"]);
    assert_eq!(folded.rows(), rec.rows());
    assert_eq!(folded.column("tire.f"), rec.column("tire.f"));
    assert_eq!(folded.column("body.z"), None);
}

/// A frequency run stores only the rows it measures (a ring of the last two periods, or of
/// the last one when the settling periods are given) and its ratios are the bits of the same
/// measurement over a run of the same system that stored every row: for each amplitude
/// measure, automatic and given settling, ratios of two columns and of a repeated one.
#[test]
fn frequency_runs_store_only_the_measured_periods_and_give_the_stored_rows_bits() {
    use cosim::study::{Frequency, measure};
    use std::sync::Arc;

    for amplitude in ["peak", "half_peak_to_peak", "fundamental"] {
        for settle in [
            r#"{ "min_periods": 4, "max_periods": 16 }"#,
            r#"{ "periods": 3 }"#,
        ] {
            let mut s = study(
                &format!("fold-{amplitude}-{}", settle.len()),
                &format!(
                    r#"{{
  "system": "{}",
  "analysis": {{
    "type": "frequency", "parameter": "road.f_exc", "frequencies": [1.5, 4.0],
    "ratios": [ {{ "name": "T_x", "of": "body.x", "over": "road.x_r" }},
                {{ "name": "T_a", "of": "body.xddot", "over": "road.xddot_r", "scale": 2 }},
                {{ "name": "T_z", "of": "body.z", "over": "road.x_r" }} ],
    "amplitude": "{amplitude}", "settle": {settle}, "steps_per_period": 100
  }},
  "csv": "out.csv"
}}"#,
                    system("sdof_damper.json")
                ),
            );
            let r = s.run(Some(1), true).unwrap();
            assert_eq!(r.failures(), 0);
            let h_max = s.system.file.experiment.step;
            let t0 = s.system.file.experiment.start;
            let sweep = s.file.analysis_mut::<Frequency>().unwrap().clone();
            let names: Vec<&str> = sweep.ratios.iter().map(|r| r.name.as_str()).collect();
            for (i, run) in r.runs.iter().enumerate() {
                let text = run.values.last().unwrap();
                let f: f64 = text.parse().unwrap();
                let period = 1.0 / f;
                let n = (sweep.steps_per_period as f64).max((period / h_max).ceil()) as usize;
                let periods = run.periods.unwrap() as f64;
                let opts = cosim::RunOptions {
                    set: vec![("road.f_exc".into(), text.clone())],
                    stop: Some(t0 + (periods + 1.0) * period),
                    step: Some(period / n as f64),
                    record: Some(
                        sweep
                            .ratios
                            .iter()
                            .flat_map(|r| [r.of.clone(), r.over.clone()])
                            .collect(),
                    ),
                    decimation: Some(1),
                    ..cosim::RunOptions::default()
                };
                let all = s.run_system(&opts).unwrap();
                let ring = s
                    .run_system(&cosim::RunOptions {
                        fold: Some(Arc::new(sweep.folds(n))),
                        ..opts.clone()
                    })
                    .unwrap();
                let measured = if sweep.settle.periods.is_some() { 1 } else { 2 };
                // The largest relative change of a ratio over the period before the last.
                let mut change = 0.0f64;
                assert_eq!(ring.rows(), measured * n + 1);
                assert!(all.rows() > 2 * ring.rows(), "{} rows", all.rows());
                for (ratio, name) in sweep.ratios.iter().zip(&names) {
                    let (of, over) = (
                        all.column(&ratio.of).unwrap(),
                        all.column(&ratio.over).unwrap(),
                    );
                    for (h, v) in [(&ratio.of, &of), (&ratio.over, &over)] {
                        let (tail, kept) = (&v[v.len() - ring.rows()..], ring.column(h).unwrap());
                        assert!(
                            tail.iter()
                                .zip(&kept)
                                .all(|(a, b)| a.to_bits() == b.to_bits()),
                            "{h}: the ring is not the last rows"
                        );
                    }
                    let last = |v: &[f64]| measure(&v[v.len() - 1 - n..], sweep.amplitude);
                    let want = ratio.scale * last(&of) / last(&over);
                    let before =
                        |v: &[f64]| measure(&v[v.len() - 1 - 2 * n..v.len() - n], sweep.amplitude);
                    let (now, prev) = (last(&of) / last(&over), before(&of) / before(&over));
                    change = change.max((now - prev).abs() / now.abs().max(1e-300));
                    let got = r.column(name).unwrap()[i];
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "{name} at {f} Hz, {amplitude}: {got} vs {want}"
                    );
                }
                let tol = sweep.settle.tolerance;
                match run.settled {
                    None => assert!(sweep.settle.periods.is_some()),
                    Some(true) => assert!(change <= tol, "{f} Hz: change {change}"),
                    Some(false) => assert!(change > tol && periods == 16.0, "{f} Hz"),
                }
            }
        }
    }
}
