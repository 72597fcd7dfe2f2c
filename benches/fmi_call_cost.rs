//! Instructions of the FMI layer per communication step (gungraun: callgrind, one-shot, the
//! change from the last run printed beside each figure).
//!
//! `comm_step`: one communication step of `TireRoad` (2 inputs, 5 outputs: `f`, `x_r`,
//! `xdot_r`, `xddot_r` Real and `contact` Boolean) as a master drives it, through the C
//! functions of the layer (the harness's `extern "C"` shims over `fmi2::api` / `fmi3::api`,
//! exactly what the exported symbols are), against its baseline, the model's own work:
//!
//! - `fmi2_derivatives`: `fmi2SetReal` of the 2 inputs, `fmi2SetRealInputDerivatives` of
//!   both, `fmi2DoStep`, `fmi2GetReal` of the 4 Real outputs (the inputs extrapolated over
//!   the step, as `cosim` drives a slave);
//! - `fmi2_held`: the same without the derivatives (inputs held, as FMPy and libcosim drive
//!   an FMU);
//! - `fmi3_held`: `fmi3SetFloat64`, `fmi3DoStep`, `fmi3GetFloat64` (FMI 3.0 Co-Simulation
//!   holds its inputs);
//! - `model_only` `derivatives` and `held`: the model alone, `Model::do_step` and
//!   `Model::update_outputs` with the same inputs (what no FMI layer can avoid).
//!
//! The layer's own work per step is a path's count minus the model's of the same way
//! (`compare_by_id` prints each difference). Every case starts from an instance already
//! [`WARM`] steps into the run (set-up not counted), so the step measured is a steady one.
//!
//! `do_step`: `fmi2DoStep` and `fmi3DoStep` alone of every FMU, inputs held.
//!
//! `every_fmu`: one whole communication step of every FMU, every Real input set and every
//! Real output read, the three ways of `comm_step` (`fmi2_derivatives_of`, `fmi2_held_of`,
//! `fmi3_held_of`): the layer's code is generic over the model, so a change that helps
//! TireRoad is checked on every variable table.
//!
//! ```text
//! cargo install --locked --version 0.20.1 gungraun-runner   # once; matches the library
//! cargo bench --bench fmi_call_cost
//! ```
//! (the test suite does not need the runner: `tools/test.sh` never runs this benchmark).

use std::hint::black_box;

use gungraun::{library_benchmark, library_benchmark_group, main};
use suspension::components::TireRoad;
use suspension::model::{Context, Model, Severity, VarStore};

#[path = "../tests/support/mod.rs"]
mod support;
use support::fmi3::{FMI3_OK, FMI3_TRUE, Fmu3, every_fmu3};
use support::{FMI2_OK, FMI2_TRUE, Fmu, every_fmu};

/// Communication step of the quarter-car design map (0.1 ms).
const H: f64 = 1e-4;
/// Steps taken before the measured one.
const WARM: usize = 100;
/// The Real inputs of `TireRoad` a master links, and its Real outputs.
const INPUTS: [&str; 2] = ["x_u", "xdot_u"];
const OUTPUTS: [&str; 4] = ["f", "x_r", "xdot_r", "xddot_r"];

/// The inputs at step `k`: a wheel moving on a sine (displacement, velocity).
fn inputs_at(k: usize) -> [f64; 2] {
    let w = 2.0 * std::f64::consts::PI * 1.5;
    let t = k as f64 * H;
    [1e-2 * (w * t).sin(), 1e-2 * w * (w * t).cos()]
}

/// The derivatives of [`inputs_at`] (velocity, acceleration).
fn rates_at(k: usize) -> [f64; 2] {
    let w = 2.0 * std::f64::consts::PI * 1.5;
    let t = k as f64 * H;
    [1e-2 * w * (w * t).cos(), -1e-2 * w * w * (w * t).sin()]
}

/// A master's state for one instance: the value references, the next step and a buffer for
/// the outputs.
struct Master<F> {
    fmu: F,
    inputs: [u32; 2],
    outputs: [u32; 4],
    orders: [i32; 2],
    /// The inputs of step `k` and their derivatives (computed before the step: the
    /// master's own work is not the layer's).
    u: [f64; 2],
    du: [f64; 2],
    y: [f64; 4],
    k: usize,
}

impl<F> Master<F> {
    /// Step on to `k + 1`: the next inputs.
    fn next(&mut self) {
        self.k += 1;
        (self.u, self.du) = (inputs_at(self.k), rates_at(self.k));
    }
}

/// One FMI 2.0 communication step; with `rates`, the inputs come with their derivatives.
#[inline(always)]
fn step2(m: &mut Master<Fmu>, rates: bool) {
    let (api, c, k) = (m.fmu.api, m.fmu.c, m.k);
    let mut ok = true;
    unsafe {
        ok &= (api.set_real)(c, m.inputs.as_ptr(), 2, m.u.as_ptr()) == FMI2_OK;
        if rates {
            let (vr, o) = (m.inputs.as_ptr(), m.orders.as_ptr());
            ok &= (api.set_real_input_derivatives)(c, vr, 2, o, m.du.as_ptr()) == FMI2_OK;
        }
        ok &= (api.do_step)(c, k as f64 * H, H, FMI2_TRUE) == FMI2_OK;
        ok &= (api.get_real)(c, m.outputs.as_ptr(), 4, m.y.as_mut_ptr()) == FMI2_OK;
    }
    assert!(ok, "{:?}", m.fmu.messages());
}

/// One FMI 3.0 communication step (inputs held).
#[inline(always)]
fn step3(m: &mut Master<Fmu3>) {
    let (api, c, k) = (m.fmu.api, m.fmu.c, m.k);
    let (mut event, mut terminate, mut early, mut last) = (0, 0, 0, 0.0);
    let mut ok = true;
    unsafe {
        ok &= (api.set_float64)(c, m.inputs.as_ptr(), 2, m.u.as_ptr(), 2) == FMI3_OK;
        let (e, s, r) = (&mut event, &mut terminate, &mut early);
        ok &= (api.do_step)(c, k as f64 * H, H, FMI3_TRUE, e, s, r, &mut last) == FMI3_OK;
        ok &= (api.get_float64)(c, m.outputs.as_ptr(), 4, m.y.as_mut_ptr(), 4) == FMI3_OK;
    }
    assert!(ok, "{:?}", m.fmu.messages());
}

fn vrs<const N: usize>(names: [&str; N], offset: u32) -> [u32; N] {
    let vars = <TireRoad as Model>::Vars::vars();
    names.map(|n| vars.iter().find(|v| v.name == n).expect(n).vr + offset)
}

/// A master of `fmu` (value references numbered from `offset`), [`WARM`] steps (`step`)
/// into the run.
fn warmed<F>(fmu: F, offset: u32, step: impl Fn(&mut Master<F>)) -> Box<Master<F>> {
    let mut m = Master {
        fmu,
        inputs: vrs(INPUTS, offset),
        outputs: vrs(OUTPUTS, offset),
        orders: [1; 2],
        u: inputs_at(0),
        du: rates_at(0),
        y: [0.0; 4],
        k: 0,
    };
    for _ in 0..WARM {
        step(&mut m);
        m.next();
    }
    Box::new(m)
}

fn fmi2(rates: bool) -> Box<Master<Fmu>> {
    let fmu = Fmu::of::<TireRoad>();
    fmu.initialize();
    warmed(fmu, 0, |m| step2(m, rates))
}

fn fmi3() -> Box<Master<Fmu3>> {
    let fmu = Fmu3::with_logging(
        support::Target::of::<TireRoad>(),
        support::fmi3::Api3::of::<TireRoad>(),
        false,
    );
    fmu.initialize();
    warmed(fmu, suspension::fmi3::value_reference(0), step3)
}

/// The model alone at step `k`, what no FMI layer can avoid: the inputs stored in their
/// fields, `Model::do_step` over the step with their derivatives (zero when held), the
/// inputs moved to the end of the step, the outputs evaluated there and read from their
/// fields.
struct Bare {
    model: TireRoad,
    du: Vec<f64>,
    u: [f64; 2],
    rates: bool,
    k: usize,
}

#[inline(always)]
fn step_model(b: &mut Bare) {
    let (k, [x_u, xdot_u]) = (b.k, b.u);
    {
        let v = b.model.vars_mut();
        (v.u.x_u, v.u.xdot_u) = (x_u, xdot_u);
    }
    let mut log = |_: Severity, _: &str| {};
    let mut ctx = Context::new(k as f64 * H, H, 1e-6, &b.du, &mut log);
    b.model.do_step(&mut ctx).expect("do_step");
    if b.rates {
        let v = b.model.vars_mut();
        v.u.x_u += H * b.du[0];
        v.u.xdot_u += H * b.du[1];
    }
    b.model.update_outputs((k + 1) as f64 * H).expect("outputs");
    let v = b.model.vars();
    black_box(v.y.to_array());
}

/// The step after `b`'s: the inputs (and rates) of step `k + 1`.
fn next_bare(b: &mut Bare) {
    b.k += 1;
    b.u = inputs_at(b.k);
    if b.rates {
        let [r0, r1] = rates_at(b.k);
        let [i0, i1] = vrs(INPUTS, 0);
        (b.du[i0 as usize], b.du[i1 as usize]) = (r0, r1);
    }
}

fn bare(rates: bool) -> Box<Bare> {
    let mut model = TireRoad::new();
    let mut log = |_: Severity, _: &str| {};
    model
        .initialize(&mut Context::new(0.0, 0.0, 1e-6, &[], &mut log))
        .expect("initialize");
    let mut b = Bare {
        model,
        du: vec![0.0; <TireRoad as Model>::Vars::vars().len()],
        u: inputs_at(0),
        rates,
        k: 0,
    };
    b.k = usize::MAX;
    next_bare(&mut b);
    for _ in 0..WARM {
        step_model(&mut b);
        next_bare(&mut b);
    }
    Box::new(b)
}

#[library_benchmark]
#[bench::derivatives(args = (true), setup = fmi2)]
fn fmi2_derivatives(mut m: Box<Master<Fmu>>) -> Box<Master<Fmu>> {
    step2(&mut m, true);
    m
}

#[library_benchmark]
#[bench::held(args = (false), setup = fmi2)]
fn fmi2_held(mut m: Box<Master<Fmu>>) -> Box<Master<Fmu>> {
    step2(&mut m, false);
    m
}

#[library_benchmark]
#[bench::held(args = (), setup = fmi3)]
fn fmi3_held(mut m: Box<Master<Fmu3>>) -> Box<Master<Fmu3>> {
    step3(&mut m);
    m
}

#[library_benchmark]
#[bench::derivatives(args = (true), setup = bare)]
#[bench::held(args = (false), setup = bare)]
fn model_only(mut b: Box<Bare>) -> Box<Bare> {
    step_model(&mut b);
    b
}

library_benchmark_group!(
    name = comm_step;
    compare_by_id = true;
    benchmarks = fmi2_derivatives, fmi2_held, fmi3_held, model_only
);

/// Set every Real input of `target` to 1e-3 (`set`) and take [`WARM`] steps of its default
/// experiment (`step`, both calls answering OK: statuses 0 in either version); the time
/// reached.
fn warm_up(
    target: &support::Target,
    set: impl Fn(&[u32], &[f64]) -> i32,
    step: impl Fn(f64, f64) -> i32,
) -> f64 {
    let (inputs, h) = (
        target.vrs(suspension::model::Causality::Input, true),
        target.step,
    );
    assert_eq!(set(&inputs, &vec![1e-3; inputs.len()]), FMI2_OK);
    for k in 0..WARM {
        assert_eq!(step(k as f64 * h, h), FMI2_OK);
    }
    WARM as f64 * h
}

/// An initialized FMI 2.0 instance of FMU `id`, inputs set to 1e-3 and held, [`WARM`]
/// steps of its default experiment into the run.
fn warm2(id: &str) -> Box<(Fmu, f64)> {
    let target = every_fmu().into_iter().find(|t| t.identifier == id);
    let f = Fmu::new(target.expect("identifier"));
    f.initialize();
    let t = warm_up(&f.target, |vrs, u| f.set_reals(vrs, u), |t, h| f.step(t, h));
    Box::new((f, t))
}

/// [`warm2`] in FMI 3.0.
fn warm3(id: &str) -> Box<(Fmu3, f64)> {
    let pair = every_fmu3().into_iter().find(|(t, _)| t.identifier == id);
    let (target, api) = pair.expect("identifier");
    let f = Fmu3::with_logging(target, api, false);
    f.initialize();
    let t = warm_up(
        &f.target,
        |vrs, u| f.set_float64s(vrs, u),
        |t, h| f.step(t, h),
    );
    Box::new((f, t))
}

#[library_benchmark]
#[benches::fmu(
    args = ["TireRoad", "TunableDamper", "EmActuator", "SdofBody", "QuarterCarBody", "PitchPlaneBody", "RollPlaneBody", "HydroPneumaticSuspension"],
    setup = warm2
)]
fn fmi2_do_step(ft: Box<(Fmu, f64)>) -> Box<(Fmu, f64)> {
    assert_eq!(ft.0.step(black_box(ft.1), ft.0.target.step), FMI2_OK);
    ft
}

#[library_benchmark]
#[benches::fmu(
    args = ["TireRoad", "TunableDamper", "EmActuator", "SdofBody", "QuarterCarBody", "PitchPlaneBody", "RollPlaneBody", "HydroPneumaticSuspension"],
    setup = warm3
)]
fn fmi3_do_step(ft: Box<(Fmu3, f64)>) -> Box<(Fmu3, f64)> {
    assert_eq!(ft.0.step(black_box(ft.1), ft.0.target.step), FMI3_OK);
    ft
}

library_benchmark_group!(
    name = do_step;
    benchmarks = fmi2_do_step, fmi3_do_step
);

/// Rate of every Real input in `every_fmu`'s derivative case (per second).
const RATE: f64 = 1e-2;

/// A master of one FMU of `every_fmu`: every Real input and output, a buffer for each.
struct Whole<F> {
    fmu: F,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    orders: Vec<i32>,
    u: Vec<f64>,
    du: Vec<f64>,
    y: Vec<f64>,
    h: f64,
    k: usize,
}

impl<F> Whole<F> {
    /// A master of `fmu` with the inputs at 1e-3 (`rates`: moving at [`RATE`] from there).
    fn new(fmu: F, target: &support::Target, rates: bool) -> Whole<F> {
        let inputs = target.vrs(suspension::model::Causality::Input, true);
        let outputs = target.vrs(suspension::model::Causality::Output, true);
        let n = inputs.len();
        Whole {
            fmu,
            orders: vec![1; n],
            u: vec![1e-3; n],
            du: vec![if rates { RATE } else { 0.0 }; n],
            y: vec![0.0; outputs.len()],
            inputs,
            outputs,
            h: target.step,
            k: 0,
        }
    }

    /// The inputs of the next step (held inputs stay; moving ones follow [`RATE`]).
    fn next(&mut self) {
        self.k += 1;
        let t = self.k as f64 * self.h;
        for (u, &d) in self.u.iter_mut().zip(&self.du) {
            *u = 1e-3 + d * t;
        }
    }
}

/// One FMI 2.0 step of [`Whole`]; with `rates`, the inputs come with their derivatives.
#[inline(always)]
fn whole2(m: &mut Whole<Fmu>, rates: bool) {
    let (f, t) = (&m.fmu, m.k as f64 * m.h);
    let mut ok = f.set_reals(&m.inputs, &m.u) == FMI2_OK;
    if rates {
        ok &= f.set_input_derivatives(&m.inputs, &m.orders, &m.du) == FMI2_OK;
    }
    ok &= f.step(t, m.h) == FMI2_OK;
    ok &= f.get_reals_into(&m.outputs, &mut m.y) == FMI2_OK;
    assert!(ok, "{}: {:?}", f.target.identifier, f.messages());
}

/// One FMI 3.0 step of [`Whole`] (inputs held).
#[inline(always)]
fn whole3(m: &mut Whole<Fmu3>) {
    let (f, t) = (&m.fmu, m.k as f64 * m.h);
    let mut ok = f.set_float64s(&m.inputs, &m.u) == FMI3_OK;
    ok &= f.step(t, m.h) == FMI3_OK;
    ok &= f.get_float64s_into(&m.outputs, &mut m.y) == FMI3_OK;
    assert!(ok, "{}: {:?}", f.target.identifier, f.messages());
}

/// An initialized FMI 2.0 master of FMU `id`, [`WARM`] steps into its default experiment.
fn whole2_of(id: &str, rates: bool) -> Box<Whole<Fmu>> {
    let target = every_fmu().into_iter().find(|t| t.identifier == id);
    let fmu = Fmu::new(target.expect("identifier"));
    fmu.initialize();
    let target = fmu.target;
    let mut m = Whole::new(fmu, &target, rates);
    for _ in 0..WARM {
        whole2(&mut m, rates);
        m.next();
    }
    Box::new(m)
}

fn whole2_derivatives(id: &str) -> Box<Whole<Fmu>> {
    whole2_of(id, true)
}

fn whole2_held(id: &str) -> Box<Whole<Fmu>> {
    whole2_of(id, false)
}

/// [`whole2_held`] in FMI 3.0.
fn whole3_held(id: &str) -> Box<Whole<Fmu3>> {
    let pair = every_fmu3().into_iter().find(|(t, _)| t.identifier == id);
    let (target, api) = pair.expect("identifier");
    let fmu = Fmu3::with_logging(target, api, false);
    fmu.initialize();
    let mut m = Whole::new(fmu, &target, false);
    for _ in 0..WARM {
        whole3(&mut m);
        m.next();
    }
    Box::new(m)
}

#[library_benchmark]
#[benches::fmu(
    args = ["TireRoad", "TunableDamper", "EmActuator", "SdofBody", "QuarterCarBody", "PitchPlaneBody", "RollPlaneBody", "HydroPneumaticSuspension"],
    setup = whole2_derivatives
)]
fn fmi2_derivatives_of(mut m: Box<Whole<Fmu>>) -> Box<Whole<Fmu>> {
    whole2(&mut m, true);
    m
}

#[library_benchmark]
#[benches::fmu(
    args = ["TireRoad", "TunableDamper", "EmActuator", "SdofBody", "QuarterCarBody", "PitchPlaneBody", "RollPlaneBody", "HydroPneumaticSuspension"],
    setup = whole2_held
)]
fn fmi2_held_of(mut m: Box<Whole<Fmu>>) -> Box<Whole<Fmu>> {
    whole2(&mut m, false);
    m
}

#[library_benchmark]
#[benches::fmu(
    args = ["TireRoad", "TunableDamper", "EmActuator", "SdofBody", "QuarterCarBody", "PitchPlaneBody", "RollPlaneBody", "HydroPneumaticSuspension"],
    setup = whole3_held
)]
fn fmi3_held_of(mut m: Box<Whole<Fmu3>>) -> Box<Whole<Fmu3>> {
    whole3(&mut m);
    m
}

library_benchmark_group!(
    name = every_fmu;
    benchmarks = fmi2_derivatives_of, fmi2_held_of, fmi3_held_of
);

main!(library_benchmark_groups = comm_step, do_step, every_fmu);
