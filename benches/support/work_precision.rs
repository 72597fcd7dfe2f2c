//! The work-precision study of the stiff FMUs' integrator (`docs/stiff-integrator-choice.md`):
//! for TunableDamper variant 5 and HydroPneumaticSuspension variant 4, with input derivatives
//! and with the inputs held, every tableau of `physics::stiff` at rtol 1e-2 ... 1e-8 on the
//! benchmark runs (10 s in 1 ms communication steps): the error of the peak force, of the
//! energy dissipated in the last input cycle and of the state trajectory (worst state,
//! relative to its range) against a ROS34PW2 run at rtol 1e-10, and the work per
//! communication step.
//!
//! Work: instructions per communication step from callgrind (`valgrind --tool=callgrind
//! --toggle-collect='*measured_run*'` of this bench with `--only`, deterministic), for runs
//! of at most `CALLGRIND_MAX_ATTEMPTS` step attempts; longer runs (the low-order methods at
//! tight tolerances) get the proxy `attempts x (instructions per attempt)` of the same
//! method's callgrind-measured run with the most attempts, marked `proxy` in the table.
//! Without valgrind every instruction count is a proxy of the per-attempt costs of
//! `PER_ATTEMPT_FALLBACK`.

use std::io::Write;
use std::process::Command;

use super::{Method, STEPS, Which, peak_and_energy, run, state_deviation};
use suspension::physics::stiff::StiffMethod;

/// The tolerances of the study.
const RTOLS: [f64; 7] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];
/// Runs with more step attempts (accepted and rejected) are not run under callgrind.
const CALLGRIND_MAX_ATTEMPTS: u64 = 120_000;

/// One point of the diagram.
struct Point {
    component: &'static str,
    inputs: &'static str,
    method: StiffMethod,
    rtol: f64,
    /// Accepted and rejected steps, right-hand sides per communication step.
    steps: f64,
    rejected: f64,
    rhs: f64,
    instructions: f64,
    proxy: bool,
    peak: f64,
    energy: f64,
    trajectory: f64,
}

/// Instructions of one `--only` run under callgrind, per communication step.
fn callgrind(w: Which, derivatives: bool, method: StiffMethod, rtol: f64) -> Option<f64> {
    let exe = std::env::current_exe().ok()?;
    let which = match w {
        Which::Damper5 => "damper5",
        Which::Strut4 => "strut4",
        Which::Strut5 => "strut5",
    };
    let out = Command::new("valgrind")
        .args([
            "--tool=callgrind",
            "--callgrind-out-file=/dev/null",
            "--toggle-collect=*measured_run*",
        ])
        .arg(exe)
        .args([
            "--only",
            which,
            if derivatives { "deriv" } else { "held" },
            "ros",
            method.name(),
            &format!("{rtol:e}"),
        ])
        .output()
        .ok()?;
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err.lines().find(|l| l.contains("Collected :"))?;
    let n: f64 = line.split(':').nth(1)?.trim().parse().ok()?;
    Some(n / STEPS as f64)
}

/// Write the table to `path` (CSV) and print it as markdown.
pub fn write(path: &str) {
    let mut points = Vec::new();
    for (w, component) in [
        (Which::Damper5, "TunableDamper v5"),
        (Which::Strut4, "HydroPneumaticSuspension v4"),
    ] {
        for (derivatives, inputs) in [(true, "derivatives"), (false, "held")] {
            let reference = run(w, super::ROS, 1e-10, derivatives, true);
            let (p_ref, e_ref) = peak_and_energy(&reference, super::cycle(w));
            for method in StiffMethod::ALL {
                // (attempts, instructions per attempt) of the measured run with most attempts
                let mut per_attempt: Option<(u64, f64)> = None;
                for rtol in RTOLS {
                    let r = std::panic::catch_unwind(|| {
                        run(w, Method::Ros(method), rtol, derivatives, true)
                    });
                    let Ok(r) = r else {
                        eprintln!("{component} {inputs} {} {rtol:e}: failed", method.name());
                        continue;
                    };
                    let (p, e) = peak_and_energy(&r, super::cycle(w));
                    let attempts = r.counts[0] + r.counts[1];
                    let measured = if attempts <= CALLGRIND_MAX_ATTEMPTS {
                        callgrind(w, derivatives, method, rtol)
                    } else {
                        None
                    };
                    let (instructions, proxy) = match (measured, per_attempt) {
                        (Some(i), _) => {
                            let cost = i * STEPS as f64 / attempts as f64;
                            if per_attempt.is_none_or(|(a, _)| attempts > a) {
                                per_attempt = Some((attempts, cost));
                            }
                            (i, false)
                        }
                        (None, Some((_, cost))) => (cost * attempts as f64 / STEPS as f64, true),
                        (None, None) => {
                            (PER_ATTEMPT_FALLBACK * attempts as f64 / STEPS as f64, true)
                        }
                    };
                    let c = r.counts.map(|c| c as f64 / STEPS as f64);
                    let pt = Point {
                        component,
                        inputs,
                        method,
                        rtol,
                        steps: c[0],
                        rejected: c[1],
                        rhs: c[2],
                        instructions,
                        proxy,
                        peak: (p - p_ref).abs() / p_ref,
                        energy: (e - e_ref).abs() / e_ref.abs(),
                        trajectory: state_deviation(&r, &reference),
                    };
                    eprintln!(
                        "{component} {inputs} {} {rtol:e}: {:.1} k instructions{}, peak {:.1e}, energy {:.1e}, trajectory {:.1e}",
                        method.name(),
                        pt.instructions / 1e3,
                        if proxy { " (proxy)" } else { "" },
                        pt.peak,
                        pt.energy,
                        pt.trajectory
                    );
                    points.push(pt);
                }
            }
        }
    }
    let mut f = std::fs::File::create(path).expect("the CSV file");
    writeln!(
        f,
        "component,inputs,method,rtol,steps,rejected,rhs,instructions,proxy,peak_error,energy_error,trajectory_error"
    )
    .unwrap();
    for p in &points {
        writeln!(
            f,
            "{},{},{},{:e},{:.3},{:.3},{:.3},{:.0},{},{:.3e},{:.3e},{:.3e}",
            p.component,
            p.inputs,
            p.method.name(),
            p.rtol,
            p.steps,
            p.rejected,
            p.rhs,
            p.instructions,
            p.proxy,
            p.peak,
            p.energy,
            p.trajectory
        )
        .unwrap();
    }
    println!("wrote {path} ({} points)", points.len());
}

/// Instructions per step attempt when valgrind is missing (callgrind, ROS34PW2 at rtol 1e-4,
/// damper with input derivatives: 18.4 k / 3.6 attempts).
const PER_ATTEMPT_FALLBACK: f64 = 5_100.0;
