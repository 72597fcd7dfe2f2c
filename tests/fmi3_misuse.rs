//! Misuse of the FMI 3.0 C API, on every FMU of the product, through the shared harness
//! (`tests/support`): the random call sequences of `tests/fmi2_misuse.rs` against the FMI 3.0
//! state table (`support/misuse.rs`, shared), typed access to variables of another type,
//! the read-only `time`, the arguments FMI 3.0 adds, and FMU states saved, serialized and
//! restored bit for bit.

#[path = "support/misuse.rs"]
mod misuse;
mod support;

use std::ffi::CString;

use proptest::prelude::*;
use support::Target;
use support::fmi3::*;
use suspension::components;
use suspension::model::{Causality, Kind};

#[test]
fn harness_covers_every_fmu() {
    let ids: Vec<_> = every_fmu3().iter().map(|t| t.0.identifier).collect();
    let expected: Vec<_> = components::FMUS.iter().map(|e| e.identifier).collect();
    assert_eq!(ids, expected);
}

/// Initialized, then `n` steps with piecewise-constant inputs (all asserted to succeed).
fn driven(target: Target, api: Api3, n: usize) -> Fmu3 {
    let f = Fmu3::new(target, api);
    f.initialize();
    for k in 0..n {
        drive(&f, k);
    }
    f
}

/// Step `k` from t = k h: every Real input set to a small value (different per input and
/// step), then `fmi3DoStep(k h, h)`; asserts success.
fn drive(f: &Fmu3, k: usize) {
    let (inputs, h) = (f.target.vrs(Causality::Input, true), f.target.step);
    let u: Vec<f64> = inputs
        .iter()
        .map(|&r| 1e-3 * (0.7 * k as f64 + 1.3 * r as f64).sin())
        .collect();
    assert_eq!(f.set_float64s(&inputs, &u), FMI3_OK, "{:?}", f.messages());
    assert_eq!(f.step(k as f64 * h, h), FMI3_OK, "{:?}", f.messages());
}

/// What a master sees from a state: every getter now, then after each of three more steps.
fn future(f: &Fmu3, from: usize) -> Vec<(String, fmi3Status, u64)> {
    let mut seen = f.observe();
    for k in from..from + 3 {
        drive(f, k);
        seen.extend(f.observe());
    }
    seen
}

/// `fmi3GetFMUState`, three steps, `fmi3SetFMUState`, the same three steps: every getter,
/// bit for bit; and a state serialized, freed, deserialized into a fresh instance gives the
/// same future there.
#[test]
fn fmu_states_restore_bit_for_bit() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let f = driven(target, api, 5);
        let s = f.get_state();
        let first = future(&f, 5);
        assert_eq!(f.set_state(s), FMI3_OK, "{id}: {:?}", f.messages());
        assert!(future(&f, 5) == first, "{id}: restored state differs");
        let (st, bytes) = f.try_serialize(s);
        assert_eq!(st, FMI3_OK, "{id}");
        f.free_state(s);
        let g = Fmu3::new(target, api);
        let (st, s2) = g.deserialize(&bytes);
        assert_eq!(st, FMI3_OK, "{id}: {:?}", g.messages());
        assert_eq!(g.set_state(s2), FMI3_OK, "{id}: {:?}", g.messages());
        assert!(future(&g, 5) == first, "{id}: deserialized state differs");
        // A corrupted buffer is an error with a reason, never a wrong state.
        let mut bad = bytes.clone();
        let last = bad.len() - 1;
        bad[last] ^= 1;
        assert_eq!(g.deserialize(&bad).0, FMI3_ERROR, "{id}");
        assert!(g.last_error().contains("fmi3DeserializeFMUState"), "{id}");
    }
}

/// Every typed getter and setter on every variable: only the variable's own FMI 3.0 type
/// (Float64, Int32, Int64 for enumerations, Boolean) is accepted; the others answer
/// `fmi3Error` naming the variable, and a rejected set changes nothing.
#[test]
fn typed_access_to_a_variable_of_another_type_is_an_error() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let f = driven(target, api, 2);
        for v in target.vars {
            let r = [v.vr];
            let own = match v.kind {
                Kind::Real => 0,
                Kind::Integer => 1,
                Kind::Enumeration(_) => 2,
                Kind::Boolean => 3,
            };
            let gets = [
                f.get_float64s(&r).0,
                f.get_int32s(&r).0,
                f.get_int64s(&r).0,
                f.get_booleans(&r).0,
            ];
            for (i, st) in gets.into_iter().enumerate() {
                let want = if i == own { FMI3_OK } else { FMI3_ERROR };
                assert_eq!(st, want, "{id}: getter {i} of {} ({:?})", v.name, v.kind);
                if i != own {
                    assert!(f.last_error().contains(v.name), "{id}: {}", f.last_error());
                }
            }
            let before = f.fingerprint();
            let sets = [
                (0, f.set_float64s(&r, &[0.5])),
                (1, f.set_int32s(&r, &[1])),
                (2, f.set_int64s(&r, &[1])),
                (3, f.set_booleans(&r, &[1])),
            ];
            for (i, st) in sets {
                if i != own {
                    assert_eq!(st, FMI3_ERROR, "{id}: setter {i} of {}", v.name);
                }
            }
            if !sets.iter().any(|&(i, st)| i == own && st == FMI3_OK) {
                assert!(
                    f.fingerprint() == before,
                    "{id}: rejected sets of {} changed it",
                    v.name
                );
            }
        }
    }
}

/// `time` reads as the FMU's time in every state where values may be read, and no setter
/// takes it; an enumeration set out of its item range (or of i32) is refused.
#[test]
fn time_is_read_only_and_enumerations_take_their_items() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let f = Fmu3::new(target, api);
        let t = f.time_vr();
        assert_eq!(f.get_float64s(&[t]).0, FMI3_ERROR, "{id}: Instantiated");
        // Every refusal leaves the instance in the Error state (FMI 3.0 section 2.3.1): a
        // reset, or a restore of the state saved before, continues.
        assert_eq!(f.reset(), FMI3_OK);
        assert_eq!(f.enter_init_with(None, 2.5, Some(3.0)), FMI3_OK);
        assert_eq!(f.float64(t), 2.5, "{id}");
        assert_eq!(f.exit_init(), FMI3_OK);
        assert_eq!(f.step(2.5, 0.25), FMI3_OK, "{id}: {:?}", f.messages());
        assert_eq!(f.float64(t), 2.75, "{id}");
        let saved = f.get_state();
        assert_eq!(f.set_float64s(&[t], &[1.0]), FMI3_ERROR, "{id}");
        assert!(f.last_error().contains("time"), "{id}");
        assert_eq!(f.float64(t), 2.75, "{id}: Error state");
        assert_eq!(f.set_state(saved), FMI3_OK);
        assert_eq!(f.get_int32s(&[t]).0, FMI3_ERROR, "{id}");
        assert_eq!(f.set_state(saved), FMI3_OK);
        assert_eq!(f.float64(t), 2.75, "{id}");
        for v in target.vars {
            if let Kind::Enumeration(e) = v.kind {
                let n = e.items.len() as i64;
                for bad in [0, n + 1, 1 << 40] {
                    assert_eq!(
                        f.set_int64s(&[v.vr], &[bad]),
                        FMI3_ERROR,
                        "{id}: {}",
                        v.name
                    );
                    assert_eq!(f.set_state(saved), FMI3_OK);
                }
            }
        }
        f.free_state(saved);
        assert_eq!(f.terminate(), FMI3_OK);
        assert_eq!(f.float64(t), 2.75, "{id}: Terminated");
    }
}

/// The arguments FMI 3.0 adds: `nValues` must equal the number of value references (every
/// variable is a scalar), `eventModeUsed` and required intermediate variables are refused at
/// instantiation (no Event Mode, no intermediate update), a stale instantiation token too;
/// each with a logged reason.
#[test]
fn fmi3_arguments_are_checked() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let token = CString::new((target.guid)()).unwrap();
        for (token, event, required) in [
            (token.as_c_str(), true, &[][..]),
            (token.as_c_str(), false, &[0u32][..]),
            (c"{00000000-0000-0000-0000-000000000000}", false, &[][..]),
        ] {
            let (c, log) = instantiate3(&api, token, event, required);
            assert!(c.is_null(), "{id}");
            let log = log.0.lock().unwrap();
            assert!(
                log.iter()
                    .any(|(s, m)| *s == FMI3_ERROR && m.contains("fmi3InstantiateCoSimulation")),
                "{id}: {log:?}"
            );
        }
        let f = driven(target, api, 1);
        let out = target.vrs(Causality::Output, true);
        let mut x = vec![0.0; out.len() + 1];
        let st = unsafe {
            (f.api.get_float64)(f.c, refs(&out).as_ptr(), out.len(), x.as_mut_ptr(), x.len())
        };
        assert_eq!(st, FMI3_ERROR, "{id}");
        assert!(f.last_error().contains("nValues"), "{id}");
        let before = f.fingerprint();
        let inputs = target.vrs(Causality::Input, true);
        let u = vec![0.25; inputs.len() + 1];
        let st = unsafe {
            (f.api.set_float64)(
                f.c,
                refs(&inputs).as_ptr(),
                inputs.len(),
                u.as_ptr(),
                u.len(),
            )
        };
        assert_eq!(st, FMI3_ERROR, "{id}");
        assert!(f.fingerprint() == before, "{id}");
        assert_eq!(unsafe { (f.api.enter_step_mode)(f.c) }, FMI3_ERROR, "{id}");
        assert!(f.last_error().contains("Event Mode"), "{id}");
    }
}

/// A failed step: `fmi3Error`, `lastSuccessfulTime` the start of the step, the instance in
/// the error state (no step, no set), restorable with `fmi3SetFMUState`.
#[test]
fn a_failed_step_reports_the_last_successful_time() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let f = driven(target, api, 3);
        let h = target.step;
        let s = f.get_state();
        let (st, o) = f.step_outcome(3.0 * h, 1e300);
        assert_eq!(st, FMI3_ERROR, "{id}");
        assert_eq!(o.last_successful_time, f.float64(f.time_vr()), "{id}");
        assert_eq!(o.event_handling_needed, FMI3_FALSE);
        assert_eq!(
            f.step(3.0 * h, h),
            FMI3_ERROR,
            "{id}: stepped in the error state"
        );
        assert_eq!(f.set_state(s), FMI3_OK, "{id}");
        drive(&f, 3);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// As for FMI 2.0: no call in a state where FMI 3.0 does not allow it answers anything
    /// but `fmi3Error`, and changes nothing; no call panics; a rejected set of any kind and
    /// length changes nothing; only a step from the FMU's time with a positive,
    /// representable step size succeeds, and its output arguments are right.
    #[test]
    fn random_call_sequences_follow_the_state_machine(
        which in 0..components::FMUS.len(),
        ops in proptest::collection::vec(misuse::op(), 1..60),
        logging_on in any::<bool>(),
    ) {
        let (target, api) = every_fmu3()[which];
        let f = Fmu3::with_logging(target, api, logging_on);
        let mut e = misuse::Expected::new(logging_on);
        for op in &ops {
            misuse::run(&f, &mut e, op)?;
        }
    }
}

/// Long runs at large times, as in FMI 2.0 (`tests/fmi2_misuse.rs`): every step accepted,
/// `lastSuccessfulTime` and the variable `time` the master's `t + h` after every step.
#[test]
fn long_runs_at_large_times_keep_the_masters_time() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        for (start, h) in misuse::long_runs(target.step) {
            let f = Fmu3::new(target, api);
            assert_eq!(f.enter_init_with(None, start, None), FMI3_OK, "{id}");
            assert_eq!(f.exit_init(), FMI3_OK, "{id}");
            let inputs = target.vrs(Causality::Input, true);
            let mut t = start;
            for k in 0..2000 {
                let u = misuse::inputs_at(&inputs, k);
                assert_eq!(f.set_float64s(&inputs, &u), FMI3_OK, "{id}");
                let (st, o) = f.step_outcome(t, h);
                assert_eq!(
                    st,
                    FMI3_OK,
                    "{id}: start {start}, step {k}: {:?}",
                    f.messages()
                );
                t += h;
                assert_eq!(
                    o.last_successful_time.to_bits(),
                    t.to_bits(),
                    "{id}: step {k}"
                );
                assert_eq!(
                    f.float64(f.time_vr()).to_bits(),
                    t.to_bits(),
                    "{id}: step {k}"
                );
            }
        }
    }
}

/// A start time outside the time range is refused by `fmi3EnterInitializationMode`; a
/// tolerance of 0 gets the default tolerance and a warning.
#[test]
fn start_time_range_and_tolerance_at_initialization() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        for start in [1e12, 1e300] {
            let f = Fmu3::new(target, api);
            assert_eq!(f.enter_init_with(None, start, None), FMI3_ERROR, "{id}");
            assert!(f.last_error().contains("outside the time range"), "{id}");
        }
        let f = Fmu3::new(target, api);
        assert_eq!(
            f.enter_init_with(Some(0.0), 0.0, None),
            FMI3_WARNING,
            "{id}"
        );
        assert!(
            f.messages()
                .iter()
                .any(|(s, m)| *s == FMI3_WARNING && m.contains("default tolerance")),
            "{id}: {:?}",
            f.messages()
        );
        assert_eq!(f.exit_init(), FMI3_OK, "{id}");
        assert_eq!(f.step(0.0, target.step), FMI3_OK, "{id}");
    }
}

/// FMI 3.0's logging rule (section 2.3.1): with `loggingOn = false` no message at all, errors
/// included; with a category switched off by `fmi3SetDebugLogging`, none of that category.
#[test]
fn no_message_when_logging_is_off() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let f = Fmu3::with_logging(target, api, false);
        assert_eq!(f.get_float64s(&[u32::MAX]).0, FMI3_ERROR);
        assert_eq!(f.reset(), FMI3_OK);
        f.initialize();
        assert_eq!(f.step(1.0, target.step), FMI3_ERROR);
        assert!(f.messages().is_empty(), "{id}: {:?}", f.messages());

        let f = Fmu3::new(target, api);
        let cat = c"logStatusError";
        let cats = [cat.as_ptr()];
        assert_eq!(
            unsafe { (f.api.set_debug_logging)(f.c, FMI3_FALSE, 1, cats.as_ptr()) },
            FMI3_OK
        );
        f.initialize();
        assert_eq!(f.step(1.0, target.step), FMI3_ERROR);
        assert!(f.messages().is_empty(), "{id}: {:?}", f.messages());
        assert_eq!(f.logging(true), FMI3_OK);
        assert_eq!(f.step(1.0, target.step), FMI3_ERROR);
        assert_eq!(f.messages().len(), 1, "{id}: {:?}", f.messages());
        assert!(f.last_error().contains("in state Error"), "{id}");
    }
}

/// A refused set leaves the instance in the Error state (FMI 3.0 section 2.3.1: any
/// `fmi3Error` enters Terminated, where `fmi3DoStep` is not allowed), as a refused step
/// does; the FMU state saved before it continues exactly.
#[test]
fn a_refused_set_enters_the_error_state() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let input = target.vrs(Causality::Input, true)[0];
        let h = target.step;
        for (vr, x) in [(u32::MAX, 1.0), (input, f64::NAN), (f_time(target), 1.0)] {
            let f = driven(target, api, 2);
            let s = f.get_state();
            assert_eq!(f.set_float64s(&[vr], &[x]), FMI3_ERROR, "{id}");
            assert_eq!(f.step(2.0 * h, h), FMI3_ERROR, "{id}");
            assert!(
                f.last_error().contains("in state Error"),
                "{id}: {}",
                f.last_error()
            );
            assert_eq!(f.set_state(s), FMI3_OK);
            assert_eq!(f.step(2.0 * h, h), FMI3_OK, "{id}: {:?}", f.messages());
            let g = driven(target, api, 2);
            assert_eq!(g.step(2.0 * h, h), FMI3_OK);
            assert_eq!(f.observe(), g.observe(), "{id}");
        }
    }
}

/// `time` of `target` in the harness's numbering (the table index past the variables).
fn f_time(target: Target) -> u32 {
    suspension::fmi3::time_index(target.vars)
}

/// The finiteness rule on every getter: EmActuator with the general law and a huge input
/// gives finite values or refusals from `fmi3GetFloat64` and `fmi3GetOutputDerivatives`.
#[test]
fn output_derivatives_follow_the_finiteness_rule() {
    let (target, api) = every_fmu3()
        .into_iter()
        .find(|(t, _)| t.identifier == "EmActuator")
        .unwrap();
    let mut refused = 0;
    for input in ["x", "xdot", "z"] {
        let f = Fmu3::new(target, api);
        assert_eq!(f.enter_init(), FMI3_OK);
        assert_eq!(f.set_int64s(&[target.vr("control_mode")], &[2]), FMI3_OK);
        assert_eq!(f.exit_init(), FMI3_OK, "{:?}", f.messages());
        assert_eq!(f.step(0.0, target.step), FMI3_OK);
        let s = f.get_state();
        for r in target.vrs(Causality::Output, true) {
            assert_eq!(f.set_float64s(&[target.vr(input)], &[1e300]), FMI3_OK);
            if f.step(target.step, target.step) != FMI3_OK {
                assert_eq!(f.set_state(s), FMI3_OK);
                continue;
            }
            let (st, x) = f.get_float64s(&[r]);
            let (sd, d) = f.output_derivatives(&[r], &[1]);
            for (st, x) in [(st, x[0]), (sd, d[0])] {
                assert!(
                    (st == FMI3_OK && x.is_finite()) || st == FMI3_ERROR,
                    "{input}: {x}"
                );
                refused += (st == FMI3_ERROR) as usize;
            }
            assert_eq!(f.set_state(s), FMI3_OK);
        }
    }
    assert!(refused > 0, "no case reached a non-finite value");
}

/// The value references of the C calls are the positions in `ModelVariables`: 0 and one
/// past `time` name nothing, `time` is read only by `fmi3GetFloat64`, and each message
/// gives the caller's number.
#[test]
fn value_references_outside_the_positions_are_refused_in_the_callers_numbering() {
    for (target, api) in every_fmu3() {
        let id = target.identifier;
        let f = driven(target, api, 1);
        // Each refusal leaves the instance in the Error state: restored after each.
        let s = f.get_state();
        let time = suspension::fmi3::time_value_reference(target.vars);
        let mut x = [0.0];
        for bad in [0, time + 1] {
            let st = unsafe { (f.api.get_float64)(f.c, &bad, 1, x.as_mut_ptr(), 1) };
            assert_eq!(st, FMI3_ERROR, "{id}");
            let e = f.last_error();
            assert!(
                e.contains(&format!("unknown value reference {bad} ")),
                "{id}: {e}"
            );
            assert_eq!(f.set_state(s), FMI3_OK, "{id}");
        }
        let st = unsafe { (f.api.get_float64)(f.c, &time, 1, x.as_mut_ptr(), 1) };
        assert_eq!(st, FMI3_OK, "{id}");
        assert_eq!(x[0], f.float64(f.time_vr()), "{id}");
        let st = unsafe { (f.api.set_float64)(f.c, &time, 1, [1.0].as_ptr(), 1) };
        assert_eq!(st, FMI3_ERROR, "{id}");
        let e = f.last_error();
        assert!(
            e.contains(&format!("time (value reference {time})")),
            "{id}: {e}"
        );
        assert_eq!(f.set_state(s), FMI3_OK, "{id}");
        // The first variable is at 1, the 2.0 reference 0.
        let mut y = [0.0];
        let v0 = &target.vars[0];
        if v0.kind == Kind::Real {
            let st = unsafe { (f.api.get_float64)(f.c, &1, 1, y.as_mut_ptr(), 1) };
            assert_eq!(st, FMI3_OK, "{id}");
            assert_eq!(y[0].to_bits(), f.float64(0).to_bits(), "{id}");
        }
    }
}
