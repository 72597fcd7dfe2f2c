//! HydroPneumaticSuspension, variant 4 (tunable, higher order: 10 strut states, the body
//! adds 8 in a coupled run), under prescribed `z_l = -z_r = 0.02 sin(2 pi 2 t)`: 10 s with
//! 1 ms communication steps at the default tolerance (1e-4), through the C API of the shared
//! test harness (`tests/support`: the generic layer's functions behind C function pointers,
//! exactly what the exported `fmi2*` symbols are) in this process (one core), driven two
//! ways: with input derivatives (`fmi2SetReal` + `fmi2SetRealInputDerivatives` +
//! `fmi2DoStep`), and with the inputs held over each step (`fmi2SetReal` + `fmi2DoStep`, as FMPy's `simulate_fmu` and
//! libcosim drive an FMU). Targets: at least 500 x real time with derivatives and
//! 4 x the previous diffsol path; 250 x with the inputs held. The same runs of variant 5
//! (interconnected compliant struts without valves, 6 states) follow in the table and in
//! criterion.
//!
//! `cargo bench --bench hydropneumatic` prints a table (time per communication step,
//! real-time factor, solver steps, right-hand sides, Jacobians and LUs per communication step,
//! peak force and its deviation from a 1e-10 run, ratio to the previous integrator: diffsol
//! TR-BDF2 rebuilt per interval, `benches/support/diffsol_tr_bdf2.rs`, on the same model and
//! inputs without the FMI layer) and runs criterion; `-- --table` prints the table only.
//! With `HYDRO_BENCH_OUT=file.json` it instead writes `{rtol: {"seconds", "f_r"}}` for
//! rtol 1e-4, 1e-6 and 1e-8 (the force at every communication point, with derivatives) and
//! exits: that is what `benches/hydro_scipy.py` compares against SciPy's Radau.

use std::f64::consts::PI;
use std::time::Duration;

use criterion::{Criterion, criterion_group};
use suspension::components::HydroPneumaticSuspension;
use suspension::components::hydropneumatic::{HydroVars, vr};
use suspension::model::{Model, VarStore};
use suspension::physics::hydropneumatic::{HydroParams, HydroStruts, StrutInputs, SuspensionModel};
use suspension::physics::stiff::Driven;

#[path = "../tests/support/mod.rs"]
mod support;
use support::{FMI2_OK, Fmu};
#[path = "support/diffsol_tr_bdf2.rs"]
mod diffsol_tr_bdf2;
#[path = "support/table.rs"]
mod table;
use table::{best_of, peak};

type M = HydroPneumaticSuspension;

const H: f64 = 1e-3;
const N: usize = 10_000;
const W: f64 = 2.0 * PI * 2.0;
const A: f64 = 0.02;

/// `[z_l, zdot_l, z_r, zdot_r]` and their derivatives at `t`.
fn inputs(t: f64) -> ([f64; 4], [f64; 4]) {
    let (s, c) = (W * t).sin_cos();
    let (z, zd, zdd) = (A * s, A * W * c, -A * W * W * s);
    ([-z, -zd, z, zd], [-zd, -zdd, zd, zdd])
}

/// An initialized instance of variant `variant` at tolerance `rtol`, through the C API of
/// the shared harness (`tests/support`).
fn instance(variant: i32, rtol: f64) -> Fmu {
    let fmu = Fmu::of::<M>();
    assert_eq!(fmu.setup_experiment(Some(rtol), 0.0, None), FMI2_OK);
    assert_eq!(fmu.enter_init(), FMI2_OK);
    assert_eq!(
        fmu.set_integers(&[HydroVars::vr_of("suspension_model").unwrap()], &[variant]),
        FMI2_OK
    );
    assert_eq!(fmu.exit_init(), FMI2_OK);
    fmu
}

/// Runs the 10 s scenario; returns the right strut force at every communication point.
fn run(variant: i32, rtol: f64, derivatives: bool) -> Vec<f64> {
    let fmu = instance(variant, rtol);
    let vrs = input_vrs();
    let orders = [1; 4];
    let mut f = Vec::with_capacity(N);
    for k in 0..N {
        let t = k as f64 * H;
        let (u, du) = inputs(t);
        fmu.set_reals(&vrs, &u);
        if derivatives {
            fmu.set_input_derivatives(&vrs, &orders, &du);
        }
        assert_eq!(fmu.step(t, H), FMI2_OK);
        f.push(fmu.get_real(vr::f_r).1);
    }
    f
}

fn struts(variant: i32) -> HydroStruts {
    let model = <SuspensionModel as suspension::params::ParamEnum>::from_index(variant).unwrap();
    HydroStruts::new(HydroParams::default(), model).unwrap()
}

fn strut_inputs(u: [f64; 4]) -> StrutInputs {
    StrutInputs::from_array(u)
}

/// The value references of the inputs `[z_l, zdot_l, z_r, zdot_r]` (the signal block's order).
fn input_vrs() -> [u32; 4] {
    std::array::from_fn(|k| vr::u::FIRST + k as u32)
}

/// The work counts per communication step of the same run, through the `Model` trait.
fn counts(variant: i32, derivatives: bool) -> [f64; 5] {
    use suspension::model::{Context, Severity, Value};
    let mut m = M::new();
    let r = HydroVars::vr_of("suspension_model").unwrap();
    assert!(m.vars_mut().set(r, Value::Integer(variant)));
    let mut sink = |_: Severity, _: &str| {};
    m.initialize(&mut Context::new(0.0, 0.0, 1e-4, &[], &mut sink))
        .unwrap();
    let vrs = input_vrs();
    let mut der = vec![0.0; <M as Model>::Vars::vars().len()];
    for k in 0..N {
        let t = k as f64 * H;
        let (u, du) = inputs(t);
        for i in 0..4 {
            m.vars_mut().set(vrs[i], Value::Real(u[i]));
            der[vrs[i] as usize] = if derivatives { du[i] } else { 0.0 };
        }
        m.do_step(&mut Context::new(t, H, 1e-4, &der, &mut sink))
            .unwrap();
    }
    let s = m.integrator_stats();
    [s.steps, s.rejected, s.rhs, s.jacobians, s.lus].map(|x| x as f64 / N as f64)
}

/// The previous path: diffsol TR-BDF2, a fresh solver per interval, same model and inputs.
fn diffsol_run(variant: i32, derivatives: bool) -> (Vec<f64>, f64) {
    let st = struts(variant);
    let y0 = st.quasi_static_state(0.0, 0.0).unwrap();
    let opts = diffsol_tr_bdf2::StiffOptions::new(1e-4, st.nominal_magnitudes());
    let sys = Driven::new(st, 0.0, StrutInputs::default(), StrutInputs::default());
    let mut integ = diffsol_tr_bdf2::StiffIntegrator::new(sys, 0.0, &y0, opts).unwrap();
    let mut f = Vec::with_capacity(N);
    for k in 0..N {
        let t = k as f64 * H;
        let (u, du) = inputs(t);
        let du = if derivatives { du } else { [0.0; 4] };
        integ
            .system_mut()
            .set_inputs(t, strut_inputs(u), strut_inputs(du));
        integ.advance(t + H).unwrap();
        let end = integ.system().inputs_at(t + H);
        f.push(integ.system().model().outputs(integ.y(), &end).unwrap().f_r);
    }
    (f, integ.state().n_steps as f64 / N as f64)
}

/// Largest deviation from `reference` relative to its peak.
fn deviation(f: &[f64], reference: &[f64]) -> f64 {
    f.iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / peak(reference)
}

fn tables() {
    for variant in [4, 5] {
        variant_table(variant);
    }
}

fn variant_table(variant: i32) {
    table::header(
        &format!(
            "HydroPneumaticSuspension variant {variant}, z_l = -z_r = {A} sin(2 pi 2 t), 10 s in 1 ms steps, rtol 1e-4"
        ),
        "peak |f_r|",
    );
    for derivatives in [true, false] {
        let how = if derivatives { "derivatives" } else { "held" };
        let reference = run(variant, 1e-10, derivatives);
        let (secs, f) = best_of(3, || run(variant, 1e-4, derivatives));
        let c = counts(variant, derivatives);
        let (old_secs, (old_f, old_steps)) = best_of(1, || diffsol_run(variant, derivatives));
        let path = format!("ROS34PW2, FMI, {how}");
        let ratio = Some(old_secs / secs);
        table::row(
            &path,
            secs,
            N,
            &c,
            peak(&f),
            deviation(&f, &reference),
            ratio,
        );
        let path = format!("diffsol TR-BDF2 (before), {how}");
        let dev = deviation(&old_f, &reference);
        table::row(&path, old_secs, N, &[old_steps], peak(&old_f), dev, None);
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("hydropneumatic");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for variant in [4, 5] {
        g.bench_function(
            format!("variant{variant}_10s_1ms_rtol1e-4_derivatives"),
            |b| b.iter(|| run(variant, 1e-4, true)),
        );
        g.bench_function(format!("variant{variant}_10s_1ms_rtol1e-4_held"), |b| {
            b.iter(|| run(variant, 1e-4, false))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);

fn main() {
    if let Some(path) = std::env::var_os("HYDRO_BENCH_OUT") {
        let items: Vec<String> = [1e-4, 1e-6, 1e-8]
            .iter()
            .map(|&rtol| {
                let (secs, f) = best_of(3, || run(4, rtol, true));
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
    tables();
    if std::env::args().any(|a| a == "--table") {
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
