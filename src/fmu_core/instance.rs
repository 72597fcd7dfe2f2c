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
            categories: [true; LOG_CATEGORY_NAMES.len()],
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
    pub(crate) fn log(&self, status: i32, msg: &str) {
        let cat_index = super::log::category_of(status);
        let enabled = status >= ERROR
            || (self.logging_on && (self.categories[cat_index] || self.categories[5]));
        if enabled {
            self.logger.send(self.env, &self.name, status, msg);
        }
    }

    /// How the standard of this instance names `state`.
    pub(crate) fn state_name(&self, state: MachineState) -> &'static str {
        self.flavor.state_names[state as usize]
    }

    /// Table index of the independent variable `time` (FMI 3.0 only; the skin maps value
    /// references to indices).
    pub(crate) fn time_vr(&self) -> Option<u32> {
        (self.flavor.time_variable).then(|| crate::fmi3::time_index(self.vars))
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
        for c in categories {
            let Some(i) = LOG_CATEGORY_NAMES.iter().position(|n| n == c) else {
                return Err(format!("{f}: unknown log category \"{c}\""));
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
        f: &str,
    ) -> CallResult<()> {
        if !start.is_finite() {
            return Err(format!("{f}: startTime = {start} is not finite"));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return Err(format!("{f}: tolerance = {tol} must be positive"));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(format!(
                "{f}: stopTime = {stop} must be finite and >= startTime = {start}"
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
                "{function}: variable {} (causality {:?}, variability {:?}) cannot be set in state {}",
                var.name,
                var.causality,
                var.variability,
                self.state_name(self.state)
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

    pub(crate) fn output_derivative(&mut self, vr: u32, order: i32, f: &str) -> CallResult<f64> {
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

    /// Inlined into each skin's `doStep` (both skins call it; out of line, the call and
    /// its arguments cost about 25 instructions per step).
    #[inline(always)]
    pub(crate) fn do_step(&mut self, t: f64, h: f64, f: &str) -> CallResult<()> {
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
        Ok(())
    }

    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
}
