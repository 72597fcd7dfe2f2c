//! The master's own overhead per FMU per step, with TireRoad at road = flat: its doStep
//! does nothing but bookkeeping, so it is the trivial FMU.
//!
//! (a) `fmi_calls`: the FMI calls any master must make per step, straight through
//!     [`Slave`] (a length check and a status match over the raw binding): set 2 inputs,
//!     get 4 Real + 1 Boolean outputs, doStep.
//! (b) `simulation_advance`: [`Simulation::advance`] doing the same calls from an input
//!     table, plus interpolation, the loop and recording the row to the in-memory buffer.
//! The overhead is (b) - (a); the target is at most 200 ns. Baselines on this machine:
//! FMPy's Python loop about 3-5 us per doStep + getReal, libcosim 20-60 us per FMU step.
//!
//! Instruction counts of the same path, deterministic where the timings are not (callgrind,
//! `cosim run TireRoad.fmu --input T.csv --interpolate-inputs --stop 10 --step 1e-3` with a
//! 1001-row table, `Engine::run` inclusive, 10,000 steps): 1664 per step. Of these, 1301 are
//! the FMU's calls and the table's interpolation (`fmi2DoStep` 325, `fmi2GetReal` 249,
//! `fmi2GetBoolean` 142, `fmi2SetReal` 110, `Slave::set_real_input_derivatives` 163,
//! `InputTable::sample` 312), leaving 363 for the engine's loop and the row. The loop of
//! `Simulation::run` before the stepping engine (e6c50ae) took 1678 with the same FMU.
//!
//! `cargo bench -p cosim --bench overhead -- --warm-up-time 1 --measurement-time 3`
//! (needs `TireRoad.fmu` from `cargo xtask fmus`).

use std::time::{Duration, Instant};

use cosim::{Fmu, InputTable, Simulation, Slave};
use criterion::{Criterion, criterion_group, criterion_main};

fn slave(fmu: &Fmu) -> Slave {
    fmu.instantiate("tire", false).unwrap()
}

fn initialized(mut s: Slave) -> Slave {
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

fn bench(c: &mut Criterion) {
    let path = cosim::system::workspace_fmu_dir().join("TireRoad.fmu");
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmus` first",
        path.display()
    );
    let fmu = Fmu::open(&path).unwrap();
    let h = 1e-3;
    let mut g = c.benchmark_group("per_step");

    let mut s = initialized(slave(&fmu));
    let vr = |n: &str| fmu.info.variable(n).unwrap().vr;
    let inputs = [vr("x_u"), vr("xdot_u")];
    let reals = [vr("f"), vr("x_r"), vr("xdot_r"), vr("xddot_r")];
    let bools = [vr("contact")];
    let (mut y, mut b) = ([0.0; 4], [0; 1]);
    let mut i = 0u64;
    g.bench_function("a_fmi_calls", |bch| {
        bch.iter(|| {
            let t = i as f64 * h;
            s.set_real(&inputs, &[1e-3, 0.0]).unwrap();
            s.get_real(&reals, &mut y).unwrap();
            s.get_boolean(&bools, &mut b).unwrap();
            s.do_step(t, h).unwrap();
            i += 1;
            std::hint::black_box(&y);
        })
    });
    drop(s);

    let table = InputTable::parse("time,x_u,xdot_u\n0,0,0\n1,1e-3,1e-3\n").unwrap();
    let record = fmu.info.outputs().map(|v| v.name.clone()).collect();
    let mut sim = Simulation::new(vec![slave(&fmu)], Some(table), false, vec![record]).unwrap();
    sim.initialize(None, 0.0, None).unwrap();
    let mut i = 0u64;
    g.bench_function("b_simulation_advance", |bch| {
        bch.iter_custom(|iters| {
            sim.recorder.clear();
            sim.recorder.reserve(iters as usize);
            let start = Instant::now();
            for _ in 0..iters {
                sim.advance(i as f64 * h, h, true).unwrap();
                i += 1;
            }
            let d: Duration = start.elapsed();
            assert_eq!(sim.recorder.rows(), iters as usize);
            d
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
