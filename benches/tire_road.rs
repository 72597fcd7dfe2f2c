//! TireRoad through its C API: one communication step = `fmi2SetReal(x_u)` + `fmi2DoStep` +
//! `fmi2GetReal(f)`, on the released shared library loaded with `libloading`, as a master
//! would call it.
//!
//! Targets: at most 100 ns per step for the deterministic roads (1-4), at most
//! 2 us for the random road with 200 sinusoids (5). Build the library first:
//! `cargo xtask fmus` (or `cargo build --release -p fmu-tire-road`), then
//! `cargo bench --bench tire_road`.

use std::ffi::c_void;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use libloading::{Library, Symbol};
use suspension::components::TireRoad;
use suspension::components::tire_road::{TireRoadVars, vr};
use suspension::fmi2::ffi::*;
use suspension::model::VarStore;
use suspension::physics::road::{RoadKind, RoadParams, RoadProfile};

/// Value reference of a parameter of TireRoad's blocks (rows have `vr` constants).
fn p(name: &str) -> u32 {
    TireRoadVars::vr_of(name).expect(name)
}

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type Setup =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
type Mode = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type SetReal = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> fmi2Status;
type SetInteger = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const i32) -> fmi2Status;
type GetReal = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status;
type Free = unsafe extern "C" fn(fmi2Component);

fn library_path() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
        .join("release/libTireRoad.so")
}

fn sym<'l, T>(lib: &'l Library, name: &str) -> Symbol<'l, T> {
    // SAFETY: the types above are those of fmi2FunctionTypes.h.
    unsafe { lib.get(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn bench(c: &mut Criterion) {
    let path = library_path();
    assert!(
        path.exists(),
        "{} not found: run `cargo xtask fmus` first",
        path.display()
    );
    // SAFETY: loading our own FMU library, which has no initializers with side effects.
    let lib = unsafe { Library::new(&path) }.expect("loading libTireRoad.so");
    let instantiate: Symbol<Instantiate> = sym(&lib, "fmi2Instantiate");
    let setup: Symbol<Setup> = sym(&lib, "fmi2SetupExperiment");
    let enter: Symbol<Mode> = sym(&lib, "fmi2EnterInitializationMode");
    let exit: Symbol<Mode> = sym(&lib, "fmi2ExitInitializationMode");
    let set_real: Symbol<SetReal> = sym(&lib, "fmi2SetReal");
    let set_integer: Symbol<SetInteger> = sym(&lib, "fmi2SetInteger");
    let get_real: Symbol<GetReal> = sym(&lib, "fmi2GetReal");
    let do_step: Symbol<DoStep> = sym(&lib, "fmi2DoStep");
    let free: Symbol<Free> = sym(&lib, "fmi2FreeInstance");
    let guid = std::ffi::CString::new(suspension::model::guid::<TireRoad>()).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut::<c_void>(),
    };

    let mut group = c.benchmark_group("tire_road_c_api_step");
    group
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    for (road, name) in [
        (1, "flat"),
        (2, "harmonic"),
        (3, "rounded_step"),
        (4, "half_round_bump"),
        (5, "random_200"),
    ] {
        unsafe {
            let comp = instantiate(
                c"bench".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            );
            assert!(!comp.is_null());
            assert_eq!(set_integer(comp, &p("road"), 1, &road), FMI2_OK);
            assert_eq!(set_integer(comp, &p("n_freq"), 1, &200), FMI2_OK);
            // A slow bump, starting on it, so that every step evaluates the circle (5.11).
            assert_eq!(set_real(comp, &p("v"), 1, &1e-7), FMI2_OK);
            assert_eq!(set_real(comp, &p("u_0"), 1, &-0.09), FMI2_OK);
            assert_eq!(setup(comp, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0), FMI2_OK);
            assert_eq!(enter(comp), FMI2_OK);
            assert_eq!(exit(comp), FMI2_OK);
            let h = 1e-3;
            let mut i: u64 = 0;
            group.bench_function(name, |b| {
                b.iter(|| {
                    let t = i as f64 * h;
                    let x_u = 1e-3 * (i & 1023) as f64;
                    let mut f = 0.0;
                    let s1 = set_real(comp, &vr::x_u, 1, &x_u);
                    let s2 = do_step(comp, t, h, FMI2_TRUE);
                    let s3 = get_real(comp, &vr::f, 1, &mut f);
                    i += 1;
                    assert!(s1 | s2 | s3 == FMI2_OK);
                    black_box(f)
                })
            });
            free(comp);
        }
    }
    group.finish();

    // Baseline: the physics alone (one road evaluation, as `update_outputs` does), so the
    // ratio step / eval is the cost of the FMI layer and the C calls.
    let mut group = c.benchmark_group("road_eval_baseline");
    group
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(20);
    for (road, name) in [
        (RoadKind::Harmonic, "harmonic"),
        (RoadKind::HalfRoundBump, "half_round_bump"),
        (RoadKind::Random, "random_200"),
    ] {
        let profile = RoadProfile::new(&RoadParams {
            road,
            u_0: -0.09,
            v: 1e-7,
            ..Default::default()
        })
        .unwrap();
        let mut i: u64 = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                black_box(profile.eval(i as f64 * 1e-3))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
