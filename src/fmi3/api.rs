//! The FMI 3.0 skin: the C argument types and names of FMI 3.0 Co-Simulation over the shared
//! core ([`crate::fmu_core`]). Each function here is called by a symbol of
//! [`export_fmi3!`](crate::export_fmi3); what differs from FMI 2.0 is here, nothing else:
//! instantiation with its flags and the `fmi3LogMessageCallback`, the experiment given to
//! `fmi3EnterInitializationMode`, the typed getters and setters (Int32 for Integer, Int64
//! for Enumeration variables, `nValues`), the independent variable `time`, and the output
//! arguments of `fmi3DoStep`.

use std::ffi::c_char;
use std::panic::catch_unwind;
use std::path::PathBuf;

use super::ffi::*;
use crate::fmu_core::calls::{self, c_str, scalars, slice, with_instance, with_instance_status};
use crate::fmu_core::instance::{Instance, MachineState, allowed};
use crate::fmu_core::log::Logger;
use crate::fmu_core::{CallResult, Flavor};
use crate::model::{Kind, Model, Value, Var, VarStore};

/// FMI 3.0 names the states of Co-Simulation (section 4.2.1); `StepComplete` is Step Mode.
static FLAVOR: Flavor = Flavor {
    state_names: [
        "Instantiated",
        "Initialization Mode",
        "Step Mode",
        "Step Discarded",
        "Terminated",
        "Error",
        "Fatal",
    ],
    time_variable: true,
    always_logged: |_| false,
};

pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

/// Why a function of the FMI 3.0 API is not provided (`fmi3Error` with this reason).
#[derive(Clone, Copy, Debug)]
pub enum Unsupported {
    ModelExchange,
    ScheduledExecution,
    EventMode,
    Clocks,
    Configuration,
    Dependencies,
    Derivatives,
}

impl Unsupported {
    fn reason(self, id: &str) -> String {
        match self {
            Unsupported::ModelExchange => {
                format!("{id} is a Co-Simulation FMU (no Model Exchange interface)")
            }
            Unsupported::ScheduledExecution => {
                format!("{id} is a Co-Simulation FMU (no Scheduled Execution interface)")
            }
            Unsupported::EventMode => format!("{id} has no Event Mode (hasEventMode=\"false\")"),
            Unsupported::Clocks => format!("{id} has no clocks"),
            Unsupported::Configuration => format!("{id} has no structural parameters"),
            Unsupported::Dependencies => format!(
                "{id} gives its variable dependencies in modelDescription.xml (ModelStructure)"
            ),
            Unsupported::Derivatives => format!(
                "{id} does not provide partial derivatives (providesDirectionalDerivatives and providesAdjointDerivatives are false)"
            ),
        }
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, f: &str, why: Unsupported) -> fmi3Status {
    unsafe { calls::unsupported::<M>(c, f, &why.reason(M::INFO.identifier)) }
}

/// `fmi3EnterStepMode`: Step Mode is entered from Event Mode only, which these FMUs do not
/// have (`fmi3ExitInitializationMode` goes to Step Mode directly).
///
/// # Safety
/// FMI calling convention.
pub unsafe fn enter_step_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { unsupported::<M>(c, "fmi3EnterStepMode", Unsupported::EventMode) }
}

/// # Safety
/// FMI calling convention.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let f = "fmi3InstantiateCoSimulation";
    let result = catch_unwind(|| {
        let name_s = unsafe { c_str(name) };
        // FMI 3.0 passes a path (with a trailing separator), not a URI.
        let resource_dir = unsafe { c_str(resource_path) }
            .filter(|p| !p.is_empty())
            .map(PathBuf::from);
        let inst = Instance::<M>::new(
            calls::instance_name(&name_s),
            resource_dir,
            logger_of(log_message),
            env,
            logging_on != 0,
            &FLAVOR,
        );
        let checks = || -> CallResult<()> {
            calls::check_name(&name_s, f)?;
            calls::check_token::<M>(unsafe { c_str(token) }, f, "instantiationToken")?;
            if event_mode_used != 0 {
                return Err(format!(
                    "{f}: eventModeUsed = true, but {} has no Event Mode (hasEventMode=\"false\")",
                    M::INFO.identifier
                ));
            }
            if let Some(r) =
                unsafe { slice(required_intermediate, n_required_intermediate) }?.first()
            {
                return Err(format!(
                    "{f}: requiredIntermediateVariables: value reference {r} cannot be accessed in Intermediate Update Mode (providesIntermediateUpdate=\"false\")"
                ));
            }
            Ok(())
        };
        if let Err(msg) = checks() {
            inst.log(FMI3_ERROR, &msg);
            return std::ptr::null_mut();
        }
        // earlyReturnAllowed needs nothing: fmi3DoStep never returns early.
        calls::register(inst)
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange`, `fmi3InstantiateScheduledExecution`: NULL, with the
/// reason sent to `log_message` when `logging_on` (FMI 3.0: no callback otherwise).
///
/// # Safety
/// FMI calling convention.
pub unsafe fn refuse_instantiation<M: Model>(
    name: fmi3String,
    logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    f: &str,
    why: Unsupported,
) -> fmi3Instance {
    if logging_on == FMI3_FALSE {
        return std::ptr::null_mut();
    }
    let _ = catch_unwind(|| {
        let name = calls::instance_name(&unsafe { c_str(name) });
        let msg = format!("{f}: {}", why.reason(M::INFO.identifier));
        logger_of(log_message).send(env, &name, FMI3_ERROR, &msg);
    });
    std::ptr::null_mut()
}

/// # Safety
/// FMI calling convention; `c` is null or from `instantiate_co_simulation::<M>`.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    unsafe { calls::free_instance::<M>(c) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    on: fmi3Boolean,
    n: usize,
    cats: *const fmi3String,
) -> fmi3Status {
    unsafe { calls::set_debug_logging::<M>(c, on != 0, n, cats, "fmi3SetDebugLogging") }
}

/// `fmi3EnterInitializationMode`: the experiment (what FMI 2.0 gives `fmi2SetupExperiment`),
/// then Initialization Mode; a rejected experiment changes nothing.
///
/// # Safety
/// FMI calling convention.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tol_defined: fmi3Boolean,
    tol: f64,
    start: f64,
    stop_defined: fmi3Boolean,
    stop: f64,
) -> fmi3Status {
    let (tol_defined, stop_defined) = (tol_defined != 0, stop_defined != 0);
    let f = "fmi3EnterInitializationMode";
    let then = Some(MachineState::InitializationMode);
    unsafe { calls::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop, f, then) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { calls::exit_initialization_mode::<M>(c, "fmi3ExitInitializationMode") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    let f = "fmi3Terminate";
    unsafe { calls::transition::<M>(c, f, allowed::TERMINATE, MachineState::Terminated) }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { calls::reset::<M>(c, "fmi3Reset") }
}

// The core's statuses are this version's.
const _: () = {
    use crate::fmu_core as core;
    assert!(FMI3_OK == core::OK && FMI3_WARNING == core::WARNING);
    assert!(FMI3_DISCARD == core::DISCARD && FMI3_ERROR == core::ERROR);
};

/// The core's [`Logger`] over the environment's `fmi3LogMessageCallback`.
fn logger_of(logger: fmi3LogMessageCallback) -> Logger {
    /// Passes the message as it is.
    unsafe fn send(
        callback: *const std::ffi::c_void,
        env: *mut std::ffi::c_void,
        _name: &std::ffi::CStr,
        status: i32,
        category: &std::ffi::CStr,
        text: &std::ffi::CStr,
    ) {
        // SAFETY: `callback` is the non-null `fmi3LogMessageCallback` erased in `logger_of`.
        let logger: fmi3LogMessageCallback = unsafe { std::mem::transmute(callback) };
        if let Some(logger) = logger {
            unsafe { logger(env, status, category.as_ptr(), text.as_ptr()) }
        }
    }
    Logger::new(logger.map_or(std::ptr::null(), |f| f as *const _), send)
}

/// Up to this many value references of one call are mapped on the stack.
const STACK: usize = 16;

/// Run `body` with the value references of the call as table indices (`vr - 1`,
/// [`super::index_of`]), for the calls whose body `fmu_core::calls` shares with FMI 2.0 (the
/// Float64 calls map inside the instance call, [`map_indices`]): one subtraction, one
/// comparison and one store per value, into an uninitialized buffer on the stack (beyond
/// [`STACK`] values, [`with_indices_slow`]). A reference past the variables (0, which
/// wraps, `time`, or one past it) is refused here, in the caller's numbering; a null or
/// misaligned array goes through unchanged for the core to refuse.
///
/// # Safety
/// `vr` is null or points to `n` value references (FMI calling convention).
#[inline(always)]
unsafe fn with_indices<M: Model>(
    c: fmi3Instance,
    f: &str,
    mask: u8,
    vr: *const fmi3ValueReference,
    n: usize,
    body: impl FnOnce(*const u32) -> fmi3Status,
) -> fmi3Status {
    if n > STACK || n == 0 || vr.is_null() || !vr.is_aligned() {
        return unsafe { with_indices_slow::<M>(c, f, mask, vr, n, body) };
    }
    let last = last_variable::<M>();
    let mut buf = [std::mem::MaybeUninit::<u32>::uninit(); STACK];
    let mut bad = false;
    for (k, d) in buf[..n].iter_mut().enumerate() {
        // SAFETY: k < n values behind an aligned, non-null pointer.
        let i = super::index_of(unsafe { *vr.add(k) });
        bad |= i > last;
        d.write(i);
    }
    if bad {
        // SAFETY: as above.
        let src = unsafe { std::slice::from_raw_parts(vr, n) };
        return unsafe { refuse_references::<M>(c, f, mask, src, last) };
    }
    // The first n entries are written.
    body(buf.as_ptr().cast())
}

/// The table indices of `src` ([`super::index_of`]: one subtraction, one comparison and one
/// store per value) written into `buf` (into `heap` beyond [`STACK`] values), or the reason
/// one names no variable up to table index `last`, in the caller's numbering. For the
/// Float64 calls, inside the core's instance call (`last` from the instance's table, no
/// return value larger than two words to move).
#[inline(always)]
fn map_indices<'a, M: Model>(
    src: &[u32],
    last: u32,
    buf: &'a mut [std::mem::MaybeUninit<u32>; STACK],
    heap: &'a mut Vec<u32>,
    f: &str,
) -> CallResult<&'a [u32]> {
    if src.len() > STACK {
        return map_indices_heap::<M>(src, last, heap, f).map(|v| &v[..]);
    }
    let mut bad = false;
    for (d, &r) in buf.iter_mut().zip(src) {
        let i = super::index_of(r);
        bad |= i > last;
        d.write(i);
    }
    if bad {
        return Err(reference_error::<M>(f, src, last));
    }
    // SAFETY: the first src.len() entries are written.
    Ok(unsafe { std::slice::from_raw_parts(buf.as_ptr().cast(), src.len()) })
}

/// [`map_indices`] beyond [`STACK`] values.
#[cold]
#[inline(never)]
fn map_indices_heap<'a, M: Model>(
    src: &[u32],
    last: u32,
    heap: &'a mut Vec<u32>,
    f: &str,
) -> CallResult<&'a Vec<u32>> {
    *heap = src.iter().map(|&r| super::index_of(r)).collect();
    if heap.iter().any(|&i| i > last) {
        return Err(reference_error::<M>(f, src, last));
    }
    Ok(heap)
}

/// The table index of the last variable (`time`, one past it, is only for
/// `fmi3GetFloat64`).
#[inline(always)]
fn last_variable<M: Model>() -> u32 {
    super::time_index(M::Vars::vars()).wrapping_sub(1)
}

/// [`with_indices`] for more than [`STACK`] values (on the heap) and for what the core
/// refuses (null, misaligned) or skips (no values).
///
/// # Safety
/// As [`with_indices`].
#[cold]
#[inline(never)]
unsafe fn with_indices_slow<M: Model>(
    c: fmi3Instance,
    f: &str,
    mask: u8,
    vr: *const fmi3ValueReference,
    n: usize,
    body: impl FnOnce(*const u32) -> fmi3Status,
) -> fmi3Status {
    if n == 0 || vr.is_null() || !vr.is_aligned() {
        return body(vr);
    }
    // SAFETY: non-null, aligned, `n` values (FMI calling convention).
    let src = unsafe { std::slice::from_raw_parts(vr, n) };
    let last = last_variable::<M>();
    let mapped: Vec<u32> = src.iter().map(|&r| super::index_of(r)).collect();
    if mapped.iter().any(|&i| i > last) {
        return unsafe { refuse_references::<M>(c, f, mask, src, last) };
    }
    body(mapped.as_ptr())
}

/// The reason of [`with_indices`] and [`map_indices`] (out of line: the per-call path never
/// formats): the first reference past `last`, in the caller's numbering.
#[cold]
#[inline(never)]
fn reference_error<M: Model>(f: &str, src: &[u32], last: u32) -> String {
    let r = src
        .iter()
        .copied()
        .find(|&r| super::index_of(r) > last)
        .unwrap_or(0);
    let time = super::time_index(M::Vars::vars());
    if super::index_of(r) == time {
        format!(
            "{f}: time (value reference {r}) is the independent variable: read it with \
             fmi3GetFloat64; it cannot be set"
        )
    } else {
        format!(
            "{f}: unknown value reference {r} (the value references are 1 to {}, the \
             positions in ModelVariables)",
            super::value_reference(time)
        )
    }
}

/// [`reference_error`], logged through the instance.
///
/// # Safety
/// FMI calling convention.
#[cold]
#[inline(never)]
unsafe fn refuse_references<M: Model>(
    c: fmi3Instance,
    f: &str,
    mask: u8,
    src: &[u32],
    last: u32,
) -> fmi3Status {
    let msg = reference_error::<M>(f, src, last);
    unsafe { with_instance::<M>(c, f, mask, |_| Err(msg)) }
}

/// [`calls::get_values`] on the value references as table indices ([`with_indices`]).
///
/// # Safety
/// FMI calling convention.
unsafe fn get_values<M: Model, T>(
    c: fmi3Instance,
    f: &str,
    vr: *const fmi3ValueReference,
    n: usize,
    out: *mut T,
    n_values: usize,
    convert: impl Fn(&Var, Value) -> Option<T>,
) -> fmi3Status {
    unsafe {
        with_indices::<M>(c, f, allowed::GET, vr, n, |vr| {
            calls::get_values::<M, T>(c, f, vr, n, out, n_values, convert)
        })
    }
}

/// [`calls::set_values`] on the value references as table indices ([`with_indices`]).
///
/// # Safety
/// FMI calling convention.
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi3Instance,
    f: &str,
    vr: *const fmi3ValueReference,
    n: usize,
    values: *const T,
    n_values: usize,
    convert: impl Fn(&Var, T) -> CallResult<Value>,
) -> fmi3Status {
    unsafe {
        with_indices::<M>(c, f, allowed::SET, vr, n, |vr| {
            calls::set_values::<M, T>(c, f, vr, n, values, n_values, convert)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    out: *mut f64,
    n_values: usize,
) -> fmi3Status {
    // The references are mapped inside the core's loop (`value_reference(0)` is the offset);
    // what it does not serve (time, a refusal) goes by the general path, out of line with
    // the C arguments only (a tail call: the per-step path saves no registers).
    unsafe {
        if calls::try_get_real_values::<M>(c, vr, n, out, n_values, super::value_reference(0)) {
            return FMI3_OK;
        }
        get_float64_checked::<M>(c, vr, n, out, n_values)
    }
}

/// `fmi3GetFloat64` with every check (what [`get_float64`] does not serve by its per-step path).
#[inline(never)]
unsafe fn get_float64_checked<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    out: *mut f64,
    n_values: usize,
) -> fmi3Status {
    let (f, offset) = ("fmi3GetFloat64", super::value_reference(0));
    unsafe { calls::get_real_values::<M>(c, f, vr, n, out, n_values, offset, get_float64_general) }
}

/// `fmi3GetFloat64` by the general path (out of line: the per-step path is the core's
/// `try_get_reals`): the references mapped to table indices, `time` served.
#[inline(never)]
fn get_float64_general<M: Model>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    out: &mut [f64],
) -> CallResult<()> {
    let f = "fmi3GetFloat64";
    let time = inst.time_vr();
    let last = time.unwrap_or(0);
    let (mut buf, mut heap) = ([std::mem::MaybeUninit::uninit(); STACK], Vec::new());
    let ix = map_indices::<M>(vrs, last, &mut buf, &mut heap, f)?;
    inst.get_reals(ix, out, f, time)
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    v: *const f64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        if calls::try_set_real_values::<M>(c, vr, n, v, n_values, super::value_reference(0)) {
            return FMI3_OK;
        }
        set_float64_checked::<M>(c, vr, n, v, n_values)
    }
}

/// `fmi3SetFloat64` with every check (as [`get_float64_checked`]).
#[inline(never)]
unsafe fn set_float64_checked<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    v: *const f64,
    n_values: usize,
) -> fmi3Status {
    let (f, offset) = ("fmi3SetFloat64", super::value_reference(0));
    unsafe { calls::set_real_values::<M>(c, f, vr, n, v, n_values, offset, set_float64_general) }
}

/// `fmi3SetFloat64` by the general path (out of line, as [`get_float64_general`]).
#[inline(never)]
fn set_float64_general<M: Model>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    vals: &[f64],
) -> CallResult<()> {
    let f = "fmi3SetFloat64";
    let time = inst.time_vr();
    let last = time.unwrap_or(0).wrapping_sub(1);
    let (mut buf, mut heap) = ([std::mem::MaybeUninit::uninit(); STACK], Vec::new());
    let ix = map_indices::<M>(vrs, last, &mut buf, &mut heap, f)?;
    inst.set_reals(ix, vals, f, time)
}

/// The reason a variable of another type is refused by the setter of `type_name`.
#[cold]
fn wrong_type(f: &str, var: &Var, type_name: &str) -> String {
    let kind = match var.kind {
        Kind::Real => "Float64",
        Kind::Integer => "Int32",
        Kind::Boolean => "Boolean",
        Kind::Enumeration(_) => "Enumeration (Int64)",
    };
    format!("{f}: {} is a {kind} variable, not {type_name}", var.name)
}

/// `fmi3GetInt32`: the Integer variables.
///
/// # Safety
/// FMI calling convention.
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    out: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values::<M, i32>(c, "fmi3GetInt32", vr, n, out, n_values, |var, v| {
            match (var.kind, v) {
                (Kind::Integer, Value::Integer(i)) => Some(i),
                _ => None,
            }
        })
    }
}

/// `fmi3GetInt64`: the Enumeration variables (FMI 3.0 accesses enumerations as Int64).
///
/// # Safety
/// FMI calling convention.
pub unsafe fn get_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    out: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values::<M, i64>(c, "fmi3GetInt64", vr, n, out, n_values, |var, v| {
            match (var.kind, v) {
                (Kind::Enumeration(_), Value::Integer(i)) => Some(i64::from(i)),
                _ => None,
            }
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    out: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values::<M, u8>(c, "fmi3GetBoolean", vr, n, out, n_values, |_, v| match v {
            Value::Boolean(b) => Some(b as u8),
            _ => None,
        })
    }
}

/// `fmi3SetInt32`: the Integer variables.
///
/// # Safety
/// FMI calling convention.
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    v: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    let f = "fmi3SetInt32";
    unsafe {
        set_values::<M, i32>(c, f, vr, n, v, n_values, |var, i| match var.kind {
            Kind::Integer => Ok(Value::Integer(i)),
            _ => Err(wrong_type(f, var, "Int32")),
        })
    }
}

/// `fmi3SetInt64`: the Enumeration variables (an item number; out of range is rejected).
///
/// # Safety
/// FMI calling convention.
pub unsafe fn set_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    v: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    let f = "fmi3SetInt64";
    unsafe {
        set_values::<M, i64>(c, f, vr, n, v, n_values, |var, i| match var.kind {
            Kind::Enumeration(e) => i32::try_from(i).map(Value::Integer).map_err(|_| {
                format!(
                    "{f}: {} = {i} rejected: {} has items 1..={}",
                    var.name,
                    e.name,
                    e.items.len()
                )
            }),
            _ => Err(wrong_type(f, var, "Int64")),
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    v: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    let f = "fmi3SetBoolean";
    unsafe {
        set_values::<M, u8>(c, f, vr, n, v, n_values, |var, b| match var.kind {
            Kind::Boolean => Ok(Value::Boolean(b != 0)),
            _ => Err(wrong_type(f, var, "Boolean")),
        })
    }
}

/// A getter of a type no variable of these FMUs has (Float32, the 8-, 16-bit and unsigned
/// integers, String, Binary): `fmi3Error` naming the variable; nothing for no variables.
///
/// # Safety
/// FMI calling convention.
pub unsafe fn get_none<M: Model>(
    c: fmi3Instance,
    f: &str,
    vr: *const fmi3ValueReference,
    n: usize,
    type_name: &str,
) -> fmi3Status {
    unsafe {
        with_indices::<M>(c, f, allowed::GET, vr, n, |vr| {
            calls::no_such_type::<M>(c, f, allowed::GET, vr, n, type_name)
        })
    }
}

/// A setter of a type no variable has: as [`get_none`].
///
/// # Safety
/// FMI calling convention.
pub unsafe fn set_none<M: Model>(
    c: fmi3Instance,
    f: &str,
    vr: *const fmi3ValueReference,
    n: usize,
    type_name: &str,
) -> fmi3Status {
    unsafe {
        with_indices::<M>(c, f, allowed::SET, vr, n, |vr| {
            calls::no_such_type::<M>(c, f, allowed::SET, vr, n, type_name)
        })
    }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    unsafe { calls::get_fmu_state::<M>(c, s, "fmi3GetFMUState") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
    unsafe { calls::set_fmu_state::<M>(c, s, "fmi3SetFMUState") }
}

/// # Safety
/// FMI calling convention. An instance already freed is detected (as in FMI 2.0).
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    unsafe { calls::free_fmu_state::<M>(c, s, "fmi3FreeFMUState") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    s: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    unsafe { calls::serialized_fmu_state_size::<M>(c, s, size, "fmi3SerializedFMUStateSize") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    s: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe { calls::serialize_fmu_state::<M>(c, s, bytes, size, "fmi3SerializeFMUState") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    s: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe { calls::deserialize_fmu_state::<M>(c, bytes, size, s, "fmi3DeserializeFMUState") }
}

/// # Safety
/// FMI calling convention.
pub unsafe fn get_output_derivatives<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    order: *const fmi3Int32,
    v: *mut f64,
    n_values: usize,
) -> fmi3Status {
    let f = "fmi3GetOutputDerivatives";
    if n_values != n {
        // Checked here (the shared body has no nValues); logged through the state check.
        return unsafe {
            with_instance::<M>(c, f, allowed::OUTPUT_DER, |_| {
                scalars(n, n_values, f).map(|()| FMI3_OK)
            })
        };
    }
    unsafe {
        with_indices::<M>(c, f, allowed::OUTPUT_DER, vr, n, |vr| {
            calls::get_output_derivatives::<M>(c, vr, n, order, v, f)
        })
    }
}

/// `fmi3DoStep`: a synchronous step of the model, the inputs held over it (FMI 3.0
/// Co-Simulation has no input derivatives). No events, no early return, never terminates:
/// `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn` false, `lastSuccessfulTime`
/// the FMU's time after the call (the end of the step, or its start when the step failed:
/// the model is then back there and the instance in the Error state, as in FMI 2.0).
///
/// # Safety
/// FMI calling convention.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut f64,
) -> fmi3Status {
    let f = "fmi3DoStep";
    // SAFETY: output arguments: null or valid (FMI calling convention).
    for flag in [event_handling_needed, terminate_simulation, early_return] {
        if let Some(b) = unsafe { flag.as_mut() } {
            *b = FMI3_FALSE;
        }
    }
    unsafe {
        with_instance_status::<M>(c, f, allowed::DO_STEP, |inst| {
            let result = inst.do_step(t, h, f);
            if let Some(last) = last_successful_time.as_mut() {
                *last = inst.time;
            }
            // Failed: the Error state, the model at the start of the step.
            match result {
                Ok(()) => FMI3_OK,
                Err(e) => calls::refuse(inst, e),
            }
        })
    }
}
