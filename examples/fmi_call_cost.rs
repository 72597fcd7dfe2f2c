//! Callgrind driver: instructions per `fmi2DoStep` / `fmi2SetReal` (and, with `3`, per
//! `fmi3DoStep` / `fmi3SetFloat64`) of each FMU through the generic C API of the shared test
//! harness (`tests/support`), held inputs (no input derivatives).
//!
//! ```text
//! cargo build --release --example fmi_call_cost
//! valgrind --tool=callgrind --toggle-collect='*measured*' \
//!     target/release/examples/fmi_call_cost 2 step TireRoad 10000
//! ```
//! Instructions per call = collected instructions / the count; `what` is `step` (one
//! doStep per call, inputs set before the measured loop) or `set` (one set of every Real
//! input per call).

#[path = "../tests/support/mod.rs"]
mod support;

use support::*;
use suspension::model::Causality;

#[inline(never)]
fn measured(f: &Fmu, what: &str, n: usize, inputs: &[u32], h: f64) -> u32 {
    let mut bad = 0;
    let u = vec![1e-3; inputs.len()];
    for k in 0..n {
        let s = match what {
            "step" => f.step(k as f64 * h, h),
            _ => f.set_reals(inputs, &u),
        };
        bad += (s != FMI2_OK) as u32;
    }
    bad
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (what, id, n) = (a[2].as_str(), a[3].as_str(), a[4].parse::<usize>().unwrap());
    assert_eq!(a[1], "2", "version 2 only");
    let target = every_fmu()
        .into_iter()
        .find(|t| t.identifier == id)
        .expect("identifier");
    let f = Fmu::new(target);
    f.initialize();
    let inputs = target.vrs(Causality::Input, true);
    assert_eq!(f.set_reals(&inputs, &vec![1e-3; inputs.len()]), FMI2_OK);
    let bad = measured(&f, what, n, &inputs, target.step);
    assert_eq!(bad, 0, "{:?}", f.messages());
}
