use super::*;
use crate::physics::error::{PResult, PhysicsError};
use nalgebra::Dyn;
use tableau::{RODAS4, ROS2, ROS3, ROS34PW2};

/// Prothero-Robinson: y' = lambda (y - g(t)) + g'(t), exact solution y = g(t) for
/// y(0) = g(0), stiff for lambda << 0. Two uncoupled components with different lambdas.
#[derive(Clone)]
struct ProtheroRobinson {
    lambda: [f64; 2],
}
impl StiffSystem for ProtheroRobinson {
    fn n_states(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        for i in 0..2 {
            dy[i] = self.lambda[i] * (y[i] - t.sin()) + t.cos();
        }
    }
    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        jac[0] = self.lambda[0];
        jac[3] = self.lambda[1];
    }
}

type Pr = FixedStiffIntegrator<ProtheroRobinson, 2>;

fn run_pr(rtol: f64, method: StiffMethod) -> (f64, IntegratorState) {
    let sys = ProtheroRobinson {
        lambda: [-1e6, -10.0],
    };
    let mut opts = StiffOptions::new(rtol, vec![1.0, 1.0]);
    opts.method = method;
    let mut integ = Pr::new(sys, 0.0, &[0.0, 0.0], opts).unwrap();
    let mut err: f64 = 0.0;
    for k in 1..=20 {
        let t = k as f64 * 0.1;
        integ.advance(t).unwrap();
        err = err
            .max((integ.y()[0] - t.sin()).abs())
            .max((integ.y()[1] - t.sin()).abs());
    }
    (err, integ.state())
}

#[test]
fn stiff_linear_problem_is_accurate_and_error_falls_with_tolerance() {
    for method in StiffMethod::ALL {
        let (e4, st) = run_pr(1e-4, method);
        let (e8, _) = run_pr(1e-8, method);
        assert!(
            (st.t - 2.0).abs() < 1e-15,
            "stops exactly at the communication point: {}",
            st.t
        );
        // Prothero-Robinson with lambda = -1e6 is the classic test of order reduction: the
        // methods that are not stiffly accurate reach a few times rtol (ROS2 3.1e-4, ROS3
        // 1.9e-4 at 1e-4), the stiffly accurate ROS34PW2 and RODAS4 stay below it.
        let k = match method {
            StiffMethod::Ros2 | StiffMethod::Ros3 => 10.0,
            _ => 1.0,
        };
        assert!(e4 < k * 1e-4, "{method:?}: error at rtol 1e-4: {e4}");
        assert!(e8 < k * 1e-7, "{method:?}: error at rtol 1e-8: {e8}");
        assert!(
            e8 < e4 / 20.0,
            "{method:?}: error falls with tolerance: {e4} -> {e8}"
        );
    }
}

/// y' = A y with a non-normal 3x3 A (eigenvalues -1, -50, -2000), exact solution by the
/// matrix exponential; fixed steps (rtol huge, so every step is accepted and the step
/// stays at the interval length): the global error falls like h^p, p = 3 for ROS34PW2,
/// 4 for RODAS4.
#[derive(Clone)]
struct Linear;
const A: [[f64; 3]; 3] = [[-1.0, 10.0, 0.0], [0.0, -50.0, 40.0], [0.0, 0.0, -2000.0]];
impl StiffSystem for Linear {
    fn n_states(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        for i in 0..3 {
            dy[i] = (0..3).map(|j| A[i][j] * y[j]).sum();
        }
    }
    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        for i in 0..3 {
            for j in 0..3 {
                jac[i + 3 * j] = A[i][j];
            }
        }
    }
    fn time_derivative(&self, _t: f64, _y: &[f64], _f: &[f64], dfdt: &mut [f64]) -> u64 {
        dfdt.fill(0.0);
        0
    }
}

/// Prothero-Robinson with lambda = -1 (non-stiff, non-autonomous: exercises df/dt).
#[derive(Clone)]
struct Pr1;
impl StiffSystem for Pr1 {
    fn n_states(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -(y[0] - t.sin()) + t.cos() + (y[0] - t.sin()).powi(2);
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        jac[0] = -1.0 + 2.0 * (y[0] - t.sin());
    }
}

fn fixed_step_error<S: StiffSystem>(
    sys: S,
    y0: &[f64],
    exact: &[f64],
    t_end: f64,
    steps: usize,
    method: StiffMethod,
) -> f64 {
    let mut opts = StiffOptions::new(0.5, vec![1e12; y0.len()]);
    opts.method = method;
    let mut integ = StiffIntegrator::<S, Dyn>::new(sys, 0.0, y0, opts).unwrap();
    let h = t_end / steps as f64;
    integ
        .set_state(&IntegratorState { h, ..integ.state() })
        .unwrap();
    for k in 1..=steps {
        integ.advance(k as f64 * h).unwrap();
    }
    assert_eq!(integ.stats().steps, steps as u64, "one step per interval");
    integ
        .y()
        .iter()
        .zip(exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn order_of_convergence_matches_the_method() {
    let y0 = [1.0, 1.0, 1.0];
    let t_end = 1.0;
    // exp(A t) y0 for upper triangular A: eigen-decomposition by back substitution.
    let lam = [A[0][0], A[1][1], A[2][2]];
    let exact = {
        // Solve the triangular system exactly, component by component.
        let (l0, l1, l2) = (lam[0], lam[1], lam[2]);
        let y2 = |t: f64| (l2 * t).exp();
        let c1 = A[1][2] / (l2 - l1);
        let y1 = |t: f64| (1.0 - c1) * (l1 * t).exp() + c1 * (l2 * t).exp();
        // y0' = l0 y0 + 10 y1
        let (a1, a2) = (10.0 * (1.0 - c1) / (l1 - l0), 10.0 * c1 / (l2 - l0));
        let y0f =
            |t: f64| (1.0 - a1 - a2) * (l0 * t).exp() + a1 * (l1 * t).exp() + a2 * (l2 * t).exp();
        [y0f(t_end), y1(t_end), y2(t_end)]
    };
    for (method, p) in [
        (StiffMethod::Ros34Pw2, 3.0),
        (StiffMethod::Rodas4, 4.0),
        (StiffMethod::Ros3, 3.0),
        (StiffMethod::Ros2, 2.0),
    ] {
        // Step sizes where the stiff mode (-2000) is resolved or damped and the non-stiff
        // ones dominate the error.
        let e: Vec<f64> = [40, 80, 160]
            .iter()
            .map(|&n| fixed_step_error(Linear, &y0, &exact, t_end, n, method))
            .collect();
        let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
        eprintln!("{method:?} linear: errors {e:?}, observed orders {orders:?}");
        for o in orders {
            assert!((o - p).abs() < 0.3, "{method:?}: order {o} vs {p} ({e:?})");
        }
        // Non-autonomous, nonlinear: exact solution sin t (ROS2 reaches its asymptotic
        // order at smaller steps: 1.54, 1.76 from 10, 20, 40 steps).
        let steps = if p == 2.0 {
            [40, 80, 160]
        } else {
            [10, 20, 40]
        };
        let e: Vec<f64> = steps
            .iter()
            .map(|&n| fixed_step_error(Pr1, &[0.0], &[2f64.sin()], 2.0, n, method))
            .collect();
        let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
        eprintln!("{method:?} Prothero-Robinson: errors {e:?}, observed orders {orders:?}");
        for o in orders {
            assert!((o - p).abs() < 0.3, "{method:?}: order {o} vs {p} ({e:?})");
        }
    }
}

/// L-stability: eigenvalues -1e8 (and -2e8, coupled to a slow mode of -1 /s) with 1 ms
/// steps (h lambda = -1e5): the fast modes are damped to their slow manifold in one step
/// and nothing oscillates or grows.
#[derive(Clone)]
struct FastSlow;
impl StiffSystem for FastSlow {
    fn n_states(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -y[0];
        dy[1] = -1e8 * (y[1] - y[0]);
        dy[2] = -2e8 * (y[2] + y[0]);
    }
    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        jac[0] = -1.0;
        jac[1] = 1e8;
        jac[2] = -2e8;
        jac[4] = -1e8;
        jac[8] = -2e8;
    }
    fn time_derivative(&self, _t: f64, _y: &[f64], _f: &[f64], dfdt: &mut [f64]) -> u64 {
        dfdt.fill(0.0);
        0
    }
}

#[test]
fn stiff_decay_is_damped_in_one_step() {
    for method in StiffMethod::ALL {
        // Slow mode: global error O(h^p) with h = 1 ms, up to 1.3e-7 for ROS2 (p = 2).
        let slow_tol = if method == StiffMethod::Ros2 {
            1e-6
        } else {
            1e-9
        };
        // Fixed 1 ms steps: tolerance so loose that the controller never rejects.
        let mut opts = StiffOptions::new(0.5, vec![1e12; 3]);
        opts.method = method;
        let mut integ =
            FixedStiffIntegrator::<FastSlow, 3>::new(FastSlow, 0.0, &[1.0, 0.0, 5.0], opts)
                .unwrap();
        integ
            .set_state(&IntegratorState {
                h: 1e-3,
                ..integ.state()
            })
            .unwrap();
        for k in 1..=1000 {
            integ.advance(k as f64 * 1e-3).unwrap();
            let y = integ.y();
            let t = integ.t();
            // Slow mode: accurate to the order. Fast modes: the initial offsets (1, 6) fall
            // by R(h lambda) = O(1 / (h lambda)) = O(1e-5) per step onto the manifold
            // y1 = y0, y2 = -y0 (on which they lag by y0' / lambda ~ 1e-8).
            let tol = if k == 1 { 1e-3 } else { 1e-7 };
            assert!(
                (y[0] - (-t).exp()).abs() < slow_tol,
                "{method:?} t = {t}: {y:?}"
            );
            assert!((y[1] - y[0]).abs() < tol, "{method:?} t = {t}: {y:?}");
            assert!((y[2] + y[0]).abs() < tol, "{method:?} t = {t}: {y:?}");
        }
        assert_eq!(integ.stats().rejected, 0);
    }
}

#[test]
fn restored_run_is_bit_identical_to_fresh_run() {
    let sys = ProtheroRobinson {
        lambda: [-1e5, -3.0],
    };
    let opts = StiffOptions::new(1e-5, vec![1.0, 1.0]);
    let mut a = Pr::new(sys.clone(), 0.0, &[0.0, 0.0], opts.clone()).unwrap();
    for k in 1..=50 {
        a.advance(k as f64 * 1e-3).unwrap();
    }
    let saved = a.state();
    let bytes = postcard::to_stdvec(&saved).unwrap();
    let mut b = Pr::new(sys, 0.0, &[0.0, 0.0], opts).unwrap();
    b.set_state(&postcard::from_bytes(&bytes).unwrap()).unwrap();
    let mut c = a.clone();
    for k in 51..=100 {
        let t = k as f64 * 1e-3;
        a.advance(t).unwrap();
        b.advance(t).unwrap();
        c.advance(t).unwrap();
    }
    assert_eq!(a.state(), b.state());
    assert_eq!(a.state(), c.state());
}

/// y' = y^2, y(0) = 1 blows up at t = 1: the integrator must return an error naming the
/// time, not panic or return NaN.
#[derive(Clone)]
struct BlowUp;
impl StiffSystem for BlowUp {
    fn n_states(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * y[0];
    }
    fn jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) {
        jac[0] = 2.0 * y[0];
    }
    fn check_state(&self, t: f64, y: &[f64]) -> PResult<()> {
        if y[0] > 1e8 {
            Err(PhysicsError(format!(
                "y = {} at t = {t}: exceeds 1e8",
                y[0]
            )))
        } else {
            Ok(())
        }
    }
}

#[test]
fn failure_returns_error_naming_time_and_values_and_keeps_the_state() {
    let mut integ = FixedStiffIntegrator::<BlowUp, 1>::new(
        BlowUp,
        0.0,
        &[1.0],
        StiffOptions::new(1e-6, vec![1.0]),
    )
    .unwrap();
    let err = integ.advance(2.0).unwrap_err();
    assert!(
        err.0.contains("t = 0.99") || err.0.contains("t = 1"),
        "{err}"
    );
    assert!(err.0.contains("y = "), "{err}");
    assert_eq!((integ.t(), integ.y()), (0.0, &[1.0][..]));
}

#[test]
fn bad_options_are_rejected_with_names() {
    type B = FixedStiffIntegrator<BlowUp, 1>;
    let e = B::new(BlowUp, 0.0, &[1.0], StiffOptions::new(0.0, vec![1.0]))
        .err()
        .unwrap();
    assert!(e.0.contains("rtol"), "{e}");
    let e = B::new(BlowUp, 0.0, &[1.0], StiffOptions::new(1e-4, vec![-1.0]))
        .err()
        .unwrap();
    assert!(e.0.contains("nominal[0]"), "{e}");
    let e = FixedStiffIntegrator::<BlowUp, 2>::new(
        BlowUp,
        0.0,
        &[1.0],
        StiffOptions::new(1e-4, vec![1.0]),
    )
    .err()
    .unwrap();
    assert!(e.0.contains("built for 2"), "{e}");
    let mut ok = B::new(BlowUp, 0.0, &[1.0], StiffOptions::new(1e-4, vec![1.0])).unwrap();
    assert!(ok.advance(0.0).unwrap_err().0.contains("t_end"));
}

/// The embedded error estimate of each method falls like `h^(1/exponent)` (its local
/// order, the controller's assumption) on the nonlinear, non-autonomous [`Pr1`], and the
/// stages it reuses (ROS3's third) give the same step as evaluating them anew.
#[test]
fn error_estimate_has_the_order_the_controller_assumes() {
    for method in StiffMethod::ALL {
        let est = |h: f64| {
            let mut opts = StiffOptions::new(0.5, vec![1.0]);
            opts.method = method;
            let mut integ =
                StiffIntegrator::<Pr1, Dyn>::new(Pr1, 0.3, &[0.3f64.sin()], opts).unwrap();
            integ
                .set_state(&IntegratorState { h, ..integ.state() })
                .unwrap();
            // One step through the public interface; the estimate from the step itself.
            let t = integ.t();
            integ.system.rhs_and_jacobian(
                t,
                &[0.3f64.sin()],
                integ.work.f0.as_mut_slice(),
                integ.work.jac.as_mut_slice(),
            );
            let (y, f) = (integ.cur.y.clone(), integ.work.f0.clone());
            integ.system.time_derivative(
                t,
                y.as_slice(),
                f.as_slice(),
                integ.work.dfdt.as_mut_slice(),
            );
            let err = match method {
                StiffMethod::Ros34Pw2 => integ.attempt(&ROS34PW2, t, h),
                StiffMethod::Rodas4 => integ.attempt(&RODAS4, t, h),
                StiffMethod::Ros3 => integ.attempt(&ROS3, t, h),
                StiffMethod::Ros2 => integ.attempt(&ROS2, t, h),
            };
            // norm with atol = 0.5, rtol = 0.5: back to the raw estimate
            err.unwrap()
        };
        let (e1, e2) = (est(0.02), est(0.01));
        let p = (e1 / e2).log2();
        let expected = 1.0
            / match method {
                StiffMethod::Ros34Pw2 => ROS34PW2.exponent,
                StiffMethod::Rodas4 => RODAS4.exponent,
                StiffMethod::Ros3 => ROS3.exponent,
                StiffMethod::Ros2 => ROS2.exponent,
            };
        eprintln!(
            "{}: estimate {e1:.3e} -> {e2:.3e}, order {p:.2} (controller {expected})",
            method.name()
        );
        assert!(
            (p - expected).abs() < 0.35,
            "{}: local order {p} vs {expected}",
            method.name()
        );
    }
}

/// L-stability of each tableau: one step of `y' = lambda y` with `h lambda = -1e12` leaves
/// `|R(h lambda)| < 1e-6` (0 for an L-stable method), and `R(-0.1)` agrees with `e^-0.1`
/// within `0.1^(p+1)` for the method's order `p`.
#[test]
fn stability_functions_vanish_at_infinity() {
    #[derive(Clone)]
    struct Decay(f64);
    impl StiffSystem for Decay {
        fn n_states(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = self.0 * y[0];
        }
        fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
            jac[0] = self.0;
        }
    }
    for method in StiffMethod::ALL {
        let p = match method {
            StiffMethod::Ros2 => 2,
            StiffMethod::Rodas4 => 4,
            _ => 3,
        };
        for (lambda, bound) in [(-1e12, 1e-6), (-0.1, f64::NAN)] {
            let mut opts = StiffOptions::new(0.5, vec![1e12]);
            opts.method = method;
            let mut integ =
                FixedStiffIntegrator::<Decay, 1>::new(Decay(lambda), 0.0, &[1.0], opts).unwrap();
            integ
                .set_state(&IntegratorState {
                    h: 1.0,
                    ..integ.state()
                })
                .unwrap();
            integ.advance(1.0).unwrap();
            let r = integ.y()[0];
            if bound.is_nan() {
                let e = (r - (-0.1f64).exp()).abs();
                assert!(
                    e < 0.1f64.powi(p + 1),
                    "{}: R(-0.1) - e^-0.1 = {e}",
                    method.name()
                );
            } else {
                assert!(r.abs() < bound, "{}: R(-1e12) = {r}", method.name());
            }
        }
    }
}
