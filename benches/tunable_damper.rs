//! TunableDamper through the generic FMI 2.0 API (`suspension::fmi2::api`, the functions every
//! exported symbol calls): one communication step = `fmi2SetReal(z, zdot)` +
//! `fmi2SetRealInputDerivatives` (variant 5) + `fmi2DoStep` + `fmi2GetReal(f)`.
//!
//! * Variants 1-4: cost per communication step (algebraic, no state).
//! * Variant 5 (issue 3): `z = 0.05 sin(2 pi 5 t)`, 10 s simulated with 1 ms communication
//!   steps at the default tolerance (1e-4). Target: at least 1000 x faster than real time,
//!   i.e. at most 10 ms per run. Criterion reports the time per 10 s run; the real-time
//!   factor is 10 s divided by it.
//!
//! `cargo bench --bench tunable_damper`. The SciPy comparison is `benches/damper_scipy.py`.

use std::ffi::CString;
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use suspension::Model;
use suspension::components::TunableDamper;
use suspension::components::tunable_damper::vr;
use suspension::fmi2::api;
use suspension::fmi2::ffi::*;

type D = TunableDamper;

fn instance(code: i32) -> fmi2Component {
    let guid = CString::new(suspension::model::guid::<D>()).unwrap();
    unsafe {
        let c = api::instantiate::<D>(
            c"bench".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<D>(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(api::enter_initialization_mode::<D>(c), FMI2_OK);
        assert_eq!(
            api::set_integer::<D>(c, &vr::damper_model, 1, &code),
            FMI2_OK
        );
        assert_eq!(api::exit_initialization_mode::<D>(c), FMI2_OK);
        c
    }
}

/// One communication step at time `t` of `z = 0.05 sin(w t)`; returns `f` after it.
#[inline]
fn step(c: fmi2Component, t: f64, h: f64, w: f64, derivatives: bool) -> f64 {
    let (s, co) = (w * t).sin_cos();
    let u = [0.05 * s, 0.05 * w * co];
    let du = [0.05 * w * co, -0.05 * w * w * s];
    let (vrs, orders) = ([vr::z, vr::zdot], [1, 1]);
    let mut f = 0.0;
    unsafe {
        api::set_real::<D>(c, vrs.as_ptr(), 2, u.as_ptr());
        if derivatives {
            api::set_real_input_derivatives::<D>(c, vrs.as_ptr(), 2, orders.as_ptr(), du.as_ptr());
        }
        assert_eq!(api::do_step::<D>(c, t, h, 1), FMI2_OK);
        api::get_real::<D>(c, &vr::f, 1, &mut f);
    }
    f
}

/// The issue-3 run: 10 s of 5 Hz, 1 ms steps, variant 5, default tolerance; peak |f|.
pub fn variant_5_run() -> f64 {
    let c = instance(5);
    let (w, h) = (2.0 * std::f64::consts::PI * 5.0, 1e-3);
    let mut peak: f64 = 0.0;
    for k in 0..10_000 {
        peak = peak.max(step(c, k as f64 * h, h, w, true).abs());
    }
    unsafe { api::free_instance::<D>(c) };
    peak
}

fn bench(c: &mut Criterion) {
    assert_eq!(D::INFO.default_experiment.3, 1e-4, "default tolerance");
    let mut g = c.benchmark_group("TunableDamper doStep (variants 1-4)");
    for (code, name) in [
        (1, "1 fixed orifice"),
        (2, "2 ideal pressure-limited"),
        (3, "3 on-off I"),
        (4, "4 on-off II"),
    ] {
        let inst = instance(code);
        let (w, h) = (2.0 * std::f64::consts::PI * 5.0, 1e-3);
        let mut k = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                let f = step(inst, k as f64 * h, h, w, false);
                k += 1;
                black_box(f)
            })
        });
        unsafe { api::free_instance::<D>(inst) };
    }
    g.finish();

    let mut g = c.benchmark_group("TunableDamper variant 5");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function(
        "10 s of z = 0.05 sin(2 pi 5 t), 1 ms steps, rtol 1e-4",
        |b| b.iter(|| black_box(variant_5_run())),
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
