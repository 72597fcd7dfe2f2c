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
use suspension::model::{Model, VarStore, guid};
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

/// ns per doStep with the given inputs held at `value` with rate `rate`, after a warm-up.
fn ns_per_do_step<M: Model>(inputs: &[&str], value: f64, rate: f64) -> f64 {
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
        let start = Instant::now();
        for _ in 0..STEPS {
            black_box(api::do_step::<M>(c, black_box(t), H, 1));
            t += H;
        }
        let ns = start.elapsed().as_nanos() as f64 / STEPS as f64;
        api::free_instance::<M>(c);
        ns
    }
}

/// ns per bare physics step, `step(state)` in a loop.
fn ns_per_physics_step(mut step: impl FnMut()) -> f64 {
    for _ in 0..1000 {
        step();
    }
    let start = Instant::now();
    for _ in 0..STEPS {
        step();
    }
    start.elapsed().as_nanos() as f64 / STEPS as f64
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

    let rows = [
        (
            "SdofBody",
            ns_per_do_step::<SdofBody>(&["f_1", "f_2", "f_3", "x_1", "xdot_1"], 1.0, 0.1),
            sdof_phys,
        ),
        (
            "QuarterCarBody",
            ns_per_do_step::<QuarterCarBody>(&["f_s", "f_t"], 1.0, 0.1),
            qc_phys,
        ),
        (
            "PitchPlaneBody",
            ns_per_do_step::<PitchPlaneBody>(&["f_s1", "f_s2", "f_t1", "f_t2"], 1.0, 0.1),
            pp_phys,
        ),
        (
            "RollPlaneBody",
            ns_per_do_step::<RollPlaneBody>(&["f_l", "f_r", "f_tl", "f_tr", "a_lat_in"], 1.0, 0.1),
            rp_phys,
        ),
    ];
    println!("baseline TireRoad doStep: {tire:.0} ns");
    println!(
        "{:<16} {:>12} {:>14} {:>10} {:>12}",
        "FMU", "doStep ns", "physics ns", "ratio", "/ TireRoad"
    );
    for (name, fmi, phys) in rows {
        println!(
            "{name:<16} {fmi:>12.0} {phys:>14.0} {:>10.2} {:>12.2}",
            fmi / phys,
            fmi / tire
        );
    }
}
