//! The floor of a stiff integrator step in this library, to put the targets of the two
//! higher-order FMUs (target: 1000 x real time for the 5-state damper, i.e. <= 1 µs per 1 ms
//! communication step; 500 x for the 10-state struts, <= 2 µs) next to what the
//! solver crate can do at all.
//!
//! 1. Prothero-Robinson, `y_i' = lambda_i (y_i - g(t)) + g'(t)`, `g = sin(2 pi 5 t)`,
//!    `lambda_i` from -10 to -1e6 /s (as stiff as the damper), exact solution `y_i = g`: so
//!    smooth that every integrator takes one step per interval, and so cheap (a few ns for
//!    the right-hand side and the diagonal Jacobian) that what is measured is the integrator.
//! 2. The higher-order damper itself (variant 5, Tables 4.1, 4.2, `z = 0.05 sin(2 pi 5 t)`).
//!
//! 10 s in 1 ms intervals at rtol 1e-4, each four ways:
//! * `FixedStiffIntegrator` as the FMUs use it since the fixed-size integrator (ROS34PW2 on fixed-size
//!   nalgebra vectors, see `physics::stiff`);
//! * the integrator before the fixed-size integrator (diffsol TR-BDF2, a fresh solver per interval, restart
//!   from `(t, y, h, dy)`; `benches/support/diffsol_tr_bdf2.rs`);
//! * one persistent diffsol TR-BDF2 solver, `set_stop_time` at every communication point;
//! * one persistent diffsol BDF solver, the same (for the damper with the exact, smooth
//!   input `z(t)` instead of the FMU's piecewise-linear one: the most favourable case).
//!
//! Prints µs per interval, steps per interval, the real-time factor and the largest error
//! against the exact solution (the peak force for the damper, which the three must agree
//! on). `cargo bench --bench stiff_floor`.

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use diffsol::{
    NalgebraContext, NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations,
    OdeEquationsImplicit, OdeSolverMethod, OdeSolverProblem, OdeSolverStopReason, VectorCommon,
};
use suspension::physics::relief_damper::{
    DamperInputs, HigherOrderDamper, N_STATES, ReliefDamperModel, ReliefDamperParams,
};
use suspension::physics::stiff::{FixedStiffIntegrator, StiffOptions, StiffSystem};

#[path = "support/diffsol_tr_bdf2.rs"]
mod diffsol_tr_bdf2;

const W: f64 = 2.0 * PI * 5.0;
const H: f64 = 1e-3;
const INTERVALS: usize = 10_000;
const RTOL: f64 = 1e-4;

fn lambdas(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| -10f64.powf(1.0 + 5.0 * i as f64 / (n - 1) as f64))
        .collect()
}

#[derive(Clone)]
struct Pr {
    lambda: Vec<f64>,
}

impl StiffSystem for Pr {
    fn n_states(&self) -> usize {
        self.lambda.len()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (g, dg) = ((W * t).sin(), W * (W * t).cos());
        for ((d, &yi), &l) in dy.iter_mut().zip(y).zip(&self.lambda) {
            *d = l * (yi - g) + dg;
        }
    }
    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        let n = self.lambda.len();
        for (i, &l) in self.lambda.iter().enumerate() {
            jac[i + n * i] = l;
        }
    }
}

/// One run: wall time, solver steps per interval, and its check value (the largest error
/// against the exact solution, or the damper's peak force).
struct Row {
    seconds: f64,
    steps: f64,
    check: f64,
}

/// The one drive loop of every row: `interval(k)` advances the integrator to the
/// communication point `k H` (`k = 1 ..= INTERVALS`) and returns the check value there;
/// the wall time of all intervals and the largest check value.
fn drive(mut interval: impl FnMut(usize) -> f64) -> (f64, f64) {
    let start = Instant::now();
    let mut check: f64 = 0.0;
    for k in 1..=INTERVALS {
        check = check.max(interval(k));
    }
    (start.elapsed().as_secs_f64(), check)
}

/// The error of the first Prothero-Robinson state `y_0` at `t` (exact solution `sin(W t)`).
fn pr_error(t: f64, y_0: f64) -> f64 {
    (black_box(y_0) - (W * t).sin()).abs()
}

/// A Prothero-Robinson row of an integrator that `advance(t)` steps to `t`, returning its
/// first state and its accepted steps so far.
fn pr_row(mut advance: impl FnMut(f64) -> (f64, u64)) -> Row {
    let mut steps = 0;
    let (seconds, check) = drive(|k| {
        let t = k as f64 * H;
        let y_0;
        (y_0, steps) = advance(t);
        pr_error(t, y_0)
    });
    Row {
        seconds,
        steps: steps as f64 / INTERVALS as f64,
        check,
    }
}

fn ours<const N: usize>() -> Row
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    let sys = Pr { lambda: lambdas(N) };
    let mut integ = FixedStiffIntegrator::<Pr, N>::new(
        sys,
        0.0,
        &[0.0; N],
        StiffOptions::new(RTOL, vec![1.0; N]),
    )
    .unwrap();
    pr_row(|t| {
        integ.advance(t).unwrap();
        (integ.y()[0], integ.stats().steps)
    })
}

fn before(n: usize) -> Row {
    let sys = Pr { lambda: lambdas(n) };
    let mut integ = diffsol_tr_bdf2::StiffIntegrator::new(
        sys,
        0.0,
        &vec![0.0; n],
        diffsol_tr_bdf2::StiffOptions::new(RTOL, vec![1.0; n]),
    )
    .unwrap();
    pr_row(|t| {
        integ.advance(t).unwrap();
        (integ.y()[0], integ.state().n_steps)
    })
}

type M = NalgebraMat<f64>;

fn persistent(n: usize, bdf: bool) -> Row {
    let lambda = lambdas(n);
    let l2 = lambda.clone();
    let mut problem = OdeBuilder::<M>::new()
        .rtol(RTOL)
        .atol(vec![RTOL; n])
        .h0(1e-5)
        .rhs_implicit(
            move |y: &[f64], _p: &[f64], t: f64, dy: &mut [f64]| {
                let (g, dg) = ((W * t).sin(), W * (W * t).cos());
                for i in 0..y.len() {
                    dy[i] = lambda[i] * (y[i] - g) + dg;
                }
            },
            move |_y: &[f64], _p: &[f64], _t: f64, v: &[f64], jv: &mut [f64]| {
                for i in 0..v.len() {
                    jv[i] = l2[i] * v[i];
                }
            },
        )
        .init(|_p: &[f64], _t: f64, y: &mut [f64]| y.fill(0.0), n)
        .build()
        .unwrap();
    problem.ode_options.max_number_timesteps = usize::MAX;
    persistent_row(&problem, bdf, |t, y| pr_error(t, y[0]))
}

/// The higher-order damper (variant 5, Tables 4.1, 4.2) under `z = 0.05 sin(2 pi 5 t)`, as
/// the FMU runs it: inputs linear over each interval (value and derivative at its start).
fn damper_as_fmu() -> Row {
    let mut d = HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, RTOL).unwrap();
    let a = 0.05;
    let (seconds, check) = drive(|k| {
        // The interval ending at k H starts at (k - 1) H.
        let t = (k - 1) as f64 * H;
        let (s, c) = (W * t).sin_cos();
        let u = DamperInputs {
            z: a * s,
            zdot: a * W * c,
        };
        let du = DamperInputs {
            z: a * W * c,
            zdot: -a * W * W * s,
        };
        d.advance(t, H, u, du).unwrap();
        black_box(d.outputs().f).abs()
    });
    Row {
        seconds,
        steps: d.stats().steps as f64 / INTERVALS as f64,
        check,
    }
}

/// The same damper in one persistent diffsol solver with the exact inputs `z(t)`, `zdot(t)`
/// (smooth: no kinks at the communication points), stop time at every point: the most
/// favourable use of the crate.
fn damper_persistent(bdf: bool) -> Row {
    let model = ReliefDamperModel::new(ReliefDamperParams::default()).unwrap();
    let (w, a) = (2.0 * PI * 5.0, 0.05);
    let input = move |t: f64| (a * (w * t).sin(), a * w * (w * t).cos());
    let (m_rhs, m_jac, m_init) = (model.clone(), model.clone(), model.clone());
    let atol: Vec<f64> = model.nominal_scales().iter().map(|s| s * RTOL).collect();
    let mut problem = OdeBuilder::<M>::new()
        .rtol(RTOL)
        .atol(atol)
        .h0(1e-5)
        .rhs_implicit(
            move |y: &[f64], _p: &[f64], t: f64, dy: &mut [f64]| {
                let (z, zdot) = input(t);
                dy.copy_from_slice(&m_rhs.rhs_at(y, z, zdot));
            },
            move |y: &[f64], _p: &[f64], t: f64, v: &[f64], jv: &mut [f64]| {
                let (z, zdot) = input(t);
                let jac = m_jac.jacobian_at(y, z, zdot);
                for i in 0..N_STATES {
                    jv[i] = (0..N_STATES).map(|j| jac[i + N_STATES * j] * v[j]).sum();
                }
            },
        )
        .init(
            move |_p: &[f64], _t: f64, y: &mut [f64]| {
                y.copy_from_slice(&m_init.equilibrium_state())
            },
            N_STATES,
        )
        .build()
        .unwrap();
    problem.ode_options.max_number_timesteps = usize::MAX;
    persistent_row(&problem, bdf, |_t, y| black_box(model.outputs(y).f).abs())
}

/// One persistent diffsol solver (BDF if `bdf`, else TR-BDF2) of `problem` stepped through
/// every communication point (diffsol's stop time), `check(t, y)` at each.
fn persistent_row<E>(
    problem: &OdeSolverProblem<E>,
    bdf: bool,
    check: impl Fn(f64, &[f64]) -> f64,
) -> Row
where
    E: OdeEquationsImplicit<T = f64, V = NalgebraVec<f64>, M = M, C = NalgebraContext>,
{
    if bdf {
        persistent_steps(&mut problem.bdf::<NalgebraLU<f64>>().unwrap(), check)
    } else {
        persistent_steps(&mut problem.tr_bdf2::<NalgebraLU<f64>>().unwrap(), check)
    }
}

fn persistent_steps<'a, E, S>(s: &mut S, check: impl Fn(f64, &[f64]) -> f64) -> Row
where
    E: OdeEquations<T = f64, V = NalgebraVec<f64>> + 'a,
    S: OdeSolverMethod<'a, E>,
{
    let mut steps = 0usize;
    let (seconds, check) = drive(|k| {
        let t = k as f64 * H;
        s.set_stop_time(t).unwrap();
        loop {
            steps += 1;
            if let OdeSolverStopReason::TstopReached = s.step().unwrap() {
                break;
            }
        }
        check(t, s.state().y.inner().as_slice())
    });
    Row {
        seconds,
        steps: steps as f64 / INTERVALS as f64,
        check,
    }
}

fn print_row(name: &str, n: usize, row: &Row, check: String) {
    let per = row.seconds / INTERVALS as f64;
    println!(
        "{name:<40} {n:>3} {:>12.2} {:>10.2} {:>12.0} {check:>12}",
        per * 1e6,
        row.steps,
        H / per,
    );
}

fn main() {
    println!("Prothero-Robinson, 10 s in 1 ms intervals, rtol {RTOL:e}");
    println!(
        "{:<40} {:>3} {:>12} {:>10} {:>12} {:>12}",
        "integrator", "n", "µs/interval", "steps", "x real time", "max error"
    );
    for n in [5, 10] {
        let ours = if n == 5 { ours::<5>() } else { ours::<10>() };
        for (name, row) in [
            ("FixedStiffIntegrator (ROS34PW2)", ours),
            ("diffsol TR-BDF2, fresh solver/interval", before(n)),
            ("diffsol TR-BDF2, persistent", persistent(n, false)),
            ("diffsol BDF, persistent", persistent(n, true)),
        ] {
            print_row(name, n, &row, format!("{:.1e}", row.check));
        }
    }
    println!("\nTunableDamper variant 5, z = 0.05 sin(2 pi 5 t), 10 s, rtol {RTOL:e}");
    println!(
        "{:<40} {:>3} {:>12} {:>10} {:>12} {:>12}",
        "integrator", "n", "µs/interval", "steps", "x real time", "peak |f| N"
    );
    for (name, row) in [
        ("HigherOrderDamper (as the FMU)", damper_as_fmu()),
        (
            "diffsol TR-BDF2, persistent, exact z(t)",
            damper_persistent(false),
        ),
        (
            "diffsol BDF, persistent, exact z(t)",
            damper_persistent(true),
        ),
    ] {
        print_row(name, N_STATES, &row, format!("{:.2}", row.check));
    }
}
