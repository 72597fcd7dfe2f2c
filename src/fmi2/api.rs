//! The FMI 2.0 skin: the C argument types and names of FMI 2.0 over the shared core
//! ([`crate::fmu_core`]). Each function here is called by exactly one symbol of
//! [`export_fmi2!`](crate::export_fmi2).

use std::ffi::c_char;
use std::panic::catch_unwind;

use super::ffi::*;
use crate::fmu_core::calls::{self, c_str, with_instance, with_instance_status};
use crate::fmu_core::instance::{Instance, MachineState, allowed};
use crate::fmu_core::log::Logger;
use crate::fmu_core::{CallResult, Flavor};
use crate::model::{Kind, Model, Value};

/// FMI 2.0 names the states as the core does.
static FLAVOR: Flavor = Flavor {
    state_names: [
        "Instantiated",
        "InitializationMode",
        "StepComplete",
        "StepFailed",
        "Terminated",
        "Error",
        "Fatal",
    ],
    time_variable: false,
    always_logged: |status| status == FMI2_WARNING || status >= FMI2_ERROR,
};

// The core's statuses are this version's.
const _: () = {
    use crate::fmu_core as core;
    assert!(FMI2_OK == core::OK && FMI2_WARNING == core::WARNING);
    assert!(FMI2_DISCARD == core::DISCARD && FMI2_ERROR == core::ERROR);
};

/// The core's [`Logger`] over the environment's `fmi2CallbackLogger`.
fn logger_of(logger: fmi2CallbackLogger) -> Logger {
    /// Calls the variadic logger with the format `"%s"`, which consumes exactly the one C
    /// string argument after it.
    unsafe fn send(
        callback: *const std::ffi::c_void,
        env: *mut std::ffi::c_void,
        name: &std::ffi::CStr,
        status: i32,
        category: &std::ffi::CStr,
        text: &std::ffi::CStr,
    ) {
        // SAFETY: `callback` is the non-null `fmi2CallbackLogger` erased in `logger_of`.
        let logger: fmi2CallbackLogger = unsafe { std::mem::transmute(callback) };
        if let Some(logger) = logger {
            let (n, c, t) = (name.as_ptr(), category.as_ptr(), text.as_ptr());
            unsafe { logger(env, n, status, c, c"%s".as_ptr(), t) }
        }
    }
    Logger::new(logger.map_or(std::ptr::null(), |f| f as *const _), send)
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `file:///a/b`, `file:/a/b` and `file://localhost/a/b` to a path, percent-decoded (the
/// `url` crate's reading of RFC 8089); `None` for another scheme or host.
pub fn resource_path(uri: &str) -> Option<std::path::PathBuf> {
    let url = url::Url::parse(uri).ok()?;
    if url.scheme() != "file" {
        return None;
    }
    url.to_file_path().ok()
}

/// # Safety
/// FMI calling convention.
pub unsafe fn instantiate<M: Model>(
    name: fmi2String,
    ty: fmi2Type,
    guid: fmi2String,
    resource: fmi2String,
    callbacks: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let f = "fmi2Instantiate";
    let result = catch_unwind(|| {
        // SAFETY: FMI calling convention: callbacks is null or points to the struct.
        let (logger, env) = match unsafe { callbacks.as_ref() } {
            Some(cb) => (cb.logger, cb.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        let name_s = unsafe { c_str(name) };
        let resource_s = unsafe { c_str(resource) };
        let resource_dir = resource_s.as_deref().and_then(resource_path);
        let inst = Instance::<M>::new(
            calls::instance_name(&name_s),
            resource_dir,
            logger_of(logger),
            env,
            logging_on != 0,
            &FLAVOR,
        );
        let checks = || -> CallResult<()> {
            calls::check_name(&name_s, f)?;
            if ty != FMI2_CO_SIMULATION {
                return Err(format!(
                    "{f}: {} supports Co-Simulation only (fmuType = {ty} requested)",
                    M::INFO.identifier
                ));
            }
            calls::check_token::<M>(unsafe { c_str(guid) }, f, "GUID")
        };
        if let Err(msg) = checks() {
            inst.log(FMI2_ERROR, &msg);
            return std::ptr::null_mut();
        }
        if let Some(r) = &resource_s
            && inst.resource_dir.is_none()
        {
            inst.log(
                FMI2_WARNING,
                &format!("{f}: resourceLocation {r:?} is not a file URI; ignored"),
            );
        }
        calls::register(inst)
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// FMI calling convention; `c` is null or from `instantiate::<M>`.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    unsafe { calls::free_instance::<M>(c) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    cats: *const fmi2String,
) -> fmi2Status {
    unsafe { calls::set_debug_logging::<M>(c, on != 0, n, cats, "fmi2SetDebugLogging") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: f64,
    start: f64,
    stop_defined: fmi2Boolean,
    stop: f64,
) -> fmi2Status {
    let (tol_defined, stop_defined) = (tol_defined != 0, stop_defined != 0);
    let f = "fmi2SetupExperiment";
    unsafe { calls::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop, f, None) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = "fmi2EnterInitializationMode";
    unsafe { calls::transition::<M>(c, f, allowed::SETUP, MachineState::InitializationMode) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { calls::exit_initialization_mode::<M>(c, "fmi2ExitInitializationMode") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = "fmi2Terminate";
    unsafe { calls::transition::<M>(c, f, allowed::TERMINATE, MachineState::Terminated) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { calls::reset::<M>(c, "fmi2Reset") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut f64,
) -> fmi2Status {
    unsafe {
        if calls::try_get_real_values::<M>(c, vr, n, out, n, 0) {
            return FMI2_OK;
        }
        get_real_general::<M>(c, vr, n, out)
    }
}

/// `fmi2GetReal` by the general path, out of line with the C arguments only (a tail call
/// from [`get_real`]: the per-step path saves no registers).
#[inline(never)]
unsafe fn get_real_general<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut f64,
) -> fmi2Status {
    let f = "fmi2GetReal";
    unsafe {
        calls::get_real_values::<M>(c, f, vr, n, out, n, 0, |inst, vrs, out| {
            inst.get_reals(vrs, out, f, None)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        calls::get_values::<M, fmi2Integer>(c, "fmi2GetInteger", vr, n, out, n, |var, v| {
            match (var.kind, v) {
                (Kind::Integer | Kind::Enumeration(_), Value::Integer(i)) => Some(i),
                _ => None,
            }
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        calls::get_values::<M, fmi2Boolean>(c, "fmi2GetBoolean", vr, n, out, n, |_, v| match v {
            Value::Boolean(b) => Some(b as fmi2Boolean),
            _ => None,
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _out: *mut fmi2String,
) -> fmi2Status {
    unsafe { calls::no_such_type::<M>(c, "fmi2GetString", allowed::GET, vr, n, "String") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const f64,
) -> fmi2Status {
    unsafe {
        if calls::try_set_real_values::<M>(c, vr, n, v, n, 0) {
            return FMI2_OK;
        }
        set_real_general::<M>(c, vr, n, v)
    }
}

/// `fmi2SetReal` by the general path (out of line, as [`get_real_general`]).
#[inline(never)]
unsafe fn set_real_general<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const f64,
) -> fmi2Status {
    let f = "fmi2SetReal";
    unsafe {
        calls::set_real_values::<M>(c, f, vr, n, v, n, 0, |inst, vrs, vals| {
            inst.set_reals(vrs, vals, f, None)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        calls::set_values::<M, fmi2Integer>(c, "fmi2SetInteger", vr, n, v, n, |_, i| {
            Ok(Value::Integer(i))
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        calls::set_values::<M, fmi2Boolean>(c, "fmi2SetBoolean", vr, n, v, n, |_, b| {
            Ok(Value::Boolean(b != 0))
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *const fmi2String,
) -> fmi2Status {
    unsafe { calls::no_such_type::<M>(c, "fmi2SetString", allowed::SET, vr, n, "String") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { calls::get_fmu_state::<M>(c, s, "fmi2GetFMUstate") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    unsafe { calls::set_fmu_state::<M>(c, s, "fmi2SetFMUstate") }
}

/// # Safety
/// FMI calling convention. A component already freed is detected (`fmu_core::calls::LIVE`).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { calls::free_fmu_state::<M>(c, s, "fmi2FreeFMUstate") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe { calls::serialized_fmu_state_size::<M>(c, s, size, "fmi2SerializedFMUstateSize") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe { calls::serialize_fmu_state::<M>(c, s, bytes.cast(), size, "fmi2SerializeFMUstate") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        calls::deserialize_fmu_state::<M>(c, bytes.cast(), size, s, "fmi2DeSerializeFMUstate")
    }
}

/// Model Exchange functions and directional derivatives: not provided by these
/// Co-Simulation FMUs (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// FMI calling convention.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, function: &'static str) -> fmi2Status {
    let why = format!("{} is a Co-Simulation FMU", M::INFO.identifier);
    unsafe { calls::unsupported::<M>(c, function, &why) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    v: *const f64,
) -> fmi2Status {
    // The per-step path without a call; anything else (and the reasons) by the general
    // path, out of line with the C arguments only (a tail call, as `fmi2GetReal`'s).
    unsafe {
        if try_set_real_input_derivatives::<M>(c, vr, n, order, v) {
            return FMI2_OK;
        }
        set_real_input_derivatives_checked::<M>(c, vr, n, order, v)
    }
}

/// The per-step path of `fmi2SetRealInputDerivatives`: `true` when it stored the call's
/// derivatives (a live instance in a state that allows setting, non-null arrays of `n > 0`
/// values, every one order 1, finite, of a Real input), and the call answers OK. Code
/// without a call, as `calls::try_set_real_values`.
#[inline(always)]
unsafe fn try_set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    v: *const f64,
) -> bool {
    // SAFETY: a non-null instance is one we returned from instantiation.
    let Some(inst) = (unsafe { (c as *mut Instance<M>).as_mut() }) else {
        return false;
    };
    if inst.state.bit() & allowed::SET == 0 || n == 0 {
        return false;
    }
    if vr.is_null() || order.is_null() || v.is_null() {
        return false;
    }
    // SAFETY: non-null arrays of n elements (FMI calling convention).
    let (vrs, orders, vals) = unsafe {
        (
            std::slice::from_raw_parts(vr, n),
            std::slice::from_raw_parts(order, n),
            std::slice::from_raw_parts(v, n),
        )
    };
    if !inst.input_derivatives_accepted(vrs, orders, vals) {
        return false;
    }
    inst.store_input_derivatives(vrs, vals);
    true
}

/// `fmi2SetRealInputDerivatives` with every check (what [`set_real_input_derivatives`] does
/// not serve by its per-step path).
#[inline(never)]
unsafe fn set_real_input_derivatives_checked<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    v: *const f64,
) -> fmi2Status {
    unsafe {
        with_instance_status::<M>(c, "fmi2SetRealInputDerivatives", allowed::SET, |inst| {
            let n = match calls::arrays(n, &[vr.cast(), order.cast(), v.cast()]) {
                Ok(Some(n)) => n,
                Ok(None) => return FMI2_OK,
                Err(e) => return calls::refuse(inst, e),
            };
            // SAFETY: non-null arrays of n elements (FMI calling convention).
            let vrs = std::slice::from_raw_parts(vr, n);
            let orders = std::slice::from_raw_parts(order, n);
            let vals = std::slice::from_raw_parts(v, n);
            // Check everything first, so a rejected call changes nothing (as `set_values`):
            // one pass for what the check accepts (order 1, finite, of a Real input), without
            // a branch per value; the reason, if any, by the check.
            let ok = inst.input_derivatives_accepted(vrs, orders, vals);
            if !ok && let Err(e) = inst.check_input_derivatives(vrs, orders, vals) {
                return calls::refuse(inst, e);
            }
            inst.store_input_derivatives(vrs, vals);
            FMI2_OK
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    v: *mut f64,
) -> fmi2Status {
    let f = "fmi2GetRealOutputDerivatives";
    unsafe { calls::get_output_derivatives::<M>(c, vr, n, order, v, f) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: f64,
    h: f64,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        // A failed step leaves the model at the last good point and the instance in the
        // Error state (`with_instance`); the master may roll back with fmi2SetFMUstate or reset.
        with_instance_status::<M>(c, "fmi2DoStep", allowed::DO_STEP, |inst| {
            match inst.do_step(t, h, "fmi2DoStep") {
                Ok(()) => FMI2_OK,
                Err(e) => calls::refuse(inst, e),
            }
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2CancelStep", allowed::ANY_BUT_FATAL, |_| {
            Err("fmi2CancelStep: fmi2DoStep is synchronous, no step is in progress".into())
        })
    }
}

/// The answer of the `fmi2Get*Status` functions to a status kind they do not define now.
///
/// FMI 2.0 (section 4.2.3) defines `fmi2DoStepStatus` and `fmi2PendingStatus` only after
/// `fmi2DoStep` returned `fmi2Pending`, which it never does here (the step is synchronous),
/// and asks a slave for a status it cannot give to return `fmi2Discard`. The value is left
/// untouched, and a log line (category logStatusDiscard) says why. A kind outside the
/// enumeration is an error.
fn status_not_defined<M: Model>(
    inst: &Instance<M>,
    function: &str,
    kind: fmi2StatusKind,
) -> fmi2Status {
    let (name, why) = match kind {
        FMI2_DO_STEP_STATUS => (
            "fmi2DoStepStatus",
            "defined only after fmi2DoStep returned fmi2Pending; fmi2DoStep is synchronous here and never does",
        ),
        FMI2_PENDING_STATUS => (
            "fmi2PendingStatus",
            "defined only after fmi2DoStep returned fmi2Pending; fmi2DoStep is synchronous here and never does",
        ),
        FMI2_LAST_SUCCESSFUL_TIME => (
            "fmi2LastSuccessfulTime",
            "a Real status (fmi2GetRealStatus)",
        ),
        FMI2_TERMINATED => ("fmi2Terminated", "a Boolean status (fmi2GetBooleanStatus)"),
        _ => {
            inst.log(
                FMI2_ERROR,
                &format!("{function}: {kind} is not an fmi2StatusKind"),
            );
            return FMI2_ERROR;
        }
    };
    inst.log(
        FMI2_DISCARD,
        &format!("{function}({name}): not available: {why}"),
    );
    FMI2_DISCARD
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    v: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetStatus", allowed::STATUS, |inst| {
            v.as_mut().ok_or("fmi2GetStatus: value pointer is null")?;
            Ok(status_not_defined(inst, "fmi2GetStatus", kind))
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    v: *mut f64,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetRealStatus", allowed::STATUS, |inst| {
            let out = v
                .as_mut()
                .ok_or("fmi2GetRealStatus: value pointer is null")?;
            if kind == FMI2_LAST_SUCCESSFUL_TIME {
                *out = inst.time;
                Ok(FMI2_OK)
            } else {
                Ok(status_not_defined(inst, "fmi2GetRealStatus", kind))
            }
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _v: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetIntegerStatus", allowed::STATUS, |inst| {
            Ok(status_not_defined(inst, "fmi2GetIntegerStatus", kind))
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    v: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetBooleanStatus", allowed::STATUS, |inst| {
            let out = v
                .as_mut()
                .ok_or("fmi2GetBooleanStatus: value pointer is null")?;
            if kind == FMI2_TERMINATED {
                *out = FMI2_FALSE;
                Ok(FMI2_OK)
            } else {
                Ok(status_not_defined(inst, "fmi2GetBooleanStatus", kind))
            }
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _v: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetStringStatus", allowed::STATUS, |inst| {
            Ok(status_not_defined(inst, "fmi2GetStringStatus", kind))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::resource_path;

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_path("file:///tmp/a%20b/res").unwrap().to_str(),
            Some("/tmp/a b/res")
        );
        assert_eq!(
            resource_path("file:/tmp/x").unwrap().to_str(),
            Some("/tmp/x")
        );
        assert_eq!(
            resource_path("file://localhost/tmp/x").unwrap().to_str(),
            Some("/tmp/x")
        );
        assert_eq!(
            resource_path("file:///tmp/x%20").unwrap().to_str(),
            Some("/tmp/x ") // an escape at the very end (the hand-written decoder missed it)
        );
        assert!(resource_path("http://example.org/x").is_none());
        assert!(resource_path("file://elsewhere/tmp/x").is_none());
    }
}
