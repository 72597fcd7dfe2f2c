//! Instructions of the master's stepping loop (gungraun: callgrind, deterministic, the change
//! from the last run printed beside each figure). Each case counts `Engine::run` inclusive
//! (the benchmark's entry point is that function: set-up, instantiation, initialization and
//! the result outside it are not counted), so a figure divided by the steps of its case is
//! the cost of one communication step, FMU calls and the FMUs' own work included:
//!
//! - `design_map`: one run of the quarter-car design map (`examples/studies/
//!   design_map_quarter_car.json`: QuarterCarBody, TunableDamper at `damper_model = 2`,
//!   TireRoad; Gauss-Seidel, order-1 extrapolation, 7 links; 2 s in steps of 0.1 ms, so
//!   [`DESIGN_MAP_STEPS`] steps of 3 FMUs), recording the three variables its reductions
//!   read, every point: `derivatives` as the study runs it (the damper and the tire get
//!   their input slopes through `fmi2SetRealInputDerivatives`), `held` with the inputs
//!   held over each step (`RunOptions::hold_inputs`, the line's mean over the step).
//! - `one_fmu`: `cosim run TireRoad.fmu --input T.csv --stop 10 --step 1e-3` (a 1001-row
//!   table of `x_u` and `xdot_u`, [`ONE_FMU_STEPS`] steps, every output recorded at every
//!   point): `held` as FMPy and libcosim drive an FMU, `derivatives` with
//!   `--interpolate-inputs` (the table's slopes over each step).
//!
//! ```text
//! cargo install --locked --version 0.20.1 gungraun-runner   # once; matches the library
//! cargo xtask fmus                                           # the FMUs
//! cargo bench -p cosim --bench engine_instructions
//! ```
//! (the test suite does not run it: benches are not test targets). The figures and the
//! floor of each path are in `docs/performance.md`.

use std::hint::black_box;
use std::path::PathBuf;

use cosim::{Fmu, InputTable, RunOptions, Simulation, System};
use gungraun::{
    Callgrind, EntryPoint, LibraryBenchmarkConfig, library_benchmark, library_benchmark_group, main,
};

/// Steps of a design-map run (2 s at 0.1 ms).
const DESIGN_MAP_STEPS: usize = 20_000;
/// Steps of the one-FMU run (10 s at 1 ms).
const ONE_FMU_STEPS: usize = 10_000;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The quarter car and the options of one design-map run (the grid's first point).
fn design_map(hold_inputs: bool) -> (System, RunOptions) {
    let system = System::load(root().join("examples/quarter_car_bump.json")).unwrap();
    let set = [
        ("damper.damper_model", "2"),
        ("damper.nu", "0.5"),
        ("tire.v", "5"),
        ("tire.r", "0.01"),
    ];
    let opts = RunOptions {
        set: set.iter().map(|&(k, v)| (k.into(), v.into())).collect(),
        stop: Some(DESIGN_MAP_STEPS as f64 * 1e-4),
        step: Some(1e-4),
        record: Some(vec![
            "body.xddot_s".into(),
            "body.z".into(),
            "tire.f".into(),
        ]),
        hold_inputs,
        ..RunOptions::default()
    };
    (system, opts)
}

/// TireRoad driven by a 1001-row input table of its two Real inputs, initialized.
fn one_fmu(interpolate: bool) -> Simulation {
    let fmu = Fmu::open(cosim::system::workspace_fmu_dir().join("TireRoad.fmu")).unwrap();
    let mut csv = String::from("time,x_u,xdot_u\n");
    for i in 0..=1000 {
        let t = i as f64 * 0.01;
        csv += &format!("{t},{},{}\n", 1e-3 * t.sin(), 1e-3 * t.cos());
    }
    let table = InputTable::parse(&csv).unwrap();
    let record = vec![fmu.info.outputs().map(|v| v.name.clone()).collect()];
    let slave = fmu.instantiate("tire", false).unwrap();
    let mut sim = Simulation::new(vec![slave], Some(table), interpolate, record).unwrap();
    sim.initialize(None, 0.0, None).unwrap();
    sim
}

/// Count `Engine::run` only.
fn engine_run() -> LibraryBenchmarkConfig {
    let mut c = LibraryBenchmarkConfig::default();
    c.tool(
        Callgrind::default().entry_point(EntryPoint::Custom("cosim::engine::Engine::run".into())),
    );
    c
}

#[library_benchmark(config = engine_run())]
#[bench::derivatives(args = (false), setup = design_map)]
#[bench::held(args = (true), setup = design_map)]
fn design_map_run((system, opts): (System, RunOptions)) -> usize {
    let (rec, result) = system.run(&opts);
    assert_eq!(result.unwrap().steps, DESIGN_MAP_STEPS);
    black_box(rec.unwrap().rows())
}

#[library_benchmark(config = engine_run())]
#[bench::held(args = (false), setup = one_fmu)]
#[bench::derivatives(args = (true), setup = one_fmu)]
fn one_fmu_run(mut sim: Simulation) -> usize {
    sim.run(0.0, ONE_FMU_STEPS as f64 * 1e-3, 1e-3, 1).unwrap();
    black_box(sim.recorder.rows())
}

library_benchmark_group!(name = design_map_group, benchmarks = design_map_run);
library_benchmark_group!(name = one_fmu_group, benchmarks = one_fmu_run);
main!(library_benchmark_groups = design_map_group, one_fmu_group);
