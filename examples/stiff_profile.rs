//! Callgrind driver for the cost floor of the stiff FMUs (`src/physics/stiff/mod.rs` module doc):
//! TunableDamper variant 5 (`z = 0.05 sin(2 pi 5 t)`) or HydroPneumaticSuspension variant 4
//! (`z_l = -z_r = 0.02 sin(2 pi 2 t)`) through the generic FMI 2.0 API, 1 ms communication
//! steps at the default tolerance: 100 steps of warm-up, then 9900 inside `run_steps`, with
//! (`deriv`) or without (`held`) input derivatives.
//!
//! ```text
//! cargo build --release --example stiff_profile
//! valgrind --tool=callgrind --toggle-collect='*run_steps*' \
//!     target/release/examples/stiff_profile damper deriv
//! ```
//! Instructions per communication step = collected instructions / 9900. The sum of the
//! outputs is printed (equal sums: bit-identical runs); the work counts per communication
//! step come from `cargo bench --bench tunable_damper -- --table` (`hydropneumatic`).

use std::f64::consts::PI;
use std::ffi::CString;

use suspension::Model;
use suspension::components::hydropneumatic::{HydroVars, vr as hvr};
use suspension::components::tunable_damper::{TunableDamperVars, vr as dvr};
use suspension::components::{HydroPneumaticSuspension, TunableDamper};
use suspension::fmi2::api;
use suspension::fmi2::ffi::*;
use suspension::model::VarStore;

const H: f64 = 1e-3;
const WARM: usize = 100;
const STEPS: usize = 9_900;

fn instance<M: Model>(ints: &[(u32, i32)]) -> fmi2Component {
    let guid = CString::new(suspension::model::guid::<M>()).unwrap();
    unsafe {
        let c = api::instantiate::<M>(
            c"profile".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(api::enter_initialization_mode::<M>(c), FMI2_OK);
        for (r, i) in ints {
            assert_eq!(api::set_integer::<M>(c, r, 1, i), FMI2_OK);
        }
        assert_eq!(api::exit_initialization_mode::<M>(c), FMI2_OK);
        c
    }
}

/// Communication steps `k0..k1` of model `M`: `u(t)` gives inputs and their derivatives,
/// `out` is read after each step; returns the sum of the outputs (kept alive).
#[inline(never)]
fn run_steps<M: Model, const K: usize>(
    c: fmi2Component,
    (k0, k1): (usize, usize),
    vrs: [u32; K],
    u: impl Fn(f64) -> ([f64; K], [f64; K]),
    derivatives: bool,
    out: u32,
) -> f64 {
    let orders = [1; K];
    let mut sum = 0.0;
    for k in k0..k1 {
        let t = k as f64 * H;
        let (x, dx) = u(t);
        let mut f = 0.0;
        unsafe {
            api::set_real::<M>(c, vrs.as_ptr(), K, x.as_ptr());
            if derivatives {
                api::set_real_input_derivatives::<M>(
                    c,
                    vrs.as_ptr(),
                    K,
                    orders.as_ptr(),
                    dx.as_ptr(),
                );
            }
            assert_eq!(api::do_step::<M>(c, t, H, 1), FMI2_OK);
            api::get_real::<M>(c, &out, 1, &mut f);
        }
        sum += f;
    }
    sum
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("damper", |s| s.as_str());
    let derivatives = args.get(2).is_none_or(|s| s != "held");
    let s = match which {
        "damper" => {
            type D = TunableDamper;
            let w = 2.0 * PI * 5.0;
            let u = |t: f64| {
                let (s, c) = (w * t).sin_cos();
                ([0.05 * s, 0.05 * w * c], [0.05 * w * c, -0.05 * w * w * s])
            };
            let c = instance::<D>(&[(TunableDamperVars::vr_of("damper_model").unwrap(), 5)]);
            let v = [dvr::z, dvr::zdot];
            run_steps::<D, 2>(c, (0, WARM), v, u, derivatives, dvr::f);
            let s = run_steps::<D, 2>(c, (WARM, WARM + STEPS), v, u, derivatives, dvr::f);
            unsafe { api::free_instance::<D>(c) };
            s
        }
        "strut" => {
            type S = HydroPneumaticSuspension;
            let w = 2.0 * PI * 2.0;
            let u = |t: f64| {
                let (s, c) = (w * t).sin_cos();
                let (z, zd, zdd) = (0.02 * s, 0.02 * w * c, -0.02 * w * w * s);
                ([-z, -zd, z, zd], [-zd, -zdd, zd, zdd])
            };
            let c = instance::<S>(&[(HydroVars::vr_of("suspension_model").unwrap(), 4)]);
            let v = std::array::from_fn(|k| hvr::u::FIRST + k as u32);
            run_steps::<S, 4>(c, (0, WARM), v, u, derivatives, hvr::f_r);
            let s = run_steps::<S, 4>(c, (WARM, WARM + STEPS), v, u, derivatives, hvr::f_r);
            unsafe { api::free_instance::<S>(c) };
            s
        }
        other => panic!("unknown model {other}: damper or strut"),
    };
    println!("{which} derivatives={derivatives}: sum of outputs {s:.12e}");
}
