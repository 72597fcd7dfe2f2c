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
//! it does well (unzipping, parsing the 2.0 `modelDescription.xml` with `fmi-schema`,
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
//! - `fmi3DoStep` returning `terminateSimulation` or `earlyReturn` (never allowed: the
//!   master instantiates without early return) is an error naming the component.

use std::ffi::{CString, c_void};
use std::path::Path;
use std::sync::Arc;

use fmi::fmi2::CallbackFunctions;
use fmi::fmi2::binding::{self as b2, Fmi2Binding};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::binding::{self as b3, Fmi3Binding};
use fmi::schema::MajorVersion;
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;

use crate::logger::{self, LogBuffer};
use crate::model::{FmiVersion, Kind, ModelInfo, Variable};
use crate::{Error, Status};

pub mod fmi3;

/// The unzipped archive of either version (one per FMU, behind an `Arc`).
#[allow(clippy::large_enum_variant)]
enum Import {
    V2(Fmi2Import),
    V3(fmi3::Archive),
}

/// An unzipped FMU: its model description, ready to instantiate (any number of times).
pub struct Fmu {
    pub info: Arc<ModelInfo>,
    import: Arc<Import>,
}

/// The FMI version of the FMU at `path`, from its `modelDescription.xml` alone (nothing
/// else is unzipped).
pub fn fmi_version(path: impl AsRef<Path>) -> Result<FmiVersion, Error> {
    let path = path.as_ref();
    let ctx = |m: String| Error::new(path.display().to_string(), "open", m);
    let md = fmi::import::peek_descr_path(path).map_err(|e| ctx(format!("cannot read: {e}")))?;
    match md.major_version() {
        Ok(MajorVersion::FMI2) => Ok(FmiVersion::V2),
        Ok(MajorVersion::FMI3) => Ok(FmiVersion::V3),
        _ => Err(ctx(format!(
            "fmiVersion \"{}\": cosim imports FMI 2.0 and 3.0",
            md.fmi_version
        ))),
    }
}

/// Names of the functions of `list` that the library does not export.
/// `[(name, exported), ...]` of the bindings' functions `f, ...`, for [`missing`]: each name
/// written once.
macro_rules! exported {
    ($binding:ident; $($f:ident),+ $(,)?) => {
        [$((stringify!($f), $binding.$f.is_ok())),+]
    };
}

fn missing(list: &[(&'static str, bool)]) -> Result<(), String> {
    let m: Vec<&str> = list
        .iter()
        .filter_map(|&(f, ok)| (!ok).then_some(f))
        .collect();
    if m.is_empty() {
        Ok(())
    } else {
        Err(format!("the library does not export {}", m.join(", ")))
    }
}

impl Fmu {
    /// Unzip `path` to a temporary directory (removed when the last user is dropped) and
    /// read its model description, as FMI 2.0 or 3.0 (whichever the file is).
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let ctx = |m: String| Error::new(path.display().to_string(), "open", m);
        let (info, import) = match fmi_version(path)? {
            FmiVersion::V2 => {
                let import: Fmi2Import =
                    fmi::import::from_path(path).map_err(|e| ctx(format!("cannot import: {e}")))?;
                let xml =
                    std::fs::read_to_string(import.archive_path().join("modelDescription.xml"))
                        .map_err(|e| ctx(format!("modelDescription.xml: {e}")))?;
                let info = ModelInfo::new(import.model_description(), &xml).map_err(ctx)?;
                (info, Import::V2(import))
            }
            FmiVersion::V3 => {
                let import: fmi3::Archive =
                    fmi::import::from_path(path).map_err(|e| ctx(format!("cannot import: {e}")))?;
                let info = import.model_description().0.clone();
                (info, Import::V3(import))
            }
        };
        Ok(Fmu {
            info: Arc::new(info),
            import: Arc::new(import),
        })
    }

    /// The FMI version of this FMU.
    pub fn version(&self) -> FmiVersion {
        self.info.fmi_version
    }

    /// Instantiate a Co-Simulation slave named `name` (`fmi2Instantiate` /
    /// `fmi3InstantiateCoSimulation`). With `logging_on` the FMU logs all categories.
    /// FMI 2.0 FMUs log warnings and errors in any case (the master filters); an FMI 3.0
    /// FMU sends nothing at all with `loggingOn = false` (section 2.3.1), errors included,
    /// so 3.0 slaves are always instantiated with logging on: their messages are captured
    /// (the last [`logger::MAX_LINES`]) for the error reports and echoed only when verbose.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Slave, Error> {
        let api = match &*self.import {
            Import::V2(i) => self.instantiate2(i, name, logging_on)?,
            Import::V3(a) => self.instantiate3(a, name)?,
        };
        let (api, instance, log) = api;
        Ok(Slave {
            name: name.to_owned(),
            instance,
            api,
            states: Vec::new(),
            log,
            int64: self.info.fmi_version == FmiVersion::V3 && self.info.has_enumerations(),
            info: self.info.clone(),
            _import: self.import.clone(),
        })
    }

    /// The instance name (unique among live instances, for the log) as a C string, and
    /// its log; unregistered again on failure by [`Registered::fail`].
    fn register(&self, name: &str, fail: &dyn Fn(String) -> Error) -> Result<Registered, Error> {
        let (instance, log) = logger::register(name);
        match CString::new(instance.as_str()) {
            Ok(c_name) => Ok(Registered {
                instance,
                log,
                c_name,
            }),
            Err(_) => {
                logger::unregister(&instance, &log);
                Err(fail("instance name contains NUL".into()))
            }
        }
    }

    fn instantiate2(
        &self,
        import: &Fmi2Import,
        name: &str,
        logging_on: bool,
    ) -> Result<(Api, String, LogBuffer), Error> {
        let fail = |m: String| Error::new(name, "fmi2Instantiate", m);
        let id = &self.info.model_identifier;
        let binding = import
            .binding(id)
            .map_err(|e| fail(format!("cannot load the library of {id}: {e}")))?;
        missing(&exported!(binding;
            fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate, fmi2FreeInstance,
            fmi2SetupExperiment, fmi2EnterInitializationMode, fmi2ExitInitializationMode,
            fmi2Terminate, fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2SetReal,
            fmi2SetInteger, fmi2SetBoolean, fmi2DoStep,
        ))
        .map_err(fail)?;
        // SAFETY: both functions exist (checked above) and return static C strings.
        let (platform, version) = unsafe {
            (
                std::ffi::CStr::from_ptr(binding.fmi2GetTypesPlatform())
                    .to_string_lossy()
                    .into_owned(),
                std::ffi::CStr::from_ptr(binding.fmi2GetVersion())
                    .to_string_lossy()
                    .into_owned(),
            )
        };
        if platform != "default" || version != "2.0" {
            return Err(fail(format!(
                "types platform {platform:?}, version {version:?}: expected \"default\", \"2.0\""
            )));
        }
        let guid =
            CString::new(self.info.guid.as_str()).map_err(|_| fail("GUID contains NUL".into()))?;
        let resources = CString::new(import.canonical_resource_path_string())
            .map_err(|_| fail("resource path contains NUL".into()))?;
        let r = self.register(name, &fail)?;
        // The logger is `fmi`'s C-variadic `callback_logger_handler` (see [`crate::logger`]).
        let callbacks = Box::<CallbackFunctions>::default();
        // SAFETY: all pointers are valid C strings / a live callback struct that outlives the
        // component (it is stored in the Slave, which frees the component first).
        let component = unsafe {
            binding.fmi2Instantiate(
                r.c_name.as_ptr(),
                b2::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks as *const CallbackFunctions as *const b2::fmi2CallbackFunctions,
                0,
                logging_on as b2::fmi2Boolean,
            )
        };
        if component.is_null() {
            return Err(r.fail(fail("the FMU returned NULL".into())));
        }
        Ok((
            Api::V2 {
                binding,
                c: component,
                _callbacks: callbacks,
            },
            r.instance,
            r.log,
        ))
    }

    fn instantiate3(
        &self,
        import: &fmi3::Archive,
        name: &str,
    ) -> Result<(Api, String, LogBuffer), Error> {
        let fail = |m: String| Error::new(name, "fmi3InstantiateCoSimulation", m);
        let id = &self.info.model_identifier;
        let binding = import
            .binding(id)
            .map_err(|e| fail(format!("cannot load the library of {id}: {e}")))?;
        missing(&exported!(binding;
            fmi3GetVersion, fmi3InstantiateCoSimulation, fmi3FreeInstance,
            fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3Terminate,
            fmi3GetFloat64, fmi3GetInt32, fmi3GetInt64, fmi3GetBoolean, fmi3SetFloat64,
            fmi3SetInt32, fmi3SetInt64, fmi3SetBoolean, fmi3DoStep,
        ))
        .map_err(fail)?;
        // SAFETY: the function exists (checked above) and returns a static C string.
        let version = unsafe { std::ffi::CStr::from_ptr(binding.fmi3GetVersion()) }
            .to_string_lossy()
            .into_owned();
        if !version.starts_with("3.") {
            return Err(fail(format!("version {version:?}: expected \"3.x\"")));
        }
        let token = CString::new(self.info.guid.as_str())
            .map_err(|_| fail("instantiationToken contains NUL".into()))?;
        let resources = CString::new(import.canonical_resource_path_string())
            .map_err(|_| fail("resource path contains NUL".into()))?;
        let r = self.register(name, &fail)?;
        let env = Box::new(logger::Environment {
            instance: r.instance.clone(),
            buffer: r.log.clone(),
        });
        // SAFETY: all pointers are valid C strings; `env` is boxed and stored in the Slave,
        // which frees the instance before it (the FMU may log until fmi3FreeInstance).
        let instance = unsafe {
            binding.fmi3InstantiateCoSimulation(
                r.c_name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                &*env as *const logger::Environment as *mut c_void,
                Some(logger::fmi3_log),
                None,
            )
        };
        if instance.is_null() {
            return Err(r.fail(fail("the FMU returned NULL".into())));
        }
        Ok((
            Api::V3 {
                binding,
                c: instance,
                _env: env,
                experiment: (None, 0.0, None),
            },
            r.instance,
            r.log,
        ))
    }
}

/// An instance name registered with the logger, not yet owned by a [`Slave`].
struct Registered {
    instance: String,
    log: LogBuffer,
    c_name: CString,
}

impl Registered {
    /// `e` with the log captured so far; the name is unregistered.
    fn fail(self, mut e: Error) -> Error {
        e.log = self.log.lock().map(|l| l.clone()).unwrap_or_default();
        logger::unregister(&self.instance, &self.log);
        e
    }
}

/// The library and the live instance, of either version. Inline in the [`Slave`], not
/// boxed: the function pointers of the hot calls stay one load from the slave.
#[allow(clippy::large_enum_variant)]
enum Api {
    V2 {
        binding: Fmi2Binding,
        c: b2::fmi2Component,
        _callbacks: Box<CallbackFunctions>,
    },
    V3 {
        binding: Fmi3Binding,
        c: b3::fmi3Instance,
        _env: Box<logger::Environment>,
        /// Tolerance, start and stop of [`Slave::setup_experiment`], for
        /// `fmi3EnterInitializationMode`.
        experiment: (Option<f64>, f64, Option<f64>),
    },
}

/// A saved FMU state of one [`Slave`] (an index into the slave's list; freed with it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuState(usize);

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
    /// FMI 3.0 with Enumeration variables: integer calls look up each variable's type.
    int64: bool,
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
/// in both, and check the status under the function's name.
macro_rules! call {
    ($self:ident, $c:ident => $f2:ident($($a2:expr),* $(,)?), $f3:ident($($a3:expr),* $(,)?)) => {
        match &$self.api {
            Api::V2 { binding, c, .. } => {
                let $c = *c;
                // SAFETY: the instance is live; the callers pass slices valid for the
                // lengths they pass and pointers to live locals.
                let s = unsafe { binding.$f2($($a2),*) };
                $self.check(stringify!($f2), Status::from_fmi2(s))
            }
            Api::V3 { binding, c, .. } => {
                let $c = *c;
                // SAFETY: as above.
                let s = unsafe { binding.$f3($($a3),*) };
                $self.check(stringify!($f3), Status::from_fmi3(s))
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
                $self.check(stringify!($f), Status::from_fmi2(s))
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
                $self.check(stringify!($f), Status::from_fmi3(s))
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

/// Values converted per call through a stack buffer of this many (3.0 Int64 and Boolean).
const CHUNK: usize = 32;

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

    /// `fmi2SetupExperiment`; for FMI 3.0 the values are kept for
    /// [`Slave::enter_initialization_mode`] (`fmi3EnterInitializationMode` takes them).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, Error> {
        if let Api::V3 { experiment, .. } = &mut self.api {
            *experiment = (tolerance, start, stop);
            return Ok(Status::Ok);
        }
        let (has_tol, tol) = (tolerance.is_some() as i32, tolerance.unwrap_or(0.0));
        let (has_stop, stop) = (stop.is_some() as i32, stop.unwrap_or(0.0));
        call_v2!(self, c => fmi2SetupExperiment(c, has_tol, tol, start, has_stop, stop))
    }

    pub fn enter_initialization_mode(&mut self) -> Result<Status, Error> {
        let (tol, start, stop) = match self.api {
            Api::V3 { experiment, .. } => experiment,
            Api::V2 { .. } => (None, 0.0, None),
        };
        call!(self, c => fmi2EnterInitializationMode(c),
            fmi3EnterInitializationMode(c, tol.is_some(), tol.unwrap_or(0.0), start,
                stop.is_some(), stop.unwrap_or(0.0)))
    }

    pub fn exit_initialization_mode(&mut self) -> Result<Status, Error> {
        call!(self, c => fmi2ExitInitializationMode(c), fmi3ExitInitializationMode(c))
    }

    pub fn terminate(&mut self) -> Result<Status, Error> {
        call!(self, c => fmi2Terminate(c), fmi3Terminate(c))
    }

    pub fn reset(&mut self) -> Result<Status, Error> {
        require!(self, fmi2Reset, fmi3Reset);
        call!(self, c => fmi2Reset(c), fmi3Reset(c))
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`, or `fmi3DoStep` with the
    /// same arguments; its `terminateSimulation` or `earlyReturn` is an error.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, Error> {
        self.do_step_from(t, h, true)
    }

    /// The step of [`Slave::do_step`] that the master may take back: it will set an FMU state
    /// saved before `t + h` (iterative coupling repeats the step from the state at `t`), so
    /// `noSetFMUStatePriorToCurrentPoint` is false.
    #[inline]
    pub fn do_step_retractable(&mut self, t: f64, h: f64) -> Result<Status, Error> {
        self.do_step_from(t, h, false)
    }

    #[inline(always)]
    fn do_step_from(&mut self, t: f64, h: f64, no_set_prior: bool) -> Result<Status, Error> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        let flag2 = (if no_set_prior {
            b2::fmi2True
        } else {
            b2::fmi2False
        }) as i32;
        let s = call!(self, c => fmi2DoStep(c, t, h, flag2),
            fmi3DoStep(c, t, h, no_set_prior, &mut event, &mut terminate, &mut early, &mut last))?;
        if terminate || early {
            return Err(self.stopped(terminate, last));
        }
        Ok(s)
    }

    #[cold]
    fn stopped(&self, terminate: bool, last: f64) -> Error {
        let mut e = Error::new(
            &self.name,
            "fmi3DoStep",
            if terminate {
                format!("the FMU asks to terminate the simulation (last successful time {last})")
            } else {
                format!("the FMU returned early at {last} (early return was not allowed)")
            },
        );
        e.log = self.log();
        e
    }

    /// Inlined into the stepping loop and the recorder: out of line (with the version match
    /// that FMI 3.0 added) this call and its two siblings cost 135 instructions more per step
    /// of `cosim run TireRoad.fmu --input` than the 2.0-only slave did.
    #[inline(always)]
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2GetReal", "fmi3GetFloat64"),
                vrs.len(),
                values.len(),
            ));
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
        call!(self, c => fmi2GetReal(c, p, n, v), fmi3GetFloat64(c, p, n, v, n))
    }

    /// Integer and Enumeration values (FMI 3.0: `fmi3GetInt32`, and `fmi3GetInt64` for the
    /// Enumerations, whose values must fit an `i32`, as in 2.0).
    #[inline]
    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2GetInteger", "fmi3GetInt32"),
                vrs.len(),
                values.len(),
            ));
        }
        if self.int64 {
            return self.int_runs(vrs, |slave, int64, vrs, at| {
                let values = &mut values[at..at + vrs.len()];
                slave.get_int3(int64, vrs, values)
            });
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
        call!(self, c => fmi2GetInteger(c, p, n, v), fmi3GetInt32(c, p, n, v, n))
    }

    /// Booleans as `fmi2Boolean` (C int, non-zero = true); FMI 3.0 `bool`s are converted.
    /// (Inlined like [`Slave::get_real`]; the 3.0 conversion is out of line.)
    #[inline(always)]
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2GetBoolean", "fmi3GetBoolean"),
                vrs.len(),
                values.len(),
            ));
        }
        match &self.api {
            Api::V2 { .. } => {
                let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
                call_v2!(self, c => fmi2GetBoolean(c, p, n, v))
            }
            Api::V3 { .. } => self.get_boolean3(vrs, values),
        }
    }

    #[inline(never)]
    fn get_boolean3(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        let mut status = Status::Ok;
        for (vrs, values) in vrs.chunks(CHUNK).zip(values.chunks_mut(CHUNK)) {
            let mut buf = [false; CHUNK];
            let (p, n, v) = (vrs.as_ptr(), vrs.len(), buf.as_mut_ptr());
            let s = call_v3!(self, c => fmi3GetBoolean(c, p, n, v, n))?;
            for (x, b) in values.iter_mut().zip(buf) {
                *x = b as i32;
            }
            status = worse(status, s);
        }
        Ok(status)
    }

    /// (Inlined like [`Slave::get_real`].)
    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2SetReal", "fmi3SetFloat64"),
                vrs.len(),
                values.len(),
            ));
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_ptr());
        call!(self, c => fmi2SetReal(c, p, n, v), fmi3SetFloat64(c, p, n, v, n))
    }

    /// Integer and Enumeration values (FMI 3.0: `fmi3SetInt32`, and `fmi3SetInt64` for the
    /// Enumerations).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2SetInteger", "fmi3SetInt32"),
                vrs.len(),
                values.len(),
            ));
        }
        if self.int64 {
            return self.int_runs(vrs, |slave, int64, vrs, at| {
                slave.set_int3(int64, vrs, &values[at..at + vrs.len()])
            });
        }
        let (p, n, v) = (vrs.as_ptr(), vrs.len(), values.as_ptr());
        call!(self, c => fmi2SetInteger(c, p, n, v), fmi3SetInt32(c, p, n, v, n))
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, Error> {
        if vrs.len() != values.len() {
            return Err(self.lengths(
                self.pick("fmi2SetBoolean", "fmi3SetBoolean"),
                vrs.len(),
                values.len(),
            ));
        }
        let raw: Vec<i32> = match self.api {
            Api::V2 { .. } => values.iter().map(|&v| v as i32).collect(),
            Api::V3 { .. } => Vec::new(),
        };
        let (p, n) = (vrs.as_ptr(), vrs.len());
        call!(self, c => fmi2SetBoolean(c, p, n, raw.as_ptr()),
            fmi3SetBoolean(c, p, n, values.as_ptr(), n))
    }

    /// Split `vrs` (of an FMI 3.0 instance) into runs of Int32 and of Enumeration
    /// variables (at most [`CHUNK`] each) and call `f(self, is_enumeration, run, offset)`.
    fn int_runs(
        &self,
        vrs: &[u32],
        mut f: impl FnMut(&Slave, bool, &[u32], usize) -> Result<Status, Error>,
    ) -> Result<Status, Error> {
        let is_enum = |vr: u32| {
            self.info
                .variable_of_vr(vr)
                .is_some_and(|v| v.kind == Kind::Enumeration)
        };
        let (mut status, mut i) = (Status::Ok, 0);
        while i < vrs.len() {
            let e = is_enum(vrs[i]);
            let mut j = i + 1;
            while j < vrs.len() && j - i < CHUNK && is_enum(vrs[j]) == e {
                j += 1;
            }
            status = worse(status, f(self, e, &vrs[i..j], i)?);
            i = j;
        }
        Ok(status)
    }

    fn get_int3(&self, int64: bool, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        let (p, n) = (vrs.as_ptr(), vrs.len());
        if !int64 {
            let v = values.as_mut_ptr();
            return call_v3!(self, c => fmi3GetInt32(c, p, n, v, n));
        }
        let mut buf = [0i64; CHUNK];
        let v = buf.as_mut_ptr();
        let s = call_v3!(self, c => fmi3GetInt64(c, p, n, v, n))?;
        for ((x, &b), &vr) in values.iter_mut().zip(&buf).zip(vrs) {
            *x = i32::try_from(b).map_err(|_| {
                Error::new(
                    &self.name,
                    "fmi3GetInt64",
                    format!("enumeration value {b} of valueReference {vr} exceeds 32 bits"),
                )
            })?;
        }
        Ok(s)
    }

    fn set_int3(&self, int64: bool, vrs: &[u32], values: &[i32]) -> Result<Status, Error> {
        let (p, n) = (vrs.as_ptr(), vrs.len());
        if !int64 {
            let v = values.as_ptr();
            return call_v3!(self, c => fmi3SetInt32(c, p, n, v, n));
        }
        let mut buf = [0i64; CHUNK];
        for (b, &x) in buf.iter_mut().zip(values) {
            *b = x.into();
        }
        let v = buf.as_ptr();
        call_v3!(self, c => fmi3SetInt64(c, p, n, v, n))
    }

    /// `fmi2SetRealInputDerivatives`: the `orders[i]`-th time derivative of input `vrs[i]`,
    /// used by the FMU to interpolate the input over the next step (missing in `fmi` 0.8).
    /// An error for FMI 3.0, whose Co-Simulation has no input derivatives (the engine never
    /// asks: a 3.0 FMU reports `canInterpolateInputs` false).
    /// (Inlined like [`Slave::get_real`].)
    #[inline(always)]
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<Status, Error> {
        if let Api::V3 { .. } = self.api {
            return Err(Error::new(
                &self.name,
                "set input derivatives",
                "FMI 3.0 Co-Simulation has no input derivatives (the inputs are held over each step)",
            ));
        }
        require!(self, fmi2SetRealInputDerivatives);
        for m in [values.len(), orders.len()] {
            if vrs.len() != m {
                return Err(self.lengths("fmi2SetRealInputDerivatives", vrs.len(), m));
            }
        }
        let (p, n, o, v) = (vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr());
        call_v2!(self, c => fmi2SetRealInputDerivatives(c, p, n, o, v))
    }

    /// `fmi2GetRealOutputDerivatives` (missing in `fmi` 0.8) or `fmi3GetOutputDerivatives`.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<Status, Error> {
        require!(self, fmi2GetRealOutputDerivatives, fmi3GetOutputDerivatives);
        for m in [values.len(), orders.len()] {
            if vrs.len() != m {
                let f = self.pick("fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives");
                return Err(self.lengths(f, vrs.len(), m));
            }
        }
        let (p, n, o, v) = (
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            values.as_mut_ptr(),
        );
        call!(self, c => fmi2GetRealOutputDerivatives(c, p, n, o, v),
            fmi3GetOutputDerivatives(c, p, n, o, v, n))
    }

    /// Save the current state (`fmi2GetFMUstate` / `fmi3GetFMUState`).
    pub fn get_state(&mut self) -> Result<FmuState, Error> {
        require!(self, fmi2GetFMUstate, fmi3GetFMUState);
        let mut state: *mut c_void = std::ptr::null_mut();
        let p = &mut state as *mut *mut c_void;
        call!(self, c => fmi2GetFMUstate(c, p), fmi3GetFMUState(c, p))?;
        if state.is_null() {
            let f = self.pick("fmi2GetFMUstate", "fmi3GetFMUState");
            return Err(Error::new(&self.name, f, "the FMU returned a NULL state"));
        }
        self.states.push(state);
        Ok(FmuState(self.states.len() - 1))
    }

    /// Overwrite a saved state with the current one, reusing its memory.
    pub fn update_state(&mut self, state: FmuState) -> Result<Status, Error> {
        require!(self, fmi2GetFMUstate, fmi3GetFMUState);
        let f = self.pick("fmi2GetFMUstate", "fmi3GetFMUState");
        let mut ptr = *self.state_mut(state, f)?;
        let p = &mut ptr as *mut *mut c_void;
        let s = call!(self, c => fmi2GetFMUstate(c, p), fmi3GetFMUState(c, p));
        self.states[state.0] = ptr;
        s
    }

    /// Restore a saved state (`fmi2SetFMUstate` / `fmi3SetFMUState`).
    pub fn set_state(&mut self, state: FmuState) -> Result<Status, Error> {
        require!(self, fmi2SetFMUstate, fmi3SetFMUState);
        let f = self.pick("fmi2SetFMUstate", "fmi3SetFMUState");
        let ptr = *self.state_mut(state, f)?;
        call!(self, c => fmi2SetFMUstate(c, ptr), fmi3SetFMUState(c, ptr))
    }

    /// The bytes of a saved state (`SerializedFMUstateSize` + `SerializeFMUstate`).
    pub fn serialize_state(&mut self, state: FmuState) -> Result<Vec<u8>, Error> {
        require!(self, fmi2SerializeFMUstate, fmi3SerializeFMUState);
        require!(self, fmi2SerializedFMUstateSize, fmi3SerializedFMUStateSize);
        let f = self.pick("fmi2SerializeFMUstate", "fmi3SerializeFMUState");
        let ptr = *self.state_mut(state, f)?;
        let mut size = 0usize;
        let ps = &mut size as *mut usize;
        call!(self, c => fmi2SerializedFMUstateSize(c, ptr, ps),
            fmi3SerializedFMUStateSize(c, ptr, ps))?;
        let mut bytes = vec![0u8; size];
        let pb = bytes.as_mut_ptr();
        call!(self, c => fmi2SerializeFMUstate(c, ptr, pb as *mut b2::fmi2Byte, size),
            fmi3SerializeFMUState(c, ptr, pb, size))?;
        Ok(bytes)
    }

    /// A saved state from bytes of [`Slave::serialize_state`] (`DeSerializeFMUstate`).
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        require!(self, fmi2DeSerializeFMUstate, fmi3DeserializeFMUState);
        let mut state: *mut c_void = std::ptr::null_mut();
        let (pb, n, p) = (bytes.as_ptr(), bytes.len(), &mut state as *mut *mut c_void);
        call!(self, c => fmi2DeSerializeFMUstate(c, pb as *const b2::fmi2Byte, n, p),
            fmi3DeserializeFMUState(c, pb, n, p))?;
        if state.is_null() {
            let f = self.pick("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState");
            return Err(Error::new(&self.name, f, "the FMU returned a NULL state"));
        }
        self.states.push(state);
        Ok(FmuState(self.states.len() - 1))
    }

    fn state_mut(
        &mut self,
        state: FmuState,
        function: &'static str,
    ) -> Result<&mut *mut c_void, Error> {
        let name = &self.name;
        self.states
            .get_mut(state.0)
            .ok_or_else(|| Error::new(name, function, format!("no saved state #{}", state.0)))
    }

    pub fn variable(&self, name: &str) -> Result<&Variable, Error> {
        self.info
            .variable(name)
            .ok_or_else(|| Error::new(&self.name, "set", format!("no variable named \"{name}\"")))
    }

    /// Set variable `name` from text, with the fmi2Set* function of its type: Real as f64;
    /// Integer as i32; Enumeration as an item name or its number; Boolean as
    /// `true`/`false`/`1`/`0`.
    pub fn set_by_name(&mut self, name: &str, text: &str) -> Result<Status, Error> {
        let var = self.variable(name)?.clone();
        let bad =
            |what: &str| Error::new(&self.name, "set", format!("{name} = \"{text}\": {what}"));
        let t = text.trim();
        match var.kind {
            Kind::Real => {
                let x: f64 = t.parse().map_err(|_| bad("not a number"))?;
                if !x.is_finite() {
                    return Err(bad("not finite"));
                }
                self.set_real(&[var.vr], &[x])
            }
            Kind::Integer => {
                let x: i32 = t.parse().map_err(|_| bad("not an integer"))?;
                self.set_integer(&[var.vr], &[x])
            }
            Kind::Enumeration => {
                let items = var
                    .declared_type
                    .as_ref()
                    .and_then(|d| self.info.enumerations.get(d));
                let x = match t.parse::<i32>() {
                    Ok(x) => x,
                    Err(_) => items
                        .and_then(|items| items.iter().find(|(n, _)| n == t).map(|(_, v)| *v))
                        .ok_or_else(|| {
                            let names: Vec<&str> = items
                                .into_iter()
                                .flatten()
                                .map(|(n, _)| n.as_str())
                                .collect();
                            bad(&format!(
                                "not an item of the enumeration ({})",
                                names.join(", ")
                            ))
                        })?,
                };
                self.set_integer(&[var.vr], &[x])
            }
            Kind::Boolean => {
                let x = match t {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad("expected true, false, 1 or 0")),
                };
                self.set_boolean(&[var.vr], &[x])
            }
            Kind::String => Err(bad("String variables are not supported")),
        }
    }

    /// The value of variable `name`, as f64 (Integer/Enumeration exactly, Boolean as 0/1).
    pub fn get_by_name(&self, name: &str) -> Result<f64, Error> {
        let var = self.variable(name)?;
        let vr = [var.vr];
        match var.kind {
            Kind::Real => {
                let mut x = [0.0];
                self.get_real(&vr, &mut x)?;
                Ok(x[0])
            }
            Kind::Integer | Kind::Enumeration => {
                let mut x = [0];
                self.get_integer(&vr, &mut x)?;
                Ok(x[0] as f64)
            }
            Kind::Boolean => {
                let mut x = [0];
                self.get_boolean(&vr, &mut x)?;
                Ok((x[0] != 0) as i32 as f64)
            }
            Kind::String => Err(Error::new(
                &self.name,
                "get",
                format!("{name}: String variables are not supported"),
            )),
        }
    }
}
