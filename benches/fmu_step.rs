//! Cost of one `fmi2DoStep` of the explicit FMUs (the four bodies, `EmActuator`, `TireRoad`)
//! through the C API of the shared test harness (`tests/support`: the generic layer's
//! functions behind C function pointers, exactly what the exported `fmi2*` symbols are),
//! against two named baselines per body: the component's `Model::do_step` +
//! `update_outputs` called directly (no FMI layer), and the bare physics step. The
//! `TireRoad` doStep (flat road) is the baseline of the layer itself.
//!
//! Inputs are set once with a rate (`fmi2SetRealInputDerivatives`) and the FMU steps on from
//! there, as in a co-simulation with extrapolated inputs. Target: at most 150 ns
//! per body doStep.
//!
//! `cargo bench --bench fmu_step` (all), `cargo bench --bench fmu_step -- fmi2DoStep/`
//! (the C-API rows only); to profile one, e.g.
//! `cargo bench --bench fmu_step -- 'fmi2DoStep/RollPlaneBody$' --profile-time 10`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use suspension::components::{
    EmActuator, PitchPlaneBody, QuarterCarBody, RollPlaneBody, SdofBody, TireRoad,
};
use suspension::model::{Context, Model, Severity, Value, VarStore};
use suspension::physics::bodies as phys;
use suspension::physics::bodies::RigidBody as _;

#[path = "../tests/support/mod.rs"]
mod support;
use support::{FMI2_OK, Fmu, Target};

/// Communication step.
const H: f64 = 1e-3;
/// Steps of one run from rest (200 s): every benchmark starts over after this many, so that
/// the held forces and ramping inputs never drive a state to overflow however many
/// iterations criterion takes.
const RUN: u32 = 200_000;

/// The Real inputs of each body, set to 1 with rate 0.1 (SdofBody: every force and the base).
const SDOF: &[&str] = &["f_1", "f_2", "f_3", "x_1", "xdot_1"];
const QUARTER_CAR: &[&str] = &["f_s", "f_t"];
const PITCH_PLANE: &[&str] = &["f_s1", "f_s2", "f_t1", "f_t2"];
const ROLL_PLANE: &[&str] = &["f_l", "f_r", "f_tl", "f_tr", "a_lat_in"];

/// An initialized instance of `M` with the Real parameters `params`, the inputs `inputs` at
/// `value` with derivative `rate`.
fn instance<M: Model>(params: &[(&str, f64)], inputs: &[&str], value: f64, rate: f64) -> Fmu {
    let fmu = Fmu::of::<M>();
    assert_eq!(fmu.setup(), FMI2_OK);
    assert_eq!(fmu.enter_init(), FMI2_OK);
    for &(name, x) in params {
        assert_eq!(fmu.set_real(fmu.target.vr(name), x), FMI2_OK);
    }
    assert_eq!(fmu.exit_init(), FMI2_OK);
    let vrs: Vec<u32> = inputs.iter().map(|n| fmu.target.vr(n)).collect();
    assert_eq!(fmu.set_reals(&vrs, &vec![value; vrs.len()]), FMI2_OK);
    let orders = vec![1; vrs.len()];
    assert_eq!(
        fmu.set_input_derivatives(&vrs, &orders, &vec![rate; vrs.len()]),
        FMI2_OK
    );
    fmu
}

/// `fmi2DoStep` alone, stepping on from t = 0 (a fresh instance of `make` every [`RUN`]
/// steps); asserts every step succeeds.
fn bench_do_step(c: &mut Criterion, name: &str, make: impl Fn() -> Fmu) {
    let (mut fmu, mut k) = (make(), 0);
    c.bench_function(&format!("fmi2DoStep/{name}"), |b| {
        b.iter(|| {
            if k == RUN {
                (fmu, k) = (make(), 0);
            }
            assert_eq!(fmu.step(black_box(k as f64 * H), H), FMI2_OK);
            k += 1;
        })
    });
}

/// `Model::do_step` + `Model::update_outputs` of `M`, called directly, the inputs following
/// their rates to the end of each step as the FMI layer moves them.
fn bench_model<M: Model>(c: &mut Criterion, name: &str, inputs: &[&str]) {
    let target = Target::of::<M>();
    let mut m = M::new();
    let mut log = |_: Severity, _: &str| {};
    let mut du = vec![0.0; M::Vars::vars().len()];
    let vrs: Vec<u32> = inputs.iter().map(|n| target.vr(n)).collect();
    for &r in &vrs {
        du[r as usize] = 0.1;
    }
    let init = |m: &mut M| {
        for &r in &vrs {
            m.vars_mut().set(r, Value::Real(1.0));
        }
        m.initialize(&mut Context::new(0.0, 0.0, 1e-6, &[], &mut |_, _| {}))
            .unwrap();
    };
    init(&mut m);
    let (mut t, mut k) = (0.0, 0);
    c.bench_function(&format!("Model::do_step/{name}"), |b| {
        b.iter(|| {
            if k == RUN {
                (m, t, k) = (M::new(), 0.0, 0);
                init(&mut m);
            }
            k += 1;
            let mut ctx = Context::new(t, H, 1e-6, &du, &mut log);
            m.do_step(black_box(&mut ctx)).unwrap();
            for &r in &vrs {
                if let Some(Value::Real(u)) = m.vars().get(r) {
                    m.vars_mut().set(r, Value::Real(u + H * du[r as usize]));
                }
            }
            m.update_outputs(t + H).unwrap();
            t += H;
        })
    });
}

fn bodies(c: &mut Criterion) {
    bench_do_step(c, "TireRoad", || {
        instance::<TireRoad>(&[], &["x_u", "xdot_u"], 0.0, 0.0)
    });
    bench_do_step(c, "SdofBody", || instance::<SdofBody>(&[], SDOF, 1.0, 0.1));
    bench_do_step(c, "QuarterCarBody", || {
        instance::<QuarterCarBody>(&[], QUARTER_CAR, 1.0, 0.1)
    });
    bench_do_step(c, "PitchPlaneBody", || {
        instance::<PitchPlaneBody>(&[], PITCH_PLANE, 1.0, 0.1)
    });
    bench_do_step(c, "RollPlaneBody", || {
        instance::<RollPlaneBody>(&[], ROLL_PLANE, 1.0, 0.1)
    });
    // With the built-in turn (Fig. 6.7): the 10-state step, maneuver included.
    bench_do_step(c, "RollPlaneBody_turn", || {
        instance::<RollPlaneBody>(&[("a_lat", 1.0)], ROLL_PLANE, 1.0, 0.1)
    });
    bench_model::<SdofBody>(c, "SdofBody", SDOF);
    bench_model::<QuarterCarBody>(c, "QuarterCarBody", QUARTER_CAR);
    bench_model::<PitchPlaneBody>(c, "PitchPlaneBody", PITCH_PLANE);
    bench_model::<RollPlaneBody>(c, "RollPlaneBody", ROLL_PLANE);
}

/// The bare physics step of each body (`physics::bodies`), state and inputs held.
fn physics(c: &mut Criterion) {
    let mut g = c.benchmark_group("physics_step");
    let mut b = phys::SdofBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::SdofState::default(),
        phys::SdofInputs {
            f_1: 1.0,
            ..Default::default()
        },
    );
    let mut k = 0;
    g.bench_function("SdofBody", |bn| {
        bn.iter(|| {
            if k == RUN {
                (s, k) = (Default::default(), 0);
            }
            k += 1;
            b.step(black_box(&mut s), &i, &i, H).unwrap()
        })
    });
    let mut b = phys::QuarterCarBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::QuarterCarState::default(),
        phys::QuarterCarInputs { f_s: 1.0, f_t: 1.0 },
    );
    let mut k = 0;
    g.bench_function("QuarterCarBody", |bn| {
        bn.iter(|| {
            if k == RUN {
                (s, k) = (Default::default(), 0);
            }
            k += 1;
            b.step(black_box(&mut s), &i, &i, H).unwrap()
        })
    });
    let mut b = phys::PitchPlaneBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::PitchPlaneState::default(),
        phys::PitchPlaneInputs {
            f_s1: 1.0,
            ..Default::default()
        },
    );
    let mut k = 0;
    g.bench_function("PitchPlaneBody", |bn| {
        bn.iter(|| {
            if k == RUN {
                (s, k) = (Default::default(), 0);
            }
            k += 1;
            b.step(black_box(&mut s), &i, &i, H).unwrap()
        })
    });
    let i = phys::RollPlaneInputs {
        f_l: 1.0,
        ..Default::default()
    };
    for (name, a_lat) in [("RollPlaneBody", 0.0), ("RollPlaneBody_turn", 1.0)] {
        let mut b = phys::RollPlaneBody::new(phys::RollPlaneParams {
            a_lat,
            ..Default::default()
        })
        .unwrap();
        let mut s = phys::RollPlaneState::default();
        let mut k = 0;
        g.bench_function(name, |bn| {
            bn.iter(|| {
                if k == RUN {
                    (s, k) = (Default::default(), 0);
                }
                k += 1;
                b.step_at(black_box(&mut s), 1.0, &i, &i, H).unwrap()
            })
        });
    }
    g.finish();
}

/// EmActuator with the built-in control law (`control_mode = 2`), 0.1 ms steps: a master's
/// step (`fmi2SetReal` of the four kinematic inputs + `fmi2DoStep` + `fmi2GetReal(f)`),
/// `fmi2DoStep` alone, and the model alone.
fn em_actuator(c: &mut Criterion) {
    let h = 1e-4;
    let fmu = Fmu::of::<EmActuator>();
    let vr = |n: &str| fmu.target.vr(n);
    assert_eq!(fmu.set_integers(&[vr("control_mode")], &[2]), FMI2_OK);
    fmu.initialize();
    let (inputs, f) = ([vr("x"), vr("xdot"), vr("z"), vr("zdot")], vr("f"));
    let mut k = 0u64;
    c.bench_function("EmActuator/set_real+fmi2DoStep+get_real", |b| {
        b.iter(|| {
            let t = k as f64 * h;
            let s = (t * 7.0).sin() * 1e-3;
            fmu.set_reals(&inputs, &[s, s * 7.0, s * 0.5, s * 3.5]);
            assert_eq!(fmu.step(t, h), FMI2_OK);
            k += 1;
            fmu.get_real(f)
        })
    });
    c.bench_function("EmActuator/fmi2DoStep", |b| {
        b.iter(|| {
            let s = fmu.step(k as f64 * h, h);
            k += 1;
            s
        })
    });
    let mut m = EmActuator::new();
    m.vars_mut().set(vr("control_mode"), Value::Integer(2));
    let mut log = |_: Severity, _: &str| {};
    m.initialize(&mut Context::new(0.0, 0.0, 1e-6, &[], &mut log))
        .unwrap();
    let slopes = vec![0.0; <EmActuator as Model>::Vars::vars().len()];
    let x = vr("x");
    let mut k = 0u64;
    c.bench_function("EmActuator/Model::do_step", |b| {
        b.iter(|| {
            let t = k as f64 * h;
            m.vars_mut().set(x, Value::Real((t * 7.0).sin() * 1e-3));
            let mut ctx = Context::new(t, h, 1e-6, &slopes, &mut log);
            m.do_step(&mut ctx).unwrap();
            m.update_outputs(t + h).unwrap();
            k += 1;
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bodies, physics, em_actuator
}
criterion_main!(benches);
