//! Callgrind driver: instructions per `fmi2DoStep` / `fmi2SetReal` (version `2`) or per
//! `fmi3DoStep` / `fmi3SetFloat64` (version `3`) of each FMU through the generic C API of
//! the shared test harness (`tests/support`), inputs held (no input derivatives).
//!
//! ```text
//! cargo build --release --example fmi_call_cost
//! valgrind --tool=callgrind --toggle-collect='*measured*' \
//!     target/release/examples/fmi_call_cost 3 step TireRoad 10000
//! ```
//! Instructions per call = collected instructions / the count; `what` is `step` (one
//! doStep per call, inputs set once before) or `set` (one set of every Real input per call).

#[path = "../tests/support/mod.rs"]
mod support;

use support::fmi3::{FMI3_OK, Fmu3, every_fmu3};
use support::*;
use suspension::model::Causality;

#[inline(never)]
fn measured(n: usize, mut call: impl FnMut(usize) -> i32) -> u32 {
    (0..n).map(|k| (call(k) != FMI2_OK) as u32).sum()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (what, id, n) = (a[2].as_str(), a[3].as_str(), a[4].parse::<usize>().unwrap());
    let step = what == "step";
    let bad = match a[1].as_str() {
        "2" => {
            let target = every_fmu().into_iter().find(|t| t.identifier == id);
            let f = Fmu::new(target.expect("identifier"));
            f.initialize();
            let (inputs, h) = (f.target.vrs(Causality::Input, true), f.target.step);
            let u = vec![1e-3; inputs.len()];
            assert_eq!(f.set_reals(&inputs, &u), FMI2_OK);
            if step {
                measured(n, |k| f.step(k as f64 * h, h))
            } else {
                measured(n, |_| f.set_reals(&inputs, &u))
            }
        }
        _ => {
            let pair = every_fmu3().into_iter().find(|t| t.0.identifier == id);
            let (target, api) = pair.expect("identifier");
            let f = Fmu3::new(target, api);
            f.initialize();
            let (inputs, h) = (f.target.vrs(Causality::Input, true), f.target.step);
            let u = vec![1e-3; inputs.len()];
            assert_eq!(f.set_float64s(&inputs, &u), FMI3_OK);
            if step {
                measured(n, |k| f.step(k as f64 * h, h))
            } else {
                measured(n, |_| f.set_float64s(&inputs, &u))
            }
        }
    };
    assert_eq!(bad, 0, "failed calls");
}
