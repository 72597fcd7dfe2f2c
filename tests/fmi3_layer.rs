//! The FMI 3.0 layer through its C API in process (`suspension::fmi3::api::*` behind C
//! function pointers, exactly what the `export_fmi3!` symbols are; the shared harness
//! `tests/support`): the lifecycle, typed access, `time`, state save/restore, and the
//! agreement with the FMI 2.0 layer of the same models.

mod support;

use support::fmi3::*;
use support::{FMI2_OK, Fmu, every_fmu};
use suspension::components::TireRoad;
use suspension::model::Causality;

#[test]
fn instantiate_initialize_step_and_read() {
    let f = Fmu3::of::<TireRoad>();
    let h = f.target.step;
    f.initialize();
    let t_vr = f.time_vr();
    assert_eq!(f.float64(t_vr), 0.0);
    let outputs = f.target.vrs(Causality::Output, true);
    for k in 0..10 {
        let (s, o) = f.step_outcome(k as f64 * h, h);
        assert_eq!(s, FMI3_OK, "{:?}", f.messages());
        assert_eq!(
            o,
            StepOutcome {
                event_handling_needed: FMI3_FALSE,
                terminate_simulation: FMI3_FALSE,
                early_return: FMI3_FALSE,
                last_successful_time: k as f64 * h + h
            }
        );
    }
    assert_eq!(f.float64(t_vr), 9.0 * h + h);
    let (s, y) = f.get_float64s(&outputs);
    assert_eq!(s, FMI3_OK);
    assert!(y.iter().all(|x| x.is_finite()));
}

/// Every component, FMI 3.0 against FMI 2.0 in process, under the same piecewise-constant
/// inputs (set at each communication point, no input derivatives on the 2.0 side): every
/// variable and output derivative bit for bit after every step.
#[test]
fn fmi3_agrees_with_fmi2_bit_for_bit_under_held_inputs() {
    for ((target, api3), target2) in every_fmu3().into_iter().zip(every_fmu()) {
        let id = target.identifier;
        assert_eq!(id, target2.identifier);
        let (f3, f2) = (Fmu3::new(target, api3), Fmu::new(target2));
        f3.initialize();
        f2.initialize();
        let h = target.step;
        let inputs = target.vrs(Causality::Input, true);
        for k in 0..50 {
            let u: Vec<f64> = inputs
                .iter()
                .map(|&r| 1e-3 * (0.7 * k as f64 + 1.3 * r as f64).sin())
                .collect();
            assert_eq!(f3.set_float64s(&inputs, &u), FMI3_OK, "{id}");
            assert_eq!(f2.set_reals(&inputs, &u), FMI2_OK, "{id}");
            let t = k as f64 * h;
            assert_eq!(f3.step(t, h), FMI3_OK, "{id}: {:?}", f3.messages());
            assert_eq!(f2.step(t, h), FMI2_OK, "{id}: {:?}", f2.messages());
            let mut seen3 = f3.observe();
            let time = seen3.pop().unwrap();
            assert_eq!(time.2, (t + h).to_bits(), "{id}: time");
            let seen2 = f2.observe();
            // The 2.0 list ends with lastSuccessfulTime and terminated.
            let seen2 = &seen2[..seen2.len() - 2];
            assert_eq!(seen3.len(), seen2.len(), "{id}");
            for (a, b) in seen3.iter().zip(seen2) {
                assert_eq!((&a.0, a.1, a.2), (&b.0, b.1, b.2), "{id} at step {k}");
            }
        }
    }
}
