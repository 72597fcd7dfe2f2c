//! The C-facing bodies both FMI skins share: pointer checks, argument slices, `catch_unwind`,
//! the registry of live instances, and the functions whose C signatures are the same in
//! FMI 2.0 and 3.0 up to the names of their types (instance, FMU state, status). Each takes
//! the name of the calling C function for its messages.
//!
//! Statuses are the `c_int` values `fmi2Status` and `fmi3Status` share ([`super::OK`] ...).

use std::collections::BTreeSet;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, MutexGuard};

use super::instance::{Instance, MachineState, allowed};
use super::state::{deserialize_snapshot, serialize_snapshot};
use super::{CallResult, ERROR, OK};
use crate::model::{Model, Value, Var};

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Addresses of the live instances (from instantiation to `FreeInstance`).
///
/// The one piece of process-wide state of the layer, consulted only by the instantiate,
/// `FreeInstance` and `FreeFMUState` functions (never on the per-step path). FMI frees the
/// FMU states still open in `FreeInstance`; a master that frees such a state afterwards (a
/// destructor order seen in garbage-collected masters) passes a dangling instance.
/// `FreeFMUState` then finds the instance missing here and returns an error without
/// touching it (there is no instance left to log to); a second `FreeInstance` of the same
/// instance is a no-op. If the address was reused by a new instance, the state handle, which
/// is never reused (see `Instance::add_state`), is not among that instance's states: an
/// error with a log line, nothing freed.
static LIVE: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn live() -> MutexGuard<'static, BTreeSet<usize>> {
    // The set stays consistent even if a holder panicked: every update is one insert/remove.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// The instance name for messages (`?` for none).
pub(crate) fn instance_name(name: &Option<String>) -> CString {
    CString::new(name.clone().unwrap_or_else(|| "?".into())).unwrap_or_default()
}

/// The instantiation check of the name both versions make: a non-empty string.
pub(crate) fn check_name(name: &Option<String>, f: &str) -> CallResult<()> {
    if name.as_deref().is_none_or(str::is_empty) {
        return Err(format!("{f}: instanceName must be a non-empty string"));
    }
    Ok(())
}

/// The instantiation check of the GUID (FMI 2.0) or instantiation token (FMI 3.0), both
/// [`crate::model::guid`]: a stale binary or description is rejected.
pub(crate) fn check_token<M: Model>(token: Option<String>, f: &str, what: &str) -> CallResult<()> {
    let expected = crate::model::guid::<M>();
    match token {
        Some(g) if g == expected => Ok(()),
        g => Err(format!(
            "{f}: {what} {:?} does not match this binary's {expected}",
            g.unwrap_or_default()
        )),
    }
}

/// Box `inst`, register it as live, and return it as the C instance handle.
pub(crate) fn register<M: Model>(inst: Instance<M>) -> *mut c_void {
    let c = Box::into_raw(Box::new(inst)) as *mut c_void;
    live().insert(c as usize);
    c
}

/// Run `body` on the instance behind `c`: checks the pointer and the state mask, catches
/// panics, logs errors. `body` returns the status to report on success. Every `fmi*Error`
/// answer (a call in the wrong state, a refused argument, a failed step, a panic) puts the
/// instance into the Error state, as both standards ask ([`Instance::fail`]).
///
/// # Safety
/// `c` is null or an instance of `M` from [`register`].
pub(crate) unsafe fn with_instance<M: Model>(
    c: *mut c_void,
    function: &str,
    mask: u8,
    body: impl FnOnce(&mut Instance<M>) -> CallResult<i32>,
) -> i32 {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null instance is one we returned from instantiation.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if let Err(msg) = inst.check_state(mask, function) {
        inst.fail(&msg);
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| body(inst))) {
        Ok(Ok(status)) => {
            if status >= ERROR {
                // A body that logged its own error (the status functions' unknown kinds).
                inst.enter_error_state();
            }
            status
        }
        Ok(Err(msg)) => {
            inst.fail(&msg);
            ERROR
        }
        Err(payload) => {
            let msg = format!(
                "{function}: internal error (panic): {}",
                panic_text(&*payload)
            );
            inst.fail(&msg);
            ERROR
        }
    }
}

/// # Safety
/// `p` is null or points to `n` elements (FMI calling convention).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err("null array argument".into())
    } else {
        // SAFETY: the caller passes an array of n elements (FMI calling convention).
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// As [`slice`].
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err("null array argument".into())
    } else {
        // SAFETY: as in `slice`.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// # Safety
/// `p` is null or a NUL-terminated string.
pub(crate) unsafe fn c_str(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: FMI strings are NUL-terminated.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

/// `FreeInstance`.
///
/// # Safety
/// `c` is null or from [`register`] for `M`.
pub(crate) unsafe fn free_instance<M: Model>(c: *mut c_void) {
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
        // SAFETY: created by Box::into_raw in `register` and live until now. Dropping the
        // instance frees the FMU states still open (`Instance::states`).
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    });
}

/// `SetDebugLogging`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn set_debug_logging<M: Model>(
    c: *mut c_void,
    on: bool,
    n: usize,
    cats: *const *const c_char,
    f: &str,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::ANY_BUT_FATAL, |inst| {
            let cats = slice(cats, n)?;
            let names: Vec<String> = cats.iter().map(|&p| c_str(p).unwrap_or_default()).collect();
            inst.set_debug_logging(on, &names, f)?;
            Ok(OK)
        })
    }
}

/// A function that moves the machine to `to` from the states of `mask`, and does nothing else.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn transition<M: Model>(
    c: *mut c_void,
    f: &str,
    mask: u8,
    to: MachineState,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, mask, |inst| {
            inst.state = to;
            Ok(OK)
        })
    }
}

/// The experiment (tolerance, start and stop time, each `*_defined` flag nonzero when
/// given): `fmi2SetupExperiment`, and `fmi3EnterInitializationMode`, which then enters
/// `then`. A rejected experiment changes nothing.
///
/// # Safety
/// FMI calling convention.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn setup_experiment<M: Model>(
    c: *mut c_void,
    tol_defined: bool,
    tol: f64,
    start: f64,
    stop_defined: bool,
    stop: f64,
    f: &str,
    then: Option<MachineState>,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::SETUP, |inst| {
            let replaced = inst.setup_experiment(
                tol_defined.then_some(tol),
                start,
                stop_defined.then_some(stop),
                f,
            )?;
            if let Some(state) = then {
                inst.state = state;
            }
            Ok(if replaced { super::WARNING } else { OK })
        })
    }
}

/// `ExitInitializationMode`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn exit_initialization_mode<M: Model>(c: *mut c_void, f: &str) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::EXIT_INIT, |inst| {
            inst.exit_initialization_mode()?;
            Ok(OK)
        })
    }
}

/// `Reset`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn reset<M: Model>(c: *mut c_void, f: &str) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::ANY_BUT_FATAL, |inst| {
            inst.reset();
            Ok(OK)
        })
    }
}

/// A getter of scalar variables: `convert` maps each variable and its value to the C value,
/// or `None` when the variable is not of the getter's type.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn get_values<M: Model, T>(
    c: *mut c_void,
    function: &str,
    vr: *const u32,
    n: usize,
    out: *mut T,
    n_values: usize,
    convert: impl Fn(&Var, Value) -> Option<T>,
) -> i32 {
    unsafe {
        with_instance::<M>(c, function, allowed::GET, |inst| {
            scalars(n, n_values, function)?;
            let vrs = slice(vr, n)?;
            let out = slice_mut(out, n)?;
            for (&r, o) in vrs.iter().zip(out.iter_mut()) {
                let value = inst.get(r, function)?;
                let var = inst.var(r, function)?;
                *o = convert(var, value)
                    .ok_or_else(|| format!("{function}: {} has type {:?}", var.name, var.kind))?;
            }
            Ok(OK)
        })
    }
}

/// A setter of scalar variables: `convert` maps each variable and C value to the value to
/// store, or the reason it cannot. Everything is checked first, so a rejected call changes
/// nothing.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn set_values<M: Model, T: Copy>(
    c: *mut c_void,
    function: &str,
    vr: *const u32,
    n: usize,
    values: *const T,
    n_values: usize,
    convert: impl Fn(&Var, T) -> CallResult<Value>,
) -> i32 {
    unsafe {
        with_instance::<M>(c, function, allowed::SET, |inst| {
            scalars(n, n_values, function)?;
            let vrs = slice(vr, n)?;
            let vals = slice(values, n)?;
            for (&r, &v) in vrs.iter().zip(vals) {
                let var = inst.var(r, function)?;
                inst.check_set(r, convert(var, v)?, function)?;
            }
            for (&r, &v) in vrs.iter().zip(vals) {
                let var = inst.var(r, function)?;
                inst.store(var, convert(var, v)?, function)?;
            }
            Ok(OK)
        })
    }
}

/// FMI 3.0 passes the number of values beside the number of value references (arrays);
/// every variable here is a scalar, so they must agree (FMI 2.0 passes `n` for both).
#[inline(always)]
pub(crate) fn scalars(n: usize, n_values: usize, f: &str) -> CallResult<()> {
    if n_values == n {
        Ok(())
    } else {
        Err(format!(
            "{f}: nValues = {n_values} for nValueReferences = {n} (every variable is a scalar)"
        ))
    }
}

/// A getter or setter of a type no variable of these FMUs has (FMI 2.0 String, most FMI 3.0
/// types): an error naming the first variable and its type; nothing for no variables.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn no_such_type<M: Model>(
    c: *mut c_void,
    f: &str,
    mask: u8,
    vr: *const u32,
    n: usize,
    type_name: &str,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, mask, |inst| match slice(vr, n)?.first() {
            None => Ok(OK),
            Some(&r) if Some(r) == inst.time_vr() => Err(format!(
                "{f}: time (value reference {r}) is not a {type_name} variable"
            )),
            Some(&r) => {
                let var = inst.var(r, f)?;
                Err(format!("{f}: {} is not a {type_name} variable", var.name))
            }
        })
    }
}

/// `GetFMUState`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn get_fmu_state<M: Model>(c: *mut c_void, s: *mut *mut c_void, f: &str) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let slot = s
                .as_mut()
                .ok_or_else(|| format!("{f}: FMUstate pointer is null"))?;
            let snap = inst.snapshot();
            if slot.is_null() {
                *slot = inst.add_state(snap);
            } else {
                // Update the state given by the environment in place.
                *inst.state_mut(*slot, f)? = snap;
            }
            Ok(OK)
        })
    }
}

/// `SetFMUState`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn set_fmu_state<M: Model>(c: *mut c_void, s: *mut c_void, f: &str) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            if s.is_null() {
                return Err(format!("{f}: FMUstate is null"));
            }
            inst.restore(s, f)?;
            Ok(OK)
        })
    }
}

/// `FreeFMUState`. An instance already freed is detected (see [`LIVE`]).
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn free_fmu_state<M: Model>(c: *mut c_void, s: *mut *mut c_void, f: &str) -> i32 {
    // Hold the registry while freeing, so the instance cannot be freed meanwhile.
    let registry = live();
    if !registry.contains(&(c as usize)) {
        // Freed with its instance already (or never an instance): nothing to free.
        return ERROR;
    }
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            if let Some(slot) = s.as_mut()
                && !slot.is_null()
            {
                inst.free_state(*slot, f)?;
                *slot = std::ptr::null_mut();
            }
            Ok(OK)
        })
    }
}

/// `SerializedFMUStateSize`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn serialized_fmu_state_size<M: Model>(
    c: *mut c_void,
    s: *mut c_void,
    size: *mut usize,
    f: &str,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let out = size.as_mut().ok_or_else(|| format!("{f}: size is null"))?;
            *out = serialize_snapshot(inst.state_of(s, f)?, f)?.len();
            Ok(OK)
        })
    }
}

/// `SerializeFMUState`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn serialize_fmu_state<M: Model>(
    c: *mut c_void,
    s: *mut c_void,
    bytes: *mut u8,
    size: usize,
    f: &str,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let data = serialize_snapshot(inst.state_of(s, f)?, f)?;
            if data.len() > size {
                return Err(format!(
                    "{f}: buffer of {size} bytes, {} needed",
                    data.len()
                ));
            }
            let out = slice_mut(bytes, data.len())?;
            out.copy_from_slice(&data);
            Ok(OK)
        })
    }
}

/// `DeSerializeFMUState`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn deserialize_fmu_state<M: Model>(
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    s: *mut *mut c_void,
    f: &str,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::STATE, |inst| {
            let data = slice(bytes, size)?;
            let slot = s
                .as_mut()
                .ok_or_else(|| format!("{f}: FMUstate pointer is null"))?;
            let snap = deserialize_snapshot::<M>(data, f)?;
            if slot.is_null() {
                *slot = inst.add_state(snap);
            } else {
                *inst.state_mut(*slot, f)? = snap;
            }
            Ok(OK)
        })
    }
}

/// A function these FMUs do not provide: an error with the reason `why`, in every state.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn unsupported<M: Model>(c: *mut c_void, f: &str, why: &str) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::ANY_BUT_FATAL, |_| {
            Err(format!("{f} is not supported: {why}"))
        })
    }
}

/// `GetRealOutputDerivatives`, `GetOutputDerivatives`.
///
/// # Safety
/// FMI calling convention.
pub(crate) unsafe fn get_output_derivatives<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    order: *const i32,
    v: *mut f64,
    f: &str,
) -> i32 {
    unsafe {
        with_instance::<M>(c, f, allowed::OUTPUT_DER, |inst| {
            let vrs = slice(vr, n)?;
            let orders = slice(order, n)?;
            let out = slice_mut(v, n)?;
            for ((&r, &o), x) in vrs.iter().zip(orders).zip(out.iter_mut()) {
                *x = inst.output_derivative(r, o, f)?;
            }
            Ok(OK)
        })
    }
}
