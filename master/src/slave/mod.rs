//! One FMI 2.0 or 3.0 Co-Simulation instance, behind one type.
//!
//! [`Fmu::open`] reads the FMI version of the file's `modelDescription.xml` and opens it
//! as 2.0 or 3.0; a [`Slave`] holds the library and the instance of either version and
//! translates each call of the master (set inputs, step, get outputs, save and restore
//! states) into the function of its version. The engine, the studies and the coupled runs
//! see only [`Slave`], so a system may mix versions and nothing is stepped twice.
//!
//! Why not `fmi::fmi2::instance::Instance<CS>`: it keeps its `fmi2Component` private and has
//! no wrapper for `fmi2SetRealInputDerivatives` / `fmi2GetRealOutputDerivatives`, so those
//! calls cannot be added from outside without forking the crate. Nor the 3.0 instance of
//! the crate, for the reasons in [`fmi3`]. [`Slave`] therefore uses the `fmi` crate for what
//! it does well (the platform folders, parsing the 2.0 `modelDescription.xml` with `fmi-schema`,
//! loading the library into the raw [`Fmi2Binding`] / [`Fmi3Binding`], the C-variadic 2.0
//! logger) and owns the instance itself: every FMI function is called through the raw
//! binding, and `Drop` frees the saved states and the instance: a small extension of the
//! `fmi` crate, tested against TireRoad in `tests/tire_road.rs` and for 3.0 in
//! `tests/fmi3.rs`.
//!
//! The differences the master sees between the versions, all here:
//! - `fmi2SetupExperiment` has no 3.0 twin: [`Slave::setup_experiment`] keeps the
//!   tolerance, start and stop for `fmi3EnterInitializationMode`, which takes them.
//! - 3.0 Co-Simulation has no input derivatives: [`Slave::set_real_input_derivatives`] is
//!   an error, and a 3.0 FMU reports `canInterpolateInputs` false ([`ModelInfo`]), so the
//!   engine holds its inputs over each step (extrapolation order 1 gives it the line's mean
//!   over the step, as any FMU that cannot interpolate).
//! - Enumerations are `Integer` in 2.0 and `Int64` in 3.0: [`Slave::get_integer`] and
//!   [`Slave::set_integer`] take `i32` values for both and call `fmi3Get/SetInt32` or
//!   `fmi3Get/SetInt64` by the variable's type.
//! - 3.0 Booleans are C `bool`, 2.0 ones `int`: converted here.
//! - An FMU asks to end the simulation with `fmi2Discard` and `fmi2Terminated` (2.0) or
//!   `terminateSimulation` (3.0): [`Slave::do_step`] reports either as an [`Error`] with
//!   [`Error::end`] set, which the engine turns into the normal end of the run. An
//!   `earlyReturn` (never allowed: the master instantiates without it) is an error.

use std::ffi::c_void;
use std::sync::Arc;

use fmi::fmi2::CallbackFunctions;
use fmi::fmi2::binding::{self as b2, Fmi2Binding};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::binding::{self as b3, Fmi3Binding};

use crate::logger::{self, LogBuffer};
use crate::model::{FmiVersion, ModelInfo};
use crate::{Error, Status};

/// The unpacked archive of either version (one per FMU, behind an `Arc`).
#[allow(clippy::large_enum_variant)]
enum Import {
    V2(Fmi2Import),
    V3(fmi3::Archive),
}

/// The library and the live instance, of either version. Inline in the [`Slave`], not
/// boxed: the function pointers of the hot calls stay one load from the slave.
#[allow(clippy::large_enum_variant)]
enum Api {
    V2 {
        binding: Fmi2Binding,
        c: b2::fmi2Component,
        hot: Hot2,
        _callbacks: Box<CallbackFunctions>,
    },
    V3 {
        binding: Fmi3Binding,
        c: b3::fmi3Instance,
        hot: Hot3,
        _env: Box<logger::Environment>,
        /// Tolerance, start and stop of [`Slave::setup_experiment`], for
        /// `fmi3EnterInitializationMode`.
        experiment: (Option<f64>, f64, Option<f64>),
    },
}

/// The 2.0 functions of every communication step, resolved once when the instance is made
/// as plain function pointers: a call is a load and an indirect call, without the
/// binding's test of the symbol (a `Result` per function) on every call. `fmi2DoStep`,
/// `fmi2SetReal` and `fmi2GetReal` are required at instantiation; the input derivatives are
/// optional (`None`: the FMU does not export them).
#[derive(Clone, Copy)]
struct Hot2 {
    do_step: unsafe extern "C" fn(
        b2::fmi2Component,
        b2::fmi2Real,
        b2::fmi2Real,
        b2::fmi2Boolean,
    ) -> b2::fmi2Status,
    set_real: unsafe extern "C" fn(
        b2::fmi2Component,
        *const b2::fmi2ValueReference,
        usize,
        *const b2::fmi2Real,
    ) -> b2::fmi2Status,
    get_real: unsafe extern "C" fn(
        b2::fmi2Component,
        *const b2::fmi2ValueReference,
        usize,
        *mut b2::fmi2Real,
    ) -> b2::fmi2Status,
    set_real_input_derivatives: Option<
        unsafe extern "C" fn(
            b2::fmi2Component,
            *const b2::fmi2ValueReference,
            usize,
            *const b2::fmi2Integer,
            *const b2::fmi2Real,
        ) -> b2::fmi2Status,
    >,
}

/// The 3.0 functions of every communication step, as [`Hot2`] (all required at
/// instantiation).
#[derive(Clone, Copy)]
struct Hot3 {
    #[allow(clippy::type_complexity)]
    do_step: unsafe extern "C" fn(
        b3::fmi3Instance,
        b3::fmi3Float64,
        b3::fmi3Float64,
        b3::fmi3Boolean,
        *mut b3::fmi3Boolean,
        *mut b3::fmi3Boolean,
        *mut b3::fmi3Boolean,
        *mut b3::fmi3Float64,
    ) -> b3::fmi3Status,
    set_float64: unsafe extern "C" fn(
        b3::fmi3Instance,
        *const b3::fmi3ValueReference,
        usize,
        *const b3::fmi3Float64,
        usize,
    ) -> b3::fmi3Status,
    get_float64: unsafe extern "C" fn(
        b3::fmi3Instance,
        *const b3::fmi3ValueReference,
        usize,
        *mut b3::fmi3Float64,
        usize,
    ) -> b3::fmi3Status,
}

impl Hot2 {
    /// `None` unless the required functions are exported.
    fn of(b: &Fmi2Binding) -> Option<Hot2> {
        Some(Hot2 {
            do_step: *b.fmi2DoStep.as_ref().ok()?,
            set_real: *b.fmi2SetReal.as_ref().ok()?,
            get_real: *b.fmi2GetReal.as_ref().ok()?,
            set_real_input_derivatives: b.fmi2SetRealInputDerivatives.as_ref().ok().copied(),
        })
    }
}

impl Hot3 {
    /// `None` unless the functions are exported.
    fn of(b: &Fmi3Binding) -> Option<Hot3> {
        Some(Hot3 {
            do_step: *b.fmi3DoStep.as_ref().ok()?,
            set_float64: *b.fmi3SetFloat64.as_ref().ok()?,
            get_float64: *b.fmi3GetFloat64.as_ref().ok()?,
        })
    }
}

/// Call a function of [`Hot2`] / [`Hot3`] and check its status as `call!` does.
macro_rules! call_hot {
    ($self:ident, $ok:path, $from:path, $name:literal, $f:expr, $($a:expr),* $(,)?) => {{
        // SAFETY: the instance is live; the callers pass slices valid for the lengths they
        // pass and pointers to live locals; the function is the library's own, resolved
        // at instantiation and kept alive by the binding in the same `Api`.
        let s = unsafe { $f($($a),*) };
        if s == $ok {
            Ok(Status::Ok)
        } else {
            $self.check($name, $from(s))
        }
    }};
}

/// A live FMI 2.0 or 3.0 Co-Simulation instance. Every call returns the FMI status (`OK`
/// or `Warning`) or an [`Error`] naming the instance and the function, with the instance's
/// captured log. Field order matters: the binding (library, in `api`) must outlive the
/// instance, and the import (temporary directory) the library.
pub struct Slave {
    name: String,
    /// The instance name given to the FMU (unique among live instances, see the logger).
    instance: String,
    api: Api,
    /// `fmi2FMUstate` / `fmi3FMUState` pointers.
    states: Vec<*mut c_void>,
    log: LogBuffer,
    /// FMI 3.0 with integers other than Int32 (Enumerations, Int8 ... UInt64): integer
    /// calls look up each variable's type.
    mixed_int: bool,
    /// FMI 3.0 with Float32 variables: Real calls look up each variable's type.
    mixed_real: bool,
    /// The typed runs of the value-reference lists of those calls, planned once per list
    /// ([`Slave::typed_runs`]).
    run_plans: std::cell::RefCell<Vec<RunPlan>>,
    pub info: Arc<ModelInfo>,
    _import: Arc<Import>,
}

// SAFETY: a Slave owns its instance exclusively (`&mut self` for every call that changes
// it, no shared handles), so moving it to another thread cannot create concurrent calls
// into one instance; FMI 2.0 and 3.0 instances keep no thread-affine state (our FMUs are
// plain heap objects, the 2.0 logger callback routes messages by instance name, the 3.0 one
// by the instance's own environment, not by thread). Studies move instances between their
// worker threads through the instance pool.
unsafe impl Send for Slave {}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the instance and states are ours and freed exactly once.
        unsafe {
            match &self.api {
                Api::V2 { binding, c, .. } => {
                    if binding.fmi2FreeFMUstate.is_ok() {
                        for s in &mut self.states {
                            binding.fmi2FreeFMUstate(*c, s);
                        }
                    }
                    binding.fmi2FreeInstance(*c);
                }
                Api::V3 { binding, c, .. } => {
                    if binding.fmi3FreeFMUState.is_ok() {
                        for s in &mut self.states {
                            binding.fmi3FreeFMUState(*c, s);
                        }
                    }
                    binding.fmi3FreeInstance(*c);
                }
            }
        }
        logger::unregister(&self.instance, &self.log);
    }
}

/// Call the 2.0 or the 3.0 function with its arguments, `$c` naming the instance pointer
/// in both, and check the status under the function's name (`OK`, the status of nearly
/// every call, is tested first: one comparison instead of the conversion of the status).
macro_rules! call {
    ($self:ident, $c:ident => $f2:ident($($a2:expr),* $(,)?), $f3:ident($($a3:expr),* $(,)?)) => {
        match &$self.api {
            Api::V2 { binding, c, .. } => {
                let $c = *c;
                // SAFETY: the instance is live; the callers pass slices valid for the
                // lengths they pass and pointers to live locals.
                let s = unsafe { binding.$f2($($a2),*) };
                if s == ::fmi::fmi2::binding::fmi2Status_fmi2OK {
                    Ok(Status::Ok)
                } else {
                    $self.check(stringify!($f2), Status::from_fmi2(s))
                }
            }
            Api::V3 { binding, c, .. } => {
                let $c = *c;
                // SAFETY: as above.
                let s = unsafe { binding.$f3($($a3),*) };
                if s == ::fmi::fmi3::binding::fmi3Status_fmi3OK {
                    Ok(Status::Ok)
                } else {
                    $self.check(stringify!($f3), Status::from_fmi3(s))
                }
            }
        }
    };
}

/// A function of one version only; an error for an instance of the other.
macro_rules! call_v2 {
    ($self:ident, $c:ident => $f:ident($($a:expr),* $(,)?)) => {
        match &$self.api {
            Api::V2 { binding, c, .. } => {
                let $c = *c;
                // SAFETY: as in `call!`.
                let s = unsafe { binding.$f($($a),*) };
                if s == ::fmi::fmi2::binding::fmi2Status_fmi2OK {
                    Ok(Status::Ok)
                } else {
                    $self.check(stringify!($f), Status::from_fmi2(s))
                }
            }
            Api::V3 { .. } => Err($self.other_version(stringify!($f))),
        }
    };
}

macro_rules! call_v3 {
    ($self:ident, $c:ident => $f:ident($($a:expr),* $(,)?)) => {
        match &$self.api {
            Api::V3 { binding, c, .. } => {
                let $c = *c;
                // SAFETY: as in `call!`.
                let s = unsafe { binding.$f($($a),*) };
                if s == ::fmi::fmi3::binding::fmi3Status_fmi3OK {
                    Ok(Status::Ok)
                } else {
                    $self.check(stringify!($f), Status::from_fmi3(s))
                }
            }
            Api::V2 { .. } => Err($self.other_version(stringify!($f))),
        }
    };
}

/// Return an error unless the library exports the function of the instance's version
/// (the bindings panic when a missing function is called).
macro_rules! require {
    ($self:ident, $f2:ident) => {
        if let Api::V2 { binding, .. } = &$self.api
            && binding.$f2.is_err()
        {
            return Err(Error::new(
                &$self.name,
                stringify!($f2),
                "the FMU does not export this function",
            ));
        }
    };
    ($self:ident, $f2:ident, $f3:ident) => {
        let (ok, f) = match &$self.api {
            Api::V2 { binding, .. } => (binding.$f2.is_ok(), stringify!($f2)),
            Api::V3 { binding, .. } => (binding.$f3.is_ok(), stringify!($f3)),
        };
        if !ok {
            return Err(Error::new(
                &$self.name,
                f,
                "the FMU does not export this function",
            ));
        }
    };
}

/// The split of one value-reference list of an FMI 3.0 slave into runs of one type
/// (`(type, start, end)`), for [`Slave::typed_runs`].
struct RunPlan {
    vrs: Vec<u32>,
    default: crate::model::Type,
    runs: Vec<(crate::model::Type, usize, usize)>,
}

/// Lists whose runs a slave keeps (more than the engine and the recorder ask for; a list
/// beyond them is split at each call, allocating nothing).
const RUN_PLANS: usize = 16;

/// Values converted per call through a stack buffer of this many (3.0 Int64 and Boolean).
const CHUNK: usize = 32;

/// `x` (an integer value read as f64) as an `i32`, if it is one.
pub(crate) fn int32(x: f64) -> Option<i32> {
    (x.fract() == 0.0 && x >= i32::MIN as f64 && x <= i32::MAX as f64).then_some(x as i32)
}

/// The worse of two successful statuses.
fn worse(a: Status, b: Status) -> Status {
    if a == Status::Warning { a } else { b }
}

impl Slave {
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMI version of the instance.
    pub fn version(&self) -> FmiVersion {
        self.info.fmi_version
    }

    /// Forget the captured messages (a reused instance starts its next run with an empty log).
    pub fn clear_log(&self) {
        if let Ok(mut l) = self.log.lock() {
            l.clear();
        }
    }

    /// The FMU messages captured for this instance so far (at most [`logger::MAX_LINES`]).
    pub fn log(&self) -> Vec<String> {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The name of the 2.0 or the 3.0 function, for messages.
    fn pick(&self, f2: &'static str, f3: &'static str) -> &'static str {
        match self.api {
            Api::V2 { .. } => f2,
            Api::V3 { .. } => f3,
        }
    }

    /// Map an FMI status to `Ok(status)` (OK, Warning) or an error with the captured log.
    #[inline]
    fn check(&self, function: &'static str, status: Status) -> Result<Status, Error> {
        match status {
            Status::Ok | Status::Warning => Ok(status),
            other => Err(self.fail(function, other)),
        }
    }

    #[cold]
    fn other_version(&self, function: &'static str) -> Error {
        Error::new(
            &self.name,
            function,
            format!(
                "not a function of FMI {} (the instance's version)",
                self.version()
            ),
        )
    }

    #[cold]
    fn fail(&self, function: &'static str, status: Status) -> Error {
        let mut e = Error::new(&self.name, function, "");
        e.status = Some(status);
        e.log = self.log();
        e
    }

    #[cold]
    fn lengths(&self, function: &'static str, n: usize, m: usize) -> Error {
        Error::new(
            &self.name,
            function,
            format!("{n} value references but {m} values"),
        )
    }
}

pub mod fmi3;
mod open;
mod states;
// After the macros above: `calls` and `values` use them.
mod calls;
mod values;

pub use open::{Fmu, fmi_version};
pub use states::FmuState;
