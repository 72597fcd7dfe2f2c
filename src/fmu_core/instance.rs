//! One FMU instance: the Co-Simulation state machine around a [`Model`], in safe Rust, for
//! both FMI versions. The skins (`fmi2::api`, `fmi3::api`) convert the C arguments and call
//! these methods; every message names the calling function, which the skin passes in.

use std::collections::BTreeMap;
use std::ffi::{CString, c_void};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use super::log::{LOG_CATEGORY_NAMES, Logger};
use super::{CallResult, ERROR, Flavor, OK, WARNING};
use crate::model::{Causality, Context, Kind, Model, Severity, Value, VarStore, Variability};

/// The states of Co-Simulation, named after FMI 2.0 (section 4.2.4); FMI 3.0 calls
/// `StepComplete` Step Mode (its names: [`Flavor::state_names`]). `doStep` is synchronous
/// here, so "step in progress" and "step canceled" never occur, and `StepFailed` is never
/// entered (a failed step goes to `Error`); it stays in the enumeration because serialized
/// states encode the state by its index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl MachineState {
    pub(crate) fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// Masks of the states in which each function may be called (the same shape in FMI 2.0
/// and 3.0: `fmi3EnterInitializationMode` takes the place of `fmi2SetupExperiment` and
/// `fmi2EnterInitializationMode`, both [`SETUP`](allowed::SETUP)).
///
/// A function that answers `fmi2Error` / `fmi3Error`, for whatever reason (called in a
/// state where it is not allowed, an argument refused: an unknown value reference, a
/// value of the wrong type, NaN, a parameter outside its declared bounds; a failed step),
/// leaves the instance in the `Error` state, in both versions. FMI 2.0 (section 4.2.4, the
/// state machine of Co-Simulation) takes any function returning `fmi2Error` to state
/// `error`; FMI 3.0 (section 2.3.1) says "if any function called in super state FMU State
/// Setable returns fmi3Error, the FMU enters state Terminated", which allows the same
/// calls as our `Error`: the getters (for diagnosis), the FMU-state functions, `Reset`,
/// `SetDebugLogging` and `FreeInstance`, and not `DoStep`. A refused call stores nothing
/// (multi-value calls check every entry first), so restoring an FMU state saved before it
/// (`fmi2SetFMUstate` is allowed in `Error`) continues exactly as if the call had not been
/// made; `Reset` starts over. Only a null instance, which has no state, is left as it is.
pub(crate) mod allowed {
    use super::MachineState::*;
    const fn m(states: &[super::MachineState]) -> u8 {
        let mut b = 0;
        let mut i = 0;
        while i < states.len() {
            b |= 1 << (states[i] as u8);
            i += 1;
        }
        b
    }
    pub const ANY_BUT_FATAL: u8 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const SETUP: u8 = m(&[Instantiated]);
    pub const EXIT_INIT: u8 = m(&[InitializationMode]);
    pub const TERMINATE: u8 = m(&[StepComplete, StepFailed]);
    pub const GET: u8 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const SET: u8 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const STATE: u8 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const DO_STEP: u8 = m(&[StepComplete]);
    pub const OUTPUT_DER: u8 = m(&[StepComplete, StepFailed, Terminated, Error]);
    pub const STATUS: u8 = m(&[StepComplete, StepFailed, Terminated]);
}

/// What an FMU state (`fmi2FMUstate`, `fmi3FMUState`) holds: everything that determines the future.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub(crate) state: MachineState,
    pub(crate) time: f64,
    pub(crate) model: M,
    pub(crate) input_der: Vec<f64>,
    pub(crate) last_h: f64,
    pub(crate) prev_outputs: Vec<f64>,
    pub(crate) cur_outputs: Vec<f64>,
    pub(crate) input_der_active: bool,
    pub(crate) outputs_dirty: bool,
}

/// Relative tolerance of the check of `currentCommunicationPoint` against the FMU's time:
/// relative to the FMU's current time (never to the start time, which a restored state has
/// left behind), since a master's and the FMU's sums of the same steps differ by the
/// rounding of the time, not of the step. At t = 0 the communication point must be exact.
const TIME_RTOL: f64 = 1e-9;

/// The time of an FMU must resolve this fraction of its nominal communication step (the
/// step of the default experiment): beyond `|t| = TIME_RESOLUTION * h_nominal / f64::EPSILON`
/// (4.5e6 s for a 1 ms step) a step of nominal size is no longer representable as a change
/// of time to one part in a million, and a little further `t + h == t`: time stops. That is
/// the FMU's time range: start times outside it are refused at set-up, steps that leave it
/// are refused. Inside it every step with `t + h > t` is taken, whatever the rounding of
/// `t + h` (at t = 86400 s, `(t + h) - t` differs from h = 1 ms by 1e-8 relative): the
/// model advances by `h`, the master's step, and the FMU's time becomes the master's `t + h`.
const TIME_RESOLUTION: f64 = 1e-6;

/// The largest `|t|` in the time range of a model whose nominal step is `nominal`.
fn time_range(nominal: f64) -> f64 {
    TIME_RESOLUTION * nominal / f64::EPSILON
}

/// Handles of FMU states: a process-wide counter, so a handle is never reused (the handle
/// of a state freed with its instance cannot later name a state of another instance).
static NEXT_STATE_HANDLE: AtomicUsize = AtomicUsize::new(1);

/// An instance created by `fmi2Instantiate` or `fmi3InstantiateCoSimulation`.
pub struct Instance<M: Model> {
    pub(crate) name: CString,
    pub(crate) resource_dir: Option<PathBuf>,
    logger: Logger,
    env: *mut c_void,
    logging_on: bool,
    categories: [bool; LOG_CATEGORY_NAMES.len()],
    /// What differs between the FMI versions (state names, the `time` variable).
    flavor: &'static Flavor,
    pub(crate) state: MachineState,
    pub(crate) time: f64,
    tolerance: Option<f64>,
    stop_time: Option<f64>,
    pub(crate) model: M,
    /// `M::Vars::vars()`, looked up once (the per-value set and get paths index it).
    vars: &'static [crate::model::Var],
    /// Real outputs at the end of the step before the last one, by position in
    /// `real_outputs`: the left end of the backward difference for output derivatives.
    prev_outputs: Vec<f64>,
    /// Real outputs at the end of the last step.
    cur_outputs: Vec<f64>,
    /// Value references of the Real outputs.
    real_outputs: Vec<u32>,
    last_h: f64,
    /// Whether some input derivative may be non-zero (skips the input update otherwise).
    input_der_active: bool,
    /// First derivatives of real inputs, by value reference.
    pub(crate) input_der: Vec<f64>,
    pub(crate) outputs_dirty: bool,
    /// Whether `Model::initialize` succeeded since instantiation or the last reset: until
    /// then outputs are derived by initializing (as in Initialization Mode), so that an
    /// instance whose initialization failed never serves outputs of bad parameters, in the
    /// Error state included.
    initialized: bool,
    /// Value references of the Real inputs (checked for overflow before a step that moves
    /// them along their derivatives).
    real_inputs: Vec<u32>,
    /// The FMU states this instance allocated (`fmi2GetFMUstate`, `fmi2DeSerializeFMUstate`)
    /// and not yet freed, by handle. The `fmi2FMUstate` given to the master is the handle, not
    /// an address: every state function looks it up here, so a stale, foreign or freed handle
    /// is an error with a reason instead of a dangling pointer, and `fmi2FreeInstance` frees
    /// the states still open with the instance (FMI 2.0: it frees everything the FMU allocated).
    states: BTreeMap<usize, Snapshot<M>>,
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(
        name: CString,
        resource_dir: Option<PathBuf>,
        logger: Logger,
        env: *mut c_void,
        logging_on: bool,
        flavor: &'static Flavor,
    ) -> Self {
        Instance {
            name,
            resource_dir,
            logger,
            env,
            logging_on,
            categories: [logging_on; LOG_CATEGORY_NAMES.len()],
            flavor,
            state: MachineState::Instantiated,
            time: 0.0,
            tolerance: None,
            stop_time: None,
            model: M::new(),
            vars: M::Vars::vars(),
            prev_outputs: Vec::new(),
            cur_outputs: Vec::new(),
            real_outputs: Self::real_vrs(Causality::Output),
            last_h: 0.0,
            input_der_active: false,
            input_der: vec![0.0; M::Vars::vars().len()],
            outputs_dirty: true,
            initialized: false,
            real_inputs: Self::real_vrs(Causality::Input),
            states: BTreeMap::new(),
        }
    }

    /// Value references of the Real variables of `causality`, in table order.
    fn real_vrs(causality: Causality) -> Vec<u32> {
        M::Vars::vars()
            .iter()
            .filter(|v| v.causality == causality && v.kind == Kind::Real)
            .map(|v| v.vr)
            .collect()
    }

    /// Send `msg` to the environment's logger, if the version's rule lets it through
    /// ([`Flavor::always_logged`]): otherwise only when logging is on and the message's
    /// category is enabled (`logAll` switches every category).
    pub(crate) fn log(&self, status: i32, msg: &str) {
        if self.log_enabled(status) {
            self.logger.send(self.env, &self.name, status, msg);
        }
    }

    /// Whether a message with `status` reaches the environment's callback.
    pub(crate) fn log_enabled(&self, status: i32) -> bool {
        (self.flavor.always_logged)(status)
            || (self.logging_on && self.categories[super::log::category_of(status)])
    }

    /// Log `msg` as an error and enter the Error state: what every function of either
    /// version does when it answers `fmi*Error` (see [`allowed`]).
    #[cold]
    #[inline(never)]
    pub(crate) fn fail(&mut self, msg: &str) {
        self.enter_error_state();
        self.log(ERROR, msg);
    }

    /// The Error state, unless the instance is already beyond it (Fatal).
    pub(crate) fn enter_error_state(&mut self) {
        if self.state != MachineState::Fatal {
            self.state = MachineState::Error;
        }
    }

    /// How the standard of this instance names `state`.
    pub(crate) fn state_name(&self, state: MachineState) -> &'static str {
        self.flavor.state_names[state as usize]
    }

    /// Table index of the independent variable `time` (FMI 3.0 only; the skin maps value
    /// references to indices).
    pub(crate) fn time_vr(&self) -> Option<u32> {
        (self.flavor.time_variable).then(|| super::time_index(self.vars))
    }

    pub(crate) fn check_state(&self, mask: u8, function: &str) -> CallResult<()> {
        if self.state.bit() & mask != 0 {
            Ok(())
        } else {
            Err(self.wrong_state(function))
        }
    }

    /// The reason of [`Self::check_state`] (out of line: the per-call path never touches the
    /// state names, which cost two instructions per call when LLVM hoisted their load).
    #[cold]
    #[inline(never)]
    fn wrong_state(&self, function: &str) -> String {
        format!(
            "{function} must not be called in state {}",
            self.state_name(self.state)
        )
    }

    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[String],
        f: &str,
    ) -> CallResult<()> {
        if categories.is_empty() {
            self.logging_on = on;
            self.categories = [on; LOG_CATEGORY_NAMES.len()];
            return Ok(());
        }
        let mut categories_now = self.categories;
        for c in categories {
            let Some(i) = LOG_CATEGORY_NAMES.iter().position(|n| n == c) else {
                return Err(format!("{f}: unknown log category \"{c}\""));
            };
            if LOG_CATEGORY_NAMES[i] == "logAll" {
                // Every category at once.
                categories_now = [on; LOG_CATEGORY_NAMES.len()];
            } else {
                categories_now[i] = on;
            }
        }
        // `logAll` reads as on while every other category is.
        let last = LOG_CATEGORY_NAMES.len() - 1;
        categories_now[last] = categories_now[..last].iter().all(|&c| c);
        self.categories = categories_now;
        self.logging_on = self.categories.iter().any(|&c| c);
        Ok(())
    }

    /// The experiment of `fmi2SetupExperiment` / `fmi3EnterInitializationMode`. Refused (and
    /// nothing changed): a start time that is not finite or outside the time range of the
    /// FMU, a stop time before the start, a tolerance that is not finite. A tolerance of 0
    /// or below (OMSimulator passes `toleranceDefined = true, tolerance = 0` when a system
    /// gives none) is met with the component's default tolerance and a warning, the
    /// returned `Ok(true)`: the call then answers `fmi2Warning` / `fmi3Warning`.
    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
        f: &str,
    ) -> CallResult<bool> {
        if !start.is_finite() {
            return Err(format!("{f}: startTime = {start} is not finite"));
        }
        let range = time_range(M::INFO.default_experiment.2);
        if start.abs() > range {
            return Err(format!(
                "{f}: startTime = {start} is outside the time range of this FMU, |t| <= {range} s (beyond it a change of time of its nominal step {} s is not representable to {TIME_RESOLUTION} relative)",
                M::INFO.default_experiment.2
            ));
        }
        if let Some(tol) = tolerance
            && !tol.is_finite()
        {
            return Err(format!("{f}: tolerance = {tol} is not finite"));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(format!(
                "{f}: stopTime = {stop} must be finite and >= startTime = {start}"
            ));
        }
        let replaced = tolerance.is_some_and(|tol| tol <= 0.0);
        self.tolerance = tolerance.filter(|&tol| tol > 0.0);
        self.time = start;
        self.stop_time = stop;
        if replaced {
            self.log(
                WARNING,
                &format!(
                    "{f}: tolerance = {} is not positive; the default tolerance {} of {} is used",
                    tolerance.unwrap_or_default(),
                    M::INFO.default_experiment.3,
                    M::INFO.identifier
                ),
            );
        }
        Ok(replaced)
    }

    /// The relative tolerance models use for internal solvers.
    pub fn tolerance(&self) -> f64 {
        self.tolerance.unwrap_or(M::INFO.default_experiment.3)
    }

    /// Run `f` with a [`Context`] whose log goes to this instance's logger.
    fn with_context<T>(
        &mut self,
        h: f64,
        f: impl FnOnce(&mut M, &mut Context) -> T,
    ) -> (T, Vec<(Severity, String)>) {
        let mut messages = Vec::new();
        let tolerance = self.tolerance();
        let mut sink = |s: Severity, m: &str| messages.push((s, m.to_string()));
        let mut ctx = Context::new(self.time, h, tolerance, &self.input_der, &mut sink);
        let out = f(&mut self.model, &mut ctx);
        (out, messages)
    }

    #[inline]
    fn emit(&self, messages: Vec<(Severity, String)>) {
        // Most steps log nothing: skip the loop and the drop of the (never allocated) vector.
        if !messages.is_empty() {
            self.emit_all(messages);
        }
    }

    #[cold]
    #[inline(never)]
    fn emit_all(&self, messages: Vec<(Severity, String)>) {
        for (s, m) in messages {
            let status = match s {
                Severity::Info => OK,
                Severity::Warning => WARNING,
                Severity::Error => ERROR,
            };
            self.log(status, &m);
        }
    }

    pub(crate) fn initialize(&mut self) -> CallResult<()> {
        let t = self.time;
        let (result, messages) = self.with_context(0.0, |m, ctx| m.initialize(ctx));
        self.emit(messages);
        result.map_err(|e| format!("initialization failed at t = {t}: {e}"))?;
        self.model
            .update_outputs(t)
            .map_err(|e| format!("initialization failed at t = {t}: {e}"))?;
        self.outputs_dirty = false;
        self.initialized = true;
        self.record_outputs();
        self.prev_outputs.clone_from(&self.cur_outputs);
        Ok(())
    }

    /// Shift the outputs of the last communication point into `prev_outputs` and read
    /// the current Real outputs into `cur_outputs` (for backward differences).
    /// Inlined: out of line, the call cost about 10 instructions per step.
    #[inline(always)]
    fn record_outputs(&mut self) {
        if M::EXACT_OUTPUT_DERIVATIVES {
            return; // never differenced
        }
        std::mem::swap(&mut self.prev_outputs, &mut self.cur_outputs);
        if !self.model.vars().write_real_outputs(&mut self.cur_outputs) {
            self.first_record();
        }
    }

    /// [`Self::record_outputs`] into a cache not yet of the outputs' length (the first).
    #[cold]
    #[inline(never)]
    fn first_record(&mut self) {
        self.cur_outputs.clear();
        // In the order of `real_outputs` (both follow `vars()`).
        self.model.vars().push_real_outputs(&mut self.cur_outputs);
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> CallResult<()> {
        self.initialize()?;
        self.state = MachineState::StepComplete;
        Ok(())
    }

    pub(crate) fn reset(&mut self) {
        self.state = MachineState::Instantiated;
        self.time = 0.0;
        self.tolerance = None;
        self.stop_time = None;
        self.model = M::new();
        self.prev_outputs.clear();
        self.cur_outputs.clear();
        self.last_h = 0.0;
        self.input_der_active = false;
        self.input_der.iter_mut().for_each(|d| *d = 0.0);
        self.outputs_dirty = true;
        self.initialized = false;
    }

    /// Bring outputs up to date with the inputs (lazy: only after an input changed).
    pub(crate) fn ensure_outputs(&mut self) -> CallResult<()> {
        if !self.outputs_dirty {
            return Ok(());
        }
        if self.state == MachineState::InitializationMode || !self.initialized {
            // Initial unknowns depend on the parameters set so far: derive them now.
            // `Model::initialize` only derives from parameters, so repeating it is safe.
            self.initialize()?;
        } else {
            self.model
                .update_outputs(self.time)
                .map_err(|e| format!("outputs at t = {}: {e}", self.time))?;
            self.outputs_dirty = false;
        }
        Ok(())
    }

    pub(crate) fn var(&self, vr: u32, function: &str) -> CallResult<&'static crate::model::Var> {
        self.vars
            .get(vr as usize)
            .ok_or_else(|| format!("{function}: unknown value reference {vr}"))
    }

    pub(crate) fn get(&mut self, vr: u32, function: &str) -> CallResult<Value> {
        self.var(vr, function)?;
        self.ensure_outputs()?;
        self.model
            .vars()
            .get(vr)
            .ok_or_else(|| format!("{function}: unknown value reference {vr}"))
    }

    /// The per-step path of `fmi2GetReal` and `fmi3GetFloat64`: the Real variables at table
    /// indices `vrs[k] - offset` (the version's numbering: 0 in FMI 2.0, 1 in FMI 3.0) into
    /// `out`, when the outputs are up to date and every value is a finite Real; `false`
    /// otherwise, and the caller answers by the general path ([`Self::get_reals`]), which
    /// updates the outputs or names the reason. One pass, one test at the end: the
    /// finiteness of every value is accumulated without a branch per value.
    #[inline(always)]
    pub(crate) fn try_get_reals(&self, vrs: &[u32], out: &mut [f64], offset: u32) -> bool {
        if self.outputs_dirty {
            return false;
        }
        let vars = self.model.vars();
        let mut ok = true;
        for (&r, o) in vrs.iter().zip(out.iter_mut()) {
            let x = vars.real(r.wrapping_sub(offset));
            ok &= x.is_some_and(f64::is_finite);
            *o = x.unwrap_or(0.0);
        }
        ok
    }

    /// The per-step path of `fmi2SetReal` and `fmi3SetFloat64` (value references numbered as
    /// in [`Self::try_get_reals`]): when every value is a finite number for a Real input, which
    /// [`Self::check_set`] accepts in every state the mask lets through (FMI 2.0, Table 3),
    /// store them all and return `true`; otherwise change nothing and return `false`, and the
    /// caller answers by the general path ([`Self::set_reals`]: parameters, the reasons).
    #[inline(always)]
    pub(crate) fn try_set_reals(&mut self, vrs: &[u32], vals: &[f64], offset: u32) -> bool {
        let vars = self.model.vars_mut();
        let mut ok = vrs.len() == vals.len();
        for (&r, &x) in vrs.iter().zip(vals) {
            ok &= x.is_finite() & vars.real_input_mut(r.wrapping_sub(offset)).is_some();
        }
        if !ok {
            return false;
        }
        for (&r, &x) in vrs.iter().zip(vals) {
            let i = r.wrapping_sub(offset);
            if let Some(u) = vars.real_input_mut(i) {
                // `store` of an input, in place; a new value starts a new extrapolation.
                *u = x;
            }
            if let Some(d) = self.input_der.get_mut(i as usize) {
                *d = 0.0;
            }
        }
        self.outputs_dirty |= !vrs.is_empty();
        true
    }

    /// `fmi2GetReal`, `fmi3GetFloat64`: the Real variables `vrs` into `out` (as long).
    /// `time`: the value reference of the independent variable, if the version has one.
    #[inline(always)]
    pub(crate) fn get_reals(
        &mut self,
        vrs: &[u32],
        out: &mut [f64],
        f: &str,
        time: Option<u32>,
    ) -> CallResult<()> {
        // The outputs are brought up to date once, where the per-value path below would
        // first do it (after checking the first value reference; later calls are no-ops).
        if let Some(&first) = vrs.first() {
            if Some(first) != time {
                self.var(first, f)?;
            }
            self.ensure_outputs()?;
        }
        for (&r, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(x) = self.model.vars().real(r)
                && x.is_finite()
            {
                *o = x;
                continue;
            }
            if Some(r) == time {
                *o = self.time;
                continue;
            }
            // Not a finite Real: the reason, by the general path.
            match self.get(r, f)? {
                Value::Real(x) if x.is_finite() => *o = x,
                Value::Real(x) => {
                    let name = self.var(r, f)?.name;
                    return Err(format!("{f}: {name} = {x} is not finite (model failure)"));
                }
                _ => {
                    let v = self.var(r, f)?;
                    return Err(format!("{f}: {} has type {:?}", v.name, v.kind));
                }
            }
        }
        Ok(())
    }

    /// `fmi2SetReal`, `fmi3SetFloat64`: every value checked first (a rejected call changes
    /// nothing), with a short path for the per-step case: a finite value of a Real input,
    /// which [`Self::check_set`] accepts in every state the mask lets through (FMI 2.0,
    /// Table 3). `time` as in [`Self::get_reals`]: it cannot be set.
    #[inline(always)]
    pub(crate) fn set_reals(
        &mut self,
        vrs: &[u32],
        vals: &[f64],
        f: &str,
        time: Option<u32>,
    ) -> CallResult<()> {
        for (&r, &x) in vrs.iter().zip(vals) {
            if !(x.is_finite() && self.model.vars_mut().real_input_mut(r).is_some()) {
                if Some(r) == time {
                    return Err(Self::time_not_settable(r, f));
                }
                self.check_set(r, Value::Real(x), f)?;
            }
        }
        for (&r, &x) in vrs.iter().zip(vals) {
            if let Some(u) = self.model.vars_mut().real_input_mut(r) {
                // `store` of an input, in place.
                *u = x;
                self.input_der[r as usize] = 0.0;
                self.outputs_dirty = true;
            } else {
                let var = self.var(r, f)?;
                self.store(var, Value::Real(x), f)?;
            }
        }
        Ok(())
    }

    #[cold]
    pub(crate) fn time_not_settable(r: u32, f: &str) -> String {
        format!("{f}: time (value reference {r}) is the independent variable; it cannot be set")
    }

    /// Everything a set function must reject, checked without changing anything: the
    /// variable exists, may be set in this state (FMI 2.0, section 4.2.4 and Table 3), and
    /// takes this value (type, finite Real, Enumeration item). Returns the variable for
    /// [`Self::store`].
    pub(crate) fn check_set(
        &self,
        vr: u32,
        value: Value,
        function: &str,
    ) -> CallResult<&'static crate::model::Var> {
        let var = self.var(vr, function)?;
        let settable = match (var.causality, self.state) {
            (
                Causality::Parameter,
                MachineState::Instantiated | MachineState::InitializationMode,
            ) => true,
            (Causality::Parameter, MachineState::StepComplete) => {
                var.variability == Variability::Tunable
            }
            (Causality::Input, _) => true,
            _ => false,
        };
        let valid = match (var.kind, value) {
            (Kind::Real, Value::Real(x)) => x.is_finite() && Self::within_bounds(var, x),
            (Kind::Enumeration(e), Value::Integer(i)) => i >= 1 && i as usize <= e.items.len(),
            (Kind::Integer, Value::Integer(i)) => Self::within_bounds(var, f64::from(i)),
            (Kind::Boolean, Value::Boolean(_)) => true,
            _ => false,
        };
        if settable && valid {
            Ok(var)
        } else {
            Err(self.set_error(var, value, settable, function))
        }
    }

    /// A parameter's value lies within the `min`/`max` its model description declares (the
    /// bounds of the physics, FMI 2.0 section 2.2.7: inclusive). The layer refuses a value
    /// outside them at the set call, so that what a master's GUI and a checker read from the
    /// model description is what the FMU accepts; the physics' own checks at initialization
    /// (relations between parameters, the bounds again for the physics used on its own)
    /// then name the reason of what remains. Inputs carry no bounds.
    fn within_bounds(var: &crate::model::Var, x: f64) -> bool {
        var.causality != Causality::Parameter
            || (var.min.is_none_or(|m| x >= m) && var.max.is_none_or(|m| x <= m))
    }

    /// The reason [`Self::check_set`] refused (out of line: the per-step path never builds it).
    #[cold]
    #[inline(never)]
    fn set_error(
        &self,
        var: &crate::model::Var,
        value: Value,
        settable: bool,
        function: &str,
    ) -> String {
        if !settable {
            return format!(
                "{function}: variable {} (causality {:?}, variability {:?}) cannot be set in state {}",
                var.name,
                var.causality,
                var.variability,
                self.state_name(self.state)
            );
        }
        let range = || {
            let lo = var.min.map_or("-inf".to_string(), |m| format!("{m}"));
            let hi = var.max.map_or("inf".to_string(), |m| format!("{m}"));
            format!("[{lo}, {hi}]")
        };
        match (var.kind, value) {
            (Kind::Real, Value::Real(x)) if x.is_finite() => format!(
                "{function}: {} = {x} {} rejected: outside the declared range {} (min and max of the model description)",
                var.name,
                var.unit,
                range()
            ),
            (Kind::Integer, Value::Integer(i)) => format!(
                "{function}: {} = {i} rejected: outside the declared range {} (min and max of the model description)",
                var.name,
                range()
            ),
            (Kind::Real, Value::Real(x)) => {
                format!(
                    "{function}: {} = {x} rejected: not a finite number",
                    var.name
                )
            }
            (Kind::Enumeration(e), Value::Integer(i)) => format!(
                "{function}: {} = {i} rejected: {} has items 1..={}",
                var.name,
                e.name,
                e.items.len()
            ),
            _ => format!("{function}: {} has type {:?}", var.name, var.kind),
        }
    }

    /// Store a value [`Self::check_set`] accepted for `var`.
    pub(crate) fn store(
        &mut self,
        var: &crate::model::Var,
        value: Value,
        function: &str,
    ) -> CallResult<()> {
        if !self.model.vars_mut().set(var.vr, value) {
            return Err(format!("{function}: could not store {}", var.name));
        }
        // A new input value starts a new extrapolation: its derivative must be given anew.
        if var.causality == Causality::Input {
            self.input_der[var.vr as usize] = 0.0;
        }
        self.outputs_dirty = true;
        Ok(())
    }

    /// Everything `fmi2SetRealInputDerivatives` must reject, checked without changing
    /// anything (the call is all or nothing, like the set calls): a Real input, order 1,
    /// a finite value.
    pub(crate) fn check_input_derivative(&self, vr: u32, order: i32, value: f64) -> CallResult<()> {
        let f = "fmi2SetRealInputDerivatives";
        let var = self.var(vr, f)?;
        if var.causality != Causality::Input || var.kind != Kind::Real {
            return Err(format!("{f}: {} is not a Real input", var.name));
        }
        if order != 1 {
            return Err(format!(
                "{f}: order {order} for {} not supported (inputs are extrapolated to first order)",
                var.name
            ));
        }
        if !value.is_finite() {
            return Err(format!(
                "{f}: derivative of {} = {value} rejected: not finite",
                var.name
            ));
        }
        Ok(())
    }

    /// Store the derivatives `values` of the inputs `vrs` that [`Self::check_input_derivative`]
    /// accepted (whether any is non-zero is noted once for the call).
    #[inline(always)]
    pub(crate) fn store_input_derivatives(&mut self, vrs: &[u32], values: &[f64]) {
        let mut active = false;
        for (&r, &x) in vrs.iter().zip(values) {
            if let Some(d) = self.input_der.get_mut(r as usize) {
                *d = x;
            }
            active |= x != 0.0;
        }
        self.input_der_active |= active;
    }

    /// `fmi2GetRealOutputDerivatives`, `fmi3GetOutputDerivatives`: the derivative of order
    /// `order` of the Real output `vr`. The getters' finiteness rule holds here too: a
    /// derivative that is not finite (an infinite output differenced, an exact derivative
    /// that overflowed) is refused with the reason, never returned.
    pub(crate) fn output_derivative(&mut self, vr: u32, order: i32, f: &str) -> CallResult<f64> {
        let d = self.output_derivative_value(vr, order, f)?;
        if d.is_finite() {
            Ok(d)
        } else {
            let name = self.var(vr, f)?.name;
            Err(format!(
                "{f}: derivative of {name} = {d} is not finite (model failure)"
            ))
        }
    }

    fn output_derivative_value(&mut self, vr: u32, order: i32, f: &str) -> CallResult<f64> {
        let var = self.var(vr, f)?;
        if var.kind != Kind::Real || var.causality != Causality::Output {
            return Err(format!("{f}: {} is not a Real output", var.name));
        }
        if order < 1 {
            return Err(format!("{f}: order {order} is not positive"));
        }
        self.ensure_outputs()?;
        if let Some(d) = self
            .model
            .output_derivative(vr, order as u32, &self.input_der)
        {
            return Ok(d);
        }
        if order > 1 {
            return Err(format!(
                "{f}: order {order} of {} not available (maximum 1)",
                var.name
            ));
        }
        if M::EXACT_OUTPUT_DERIVATIVES {
            // The model knows every first derivative; it has none now (non-finite inputs).
            return Err(format!(
                "{f}: derivative of {} cannot be evaluated at the current inputs",
                var.name
            ));
        }
        // Backward difference over the last step.
        let now = match self.model.vars().get(vr) {
            Some(Value::Real(x)) => x,
            _ => return Ok(0.0),
        };
        let pos = self.real_outputs.iter().position(|&r| r == vr);
        match pos.and_then(|p| self.prev_outputs.get(p)) {
            Some(before) if self.last_h > 0.0 => Ok((now - before) / self.last_h),
            _ => Ok(0.0),
        }
    }

    /// Inlined into each skin's `doStep` (both skins call it; out of line, the call and
    /// its arguments cost about 25 instructions per step).
    #[inline(always)]
    pub(crate) fn do_step(&mut self, t: f64, h: f64, f: &str) -> CallResult<()> {
        if !t.is_finite() || (t - self.time).abs() > TIME_RTOL * self.time.abs() {
            return Err(self.not_at_time(t, f));
        }
        // Positive and finite; NaN fails both comparisons.
        if !(h > 0.0 && h <= f64::MAX) {
            return Err(format!("{f}: communicationStepSize = {h} must be positive"));
        }
        let t_end = t + h;
        let nominal = M::INFO.default_experiment.2;
        if !(t_end.abs() <= time_range(nominal)) {
            return Err(self.out_of_range(t_end, f));
        }
        if t_end <= t {
            return Err(format!(
                "{f}: communicationStepSize = {h} does not advance the time at t = {t} (t + h == t in double precision)"
            ));
        }
        if let Some(stop) = self.stop_time
            && t_end > stop + TIME_RTOL * stop.abs().max(self.time.abs())
        {
            return Err(format!("{f}: step to {t_end} passes stopTime = {stop}"));
        }
        if self.input_der_active && !self.model.vars().inputs_finite_after(&self.input_der, h) {
            self.check_inputs_at(h, f)?;
        }
        // Models are transactional (see `Model::do_step`): on error they are unchanged,
        // so no copy is taken here; that keeps a step of a small model near 50 ns.
        let (result, messages) = self.with_context(h, |m, ctx| m.do_step(ctx));
        self.emit(messages);
        result.map_err(|e| format!("step from t = {t} to {} failed: {e}", t + h))?;
        if self.input_der_active {
            // Inputs followed their derivatives over the step: leave them at t + h. Only
            // Real inputs carry derivatives (fmi2SetRealInputDerivatives checks).
            self.model.vars_mut().advance_inputs(&self.input_der, h);
        }
        if let Err(e) = self.model.update_outputs(t_end) {
            // The state advanced but its outputs cannot be evaluated: report, and let the
            // master roll back with fmi2SetFMUstate.
            self.outputs_dirty = true;
            return Err(format!("outputs at t = {t_end}: {e}"));
        }
        self.time = t_end;
        self.outputs_dirty = false;
        self.record_outputs();
        self.last_h = h;
        Ok(())
    }

    /// Every Real input moved along its derivative over a step of `h` stays finite.
    fn check_inputs_at(&self, h: f64, f: &str) -> CallResult<()> {
        for &r in &self.real_inputs {
            let d = self.input_der[r as usize];
            if d == 0.0 {
                continue;
            }
            if let Some(Value::Real(u)) = self.model.vars().get(r)
                && !(u + h * d).is_finite()
            {
                let name = self.var(r, f)?.name;
                return Err(format!(
                    "{f}: input {name} = {u} with derivative {d} overflows over communicationStepSize = {h}"
                ));
            }
        }
        Ok(())
    }

    /// The reason a communication point is refused (out of line: never built per step).
    #[cold]
    #[inline(never)]
    fn not_at_time(&self, t: f64, f: &str) -> String {
        format!(
            "{f}: currentCommunicationPoint = {t} differs from the FMU time {} (tolerance {TIME_RTOL} relative to the FMU time)",
            self.time
        )
    }

    /// The reason a step leaving the time range is refused.
    #[cold]
    #[inline(never)]
    fn out_of_range(&self, t_end: f64, f: &str) -> String {
        let nominal = M::INFO.default_experiment.2;
        format!(
            "{f}: the step to t = {t_end} leaves the time range of this FMU: beyond |t| = {} a change of time of its nominal step {nominal} s is not representable to {TIME_RESOLUTION} relative",
            time_range(nominal)
        )
    }

    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            state: self.state,
            time: self.time,
            model: self.model.clone(),
            input_der: self.input_der.clone(),
            last_h: self.last_h,
            prev_outputs: self.prev_outputs.clone(),
            cur_outputs: self.cur_outputs.clone(),
            input_der_active: self.input_der_active,
            outputs_dirty: self.outputs_dirty,
        }
    }

    /// Keep `snap` as a new FMU state of this instance; its handle for the master.
    pub(crate) fn add_state(&mut self, snap: Snapshot<M>) -> *mut c_void {
        let handle = NEXT_STATE_HANDLE.fetch_add(1, Ordering::Relaxed);
        self.states.insert(handle, snap);
        handle as *mut c_void
    }

    /// The FMU state behind `handle`, if this instance allocated it and it is not freed.
    pub(crate) fn state_of(&self, handle: *mut c_void, function: &str) -> CallResult<&Snapshot<M>> {
        self.states
            .get(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, function))
    }

    /// As [`Self::state_of`], to overwrite it.
    pub(crate) fn state_mut(
        &mut self,
        handle: *mut c_void,
        function: &str,
    ) -> CallResult<&mut Snapshot<M>> {
        self.states
            .get_mut(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, function))
    }

    /// Free the FMU state behind `handle`.
    pub(crate) fn free_state(&mut self, handle: *mut c_void, f: &str) -> CallResult<()> {
        match self.states.remove(&(handle as usize)) {
            Some(_) => Ok(()),
            None => Err(Self::no_state(handle, f)),
        }
    }

    #[cold]
    fn no_state(handle: *mut c_void, function: &str) -> String {
        format!(
            "{function}: FMUstate {handle:p} is not a state of this instance (freed, or from another instance)"
        )
    }

    /// `fmi2SetFMUstate`, `fmi3SetFMUState`: make the FMU state behind `handle` the current one.
    pub(crate) fn restore(&mut self, handle: *mut c_void, f: &str) -> CallResult<()> {
        let s = self
            .states
            .get(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, f))?;
        if s.input_der.len() != self.input_der.len() {
            return Err(format!("{f}: state belongs to another model"));
        }
        if matches!(s.state, MachineState::Fatal) {
            return Err(format!("{f}: cannot restore a fatal state"));
        }
        self.state = s.state;
        self.time = s.time;
        self.model.clone_from(&s.model);
        self.input_der.copy_from_slice(&s.input_der);
        self.last_h = s.last_h;
        self.prev_outputs.clone_from(&s.prev_outputs);
        self.cur_outputs.clone_from(&s.cur_outputs);
        self.input_der_active = s.input_der_active;
        self.outputs_dirty = s.outputs_dirty;
        // A state saved before initialization is not initialized; any other was (an Error
        // state saved after a failed initialization re-derives its outputs by initializing,
        // which fails again with the reason).
        self.initialized = !matches!(
            s.state,
            MachineState::Instantiated | MachineState::InitializationMode
        );
        Ok(())
    }

    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
}
