//! Random call sequences against the standard's state table, for either FMI version: the
//! operations ([`Op`]) and their strategy, the model of the instance the test keeps
//! ([`Expected`]), and [`run`], which applies one operation through a [`Subject`] (the
//! FMI 2.0 [`Fmu`] or the FMI 3.0 [`Fmu3`]) and checks it: an illegal call answers the error
//! status, every error enters the Error state and changes nothing else, no call panics, a step
//! succeeds only from the FMU's time with a sane step size, no getter returns a non-finite
//! value, no message of a disabled category reaches the logger, a start time outside the time
//! range is refused. Included by `tests/fmi2_misuse.rs`
//! and `tests/fmi3_misuse.rs` (`#[path]`), the version-specific tables beside each impl here.

use std::ffi::c_void;

use proptest::prelude::*;

use crate::support::fmi3::{FMI3_FALSE, Fmu3};
use crate::support::*;

#[derive(Debug, Clone)]
pub enum Op {
    SetDebugLogging(bool),
    /// FMI 2.0 `fmi2SetupExperiment`; FMI 3.0 `fmi3EnterInitializationMode` with this
    /// experiment.
    Setup {
        start: f64,
        stop: Option<f64>,
    },
    /// `EnterInitializationMode` (FMI 3.0: start 0, no stop time).
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    DoStep {
        offset: f64,
        h: f64,
    },
    SetReal(Vec<(prop::sample::Index, f64)>),
    SetInteger(Vec<(prop::sample::Index, i32)>),
    /// FMI 3.0 only: `fmi3SetInt64` (enumerations).
    SetInt64(Vec<(prop::sample::Index, i64)>),
    SetBoolean(Vec<(prop::sample::Index, bool)>),
    GetReal(Vec<prop::sample::Index>),
    GetInteger(Vec<prop::sample::Index>),
    /// FMI 3.0 only: `fmi3GetInt64`.
    GetInt64(Vec<prop::sample::Index>),
    GetBoolean(Vec<prop::sample::Index>),
    /// FMI 2.0 only.
    SetInputDerivatives(Vec<(prop::sample::Index, i32, f64)>),
    GetOutputDerivatives(Vec<(prop::sample::Index, i32)>),
    GetState,
    UpdateState(prop::sample::Index),
    SetState(prop::sample::Index),
    FreeState(prop::sample::Index),
    SerializeDeserialize(prop::sample::Index),
    /// FMI 2.0 only (`fmi2GetStatus` and the typed status functions).
    GetStatus(i32),
    GetRealStatus(i32),
    GetBooleanStatus(i32),
    /// A function never legal here: `fmi2CancelStep`; FMI 3.0 `fmi3EnterStepMode` (no
    /// Event Mode).
    NeverLegal,
}

/// The functions of the state tables (`support::allows`, [`allows3`]).
pub fn call_of(op: &Op) -> Call {
    match op {
        Op::SetDebugLogging(_) => Call::SetDebugLogging,
        Op::Setup { .. } => Call::SetupExperiment,
        Op::EnterInit => Call::EnterInitializationMode,
        Op::ExitInit => Call::ExitInitializationMode,
        Op::Terminate => Call::Terminate,
        Op::Reset => Call::Reset,
        Op::DoStep { .. } => Call::DoStep,
        Op::SetReal(_) | Op::SetInteger(_) | Op::SetInt64(_) | Op::SetBoolean(_) => Call::Set,
        Op::GetReal(_) | Op::GetInteger(_) | Op::GetInt64(_) | Op::GetBoolean(_) => Call::Get,
        Op::SetInputDerivatives(_) => Call::SetRealInputDerivatives,
        Op::GetOutputDerivatives(_) => Call::GetRealOutputDerivatives,
        Op::GetState
        | Op::UpdateState(_)
        | Op::SetState(_)
        | Op::FreeState(_)
        | Op::SerializeDeserialize(_) => Call::FmuState,
        Op::GetStatus(_) | Op::GetRealStatus(_) | Op::GetBooleanStatus(_) => Call::GetStatus,
        Op::NeverLegal => Call::CancelStep,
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

pub fn op() -> impl Strategy<Value = Op> {
    let idx = any::<prop::sample::Index>;
    prop_oneof![
        1 => any::<bool>().prop_map(Op::SetDebugLogging),
        2 => (prop_oneof![3 => Just(0.0), 1 => Just(1.0), 1 => Just(-1.0), 1 => Just(1e3), 1 => Just(86400.0), 1 => Just(1e12)],
              prop_oneof![Just(None), Just(Some(0.05)), Just(Some(5.0))])
            .prop_map(|(start, stop)| Op::Setup { start, stop: stop.map(|d: f64| start + d) }),
        3 => Just(Op::EnterInit),
        3 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        3 => Just(Op::Reset),
        12 => (prop_oneof![8 => Just(0.0), 1 => Just(1e-3), 1 => Just(-0.5), 1 => Just(f64::NAN)],
               prop_oneof![6 => Just(1e-3), 2 => 1e-5..2e-3f64, 1 => Just(0.0), 1 => Just(-1e-3),
                           1 => Just(1e300), 1 => Just(1e6), 1 => Just(f64::NAN)])
            .prop_map(|(offset, h)| Op::DoStep { offset, h }),
        6 => list((idx(), real_value())).prop_map(Op::SetReal),
        2 => list((idx(), -2..12i32)).prop_map(Op::SetInteger),
        1 => list((idx(), prop_oneof![-2..12i64, Just(1i64 << 40)])).prop_map(Op::SetInt64),
        1 => list((idx(), any::<bool>())).prop_map(Op::SetBoolean),
        2 => list(idx()).prop_map(Op::GetReal),
        1 => list(idx()).prop_map(Op::GetInteger),
        1 => list(idx()).prop_map(Op::GetInt64),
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
        1 => Just(Op::NeverLegal),
    ]
}

/// The top of the time range of an FMU whose nominal step is `h` (`fmu_core::instance`:
/// `1e-6 h / EPSILON`, 4.5e6 s for 1 ms), written out again.
pub fn time_range(h: f64) -> f64 {
    1e-6 * h / f64::EPSILON
}

/// The long runs both versions take at large times, `(startTime, h)`, each of 2000 steps:
/// from t = 0, 1 h, 1 day and 1e6 s in steps of 1 ms, and in steps of 0.1 ms from 1 s below
/// the top of the time range of an FMU of nominal step `nominal`.
pub fn long_runs(nominal: f64) -> [(f64, f64); 5] {
    [
        (0.0, 1e-3),
        (3600.0, 1e-3),
        (86400.0, 1e-3),
        (1e6, 1e-3),
        (time_range(nominal) - 1.0, 1e-4),
    ]
}

/// Values of the Real `inputs` at step `k` of a run: small, different per input and step.
pub fn inputs_at(inputs: &[u32], k: usize) -> Vec<f64> {
    inputs
        .iter()
        .map(|&r| 1e-3 * (0.7 * k as f64 + 1.3 * r as f64).sin())
        .collect()
}

/// The model of the instance the test keeps: its state in the standard's machine, its time,
/// and the FMU states it holds (with the machine state and time each saved), plus handles
/// already freed.
pub struct Expected {
    pub state: CsState,
    pub time: f64,
    /// Whether debug logging is on (`loggingOn` of the instantiation, then
    /// `SetDebugLogging` for every category).
    pub logging: bool,
    pub states: Vec<(*mut c_void, CsState, f64)>,
    pub freed: Vec<*mut c_void>,
}

impl Expected {
    pub fn new(logging: bool) -> Expected {
        Expected {
            state: CsState::Instantiated,
            time: 0.0,
            logging,
            states: Vec::new(),
            freed: Vec::new(),
        }
    }
}

/// A value reference: one of the variables, or one past the table (FMI 3.0: `time`), or
/// `u32::MAX`.
fn pick_vr(t: &Target, i: &prop::sample::Index) -> u32 {
    let k = i.index(t.vars.len() + 2);
    match k.checked_sub(t.vars.len()) {
        None => t.vars[k].vr,
        Some(0) => t.vars.len() as u32,
        Some(_) => u32::MAX,
    }
}

fn pick_vrs(t: &Target, v: &[prop::sample::Index]) -> Vec<u32> {
    v.iter().map(|i| pick_vr(t, i)).collect()
}

/// A state handle: one held (`Some(index)`), one freed, or null (both `None`).
fn pick_state(e: &Expected, i: &prop::sample::Index) -> (*mut c_void, Option<usize>) {
    let k = i.index(e.states.len() + e.freed.len() + 1);
    if k < e.states.len() {
        (e.states[k].0, Some(k))
    } else if k < e.states.len() + e.freed.len() {
        (e.freed[k - e.states.len()], None)
    } else {
        (std::ptr::null_mut(), None)
    }
}

/// The finiteness rule of every getter: a call answered OK returned finite values only.
fn finite_if_ok(status: i32, values: &[f64], what: &str) -> Result<(), TestCaseError> {
    if status == FMI2_OK {
        prop_assert!(
            values.iter().all(|x| x.is_finite()),
            "non-finite {} {:?}",
            what,
            values
        );
    }
    Ok(())
}

/// One FMU instance of either version, as the random sequences drive it.
pub trait Subject {
    fn messages(&self) -> Vec<(i32, String)>;
    fn fingerprint(&self) -> Vec<u8>;
    fn try_get_state(&self) -> (i32, *mut c_void);
    fn update_state(&self, s: &mut *mut c_void) -> i32;
    fn set_state(&self, s: *mut c_void) -> i32;
    fn try_free_state(&self, s: &mut *mut c_void) -> i32;
    fn try_serialize(&self, s: *mut c_void) -> (i32, Vec<u8>);
    fn deserialize(&self, bytes: &[u8]) -> (i32, *mut c_void);
    /// The call of `op` (other than the FMU-state ones), or `None` if this version has no
    /// such function.
    fn call(&self, op: &Op, e: &Expected) -> Result<Option<i32>, TestCaseError>;
    /// Whether the standard of this version allows `op` in `state`.
    fn allows(&self, state: CsState, op: &Op) -> bool;
    /// The machine state and time after the legal `op` answered `fmi*OK`.
    fn transition(&self, op: &Op, e: &mut Expected);
    /// Whether this version may send a message with `status` when debug logging is
    /// `logging` (the rule of `fmu_core::Flavor::always_logged`, written out again).
    fn may_log(&self, logging: bool, status: i32) -> bool;
    /// The step of the default experiment, which sets the FMU's time range.
    fn nominal_step(&self) -> f64;
}

/// Apply `op` to `f` and check the answer against `e`, which it updates.
pub fn run<S: Subject>(f: &S, e: &mut Expected, op: &Op) -> Result<(), TestCaseError> {
    let legal = f.allows(e.state, op);
    let set_like = matches!(call_of(op), Call::Set | Call::SetRealInputDerivatives);
    let before = (!legal || set_like).then(|| f.fingerprint());
    let logged_before = f.messages().len();
    let status = match op {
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
        _ => match f.call(op, e)? {
            Some(st) => st,
            None => return Ok(()), // not a function of this version
        },
    };
    prop_assert!(
        matches!(status, FMI2_OK | FMI2_WARNING | FMI2_DISCARD | FMI2_ERROR),
        "status {}",
        status
    );
    let messages = f.messages();
    if let Some((_, m)) = messages.iter().find(|(_, m)| m.contains("panic")) {
        return Err(TestCaseError::fail(format!("{op:?}: {m}")));
    }
    // The logging rule: no callback for a disabled category (FMI 3.0: none at all with
    // logging off; FMI 2.0: warnings and errors always, the rest only with logging on).
    for (st, m) in &messages[logged_before..] {
        prop_assert!(
            f.may_log(e.logging, *st),
            "{:?} with logging {}: message with status {} sent: {}",
            op,
            e.logging,
            st,
            m
        );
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
        // A refused call changes nothing but the machine state (now Error).
        let after = f.fingerprint();
        prop_assert!(
            without_machine_state(&after) == without_machine_state(&before),
            "{:?} in {:?} was rejected but changed the FMU",
            op,
            e.state
        );
    }
    if let Op::DoStep { offset, h } = op
        && status == FMI2_OK
    {
        // The layer compares currentCommunicationPoint with its time to 1e-9 relative to the
        // time (`TIME_RTOL` of `fmu_core::instance`): after steps of 1e6 s, an offset of 1e-3
        // is that round-off and is accepted. (The start time, |start| <= 1e3 here, never
        // widens the tolerance to an offset this strategy draws.)
        prop_assert!(
            offset.abs() <= 1e-9 * e.time.abs() && *h > 0.0 && *h < 1e7,
            "{:?} at t = {} accepted",
            op,
            e.time
        );
    }
    if let Op::Setup { start, .. } = op
        && status == FMI2_OK
    {
        let range = time_range(f.nominal_step());
        prop_assert!(
            start.abs() <= range,
            "startTime {} outside the time range accepted",
            start
        );
    }
    // The transitions of the machine: a legal call answered OK (or Warning) takes its
    // transition; any call answered Error, legal or not, enters the Error state (FMI 2.0
    // section 4.2.4, FMI 3.0 section 2.3.1: `fmu_core::instance::allowed`).
    match status {
        FMI2_OK | FMI2_WARNING if legal => {
            if let Op::SetDebugLogging(on) = op {
                e.logging = *on;
            }
            f.transition(op, e)
        }
        FMI2_ERROR if e.state != CsState::Fatal => e.state = CsState::Error,
        _ => {}
    }
    Ok(())
}

/// The [`Subject`] methods both harness types have under the same names.
macro_rules! forward_harness_calls {
    ($T:ident) => {
        fn messages(&self) -> Vec<(i32, String)> {
            $T::messages(self)
        }
        fn fingerprint(&self) -> Vec<u8> {
            $T::fingerprint(self)
        }
        fn try_get_state(&self) -> (i32, *mut c_void) {
            $T::try_get_state(self)
        }
        fn update_state(&self, s: &mut *mut c_void) -> i32 {
            $T::update_state(self, s)
        }
        fn set_state(&self, s: *mut c_void) -> i32 {
            $T::set_state(self, s)
        }
        fn try_free_state(&self, s: &mut *mut c_void) -> i32 {
            $T::try_free_state(self, s)
        }
        fn try_serialize(&self, s: *mut c_void) -> (i32, Vec<u8>) {
            $T::try_serialize(self, s)
        }
        fn deserialize(&self, bytes: &[u8]) -> (i32, *mut c_void) {
            $T::deserialize(self, bytes)
        }
    };
}

impl Subject for Fmu {
    forward_harness_calls!(Fmu);
    fn call(&self, op: &Op, e: &Expected) -> Result<Option<i32>, TestCaseError> {
        let t = &self.target;
        Ok(Some(match op {
            Op::SetDebugLogging(on) => self.logging(*on),
            Op::Setup { start, stop } => self.setup_at(*start, *stop),
            Op::EnterInit => self.enter_init(),
            Op::ExitInit => self.exit_init(),
            Op::Terminate => self.terminate(),
            Op::Reset => self.reset(),
            Op::DoStep { offset, h } => self.step(e.time + offset, *h),
            Op::SetReal(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_reals(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
            }
            Op::SetInteger(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_integers(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
            }
            Op::SetBoolean(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_booleans(&vrs, &v.iter().map(|p| p.1 as i32).collect::<Vec<_>>())
            }
            Op::GetReal(v) => {
                let (st, x) = self.get_reals(&pick_vrs(t, v));
                finite_if_ok(st, &x, "Real")?;
                st
            }
            Op::GetInteger(v) => self.get_integers(&pick_vrs(t, v)).0,
            Op::GetBoolean(v) => self.get_booleans(&pick_vrs(t, v)).0,
            Op::SetInputDerivatives(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _, _)| pick_vr(t, i)).collect();
                let order: Vec<i32> = v.iter().map(|p| p.1).collect();
                self.set_input_derivatives(&vrs, &order, &v.iter().map(|p| p.2).collect::<Vec<_>>())
            }
            Op::GetOutputDerivatives(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                let (st, d) =
                    self.output_derivatives(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>());
                finite_if_ok(st, &d, "derivative")?;
                st
            }
            Op::GetStatus(kind) => {
                let st = self.get_status(*kind).0;
                // No step is ever pending: no kind is defined for fmi2GetStatus.
                prop_assert_ne!(st, FMI2_OK);
                st
            }
            Op::GetRealStatus(kind) => {
                let mut x = f64::NAN;
                unsafe { (self.api.get_real_status)(self.c, *kind, &mut x) }
            }
            Op::GetBooleanStatus(kind) => {
                let mut b = -1;
                unsafe { (self.api.get_boolean_status)(self.c, *kind, &mut b) }
            }
            Op::NeverLegal => self.cancel_step(),
            Op::SetInt64(_) | Op::GetInt64(_) => return Ok(None),
            Op::GetState
            | Op::UpdateState(_)
            | Op::SetState(_)
            | Op::FreeState(_)
            | Op::SerializeDeserialize(_) => unreachable!("run handles the FMU-state calls"),
        }))
    }
    fn allows(&self, state: CsState, op: &Op) -> bool {
        allows(state, call_of(op))
    }
    fn may_log(&self, logging: bool, status: i32) -> bool {
        logging || status == FMI2_WARNING || status >= FMI2_ERROR
    }
    fn nominal_step(&self) -> f64 {
        self.target.step
    }
    fn transition(&self, op: &Op, e: &mut Expected) {
        match op {
            Op::Setup { start, .. } => e.time = *start,
            Op::EnterInit => e.state = CsState::InitializationMode,
            Op::ExitInit => e.state = CsState::StepComplete,
            Op::Terminate => e.state = CsState::Terminated,
            Op::Reset => (e.state, e.time) = (CsState::Instantiated, 0.0),
            Op::DoStep { offset, h } => e.time = e.time + offset + h,
            _ => {}
        }
    }
}

/// Whether FMI 3.0 allows `call` in `state`: the functions callable in each state of
/// Co-Simulation without Event Mode (FMI 3.0, section 4.2.1), written out independently of
/// the layer's masks, in the terms of the FMI 2.0 table (`fmi3EnterInitializationMode` is
/// both `SetupExperiment` and `EnterInitializationMode`; `Error` is the state after a failed
/// call in which, as in FMI 2.0, values may be read for diagnosis and an FMU state restored).
/// `fmi3EnterStepMode` (Event Mode only) is legal nowhere.
pub fn allows3(state: CsState, call: Call) -> bool {
    use CsState::*;
    if state == Fatal {
        return false;
    }
    match call {
        Call::SetDebugLogging | Call::Reset | Call::FmuState => true,
        Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
        Call::ExitInitializationMode => state == InitializationMode,
        Call::Terminate => state == StepComplete,
        Call::Get => matches!(
            state,
            InitializationMode | StepComplete | Terminated | Error
        ),
        Call::Set => matches!(state, Instantiated | InitializationMode | StepComplete),
        Call::GetRealOutputDerivatives => matches!(state, StepComplete | Terminated | Error),
        Call::DoStep => state == StepComplete,
        Call::CancelStep => false,
        Call::SetRealInputDerivatives | Call::GetStatus => false, // not in FMI 3.0
    }
}

impl Subject for Fmu3 {
    forward_harness_calls!(Fmu3);
    fn call(&self, op: &Op, e: &Expected) -> Result<Option<i32>, TestCaseError> {
        let t = &self.target;
        Ok(Some(match op {
            Op::SetDebugLogging(on) => self.logging(*on),
            Op::Setup { start, stop } => self.enter_init_with(None, *start, *stop),
            Op::EnterInit => self.enter_init(),
            Op::ExitInit => self.exit_init(),
            Op::Terminate => self.terminate(),
            Op::Reset => self.reset(),
            Op::DoStep { offset, h } => {
                let (st, o) = self.step_outcome(e.time + offset, *h);
                let flags = [
                    o.event_handling_needed,
                    o.terminate_simulation,
                    o.early_return,
                ];
                prop_assert_eq!(flags, [FMI3_FALSE; 3]);
                if st == FMI2_OK {
                    prop_assert_eq!(o.last_successful_time, e.time + offset + h);
                } else if e.state == CsState::StepComplete {
                    prop_assert_eq!(o.last_successful_time, e.time, "after a failed step");
                }
                st
            }
            Op::SetReal(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_float64s(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
            }
            Op::SetInteger(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_int32s(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
            }
            Op::SetInt64(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_int64s(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>())
            }
            Op::SetBoolean(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                self.set_booleans(&vrs, &v.iter().map(|p| p.1 as u8).collect::<Vec<_>>())
            }
            Op::GetReal(v) => {
                let vrs = pick_vrs(t, v);
                let (st, x) = self.get_float64s(&vrs);
                finite_if_ok(st, &x, "Float64")?;
                if st == FMI2_OK {
                    if let Some(p) = vrs.iter().position(|&r| r == self.time_vr()) {
                        prop_assert_eq!(x[p], e.time, "time");
                    }
                }
                st
            }
            Op::GetInteger(v) => self.get_int32s(&pick_vrs(t, v)).0,
            Op::GetInt64(v) => self.get_int64s(&pick_vrs(t, v)).0,
            Op::GetBoolean(v) => self.get_booleans(&pick_vrs(t, v)).0,
            Op::GetOutputDerivatives(v) => {
                let vrs: Vec<u32> = v.iter().map(|(i, _)| pick_vr(t, i)).collect();
                let (st, d) =
                    self.output_derivatives(&vrs, &v.iter().map(|p| p.1).collect::<Vec<_>>());
                finite_if_ok(st, &d, "derivative")?;
                st
            }
            Op::NeverLegal => unsafe { (self.api.enter_step_mode)(self.c) },
            Op::SetInputDerivatives(_)
            | Op::GetStatus(_)
            | Op::GetRealStatus(_)
            | Op::GetBooleanStatus(_) => return Ok(None),
            Op::GetState
            | Op::UpdateState(_)
            | Op::SetState(_)
            | Op::FreeState(_)
            | Op::SerializeDeserialize(_) => unreachable!("run handles the FMU-state calls"),
        }))
    }
    fn allows(&self, state: CsState, op: &Op) -> bool {
        allows3(state, call_of(op))
    }
    fn may_log(&self, logging: bool, _status: i32) -> bool {
        logging
    }
    fn nominal_step(&self) -> f64 {
        self.target.step
    }
    fn transition(&self, op: &Op, e: &mut Expected) {
        match op {
            Op::Setup { start, .. } => (e.state, e.time) = (CsState::InitializationMode, *start),
            Op::EnterInit => (e.state, e.time) = (CsState::InitializationMode, 0.0),
            Op::ExitInit => e.state = CsState::StepComplete,
            Op::Terminate => e.state = CsState::Terminated,
            Op::Reset => (e.state, e.time) = (CsState::Instantiated, 0.0),
            Op::DoStep { offset, h } => e.time = e.time + offset + h,
            _ => {}
        }
    }
}
