//! Design-map studies: ratios to a baseline against separately run baselines, instances
//! reused through `fmi2Reset` bit-identical to fresh ones, shards merged byte-identical to
//! the whole study, and the heat-map plot. Needs the FMUs of `cargo xtask fmus`.

use std::path::PathBuf;

use cosim::study::Shard;
use cosim::{RunOptions, Study};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cosim-design-map-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A reduced design map of the quarter car over the bump (0.4 s): nu x speed x radius,
/// with one speed (v = -2) that the TireRoad FMU rejects, so failed runs and failed
/// baseline runs are part of every comparison.
fn small(name: &str, plots: &str) -> Study {
    let d = dir(name);
    let p = d.join("study.json");
    std::fs::write(
        &p,
        format!(
            r#"{{
  "title": "small design map",
  "system": "{}",
  "set": {{ "damper.damper_model": 2 }},
  "stop": 0.4,
  "grid": [
    {{ "parameter": "damper.nu", "values": [0.5, 1.0, 2.0] }},
    {{ "parameter": "tire.v", "values": [10, -2, 25] }},
    {{ "parameter": "tire.r", "values": [0.05, 0.1016] }}
  ],
  "baseline": {{ "label": "fixed orifice", "set": {{ "damper.damper_model": 1 }},
                 "without": ["damper.nu"] }},
  "analysis": {{ "type": "transient", "reductions": [
    {{ "name": "peak_xddot_s", "of": "body.xddot_s", "reduce": "peak" }},
    {{ "name": "rms_xddot_s", "of": "body.xddot_s", "reduce": "rms" }},
    {{ "name": "peak_z", "of": "body.z", "reduce": "peak" }},
    {{ "name": "peak_f_t", "of": "tire.f", "reduce": "peak" }} ] }},
  "csv": "out.csv",
  "plots": [{plots}]
}}"#,
            root().join("examples/quarter_car_bump.json").display()
        ),
    )
    .unwrap();
    Study::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn csv(r: &cosim::StudyResult) -> String {
    let mut v = Vec::new();
    r.write_csv(&mut v).unwrap();
    String::from_utf8(v).unwrap()
}

/// The peak |body.xddot_s| of one plain `System::run` (the study's independent truth).
fn peak_accel(s: &Study, set: &[(&str, &str)]) -> f64 {
    let opts = RunOptions {
        set: set
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        stop: Some(0.4),
        record: Some(vec!["body.xddot_s".into()]),
        ..RunOptions::default()
    };
    let (rec, res) = s.system.run(&opts);
    res.unwrap_or_else(|e| panic!("{e}"));
    rec.unwrap()
        .column("body.xddot_s")
        .unwrap()
        .iter()
        .fold(0.0, |m: f64, x| m.max(x.abs()))
}

#[test]
fn ratios_divide_by_the_baseline_at_the_same_speed_and_road() {
    let s = small("ratios", "");
    let r = s.run(Some(2), true).unwrap();
    assert_eq!(r.runs.len(), 18);
    let b = r.baseline.as_ref().expect("baseline runs");
    assert_eq!(b.parameter_columns, ["tire.v", "tire.r"]);
    assert_eq!(b.runs.len(), 6);
    assert_eq!(r.failures(), 6, "every nu at v = -2");
    assert_eq!(b.failures(), 2);
    let col = |n: &str| r.number_columns.iter().position(|c| c == n).unwrap();
    let (peak, ratio) = (col("peak_xddot_s"), col("peak_xddot_s_ratio"));
    for run in &r.runs {
        let (nu, v, radius) = (&run.values[0], &run.values[1], &run.values[2]);
        if v == "-2" {
            assert!(
                run.error.as_ref().unwrap().contains("tire"),
                "{:?}",
                run.error
            );
            assert!(run.numbers.iter().all(|x| x.is_nan()));
            continue;
        }
        let own = peak_accel(
            &s,
            &[
                ("damper.damper_model", "2"),
                ("damper.nu", nu),
                ("tire.v", v),
                ("tire.r", radius),
            ],
        );
        let fixed = peak_accel(
            &s,
            &[
                ("damper.damper_model", "1"),
                ("tire.v", v),
                ("tire.r", radius),
            ],
        );
        assert_eq!(run.numbers[peak], own, "{:?}", run.values);
        assert_eq!(run.numbers[ratio], own / fixed, "{:?}", run.values);
    }
    let text = csv(&r);
    let head = text.lines().next().unwrap();
    assert_eq!(
        head,
        "damper.nu,tire.v,tire.r,peak_xddot_s,rms_xddot_s,peak_z,peak_f_t,peak_xddot_s_ratio,\
         rms_xddot_s_ratio,peak_z_ratio,peak_f_t_ratio,error"
    );
    let written = s.write(&r).unwrap();
    let base = std::fs::read_to_string(&written[1]).unwrap();
    assert!(written[1].ends_with("out_baseline.csv"));
    assert!(base.starts_with("tire.v,tire.r,peak_xddot_s,"), "{base}");
    assert_eq!(base.lines().count(), 7);
}

#[test]
fn reused_instances_give_bit_identical_results() {
    let mut s = small("reuse", "");
    let reused = csv(&s.run(Some(2), true).unwrap());
    // Again on the same (now warm) pool, in one thread: every run gets another's instances.
    let again = csv(&s.run(Some(1), true).unwrap());
    s.reuse_instances = false;
    let fresh = csv(&s.run(Some(2), true).unwrap());
    assert_eq!(reused, fresh);
    assert_eq!(again, fresh);
    // Failures keep the FMU's own reason, not a previous run's log lines.
    let failed: Vec<&str> = fresh.lines().filter(|l| l.contains(",-2,")).collect();
    assert_eq!(failed.len(), 6);
    assert!(
        failed
            .iter()
            .all(|l| l.contains("tire") && l.matches("[ERROR]").count() == 1),
        "{failed:?}"
    );
}

#[test]
fn shards_merge_to_the_bytes_of_the_whole_study() {
    let s = small("shards", "");
    let whole = csv(&s.run(Some(2), true).unwrap());
    let d = dir("shards-files");
    let n = 5;
    let total = s.run_count().unwrap();
    assert_eq!(total, 24);
    let mut files = Vec::new();
    // Shards in reverse order, one of them twice: the merge does not care.
    for k in (1..=n).rev().chain([3]) {
        let mut w = Vec::new();
        let failed = s.run_shard(Shard { k, n }, Some(1), true, &mut w).unwrap();
        let range = Shard { k, n }.range(total);
        assert_eq!(String::from_utf8_lossy(&w).lines().count(), range.len() + 1);
        assert!(failed <= range.len());
        let p = d.join(format!("s{k}_{}.jsonl", files.len()));
        std::fs::write(&p, w).unwrap();
        files.push(p);
    }
    let merged = s.merge(&files).unwrap();
    assert_eq!(csv(&merged), whole);
    let mut b1 = Vec::new();
    merged
        .baseline
        .as_ref()
        .unwrap()
        .write_csv(&mut b1)
        .unwrap();
    let mut b2 = Vec::new();
    s.run(Some(1), true)
        .unwrap()
        .baseline
        .unwrap()
        .write_csv(&mut b2)
        .unwrap();
    assert_eq!(b1, b2);
    // A gap, and shards of another study, are refused with the reason.
    let e = s.merge(&files[1..5]).err().unwrap().to_string();
    assert!(e.contains("are in no shard"), "{e}");
    let other = small("shards-other", "");
    let text = std::fs::read_to_string(&files[0])
        .unwrap()
        .replace("\"10\"", "\"11\"");
    let bad = d.join("bad.jsonl");
    std::fs::write(&bad, text).unwrap();
    let mut all = files.clone();
    all.push(bad);
    let e = other.merge(&all).err().unwrap().to_string();
    assert!(e.contains("another study") || e.contains("differs"), "{e}");
}

#[test]
fn heat_map_draws_panels_and_refuses_what_it_cannot_show() {
    let good = r#"{ "kind": "heatmap", "file": "map.png", "title": "ratio",
        "x": "tire.v", "y": ["damper.nu"], "color": "rms_xddot_s_ratio",
        "panels": "tire.r", "best": "min" }"#;
    let s = small("heatmap", good);
    let r = s.run(Some(2), true).unwrap();
    let written = s.write(&r).unwrap();
    let png = std::fs::read(written.last().unwrap()).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 20_000,
        "{} bytes",
        png.len()
    );
    for (spec, want) in [
        (
            r#""color": "nope", "panels": "tire.r""#,
            "not a result column",
        ),
        (r#""color": "peak_z""#, "tire.r has 2 values"),
        (
            r#""color": "peak_z", "panels": "tire.r", "panel_values": [0.3]"#,
            "not a value of tire.r",
        ),
    ] {
        let s = small(
            "heatmap-bad",
            &format!(
                r#"{{ "kind": "heatmap", "file": "bad.png", "title": "t", "x": "tire.v",
                    "y": ["damper.nu"], {spec} }}"#
            ),
        );
        let e = s.write(&r).err().unwrap().to_string();
        assert!(e.contains(want), "{spec}: {e}");
    }
}
