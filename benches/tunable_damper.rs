//! TunableDamper through the C API of the shared test harness (`tests/support`: the generic
//! FMI 2.0 layer's functions behind C function pointers, exactly what the exported `fmi2*`
//! symbols are), in this process.
//!
//! * Variants 1-4 (algebraic, no state): `fmi2SetReal(z, zdot)` + `fmi2DoStep`, the cost a
//!   master pays per communication step (target: at most 150 ns), beside the same
//!   pair on `TireRoad` (flat road) as the baseline of the layer; and the full step with
//!   `fmi2GetReal(f)`.
//! * Variant 5: `z = 0.05 sin(2 pi 5 t)`, 10 s simulated with 1 ms communication steps at the
//!   default tolerance (1e-4), driven two ways: with input derivatives (`fmi2SetReal` +
//!   `fmi2SetRealInputDerivatives` + `fmi2DoStep` + `fmi2GetReal`), and with the inputs held
//!   over each step (no derivatives, as FMPy's `simulate_fmu` and libcosim drive an FMU).
//!   Targets: at least 1000 x real time with derivatives (at most 1 us per
//!   communication step) and 8 x the previous diffsol path; 500 x with the inputs held.
//!
//! Before criterion runs, a table is printed: time per communication step, real-time factor,
//! solver steps, right-hand sides, Jacobians and LUs per communication step, the peak force
//! and its deviation from a tight-tolerance (1e-10) run, for this integrator and for the
//! previous one (diffsol TR-BDF2 rebuilt per interval, `benches/support/diffsol_tr_bdf2.rs`,
//! on the same model and inputs, without the FMI layer), and the ratio of the two.
//!
//! `cargo bench --bench tunable_damper`. The SciPy comparison is `benches/damper_scipy.py`.

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group};
use suspension::Model;
use suspension::components::TunableDamper;
use suspension::components::tire_road::{TireRoad, vr as tvr};
use suspension::components::tunable_damper::{TunableDamperVars, vr};
use suspension::model::VarStore;
use suspension::physics::relief_damper::{
    DamperInputs, HigherOrderDamper, ReliefDamperModel, ReliefDamperParams,
};
use suspension::physics::stiff::Driven;

#[path = "../tests/support/mod.rs"]
mod support;
use support::{FMI2_OK, Fmu};
#[path = "support/diffsol_tr_bdf2.rs"]
mod diffsol_tr_bdf2;
#[path = "support/table.rs"]
mod table;
use table::{best_of, peak};

/// Value reference of the parameter `damper_model` (in the parameter block).
fn damper_model_vr() -> u32 {
    TunableDamperVars::vr_of("damper_model").expect("damper_model")
}

type D = TunableDamper;

const W: f64 = 2.0 * PI * 5.0;
const Z: f64 = 0.05;
const H: f64 = 1e-3;
const STEPS: usize = 10_000;

/// An initialized instance of `M` with the Integer parameters `ints` (`(vr, value)`) and the
/// tolerance (`None`: the default experiment's).
fn instance<M: Model>(ints: &[(u32, i32)], tolerance: Option<f64>) -> Fmu {
    let fmu = Fmu::of::<M>();
    assert_eq!(fmu.setup_experiment(tolerance, 0.0, None), FMI2_OK);
    assert_eq!(fmu.enter_init(), FMI2_OK);
    for &(r, i) in ints {
        assert_eq!(fmu.set_integers(&[r], &[i]), FMI2_OK);
    }
    assert_eq!(fmu.exit_init(), FMI2_OK);
    fmu
}

/// `(z, zdot)` and their derivatives at `t`.
fn inputs(t: f64) -> ([f64; 2], [f64; 2]) {
    let (s, co) = (W * t).sin_cos();
    ([Z * s, Z * W * co], [Z * W * co, -Z * W * W * s])
}

/// [`inputs`] as the physics takes them: the values and their rates, the rates zero when the
/// inputs are held over the step.
fn physics_inputs(t: f64, derivatives: bool) -> (DamperInputs, DamperInputs) {
    let (u, du) = inputs(t);
    let du = if derivatives { du } else { [0.0; 2] };
    let inp = |v: [f64; 2]| DamperInputs {
        z: v[0],
        zdot: v[1],
    };
    (inp(u), inp(du))
}

/// One communication step at time `t`; returns `f` after it.
#[inline]
fn step(fmu: &Fmu, t: f64, derivatives: bool) -> f64 {
    let (u, du) = inputs(t);
    let vrs = [vr::z, vr::zdot];
    fmu.set_reals(&vrs, &u);
    if derivatives {
        fmu.set_input_derivatives(&vrs, &[1, 1], &du);
    }
    assert_eq!(fmu.step(t, H), FMI2_OK);
    fmu.get_real(vr::f).1
}

/// 10 s of variant `code` (5 or 6) through the C API; the force at every communication point.
pub fn fmu_run(code: i32, derivatives: bool, tolerance: Option<f64>) -> Vec<f64> {
    let fmu = instance::<D>(&[(damper_model_vr(), code)], tolerance);
    (0..STEPS)
        .map(|k| step(&fmu, k as f64 * H, derivatives))
        .collect()
}

/// The same run on the physics level (no FMI layer), for the work counts per step.
fn counts(derivatives: bool) -> [f64; 5] {
    let mut d = HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, 1e-4).unwrap();
    for k in 0..STEPS {
        let t = k as f64 * H;
        let (u, du) = physics_inputs(t, derivatives);
        d.advance(t, H, u, du).unwrap();
    }
    let s = d.stats();
    [s.steps, s.rejected, s.rhs, s.jacobians, s.lus].map(|x| x as f64 / STEPS as f64)
}

/// The previous path: the same model in diffsol TR-BDF2, one fresh solver per interval.
/// Returns the force at every communication point and the steps per communication step.
fn diffsol_run(derivatives: bool) -> (Vec<f64>, f64) {
    let model = ReliefDamperModel::new(ReliefDamperParams::default()).unwrap();
    let y0 = model.equilibrium_state();
    let opts = diffsol_tr_bdf2::StiffOptions::new(1e-4, model.nominal_scales());
    let sys = Driven::new(model, 0.0, DamperInputs::default(), DamperInputs::default());
    let mut integ = diffsol_tr_bdf2::StiffIntegrator::new(sys, 0.0, &y0, opts).unwrap();
    let mut f = Vec::with_capacity(STEPS);
    for k in 0..STEPS {
        let t = k as f64 * H;
        let (u, du) = physics_inputs(t, derivatives);
        integ.system_mut().set_inputs(t, u, du);
        integ.advance(t + H).unwrap();
        f.push(integ.system().model().outputs(integ.y()).f);
    }
    let steps = integ.state().n_steps as f64 / STEPS as f64;
    (f, steps)
}

fn table() {
    table::header(
        &format!("TunableDamper variant 5, z = {Z} sin(2 pi 5 t), 10 s in 1 ms steps, rtol 1e-4"),
        "peak |f|",
    );
    for derivatives in [true, false] {
        let how = if derivatives { "derivatives" } else { "held" };
        let reference = peak(&fmu_run(5, derivatives, Some(1e-10)));
        let (secs, f) = best_of(3, || fmu_run(5, derivatives, None));
        let c = counts(derivatives);
        let (old_secs, (old_f, old_steps)) = best_of(1, || diffsol_run(derivatives));
        let path = format!("ROS34PW2, FMI, {how}");
        let ratio = Some(old_secs / secs);
        table::row(
            &path,
            secs,
            STEPS,
            &c,
            peak(&f),
            (peak(&f) - reference).abs() / reference,
            ratio,
        );
        let path = format!("diffsol TR-BDF2 (before), {how}");
        let dev = (peak(&old_f) - reference).abs() / reference;
        table::row(
            &path,
            old_secs,
            STEPS,
            &[old_steps],
            peak(&old_f),
            dev,
            None,
        );
    }
}

/// `fmi2SetReal(inputs)` + `fmi2DoStep` through the C API, `k` advancing.
fn set_and_step(fmu: &Fmu, inputs: &[u32], k: &mut u64) {
    let h = 1e-4;
    let (s, co) = (20.0 * *k as f64 * h).sin_cos();
    fmu.set_reals(inputs, &[0.05 * s, co]);
    assert_eq!(fmu.step(*k as f64 * h, h), FMI2_OK);
    *k += 1;
}

fn bench(c: &mut Criterion) {
    assert_eq!(D::INFO.default_experiment.3, 1e-4, "default tolerance");
    let mut g = c.benchmark_group("fmi2SetReal(2 inputs) + fmi2DoStep");
    for (code, name) in [
        (1, "TunableDamper 1 fixed orifice"),
        (2, "TunableDamper 2 ideal pressure-limited"),
        (3, "TunableDamper 3 on-off I"),
        (4, "TunableDamper 4 on-off II"),
    ] {
        let fmu = instance::<D>(&[(damper_model_vr(), code)], None);
        let mut k = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| set_and_step(&fmu, &[vr::z, vr::zdot], &mut k))
        });
    }
    let fmu = instance::<TireRoad>(&[], None);
    let mut k = 0u64;
    g.bench_function("TireRoad flat (layer baseline)", |b| {
        b.iter(|| set_and_step(&fmu, &[tvr::x_u, tvr::xdot_u], &mut k))
    });
    drop(fmu);
    g.finish();

    let mut g = c.benchmark_group("TunableDamper doStep with fmi2GetReal (variants 1-4)");
    for code in 1..=4 {
        let fmu = instance::<D>(&[(damper_model_vr(), code)], None);
        let mut k = 0u64;
        g.bench_function(format!("variant {code}"), |b| {
            b.iter(|| {
                let f = step(&fmu, k as f64 * H, false);
                k += 1;
                black_box(f)
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("TunableDamper variant 5");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function(
        "10 s of z = 0.05 sin(2 pi 5 t), 1 ms steps, rtol 1e-4, input derivatives",
        |b| b.iter(|| black_box(fmu_run(5, true, None))),
    );
    g.bench_function(
        "10 s of z = 0.05 sin(2 pi 5 t), 1 ms steps, rtol 1e-4, inputs held",
        |b| b.iter(|| black_box(fmu_run(5, false, None))),
    );
    g.finish();
}

criterion_group!(benches, bench);

fn main() {
    // `--table` prints the table only (fast, for the README); otherwise table + criterion.
    table();
    if std::env::args().any(|a| a == "--table") {
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
