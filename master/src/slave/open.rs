//! Opening an FMU: reading its version and description, loading its library, instantiating.

use std::ffi::{CString, c_void};
use std::path::Path;
use std::sync::Arc;

use fmi::fmi2::CallbackFunctions;
use fmi::fmi2::binding as b2;
use fmi::fmi2::import::Fmi2Import;
use fmi::schema::MajorVersion;
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;

use super::{Api, Hot2, Hot3, Import, Slave, fmi3};
use crate::Error;
use crate::logger::{self, LogBuffer};
use crate::model::{FmiVersion, Kind, ModelInfo, Type};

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
        let v3 = self.info.fmi_version == FmiVersion::V3;
        Ok(Slave {
            name: name.to_owned(),
            instance,
            api,
            states: Vec::new(),
            log,
            mixed_int: v3
                && self.info.variables.iter().any(|v| {
                    matches!(v.kind, Kind::Integer | Kind::Enumeration) && v.ty != Type::Int32
                }),
            mixed_real: v3 && self.info.variables.iter().any(|v| v.ty == Type::Float32),
            run_plans: Default::default(),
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
        let hot = Hot2::of(&binding).expect("required functions checked above");
        Ok((
            Api::V2 {
                binding,
                c: component,
                hot,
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
        let hot = Hot3::of(&binding).expect("required functions checked above");
        Ok((
            Api::V3 {
                binding,
                c: instance,
                hot,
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
