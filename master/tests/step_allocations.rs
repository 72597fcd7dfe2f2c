//! No allocation per communication step in the master: a run of `2 N` steps allocates
//! exactly as often as one of `N` (set-up, instantiation, the recorder's one reservation and
//! the result are the same for both), counted by a global allocator that counts the
//! allocations of the calling thread (so the tests of this binary may run in parallel).
//! The FMUs' own allocations are not counted: each library has its own allocator (their
//! steps are checked by the root crate's `tests/step_allocations.rs`). Needs the FMUs of
//! `cargo xtask fmus`.
//!
//! Paths: the coupled quarter car of the design map (three FMUs, Gauss-Seidel, order-1
//! extrapolation) with input derivatives (the default) and with inputs held, every point
//! recorded, and the one-FMU run of `cosim run X.fmu --input` (an input table).

use std::path::PathBuf;

use cosim::{Fmu, InputTable, RunOptions, Simulation, System};

#[path = "../../tests/support/per_thread_alloc.rs"]
mod per_thread_alloc;
use per_thread_alloc::allocations;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The communication step of the design map.
const H: f64 = 1e-4;
/// Steps of the shorter run (the longer has twice as many).
const N: usize = 2000;

/// The allocations of a run of `n` steps by `run`, for `n = N` and `2 N`: they must be equal.
fn assert_none_per_step(what: &str, mut run: impl FnMut(usize)) {
    run(N); // warm-up: one-time initializations (the logger's registry, thread locals)
    let short = allocations(|| run(N));
    let long = allocations(|| run(2 * N));
    assert!(short > 0, "{what}: the counter counts nothing");
    assert_eq!(
        long,
        short,
        "{what}: {long} allocations in {} steps against {short} in {N}",
        2 * N
    );
}

fn quarter_car(hold_inputs: bool) {
    let system = System::load(root().join("examples/quarter_car_bump.json")).unwrap();
    let what = if hold_inputs {
        "quarter car, inputs held"
    } else {
        "quarter car, input derivatives"
    };
    assert_none_per_step(what, |n| {
        let opts = RunOptions {
            set: vec![("damper.damper_model".into(), "2".into())],
            stop: Some(n as f64 * H),
            step: Some(H),
            hold_inputs,
            ..RunOptions::default()
        };
        let (rec, result) = system.run(&opts);
        let stats = result.unwrap();
        assert_eq!(stats.steps, n);
        assert_eq!(rec.unwrap().rows(), n + 1);
    });
}

#[test]
fn coupled_quarter_car_with_input_derivatives_allocates_nothing_per_step() {
    quarter_car(false);
}

#[test]
fn coupled_quarter_car_with_inputs_held_allocates_nothing_per_step() {
    quarter_car(true);
}

#[test]
fn one_fmu_with_an_input_table_allocates_nothing_per_step() {
    let path = cosim::system::workspace_fmu_dir().join("TireRoad.fmu");
    let fmu = Fmu::open(&path).unwrap();
    let table = InputTable::parse("time,x_u,xdot_u\n0,0,0\n0.1,1e-3,1e-2\n1,0,0\n").unwrap();
    let record: Vec<String> = fmu.info.outputs().map(|v| v.name.clone()).collect();
    assert_none_per_step("TireRoad with an input table", |n| {
        let slave = fmu.instantiate("tire", false).unwrap();
        let mut sim = Simulation::new(
            vec![slave],
            Some(table.clone()),
            false,
            vec![record.clone()],
        )
        .unwrap();
        sim.initialize(None, 0.0, None).unwrap();
        sim.run(0.0, n as f64 * H, H, 1).unwrap();
        assert_eq!(sim.recorder.rows(), n + 1);
        sim.terminate().unwrap();
    });
}
