//! No allocation per communication step on the FMU side: for every FMU, in FMI 2.0 (inputs
//! set with their derivatives, as `cosim` drives a slave, and held, as FMPy and libcosim do)
//! and in FMI 3.0, the calls of a communication step (set the Real inputs, `doStep`, get
//! every Real output) allocate nothing, counted by a global allocator that counts the
//! allocations of the calling thread (so the tests of this binary may run in parallel).

#[path = "support/per_thread_alloc.rs"]
mod per_thread_alloc;
mod support;

use per_thread_alloc::allocations;
use support::fmi3::{FMI3_OK, Fmu3, every_fmu3};
use support::*;
use suspension::model::Causality;

/// Steps measured (after as many not measured, which may fill caches sized once).
const STEPS: usize = 500;

/// The inputs of step `k`, and their derivatives: a different small value per input.
fn drive(k: usize, inputs: &[u32], u: &mut [f64], du: &mut [f64]) {
    for ((&r, u), du) in inputs.iter().zip(u).zip(du) {
        let phase = 0.7 * k as f64 + 1.3 * r as f64;
        *u = 1e-3 * phase.sin();
        *du = 2e-2 * phase.cos();
    }
}

/// The communication steps of one FMU (`step(k)`): [`STEPS`] not measured, then as many
/// that must allocate nothing.
fn assert_no_allocation(identifier: &str, mut step: impl FnMut(usize)) {
    (0..STEPS).for_each(&mut step);
    let n = allocations(|| (STEPS..2 * STEPS).for_each(&mut step));
    assert_eq!(n, 0, "{identifier}: {n} allocations in {STEPS} steps");
}

/// The Real inputs and outputs of `target`, and buffers for the inputs, their derivatives
/// and the outputs.
#[allow(clippy::type_complexity)]
fn signals(target: &Target) -> (Vec<u32>, Vec<u32>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (inputs, outputs) = (
        target.vrs(Causality::Input, true),
        target.vrs(Causality::Output, true),
    );
    let (u, du, y) = (
        vec![0.0; inputs.len()],
        vec![0.0; inputs.len()],
        vec![0.0; outputs.len()],
    );
    (inputs, outputs, u, du, y)
}

fn fmi2_steps(rates: bool) {
    for target in every_fmu() {
        let f = Fmu::new(target);
        f.initialize();
        let (inputs, outputs, mut u, mut du, mut y) = signals(&target);
        let orders = vec![1; inputs.len()];
        let h = target.step;
        assert_no_allocation(target.identifier, |k| {
            drive(k, &inputs, &mut u, &mut du);
            let mut ok = f.set_reals(&inputs, &u) == FMI2_OK;
            if rates {
                ok &= f.set_input_derivatives(&inputs, &orders, &du) == FMI2_OK;
            }
            ok &= f.step(k as f64 * h, h) == FMI2_OK;
            ok &= f.get_reals_into(&outputs, &mut y) == FMI2_OK;
            assert!(ok, "{}: step {k}: {}", target.identifier, f.last_error());
        });
    }
}

#[test]
fn fmi2_steps_with_input_derivatives_allocate_nothing() {
    fmi2_steps(true);
}

#[test]
fn fmi2_steps_with_inputs_held_allocate_nothing() {
    fmi2_steps(false);
}

#[test]
fn fmi3_steps_allocate_nothing() {
    for (target, api) in every_fmu3() {
        let f = Fmu3::with_logging(target, api, false);
        f.initialize();
        let (inputs, outputs, mut u, mut du, mut y) = signals(&target);
        let h = target.step;
        assert_no_allocation(target.identifier, |k| {
            drive(k, &inputs, &mut u, &mut du);
            let mut ok = f.set_float64s(&inputs, &u) == FMI3_OK;
            ok &= f.step(k as f64 * h, h) == FMI3_OK;
            ok &= f.get_float64s_into(&outputs, &mut y) == FMI3_OK;
            assert!(ok, "{}: step {k}: {}", target.identifier, f.last_error());
        });
    }
}
