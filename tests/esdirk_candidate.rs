//! Verification of the ESDIRK candidate (`benches/support/esdirk.rs`, measured
//! against the product's ROS34PW2 by `benches/stiff_methods.rs`): its tableau satisfies the
//! order conditions, its global error falls like h^3 on a linear stiff system solved by the
//! matrix exponential and on a nonlinear non-autonomous problem with known solution, it damps
//! a mode of -1e8 /s in 1 ms steps, and on the damper (variant 5) benchmark input it follows
//! an independent tight-tolerance run (ROS34PW2 at rtol 1e-10) and meets the accuracy rule
//! of the accuracy rule at rtol 1e-4.

#[path = "../benches/support/esdirk.rs"]
mod esdirk;

use esdirk::{Esdirk, EsdirkOptions, KVAERNO_423};
use std::f64::consts::PI;
use suspension::physics::relief_damper::{DamperInputs, ReliefDamperModel, ReliefDamperParams};
use suspension::physics::stiff::{Driven, FixedStiffIntegrator, StiffOptions, StiffSystem};

#[test]
fn tableau_satisfies_the_order_conditions() {
    let t = KVAERNO_423;
    let (a, c) = (t.a, t.c);
    let b = a[3];
    let bh = a[2];
    let dot = |u: &[f64; 4], v: &[f64; 4]| (0..4).map(|i| u[i] * v[i]).sum::<f64>();
    let c2 = c.map(|x| x * x);
    let ac: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| a[i][j] * c[j]).sum());
    for i in 0..4 {
        let row: f64 = a[i].iter().sum();
        assert!((row - c[i]).abs() < 1e-15, "row sum {i}");
    }
    let ones = [1.0; 4];
    for (got, want, what) in [
        (dot(&b, &ones), 1.0, "sum b"),
        (dot(&b, &c), 0.5, "sum b c"),
        (dot(&b, &c2), 1.0 / 3.0, "sum b c^2"),
        (dot(&b, &ac), 1.0 / 6.0, "sum b A c"),
        (dot(&bh, &ones), 1.0, "sum bhat"),
        (dot(&bh, &c), 0.5, "sum bhat c"),
    ] {
        assert!((got - want).abs() < 1e-14, "{what}: {got} vs {want}");
    }
    assert!(
        (dot(&bh, &c2) - 1.0 / 3.0).abs() > 1e-3,
        "the embedded method is of order 2 only"
    );
}

/// y' = A y with a constant matrix (the Jacobian).
#[derive(Clone)]
struct LinearSystem<const N: usize>([[f64; N]; N]);
impl<const N: usize> StiffSystem for LinearSystem<N> {
    fn n_states(&self) -> usize {
        N
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        for (d, row) in dy.iter_mut().zip(&self.0) {
            *d = row.iter().zip(y).map(|(a, y)| a * y).sum();
        }
    }
    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
        for (j, col) in jac.chunks_mut(N).enumerate() {
            for (i, x) in col.iter_mut().enumerate() {
                *x = self.0[i][j];
            }
        }
    }
}

/// Non-normal, eigenvalues -1, -50, -2000.
const A: [[f64; 3]; 3] = [[-1.0, 10.0, 0.0], [0.0, -50.0, 40.0], [0.0, 0.0, -2000.0]];

/// y' = 2 t y^2, y(0) = -1: nonlinear and non-autonomous, y = -1 / (1 + t^2).
#[derive(Clone)]
struct Riccati;
impl StiffSystem for Riccati {
    fn n_states(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = 2.0 * t * y[0] * y[0];
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        jac[0] = 4.0 * t * y[0];
    }
}

fn fixed_step_error<S: StiffSystem, const N: usize>(
    sys: S,
    y0: &[f64],
    exact: &[f64],
    t_end: f64,
    steps: usize,
) -> f64
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    // Newton converged far below the discretization error (a Jacobian every step, enough
    // iterations); every step accepted.
    let opt = EsdirkOptions {
        accept_all: true,
        theta_jac: -1.0,
        max_newton: 20,
        ..EsdirkOptions::new(1e-13)
    };
    let mut integ = Esdirk::<S, N>::new(sys, 0.0, y0, &vec![1.0; N], opt).unwrap();
    let h = t_end / steps as f64;
    integ.set_h(h);
    for k in 1..=steps {
        integ.advance(k as f64 * h).unwrap();
    }
    assert_eq!(integ.stats().steps, steps as u64, "one step per interval");
    assert_eq!(integ.stats().newton_failures, 0);
    let y = integ.y();
    (0..N).map(|i| (y[i] - exact[i]).abs()).fold(0.0, f64::max)
}

#[test]
fn order_of_convergence_is_three() {
    let t_end = 1.0;
    // exp(A t) y0 for the upper triangular A, y0 = (1, 1, 1).
    let (l0, l1, l2) = (A[0][0], A[1][1], A[2][2]);
    let c1 = A[1][2] / (l2 - l1);
    let (a1, a2) = (10.0 * (1.0 - c1) / (l1 - l0), 10.0 * c1 / (l2 - l0));
    let exact = [
        (1.0 - a1 - a2) * (l0 * t_end).exp() + a1 * (l1 * t_end).exp() + a2 * (l2 * t_end).exp(),
        (1.0 - c1) * (l1 * t_end).exp() + c1 * (l2 * t_end).exp(),
        (l2 * t_end).exp(),
    ];
    let e: Vec<f64> = [40, 80, 160]
        .iter()
        .map(|&n| fixed_step_error::<_, 3>(LinearSystem(A), &[1.0; 3], &exact, t_end, n))
        .collect();
    let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    eprintln!("linear: errors {e:?}, observed orders {orders:?}");
    for o in orders {
        assert!((o - 3.0).abs() < 0.3, "order {o} ({e:?})");
    }
    let e: Vec<f64> = [40, 80, 160]
        .iter()
        .map(|&n| fixed_step_error::<_, 1>(Riccati, &[-1.0], &[-1.0 / 5.0], 2.0, n))
        .collect();
    let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    eprintln!("y' = 2 t y^2: errors {e:?}, observed orders {orders:?}");
    for o in orders {
        assert!((o - 3.0).abs() < 0.3, "order {o} ({e:?})");
    }
}

/// Eigenvalues -1e8 and -2e8 coupled to a slow mode of -1 /s:
/// `y0' = -y0, y1' = -1e8 (y1 - y0), y2' = -2e8 (y2 + y0)`.
const FAST_SLOW: [[f64; 3]; 3] = [[-1.0, 0.0, 0.0], [1e8, -1e8, 0.0], [-2e8, 0.0, -2e8]];

#[test]
fn stiff_decay_is_damped_in_one_step() {
    let opt = EsdirkOptions {
        accept_all: true,
        ..EsdirkOptions::new(1e-10)
    };
    let mut integ = Esdirk::<_, 3>::new(
        LinearSystem(FAST_SLOW),
        0.0,
        &[1.0, 0.0, 5.0],
        &[1.0; 3],
        opt,
    )
    .unwrap();
    integ.set_h(1e-3);
    for k in 1..=1000 {
        integ.advance(k as f64 * 1e-3).unwrap();
        let (y, t) = (integ.y(), integ.t());
        let tol = if k == 1 { 1e-3 } else { 1e-7 };
        assert!((y[0] - (-t).exp()).abs() < 1e-9, "t = {t}: {y:?}");
        assert!((y[1] - y[0]).abs() < tol, "t = {t}: {y:?}");
        assert!((y[2] + y[0]).abs() < tol, "t = {t}: {y:?}");
    }
    assert_eq!(integ.stats().steps, 1000);
}

/// The damper benchmark input (z = 0.05 sin(2 pi 5 t), 1 ms communication steps) for
/// `secs`; the states and the force at every communication point.
fn damper_run<I>(mut integ: I, secs: f64, derivatives: bool) -> (Vec<Vec<f64>>, Vec<f64>)
where
    I: FnMut(&mut dyn FnMut(&mut Driven<ReliefDamperModel>), f64) -> (Vec<f64>, f64),
{
    let w = 2.0 * PI * 5.0;
    let n = (secs / 1e-3).round() as usize;
    let (mut ys, mut fs) = (vec![], vec![]);
    for k in 0..n {
        let t = k as f64 * 1e-3;
        let (s, c) = (w * t).sin_cos();
        let (dz, dzdot) = if derivatives {
            (0.05 * w * c, -0.05 * w * w * s)
        } else {
            (0.0, 0.0)
        };
        let u = DamperInputs {
            z: 0.05 * s,
            zdot: 0.05 * w * c,
        };
        let du = DamperInputs { z: dz, zdot: dzdot };
        let (y, f) = integ(&mut |m| m.set_inputs(t, u, du), t + 1e-3);
        ys.push(y);
        fs.push(f);
    }
    (ys, fs)
}

/// [`damper_run`] with integrator `$i` (anything with `system_mut`, `advance`, `y`, `system`).
macro_rules! damper_with {
    ($i:ident, $secs:expr, $derivatives:expr) => {
        damper_run(
            |set, t| {
                set($i.system_mut());
                $i.advance(t).unwrap();
                ($i.y().to_vec(), $i.system().model().outputs($i.y()).f)
            },
            $secs,
            $derivatives,
        )
    };
}

fn esdirk_damper(
    rtol: f64,
    secs: f64,
    derivatives: bool,
) -> (Vec<Vec<f64>>, Vec<f64>, esdirk::EsdirkStats) {
    let m = ReliefDamperModel::new(ReliefDamperParams::default()).unwrap();
    let (y0, nom) = (m.equilibrium_state(), m.nominal_scales());
    let m = Driven::new(m, 0.0, DamperInputs::default(), DamperInputs::default());
    let mut i = Esdirk::<_, 7>::new(m, 0.0, &y0, &nom, EsdirkOptions::new(rtol)).unwrap();
    let (ys, fs) = damper_with!(i, secs, derivatives);
    (ys, fs, i.stats())
}

fn ros_damper(rtol: f64, secs: f64, derivatives: bool) -> (Vec<Vec<f64>>, Vec<f64>) {
    let m = ReliefDamperModel::new(ReliefDamperParams::default()).unwrap();
    let (y0, nom) = (m.equilibrium_state(), m.nominal_scales());
    let m = Driven::new(m, 0.0, DamperInputs::default(), DamperInputs::default());
    let mut i =
        FixedStiffIntegrator::<_, 7>::new(m, 0.0, &y0, StiffOptions::new(rtol, nom)).unwrap();
    damper_with!(i, secs, derivatives)
}

#[test]
fn damper_v5_follows_a_tight_reference_and_meets_the_accuracy_rule() {
    let secs = 0.4; // two input cycles
    for derivatives in [true, false] {
        let (y_ref, f_ref) = ros_damper(1e-10, secs, derivatives);
        let (y10, _, _) = esdirk_damper(1e-10, secs, derivatives);
        for i in 0..7 {
            let (lo, hi) = y_ref
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| {
                    (l.min(y[i]), h.max(y[i]))
                });
            let dev = y10
                .iter()
                .zip(&y_ref)
                .map(|(a, b)| (a[i] - b[i]).abs())
                .fold(0.0, f64::max);
            assert!(hi - lo > 0.0, "state {i} moves");
            assert!(
                dev <= 1e-6 * (hi - lo),
                "derivatives {derivatives}, state {i}: {dev:e} of range {:e}",
                hi - lo
            );
        }
        let (_, f4, stats) = esdirk_damper(1e-4, secs, derivatives);
        let peak = |f: &[f64]| f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // Energy of the last cycle (200 communication points), trapezoidal in z.
        let w = 2.0 * PI * 5.0;
        let energy = |f: &[f64]| {
            let n = f.len();
            (n - 200..n)
                .map(|k| {
                    let (za, zb) = (
                        0.05 * (w * k as f64 * 1e-3).sin(),
                        0.05 * (w * (k + 1) as f64 * 1e-3).sin(),
                    );
                    0.5 * (f[k - 1] + f[k]) * (zb - za)
                })
                .sum::<f64>()
        };
        let (p4, p10, e4, e10) = (peak(&f4), peak(&f_ref), energy(&f4), energy(&f_ref));
        eprintln!(
            "derivatives {derivatives}: peak {p4} vs {p10} N, energy {e4} vs {e10} J; {stats:?}"
        );
        assert!((p4 - p10).abs() < 1e-3 * p10, "peak {p4} vs {p10}");
        assert!((e4 - e10).abs() < 1e-3 * e10.abs(), "energy {e4} vs {e10}");
        assert!(
            stats.lus < stats.steps + stats.rejected,
            "the LU is reused: {stats:?}"
        );
    }
}
