//! The independent reference of the integrator tests: diffsol's BDF (variable order 1-5, a
//! persistent solver stopping exactly at each output time) on a [`StiffSystem`].

use super::StiffSystem;
use diffsol::{
    NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, VectorCommon,
};

/// The states at each of `times` (> `t0`, increasing), integrated from `(t0, y0)` at
/// `rtol` with absolute tolerances `atol`.
pub fn diffsol_bdf<S: StiffSystem + 'static>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    rtol: f64,
    atol: Vec<f64>,
    times: &[f64],
) -> Vec<Vec<f64>> {
    let n = y0.len();
    let (s_rhs, s_jac, y_init) = (sys.clone(), sys.clone(), y0.to_vec());
    let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
        .t0(t0)
        .rtol(rtol)
        .atol(atol)
        .h0(1e-7)
        .rhs_implicit(
            move |y: &[f64], _p: &[f64], t: f64, dy: &mut [f64]| s_rhs.rhs(t, y, dy),
            move |y: &[f64], _p: &[f64], t: f64, v: &[f64], jv: &mut [f64]| {
                let mut jac = vec![0.0; n * n];
                s_jac.jacobian(t, y, &mut jac);
                for i in 0..n {
                    jv[i] = (0..n).map(|j| jac[i + n * j] * v[j]).sum();
                }
            },
        )
        .init(
            move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&y_init),
            n,
        )
        .build()
        .unwrap();
    problem.ode_options.max_number_timesteps = usize::MAX;
    let mut solver = problem.bdf::<NalgebraLU<f64>>().unwrap();
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        solver.set_stop_time(t).unwrap();
        while !matches!(solver.step().unwrap(), OdeSolverStopReason::TstopReached) {}
        out.push(solver.state().y.inner().as_slice().to_vec());
    }
    out
}

/// Every [`StiffMethod`](super::StiffMethod) (`N` states) and [`diffsol_bdf`] at `rtol`
/// (absolute `rtol * nominal`), from `(0, y0)` to each of `times`: asserts that every state
/// moves (range above 1e-3 of its nominal) and that each method agrees with diffsol within
/// 1e-6 of its range at every time (ROS3 within `ROS3_BOUND`). ROS2 runs at `ROS2_RTOL`
/// instead and must agree within `ROS2_BOUND` of each range: with an embedded method of order 1 its steps at 1e-10 would be
/// nanoseconds (more than 1e5 per millisecond on the strut).
pub fn assert_matches_diffsol<S: StiffSystem + 'static, const N: usize>(
    sys: S,
    y0: &[f64],
    nominal: &[f64],
    rtol: f64,
    times: &[f64],
) where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    let atol = nominal.iter().map(|s| s * rtol).collect();
    let truth = diffsol_bdf(&sys, 0.0, y0, rtol, atol, times);
    for method in super::StiffMethod::ALL {
        let (rtol, bound) = match method {
            super::StiffMethod::Ros2 => (ROS2_RTOL, ROS2_BOUND),
            super::StiffMethod::Ros3 => (rtol, ROS3_BOUND),
            _ => (rtol, 1e-6),
        };
        let mut opts = super::StiffOptions::new(rtol, nominal.to_vec());
        opts.method = method;
        let ours = super::FixedStiffIntegrator::<S, N>::new(sys.clone(), 0.0, y0, opts).unwrap();
        eprintln!("{} at rtol {rtol:e}:", method.name());
        assert_agrees::<S, N>(ours, &truth, nominal, times, bound);
    }
}

/// Tolerance of ROS2 in [`assert_matches_diffsol`].
const ROS2_RTOL: f64 = 1e-7;
/// Agreement of ROS2 with diffsol in [`assert_matches_diffsol`], relative to each range.
const ROS2_BOUND: f64 = 1e-4;
/// Agreement of ROS3 at `rtol` with diffsol: measured 2.4e-5 of the chamber-pressure range
/// on the damper at rtol 1e-10 (5e-7 on the strut), against 4e-9 for ROS34PW2 and RODAS4:
/// ROS3, neither stiffly accurate nor a W-method, loses accuracy where the valves open and
/// its embedded estimate does not see it (the work-precision diagrams of
/// `docs/stiff-integrator-choice.md` show the same).
const ROS3_BOUND: f64 = 1e-4;

fn assert_agrees<S: StiffSystem + 'static, const N: usize>(
    mut ours: super::FixedStiffIntegrator<S, N>,
    truth: &[Vec<f64>],
    nominal: &[f64],
    times: &[f64],
    bound: f64,
) where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    let mut worst = [0.0f64; N];
    for (t, r) in times.iter().zip(truth) {
        ours.advance(*t).unwrap();
        for i in 0..N {
            worst[i] = worst[i].max((ours.y()[i] - r[i]).abs());
        }
    }
    for i in 0..N {
        let (lo, hi) = truth
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                (l.min(r[i]), h.max(r[i]))
            });
        let range = hi - lo;
        eprintln!(
            "state {i}: max deviation {:.2e} of range {range:.3e}",
            worst[i] / range
        );
        assert!(range > 1e-3 * nominal[i], "state {i} moves: range {range}");
        assert!(
            worst[i] <= bound * range,
            "state {i}: deviation {}, range {range}",
            worst[i]
        );
    }
}
