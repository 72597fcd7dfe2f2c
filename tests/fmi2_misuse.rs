//! Misuse of the FMI 2.0 C API, on every FMU of the product, through the shared harness
//! (`tests/support`): random call sequences against the standard's state table, rejected
//! calls that must change nothing, serialized states that must be the in-memory ones, huge
//! steps, status queries and FMU states left to the instance to free.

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
        let f = driven(target, 1);
        let input = target.vrs(Causality::Input, true)[0];
        let output = target.vrs(Causality::Output, true)[0];
        let before = f.fingerprint();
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
            assert_eq!(f.set_input_derivatives(&vrs, &order, &values), FMI2_ERROR);
            let msg = f.last_error();
            assert!(msg.contains(reason), "{}: {msg}", target.identifier);
            assert!(
                f.fingerprint() == before,
                "{}: {reason}: the call changed the FMU",
                target.identifier
            );
        }
        // The next step sees no derivative: it is the step of an untouched copy.
        let h = target.step;
        let (st, s) = f.try_get_state();
        assert_eq!(st, FMI2_OK);
        assert_eq!(
            f.step(h, h),
            FMI2_OK,
            "{}: {:?}",
            target.identifier,
            f.messages()
        );
        let after = f.observe();
        let g = Fmu::new(target);
        let bytes = f.serialize(s);
        let (st, s2) = g.deserialize(&bytes);
        assert_eq!((st, g.set_state(s2)), (FMI2_OK, FMI2_OK));
        assert_eq!(g.step(h, h), FMI2_OK);
        assert_eq!(g.observe(), after, "{}", target.identifier);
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
            f.last_error()
                .contains("not representable as a change of time"),
            "{id}"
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
        assert_eq!(f.get_status(99).0, FMI2_ERROR);
        assert_eq!(f.last_successful_time(), (FMI2_OK, target.step));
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

#[derive(Debug, Clone)]
enum Op {
    SetDebugLogging(bool),
    Setup { start: f64, stop: Option<f64> },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    DoStep { offset: f64, h: f64 },
    SetReal(Vec<(prop::sample::Index, f64)>),
    SetInteger(Vec<(prop::sample::Index, i32)>),
    SetBoolean(Vec<(prop::sample::Index, bool)>),
    GetReal(Vec<prop::sample::Index>),
    GetInteger(Vec<prop::sample::Index>),
    GetBoolean(Vec<prop::sample::Index>),
    SetInputDerivatives(Vec<(prop::sample::Index, i32, f64)>),
    GetOutputDerivatives(Vec<(prop::sample::Index, i32)>),
    GetState,
    UpdateState(prop::sample::Index),
    SetState(prop::sample::Index),
    FreeState(prop::sample::Index),
    SerializeDeserialize(prop::sample::Index),
    GetStatus(i32),
    GetRealStatus(i32),
    GetBooleanStatus(i32),
    CancelStep,
}

impl Op {
    fn call(&self) -> Call {
        match self {
            Op::SetDebugLogging(_) => Call::SetDebugLogging,
            Op::Setup { .. } => Call::SetupExperiment,
            Op::EnterInit => Call::EnterInitializationMode,
            Op::ExitInit => Call::ExitInitializationMode,
            Op::Terminate => Call::Terminate,
            Op::Reset => Call::Reset,
            Op::DoStep { .. } => Call::DoStep,
            Op::SetReal(_) | Op::SetInteger(_) | Op::SetBoolean(_) => Call::Set,
            Op::GetReal(_) | Op::GetInteger(_) | Op::GetBoolean(_) => Call::Get,
            Op::SetInputDerivatives(_) => Call::SetRealInputDerivatives,
            Op::GetOutputDerivatives(_) => Call::GetRealOutputDerivatives,
            Op::GetState
            | Op::UpdateState(_)
            | Op::SetState(_)
            | Op::FreeState(_)
            | Op::SerializeDeserialize(_) => Call::FmuState,
            Op::GetStatus(_) | Op::GetRealStatus(_) | Op::GetBooleanStatus(_) => Call::GetStatus,
            Op::CancelStep => Call::CancelStep,
        }
    }
}

fn real_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -2.0..2.0f64,
        2 => Just(0.0),
        1 => -1e6..1e6f64,
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ]
}

fn list<S: Strategy>(s: S) -> proptest::collection::VecStrategy<S> {
    proptest::collection::vec(s, 0..4)
}

fn op() -> impl Strategy<Value = Op> {
    let idx = any::<prop::sample::Index>;
    prop_oneof![
        1 => any::<bool>().prop_map(Op::SetDebugLogging),
        2 => (prop_oneof![Just(0.0), Just(1.0), Just(-1.0), Just(1e3)], prop_oneof![Just(None), Just(Some(0.05)), Just(Some(5.0))])
            .prop_map(|(start, stop)| Op::Setup { start, stop: stop.map(|d: f64| start + d) }),
        3 => Just(Op::EnterInit),
        3 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        12 => (prop_oneof![8 => Just(0.0), 1 => Just(1e-3), 1 => Just(-0.5), 1 => Just(f64::NAN)],
               prop_oneof![6 => Just(1e-3), 2 => 1e-5..2e-3f64, 1 => Just(0.0), 1 => Just(-1e-3),
                           1 => Just(1e300), 1 => Just(1e6), 1 => Just(f64::NAN)])
            .prop_map(|(offset, h)| Op::DoStep { offset, h }),
        6 => list((idx(), real_value())).prop_map(Op::SetReal),
        2 => list((idx(), -2..12i32)).prop_map(Op::SetInteger),
        1 => list((idx(), any::<bool>())).prop_map(Op::SetBoolean),
        2 => list(idx()).prop_map(Op::GetReal),
        1 => list(idx()).prop_map(Op::GetInteger),
        1 => list(idx()).prop_map(Op::GetBoolean),
        4 => list((idx(), prop_oneof![4 => Just(1), 1 => 0..3i32], real_value())).prop_map(Op::SetInputDerivatives),
        2 => list((idx(), 0..3i32)).prop_map(Op::GetOutputDerivatives),
        2 => Just(Op::GetState),
        1 => idx().prop_map(Op::UpdateState),
        2 => idx().prop_map(Op::SetState),
        1 => idx().prop_map(Op::FreeState),
        1 => idx().prop_map(Op::SerializeDeserialize),
        1 => (-1..5i32).prop_map(Op::GetStatus),
        1 => (-1..5i32).prop_map(Op::GetRealStatus),
        1 => (-1..5i32).prop_map(Op::GetBooleanStatus),
        1 => Just(Op::CancelStep),
    ]
}

/// The model of the instance the test keeps: its state in the standard's machine, its time,
/// and the FMU states it holds (with the machine state and time each saved), plus handles
/// already freed.
struct Expected {
    state: CsState,
    time: f64,
    states: Vec<(fmi2FMUstate, CsState, f64)>,
    freed: Vec<fmi2FMUstate>,
}

/// A value reference: one of the variables, or one past the table, or `u32::MAX`.
fn pick_vr(t: &Target, i: &prop::sample::Index) -> u32 {
    let k = i.index(t.vars.len() + 2);
    match k.checked_sub(t.vars.len()) {
        None => t.vars[k].vr,
        Some(0) => t.vars.len() as u32,
        Some(_) => u32::MAX,
    }
}

/// A state handle: one held (`Some(index)`), one freed, or null (both `None`).
fn pick_state(e: &Expected, i: &prop::sample::Index) -> (fmi2FMUstate, Option<usize>) {
    let k = i.index(e.states.len() + e.freed.len() + 1);
    if k < e.states.len() {
        (e.states[k].0, Some(k))
    } else if k < e.states.len() + e.freed.len() {
        (e.freed[k - e.states.len()], None)
    } else {
        (std::ptr::null_mut(), None)
    }
}

fn run(f: &Fmu, e: &mut Expected, op: &Op) -> Result<(), TestCaseError> {
    let t = &f.target;
    let legal = allows(e.state, op.call());
    let set_like = matches!(op.call(), Call::Set | Call::SetRealInputDerivatives);
    let before = (!legal || set_like).then(|| f.fingerprint());
    let status = match op {
        Op::SetDebugLogging(on) => f.logging(*on),
        Op::Setup { start, stop } => f.setup_at(*start, *stop),
        Op::EnterInit => f.enter_init(),
        Op::ExitInit => f.exit_init(),
        Op::Terminate => f.terminate(),
        Op::Reset => f.reset(),
        Op::DoStep { offset, h } => f.step(e.time + offset, *h),
        Op::SetReal(v) => {
            let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
            f.set_reals(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
        }
        Op::SetInteger(v) => {
            let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
            f.set_integers(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
        }
        Op::SetBoolean(v) => {
            let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
            f.set_booleans(&vrs, &v.iter().map(|p| p.1 as i32).collect::<Vec<_>>())
        }
        Op::GetReal(v) => {
            f.get_reals(&v.iter().map(|i| pick_vr(t, i)).collect::<Vec<_>>())
                .0
        }
        Op::GetInteger(v) => {
            f.get_integers(&v.iter().map(|i| pick_vr(t, i)).collect::<Vec<_>>())
                .0
        }
        Op::GetBoolean(v) => {
            f.get_booleans(&v.iter().map(|i| pick_vr(t, i)).collect::<Vec<_>>())
                .0
        }
        Op::SetInputDerivatives(v) => {
            let vrs: Vec<u32> = v.iter().map(|(i, _, _)| pick_vr(t, i)).collect();
            let order: Vec<i32> = v.iter().map(|p| p.1).collect();
            f.set_input_derivatives(&vrs, &order, &v.iter().map(|p| p.2).collect::<Vec<_>>())
        }
        Op::GetOutputDerivatives(v) => {
            let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
            f.output_derivatives(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
                .0
        }
        Op::GetState => {
            let (st, s) = f.try_get_state();
            if st == FMI2_OK {
                e.states.push((s, e.state, e.time));
            }
            st
        }
        Op::UpdateState(i) => {
            let (mut s, k) = pick_state(e, i);
            let was_null = s.is_null();
            let st = f.update_state(&mut s);
            if st == FMI2_OK {
                // A null handle makes a new state; a held one is overwritten; a freed one
                // must have been refused.
                match k {
                    Some(k) => e.states[k] = (s, e.state, e.time),
                    None => {
                        prop_assert!(was_null && !s.is_null(), "a freed state was updated");
                        e.states.push((s, e.state, e.time));
                    }
                }
            }
            st
        }
        Op::SetState(i) => {
            let (s, k) = pick_state(e, i);
            let st = f.set_state(s);
            if st == FMI2_OK {
                let k =
                    k.ok_or_else(|| TestCaseError::fail("a freed or null state was accepted"))?;
                (e.state, e.time) = (e.states[k].1, e.states[k].2);
            }
            st
        }
        Op::FreeState(i) => {
            let (mut s, k) = pick_state(e, i);
            let was_null = s.is_null();
            let st = f.try_free_state(&mut s);
            if st == FMI2_OK {
                prop_assert!(s.is_null());
                match k {
                    Some(k) => e.freed.push(e.states.remove(k).0),
                    None => prop_assert!(was_null, "a freed state was freed again"),
                }
            }
            st
        }
        Op::SerializeDeserialize(i) => {
            let (s, k) = pick_state(e, i);
            let (st, bytes) = f.try_serialize(s);
            if st != FMI2_OK {
                st
            } else {
                let k =
                    k.ok_or_else(|| TestCaseError::fail("a freed or null state was serialized"))?;
                let (st, s2) = f.deserialize(&bytes);
                prop_assert_eq!(st, FMI2_OK);
                e.states.push((s2, e.states[k].1, e.states[k].2));
                st
            }
        }
        Op::GetStatus(kind) => {
            let st = f.get_status(*kind).0;
            // No step is ever pending: no kind is defined for fmi2GetStatus.
            prop_assert_ne!(st, FMI2_OK);
            st
        }
        Op::GetRealStatus(kind) => f.last_successful_time_of(*kind),
        Op::GetBooleanStatus(kind) => f.terminated_of(*kind),
        Op::CancelStep => f.cancel_step(),
    };
    prop_assert!(
        matches!(status, FMI2_OK | FMI2_WARNING | FMI2_DISCARD | FMI2_ERROR),
        "status {}",
        status
    );
    if let Some((_, m)) = f.messages().iter().find(|(_, m)| m.contains("panic")) {
        return Err(TestCaseError::fail(format!("{op:?}: {m}")));
    }
    if !legal {
        prop_assert_eq!(
            status,
            FMI2_ERROR,
            "{:?} in state {:?} answered {}",
            op,
            e.state,
            status
        );
    }
    if let Some(before) = before
        && status != FMI2_OK
    {
        prop_assert!(
            f.fingerprint() == before,
            "{:?} in {:?} was rejected but changed the FMU",
            op,
            e.state
        );
    }
    if let Op::DoStep { offset, h } = op
        && status == FMI2_OK
    {
        prop_assert!(*offset == 0.0 && *h > 0.0 && *h < 1e7, "{:?} accepted", op);
    }
    // The transitions of the machine; a rejected call leaves the state as it was, but a failed
    // step puts the instance into Error (the layer's policy, documented in `fmi2::api`).
    if legal {
        match (op, status) {
            (Op::Setup { start, .. }, FMI2_OK) => e.time = *start,
            (Op::EnterInit, FMI2_OK) => e.state = CsState::InitializationMode,
            (Op::ExitInit, FMI2_OK) => e.state = CsState::StepComplete,
            (Op::Terminate, FMI2_OK) => e.state = CsState::Terminated,
            (Op::Reset, FMI2_OK) => (e.state, e.time) = (CsState::Instantiated, 0.0),
            (Op::DoStep { offset, h }, FMI2_OK) => e.time = e.time + offset + h,
            (Op::DoStep { .. }, _) => e.state = CsState::Error,
            _ => {}
        }
    }
    Ok(())
}

impl Fmu {
    fn last_successful_time_of(&self, kind: i32) -> fmi2Status {
        let mut t = f64::NAN;
        unsafe { (self.api.get_real_status)(self.c, kind, &mut t) }
    }
    fn terminated_of(&self, kind: i32) -> fmi2Status {
        let mut b = -1;
        unsafe { (self.api.get_boolean_status)(self.c, kind, &mut b) }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// No call in a state where the standard does not allow it answers anything but
    /// `fmi2Error`, and changes nothing; no call panics; a rejected set or set-derivatives
    /// call of any kind and length changes nothing; only a step from the FMU's time with a
    /// positive, representable step size succeeds.
    #[test]
    fn random_call_sequences_follow_the_state_machine(
        which in 0..components::FMUS.len(),
        ops in proptest::collection::vec(op(), 1..60),
    ) {
        let target = every_fmu()[which];
        let f = Fmu::new(target);
        let mut e = Expected { state: CsState::Instantiated, time: 0.0, states: Vec::new(), freed: Vec::new() };
        for op in &ops {
            run(&f, &mut e, op)?;
        }
    }
}
