//! The generic FMI 2.0 Co-Simulation layer driven in-process through
//! `suspension::fmi2::api::*::<TireRoad>`, with a logger callback that captures messages.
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
#[cfg(not(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
)))]
compile_error!(
    "tests/fmi2_layer.rs reads the variadic logger argument as a fixed one: Linux x86-64/AArch64 only"
);

use std::f64::consts::TAU;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

use proptest::prelude::*;
use suspension::components::TireRoad;
use suspension::components::tire_road::vr;
use suspension::fmi2::api;
use suspension::fmi2::ffi::*;

type M = TireRoad;

/// Messages `(status, text)` captured for one instance.
#[derive(Default)]
struct Log(Mutex<Vec<(fmi2Status, String)>>);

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

fn callbacks(log: &Log) -> fmi2CallbackFunctions {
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
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
}

fn guid() -> CString {
    CString::new(suspension::model::guid::<M>()).unwrap()
}

/// `fmi2Instantiate` with the given GUID and type: the component (maybe null) and the log.
fn instantiate(guid: &CStr, ty: fmi2Type) -> (fmi2Component, Box<Log>) {
    let log = Box::<Log>::default();
    let cb = callbacks(&log);
    let c = unsafe {
        api::instantiate::<M>(
            c"tire".as_ptr(),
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
    fn new() -> Fmu {
        let (c, log) = instantiate(&guid(), FMI2_CO_SIMULATION);
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed: {:?}",
            log.0.lock().unwrap()
        );
        Fmu { c, log }
    }

    /// Instantiated, parameters set by `params`, initialized at t = 0 (StepComplete).
    fn initialized(params: &[(u32, Param)]) -> Fmu {
        let f = Fmu::new();
        for &(r, p) in params {
            assert_eq!(f.set(r, p), FMI2_OK, "{:?}", f.messages());
        }
        assert_eq!(f.setup(), FMI2_OK);
        assert_eq!(f.enter_init(), FMI2_OK);
        assert_eq!(f.exit_init(), FMI2_OK, "{:?}", f.messages());
        f
    }

    fn messages(&self) -> Vec<(fmi2Status, String)> {
        self.log.0.lock().unwrap().clone()
    }

    /// The last error message; fails the test if there is none.
    fn last_error(&self) -> String {
        self.messages()
            .into_iter()
            .rev()
            .find(|(s, _)| *s == FMI2_ERROR)
            .map(|(_, m)| m)
            .unwrap_or_else(|| panic!("no error logged: {:?}", self.messages()))
    }

    fn setup(&self) -> fmi2Status {
        unsafe { api::setup_experiment::<M>(self.c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0) }
    }
    fn enter_init(&self) -> fmi2Status {
        unsafe { api::enter_initialization_mode::<M>(self.c) }
    }
    fn exit_init(&self) -> fmi2Status {
        unsafe { api::exit_initialization_mode::<M>(self.c) }
    }
    fn terminate(&self) -> fmi2Status {
        unsafe { api::terminate::<M>(self.c) }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { api::do_step::<M>(self.c, t, h, FMI2_TRUE) }
    }
    fn set_real(&self, r: u32, x: f64) -> fmi2Status {
        unsafe { api::set_real::<M>(self.c, &r, 1, &x) }
    }
    fn set(&self, r: u32, p: Param) -> fmi2Status {
        match p {
            Param::R(x) => self.set_real(r, x),
            Param::I(i) => unsafe { api::set_integer::<M>(self.c, &r, 1, &i) },
        }
    }
    fn get_real(&self, r: u32) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        let s = unsafe { api::get_real::<M>(self.c, &r, 1, &mut x) };
        (s, x)
    }
    fn real(&self, r: u32) -> f64 {
        let (s, x) = self.get_real(r);
        assert_eq!(s, FMI2_OK, "fmi2GetReal({r}): {:?}", self.messages());
        x
    }
    fn output_derivative(&self, r: u32, order: i32) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        let s = unsafe { api::get_real_output_derivatives::<M>(self.c, &r, 1, &order, &mut x) };
        (s, x)
    }
    fn set_input_derivative(&self, r: u32, order: i32, d: f64) -> fmi2Status {
        unsafe { api::set_real_input_derivatives::<M>(self.c, &r, 1, &order, &d) }
    }
    fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { api::get_fmu_state::<M>(self.c, &mut s) }, FMI2_OK);
        s
    }
    fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { api::set_fmu_state::<M>(self.c, s) }
    }
    fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(unsafe { api::free_fmu_state::<M>(self.c, &mut s) }, FMI2_OK);
        assert!(s.is_null());
    }
    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(
            unsafe { api::serialized_fmu_state_size::<M>(self.c, s, &mut n) },
            FMI2_OK
        );
        let mut buf = vec![0u8; n];
        let st = unsafe { api::serialize_fmu_state::<M>(self.c, s, buf.as_mut_ptr().cast(), n) };
        assert_eq!(st, FMI2_OK);
        buf
    }
    /// `fmi2DeSerializeFMUstate` into a new state (null if it failed).
    fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe {
            api::deserialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        (st, s)
    }

    /// Steps `first..first + n` of size h (step i starts at t = i h, so a split run sees
    /// the same time values as a whole one) with x_u following a ramp; the bits of f, x_r,
    /// xdot_r after each step.
    fn run(&self, first: usize, h: f64, n: usize) -> Vec<[u64; 3]> {
        (first..first + n)
            .map(|i| {
                let t = i as f64 * h;
                assert_eq!(self.set_real(vr::x_u, 1e-3 * t), FMI2_OK);
                assert_eq!(self.step(t, h), FMI2_OK, "{:?}", self.messages());
                [vr::f, vr::x_r, vr::xdot_r].map(|r| self.real(r).to_bits())
            })
            .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { api::free_instance::<M>(self.c) }
    }
}

#[derive(Clone, Copy, Debug)]
enum Param {
    R(f64),
    I(i32),
}
use Param::{I, R};

fn harmonic() -> Vec<(u32, Param)> {
    vec![
        (vr::road, I(2)),
        (vr::X_1, R(0.02)),
        (vr::f_exc, R(1.5)),
        (vr::c_t, R(300.0)),
    ]
}

fn random(seed: i32) -> Vec<(u32, Param)> {
    vec![(vr::road, I(5)), (vr::seed, I(seed)), (vr::n_freq, I(200))]
}

#[derive(Clone, Copy, Debug)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    Error,
}

/// A fresh instance brought to state `s`.
fn in_state(s: S) -> Fmu {
    let f = Fmu::new();
    if matches!(s, S::Instantiated) {
        return f;
    }
    assert_eq!(f.setup(), FMI2_OK);
    assert_eq!(f.enter_init(), FMI2_OK);
    if matches!(s, S::Init) {
        return f;
    }
    assert_eq!(f.exit_init(), FMI2_OK);
    match s {
        S::Terminated => assert_eq!(f.terminate(), FMI2_OK),
        // A step that does not start at the FMU's time fails and puts it in Error.
        S::Error => assert_eq!(f.step(1.0, 0.1), FMI2_ERROR),
        _ => {}
    }
    f
}

/// A call that is legal in state `s`, to show the instance still works after a rejected one.
fn legal_call(f: &Fmu, s: S) -> fmi2Status {
    match s {
        S::Instantiated => f.set_real(vr::k_t, 1.0e5),
        S::StepComplete => f.step(0.0, 0.01),
        _ => f.get_real(vr::f).0,
    }
}

#[test]
fn calls_in_the_wrong_state_fail_with_a_reason() {
    type Call = fn(&Fmu) -> fmi2Status;
    let cases: &[(&str, S, Call, &str)] = &[
        (
            "fmi2DoStep",
            S::Instantiated,
            |f| f.step(0.0, 0.01),
            "state",
        ),
        ("fmi2DoStep", S::Init, |f| f.step(0.0, 0.01), "state"),
        ("fmi2DoStep", S::Terminated, |f| f.step(0.0, 0.01), "state"),
        ("fmi2DoStep", S::Error, |f| f.step(0.0, 0.01), "state"),
        ("fmi2SetupExperiment", S::Init, Fmu::setup, "state"),
        ("fmi2SetupExperiment", S::StepComplete, Fmu::setup, "state"),
        (
            "fmi2EnterInitializationMode",
            S::Init,
            Fmu::enter_init,
            "state",
        ),
        (
            "fmi2EnterInitializationMode",
            S::StepComplete,
            Fmu::enter_init,
            "state",
        ),
        (
            "fmi2ExitInitializationMode",
            S::Instantiated,
            Fmu::exit_init,
            "state",
        ),
        (
            "fmi2ExitInitializationMode",
            S::StepComplete,
            Fmu::exit_init,
            "state",
        ),
        ("fmi2Terminate", S::Instantiated, Fmu::terminate, "state"),
        ("fmi2Terminate", S::Init, Fmu::terminate, "state"),
        (
            "fmi2GetReal",
            S::Instantiated,
            |f| f.get_real(vr::f).0,
            "state",
        ),
        (
            "fmi2SetReal",
            S::Terminated,
            |f| f.set_real(vr::x_u, 0.1),
            "state",
        ),
        (
            "fmi2SetReal",
            S::StepComplete,
            |f| f.set_real(vr::k_t, 1e5),
            "k_t",
        ),
        (
            "fmi2SetReal",
            S::StepComplete,
            |f| f.set_real(vr::f, 1.0),
            "f (causality Output",
        ),
        (
            "fmi2SetInteger",
            S::StepComplete,
            |f| f.set(vr::road, I(2)),
            "road",
        ),
        (
            "fmi2GetRealOutputDerivatives",
            S::Instantiated,
            |f| f.output_derivative(vr::x_r, 1).0,
            "state",
        ),
        (
            "fmi2SetRealInputDerivatives",
            S::Terminated,
            |f| f.set_input_derivative(vr::x_r_in, 1, 1.0),
            "state",
        ),
        (
            "fmi2GetRealStatus",
            S::Instantiated,
            |f| {
                let mut t = 0.0;
                unsafe { api::get_real_status::<M>(f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }
            },
            "state",
        ),
    ];
    for &(function, state, call, reason) in cases {
        let f = in_state(state);
        assert_eq!(call(&f), FMI2_ERROR, "{function} in {state:?} must fail");
        let msg = f.last_error();
        assert!(
            msg.contains(function) && msg.contains(reason),
            "{function} in {state:?}: log line {msg:?} should name the function and {reason:?}"
        );
        assert_eq!(
            legal_call(&f, state),
            FMI2_OK,
            "{function} in {state:?} broke the instance: {:?}",
            f.messages()
        );
    }
}

#[test]
fn bad_arguments_fail_with_a_reason() {
    type Call = fn(&Fmu) -> fmi2Status;
    let cases: &[(S, Call, &str)] = &[
        (
            S::StepComplete,
            |f| f.get_real(999).0,
            "unknown value reference 999",
        ),
        (
            S::StepComplete,
            |f| unsafe { api::get_real::<M>(f.c, std::ptr::null(), 2, std::ptr::null_mut()) },
            "null array",
        ),
        (
            S::StepComplete,
            |f| unsafe { api::get_integer::<M>(f.c, &vr::f, 1, &mut 0) },
            "f has type Real",
        ),
        (
            S::Instantiated,
            |f| f.set(vr::road, I(7)),
            "road = 7 rejected",
        ),
        (
            S::Instantiated,
            |f| f.set(vr::k_t, I(7)),
            "k_t has type Real",
        ),
        (
            S::StepComplete,
            |f| f.step(0.0, -0.1),
            "communicationStepSize",
        ),
        (
            S::StepComplete,
            |f| f.step(0.5, 0.1),
            "differs from the FMU time",
        ),
        (
            S::StepComplete,
            |f| f.output_derivative(vr::k_t, 1).0,
            "k_t is not a Real output",
        ),
        (
            S::StepComplete,
            |f| f.set_input_derivative(vr::f, 1, 1.0),
            "f is not a Real input",
        ),
        (
            S::StepComplete,
            |f| f.set_input_derivative(vr::x_r_in, 2, 1.0),
            "order 2",
        ),
        (
            S::StepComplete,
            |f| f.set_input_derivative(vr::x_r_in, 1, f64::INFINITY),
            "not finite",
        ),
        // fmi2EnterEventMode is Model Exchange: the export macro routes it to `unsupported`.
        (
            S::StepComplete,
            |f| unsafe { api::unsupported::<M>(f.c, "fmi2EnterEventMode") },
            "not supported",
        ),
    ];
    for &(state, call, reason) in cases {
        let f = in_state(state);
        assert_eq!(call(&f), FMI2_ERROR, "{reason}");
        let msg = f.last_error();
        assert!(msg.contains(reason), "{reason}: {msg}");
        assert_eq!(
            f.get_real(vr::x_u).0 == FMI2_OK,
            !matches!(state, S::Instantiated)
        );
    }
}

/// A set call with several values is all or nothing: a value rejected after an accepted one
/// (an Enumeration item out of range, a non-finite Real) leaves every variable as it was.
#[test]
fn a_rejected_multi_value_set_changes_nothing() {
    let f = in_state(S::Init);
    let mut road = 0;
    unsafe { api::get_integer::<M>(f.c, &vr::road, 1, &mut road) };
    let (vrs, bad) = ([vr::road, vr::road], [4, 9]);
    assert_eq!(
        unsafe { api::set_integer::<M>(f.c, vrs.as_ptr(), 2, bad.as_ptr()) },
        FMI2_ERROR
    );
    assert!(
        f.last_error().contains("road = 9 rejected"),
        "{}",
        f.last_error()
    );
    let mut after = 0;
    unsafe { api::get_integer::<M>(f.c, &vr::road, 1, &mut after) };
    assert_eq!(
        after, road,
        "the first, valid value must not have been stored"
    );
    let (k_t, c_t) = (f.real(vr::k_t), f.real(vr::c_t));
    let (vrs, bad) = ([vr::k_t, vr::c_t], [1.0e5, f64::NAN]);
    assert_eq!(
        unsafe { api::set_real::<M>(f.c, vrs.as_ptr(), 2, bad.as_ptr()) },
        FMI2_ERROR
    );
    assert!(
        f.last_error().contains("c_t = NaN rejected"),
        "{}",
        f.last_error()
    );
    assert_eq!((f.real(vr::k_t), f.real(vr::c_t)), (k_t, c_t));
}

#[test]
fn free_null_is_a_no_op_and_bad_instantiations_return_null_with_a_log_line() {
    unsafe { api::free_instance::<M>(std::ptr::null_mut()) };
    assert_eq!(
        unsafe { api::do_step::<M>(std::ptr::null_mut(), 0.0, 0.1, 0) },
        FMI2_ERROR
    );

    let (c, log) = instantiate(
        c"{00000000-0000-0000-0000-000000000000}",
        FMI2_CO_SIMULATION,
    );
    assert!(c.is_null());
    let msgs = log.0.lock().unwrap().clone();
    assert!(
        msgs.iter()
            .any(|(s, m)| *s == FMI2_ERROR && m.contains("GUID")),
        "{msgs:?}"
    );

    let (c, log) = instantiate(&guid(), FMI2_MODEL_EXCHANGE);
    assert!(c.is_null());
    let msgs = log.0.lock().unwrap().clone();
    assert!(
        msgs.iter()
            .any(|(s, m)| *s == FMI2_ERROR && m.contains("Co-Simulation only")),
        "{msgs:?}"
    );
}

#[test]
fn two_threads_match_a_sequential_run() {
    let job = |seed: i32| Fmu::initialized(&random(seed)).run(0, 1e-3, 400);
    let sequential = (job(3), job(4));
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| job(3));
        let b = s.spawn(|| job(4));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(a, sequential.0);
    assert_eq!(b, sequential.1);
    assert_ne!(a, b, "different seeds must give different roads");
}

#[test]
fn get_state_step_set_state_step_is_bit_identical() {
    for params in [harmonic(), random(9)] {
        let f = Fmu::initialized(&params);
        f.run(0, 1e-3, 10);
        let s = f.get_state();
        let first = f.run(10, 1e-3, 20);
        assert_eq!(f.set_state(s), FMI2_OK);
        let again = f.run(10, 1e-3, 20);
        assert_eq!(first, again);
        f.free_state(s);
    }
}

#[test]
fn serialize_free_deserialize_continue_is_bit_identical() {
    for params in [harmonic(), random(11)] {
        let reference = Fmu::initialized(&params).run(0, 2e-3, 30);
        let bytes = {
            let a = Fmu::initialized(&params);
            assert_eq!(a.run(0, 2e-3, 10), reference[..10]);
            let s = a.get_state();
            let bytes = a.serialize(s);
            a.free_state(s);
            bytes
        }; // instance a freed here
        let b = Fmu::new(); // default parameters: everything must come from the bytes
        let (st, s) = b.deserialize(&bytes);
        assert_eq!(st, FMI2_OK, "{:?}", b.messages());
        assert_eq!(b.set_state(s), FMI2_OK);
        b.free_state(s);
        assert_eq!(b.run(10, 2e-3, 20), reference[10..]);
    }
}

fn valid_state_bytes() -> Vec<u8> {
    let f = Fmu::initialized(&harmonic());
    f.run(0, 1e-3, 3);
    let s = f.get_state();
    let b = f.serialize(s);
    f.free_state(s);
    b
}

#[test]
fn state_header_checks_reject_with_messages() {
    let good = valid_state_bytes();
    let f = Fmu::new();
    let (st, s) = f.deserialize(&good);
    assert_eq!(st, FMI2_OK);
    f.free_state(s);

    let mut wrong_version = good.clone();
    wrong_version[8] ^= 0x7f;
    let mut wrong_guid = good.clone();
    wrong_guid[17] = if wrong_guid[17] == b'0' { b'1' } else { b'0' };
    let mut wrong_magic = good.clone();
    wrong_magic[0] = b'X';
    let mut flipped_body = good.clone();
    *flipped_body.last_mut().unwrap() ^= 1;
    let mut trailing = good.clone();
    trailing.push(0);
    for (bytes, reason) in [
        (&wrong_version[..], "format version"),
        (&wrong_guid[..], "GUID"),
        (&wrong_magic[..], "not a serialized state"),
        (&flipped_body[..], "checksum"),
        (&good[..good.len() - 1], "checksum"),
        (&good[..20], "truncated"),
        (&trailing[..], "checksum"),
    ] {
        let (st, s) = f.deserialize(bytes);
        assert_eq!((st, s.is_null()), (FMI2_ERROR, true), "{reason}");
        let msg = f.last_error();
        assert!(
            msg.contains("fmi2DeSerializeFMUstate") && msg.contains(reason),
            "{reason}: {msg}"
        );
    }
}

/// Deserialize `bytes`; if accepted, the state must be usable without crashing.
fn deserialize_checked(bytes: &[u8]) -> fmi2Status {
    let f = Fmu::new();
    let (st, s) = f.deserialize(bytes);
    if st == FMI2_OK {
        let _ = f.set_state(s);
        let _ = f.get_real(vr::f);
        f.free_state(s);
    } else {
        assert!(s.is_null());
    }
    st
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_are_rejected(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        prop_assert_eq!(deserialize_checked(&bytes), FMI2_ERROR);
    }

    #[test]
    fn truncated_states_are_rejected(cut in any::<prop::sample::Index>()) {
        let good = valid_state_bytes();
        let n = cut.index(good.len()); // 0..len-1: always shorter
        prop_assert_eq!(deserialize_checked(&good[..n]), FMI2_ERROR);
    }

    #[test]
    fn bit_flipped_states_are_rejected(flips in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..8), 1..4)) {
        let good = valid_state_bytes();
        let mut bytes = good.clone();
        for (i, bit) in &flips {
            bytes[i.index(good.len())] ^= 1 << bit;
        }
        let expected = if bytes == good { FMI2_OK } else { FMI2_ERROR };
        prop_assert_eq!(deserialize_checked(&bytes), expected);
    }

    /// A valid header and checksum around a random body: postcard itself must cope.
    #[test]
    fn random_bodies_with_a_valid_checksum_never_crash(body in proptest::collection::vec(any::<u8>(), 0..400)) {
        let good = valid_state_bytes();
        let glen = u32::from_le_bytes(good[12..16].try_into().unwrap()) as usize;
        let mut bytes = good[..16 + glen].to_vec();
        let sum = body.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3));
        bytes.extend_from_slice(&sum.to_le_bytes());
        bytes.extend_from_slice(&body);
        let st = deserialize_checked(&bytes);
        prop_assert!(st == FMI2_OK || st == FMI2_ERROR);
    }
}

#[test]
fn bad_inputs_fail_and_name_the_variable() {
    let f = in_state(S::StepComplete);
    assert_eq!(f.set_real(vr::x_u, f64::NAN), FMI2_ERROR);
    let msg = f.last_error();
    assert!(
        msg.contains("x_u") && msg.contains("not a finite number"),
        "{msg}"
    );
    assert_eq!(
        f.step(0.0, 0.01),
        FMI2_OK,
        "a rejected input must leave the instance usable"
    );

    let cases: &[(&[(u32, Param)], &str, &str)] = &[
        (&[(vr::k_t, R(-1.0))], "k_t = -1", "non-negative"),
        (&[(vr::road, I(4)), (vr::v, R(0.0))], "v = 0", "positive"),
        (&[(vr::road, I(4)), (vr::v, R(-3.0))], "v = -3", "positive"),
        (
            &[(vr::road, I(5)), (vr::f_min, R(10.0)), (vr::f_max, R(5.0))],
            "f_min = 10",
            "below f_max",
        ),
        (
            &[(vr::road, I(5)), (vr::f_min, R(5.0)), (vr::f_max, R(5.0))],
            "f_min = 5",
            "below f_max",
        ),
    ];
    for &(params, name, reason) in cases {
        let f = Fmu::new();
        for &(r, p) in params {
            assert_eq!(f.set(r, p), FMI2_OK);
        }
        assert_eq!(f.setup(), FMI2_OK);
        assert_eq!(f.enter_init(), FMI2_OK);
        assert_eq!(f.exit_init(), FMI2_ERROR, "{name}");
        let msg = f.last_error();
        assert!(msg.contains(name) && msg.contains(reason), "{name}: {msg}");
        assert!(
            f.get_real(vr::f).0 == FMI2_ERROR,
            "outputs must not be served from bad parameters"
        );
    }
}

#[test]
fn input_derivatives_extrapolate_the_external_road() {
    let f = Fmu::initialized(&[(vr::road, I(6))]);
    let (x0, v0, dx, dv, h) = (0.01, -0.2, 0.5, 3.0, 0.01);
    assert_eq!(f.set_real(vr::x_r_in, x0), FMI2_OK);
    assert_eq!(f.set_real(vr::xdot_r_in, v0), FMI2_OK);
    assert_eq!(f.set_input_derivative(vr::x_r_in, 1, dx), FMI2_OK);
    assert_eq!(f.set_input_derivative(vr::xdot_r_in, 1, dv), FMI2_OK);
    assert_eq!(f.step(0.0, h), FMI2_OK);
    assert!((f.real(vr::x_r) - (x0 + h * dx)).abs() < 1e-15);
    assert!((f.real(vr::xdot_r) - (v0 + h * dv)).abs() < 1e-15);
    assert!((f.real(vr::xddot_r) - dv).abs() < 1e-15);
    // f = k_t (x_u - x_r) + c_t (xdot_u - xdot_r), x_u = xdot_u = 0, c_t = 0 by default.
    assert!((f.real(vr::f) + 160_000.0 * (x0 + h * dx)).abs() < 1e-9);
    // A new input value cancels the old slope.
    assert_eq!(f.set_real(vr::x_r_in, x0), FMI2_OK);
    assert_eq!(f.step(h, h), FMI2_OK);
    assert_eq!(f.real(vr::x_r), x0);
}

#[test]
fn output_derivatives_of_the_harmonic_road_are_exact() {
    let f = Fmu::initialized(&harmonic());
    let (x1, w, h) = (0.02, TAU * 1.5, 0.01);
    for i in 0..50 {
        let t = (i + 1) as f64 * h;
        assert_eq!(f.step(i as f64 * h, h), FMI2_OK);
        let (s, dx) = f.output_derivative(vr::x_r, 1);
        assert_eq!(s, FMI2_OK);
        assert_eq!(dx, f.real(vr::xdot_r));
        assert!((dx - x1 * w * (w * t).cos()).abs() < 1e-12, "t = {t}");
        let (s, ddx) = f.output_derivative(vr::xdot_r, 1);
        assert_eq!(s, FMI2_OK);
        assert!((ddx + x1 * w * w * (w * t).sin()).abs() < 1e-11, "t = {t}");
        assert_eq!(f.output_derivative(vr::x_r, 2).0, FMI2_ERROR);
    }
}
