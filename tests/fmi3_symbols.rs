//! The built FMI 3.0 libraries (`target/release/lib<Id>_fmi3.so`, from `cargo xtask fmus` or
//! `cargo build --release -p fmu3-<name>`): each exports exactly the 75 functions of
//! `fmi3Functions.h` (`nm -D`, as the FMI 2.0 check in `tests/python`), and through those
//! symbols an instance runs bit for bit as the layer in process; the functions of the
//! interfaces and features these FMUs do not have answer `fmi3Error` (instantiation: NULL)
//! with a logged reason.

mod support;

use std::collections::BTreeSet;
use std::ffi::{CStr, c_char, c_void};
use std::path::PathBuf;
use std::sync::Mutex;

use support::fmi3::*;
use suspension::components::FMUS;
use suspension::model::Causality;

/// Every function of the FMI 3.0 C API (`fmi3Functions.h`, FMI 3.0).
const FMI3_FUNCTIONS: &str = "
fmi3GetVersion fmi3SetDebugLogging fmi3InstantiateModelExchange fmi3InstantiateCoSimulation
fmi3InstantiateScheduledExecution fmi3FreeInstance fmi3EnterInitializationMode
fmi3ExitInitializationMode fmi3EnterEventMode fmi3Terminate fmi3Reset fmi3GetFloat32
fmi3GetFloat64 fmi3GetInt8 fmi3GetUInt8 fmi3GetInt16 fmi3GetUInt16 fmi3GetInt32 fmi3GetUInt32
fmi3GetInt64 fmi3GetUInt64 fmi3GetBoolean fmi3GetString fmi3GetBinary fmi3GetClock
fmi3SetFloat32 fmi3SetFloat64 fmi3SetInt8 fmi3SetUInt8 fmi3SetInt16 fmi3SetUInt16 fmi3SetInt32
fmi3SetUInt32 fmi3SetInt64 fmi3SetUInt64 fmi3SetBoolean fmi3SetString fmi3SetBinary
fmi3SetClock fmi3GetNumberOfVariableDependencies fmi3GetVariableDependencies fmi3GetFMUState
fmi3SetFMUState fmi3FreeFMUState fmi3SerializedFMUStateSize fmi3SerializeFMUState
fmi3DeserializeFMUState fmi3GetDirectionalDerivative fmi3GetAdjointDerivative
fmi3EnterConfigurationMode fmi3ExitConfigurationMode fmi3GetIntervalDecimal
fmi3GetIntervalFraction fmi3GetShiftDecimal fmi3GetShiftFraction fmi3SetIntervalDecimal
fmi3SetIntervalFraction fmi3SetShiftDecimal fmi3SetShiftFraction fmi3EvaluateDiscreteStates
fmi3UpdateDiscreteStates fmi3EnterContinuousTimeMode fmi3CompletedIntegratorStep fmi3SetTime
fmi3SetContinuousStates fmi3GetContinuousStateDerivatives fmi3GetEventIndicators
fmi3GetContinuousStates fmi3GetNominalsOfContinuousStates fmi3GetNumberOfEventIndicators
fmi3GetNumberOfContinuousStates fmi3EnterStepMode fmi3GetOutputDerivatives fmi3DoStep
fmi3ActivateModelPartition
";

/// `lib<Id>_fmi3.so` in `<target>/release` (`<target>`: `$CARGO_TARGET_DIR` or `target`).
fn library(identifier: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let target = root.join(std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into()));
    let so = target
        .join("release")
        .join(format!("lib{identifier}_fmi3.so"));
    assert!(
        so.exists(),
        "{} not found: run `cargo xtask fmus` (or `cargo build --release -p fmu3-...`) first",
        so.display()
    );
    so
}

#[test]
fn each_library_exports_exactly_the_fmi3_functions() {
    let expected: BTreeSet<&str> = FMI3_FUNCTIONS.split_whitespace().collect();
    assert_eq!(expected.len(), 75);
    for e in FMUS {
        let so = library(e.identifier);
        let nm = std::process::Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(&so)
            .output()
            .expect("nm (binutils) runs");
        assert!(nm.status.success(), "nm {}", so.display());
        let text = String::from_utf8_lossy(&nm.stdout);
        let names: BTreeSet<&str> = text
            .lines()
            .filter_map(|l| l.split_whitespace().last())
            .collect();
        assert_eq!(names, expected, "{}", e.identifier);
    }
}

/// Messages of the logger of the refused instantiations (no instance to own a `Log`).
static REFUSED: Mutex<Vec<(i32, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn refused_logger(
    _: *mut c_void,
    status: i32,
    _: *const c_char,
    msg: *const c_char,
) {
    let text = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    REFUSED.lock().unwrap().push((status, text));
}

type Status0 = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;
type StatusP =
    unsafe extern "C" fn(fmi3Instance, *mut c_void, usize, *mut c_void, *mut c_void) -> fmi3Status;

#[test]
fn through_the_symbols_the_library_is_the_layer() {
    for e in FMUS {
        let id = e.identifier;
        let lib = unsafe { libloading::Library::new(library(id)) }.expect("dlopen");
        let api = unsafe { Api3::load(&lib) }.expect("the FMI 3.0 symbols");
        let (target, in_process_api) = every_fmu3()
            .into_iter()
            .find(|t| t.0.identifier == id)
            .unwrap();
        let version: libloading::Symbol<unsafe extern "C" fn() -> *const c_char> =
            unsafe { lib.get(b"fmi3GetVersion\0") }.unwrap();
        assert_eq!(unsafe { CStr::from_ptr(version()) }, c"3.0");

        // Model Exchange and Scheduled Execution: NULL with the reason logged.
        type Me = unsafe extern "C" fn(
            fmi3String,
            fmi3String,
            fmi3String,
            u8,
            u8,
            *mut c_void,
            fmi3LogMessageCallback,
        ) -> fmi3Instance;
        type Se = unsafe extern "C" fn(
            fmi3String,
            fmi3String,
            fmi3String,
            u8,
            u8,
            *mut c_void,
            fmi3LogMessageCallback,
            fmi3ClockUpdateCallback,
            fmi3LockPreemptionCallback,
            fmi3UnlockPreemptionCallback,
        ) -> fmi3Instance;
        let me: libloading::Symbol<Me> =
            unsafe { lib.get(b"fmi3InstantiateModelExchange\0") }.unwrap();
        let se: libloading::Symbol<Se> =
            unsafe { lib.get(b"fmi3InstantiateScheduledExecution\0") }.unwrap();
        REFUSED.lock().unwrap().clear();
        let null = std::ptr::null_mut();
        let cb = Some(refused_logger as unsafe extern "C" fn(_, _, _, _));
        assert!(
            unsafe { me(c"x".as_ptr(), c"t".as_ptr(), c"/".as_ptr(), 0, 1, null, cb) }.is_null()
        );
        assert!(
            unsafe {
                se(
                    c"x".as_ptr(),
                    c"t".as_ptr(),
                    c"/".as_ptr(),
                    0,
                    1,
                    null,
                    cb,
                    None,
                    None,
                    None,
                )
            }
            .is_null()
        );
        // With loggingOn = false the refusal sends nothing (FMI 3.0 section 2.3.1).
        assert!(
            unsafe { me(c"x".as_ptr(), c"t".as_ptr(), c"/".as_ptr(), 0, 0, null, cb) }.is_null()
        );
        {
            let log = REFUSED.lock().unwrap();
            assert_eq!(log.len(), 2, "{id}: {log:?}");
            assert!(
                log[0].1.contains("Model Exchange") && log[1].1.contains("Scheduled Execution"),
                "{log:?}"
            );
            assert!(log.iter().all(|(s, _)| *s == FMI3_ERROR));
        }

        // A run through the symbols equals the in-process run, bit for bit.
        let in_process = Fmu3::new(target, in_process_api);
        let loaded = Fmu3::new(target, api);
        let inputs = target.vrs(Causality::Input, true);
        for f in [&in_process, &loaded] {
            f.initialize();
            for k in 0..20 {
                let u: Vec<f64> = inputs
                    .iter()
                    .map(|&r| 1e-3 * (0.3 * k as f64 + r as f64).cos())
                    .collect();
                assert_eq!(f.set_float64s(&inputs, &u), FMI3_OK, "{id}");
                assert_eq!(f.step(k as f64 * target.step, target.step), FMI3_OK, "{id}");
            }
        }
        assert!(
            loaded.observe() == in_process.observe(),
            "{id}: loaded library differs"
        );
        assert!(
            loaded.fingerprint() == in_process.fingerprint(),
            "{id}: FMU state differs"
        );

        // Every function of a missing interface or feature: fmi3Error, logged (arguments are
        // never read, so null pointers and zeros are passed in the argument registers).
        let mut n = 0;
        for name in [
            "fmi3EnterEventMode",
            "fmi3EnterStepMode",
            "fmi3EvaluateDiscreteStates",
            "fmi3EnterConfigurationMode",
            "fmi3ExitConfigurationMode",
            "fmi3EnterContinuousTimeMode",
        ] {
            let f: libloading::Symbol<Status0> =
                unsafe { lib.get(format!("{name}\0").as_bytes()) }.unwrap();
            assert_eq!(unsafe { f(loaded.c) }, FMI3_ERROR, "{id}: {name}");
            assert!(
                loaded.last_error().starts_with(name),
                "{id}: {}",
                loaded.last_error()
            );
            n += 1;
        }
        for name in [
            "fmi3UpdateDiscreteStates",
            "fmi3GetClock",
            "fmi3SetClock",
            "fmi3GetIntervalDecimal",
            "fmi3GetIntervalFraction",
            "fmi3GetShiftDecimal",
            "fmi3GetShiftFraction",
            "fmi3SetIntervalDecimal",
            "fmi3SetIntervalFraction",
            "fmi3SetShiftDecimal",
            "fmi3SetShiftFraction",
            "fmi3GetNumberOfVariableDependencies",
            "fmi3GetVariableDependencies",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3CompletedIntegratorStep",
            "fmi3SetTime",
            "fmi3SetContinuousStates",
            "fmi3GetContinuousStateDerivatives",
            "fmi3GetEventIndicators",
            "fmi3GetContinuousStates",
            "fmi3GetNominalsOfContinuousStates",
            "fmi3GetNumberOfEventIndicators",
            "fmi3GetNumberOfContinuousStates",
            "fmi3ActivateModelPartition",
        ] {
            // Integer and pointer arguments after the instance are all passed as zero: the
            // five integer argument registers (x86-64 System V) of the longest signature
            // that matters here; floating-point arguments are never read.
            let f: libloading::Symbol<StatusP> =
                unsafe { lib.get(format!("{name}\0").as_bytes()) }.unwrap();
            let z = std::ptr::null_mut();
            assert_eq!(
                unsafe { f(loaded.c, z, 0, z, z) },
                FMI3_ERROR,
                "{id}: {name}"
            );
            assert!(
                loaded.last_error().starts_with(name),
                "{id}: {}",
                loaded.last_error()
            );
            n += 1;
        }
        // With the 44 other functions (every getter and setter, the lifecycle, FMU states,
        // output derivatives, doStep), checked in fmi3_misuse and fmi3_layer in process.
        assert_eq!(n, 31);
        // Each refusal above left the instance in the Error state: start over.
        assert_eq!(loaded.reset(), FMI3_OK, "{id}");
        loaded.initialize();
        // Getters and setters of types no variable has: an error naming the variable.
        for name in [
            "fmi3GetFloat32",
            "fmi3SetUInt64",
            "fmi3GetString",
            "fmi3SetInt8",
        ] {
            type Typed = unsafe extern "C" fn(
                fmi3Instance,
                *const u32,
                usize,
                *mut c_void,
                usize,
            ) -> fmi3Status;
            let f: libloading::Symbol<Typed> =
                unsafe { lib.get(format!("{name}\0").as_bytes()) }.unwrap();
            let mut buf = [0u64; 1];
            // The first variable (value reference 1: its position).
            let vr = [suspension::fmi3::value_reference(0)];
            let saved = loaded.get_state();
            assert_eq!(
                unsafe { f(loaded.c, vr.as_ptr(), 1, buf.as_mut_ptr().cast(), 1) },
                FMI3_ERROR,
                "{id}: {name}"
            );
            assert!(
                loaded.last_error().contains(target.vars[0].name),
                "{id}: {}",
                loaded.last_error()
            );
            // The refusal left the instance in the Error state: back to the saved state.
            assert_eq!(loaded.set_state(saved), FMI3_OK, "{id}");
            loaded.free_state(saved);
        }
        drop(loaded);
        drop(lib);
    }
}
