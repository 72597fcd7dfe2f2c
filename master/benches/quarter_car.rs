//! The quarter car over the bump (`examples/quarter_car_bump.json`: QuarterCarBody +
//! TunableDamper + TireRoad, 2 s simulated, 0.1 ms step, 8 variables recorded every step,
//! Gauss-Seidel with first-order extrapolation). Target: at most 50 ms per run, with
//! instantiation and initialization included (the model descriptions are read once).
//!
//! `cargo bench -p cosim --bench quarter_car -- --warm-up-time 1 --measurement-time 5`
//! (needs the FMUs of `cargo xtask fmus`).

use std::path::PathBuf;
use std::time::Duration;

use cosim::{RunOptions, System};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/quarter_car_bump.json");
    let sys = System::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let opts = RunOptions::default();
    let mut g = c.benchmark_group("system");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function("quarter_car_bump_2s_0.1ms", |b| {
        b.iter(|| {
            let (rec, res) = sys.run(&opts);
            res.unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(rec.unwrap().rows(), 20001);
        })
    });
    // Master overhead: three trivial FMUs (TireRoad, road = flat) in a chain, 20000
    // steps, 2 Real connections each and 2 variables of each recorded every step.
    // Per FMU per step = time / 60000; subtract the raw FMI calls of `overhead`
    // (a_fmi_calls) for the master's own share.
    let trivial = System::new(
        cosim::SystemFile::parse(
            r#"{ "components": [
              { "name": "a", "fmu": "TireRoad" }, { "name": "b", "fmu": "TireRoad" },
              { "name": "c", "fmu": "TireRoad" } ],
            "connections": [
              { "from": "a.x_r", "to": "b.x_u" }, { "from": "a.xdot_r", "to": "b.xdot_u" },
              { "from": "b.x_r", "to": "c.x_u" }, { "from": "b.xdot_r", "to": "c.xdot_u" },
              { "from": "c.x_r", "to": "a.x_u" }, { "from": "c.xdot_r", "to": "a.xdot_u" } ],
            "experiment": { "stop": 2, "step": 1e-4, "extrapolation": 1 },
            "recording": { "variables": [ "a.f", "a.x_r", "b.f", "b.x_r", "c.f", "c.x_r" ] } }"#,
        )
        .unwrap(),
        path.parent().unwrap().to_path_buf(),
    )
    .unwrap();
    g.bench_function("trivial_3_fmus_20000_steps", |b| {
        b.iter(|| {
            let (rec, res) = trivial.run(&opts);
            res.unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(rec.unwrap().rows(), 20001);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
