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

mod snapshots;
mod values;

pub use snapshots::Snapshot;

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

/// Where an instance's messages go and which of them pass: one field of [`Instance`], so
/// that the model's log sink borrows it beside the model as one reference
/// ([`Instance::with_context`]).
struct Logging {
    name: CString,
    logger: Logger,
    env: *mut c_void,
    logging_on: bool,
    categories: [bool; LOG_CATEGORY_NAMES.len()],
    /// What differs between the FMI versions (state names, the `time` variable).
    flavor: &'static Flavor,
}

impl Logging {
    /// Send `msg` to the environment's logger, if the version's rule lets it through
    /// ([`Flavor::always_logged`]): otherwise only when logging is on and the message's
    /// category is enabled (`logAll` switches every category).
    fn log(&self, status: i32, msg: &str) {
        if self.enabled(status) {
            self.logger.send(self.env, &self.name, status, msg);
        }
    }

    fn enabled(&self, status: i32) -> bool {
        (self.flavor.always_logged)(status)
            || (self.logging_on && self.categories[super::log::category_of(status)])
    }
}

/// An instance created by `fmi2Instantiate` or `fmi3InstantiateCoSimulation`.
pub struct Instance<M: Model> {
    pub(crate) resource_dir: Option<PathBuf>,
    logging: Logging,
    pub(crate) state: MachineState,
    pub(crate) time: f64,
    tolerance: Option<f64>,
    stop_time: Option<f64>,
    /// `stop + TIME_RTOL * |stop|` (infinite without a stop time): a step that ends at or
    /// before it passes the stop-time check whatever the FMU's time (the per-step test).
    stop_limit: f64,
    pub(crate) model: M,
    /// `M::Vars::vars()`, looked up once (the per-value set and get paths index it).
    vars: &'static [crate::model::Var],
    /// The Real outputs at the ends of the last two steps, for backward differences (the
    /// output derivatives), by position in `real_outputs`: a ring of two slots of
    /// [`Self::recorded_len`] values each, the last step's at `cur_slot`, the one before in
    /// the other slot. Recording a step writes the other slot and flips `cur_slot` (no
    /// vectors swapped).
    recorded: Vec<f64>,
    /// The start of the last step's slot in `recorded`: 0 or `recorded_len()`.
    cur_slot: usize,
    /// Whether `recorded` holds outputs (since initialization; a snapshot taken before holds
    /// none).
    outputs_recorded: bool,
    /// Value references of the Real outputs.
    real_outputs: Vec<u32>,
    last_h: f64,
    /// Whether some input derivative may be non-zero (skips the input update otherwise).
    input_der_active: bool,
    /// Whether some input derivative may have bits set (`-0.0` included, which
    /// [`Self::input_der_active`] does not count): otherwise every one is `+0.0` and the
    /// per-step setter has none to clear for the inputs it sets.
    input_der_bits: bool,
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
            resource_dir,
            logging: Logging {
                name,
                logger,
                env,
                logging_on,
                categories: [logging_on; LOG_CATEGORY_NAMES.len()],
                flavor,
            },
            state: MachineState::Instantiated,
            time: 0.0,
            tolerance: None,
            stop_time: None,
            stop_limit: f64::INFINITY,
            model: M::new(),
            vars: M::Vars::vars(),
            recorded: vec![0.0; 2 * Self::recorded_len()],
            cur_slot: 0,
            outputs_recorded: false,
            real_outputs: Self::real_vrs(Causality::Output),
            last_h: 0.0,
            input_der_active: false,
            input_der_bits: false,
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
        self.logging.log(status, msg);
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
        self.logging.flavor.state_names[state as usize]
    }

    /// Table index of the independent variable `time` (FMI 3.0 only; the skin maps value
    /// references to indices).
    pub(crate) fn time_vr(&self) -> Option<u32> {
        (self.logging.flavor.time_variable).then(|| super::time_index(self.vars))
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
            self.logging.logging_on = on;
            self.logging.categories = [on; LOG_CATEGORY_NAMES.len()];
            return Ok(());
        }
        let mut categories_now = self.logging.categories;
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
        self.logging.categories = categories_now;
        self.logging.logging_on = categories_now.iter().any(|&c| c);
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
        self.stop_limit = stop.map_or(f64::INFINITY, |s| s + TIME_RTOL * s.abs());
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

    /// Run `f` with a [`Context`] whose log goes to this instance's logger, each message
    /// as the model writes it (the sink borrows the logging beside the model: no vector of
    /// messages is built and handed back, which cost every step its stores and tests,
    /// messages or not).
    fn with_context<T>(&mut self, h: f64, f: impl FnOnce(&mut M, &mut Context) -> T) -> T {
        let tolerance = self.tolerance();
        let logging = &self.logging;
        let mut sink = |s: Severity, m: &str| {
            let status = match s {
                Severity::Info => OK,
                Severity::Warning => WARNING,
                Severity::Error => ERROR,
            };
            logging.log(status, m);
        };
        let mut ctx = Context::new(self.time, h, tolerance, &self.input_der, &mut sink);
        f(&mut self.model, &mut ctx)
    }

    pub(crate) fn initialize(&mut self) -> CallResult<()> {
        let t = self.time;
        let result = self.with_context(0.0, |m, ctx| m.initialize(ctx));
        result.map_err(|e| format!("initialization failed at t = {t}: {e}"))?;
        self.model
            .update_outputs(t)
            .map_err(|e| format!("initialization failed at t = {t}: {e}"))?;
        self.outputs_dirty = false;
        self.initialized = true;
        // Both slots: the outputs at the start, as if recorded twice.
        self.record_outputs();
        self.record_outputs();
        self.outputs_recorded = true;
        Ok(())
    }

    /// The number of values a slot of the recorded outputs holds: every Real output, none
    /// for a model that knows its output derivatives exactly (never differenced).
    pub(crate) const fn recorded_len() -> usize {
        if M::EXACT_OUTPUT_DERIVATIVES {
            0
        } else {
            <M::Vars as VarStore>::REAL_OUTPUTS
        }
    }

    /// Record the current Real outputs as the last step's (for backward differences): into
    /// the slot of the step before, which becomes the current one. Inlined: out of line,
    /// the call cost about 10 instructions per step.
    #[inline(always)]
    fn record_outputs(&mut self) {
        let n = Self::recorded_len();
        if n == 0 {
            return; // never differenced
        }
        let slot = n - self.cur_slot;
        if let Some(out) = self.recorded.get_mut(slot..slot + n) {
            // In the order of `real_outputs` (both follow `vars()`); the length is the
            // model's count of Real outputs, so this always writes.
            self.model.vars().write_real_outputs(out);
            self.cur_slot = slot;
        }
    }

    /// The recorded outputs of the last step and of the step before (empty before the
    /// first recording).
    pub(crate) fn recorded_outputs(&self) -> (&[f64], &[f64]) {
        let n = Self::recorded_len();
        if !self.outputs_recorded || self.recorded.len() != 2 * n {
            return (&[], &[]);
        }
        let (cur, prev) = (self.cur_slot, n - self.cur_slot);
        (&self.recorded[cur..cur + n], &self.recorded[prev..prev + n])
    }

    /// Restore the recorded outputs (`cur`, `prev`: as [`Self::recorded_outputs`] answers);
    /// anything but two slots of the outputs' length (empty: before the first recording)
    /// leaves none recorded.
    pub(crate) fn restore_recorded(&mut self, cur: &[f64], prev: &[f64]) {
        let n = Self::recorded_len();
        self.cur_slot = 0;
        self.outputs_recorded = cur.len() == n && prev.len() == n && n > 0;
        if self.outputs_recorded {
            self.recorded[..n].copy_from_slice(cur);
            self.recorded[n..].copy_from_slice(prev);
        }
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
        self.stop_limit = f64::INFINITY;
        self.model = M::new();
        self.outputs_recorded = false;
        self.last_h = 0.0;
        self.input_der_active = false;
        self.input_der_bits = false;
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

    /// Inlined into each skin's `doStep` (both skins call it; out of line, the call and
    /// its arguments cost about 25 instructions per step).
    #[inline(always)]
    pub(crate) fn do_step(&mut self, t: f64, h: f64, f: &str) -> CallResult<()> {
        let t_end = t + h;
        // The repeated step, in one branch: at the FMU's time exactly (finite: the FMU's
        // time always is), advancing it, inside the time range (which an infinite step
        // leaves) and not past the stop time whatever the FMU's time (`stop_limit`). Every
        // other step goes through the checks in order, which accept it or name the reason.
        let repeated = (t == self.time)
            & (t_end > t)
            & (t_end.abs() <= time_range(M::INFO.default_experiment.2))
            & (t_end <= self.stop_limit);
        if !repeated {
            self.check_step(t, h, f)?;
        }
        if self.input_der_active && !self.model.vars().inputs_finite_after(&self.input_der, h) {
            self.check_inputs_at(h, f)?;
        }
        // Models are transactional (see `Model::do_step`): on error they are unchanged,
        // so no copy is taken here; that keeps a step of a small model near 50 ns.
        let result = self.with_context(h, |m, ctx| m.do_step(ctx));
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

    /// The checks of a communication point and step size in order, each with its reason:
    /// what [`Self::do_step`] runs for any step but the repeated one.
    #[cold]
    #[inline(never)]
    fn check_step(&self, t: f64, h: f64, f: &str) -> CallResult<()> {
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

    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
}
