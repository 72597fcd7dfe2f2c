//! One FMU instance: the state machine of FMI 2.0 Co-Simulation around a [`Model`], in
//! safe Rust. [`super::api`] converts the C arguments and calls these methods.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use super::ffi::*;
use crate::model::{Causality, Context, Kind, Model, Severity, Value, VarStore, Variability};

/// The states of FMI 2.0 Co-Simulation (section 4.2.4). `fmi2DoStep` is synchronous here,
/// so "step in progress" and "step canceled" never occur.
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

/// Masks of the states in which each function may be called.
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

/// Log categories of this FMU, in the order of modelDescription.xml.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Events and informational messages of the model",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    ("logAll", "All messages"),
];

/// What an FMU state (`fmi2FMUstate`) holds: everything that determines the future.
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

/// Relative tolerance of time comparisons (`currentCommunicationPoint` against the FMU's
/// time, the end of a step against `stopTime`): relative to the time, since the master's and
/// the FMU's sums of the same steps differ by the rounding of the time, not of the step.
const TIME_RTOL: f64 = 1e-9;

/// The time of an FMU must resolve this fraction of its nominal communication step (the
/// step of the default experiment): beyond `|t| = TIME_RESOLUTION * h_nominal / f64::EPSILON`
/// (4.5e6 s for a 1 ms step) a step of nominal size is no longer representable as a change
/// of time to one part in a million, and a little further `t + h == t`: time stops.
const TIME_RESOLUTION: f64 = 1e-6;

/// Handles of FMU states: a process-wide counter, so a handle is never reused (the handle
/// of a state freed with its instance cannot later name a state of another instance).
static NEXT_STATE_HANDLE: AtomicUsize = AtomicUsize::new(1);

/// An instance created by `fmi2Instantiate`.
pub struct Instance<M: Model> {
    pub(crate) name: CString,
    pub(crate) resource_dir: Option<PathBuf>,
    logger: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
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
    /// Value references of the Real inputs (checked for overflow before a step that moves
    /// them along their derivatives).
    real_inputs: Vec<u32>,
    /// `startTime` of `fmi2SetupExperiment`: with the time, the scale of time comparisons.
    start_time: f64,
    /// The FMU states this instance allocated (`fmi2GetFMUstate`, `fmi2DeSerializeFMUstate`)
    /// and not yet freed, by handle. The `fmi2FMUstate` given to the master is the handle, not
    /// an address: every state function looks it up here, so a stale, foreign or freed handle
    /// is an error with a reason instead of a dangling pointer, and `fmi2FreeInstance` frees
    /// the states still open with the instance (FMI 2.0: it frees everything the FMU allocated).
    states: BTreeMap<usize, Snapshot<M>>,
}

/// Why a call failed; logged by the caller with the right status.
pub(crate) type CallResult<T> = Result<T, String>;

impl<M: Model> Instance<M> {
    pub(crate) fn new(
        name: CString,
        resource_dir: Option<PathBuf>,
        logger: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        logging_on: bool,
    ) -> Self {
        Instance {
            name,
            resource_dir,
            logger,
            env,
            logging_on,
            categories: [true; LOG_CATEGORIES.len()],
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
            real_inputs: Self::real_vrs(Causality::Input),
            start_time: 0.0,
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

    /// Send `msg` to the environment's logger. Errors are always logged; other messages
    /// only when logging is on and their category is enabled.
    pub(crate) fn log(&self, status: fmi2Status, msg: &str) {
        let (cat_index, cat) = match status {
            FMI2_OK => (0, "logEvents"),
            FMI2_WARNING => (1, "logStatusWarning"),
            FMI2_DISCARD => (2, "logStatusDiscard"),
            FMI2_ERROR => (3, "logStatusError"),
            _ => (4, "logStatusFatal"),
        };
        let enabled = status >= FMI2_ERROR
            || (self.logging_on && (self.categories[cat_index] || self.categories[5]));
        if !enabled {
            return;
        }
        let Some(logger) = self.logger else { return };
        let category = CString::new(cat).unwrap_or_default();
        let text = CString::new(compact_numbers(msg).replace('\0', " ")).unwrap_or_default();
        // SAFETY: the logger is the environment's callback; "%s" consumes exactly one
        // C string argument, which outlives the call.
        unsafe {
            logger(
                self.env,
                self.name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        };
    }

    pub(crate) fn check_state(&self, mask: u8, function: &str) -> CallResult<()> {
        if self.state.bit() & mask != 0 {
            Ok(())
        } else {
            Err(format!(
                "{function} must not be called in state {:?}",
                self.state
            ))
        }
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> CallResult<()> {
        if categories.is_empty() {
            self.logging_on = on;
            self.categories = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        for c in categories {
            let Some(i) = LOG_CATEGORIES.iter().position(|(n, _)| n == c) else {
                return Err(format!("fmi2SetDebugLogging: unknown log category \"{c}\""));
            };
            self.categories[i] = on;
        }
        self.logging_on = self.categories.iter().any(|&c| c);
        Ok(())
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult<()> {
        if !start.is_finite() {
            return Err(format!(
                "fmi2SetupExperiment: startTime = {start} is not finite"
            ));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return Err(format!(
                "fmi2SetupExperiment: tolerance = {tol} must be positive"
            ));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(format!(
                "fmi2SetupExperiment: stopTime = {stop} must be finite and >= startTime = {start}"
            ));
        }
        self.tolerance = tolerance;
        self.time = start;
        self.start_time = start;
        self.stop_time = stop;
        Ok(())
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
                Severity::Info => FMI2_OK,
                Severity::Warning => FMI2_WARNING,
                Severity::Error => FMI2_ERROR,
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
        self.record_outputs();
        self.prev_outputs.clone_from(&self.cur_outputs);
        Ok(())
    }

    /// Shift the outputs of the last communication point into `prev_outputs` and read
    /// the current Real outputs into `cur_outputs` (for backward differences).
    fn record_outputs(&mut self) {
        if M::EXACT_OUTPUT_DERIVATIVES {
            return; // never differenced
        }
        std::mem::swap(&mut self.prev_outputs, &mut self.cur_outputs);
        if self.model.vars().write_real_outputs(&mut self.cur_outputs) {
            return;
        }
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
        self.start_time = 0.0;
        self.tolerance = None;
        self.stop_time = None;
        self.model = M::new();
        self.prev_outputs.clear();
        self.cur_outputs.clear();
        self.last_h = 0.0;
        self.input_der_active = false;
        self.input_der.iter_mut().for_each(|d| *d = 0.0);
        self.outputs_dirty = true;
    }

    /// Bring outputs up to date with the inputs (lazy: only after an input changed).
    pub(crate) fn ensure_outputs(&mut self) -> CallResult<()> {
        if !self.outputs_dirty {
            return Ok(());
        }
        if self.state == MachineState::InitializationMode {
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
            (Kind::Real, Value::Real(x)) => x.is_finite(),
            (Kind::Enumeration(e), Value::Integer(i)) => i >= 1 && i as usize <= e.items.len(),
            (Kind::Boolean, Value::Boolean(_)) | (Kind::Integer, Value::Integer(_)) => true,
            _ => false,
        };
        if settable && valid {
            Ok(var)
        } else {
            Err(self.set_error(var, value, settable, function))
        }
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
                "{function}: variable {} (causality {:?}, variability {:?}) cannot be set in state {:?}",
                var.name, var.causality, var.variability, self.state
            );
        }
        match (var.kind, value) {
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

    /// Store a derivative [`Self::check_input_derivative`] accepted.
    pub(crate) fn store_input_derivative(&mut self, vr: u32, value: f64) {
        self.input_der[vr as usize] = value;
        self.input_der_active |= value != 0.0;
    }

    pub(crate) fn output_derivative(&mut self, vr: u32, order: i32) -> CallResult<f64> {
        let f = "fmi2GetRealOutputDerivatives";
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
            return if d.is_finite() {
                Ok(d)
            } else {
                Err(format!("{f}: derivative of {} is not finite", var.name))
            };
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

    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> CallResult<()> {
        let f = "fmi2DoStep";
        let scale = self.time.abs().max(self.start_time.abs());
        if !t.is_finite() || (t - self.time).abs() > TIME_RTOL * scale {
            return Err(format!(
                "{f}: currentCommunicationPoint = {t} differs from the FMU time {} (tolerance {TIME_RTOL} relative to the time)",
                self.time
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("{f}: communicationStepSize = {h} must be positive"));
        }
        let t_end = t + h;
        if !t_end.is_finite() || ((t_end - t) - h).abs() > TIME_RTOL * h {
            return Err(format!(
                "{f}: communicationStepSize = {h} is not representable as a change of time at t = {t} (t + h - t = {})",
                t_end - t
            ));
        }
        let nominal = M::INFO.default_experiment.2;
        if t_end.abs() * f64::EPSILON > TIME_RESOLUTION * nominal {
            return Err(format!(
                "{f}: the step to t = {t_end} leaves the time range of this FMU: beyond |t| = {} a change of time of its nominal step {nominal} s is not representable to {TIME_RESOLUTION} relative",
                TIME_RESOLUTION * nominal / f64::EPSILON
            ));
        }
        if let Some(stop) = self.stop_time
            && t_end > stop + TIME_RTOL * scale.max(stop.abs())
        {
            return Err(format!("{f}: step to {t_end} passes stopTime = {stop}"));
        }
        if self.input_der_active && !self.model.vars().inputs_finite_after(&self.input_der, h) {
            self.check_inputs_at(h)?;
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
    fn check_inputs_at(&self, h: f64) -> CallResult<()> {
        for &r in &self.real_inputs {
            let d = self.input_der[r as usize];
            if d == 0.0 {
                continue;
            }
            if let Some(Value::Real(u)) = self.model.vars().get(r)
                && !(u + h * d).is_finite()
            {
                let name = self.var(r, "fmi2DoStep")?.name;
                return Err(format!(
                    "fmi2DoStep: input {name} = {u} with derivative {d} overflows over communicationStepSize = {h}"
                ));
            }
        }
        Ok(())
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
    pub(crate) fn add_state(&mut self, snap: Snapshot<M>) -> fmi2FMUstate {
        let handle = NEXT_STATE_HANDLE.fetch_add(1, Ordering::Relaxed);
        self.states.insert(handle, snap);
        handle as fmi2FMUstate
    }

    /// The FMU state behind `handle`, if this instance allocated it and it is not freed.
    pub(crate) fn state_of(
        &self,
        handle: fmi2FMUstate,
        function: &str,
    ) -> CallResult<&Snapshot<M>> {
        self.states
            .get(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, function))
    }

    /// As [`Self::state_of`], to overwrite it.
    pub(crate) fn state_mut(
        &mut self,
        handle: fmi2FMUstate,
        function: &str,
    ) -> CallResult<&mut Snapshot<M>> {
        self.states
            .get_mut(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, function))
    }

    /// Free the FMU state behind `handle`.
    pub(crate) fn free_state(&mut self, handle: fmi2FMUstate) -> CallResult<()> {
        match self.states.remove(&(handle as usize)) {
            Some(_) => Ok(()),
            None => Err(Self::no_state(handle, "fmi2FreeFMUstate")),
        }
    }

    #[cold]
    fn no_state(handle: fmi2FMUstate, function: &str) -> String {
        format!(
            "{function}: FMUstate {handle:p} is not a state of this instance (freed, or from another instance)"
        )
    }

    /// `fmi2SetFMUstate`: make the FMU state behind `handle` the current one.
    pub(crate) fn restore(&mut self, handle: fmi2FMUstate) -> CallResult<()> {
        let f = "fmi2SetFMUstate";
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
        Ok(())
    }

    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
}

/// Header of serialized FMU states: magic, format version, GUID length and GUID, then a
/// 64-bit FNV-1a checksum of the body, then the postcard body. The checksum makes a
/// corrupted buffer (a flipped bit in a float, which postcard would decode silently) an
/// error instead of a wrong state.
pub(crate) const STATE_MAGIC: &[u8; 8] = b"SUSPFMU\0";
/// Version 3: the body components serialize their exact stepper (matrices and the cached
/// discretization of the last step size) and output cache, which version 2 skipped.
pub(crate) const STATE_FORMAT_VERSION: u32 = 3;

fn checksum(body: &[u8]) -> u64 {
    crate::model::fnv1a64(body, crate::model::FNV1A64_OFFSET_BASIS)
}

pub(crate) fn serialize_snapshot<M: Model>(s: &Snapshot<M>) -> CallResult<Vec<u8>> {
    let guid = crate::model::guid::<M>();
    let mut out = Vec::with_capacity(128);
    out.extend_from_slice(STATE_MAGIC);
    out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    let body = postcard::to_stdvec(s).map_err(|e| format!("fmi2SerializeFMUstate: {e}"))?;
    out.extend_from_slice(&checksum(&body).to_le_bytes());
    out.extend_from_slice(&body);
    Ok(out)
}

pub(crate) fn deserialize_snapshot<M: Model>(bytes: &[u8]) -> CallResult<Snapshot<M>> {
    let f = "fmi2DeSerializeFMUstate";
    let guid = crate::model::guid::<M>();
    let header = STATE_MAGIC.len() + 8;
    if bytes.len() < header || &bytes[..STATE_MAGIC.len()] != STATE_MAGIC {
        return Err(format!(
            "{f}: {} bytes are not a serialized state of this FMU",
            bytes.len()
        ));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap_or_default());
    if version != STATE_FORMAT_VERSION {
        return Err(format!(
            "{f}: state format version {version}, this FMU reads version {STATE_FORMAT_VERSION}"
        ));
    }
    let glen = u32::from_le_bytes(bytes[12..16].try_into().unwrap_or_default()) as usize;
    let Some(g) = bytes.get(16..16usize.saturating_add(glen)) else {
        return Err(format!("{f}: truncated state"));
    };
    if g != guid.as_bytes() {
        return Err(format!(
            "{f}: state was saved by an FMU with GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(g)
        ));
    }
    let rest = &bytes[16 + glen..];
    let Some((sum, body)) = rest.split_first_chunk::<8>() else {
        return Err(format!("{f}: truncated state"));
    };
    if u64::from_le_bytes(*sum) != checksum(body) {
        return Err(format!("{f}: corrupted state (checksum mismatch)"));
    }
    let (snap, rest): (Snapshot<M>, &[u8]) =
        postcard::take_from_bytes(body).map_err(|e| format!("{f}: corrupted state ({e})"))?;
    if !rest.is_empty() {
        return Err(format!(
            "{f}: {} trailing bytes after the state",
            rest.len()
        ));
    }
    if snap.input_der.len() != M::Vars::vars().len() || !snap.time.is_finite() {
        return Err(format!("{f}: corrupted state (inconsistent contents)"));
    }
    Ok(snap)
}

/// `msg` with every number that Rust's `{}` wrote in full positional notation rewritten in
/// scientific notation: `{}` of an `f64` never uses an exponent, so 1e300 is a 301-digit
/// integer and 1e-300 a 302-character fraction. Every log line passes through here, so a
/// message anywhere in the models may format its values with plain `{}`. A maximal run of
/// digits (with at most one decimal point) that is not part of a word (hex of a GUID, a
/// name like `x_1`, `1e-3`) and whose value is at least 1e16 or below 1e-5 is replaced by the
/// shortest round-trip `{:e}` form of the same `f64` (Rust's `{}` is shortest round-trip too,
/// so the value is unchanged). Integers of 17 or more digits would be rewritten as well; the
/// layer and the models log none (value references and seeds have at most 10).
pub(crate) fn compact_numbers(msg: &str) -> Cow<'_, str> {
    let b = msg.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    // Continues the token as a word: a letter, `_`, or a `.` followed by a digit (`1.2.3`).
    let continues = |i: usize| {
        i < b.len()
            && (word(b[i]) || (b[i] == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)))
    };
    let mut out: Option<String> = None;
    let (mut i, mut copied) = (0, 0);
    while i < b.len() {
        if !b[i].is_ascii_digit() || (i > 0 && (word(b[i - 1]) || b[i - 1] == b'.')) {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        if continues(i) {
            // Part of a word or a number in another notation: skip the rest of the word.
            while continues(i) {
                i += 1;
            }
            continue;
        }
        let token = &msg[start..i];
        let Ok(x) = token.parse::<f64>() else {
            continue;
        };
        if x >= 1e16 || (x > 0.0 && x < 1e-5) {
            let o = out.get_or_insert_with(|| String::with_capacity(msg.len()));
            o.push_str(&msg[copied..start]);
            o.push_str(&format!("{x:e}"));
            copied = i;
        }
    }
    match out {
        None => Cow::Borrowed(msg),
        Some(mut o) => {
            o.push_str(&msg[copied..]);
            Cow::Owned(o)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::compact_numbers;

    #[test]
    fn long_numbers_in_log_messages_become_scientific() {
        let huge = format!("h = {} s, t = {}", 1e300, -2.5e16);
        assert_eq!(compact_numbers(&huge), "h = 1e300 s, t = -2.5e16");
        let tiny = format!("x = {} m", 1.25e-300);
        assert_eq!(compact_numbers(&tiny), "x = 1.25e-300 m");
        for kept in [
            "x_1 = 0.001 m at t = 1234.5, vr 4294967295",
            "GUID {8e3a0000-0000-1111-2222-333344445555}",
            "already 1e300, and 12345678901234567890abc",
            "v = 9999999999999998 and 0.00001",
        ] {
            assert_eq!(compact_numbers(kept), kept);
        }
        let value = 1.234_567_890_123_456_7e200;
        let msg = format!("k = {value}.");
        assert_eq!(compact_numbers(&msg), format!("k = {value:e}."));
        assert_eq!(format!("{value:e}").parse::<f64>().unwrap(), value);
    }
}
