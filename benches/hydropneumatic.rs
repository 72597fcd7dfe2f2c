//! HydroPneumaticSuspension, variant 4 (tunable, higher order: 10 strut states, the body
//! adds 8 in a coupled run), under prescribed `z_l = -z_r = 0.02 sin(2 pi 2 t)`: 10 s with
//! 1 ms communication steps at the default tolerance (1e-4), through the `Model` trait in
//! this process (one core). Target (issue 6): at least 500 times faster than real time.
//!
//! `cargo bench --bench hydropneumatic` prints the real-time factor and runs criterion.
//! With `HYDRO_BENCH_OUT=file.json` it instead writes `{rtol: {"seconds", "f_r"}}` for
//! rtol 1e-4, 1e-6 and 1e-8 (the force at every communication point) and exits: that is
//! what `benches/hydro_scipy.py` compares against SciPy's Radau.

use std::f64::consts::PI;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use suspension::components::HydroPneumaticSuspension;
use suspension::components::hydropneumatic::vr;
use suspension::model::{Context, Model, Severity, Value, VarStore};

const H: f64 = 1e-3;
const N: usize = 10_000;

/// Runs the 10 s scenario; returns the right strut force at every communication point.
fn run(rtol: f64) -> Vec<f64> {
    run_counted(rtol).0
}

/// As [`run`], with the internal steps of the stiff integrator per communication step.
fn run_counted(rtol: f64) -> (Vec<f64>, f64) {
    let mut m = HydroPneumaticSuspension::new();
    m.vars_mut().suspension_model = 4;
    let mut sink = |_: Severity, _: &str| {};
    m.initialize(&mut Context::new(0.0, 0.0, rtol, &[], &mut sink))
        .unwrap();
    let n_vars = <HydroPneumaticSuspension as Model>::Vars::VARS.len();
    let mut der = vec![0.0; n_vars];
    let mut f = Vec::with_capacity(N);
    let w = 2.0 * PI * 2.0;
    for k in 0..N {
        let t = k as f64 * H;
        let (s, c) = (w * t).sin_cos();
        let (z, zd, zdd) = (0.02 * s, 0.02 * w * c, -0.02 * w * w * s);
        let v = m.vars_mut();
        for (r, x) in [
            (vr::z_l, -z),
            (vr::zdot_l, -zd),
            (vr::z_r, z),
            (vr::zdot_r, zd),
        ] {
            v.set(r, Value::Real(x));
        }
        (der[vr::z_l as usize], der[vr::zdot_l as usize]) = (-zd, -zdd);
        (der[vr::z_r as usize], der[vr::zdot_r as usize]) = (zd, zdd);
        m.do_step(&mut Context::new(t, H, rtol, &der, &mut sink))
            .unwrap();
        let v = m.vars_mut();
        let (zn, zdn) = (z + H * zd, zd + H * zdd);
        for (r, x) in [
            (vr::z_l, -zn),
            (vr::zdot_l, -zdn),
            (vr::z_r, zn),
            (vr::zdot_r, zdn),
        ] {
            v.set(r, Value::Real(x));
        }
        m.update_outputs(t + H).unwrap();
        f.push(m.vars().f_r);
    }
    (f, m.internal_steps() as f64 / N as f64)
}

fn timed(rtol: f64) -> (f64, Vec<f64>) {
    let best = (0..3)
        .map(|_| {
            let start = Instant::now();
            let f = run(rtol);
            (start.elapsed().as_secs_f64(), f)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    best
}

fn bench(c: &mut Criterion) {
    let (secs, _) = timed(1e-4);
    let steps = run_counted(1e-4).1;
    println!(
        "HydroPneumaticSuspension variant 4, 10 s at 1 ms, rtol 1e-4: {:.2} ms, {:.0} x real time (target >= 500), {steps:.2} integrator steps per communication step, {:.2} us per step",
        secs * 1e3,
        10.0 / secs,
        secs / (steps * N as f64) * 1e6
    );
    let mut g = c.benchmark_group("hydropneumatic");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("variant4_10s_1ms_rtol1e-4", |b| b.iter(|| run(1e-4)));
    g.finish();
}

criterion_group!(benches, bench);

fn main() {
    if let Some(path) = std::env::var_os("HYDRO_BENCH_OUT") {
        let items: Vec<String> = [1e-4, 1e-6, 1e-8]
            .iter()
            .map(|&rtol| {
                let (secs, f) = timed(rtol);
                let f: Vec<String> = f.iter().map(|x| format!("{x:e}")).collect();
                format!(
                    "\"{rtol:e}\": {{\"seconds\": {secs:e}, \"f_r\": [{}]}}",
                    f.join(",")
                )
            })
            .collect();
        std::fs::write(path, format!("{{{}}}", items.join(","))).unwrap();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
