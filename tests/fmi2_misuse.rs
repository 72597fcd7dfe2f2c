//! Misuse of the FMI 2.0 C API, on every FMU of the product, through the shared harness
//! (`tests/support`): random call sequences against the standard's state table, rejected
//! calls that must change nothing, serialized states that must be the in-memory ones, huge
//! steps, status queries and FMU states left to the instance to free.

#[path = "support/misuse.rs"]
mod misuse;
mod support;

use proptest::prelude::*;
use support::*;
use suspension::components;
use suspension::model::Causality;

#[test]
fn harness_covers_every_fmu() {
    let ids: Vec<_> = every_fmu().iter().map(|t| t.identifier).collect();
    let expected: Vec<_> = components::FMUS.iter().map(|e| e.identifier).collect();
    assert_eq!(ids, expected);
}

/// Initialized, then `n` steps of the harness's drive (all asserted to succeed).
fn driven(target: Target, n: usize) -> Fmu {
    let f = Fmu::new(target);
    f.initialize();
    for k in 0..n {
        assert_eq!(
            f.drive(k, target.step),
            [FMI2_OK; 3],
            "{}: {:?}",
            target.identifier,
            f.messages()
        );
    }
    f
}

/// A rejected `fmi2SetRealInputDerivatives` changes nothing, whichever entry is bad (after a
/// good one): an unknown value reference, an output, a NaN derivative, order 2.
#[test]
fn rejected_input_derivatives_change_nothing() {
    for target in every_fmu() {
        let input = target.vrs(Causality::Input, true)[0];
        let output = target.vrs(Causality::Output, true)[0];
        for (vrs, order, values, reason) in [
            (
                [input, u32::MAX],
                [1, 1],
                [1000.0, 1.0],
                "unknown value reference 4294967295",
            ),
            (
                [input, output],
                [1, 1],
                [1000.0, 1.0],
                "is not a Real input",
            ),
            ([input, input], [1, 1], [1000.0, f64::NAN], "not finite"),
            ([input, input], [1, 2], [1000.0, 1.0], "order 2"),
        ] {
            let f = driven(target, 1);
            let (st, s) = f.try_get_state();
            assert_eq!(st, FMI2_OK);
            let before = f.fingerprint();
            assert_eq!(f.set_input_derivatives(&vrs, &order, &values), FMI2_ERROR);
            let msg = f.last_error();
            assert!(msg.contains(reason), "{}: {msg}", target.identifier);
            let after = f.fingerprint();
            assert!(
                without_machine_state(&after) == without_machine_state(&before),
                "{}: {reason}: the call changed the FMU",
                target.identifier
            );
            // The refusal left the instance in the Error state; the state saved before it
            // continues, and the next step sees no derivative: it is the step of an
            // untouched copy.
            let h = target.step;
            assert_eq!(f.step(h, h), FMI2_ERROR, "{}", target.identifier);
            assert_eq!(f.set_state(s), FMI2_OK);
            assert_eq!(
                f.step(h, h),
                FMI2_OK,
                "{}: {:?}",
                target.identifier,
                f.messages()
            );
            let after = f.observe();
            let g = driven(target, 1);
            assert_eq!(g.step(h, h), FMI2_OK);
            assert_eq!(g.observe(), after, "{}: {reason}", target.identifier);
        }
    }
}

/// What a master sees from a state: every getter now, then after each of three more steps.
fn future(f: &Fmu, from: usize) -> Vec<(String, fmi2Status, u64)> {
    let mut seen = f.observe();
    for k in from..from + 3 {
        let status = f.drive(k, f.target.step);
        seen.push((
            format!("drive {k}"),
            status.iter().max().copied().unwrap_or(0),
            0,
        ));
        seen.extend(f.observe());
    }
    seen
}

/// After `fmi2SetFMUstate` with a deserialized state, every getter (output derivatives
/// included) and the next steps give bit for bit what the in-memory state gives, in the same
/// instance and in a fresh one with default parameters.
#[test]
fn a_deserialized_state_is_the_in_memory_state() {
    for target in every_fmu() {
        let id = target.identifier;
        let f = driven(target, 5);
        let s = f.get_state();
        let bytes = f.serialize(s);
        assert_eq!(f.drive(5, target.step), [FMI2_OK; 3]);
        let (st, restored) = f.deserialize(&bytes);
        assert_eq!(st, FMI2_OK, "{id}: {:?}", f.messages());
        assert_eq!(
            f.serialize(restored),
            bytes,
            "{id}: serialization is not deterministic"
        );

        assert_eq!(f.set_state(s), FMI2_OK);
        let in_memory = future(&f, 5);
        for (what, status, _) in &in_memory {
            let must =
                what.starts_with("d1(") || what.starts_with("drive") || !what.starts_with('d');
            assert!(
                !must || *status == FMI2_OK,
                "{id}: {what} answered {status} from the in-memory state: {:?}",
                f.messages()
            );
        }
        assert_eq!(f.set_state(restored), FMI2_OK);
        assert_eq!(
            future(&f, 5),
            in_memory,
            "{id}: deserialized state, same instance"
        );

        let g = Fmu::new(target);
        let (st, s_g) = g.deserialize(&bytes);
        assert_eq!((st, g.set_state(s_g)), (FMI2_OK, FMI2_OK), "{id}");
        assert_eq!(
            future(&g, 5),
            in_memory,
            "{id}: deserialized state, fresh instance"
        );
        f.free_state(s);
        f.free_state(restored);
        g.free_state(s_g);
    }
}

/// `fmi2DoStep(0, 1e300)` is an error with a reason that prints 1e300 compactly; a step that
/// does not change the time, or would carry an input past the largest double, too; the
/// communication point is checked relative to the time, not to the step.
#[test]
fn huge_steps_are_errors_with_a_reason() {
    for target in every_fmu() {
        let id = target.identifier;
        let f = driven(target, 0);
        assert_eq!(f.step(0.0, 1e300), FMI2_ERROR, "{id}");
        let msg = f.last_error();
        assert!(
            msg.contains("1e300") && msg.contains("time range"),
            "{id}: {msg}"
        );
        let longest_digit_run = msg
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        assert!(longest_digit_run < 17, "{id}: {msg}");

        // h = 1e6: a communication point off by 1e-6 is not the FMU's time.
        let f = driven(target, 0);
        assert_eq!(f.step(1e-6, 1e6), FMI2_ERROR, "{id}");
        assert!(f.last_error().contains("differs from the FMU time"), "{id}");

        // At t = 1e3, h = 1e-14 does not change the time.
        let f = Fmu::new(target);
        assert_eq!(f.setup_at(1e3, None), FMI2_OK);
        assert_eq!((f.enter_init(), f.exit_init()), (FMI2_OK, FMI2_OK));
        assert_eq!(f.step(1e3, 1e-14), FMI2_ERROR, "{id}");
        assert!(
            f.last_error().contains("does not advance the time"),
            "{id}: {}",
            f.last_error()
        );

        // The master's sum of steps may differ from the FMU's by rounding of the time.
        let f = driven(target, 10);
        let t = 10.0 * target.step;
        assert_eq!(
            f.step(t * (1.0 + 4.0 * f64::EPSILON), target.step),
            FMI2_OK,
            "{id}: {:?}",
            f.messages()
        );

        // An input whose derivative carries it past the largest double.
        let f = driven(target, 1);
        let input = target.vrs(Causality::Input, true)[0];
        assert_eq!(f.set_input_derivative(input, 1, 1e308), FMI2_OK);
        let reals: Vec<u32> = target
            .vars
            .iter()
            .filter(|v| v.kind == suspension::model::Kind::Real)
            .map(|v| v.vr)
            .collect();
        let before = f.get_reals(&reals);
        assert_eq!(f.step(target.step, 10.0), FMI2_ERROR, "{id}");
        assert!(
            f.last_error().contains("overflows"),
            "{id}: {}",
            f.last_error()
        );
        // The model is at its last good point (the instance is in the Error state).
        let after = f.get_reals(&reals);
        assert_eq!(after.0, FMI2_OK);
        assert!(
            after
                .1
                .iter()
                .zip(&before.1)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{id}"
        );
    }
}

/// `fmi2GetStatus(fmi2DoStepStatus)` is defined only after `fmi2DoStep` returned
/// `fmi2Pending` (never, here): `fmi2Discard` with a log line, the value untouched.
#[test]
fn do_step_status_is_not_defined_without_a_pending_step() {
    for target in every_fmu() {
        let f = driven(target, 1);
        assert_eq!(f.logging(true), FMI2_OK);
        assert_eq!(
            f.get_status(FMI2_DO_STEP_STATUS),
            (FMI2_DISCARD, -1),
            "{}",
            target.identifier
        );
        let msg = f.last(FMI2_DISCARD).expect("a log line");
        assert!(
            msg.contains("fmi2DoStepStatus") && msg.contains("fmi2Pending"),
            "{msg}"
        );
        assert_eq!(f.last_successful_time(), (FMI2_OK, target.step));
        assert_eq!(f.get_status(99).0, FMI2_ERROR);
        assert!(f.last_error().contains("is not an fmi2StatusKind"));
    }
}

/// States still open at `fmi2FreeInstance` go with the instance; a state freed by the master
/// afterwards (the destructor order of garbage-collected masters) is detected, not freed
/// twice; a handle of one instance is refused by another.
#[test]
fn fmu_states_belong_to_their_instance() {
    for target in every_fmu() {
        let f = driven(target, 2);
        let mut s1 = f.get_state();
        let (st, mut s2) = f.deserialize(&f.serialize(s1));
        assert_eq!(st, FMI2_OK);
        let g = driven(target, 0);
        assert_eq!(g.set_state(s1), FMI2_ERROR);
        assert!(g.last_error().contains("not a state of this instance"));
        let c = f.c;
        drop(f); // fmi2FreeInstance with s1, s2 open
        for s in [&mut s1, &mut s2] {
            assert_eq!(unsafe { (target.api.free_fmu_state)(c, s) }, FMI2_ERROR);
        }
        unsafe { (target.api.free_instance)(c) }; // a second fmi2FreeInstance: a no-op
        assert_eq!(g.try_free_state(&mut s1), FMI2_ERROR);
        assert!(g.last_error().contains("fmi2FreeFMUstate"));
    }
}

// ---------------------------------------------------------------------------------------
// Random call sequences
// ---------------------------------------------------------------------------------------

// The operations, their strategy and the checks are shared with FMI 3.0
// (`tests/fmi3_misuse.rs`): `support/misuse.rs`.

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// No call in a state where the standard does not allow it answers anything but
    /// `fmi2Error`; every `fmi2Error` enters the Error state and changes nothing else (a
    /// rejected set or set-derivatives call of any kind and length included); no call
    /// panics; only a step from the FMU's time with a positive step size that advances the
    /// time succeeds; no getter returns a non-finite value with `fmi2OK`; with logging off
    /// only warnings and errors reach the logger.
    #[test]
    fn random_call_sequences_follow_the_state_machine(
        which in 0..components::FMUS.len(),
        ops in proptest::collection::vec(misuse::op(), 1..60),
    ) {
        let target = every_fmu()[which];
        let f = Fmu::new(target);
        let mut e = misuse::Expected::new(false);
        for op in &ops {
            misuse::run(&f, &mut e, op)?;
        }
    }
}

/// Long runs at large times: from every start time in {0, 1 h, 1 day, 1e6 s} 2000 steps of
/// 1 ms, and near the top of the time range 2000 steps of 0.1 ms, are all accepted, and the
/// FMU's time (`fmi2LastSuccessfulTime`) is the master's `t + h` after every step, bit for bit
/// (the master here sums its steps as FMPy and libcosim do, `t += h`).
#[test]
fn long_runs_at_large_times_keep_the_masters_time() {
    for target in every_fmu() {
        let id = target.identifier;
        for (start, h) in misuse::long_runs(target.step) {
            let f = Fmu::new(target);
            assert_eq!(f.setup_at(start, None), FMI2_OK, "{id}: {:?}", f.messages());
            assert_eq!((f.enter_init(), f.exit_init()), (FMI2_OK, FMI2_OK), "{id}");
            let inputs = target.vrs(Causality::Input, true);
            let mut t = start;
            for k in 0..2000 {
                let u = misuse::inputs_at(&inputs, k);
                assert_eq!(f.set_reals(&inputs, &u), FMI2_OK, "{id}");
                assert_eq!(
                    f.step(t, h),
                    FMI2_OK,
                    "{id}: start {start}, step {k} at t = {t}: {:?}",
                    f.messages()
                );
                t += h;
                let (st, fmu_time) = f.last_successful_time();
                assert_eq!(st, FMI2_OK);
                assert_eq!(
                    fmu_time.to_bits(),
                    t.to_bits(),
                    "{id}: start {start}, step {k}"
                );
            }
        }
    }
}

/// A start time outside the time range is refused at set-up, with the reason; the check of
/// the communication point uses the FMU's current time, so a state restored at t = 0.05 in
/// an instance started at 4e6 s takes steps from 0.05 only.
#[test]
fn start_times_outside_the_time_range_are_refused_and_restored_times_are_exact() {
    for target in every_fmu() {
        let id = target.identifier;
        for start in [1e12, -1e12, 1e300, misuse::time_range(target.step) * 1.01] {
            let f = Fmu::new(target);
            assert_eq!(f.setup_at(start, None), FMI2_ERROR, "{id}: {start}");
            assert!(f.last_error().contains("outside the time range"), "{id}");
        }
        let a = driven(target, 50);
        let t = 50.0 * target.step;
        let bytes = a.serialize(a.get_state());
        let b = Fmu::new(target);
        assert_eq!(b.setup_at(4e6, None), FMI2_OK, "{id}");
        assert_eq!((b.enter_init(), b.exit_init()), (FMI2_OK, FMI2_OK));
        let (st, s) = b.deserialize(&bytes);
        assert_eq!((st, b.set_state(s)), (FMI2_OK, FMI2_OK), "{id}");
        for wrong in [0.0, 7.0, 4e6] {
            assert_eq!(b.step(wrong, target.step), FMI2_ERROR, "{id}: from {wrong}");
            assert!(b.last_error().contains("differs from the FMU time"), "{id}");
            assert_eq!(b.set_state(s), FMI2_OK);
        }
        assert_eq!(b.step(t, target.step), FMI2_OK, "{id}: {:?}", b.messages());
        assert_eq!(b.last_successful_time(), (FMI2_OK, t + target.step), "{id}");
    }
}

/// FMI 2.0's logging rule: warnings and errors always reach the logger (a function that
/// returns them has called it, section 2.1.3), information and discard messages only with
/// debug logging on. The harness instantiates with `loggingOn = false`.
#[test]
fn logging_follows_the_fmi2_rule() {
    for target in every_fmu() {
        let id = target.identifier;
        let f = driven(target, 1);
        assert_eq!(f.get_status(FMI2_DO_STEP_STATUS).0, FMI2_DISCARD);
        assert!(f.messages().is_empty(), "{id}: {:?}", f.messages());
        assert_eq!(f.logging(true), FMI2_OK);
        assert_eq!(f.get_status(FMI2_DO_STEP_STATUS).0, FMI2_DISCARD);
        assert!(f.last(FMI2_DISCARD).is_some(), "{id}");
        assert_eq!(f.logging(false), FMI2_OK);
        let n = f.messages().len();
        assert_eq!(f.step(1.0, target.step), FMI2_ERROR);
        assert_eq!(f.messages().len(), n + 1, "{id}: the error is logged");
        // A tolerance of 0 (OMSimulator's default) is met with the default and a warning,
        // which is logged with logging off too.
        let g = Fmu::new(target);
        assert_eq!(
            g.setup_experiment(Some(0.0), 0.0, None),
            FMI2_WARNING,
            "{id}"
        );
        let w = g.last(FMI2_WARNING).expect("a warning");
        assert!(
            w.contains("tolerance = 0") && w.contains("default tolerance"),
            "{id}: {w}"
        );
        assert_eq!((g.enter_init(), g.exit_init()), (FMI2_OK, FMI2_OK), "{id}");
        assert_eq!(g.step(0.0, target.step), FMI2_OK, "{id}");
        let g = Fmu::new(target);
        assert_eq!(
            g.setup_experiment(Some(f64::NAN), 0.0, None),
            FMI2_ERROR,
            "{id}"
        );
    }
}

/// Every getter applies the same finiteness rule: with the general law and a huge finite
/// input, the voltage and the electrical power overflow; `fmi2GetReal` and
/// `fmi2GetRealOutputDerivatives` return finite values or refuse with the reason, never
/// an infinity with `fmi2OK`.
#[test]
fn output_derivatives_follow_the_finiteness_rule() {
    let target = Target::of::<components::EmActuator>();
    let mut refused = 0;
    for input in ["x", "xdot", "z"] {
        for huge in [1e300, -1e300] {
            let f = Fmu::new(target);
            assert_eq!((f.setup(), f.enter_init()), (FMI2_OK, FMI2_OK));
            assert_eq!(f.set_integers(&[target.vr("control_mode")], &[2]), FMI2_OK);
            assert_eq!(f.exit_init(), FMI2_OK, "{:?}", f.messages());
            assert_eq!(f.step(0.0, target.step), FMI2_OK);
            let s = f.get_state();
            let outputs = target.vrs(Causality::Output, true);
            for &r in &outputs {
                // The huge input for one step: the current follows, the power overflows.
                assert_eq!(f.set_real(target.vr(input), huge), FMI2_OK);
                if f.step(target.step, target.step) != FMI2_OK {
                    assert_eq!(f.set_state(s), FMI2_OK);
                    continue;
                }
                let (st, x) = f.get_real(r);
                let (sd, d) = f.output_derivative(r, 1);
                for (st, x, what) in [(st, x, "value"), (sd, d, "derivative")] {
                    assert!(
                        (st == FMI2_OK && x.is_finite()) || st == FMI2_ERROR,
                        "{input} = {huge}: {what} of vr {r} = {x} with status {st}"
                    );
                    if st == FMI2_ERROR {
                        refused += 1;
                        assert!(f.last_error().contains("not finite"), "{}", f.last_error());
                    }
                }
                assert_eq!(f.set_state(s), FMI2_OK);
            }
        }
    }
    assert!(refused > 0, "no case reached a non-finite value");
}

/// A refused set (an unknown value reference, a value of the wrong type, NaN, a parameter
/// outside its bounds) answers `fmi2Error` and leaves the instance in the Error state, as a
/// refused step does (FMI 2.0 section 4.2.4); the FMU state saved before continues exactly
/// as an instance that never saw the call.
#[test]
fn a_refused_set_enters_the_error_state() {
    for target in every_fmu() {
        let id = target.identifier;
        let input = target.vrs(Causality::Input, true)[0];
        let h = target.step;
        type Refused = fn(&Fmu, u32) -> fmi2Status;
        let cases: [(Refused, &str); 3] = [
            (|f, _| f.set_real(u32::MAX, 1.0), "unknown value reference"),
            (|f, r| f.set_real(r, f64::NAN), "not a finite number"),
            (|f, r| f.set_integers(&[r], &[1]), "has type Real"),
        ];
        for (call, reason) in cases {
            let f = driven(target, 2);
            let s = f.get_state();
            assert_eq!(call(&f, input), FMI2_ERROR, "{id}");
            assert!(f.last_error().contains(reason), "{id}: {}", f.last_error());
            assert_eq!(f.step(2.0 * h, h), FMI2_ERROR, "{id}: {reason}");
            assert!(f.last_error().contains("in state Error"), "{id}");
            assert_eq!(f.set_state(s), FMI2_OK);
            assert_eq!(f.step(2.0 * h, h), FMI2_OK, "{id}: {:?}", f.messages());
            let g = driven(target, 2);
            assert_eq!(g.step(2.0 * h, h), FMI2_OK);
            assert_eq!(f.observe(), g.observe(), "{id}: {reason}");
        }
    }
}
