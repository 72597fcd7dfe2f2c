//! Cost of one `fmi2DoStep` of each body FMU through the generic C API functions (the exported
//! `fmi2*` symbols are one-line wrappers over them), against two named baselines: the bare
//! physics step of the same body and the `TireRoad` doStep. Not a pass/fail test; run with
//! `cargo test --release --test body_step_cost -- --ignored --nocapture`.

use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

use suspension::components::{PitchPlaneBody, QuarterCarBody, RollPlaneBody, SdofBody, TireRoad};
use suspension::fmi2::api;
use suspension::fmi2::ffi::*;
use suspension::model::{Context, Model, VarStore, guid};
use suspension::physics::bodies as phys;

const STEPS: usize = 200_000;
const H: f64 = 1e-3;

fn vr_of<M: Model>(name: &str) -> u32 {
    M::Vars::VARS
        .iter()
        .find(|v| v.name == name)
        .expect(name)
        .vr
}

/// ns per doStep (least batch mean) with the given inputs held at `value` with rate `rate`, after a warm-up.
fn ns_per_do_step<M: Model>(inputs: &[&str], value: f64, rate: f64) -> f64 {
    ns_per_do_step_with::<M>(&[], inputs, value, rate)
}

/// As [`ns_per_do_step`], with the Real parameters `params` set in initialization mode.
fn ns_per_do_step_with<M: Model>(
    params: &[(&str, f64)],
    inputs: &[&str],
    value: f64,
    rate: f64,
) -> f64 {
    let name = CString::new("bench").unwrap();
    let g = CString::new(guid::<M>()).unwrap();
    unsafe {
        let c = api::instantiate::<M>(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(api::enter_initialization_mode::<M>(c), FMI2_OK);
        for &(name, x) in params {
            assert_eq!(api::set_real::<M>(c, &vr_of::<M>(name), 1, &x), FMI2_OK);
        }
        assert_eq!(api::exit_initialization_mode::<M>(c), FMI2_OK);
        let vrs: Vec<u32> = inputs.iter().map(|n| vr_of::<M>(n)).collect();
        let (values, rates) = (vec![value; vrs.len()], vec![rate; vrs.len()]);
        let orders = vec![1; vrs.len()];
        assert_eq!(
            api::set_real::<M>(c, vrs.as_ptr(), vrs.len(), values.as_ptr()),
            FMI2_OK
        );
        let set_rates = || {
            api::set_real_input_derivatives::<M>(
                c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                rates.as_ptr(),
            )
        };
        assert_eq!(set_rates(), FMI2_OK);
        let mut t = 0.0;
        for _ in 0..1000 {
            assert_eq!(api::do_step::<M>(c, t, H, 1), FMI2_OK);
            t += H;
        }
        let ns = min_ns_per_call(|| {
            black_box(api::do_step::<M>(c, black_box(t), H, 1));
            t += H;
        });
        api::free_instance::<M>(c);
        ns
    }
}

/// ns per `Model::do_step` + `Model::update_outputs`, called directly (no FMI layer).
fn ns_per_model_step<M: Model>(inputs: &[&str], value: f64, rate: f64) -> f64 {
    let mut m = M::new();
    let mut log = |_: suspension::model::Severity, _: &str| {};
    let mut du = vec![0.0; M::Vars::VARS.len()];
    for n in inputs {
        m.vars_mut()
            .set(vr_of::<M>(n), suspension::model::Value::Real(value));
        du[vr_of::<M>(n) as usize] = rate;
    }
    m.initialize(&mut Context::new(0.0, 0.0, 1e-6, &[], &mut log))
        .unwrap();
    let mut t = 0.0;
    let vrs: Vec<u32> = inputs.iter().map(|n| vr_of::<M>(n)).collect();
    let mut step = || {
        let mut ctx = Context::new(t, H, 1e-6, &du, &mut log);
        m.do_step(black_box(&mut ctx)).unwrap();
        // As the FMI layer does: the inputs follow their rates to the end of the step.
        for &r in &vrs {
            if let Some(suspension::model::Value::Real(u)) = m.vars().get(r) {
                m.vars_mut()
                    .set(r, suspension::model::Value::Real(u + H * du[r as usize]));
            }
        }
        m.update_outputs(t + H).unwrap();
        t += H;
    };
    ns_per_physics_step(&mut step)
}

/// ns per bare physics step, `step(state)` in a loop.
fn ns_per_physics_step(mut step: impl FnMut()) -> f64 {
    for _ in 0..1000 {
        step();
    }
    min_ns_per_call(step)
}

/// The least mean time per call over `BATCHES` batches of `STEPS / BATCHES` calls: the machine
/// is shared, and the minimum is the estimate least disturbed by other processes.
fn min_ns_per_call(mut f: impl FnMut()) -> f64 {
    const BATCHES: usize = 40;
    (0..BATCHES)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..STEPS / BATCHES {
                f();
            }
            start.elapsed().as_nanos() as f64 / (STEPS / BATCHES) as f64
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
#[ignore = "benchmark: run in release mode with --ignored --nocapture"]
fn body_do_step_cost() {
    let tire = ns_per_do_step::<TireRoad>(&["x_u", "xdot_u"], 0.0, 0.0);

    let mut b = phys::SdofBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::SdofState::default(),
        phys::SdofInputs {
            f_1: 1.0,
            ..Default::default()
        },
    );
    let sdof_phys = ns_per_physics_step(|| b.step(black_box(&mut s), &i, &i, H).unwrap());
    let mut b = phys::QuarterCarBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::QuarterCarState::default(),
        phys::QuarterCarInputs { f_s: 1.0, f_t: 1.0 },
    );
    let qc_phys = ns_per_physics_step(|| b.step(black_box(&mut s), &i, &i, H).unwrap());
    let mut b = phys::PitchPlaneBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::PitchPlaneState::default(),
        phys::PitchPlaneInputs {
            f_s1: 1.0,
            ..Default::default()
        },
    );
    let pp_phys = ns_per_physics_step(|| b.step(black_box(&mut s), &i, &i, H).unwrap());
    let mut b = phys::RollPlaneBody::new(Default::default()).unwrap();
    let (mut s, i) = (
        phys::RollPlaneState::default(),
        phys::RollPlaneInputs {
            f_l: 1.0,
            ..Default::default()
        },
    );
    let rp_phys = ns_per_physics_step(|| b.step(black_box(&mut s), 1.0, &i, &i, H).unwrap());
    let mut b = phys::RollPlaneBody::new(phys::RollPlaneParams {
        a_lat: 1.0,
        ..Default::default()
    })
    .unwrap();
    let mut s = phys::RollPlaneState::default();
    let rp_turn_phys = ns_per_physics_step(|| b.step(black_box(&mut s), 1.0, &i, &i, H).unwrap());

    let sdof = ["f_1", "f_2", "f_3", "x_1", "xdot_1"];
    let qc = ["f_s", "f_t"];
    let pp = ["f_s1", "f_s2", "f_t1", "f_t2"];
    let rp = ["f_l", "f_r", "f_tl", "f_tr", "a_lat_in"];
    let rows = [
        (
            "SdofBody",
            ns_per_do_step::<SdofBody>(&sdof, 1.0, 0.1),
            ns_per_model_step::<SdofBody>(&sdof, 1.0, 0.1),
            sdof_phys,
        ),
        (
            "QuarterCarBody",
            ns_per_do_step::<QuarterCarBody>(&qc, 1.0, 0.1),
            ns_per_model_step::<QuarterCarBody>(&qc, 1.0, 0.1),
            qc_phys,
        ),
        (
            "PitchPlaneBody",
            ns_per_do_step::<PitchPlaneBody>(&pp, 1.0, 0.1),
            ns_per_model_step::<PitchPlaneBody>(&pp, 1.0, 0.1),
            pp_phys,
        ),
        (
            "RollPlaneBody",
            ns_per_do_step::<RollPlaneBody>(&rp, 1.0, 0.1),
            ns_per_model_step::<RollPlaneBody>(&rp, 1.0, 0.1),
            rp_phys,
        ),
        (
            // With the built-in turn (Fig. 6.7): the 10-state step, maneuver included.
            "RollPlane (turn)",
            ns_per_do_step_with::<RollPlaneBody>(&[("a_lat", 1.0)], &rp, 1.0, 0.1),
            f64::NAN,
            rp_turn_phys,
        ),
    ];
    println!("baseline TireRoad doStep: {tire:.0} ns");
    println!(
        "{:<16} {:>10} {:>10} {:>11} {:>12} {:>11}",
        "FMU", "doStep ns", "Model ns", "physics ns", "doStep/phys", "/ TireRoad"
    );
    for (name, fmi, model, phys) in rows {
        println!(
            "{name:<16} {fmi:>10.0} {model:>10.0} {phys:>11.0} {:>12.2} {:>11.2}",
            fmi / phys,
            fmi / tire
        );
    }
}

/// Only the RollPlaneBody doStep (the costliest), long enough to profile:
/// `perf record target/release/deps/body_step_cost-* --ignored roll_plane_only`.
#[test]
#[ignore = "profiling aid: run in release mode with --ignored"]
fn roll_plane_only() {
    let rp = ["f_l", "f_r", "f_tl", "f_tr", "a_lat_in"];
    let ns = (0..20)
        .map(|_| ns_per_do_step::<RollPlaneBody>(&rp, 1.0, 0.1))
        .fold(f64::INFINITY, f64::min);
    println!("RollPlaneBody doStep: {ns:.0} ns");
}
