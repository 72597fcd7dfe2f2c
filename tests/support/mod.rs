//! The C-API test harness of the project: one way to drive an FMU through the FMI 2.0
//! functions (and, in [`fmi3`], through the FMI 3.0 ones), shared by the integration tests (`mod support;`), by the memcheck driver
//! `examples/fmi2_memcheck.rs` (`#[path]`), which runs the same calls on the built shared
//! libraries, and by the benchmarks that drive an FMU through its C API (`benches/fmu_step.rs`,
//! `benches/tunable_damper.rs`, `benches/hydropneumatic.rs`, `#[path]`).
//!
//! [`Api`] holds the FMI 2.0 functions as C function pointers, either the generic layer
//! instantiated in this process for a model ([`Api::of`], through `extern "C"` shims over
//! `suspension::fmi2::api`, exactly what the `export_fmi2!` symbols are) or the symbols of a
//! loaded FMU library ([`Api::load`]). [`Fmu`] is one instance with a logger that captures
//! its messages, and thin methods over the calls.
//!
//! The logger. `fmi2CallbackLogger` is C-variadic and stable Rust cannot define a variadic
//! function. The layer always calls it as `logger(env, name, status, category, "%s", text)`
//! (see `Instance::log`), i.e. with exactly one `char*` after the format. Under the x86-64
//! System V and the Linux AArch64 (AAPCS64) calling conventions, variadic arguments of
//! integer/pointer class are passed exactly like a further fixed argument (the 6th integer
//! register; on x86-64 the caller also sets `%al`, which a non-variadic callee ignores), so a
//! non-variadic 6-argument function transmuted to the variadic type reads the text correctly.
//! This is test-only code and the FMUs are built for linux64 only; other targets get a
//! compile error rather than undefined behaviour. (The alternative, a C logger compiled with
//! `cc` in a build script, needs an extra crate and a C compiler for no gain on these
//! targets.) The callback checks the format is `"%s"` and records a marker otherwise.
#![allow(dead_code)]
#[cfg(not(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
)))]
compile_error!(
    "tests/support reads the variadic logger argument as a fixed one: Linux x86-64/AArch64 only"
);

use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

pub mod fmi3;

use suspension::components::{self, FmuEntry};
use suspension::fmi2::api;
pub use suspension::fmi2::ffi::*;
use suspension::model::{Causality, Kind, Model, Var, VarStore};

macro_rules! fmi2_api {
    ($( $field:ident = $sym:literal ($($a:ident : $t:ty),*) $(-> $r:ty)? ; )*) => {
        /// The FMI 2.0 functions the harness calls, as C function pointers.
        #[derive(Clone, Copy)]
        pub struct Api {
            $( pub $field: unsafe extern "C" fn($($t),*) $(-> $r)?, )*
        }

        /// `extern "C"` shims over the generic layer (what `export_fmi2!` emits, unmangled).
        mod shim {
            use super::*;
            $(
                pub unsafe extern "C" fn $field<M: Model>($($a: $t),*) $(-> $r)? {
                    unsafe { api::$field::<M>($($a),*) }
                }
            )*
        }

        impl Api {
            /// The generic layer instantiated for `M` in this process.
            pub fn of<M: Model>() -> Api {
                Api { $( $field: shim::$field::<M>, )* }
            }

            /// The exported symbols of a loaded FMU library (which must outlive the `Api`).
            ///
            /// # Safety
            /// `lib` is an FMI 2.0 library whose symbols have the standard signatures.
            pub unsafe fn load(lib: &libloading::Library) -> Result<Api, libloading::Error> {
                Ok(Api { $( $field: unsafe {
                    *lib.get::<unsafe extern "C" fn($($t),*) $(-> $r)?>(concat!($sym, "\0").as_bytes())?
                }, )* })
            }
        }
    };
}

fmi2_api! {
    instantiate = "fmi2Instantiate" (name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String,
        cb: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging: fmi2Boolean) -> fmi2Component;
    free_instance = "fmi2FreeInstance" (c: fmi2Component);
    set_debug_logging = "fmi2SetDebugLogging" (c: fmi2Component, on: fmi2Boolean, n: usize,
        cats: *const fmi2String) -> fmi2Status;
    setup_experiment = "fmi2SetupExperiment" (c: fmi2Component, tol_defined: fmi2Boolean, tol: f64,
        start: f64, stop_defined: fmi2Boolean, stop: f64) -> fmi2Status;
    enter_initialization_mode = "fmi2EnterInitializationMode" (c: fmi2Component) -> fmi2Status;
    exit_initialization_mode = "fmi2ExitInitializationMode" (c: fmi2Component) -> fmi2Status;
    terminate = "fmi2Terminate" (c: fmi2Component) -> fmi2Status;
    reset = "fmi2Reset" (c: fmi2Component) -> fmi2Status;
    get_real = "fmi2GetReal" (c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> fmi2Status;
    get_integer = "fmi2GetInteger" (c: fmi2Component, vr: *const u32, n: usize, v: *mut i32) -> fmi2Status;
    get_boolean = "fmi2GetBoolean" (c: fmi2Component, vr: *const u32, n: usize, v: *mut i32) -> fmi2Status;
    set_real = "fmi2SetReal" (c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> fmi2Status;
    set_integer = "fmi2SetInteger" (c: fmi2Component, vr: *const u32, n: usize, v: *const i32) -> fmi2Status;
    set_boolean = "fmi2SetBoolean" (c: fmi2Component, vr: *const u32, n: usize, v: *const i32) -> fmi2Status;
    get_fmu_state = "fmi2GetFMUstate" (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    set_fmu_state = "fmi2SetFMUstate" (c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;
    free_fmu_state = "fmi2FreeFMUstate" (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize" (c: fmi2Component, s: fmi2FMUstate,
        n: *mut usize) -> fmi2Status;
    serialize_fmu_state = "fmi2SerializeFMUstate" (c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte,
        n: usize) -> fmi2Status;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate" (c: fmi2Component, b: *const fmi2Byte, n: usize,
        s: *mut fmi2FMUstate) -> fmi2Status;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives" (c: fmi2Component, vr: *const u32,
        n: usize, order: *const i32, v: *const f64) -> fmi2Status;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives" (c: fmi2Component, vr: *const u32,
        n: usize, order: *const i32, v: *mut f64) -> fmi2Status;
    do_step = "fmi2DoStep" (c: fmi2Component, t: f64, h: f64, no_prior: fmi2Boolean) -> fmi2Status;
    cancel_step = "fmi2CancelStep" (c: fmi2Component) -> fmi2Status;
    get_status = "fmi2GetStatus" (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status;
    get_real_status = "fmi2GetRealStatus" (c: fmi2Component, k: fmi2StatusKind, v: *mut f64) -> fmi2Status;
    get_boolean_status = "fmi2GetBooleanStatus" (c: fmi2Component, k: fmi2StatusKind,
        v: *mut fmi2Boolean) -> fmi2Status;
}

/// Which FMU a [`Fmu`] instantiates: its functions and what its model description says.
#[derive(Clone, Copy)]
pub struct Target {
    pub api: Api,
    pub identifier: &'static str,
    pub vars: &'static [Var],
    pub guid: fn() -> String,
    /// Step size of the default experiment.
    pub step: f64,
}

impl Target {
    /// The FMU of model `M`, in process.
    pub fn of<M: Model>() -> Target {
        Target::new(Api::of::<M>(), entry(M::INFO.identifier))
    }

    /// The FMU described by `entry` with the functions `api` (e.g. from [`Api::load`]).
    pub fn new(api: Api, entry: &'static FmuEntry) -> Target {
        Target {
            api,
            identifier: entry.identifier,
            vars: (entry.vars)(),
            guid: entry.guid,
            step: entry.default_experiment.2,
        }
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.vars.iter().find(|v| v.name == name).expect(name).vr
    }

    /// The variables with this causality and kind.
    pub fn vrs(&self, causality: Causality, real: bool) -> Vec<u32> {
        self.vars
            .iter()
            .filter(|v| v.causality == causality && (v.kind == Kind::Real) == real)
            .map(|v| v.vr)
            .collect()
    }
}

/// The entry of `components::FMUS` of an identifier.
pub fn entry(identifier: &str) -> &'static FmuEntry {
    components::FMUS
        .iter()
        .find(|e| e.identifier == identifier)
        .unwrap_or_else(|| panic!("{identifier} is not in components::FMUS"))
}

/// Every FMU of the product, in process (the order of `components::FMUS`).
pub fn every_fmu() -> Vec<Target> {
    fn target<M: Model>() -> Target {
        Target::of::<M>()
    }
    suspension::for_every_fmu!(call_for_each_model target)
}

/// `vec![$f::<M>() for every model type M]` in the order of `components::FMUS`, as the
/// callback of `suspension::for_every_fmu!(call_for_each_model $f)`: the harness's model
/// types (FMI 2.0 and 3.0 sides) from the one list of FMUs.
macro_rules! call_for_each_model {
    ($f:ident ; $($M:path: $dir:ident),* $(,)?) => {
        vec![$($f::<$M>()),*]
    };
}
use call_for_each_model;

/// Messages `(status, text)` captured for one instance.
#[derive(Default)]
pub struct Log(pub Mutex<Vec<(fmi2Status, String)>>);

unsafe extern "C" fn capture(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: env is the `Log` passed in the callbacks; the strings are NUL-terminated.
    let log = unsafe { &*(env as *const Log) };
    let text = unsafe {
        if CStr::from_ptr(format).to_bytes() != b"%s" {
            "<logger called with a format other than %s>".to_string()
        } else {
            CStr::from_ptr(arg).to_string_lossy().into_owned()
        }
    };
    if let Ok(mut v) = log.0.lock() {
        v.push((status, text));
    }
}

type Fixed6 = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// Callbacks whose logger appends to `log`.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: see the module documentation (same ABI for the one variadic char* argument).
    let logger = unsafe { std::mem::transmute::<Fixed6, _>(capture as Fixed6) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

/// One instance and its log; freed on drop.
pub struct Fmu {
    pub target: Target,
    pub api: Api,
    pub c: fmi2Component,
    pub log: Box<Log>,
}

/// `fmi2Instantiate` of `target` with the given GUID and type: the component (maybe null)
/// and the log.
pub fn instantiate(target: &Target, guid: &CStr, ty: fmi2Type) -> (fmi2Component, Box<Log>) {
    let log = Box::<Log>::default();
    let cb = callbacks(&log);
    let c = unsafe {
        (target.api.instantiate)(
            c"instance".as_ptr(),
            ty,
            guid.as_ptr(),
            c"file:///tmp".as_ptr(),
            &cb,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    (c, log)
}

impl Fmu {
    /// A Co-Simulation instance of `target` with its own GUID (Instantiated).
    pub fn new(target: Target) -> Fmu {
        let guid = CString::new((target.guid)()).unwrap();
        let (c, log) = instantiate(&target, &guid, FMI2_CO_SIMULATION);
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed: {:?}",
            log.0.lock().unwrap()
        );
        Fmu {
            target,
            api: target.api,
            c,
            log,
        }
    }

    /// An instance of model `M` in process.
    pub fn of<M: Model>() -> Fmu {
        Fmu::new(Target::of::<M>())
    }

    /// `fmi2SetDebugLogging(on)` for every category.
    pub fn logging(&self, on: bool) -> fmi2Status {
        unsafe { (self.api.set_debug_logging)(self.c, on as i32, 0, std::ptr::null()) }
    }

    pub fn messages(&self) -> Vec<(fmi2Status, String)> {
        self.log.0.lock().unwrap().clone()
    }

    /// The last message with `status`, if any.
    pub fn last(&self, status: fmi2Status) -> Option<String> {
        self.messages()
            .into_iter()
            .rev()
            .find(|(s, _)| *s == status)
            .map(|(_, m)| m)
    }

    /// The last error message; fails the test if there is none.
    pub fn last_error(&self) -> String {
        self.last(FMI2_ERROR)
            .unwrap_or_else(|| panic!("no error logged: {:?}", self.messages()))
    }

    pub fn setup(&self) -> fmi2Status {
        self.setup_at(0.0, None)
    }
    pub fn setup_at(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        self.setup_experiment(None, start, stop)
    }
    /// `fmi2SetupExperiment` with the tolerance, start and stop time given.
    pub fn setup_experiment(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        let (tol_defined, tol) = (tol.is_some() as i32, tol.unwrap_or(0.0));
        let (defined, stop) = (stop.is_some() as i32, stop.unwrap_or(0.0));
        unsafe { (self.api.setup_experiment)(self.c, tol_defined, tol, start, defined, stop) }
    }
    pub fn enter_init(&self) -> fmi2Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit_init(&self) -> fmi2Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    /// Setup at t = 0, enter and exit initialization; asserts success (StepComplete).
    pub fn initialize(&self) {
        assert_eq!(self.setup(), FMI2_OK, "{:?}", self.messages());
        assert_eq!(self.enter_init(), FMI2_OK, "{:?}", self.messages());
        assert_eq!(self.exit_init(), FMI2_OK, "{:?}", self.messages());
    }
    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api.do_step)(self.c, t, h, FMI2_TRUE) }
    }
    pub fn cancel_step(&self) -> fmi2Status {
        unsafe { (self.api.cancel_step)(self.c) }
    }

    pub fn set_reals(&self, vrs: &[u32], x: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), x.len());
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), x.as_ptr()) }
    }
    pub fn set_real(&self, r: u32, x: f64) -> fmi2Status {
        self.set_reals(&[r], &[x])
    }
    pub fn set_integers(&self, vrs: &[u32], x: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), x.len());
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), x.as_ptr()) }
    }
    pub fn set_booleans(&self, vrs: &[u32], x: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), x.len());
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), x.as_ptr()) }
    }
    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut x = vec![f64::NAN; vrs.len()];
        let s = self.get_reals_into(vrs, &mut x);
        (s, x)
    }
    /// `fmi2GetReal` into `x` (no allocation: for the benchmarks' per-step calls).
    pub fn get_reals_into(&self, vrs: &[u32], x: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), x.len());
        unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) }
    }
    pub fn get_real(&self, r: u32) -> (fmi2Status, f64) {
        let mut x = [f64::NAN];
        let s = self.get_reals_into(&[r], &mut x);
        (s, x[0])
    }
    /// Real variables `vrs`; asserts the call succeeds.
    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let (s, x) = self.get_reals(vrs);
        assert_eq!(s, FMI2_OK, "fmi2GetReal({vrs:?}): {:?}", self.messages());
        x
    }
    /// Real variable `r`; asserts the call succeeds.
    pub fn real(&self, r: u32) -> f64 {
        let (s, x) = self.get_real(r);
        assert_eq!(s, FMI2_OK, "fmi2GetReal({r}): {:?}", self.messages());
        x
    }
    pub fn get_integers(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut x = vec![i32::MIN; vrs.len()];
        let s = unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
        (s, x)
    }
    pub fn get_booleans(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut x = vec![i32::MIN; vrs.len()];
        let s = unsafe { (self.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
        (s, x)
    }
    pub fn set_input_derivatives(&self, vrs: &[u32], order: &[i32], d: &[f64]) -> fmi2Status {
        assert!(vrs.len() == order.len() && vrs.len() == d.len());
        unsafe {
            (self.api.set_real_input_derivatives)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                order.as_ptr(),
                d.as_ptr(),
            )
        }
    }
    /// First derivatives `d` of the Real inputs `vrs`.
    pub fn set_rates(&self, vrs: &[u32], d: &[f64]) -> fmi2Status {
        self.set_input_derivatives(vrs, &vec![1; vrs.len()], d)
    }
    pub fn set_input_derivative(&self, r: u32, order: i32, d: f64) -> fmi2Status {
        self.set_input_derivatives(&[r], &[order], &[d])
    }
    pub fn output_derivatives(&self, vrs: &[u32], order: &[i32]) -> (fmi2Status, Vec<f64>) {
        assert_eq!(vrs.len(), order.len());
        let mut x = vec![f64::NAN; vrs.len()];
        let s = unsafe {
            (self.api.get_real_output_derivatives)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                order.as_ptr(),
                x.as_mut_ptr(),
            )
        };
        (s, x)
    }
    pub fn output_derivative(&self, r: u32, order: i32) -> (fmi2Status, f64) {
        let (s, x) = self.output_derivatives(&[r], &[order]);
        (s, x[0])
    }
    pub fn get_status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut v = -1;
        let s = unsafe { (self.api.get_status)(self.c, kind, &mut v) };
        (s, v)
    }
    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let s = unsafe { (self.api.get_real_status)(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        (s, t)
    }
    pub fn terminated(&self) -> (fmi2Status, fmi2Boolean) {
        let mut b = -1;
        let s = unsafe { (self.api.get_boolean_status)(self.c, FMI2_TERMINATED, &mut b) };
        (s, b)
    }

    /// `fmi2GetFMUstate` into a new state (null if it failed).
    pub fn try_get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { (self.api.get_fmu_state)(self.c, &mut s) };
        (st, s)
    }
    /// `fmi2GetFMUstate` into a new state; asserts success.
    pub fn get_state(&self) -> fmi2FMUstate {
        let (st, s) = self.try_get_state();
        assert_eq!(st, FMI2_OK, "{:?}", self.messages());
        s
    }
    /// `fmi2GetFMUstate` updating `s` in place.
    pub fn update_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.get_fmu_state)(self.c, s) }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    /// `fmi2FreeFMUstate`: the status; `s` is null afterwards if it was freed.
    pub fn try_free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.free_fmu_state)(self.c, s) }
    }
    /// `fmi2FreeFMUstate`; asserts success.
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(
            self.try_free_state(&mut s),
            FMI2_OK,
            "{:?}",
            self.messages()
        );
        assert!(s.is_null());
    }
    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub fn try_serialize(&self, s: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut n = 0usize;
        let st = unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut n) };
        if st != FMI2_OK {
            return (st, Vec::new());
        }
        let mut buf = vec![0u8; n];
        let st = unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), n) };
        (st, buf)
    }
    /// The serialized state `s`; asserts success.
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let (st, b) = self.try_serialize(s);
        assert_eq!(st, FMI2_OK, "{:?}", self.messages());
        b
    }
    /// `fmi2DeSerializeFMUstate` into a new state (null if it failed).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe {
            (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        (st, s)
    }
    /// The current FMU state serialized (a fingerprint of everything that determines the
    /// future): get, serialize, free.
    pub fn fingerprint(&self) -> Vec<u8> {
        let s = self.get_state();
        let b = self.serialize(s);
        self.free_state(s);
        b
    }

    /// Everything a master can read, as `(what, status, bits)`: every variable through its
    /// getter, the first and second derivative of every Real output, the Real and Boolean
    /// status. Bits are 0 where the call failed.
    pub fn observe(&self) -> Vec<(String, fmi2Status, u64)> {
        let mut out = Vec::new();
        // A refused call (an order-2 derivative, a variable that cannot be evaluated) puts
        // the instance in the Error state: each is followed by a restore of the state the
        // observation started from, so that the observation changes nothing.
        let start = self.get_state();
        let restore = |st: i32| {
            if st == FMI2_ERROR {
                assert_eq!(self.set_state(start), FMI2_OK, "{:?}", self.messages());
            }
        };
        for v in self.target.vars {
            let (s, bits) = match v.kind {
                Kind::Real => {
                    let (s, x) = self.get_real(v.vr);
                    restore(s);
                    (s, x.to_bits())
                }
                Kind::Boolean => {
                    let (s, x) = self.get_booleans(&[v.vr]);
                    restore(s);
                    (s, x[0] as u64)
                }
                Kind::Integer | Kind::Enumeration(_) => {
                    let (s, x) = self.get_integers(&[v.vr]);
                    restore(s);
                    (s, x[0] as u64)
                }
            };
            out.push((v.name.to_string(), s, if s == FMI2_OK { bits } else { 0 }));
            if v.causality == Causality::Output && v.kind == Kind::Real {
                for order in [1, 2] {
                    let (s, d) = self.output_derivative(v.vr, order);
                    restore(s);
                    let bits = if s == FMI2_OK { d.to_bits() } else { 0 };
                    out.push((format!("d{order}({})", v.name), s, bits));
                }
            }
        }
        let (s, t) = self.last_successful_time();
        restore(s);
        out.push(("lastSuccessfulTime".into(), s, t.to_bits()));
        let (s, b) = self.terminated();
        restore(s);
        out.push(("terminated".into(), s, b as u64));
        self.free_state(start);
        out
    }

    /// Step `k` of a deterministic drive from t = k h: every Real input set to a small value
    /// with a derivative (different per input and step), then `fmi2DoStep(k h, h)`. The
    /// statuses of the three calls.
    pub fn drive(&self, k: usize, h: f64) -> [fmi2Status; 3] {
        let inputs = self.target.vrs(Causality::Input, true);
        let phase = |r: u32| 0.7 * k as f64 + 1.3 * r as f64;
        let u: Vec<f64> = inputs.iter().map(|&r| 1e-3 * phase(r).sin()).collect();
        let du: Vec<f64> = inputs.iter().map(|&r| 2e-2 * phase(r).cos()).collect();
        [
            self.set_reals(&inputs, &u),
            self.set_input_derivatives(&inputs, &vec![1; inputs.len()], &du),
            self.step(k as f64 * h, h),
        ]
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// A fingerprint (a serialized FMU state) without its machine state: the header (magic,
/// format version, GUID), the checksum and the first byte of the body, which is the machine
/// state (`Snapshot::state`, the first field, one postcard byte). What a refused call must
/// leave unchanged: everything but the machine state, which it sets to Error.
pub fn without_machine_state(fingerprint: &[u8]) -> &[u8] {
    let glen = u32::from_le_bytes(fingerprint[12..16].try_into().unwrap()) as usize;
    &fingerprint[16 + glen + 8 + 1..]
}

/// The states of FMI 2.0 Co-Simulation, named as in the layer. `fmi2DoStep` never returns
/// `fmi2Pending` here, so "step in progress" and "step canceled" are never entered.
pub use suspension::fmi2::MachineState as CsState;

/// The FMI 2.0 functions of [`allows`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    /// fmi2GetReal/Integer/Boolean/String
    Get,
    /// fmi2SetReal/Integer/Boolean/String
    Set,
    /// fmi2Get/Set/FreeFMUstate, fmi2SerializedFMUstateSize, fmi2(De)SerializeFMUstate
    FmuState,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    /// fmi2GetStatus, fmi2Get{Real,Integer,Boolean,String}Status
    GetStatus,
}

/// Whether the standard allows `call` in `state`: the table of the functions callable in
/// each state of FMI 2.0 Co-Simulation (section 4.2.4), written out independently of the
/// layer's masks. `fmi2CancelStep` (legal only in "step in progress") is legal nowhere.
pub fn allows(state: CsState, call: Call) -> bool {
    use CsState::*;
    if state == Fatal {
        return false;
    }
    match call {
        Call::SetDebugLogging | Call::Reset | Call::FmuState => true,
        Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
        Call::ExitInitializationMode => state == InitializationMode,
        Call::Terminate => matches!(state, StepComplete | StepFailed),
        Call::Get => state != Instantiated,
        Call::Set | Call::SetRealInputDerivatives => {
            matches!(state, Instantiated | InitializationMode | StepComplete)
        }
        Call::GetRealOutputDerivatives => {
            matches!(state, StepComplete | StepFailed | Terminated | Error)
        }
        Call::DoStep => state == StepComplete,
        Call::CancelStep => false,
        Call::GetStatus => matches!(state, StepComplete | StepFailed | Terminated),
    }
}

/// `VarStore::vars()` of `M` (for tests that know the model type).
pub fn vars_of<M: Model>() -> &'static [Var] {
    M::Vars::vars()
}
