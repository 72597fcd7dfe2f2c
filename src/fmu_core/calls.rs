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
    unsafe {
        with_instance_status(c, function, mask, |inst| {
            let result = body(inst);
            settle(inst, result)
        })
    }
}

/// [`with_instance`] for a body that answers the status itself, having logged its errors
/// and entered the Error state ([`settle`], [`refuse`]): the per-step functions, whose
/// usual answer then stays in a register from the body to the caller (a `CallResult`
/// merged from the per-step and the general path went through memory, ~10 instructions
/// per call).
///
/// # Safety
/// As [`with_instance`].
#[inline(always)]
pub(crate) unsafe fn with_instance_status<M: Model>(
    c: *mut c_void,
    function: &str,
    mask: u8,
    body: impl FnOnce(&mut Instance<M>) -> i32,
) -> i32 {
    // SAFETY: a non-null instance is one we returned from instantiation.
    let Some(inst) = (unsafe { (c as *mut Instance<M>).as_mut() }) else {
        return ERROR;
    };
    if inst.state.bit() & mask == 0 {
        return refused(inst, inst.check_state(mask, function));
    }
    match catch_unwind(AssertUnwindSafe(|| body(inst))) {
        Ok(status) => status,
        Err(payload) => panicked(inst, payload, function),
    }
}

/// The status of a body's result: its status when OK or a warning; an error status puts
/// the instance into the Error state, and an error is logged with it ([`Instance::fail`]).
#[inline(always)]
pub(crate) fn settle<M: Model>(inst: &mut Instance<M>, result: CallResult<i32>) -> i32 {
    match result {
        Ok(status) if status < ERROR => status,
        other => failed(inst, other),
    }
}

/// A refused call's answer: `msg` logged as an error, the Error state.
#[cold]
#[inline(never)]
pub(crate) fn refuse<M: Model>(inst: &mut Instance<M>, msg: String) -> i32 {
    inst.fail(&msg);
    ERROR
}

/// What [`with_instance`] answers a call refused before its body (out of line, as every
/// error path: the per-step path of a function is its body and two tests).
#[cold]
#[inline(never)]
fn refused<M: Model>(inst: &mut Instance<M>, why: CallResult<()>) -> i32 {
    if let Err(msg) = why {
        inst.fail(&msg);
    }
    ERROR
}

/// What [`settle`] answers a body that failed or answered an error status.
#[cold]
#[inline(never)]
fn failed<M: Model>(inst: &mut Instance<M>, result: CallResult<i32>) -> i32 {
    match result {
        Ok(status) => {
            if status >= ERROR {
                // A body that logged its own error (the status functions' unknown kinds).
                inst.enter_error_state();
            }
            status
        }
        Err(msg) => refuse(inst, msg),
    }
}

/// What [`with_instance`] answers a body that panicked.
#[cold]
#[inline(never)]
fn panicked<M: Model>(
    inst: &mut Instance<M>,
    payload: Box<dyn std::any::Any + Send>,
    function: &str,
) -> i32 {
    let msg = format!(
        "{function}: internal error (panic): {}",
        panic_text(&*payload)
    );
    refuse(inst, msg)
}

/// The arrays of a call over `n` values (value references, values, orders), all checked
/// at once: `None` for `n == 0` (the call has nothing to do), the error of a null array
/// otherwise (out of line), and else `n`.
#[inline(always)]
pub(crate) fn arrays(n: usize, pointers: &[*const ()]) -> CallResult<Option<usize>> {
    if n == 0 {
        return Ok(None);
    }
    let mut null = false;
    for p in pointers {
        null |= p.is_null();
    }
    if null { Err(null_array()) } else { Ok(Some(n)) }
}

#[cold]
#[inline(never)]
fn null_array() -> String {
    "null array argument".into()
}

/// # Safety
/// `p` is null or points to `n` elements (FMI calling convention).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(null_array())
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
        Err(null_array())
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

/// The per-step path of `fmi2GetReal` and `fmi3GetFloat64` alone: `true` when it served the
/// call (a live instance in a state that allows getting, non-null arrays of `n > 0`
/// values, [`Instance::try_get_reals`] answering), and the call answers OK; `false`
/// otherwise, and the skin makes the call by [`get_real_values`], which checks everything
/// again and names the reason. Code without a call (no `catch_unwind`: nothing here can
/// panic), so that a skin that tail-calls its general path out of line saves and restores
/// no registers on the per-step path (the pushes and pops were ~14 instructions per call).
///
/// # Safety
/// FMI calling convention.
#[inline(always)]
pub(crate) unsafe fn try_get_real_values<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    out: *mut f64,
    n_values: usize,
    offset: u32,
) -> bool {
    // SAFETY: a non-null instance is one we returned from instantiation.
    let Some(inst) = (unsafe { (c as *mut Instance<M>).as_mut() }) else {
        return false;
    };
    if inst.state.bit() & allowed::GET == 0 || n_values != n || n == 0 {
        return false;
    }
    if vr.is_null() || out.is_null() {
        return false;
    }
    // SAFETY: non-null arrays of n elements (FMI calling convention).
    let (vrs, out) = unsafe {
        (
            std::slice::from_raw_parts(vr, n),
            std::slice::from_raw_parts_mut(out, n),
        )
    };
    inst.try_get_reals(vrs, out, offset)
}

/// As [`try_get_real_values`] for `fmi2SetReal` and `fmi3SetFloat64`
/// ([`Instance::try_set_reals`]), before [`set_real_values`].
///
/// # Safety
/// FMI calling convention.
#[inline(always)]
pub(crate) unsafe fn try_set_real_values<M: Model>(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    v: *const f64,
    n_values: usize,
    offset: u32,
) -> bool {
    // SAFETY: a non-null instance is one we returned from instantiation.
    let Some(inst) = (unsafe { (c as *mut Instance<M>).as_mut() }) else {
        return false;
    };
    if inst.state.bit() & allowed::SET == 0 || n_values != n || n == 0 {
        return false;
    }
    if vr.is_null() || v.is_null() {
        return false;
    }
    // SAFETY: non-null arrays of n elements (FMI calling convention).
    let (vrs, vals) = unsafe {
        (
            std::slice::from_raw_parts(vr, n),
            std::slice::from_raw_parts(v, n),
        )
    };
    inst.try_set_reals(vrs, vals, offset)
}

/// `fmi2GetReal`, `fmi3GetFloat64`: the per-step path ([`Instance::try_get_reals`], value
/// references numbered from `offset`), else `general`, which names the reason or serves
/// what the per-step path does not. `n_values` as in [`scalars`] (FMI 2.0 passes `n`).
///
/// # Safety
/// FMI calling convention.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) unsafe fn get_real_values<M: Model>(
    c: *mut c_void,
    f: &str,
    vr: *const u32,
    n: usize,
    out: *mut f64,
    n_values: usize,
    offset: u32,
    general: impl FnOnce(&mut Instance<M>, &[u32], &mut [f64]) -> CallResult<()>,
) -> i32 {
    unsafe {
        with_instance_status::<M>(c, f, allowed::GET, |inst| {
            let arrays = scalars(n, n_values, f).and_then(|()| arrays(n, &[vr.cast(), out.cast()]));
            let n = match arrays {
                Ok(Some(n)) => n,
                Ok(None) => return OK,
                Err(e) => return refuse(inst, e),
            };
            // SAFETY: non-null arrays of n elements (FMI calling convention).
            let (vrs, out) = (
                std::slice::from_raw_parts(vr, n),
                std::slice::from_raw_parts_mut(out, n),
            );
            if inst.try_get_reals(vrs, out, offset) {
                return OK;
            }
            let result = general(inst, vrs, out);
            settle(inst, result.map(|()| OK))
        })
    }
}

/// `fmi2SetReal`, `fmi3SetFloat64`, as [`get_real_values`] ([`Instance::try_set_reals`]).
///
/// # Safety
/// FMI calling convention.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) unsafe fn set_real_values<M: Model>(
    c: *mut c_void,
    f: &str,
    vr: *const u32,
    n: usize,
    v: *const f64,
    n_values: usize,
    offset: u32,
    general: impl FnOnce(&mut Instance<M>, &[u32], &[f64]) -> CallResult<()>,
) -> i32 {
    unsafe {
        with_instance_status::<M>(c, f, allowed::SET, |inst| {
            let arrays = scalars(n, n_values, f).and_then(|()| arrays(n, &[vr.cast(), v.cast()]));
            let n = match arrays {
                Ok(Some(n)) => n,
                Ok(None) => return OK,
                Err(e) => return refuse(inst, e),
            };
            // SAFETY: non-null arrays of n elements (FMI calling convention).
            let (vrs, vals) = (
                std::slice::from_raw_parts(vr, n),
                std::slice::from_raw_parts(v, n),
            );
            if inst.try_set_reals(vrs, vals, offset) {
                return OK;
            }
            let result = general(inst, vrs, vals);
            settle(inst, result.map(|()| OK))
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
        Err(not_scalars(n, n_values, f))
    }
}

/// The reason of [`scalars`] (out of line: its arguments are not spilled for the message on
/// the per-step path).
#[cold]
#[inline(never)]
fn not_scalars(n: usize, n_values: usize, f: &str) -> String {
    format!("{f}: nValues = {n_values} for nValueReferences = {n} (every variable is a scalar)")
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
