//! The C-facing side of the layer: pointer checks, argument conversion, `catch_unwind`,
//! status mapping. Each function here is called by exactly one symbol of
//! [`export_fmi2!`](crate::export_fmi2).

use std::collections::BTreeSet;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, MutexGuard};

use super::ffi::*;
use super::instance::{
    CallResult, Instance, MachineState, allowed, deserialize_snapshot, serialize_snapshot,
};
use crate::model::{Kind, Model, Value, VarStore};

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Addresses of the live instances (from `fmi2Instantiate` to `fmi2FreeInstance`).
///
/// The one piece of process-wide state of the layer, consulted only by `fmi2Instantiate`,
/// `fmi2FreeInstance` and `fmi2FreeFMUstate` (never on the per-step path). FMI 2.0 frees
/// the FMU states still open in `fmi2FreeInstance`; a master that frees such a state
/// afterwards (a destructor order seen in garbage-collected masters) passes a dangling
/// component. `fmi2FreeFMUstate` then finds the component missing here and returns
/// `fmi2Error` without touching it (there is no instance left to log to); a second
/// `fmi2FreeInstance` of the same component is a no-op. If the address was reused by a new
/// instance, the state handle, which is never reused (see `Instance::add_state`), is not
/// among that instance's states: `fmi2Error` with a log line, nothing freed.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live() -> MutexGuard<'static, BTreeSet<usize>> {
    // The set stays consistent even if a holder panicked: every update is one insert/remove.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Run `body` on the instance behind `c`: checks the pointer and the state mask, catches
/// panics, logs errors. `body` returns the status to report on success.
unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    function: &str,
    mask: u8,
    body: impl FnOnce(&mut Instance<M>) -> CallResult<fmi2Status>,
) -> fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    // SAFETY: a non-null component is one we returned from fmi2Instantiate.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if let Err(msg) = inst.check_state(mask, function) {
        inst.log(FMI2_ERROR, &msg);
        return FMI2_ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| body(inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(msg)) => {
            inst.log(FMI2_ERROR, &msg);
            FMI2_ERROR
        }
        Err(payload) => {
            let msg = format!(
                "{function}: internal error (panic): {}",
                panic_text(&*payload)
            );
            inst.state = MachineState::Error;
            inst.log(FMI2_ERROR, &msg);
            FMI2_ERROR
        }
    }
}

unsafe fn slice<'a, T>(p: *const T, n: usize) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err("null array argument".into())
    } else {
        // SAFETY: the caller passes an array of n elements (FMI calling convention).
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err("null array argument".into())
    } else {
        // SAFETY: as in `slice`.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

unsafe fn c_str(p: fmi2String) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: FMI strings are NUL-terminated.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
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
    let result = catch_unwind(|| {
        // SAFETY: FMI calling convention: callbacks is null or points to the struct.
        let (logger, env) = match unsafe { callbacks.as_ref() } {
            Some(cb) => (cb.logger, cb.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        let name_s = unsafe { c_str(name) };
        let inst_name =
            CString::new(name_s.clone().unwrap_or_else(|| "?".into())).unwrap_or_default();
        let resource_s = unsafe { c_str(resource) };
        let resource_dir = resource_s.as_deref().and_then(resource_path);
        let inst = Instance::<M>::new(inst_name, resource_dir, logger, env, logging_on != 0);
        let fail = |msg: String| {
            inst.log(FMI2_ERROR, &msg);
            std::ptr::null_mut()
        };
        if name_s.as_deref().is_none_or(str::is_empty) {
            return fail("fmi2Instantiate: instanceName must be a non-empty string".into());
        }
        if ty != FMI2_CO_SIMULATION {
            return fail(format!(
                "fmi2Instantiate: {} supports Co-Simulation only (fmuType = {ty} requested)",
                M::INFO.identifier
            ));
        }
        let expected = crate::model::guid::<M>();
        match unsafe { c_str(guid) } {
            Some(g) if g == expected => {}
            g => {
                return fail(format!(
                    "fmi2Instantiate: GUID {:?} does not match this binary's {expected}",
                    g.unwrap_or_default()
                ));
            }
        }
        if let Some(r) = &resource_s
            && inst.resource_dir.is_none()
        {
            inst.log(
                FMI2_WARNING,
                &format!("fmi2Instantiate: resourceLocation {r:?} is not a file URI; ignored"),
            );
        }
        let c = Box::into_raw(Box::new(inst)) as fmi2Component;
        live().insert(c as usize);
        c
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// FMI calling convention; `c` is null or from `instantiate::<M>`.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    {
        let mut registry = live();
        if c.is_null() || !registry.remove(&(c as usize)) {
            return; // null, or already freed: nothing to do
        }
        if registry.is_empty() {
            // An emptied BTreeSet keeps its root node: free it, or every dlopen/dlclose
            // cycle of the library would lose it (valgrind: definitely lost).
            *registry = BTreeSet::new();
        }
    }
    let _ = catch_unwind(|| {
        // SAFETY: created by Box::into_raw in instantiate and live until now. Dropping the
        // instance frees the FMU states still open (`Instance::states`).
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    });
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    cats: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetDebugLogging", allowed::ANY_BUT_FATAL, |inst| {
            let cats = slice(cats, n)?;
            let names: Vec<String> = cats.iter().map(|&p| c_str(p).unwrap_or_default()).collect();
            inst.set_debug_logging(on != 0, &names)?;
            Ok(FMI2_OK)
        })
    }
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
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", allowed::SETUP, |inst| {
            inst.setup_experiment(
                (tol_defined != 0).then_some(tol),
                start,
                (stop_defined != 0).then_some(stop),
            )?;
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2EnterInitializationMode", allowed::SETUP, |inst| {
            inst.state = MachineState::InitializationMode;
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            "fmi2ExitInitializationMode",
            allowed::EXIT_INIT,
            |inst| {
                inst.exit_initialization_mode()?;
                Ok(FMI2_OK)
            },
        )
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2Terminate", allowed::TERMINATE, |inst| {
            inst.state = MachineState::Terminated;
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2Reset", allowed::ANY_BUT_FATAL, |inst| {
            inst.reset();
            Ok(FMI2_OK)
        })
    }
}

unsafe fn get_values<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut T,
    convert: impl Fn(&crate::model::Var, Value) -> Option<T>,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, function, allowed::GET, |inst| {
            let vrs = slice(vr, n)?;
            let out = slice_mut(out, n)?;
            for (&r, o) in vrs.iter().zip(out.iter_mut()) {
                let value = inst.get(r, function)?;
                let var = inst.var(r, function)?;
                *o = convert(var, value)
                    .ok_or_else(|| format!("{function}: {} has type {:?}", var.name, var.kind))?;
            }
            Ok(FMI2_OK)
        })
    }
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
        with_instance::<M>(c, "fmi2GetReal", allowed::GET, |inst| {
            let vrs = slice(vr, n)?;
            let out = slice_mut(out, n)?;
            // The outputs are brought up to date once, where the per-value path below would
            // first do it (after checking the first value reference; later calls are no-ops).
            if let Some(&first) = vrs.first() {
                inst.var(first, "fmi2GetReal")?;
                inst.ensure_outputs()?;
            }
            for (&r, o) in vrs.iter().zip(out.iter_mut()) {
                if let Some(x) = inst.model.vars().real(r)
                    && x.is_finite()
                {
                    *o = x;
                    continue;
                }
                // Not a finite Real: the reason, by the general path.
                match inst.get(r, "fmi2GetReal")? {
                    Value::Real(x) if x.is_finite() => *o = x,
                    Value::Real(x) => {
                        let name = inst.var(r, "fmi2GetReal")?.name;
                        return Err(format!(
                            "fmi2GetReal: {name} = {x} is not finite (model failure)"
                        ));
                    }
                    _ => {
                        let v = inst.var(r, "fmi2GetReal")?;
                        return Err(format!("fmi2GetReal: {} has type {:?}", v.name, v.kind));
                    }
                }
            }
            Ok(FMI2_OK)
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
        get_values::<M, fmi2Integer>(c, "fmi2GetInteger", vr, n, out, |var, v| {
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
        get_values::<M, fmi2Boolean>(c, "fmi2GetBoolean", vr, n, out, |_, v| match v {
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
    unsafe {
        with_instance::<M>(c, "fmi2GetString", allowed::GET, |inst| {
            match slice(vr, n)?.first() {
                None => Ok(FMI2_OK),
                Some(&r) => {
                    let var = inst.var(r, "fmi2GetString")?;
                    Err(format!(
                        "fmi2GetString: {} is not a String variable",
                        var.name
                    ))
                }
            }
        })
    }
}

unsafe fn set_values<M: Model, T: Copy>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    values: *const T,
    convert: impl Fn(T) -> Value,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, function, allowed::SET, |inst| {
            let vrs = slice(vr, n)?;
            let vals = slice(values, n)?;
            // Check everything first, so a rejected call changes nothing.
            for (&r, &v) in vrs.iter().zip(vals) {
                inst.check_set(r, convert(v), function)?;
            }
            for (&r, &v) in vrs.iter().zip(vals) {
                let var = inst.var(r, function)?;
                inst.store(var, convert(v), function)?;
            }
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const f64,
) -> fmi2Status {
    let f = "fmi2SetReal";
    unsafe {
        with_instance::<M>(c, f, allowed::SET, |inst| {
            let vrs = slice(vr, n)?;
            let vals = slice(v, n)?;
            // As `set_values`, all checked first, with a short path for the per-step case: a
            // finite value of a Real input, which `check_set` accepts in every state the mask
            // lets through (FMI 2.0, Table 3).
            for (&r, &x) in vrs.iter().zip(vals) {
                if !(x.is_finite() && inst.model.vars_mut().real_input_mut(r).is_some()) {
                    inst.check_set(r, Value::Real(x), f)?;
                }
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                if let Some(u) = inst.model.vars_mut().real_input_mut(r) {
                    // `store` of an input, in place.
                    *u = x;
                    inst.input_der[r as usize] = 0.0;
                    inst.outputs_dirty = true;
                } else {
                    let var = inst.var(r, f)?;
                    inst.store(var, Value::Real(x), f)?;
                }
            }
            Ok(FMI2_OK)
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
    unsafe { set_values::<M, fmi2Integer>(c, "fmi2SetInteger", vr, n, v, Value::Integer) }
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
        set_values::<M, fmi2Boolean>(c, "fmi2SetBoolean", vr, n, v, |b| Value::Boolean(b != 0))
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
    unsafe {
        with_instance::<M>(c, "fmi2SetString", allowed::SET, |inst| {
            match slice(vr, n)?.first() {
                None => Ok(FMI2_OK),
                Some(&r) => {
                    let var = inst.var(r, "fmi2SetString")?;
                    Err(format!(
                        "fmi2SetString: {} is not a String variable",
                        var.name
                    ))
                }
            }
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetFMUstate", allowed::STATE, |inst| {
            let slot = s
                .as_mut()
                .ok_or("fmi2GetFMUstate: FMUstate pointer is null")?;
            let snap = inst.snapshot();
            if slot.is_null() {
                *slot = inst.add_state(snap);
            } else {
                // Update the state given by the environment in place.
                *inst.state_mut(*slot, "fmi2GetFMUstate")? = snap;
            }
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetFMUstate", allowed::STATE, |inst| {
            if s.is_null() {
                return Err("fmi2SetFMUstate: FMUstate is null".into());
            }
            inst.restore(s)?;
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention. A component already freed is detected (see [`LIVE`]).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    // Hold the registry while freeing, so the instance cannot be freed meanwhile.
    let registry = live();
    if !registry.contains(&(c as usize)) {
        // Freed with its instance already (or never an instance): nothing to free.
        return FMI2_ERROR;
    }
    unsafe {
        with_instance::<M>(c, "fmi2FreeFMUstate", allowed::STATE, |inst| {
            if let Some(slot) = s.as_mut()
                && !slot.is_null()
            {
                inst.free_state(*slot)?;
                *slot = std::ptr::null_mut();
            }
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = "fmi2SerializedFMUstateSize";
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let out = size
                .as_mut()
                .ok_or("fmi2SerializedFMUstateSize: size is null")?;
            *out = serialize_snapshot(inst.state_of(s, f)?)?.len();
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = "fmi2SerializeFMUstate";
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let data = serialize_snapshot(inst.state_of(s, f)?)?;
            if data.len() > size {
                return Err(format!(
                    "{f}: buffer of {size} bytes, {} needed",
                    data.len()
                ));
            }
            let out = slice_mut(bytes as *mut u8, data.len())?;
            out.copy_from_slice(&data);
            Ok(FMI2_OK)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = "fmi2DeSerializeFMUstate";
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let data = slice(bytes as *const u8, size)?;
            let slot = s
                .as_mut()
                .ok_or("fmi2DeSerializeFMUstate: FMUstate pointer is null")?;
            let snap = deserialize_snapshot::<M>(data)?;
            if slot.is_null() {
                *slot = inst.add_state(snap);
            } else {
                *inst.state_mut(*slot, f)? = snap;
            }
            Ok(FMI2_OK)
        })
    }
}

/// Model Exchange functions and directional derivatives: not provided by these
/// Co-Simulation FMUs (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// FMI calling convention.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, function: &'static str) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, function, allowed::ANY_BUT_FATAL, |_| {
            Err(format!(
                "{function} is not supported: {} is a Co-Simulation FMU",
                M::INFO.identifier
            ))
        })
    }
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
    unsafe {
        with_instance::<M>(c, "fmi2SetRealInputDerivatives", allowed::SET, |inst| {
            let vrs = slice(vr, n)?;
            let orders = slice(order, n)?;
            let vals = slice(v, n)?;
            // Check everything first, so a rejected call changes nothing (as `set_values`).
            for ((&r, &o), &x) in vrs.iter().zip(orders).zip(vals) {
                // Short path: order 1, finite, of a Real input (what the check accepts).
                if !(o == 1 && x.is_finite() && inst.model.vars_mut().real_input_mut(r).is_some()) {
                    inst.check_input_derivative(r, o, x)?;
                }
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                inst.store_input_derivative(r, x);
            }
            Ok(FMI2_OK)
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
    unsafe {
        with_instance::<M>(
            c,
            "fmi2GetRealOutputDerivatives",
            allowed::OUTPUT_DER,
            |inst| {
                let vrs = slice(vr, n)?;
                let orders = slice(order, n)?;
                let out = slice_mut(v, n)?;
                for ((&r, &o), x) in vrs.iter().zip(orders).zip(out.iter_mut()) {
                    *x = inst.output_derivative(r, o)?;
                }
                Ok(FMI2_OK)
            },
        )
    }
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
        with_instance::<M>(c, "fmi2DoStep", allowed::DO_STEP, |inst| {
            match inst.do_step(t, h) {
                Ok(()) => Ok(FMI2_OK),
                Err(msg) => {
                    // The model is back at the last good point; the master may roll back with
                    // fmi2SetFMUstate or reset.
                    inst.state = MachineState::Error;
                    Err(msg)
                }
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
