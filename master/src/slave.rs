//! One FMI 2.0 Co-Simulation instance.
//!
//! Why not `fmi::fmi2::instance::Instance<CS>`: it keeps its `fmi2Component` private and has
//! no wrapper for `fmi2SetRealInputDerivatives` / `fmi2GetRealOutputDerivatives`, so those
//! calls cannot be added from outside without forking the crate. [`Slave`] therefore uses
//! the `fmi` crate for what it does well (unzipping, parsing `modelDescription.xml` with
//! `fmi-schema`, loading the library into the raw [`Fmi2Binding`], the C-variadic logger)
//! and owns the component itself: every FMI function is called through the raw binding, and
//! `Drop` frees the saved states and the instance. This is the "small extension" the
//! issue asks for; it is tested against TireRoad in `tests/slave.rs`.

use std::ffi::CString;
use std::path::Path;
use std::sync::Arc;

use fmi::fmi2::CallbackFunctions;
use fmi::fmi2::binding::{self as b, Fmi2Binding, fmi2Component, fmi2FMUstate, fmi2Status};
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;

use crate::logger::{self, LogBuffer};
use crate::model::{Kind, ModelInfo, Variable};
use crate::{Error, Status};

/// An unzipped FMU: its model description, ready to instantiate (any number of times).
pub struct Fmu {
    pub info: Arc<ModelInfo>,
    import: Arc<Fmi2Import>,
}

impl Fmu {
    /// Unzip `path` to a temporary directory (removed when the last user is dropped) and
    /// read its model description.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let ctx = |m: String| Error::new(path.display().to_string(), "open", m);
        let import: Fmi2Import =
            fmi::import::from_path(path).map_err(|e| ctx(format!("cannot import: {e}")))?;
        let xml = std::fs::read_to_string(import.archive_path().join("modelDescription.xml"))
            .map_err(|e| ctx(format!("modelDescription.xml: {e}")))?;
        let info = ModelInfo::new(import.model_description(), &xml).map_err(ctx)?;
        Ok(Fmu {
            info: Arc::new(info),
            import: Arc::new(import),
        })
    }

    /// `fmi2Instantiate` a Co-Simulation slave named `name`. With `logging_on` the FMU logs
    /// all categories; errors are logged (and captured) in any case by well-behaved FMUs.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Slave, Error> {
        let fail = |m: String| Error::new(name, "fmi2Instantiate", m);
        let id = &self.info.model_identifier;
        let binding = self
            .import
            .binding(id)
            .map_err(|e| fail(format!("cannot load the library of {id}: {e}")))?;
        let missing: Vec<&str> = [
            ("fmi2GetTypesPlatform", binding.fmi2GetTypesPlatform.is_ok()),
            ("fmi2GetVersion", binding.fmi2GetVersion.is_ok()),
            ("fmi2Instantiate", binding.fmi2Instantiate.is_ok()),
            ("fmi2FreeInstance", binding.fmi2FreeInstance.is_ok()),
            ("fmi2SetupExperiment", binding.fmi2SetupExperiment.is_ok()),
            (
                "fmi2EnterInitializationMode",
                binding.fmi2EnterInitializationMode.is_ok(),
            ),
            (
                "fmi2ExitInitializationMode",
                binding.fmi2ExitInitializationMode.is_ok(),
            ),
            ("fmi2Terminate", binding.fmi2Terminate.is_ok()),
            ("fmi2GetReal", binding.fmi2GetReal.is_ok()),
            ("fmi2GetInteger", binding.fmi2GetInteger.is_ok()),
            ("fmi2GetBoolean", binding.fmi2GetBoolean.is_ok()),
            ("fmi2SetReal", binding.fmi2SetReal.is_ok()),
            ("fmi2SetInteger", binding.fmi2SetInteger.is_ok()),
            ("fmi2SetBoolean", binding.fmi2SetBoolean.is_ok()),
            ("fmi2DoStep", binding.fmi2DoStep.is_ok()),
        ]
        .into_iter()
        .filter_map(|(f, ok)| (!ok).then_some(f))
        .collect();
        if !missing.is_empty() {
            return Err(fail(format!(
                "the library does not export {}",
                missing.join(", ")
            )));
        }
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
        // The FMU's instance name: `name`, made unique among live instances for the log.
        let (instance, log) = logger::register(name);
        let c_name = match CString::new(instance.as_str()) {
            Ok(c) => c,
            Err(_) => {
                logger::unregister(&instance, &log);
                return Err(fail("instance name contains NUL".into()));
            }
        };
        let guid =
            CString::new(self.info.guid.as_str()).map_err(|_| fail("GUID contains NUL".into()))?;
        let resources = CString::new(self.import.canonical_resource_path_string())
            .map_err(|_| fail("resource path contains NUL".into()))?;
        // The logger is `fmi`'s C-variadic `callback_logger_handler` (see [`crate::logger`]).
        let callbacks = Box::<CallbackFunctions>::default();
        // SAFETY: all pointers are valid C strings / a live callback struct that outlives the
        // component (it is stored in the Slave, which frees the component first).
        let component = unsafe {
            binding.fmi2Instantiate(
                c_name.as_ptr(),
                b::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks as *const CallbackFunctions as *const b::fmi2CallbackFunctions,
                0,
                logging_on as b::fmi2Boolean,
            )
        };
        if component.is_null() {
            let lines = log.lock().map(|l| l.clone()).unwrap_or_default();
            logger::unregister(&instance, &log);
            let mut e = fail("the FMU returned NULL".into());
            e.log = lines;
            return Err(e);
        }
        Ok(Slave {
            name: name.to_owned(),
            instance,
            component,
            states: Vec::new(),
            log,
            info: self.info.clone(),
            _callbacks: callbacks,
            binding,
            _import: self.import.clone(),
        })
    }
}

/// A saved FMU state of one [`Slave`] (an index into the slave's list; freed with it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuState(usize);

/// A live FMI 2.0 Co-Simulation instance. Every call returns the FMI status (`OK` or
/// `Warning`) or an [`Error`] naming the instance and the function, with the instance's
/// captured log. Field order matters: the binding (library) must outlive the component,
/// and the import (temporary directory) the library.
pub struct Slave {
    name: String,
    /// The instance name given to the FMU (unique among live instances, see the logger).
    instance: String,
    component: fmi2Component,
    states: Vec<fmi2FMUstate>,
    log: LogBuffer,
    pub info: Arc<ModelInfo>,
    _callbacks: Box<CallbackFunctions>,
    binding: Fmi2Binding,
    _import: Arc<Fmi2Import>,
}

// SAFETY: a Slave owns its instance exclusively (`&mut self` for every call that changes
// it, no shared handles), so moving it to another thread cannot create concurrent calls
// into one instance; FMI 2.0 instances keep no thread-affine state (our FMUs are plain
// heap objects, and the logger callback routes messages by instance name, not by thread).
// Studies move instances between their worker threads through the instance pool.
unsafe impl Send for Slave {}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the component and states are ours and freed exactly once.
        unsafe {
            if self.binding.fmi2FreeFMUstate.is_ok() {
                for s in &mut self.states {
                    self.binding.fmi2FreeFMUstate(self.component, s);
                }
            }
            self.binding.fmi2FreeInstance(self.component);
        }
        logger::unregister(&self.instance, &self.log);
    }
}

macro_rules! require {
    ($self:ident, $f:ident) => {
        if $self.binding.$f.is_err() {
            return Err(Error::new(
                &$self.name,
                stringify!($f),
                "the FMU does not export this function",
            ));
        }
    };
}

impl Slave {
    pub fn name(&self) -> &str {
        &self.name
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

    /// Map an FMI status to `Ok(status)` (OK, Warning) or an error with the captured log.
    #[inline]
    fn check(&self, function: &'static str, status: fmi2Status) -> Result<Status, Error> {
        match status {
            b::fmi2Status_fmi2OK => Ok(Status::Ok),
            b::fmi2Status_fmi2Warning => Ok(Status::Warning),
            other => Err(self.fail(function, other)),
        }
    }

    #[cold]
    fn fail(&self, function: &'static str, status: fmi2Status) -> Error {
        let mut e = Error::new(&self.name, function, "");
        e.status = Some(Status::from_raw(status));
        e.log = self.log();
        e
    }

    fn lengths(&self, function: &'static str, n: usize, m: usize) -> Result<(), Error> {
        if n == m {
            Ok(())
        } else {
            Err(Error::new(
                &self.name,
                function,
                format!("{n} value references but {m} values"),
            ))
        }
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, Error> {
        // SAFETY (all calls below): `component` is live; slices are valid for their lengths.
        let s = unsafe {
            self.binding.fmi2SetupExperiment(
                self.component,
                tolerance.is_some() as i32,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<Status, Error> {
        let s = unsafe { self.binding.fmi2EnterInitializationMode(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<Status, Error> {
        let s = unsafe { self.binding.fmi2ExitInitializationMode(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    pub fn terminate(&mut self) -> Result<Status, Error> {
        let s = unsafe { self.binding.fmi2Terminate(self.component) };
        self.check("fmi2Terminate", s)
    }

    pub fn reset(&mut self) -> Result<Status, Error> {
        require!(self, fmi2Reset);
        let s = unsafe { self.binding.fmi2Reset(self.component) };
        self.check("fmi2Reset", s)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, Error> {
        let s = unsafe {
            self.binding
                .fmi2DoStep(self.component, t, h, b::fmi2True as i32)
        };
        self.check("fmi2DoStep", s)
    }

    #[inline]
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Result<Status, Error> {
        self.lengths("fmi2GetReal", vrs.len(), values.len())?;
        let s = unsafe {
            self.binding
                .fmi2GetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    #[inline]
    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        self.lengths("fmi2GetInteger", vrs.len(), values.len())?;
        let s = unsafe {
            self.binding.fmi2GetInteger(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetInteger", s)
    }

    /// Booleans as `fmi2Boolean` (C int, non-zero = true).
    #[inline]
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [i32]) -> Result<Status, Error> {
        self.lengths("fmi2GetBoolean", vrs.len(), values.len())?;
        let s = unsafe {
            self.binding.fmi2GetBoolean(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetBoolean", s)
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, Error> {
        self.lengths("fmi2SetReal", vrs.len(), values.len())?;
        let s = unsafe {
            self.binding
                .fmi2SetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, Error> {
        self.lengths("fmi2SetInteger", vrs.len(), values.len())?;
        let s = unsafe {
            self.binding
                .fmi2SetInteger(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", s)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, Error> {
        self.lengths("fmi2SetBoolean", vrs.len(), values.len())?;
        let raw: Vec<i32> = values.iter().map(|&v| v as i32).collect();
        let s = unsafe {
            self.binding
                .fmi2SetBoolean(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }

    /// `fmi2SetRealInputDerivatives`: the `orders[i]`-th time derivative of input `vrs[i]`,
    /// used by the FMU to interpolate the input over the next step (missing in `fmi` 0.8).
    #[inline]
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<Status, Error> {
        require!(self, fmi2SetRealInputDerivatives);
        self.lengths("fmi2SetRealInputDerivatives", vrs.len(), values.len())?;
        self.lengths("fmi2SetRealInputDerivatives", vrs.len(), orders.len())?;
        let s = unsafe {
            self.binding.fmi2SetRealInputDerivatives(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        self.check("fmi2SetRealInputDerivatives", s)
    }

    /// `fmi2GetRealOutputDerivatives` (missing in `fmi` 0.8).
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<Status, Error> {
        require!(self, fmi2GetRealOutputDerivatives);
        self.lengths("fmi2GetRealOutputDerivatives", vrs.len(), values.len())?;
        self.lengths("fmi2GetRealOutputDerivatives", vrs.len(), orders.len())?;
        let s = unsafe {
            self.binding.fmi2GetRealOutputDerivatives(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetRealOutputDerivatives", s)
    }

    /// Save the current state (`fmi2GetFMUstate`).
    pub fn get_state(&mut self) -> Result<FmuState, Error> {
        require!(self, fmi2GetFMUstate);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe { self.binding.fmi2GetFMUstate(self.component, &mut state) };
        self.check("fmi2GetFMUstate", s)?;
        if state.is_null() {
            return Err(Error::new(
                &self.name,
                "fmi2GetFMUstate",
                "the FMU returned a NULL state",
            ));
        }
        self.states.push(state);
        Ok(FmuState(self.states.len() - 1))
    }

    /// Overwrite a saved state with the current one, reusing its memory.
    pub fn update_state(&mut self, state: FmuState) -> Result<Status, Error> {
        require!(self, fmi2GetFMUstate);
        let mut ptr = *self.state_mut(state, "fmi2GetFMUstate")?;
        let s = unsafe { self.binding.fmi2GetFMUstate(self.component, &mut ptr) };
        self.states[state.0] = ptr;
        self.check("fmi2GetFMUstate", s)
    }

    /// Restore a saved state (`fmi2SetFMUstate`).
    pub fn set_state(&mut self, state: FmuState) -> Result<Status, Error> {
        require!(self, fmi2SetFMUstate);
        let ptr = *self.state_mut(state, "fmi2SetFMUstate")?;
        let s = unsafe { self.binding.fmi2SetFMUstate(self.component, ptr) };
        self.check("fmi2SetFMUstate", s)
    }

    /// The bytes of a saved state (`fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`).
    pub fn serialize_state(&mut self, state: FmuState) -> Result<Vec<u8>, Error> {
        require!(self, fmi2SerializeFMUstate);
        require!(self, fmi2SerializedFMUstateSize);
        let ptr = *self.state_mut(state, "fmi2SerializeFMUstate")?;
        let mut size = 0usize;
        let s = unsafe {
            self.binding
                .fmi2SerializedFMUstateSize(self.component, ptr, &mut size)
        };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut bytes = vec![0u8; size];
        let s = unsafe {
            self.binding.fmi2SerializeFMUstate(
                self.component,
                ptr,
                bytes.as_mut_ptr() as *mut b::fmi2Byte,
                size,
            )
        };
        self.check("fmi2SerializeFMUstate", s)?;
        Ok(bytes)
    }

    /// A saved state from bytes of [`Slave::serialize_state`] (`fmi2DeSerializeFMUstate`).
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        require!(self, fmi2DeSerializeFMUstate);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe {
            self.binding.fmi2DeSerializeFMUstate(
                self.component,
                bytes.as_ptr() as *const b::fmi2Byte,
                bytes.len(),
                &mut state,
            )
        };
        self.check("fmi2DeSerializeFMUstate", s)?;
        if state.is_null() {
            return Err(Error::new(
                &self.name,
                "fmi2DeSerializeFMUstate",
                "the FMU returned a NULL state",
            ));
        }
        self.states.push(state);
        Ok(FmuState(self.states.len() - 1))
    }

    fn state_mut(
        &mut self,
        state: FmuState,
        function: &'static str,
    ) -> Result<&mut fmi2FMUstate, Error> {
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
