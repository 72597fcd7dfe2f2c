//! The FMI 3.0 side of the harness: [`Api3`] holds the FMI 3.0 functions as C function
//! pointers (the generic layer in process, [`Api3::of`], through `extern "C"` shims over
//! `suspension::fmi3::api`, exactly what `export_fmi3!` emits; or the symbols of a loaded
//! library, [`Api3::load`]), and [`Fmu3`] is one instance with the capturing logger of the
//! harness ([`Log`]) and thin methods over the calls. The variable tables, GUIDs and
//! default experiments are those of the FMI 2.0 side ([`Target`]): one model, two APIs.
//!
//! `fmi3LogMessageCallback` is not variadic, so the logger here needs none of the ABI
//! reasoning of the FMI 2.0 one.

use std::ffi::{CStr, CString, c_char, c_void};

use super::{Log, Target, call_for_each_model};
use suspension::fmi3::api;
pub use suspension::fmi3::ffi::*;
use suspension::model::{Causality, Kind, Model};

/// The FMI 3.0 value references of table indices `vrs` (the harness's numbering, that of
/// FMI 2.0): `index + 1`, wrapping, so that `u32::MAX` (a reference past every table in the
/// misuse tests) stays one: 0. On the stack, for the per-step calls.
pub fn refs(vrs: &[u32]) -> Refs {
    let mut r = Refs {
        stack: [0; 32],
        heap: Vec::new(),
        n: vrs.len(),
    };
    let map = |&i: &u32| i.wrapping_add(suspension::fmi3::value_reference(0));
    if vrs.len() <= r.stack.len() {
        for (d, s) in r.stack.iter_mut().zip(vrs) {
            *d = map(s);
        }
    } else {
        r.heap = vrs.iter().map(map).collect();
    }
    r
}

/// What [`refs`] returns.
pub struct Refs {
    stack: [u32; 32],
    heap: Vec<u32>,
    n: usize,
}

impl Refs {
    pub fn as_ptr(&self) -> *const u32 {
        if self.n <= self.stack.len() {
            self.stack.as_ptr()
        } else {
            self.heap.as_ptr()
        }
    }
}

macro_rules! fmi3_api {
    ($( $field:ident = $sym:literal ($($a:ident : $t:ty),*) $(-> $r:ty)? ; )*) => {
        /// The FMI 3.0 functions the harness calls, as C function pointers.
        #[derive(Clone, Copy)]
        pub struct Api3 {
            $( pub $field: unsafe extern "C" fn($($t),*) $(-> $r)?, )*
        }

        /// `extern "C"` shims over the generic layer (what `export_fmi3!` emits, unmangled).
        mod shim3 {
            use super::*;
            $(
                pub unsafe extern "C" fn $field<M: Model>($($a: $t),*) $(-> $r)? {
                    unsafe { api::$field::<M>($($a),*) }
                }
            )*
        }

        impl Api3 {
            /// The generic FMI 3.0 layer instantiated for `M` in this process.
            pub fn of<M: Model>() -> Api3 {
                Api3 { $( $field: shim3::$field::<M>, )* }
            }

            /// The exported symbols of a loaded FMI 3.0 library (which must outlive the `Api3`).
            ///
            /// # Safety
            /// `lib` is an FMI 3.0 library whose symbols have the standard signatures.
            pub unsafe fn load(lib: &libloading::Library) -> Result<Api3, libloading::Error> {
                Ok(Api3 { $( $field: unsafe {
                    *lib.get::<unsafe extern "C" fn($($t),*) $(-> $r)?>(concat!($sym, "\0").as_bytes())?
                }, )* })
            }
        }
    };
}

fmi3_api! {
    instantiate_co_simulation = "fmi3InstantiateCoSimulation" (name: fmi3String, token: fmi3String,
        res: fmi3String, visible: fmi3Boolean, logging: fmi3Boolean, event_mode: fmi3Boolean,
        early_return: fmi3Boolean, required: *const u32, n_required: usize,
        env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback,
        intermediate: fmi3IntermediateUpdateCallback) -> fmi3Instance;
    free_instance = "fmi3FreeInstance" (c: fmi3Instance);
    set_debug_logging = "fmi3SetDebugLogging" (c: fmi3Instance, on: fmi3Boolean, n: usize,
        cats: *const fmi3String) -> fmi3Status;
    enter_initialization_mode = "fmi3EnterInitializationMode" (c: fmi3Instance,
        tol_defined: fmi3Boolean, tol: f64, start: f64, stop_defined: fmi3Boolean, stop: f64) -> fmi3Status;
    exit_initialization_mode = "fmi3ExitInitializationMode" (c: fmi3Instance) -> fmi3Status;
    enter_step_mode = "fmi3EnterStepMode" (c: fmi3Instance) -> fmi3Status;
    terminate = "fmi3Terminate" (c: fmi3Instance) -> fmi3Status;
    reset = "fmi3Reset" (c: fmi3Instance) -> fmi3Status;
    get_float64 = "fmi3GetFloat64" (c: fmi3Instance, vr: *const u32, n: usize, v: *mut f64, nv: usize) -> fmi3Status;
    get_int32 = "fmi3GetInt32" (c: fmi3Instance, vr: *const u32, n: usize, v: *mut i32, nv: usize) -> fmi3Status;
    get_int64 = "fmi3GetInt64" (c: fmi3Instance, vr: *const u32, n: usize, v: *mut i64, nv: usize) -> fmi3Status;
    get_boolean = "fmi3GetBoolean" (c: fmi3Instance, vr: *const u32, n: usize, v: *mut u8, nv: usize) -> fmi3Status;
    set_float64 = "fmi3SetFloat64" (c: fmi3Instance, vr: *const u32, n: usize, v: *const f64, nv: usize) -> fmi3Status;
    set_int32 = "fmi3SetInt32" (c: fmi3Instance, vr: *const u32, n: usize, v: *const i32, nv: usize) -> fmi3Status;
    set_int64 = "fmi3SetInt64" (c: fmi3Instance, vr: *const u32, n: usize, v: *const i64, nv: usize) -> fmi3Status;
    set_boolean = "fmi3SetBoolean" (c: fmi3Instance, vr: *const u32, n: usize, v: *const u8, nv: usize) -> fmi3Status;
    get_fmu_state = "fmi3GetFMUState" (c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
    set_fmu_state = "fmi3SetFMUState" (c: fmi3Instance, s: fmi3FMUState) -> fmi3Status;
    free_fmu_state = "fmi3FreeFMUState" (c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
    serialized_fmu_state_size = "fmi3SerializedFMUStateSize" (c: fmi3Instance, s: fmi3FMUState,
        n: *mut usize) -> fmi3Status;
    serialize_fmu_state = "fmi3SerializeFMUState" (c: fmi3Instance, s: fmi3FMUState, b: *mut u8,
        n: usize) -> fmi3Status;
    deserialize_fmu_state = "fmi3DeserializeFMUState" (c: fmi3Instance, b: *const u8, n: usize,
        s: *mut fmi3FMUState) -> fmi3Status;
    get_output_derivatives = "fmi3GetOutputDerivatives" (c: fmi3Instance, vr: *const u32, n: usize,
        order: *const i32, v: *mut f64, nv: usize) -> fmi3Status;
    do_step = "fmi3DoStep" (c: fmi3Instance, t: f64, h: f64, no_prior: fmi3Boolean,
        event: *mut fmi3Boolean, terminate: *mut fmi3Boolean, early: *mut fmi3Boolean,
        last: *mut f64) -> fmi3Status;
}

unsafe extern "C" fn capture3(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: env is the `Log` given at instantiation; the message is NUL-terminated.
    let log = unsafe { &*(env as *const Log) };
    let text = unsafe { CStr::from_ptr(message as *const c_char) }
        .to_string_lossy()
        .into_owned();
    if let Ok(mut v) = log.0.lock() {
        v.push((status, text));
    }
}

/// What `fmi3DoStep` returned through its output arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    pub event_handling_needed: u8,
    pub terminate_simulation: u8,
    pub early_return: u8,
    pub last_successful_time: f64,
}

/// One FMI 3.0 Co-Simulation instance and its log; freed on drop.
pub struct Fmu3 {
    pub target: Target,
    pub api: Api3,
    pub c: fmi3Instance,
    pub log: Box<Log>,
}

/// `fmi3InstantiateCoSimulation` with the given token and flags, logging on (FMI 3.0 sends
/// no message at all otherwise, errors included): the instance (maybe null) and the log.
pub fn instantiate3(
    api: &Api3,
    token: &CStr,
    event_mode_used: bool,
    required: &[u32],
) -> (fmi3Instance, Box<Log>) {
    instantiate3_logging(api, token, event_mode_used, required, true)
}

/// [`instantiate3`] with `loggingOn` given.
pub fn instantiate3_logging(
    api: &Api3,
    token: &CStr,
    event_mode_used: bool,
    required: &[u32],
    logging_on: bool,
) -> (fmi3Instance, Box<Log>) {
    let log = Box::<Log>::default();
    let c = unsafe {
        (api.instantiate_co_simulation)(
            c"instance".as_ptr(),
            token.as_ptr(),
            c"/tmp/".as_ptr(),
            FMI3_FALSE,
            logging_on as u8,
            event_mode_used as u8,
            FMI3_FALSE,
            required.as_ptr(),
            required.len(),
            &*log as *const Log as *mut c_void,
            Some(capture3),
            None,
        )
    };
    (c, log)
}

impl Fmu3 {
    /// A Co-Simulation instance of `target` through `api`, with its GUID as the token and
    /// logging on.
    pub fn new(target: Target, api: Api3) -> Fmu3 {
        Fmu3::with_logging(target, api, true)
    }

    /// [`Fmu3::new`] with `loggingOn` given.
    pub fn with_logging(target: Target, api: Api3, logging_on: bool) -> Fmu3 {
        let token = CString::new((target.guid)()).unwrap();
        let (c, log) = instantiate3_logging(&api, &token, false, &[], logging_on);
        assert!(
            !c.is_null(),
            "fmi3InstantiateCoSimulation failed: {:?}",
            log.0.lock().unwrap()
        );
        Fmu3 {
            target,
            api,
            c,
            log,
        }
    }

    /// An instance of model `M` in process.
    pub fn of<M: Model>() -> Fmu3 {
        Fmu3::new(Target::of::<M>(), Api3::of::<M>())
    }

    /// The independent variable `time` in the harness's numbering (the table index one past
    /// the variables; the C calls get [`suspension::fmi3::time_value_reference`]).
    pub fn time_vr(&self) -> u32 {
        suspension::fmi3::time_index(self.target.vars)
    }

    pub fn messages(&self) -> Vec<(fmi3Status, String)> {
        self.log.0.lock().unwrap().clone()
    }
    /// The last error message; fails the test if there is none.
    pub fn last_error(&self) -> String {
        self.messages()
            .into_iter()
            .rev()
            .find(|(s, _)| *s == FMI3_ERROR)
            .map(|(_, m)| m)
            .unwrap_or_else(|| panic!("no error logged: {:?}", self.messages()))
    }

    /// `fmi3SetDebugLogging(on)` for every category.
    pub fn logging(&self, on: bool) -> fmi3Status {
        unsafe { (self.api.set_debug_logging)(self.c, on as u8, 0, std::ptr::null()) }
    }
    /// `fmi3EnterInitializationMode` with the tolerance, start and stop time given.
    pub fn enter_init_with(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        let (td, tol) = (tol.is_some() as u8, tol.unwrap_or(0.0));
        let (sd, stop) = (stop.is_some() as u8, stop.unwrap_or(0.0));
        unsafe { (self.api.enter_initialization_mode)(self.c, td, tol, start, sd, stop) }
    }
    pub fn enter_init(&self) -> fmi3Status {
        self.enter_init_with(None, 0.0, None)
    }
    pub fn exit_init(&self) -> fmi3Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    /// Enter (t = 0) and exit initialization; asserts success (Step Mode).
    pub fn initialize(&self) {
        assert_eq!(self.enter_init(), FMI3_OK, "{:?}", self.messages());
        assert_eq!(self.exit_init(), FMI3_OK, "{:?}", self.messages());
    }
    pub fn terminate(&self) -> fmi3Status {
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn reset(&self) -> fmi3Status {
        unsafe { (self.api.reset)(self.c) }
    }
    /// `fmi3DoStep` and its output arguments.
    pub fn step_outcome(&self, t: f64, h: f64) -> (fmi3Status, StepOutcome) {
        let mut o = StepOutcome {
            event_handling_needed: 7,
            terminate_simulation: 7,
            early_return: 7,
            last_successful_time: f64::NAN,
        };
        let s = unsafe {
            (self.api.do_step)(
                self.c,
                t,
                h,
                FMI3_TRUE,
                &mut o.event_handling_needed,
                &mut o.terminate_simulation,
                &mut o.early_return,
                &mut o.last_successful_time,
            )
        };
        (s, o)
    }
    pub fn step(&self, t: f64, h: f64) -> fmi3Status {
        self.step_outcome(t, h).0
    }

    pub fn set_float64s(&self, vrs: &[u32], x: &[f64]) -> fmi3Status {
        assert_eq!(vrs.len(), x.len());
        unsafe {
            (self.api.set_float64)(self.c, refs(vrs).as_ptr(), vrs.len(), x.as_ptr(), x.len())
        }
    }
    pub fn set_int32s(&self, vrs: &[u32], x: &[i32]) -> fmi3Status {
        unsafe { (self.api.set_int32)(self.c, refs(vrs).as_ptr(), vrs.len(), x.as_ptr(), x.len()) }
    }
    pub fn set_int64s(&self, vrs: &[u32], x: &[i64]) -> fmi3Status {
        unsafe { (self.api.set_int64)(self.c, refs(vrs).as_ptr(), vrs.len(), x.as_ptr(), x.len()) }
    }
    pub fn set_booleans(&self, vrs: &[u32], x: &[u8]) -> fmi3Status {
        unsafe {
            (self.api.set_boolean)(self.c, refs(vrs).as_ptr(), vrs.len(), x.as_ptr(), x.len())
        }
    }
    pub fn get_float64s(&self, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
        let mut x = vec![f64::NAN; vrs.len()];
        let s = self.get_float64s_into(vrs, &mut x);
        (s, x)
    }
    /// `fmi3GetFloat64` into `x` (no allocation: for per-step calls).
    pub fn get_float64s_into(&self, vrs: &[u32], x: &mut [f64]) -> fmi3Status {
        unsafe {
            (self.api.get_float64)(
                self.c,
                refs(vrs).as_ptr(),
                vrs.len(),
                x.as_mut_ptr(),
                x.len(),
            )
        }
    }
    /// Float64 variable `r`; asserts the call succeeds.
    pub fn float64(&self, r: u32) -> f64 {
        let (s, x) = self.get_float64s(&[r]);
        assert_eq!(s, FMI3_OK, "fmi3GetFloat64({r}): {:?}", self.messages());
        x[0]
    }
    pub fn get_int32s(&self, vrs: &[u32]) -> (fmi3Status, Vec<i32>) {
        let mut x = vec![i32::MIN; vrs.len()];
        let s = unsafe {
            (self.api.get_int32)(
                self.c,
                refs(vrs).as_ptr(),
                vrs.len(),
                x.as_mut_ptr(),
                x.len(),
            )
        };
        (s, x)
    }
    pub fn get_int64s(&self, vrs: &[u32]) -> (fmi3Status, Vec<i64>) {
        let mut x = vec![i64::MIN; vrs.len()];
        let s = unsafe {
            (self.api.get_int64)(
                self.c,
                refs(vrs).as_ptr(),
                vrs.len(),
                x.as_mut_ptr(),
                x.len(),
            )
        };
        (s, x)
    }
    pub fn get_booleans(&self, vrs: &[u32]) -> (fmi3Status, Vec<u8>) {
        let mut x = vec![7u8; vrs.len()];
        let s = unsafe {
            (self.api.get_boolean)(
                self.c,
                refs(vrs).as_ptr(),
                vrs.len(),
                x.as_mut_ptr(),
                x.len(),
            )
        };
        (s, x)
    }
    pub fn output_derivatives(&self, vrs: &[u32], order: &[i32]) -> (fmi3Status, Vec<f64>) {
        assert_eq!(vrs.len(), order.len());
        let mut x = vec![f64::NAN; vrs.len()];
        let s = unsafe {
            (self.api.get_output_derivatives)(
                self.c,
                refs(vrs).as_ptr(),
                vrs.len(),
                order.as_ptr(),
                x.as_mut_ptr(),
                x.len(),
            )
        };
        (s, x)
    }

    /// `fmi3GetFMUState` into a new state (null if it failed).
    pub fn try_get_state(&self) -> (fmi3Status, fmi3FMUState) {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        let st = unsafe { (self.api.get_fmu_state)(self.c, &mut s) };
        (st, s)
    }
    /// `fmi3GetFMUState` into a new state; asserts success.
    pub fn get_state(&self) -> fmi3FMUState {
        let (st, s) = self.try_get_state();
        assert_eq!(st, FMI3_OK, "{:?}", self.messages());
        s
    }
    /// `fmi3GetFMUState` updating `s` in place.
    pub fn update_state(&self, s: &mut fmi3FMUState) -> fmi3Status {
        unsafe { (self.api.get_fmu_state)(self.c, s) }
    }
    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn try_free_state(&self, s: &mut fmi3FMUState) -> fmi3Status {
        unsafe { (self.api.free_fmu_state)(self.c, s) }
    }
    /// `fmi3FreeFMUState`; asserts success.
    pub fn free_state(&self, mut s: fmi3FMUState) {
        assert_eq!(
            self.try_free_state(&mut s),
            FMI3_OK,
            "{:?}",
            self.messages()
        );
        assert!(s.is_null());
    }
    /// `fmi3SerializedFMUStateSize` and `fmi3SerializeFMUState`.
    pub fn try_serialize(&self, s: fmi3FMUState) -> (fmi3Status, Vec<u8>) {
        let mut n = 0usize;
        let st = unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut n) };
        if st != FMI3_OK {
            return (st, Vec::new());
        }
        let mut buf = vec![0u8; n];
        let st = unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr(), n) };
        (st, buf)
    }
    /// `fmi3DeserializeFMUState` into a new state (null if it failed).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi3Status, fmi3FMUState) {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        let st = unsafe {
            (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        };
        (st, s)
    }
    /// The current FMU state serialized: get, serialize, free.
    pub fn fingerprint(&self) -> Vec<u8> {
        let s = self.get_state();
        let (st, b) = self.try_serialize(s);
        assert_eq!(st, FMI3_OK, "{:?}", self.messages());
        self.free_state(s);
        b
    }

    /// Everything a master can read, as `(what, status, bits)`: every variable through the
    /// getter of its FMI 3.0 type, `time`, the first and second derivative of every Real
    /// output. Bits are 0 where the call failed.
    pub fn observe(&self) -> Vec<(String, fmi3Status, u64)> {
        let mut out = Vec::new();
        // A refused call (an order-2 derivative, a variable that cannot be evaluated) puts
        // the instance in the Error state: each is followed by a restore of the state the
        // observation started from, so that the observation changes nothing.
        let start = self.get_state();
        let restore = |st: i32| {
            if st == FMI3_ERROR {
                assert_eq!(self.set_state(start), FMI3_OK, "{:?}", self.messages());
            }
        };
        for v in self.target.vars {
            let (s, bits) = match v.kind {
                Kind::Real => {
                    let (s, x) = self.get_float64s(&[v.vr]);
                    restore(s);
                    (s, x[0].to_bits())
                }
                Kind::Boolean => {
                    let (s, x) = self.get_booleans(&[v.vr]);
                    restore(s);
                    (s, x[0] as u64)
                }
                Kind::Integer => {
                    let (s, x) = self.get_int32s(&[v.vr]);
                    restore(s);
                    (s, x[0] as u64)
                }
                Kind::Enumeration(_) => {
                    let (s, x) = self.get_int64s(&[v.vr]);
                    restore(s);
                    (s, x[0] as u64)
                }
            };
            out.push((v.name.to_string(), s, if s == FMI3_OK { bits } else { 0 }));
            if v.causality == Causality::Output && v.kind == Kind::Real {
                for order in [1, 2] {
                    let (s, d) = self.output_derivatives(&[v.vr], &[order]);
                    restore(s);
                    let bits = if s == FMI3_OK { d[0].to_bits() } else { 0 };
                    out.push((format!("d{order}({})", v.name), s, bits));
                }
            }
        }
        let (s, t) = self.get_float64s(&[self.time_vr()]);
        restore(s);
        out.push((
            "time".into(),
            s,
            if s == FMI3_OK { t[0].to_bits() } else { 0 },
        ));
        self.free_state(start);
        out
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// Every FMU of the product through the FMI 3.0 layer in process, in the order of
/// [`super::every_fmu`].
pub fn every_fmu3() -> Vec<(Target, Api3)> {
    suspension::for_every_fmu!(call_for_each_model pair)
}

fn pair<M: Model>() -> (Target, Api3) {
    (Target::of::<M>(), Api3::of::<M>())
}
