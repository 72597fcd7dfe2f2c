//! The cost table the two stiff-FMU benchmarks print: time per communication step, real-time
//! factor, work counts per communication step, peak force and its deviation, ratio to the
//! previous integrator.
#![allow(dead_code)]

use std::hint::black_box;
use std::time::Instant;

/// Best wall time of `n` runs of `run`, and its last result.
pub fn best_of<T>(n: usize, mut run: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..n {
        let start = Instant::now();
        let r = black_box(run());
        best = best.min(start.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best, out.unwrap())
}

/// Largest absolute value.
pub fn peak(f: &[f64]) -> f64 {
    f.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

pub fn header(title: &str, force: &str) {
    println!("{title} (machine shared, wall times noisy)");
    println!(
        "{:<34} {:>9} {:>8} {:>7} {:>6} {:>6} {:>6} {:>6} {:>10} {:>9} {:>9}",
        "path",
        "us/step",
        "x real",
        "steps",
        "rej",
        "RHS",
        "Jac",
        "LU",
        force,
        "dev 1e-10",
        "vs diffsol"
    );
}

/// One run of `steps` communication steps over 10 s: `secs` wall time, `counts` = (steps,
/// rejected, RHS, Jacobians, LUs) per communication step (only the steps for the previous
/// integrator), `ratio` the previous path's time over this one's.
pub fn row(
    path: &str,
    secs: f64,
    steps: usize,
    counts: &[f64],
    peak: f64,
    deviation: f64,
    ratio: Option<f64>,
) {
    let cell = |i: usize| counts.get(i).map_or(String::new(), |c| format!("{c:.2}"));
    println!(
        "{path:<34} {:>9.3} {:>8.0} {:>7} {:>6} {:>6} {:>6} {:>6} {peak:>10.3} {deviation:>9.1e} {:>9}",
        secs / steps as f64 * 1e6,
        10.0 / secs,
        cell(0),
        cell(1),
        cell(2),
        cell(3),
        cell(4),
        ratio.map_or(String::new(), |r| format!("{r:.1}")),
    );
}
