//! The ESDIRK candidate, kept as a measured alternative to the product's
//! Rosenbrock integrator (`suspension::physics::stiff`, ROS34PW2): a fixed-size,
//! allocation-free ESDIRK with an embedded error estimate and a simplified Newton iteration
//! that reuses the Jacobian and its LU over several steps while convergence holds. It drives
//! the same `StiffSystem`s. `benches/stiff_methods.rs` measures the two against each other;
//! `docs/stiff-integrator-choice.md` has the result. Not product code.
//!
//! # Method: ESDIRK3(2)4L, Kvaerno (2004)
//! A. Kvaerno, "Singly diagonally implicit Runge-Kutta methods with an explicit first stage",
//! BIT 44 (2004) 489-502: 4 stages (the first explicit), order 3 with an embedded order-2
//! method, both stiffly accurate and L-stable, `c = (0, 2 gamma, 1, 1)`. `gamma` is the root
//! `0.43586652150845900` of `6 g^3 - 18 g^2 + 9 g - 1 = 0` (the same as ROS34PW2's); the other
//! coefficients follow from the order conditions in closed form (see [`KVAERNO_423`]; a test
//! checks them). Stage 4 is the solution, stage 3 the embedded solution, so the error estimate
//! is `Z_4 - Z_3`, itself a difference of two L-stable solutions (no filtering needed for the
//! stiff components).
//!
//! # Simplified Newton (Hairer & Wanner, Solving ODEs II, IV.8)
//! Each implicit stage `Z_i = s_i + h gamma f(t + c_i h, Z_i)`, `s_i = y + h sum_j a_ij k_j`,
//! is solved with the fixed matrix `M = I - h_LU gamma J` (one LU shared by all stages and,
//! while it is good enough, by later steps and intervals):
//! `M dZ = s_i + h gamma f(Z) - Z`, starting from `Z = s_i + h gamma k_{i-1}`. After
//! iteration `k` the rate is `theta = |dZ_k| / |dZ_{k-1}|`, `eta = theta / (1 - theta)`
//! (for the first iteration `eta = max(eta_old, eps)^0.8` from the last stage), and the stage
//! has converged when `eta |dZ_k| <= kappa` (weighted RMS norm, 1 = the error tolerance). It
//! fails when `theta >= 1` or when `theta^(k_max - k) / (1 - theta) |dZ_k| > kappa` predicts
//! no convergence within `k_max` iterations. The stage derivative is taken from the stage
//! relation, `k_i = (Z_i - s_i) / (h gamma)` (no extra right-hand side; robust for stiff
//! components), and the last one is the first one of the next step (FSAL) within an interval.
//!
//! Reuse policy: the Jacobian is recomputed at the start of the next step when a stage
//! converged slowly (`theta > theta_jac`), or at once when the iteration failed with a
//! Jacobian that was not fresh (then the step is retried with the same `h`); a failure with
//! a fresh Jacobian halves `h`. The LU is recomputed with the Jacobian, and when the step
//! size moves outside `[h_LU / q, h_LU q]`; a wanted step in `[h_LU, 1.2 h_LU]` is replaced by
//! `h_LU` (RADAU5's rule: keep the factorization instead of a small gain). With
//! `equal_steps`, an interval is divided into equal steps, so the same `h` (and LU) serves
//! every step of the interval and the next ones while the controller wants about the same.
//!
//! # State
//! What persists between calls: `t, y, h`, the Jacobian, `h_LU` and `eta`, all plain numbers
//! (the LU is a deterministic function of the Jacobian and `h_LU`; a save/restore would
//! store the Jacobian, `N^2` numbers more than the Rosenbrock's state).
#![allow(dead_code, non_snake_case)]

use nalgebra::{Const, DimMin, SMatrix, SVector, linalg::LU};
use suspension::physics::error::{PResult, PhysicsError};
use suspension::physics::stiff::StiffSystem;

/// An ESDIRK tableau with `S` stages, the first explicit, stiffly accurate with a stiffly
/// accurate embedded method in stage `S - 1`.
#[derive(Debug, Clone, Copy)]
pub struct Tableau<const S: usize> {
    pub name: &'static str,
    pub gamma: f64,
    /// `a_ij`, lower triangular, `a_ii = gamma` for `i >= 1`, `a_00 = 0`.
    pub a: [[f64; S]; S],
    pub c: [f64; S],
    /// Error weights `b - bhat` (`b` = last row, `bhat` = second-to-last row of `a`).
    pub e: [f64; S],
    /// Embedded order + 1, the exponent of the step-size controller.
    pub q: f64,
}

const G: f64 = 0.435_866_521_508_459;

/// Kvaerno's ESDIRK3(2)4L: with `c = (0, 2g, 1, 1)`, stiffly accurate of order 2 in stage 3
/// (`a_32 = (1 - 2g) / (4g)`, `a_31 = 1 - g - a_32`), stiffly accurate of order 3 in stage 4
/// (`b_2 = 1 / (12 g (1 - 2g))`, `b_3 = 1/2 - g - 2 g b_2`, `b_1 = 1 - g - b_2 - b_3`); the
/// fourth condition `sum b_i a_ij c_j = 1/6` holds for this `g` (L-stability fixes it).
pub const KVAERNO_423: Tableau<4> = {
    let a32 = (1.0 - 2.0 * G) / (4.0 * G);
    let a31 = 1.0 - G - a32;
    let b2 = 1.0 / (12.0 * G * (1.0 - 2.0 * G));
    let b3 = 0.5 - G - 2.0 * G * b2;
    let b1 = 1.0 - G - b2 - b3;
    Tableau {
        name: "ESDIRK3(2)4L",
        gamma: G,
        a: [
            [0.0; 4],
            [G, G, 0.0, 0.0],
            [a31, a32, G, 0.0],
            [b1, b2, b3, G],
        ],
        c: [0.0, 2.0 * G, 1.0, 1.0],
        e: [b1 - a31, b2 - a32, b3 - G, G],
        q: 3.0,
    }
};

/// Knobs of the candidate (the defaults are the measured best, see the bench).
#[derive(Debug, Clone, Copy)]
pub struct EsdirkOptions {
    pub rtol: f64,
    /// Recompute the Jacobian after a step in which a stage converged with `theta` above this.
    pub theta_jac: f64,
    /// Newton stopping constant (in units of the error tolerance).
    pub kappa: f64,
    /// Most Newton iterations per stage.
    pub max_newton: usize,
    /// Refactor when `h / h_LU` leaves `[1/q, q]`.
    pub lu_band: f64,
    /// Divide each interval into equal steps.
    pub equal_steps: bool,
    pub h_min: f64,
    pub max_steps_per_advance: usize,
    /// Stage predictor: false `k_i = k_(i-1)`; true: stage 3 linearly extrapolated in time
    /// from stages 1 and 2.
    pub extrapolate: bool,
    /// Fixed steps (tests of the order): every step is accepted, `h` never changes.
    pub accept_all: bool,
}

impl EsdirkOptions {
    pub fn new(rtol: f64) -> Self {
        EsdirkOptions {
            rtol,
            theta_jac: 0.03,
            kappa: 0.02,
            max_newton: 6,
            lu_band: 1.5,
            equal_steps: false,
            h_min: 1e-14,
            max_steps_per_advance: 100_000,
            extrapolate: true,
            accept_all: false,
        }
    }
}

/// Work counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EsdirkStats {
    pub steps: u64,
    pub rejected: u64,
    pub rhs: u64,
    pub jacobians: u64,
    pub lus: u64,
    /// Newton iterations (each one right-hand side and one solve).
    pub newton: u64,
    /// Failed Newton iterations (a stage that did not converge).
    pub newton_failures: u64,
}

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
const FIRST_STEP_GROWTH: f64 = 1.25;

/// The candidate integrator over a system of `N` states.
#[derive(Clone)]
pub struct Esdirk<S: StiffSystem, const N: usize>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    sys: S,
    tab: Tableau<4>,
    opt: EsdirkOptions,
    atol: SVector<f64, N>,
    t: f64,
    y: SVector<f64, N>,
    /// Step the controller wants next (0: initial heuristic).
    h: f64,
    h_first: f64,
    after_reject: bool,
    jac: SMatrix<f64, N, N>,
    /// The Jacobian is evaluated at the current `(t, y)` (not yet used by a step).
    jac_fresh: bool,
    /// Recompute the Jacobian before the next step.
    jac_stale: bool,
    lu: Option<(f64, LU<f64, Const<N>, Const<N>>)>,
    eta: f64,
    stats: EsdirkStats,
}

impl<S: StiffSystem, const N: usize> Esdirk<S, N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    pub fn new(sys: S, t0: f64, y0: &[f64], nominal: &[f64], opt: EsdirkOptions) -> PResult<Self> {
        if sys.n_states() != N || y0.len() != N || nominal.len() != N {
            return Err(PhysicsError(format!(
                "the system has {} states, y0 {}, nominal {}: built for {N}",
                sys.n_states(),
                y0.len(),
                nominal.len()
            )));
        }
        Ok(Esdirk {
            sys,
            tab: KVAERNO_423,
            atol: SVector::from_iterator(nominal.iter().map(|s| s * opt.rtol)),
            opt,
            t: t0,
            y: SVector::from_column_slice(y0),
            h: 0.0,
            h_first: 0.0,
            after_reject: false,
            jac: SMatrix::zeros(),
            jac_fresh: false,
            jac_stale: true,
            lu: None,
            eta: 1.0,
            stats: EsdirkStats::default(),
        })
    }

    pub fn system(&self) -> &S {
        &self.sys
    }
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.sys
    }
    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn y(&self) -> &[f64] {
        self.y.as_slice()
    }
    pub fn stats(&self) -> EsdirkStats {
        self.stats
    }
    /// Fixed-step use (tests): the next step size, as the controller's wish.
    pub fn set_h(&mut self, h: f64) {
        self.h = h;
    }

    /// Weighted RMS norm with the scales `1 / (atol + rtol |y|)` of the step start (one
    /// division per state and step; the Newton iterations only multiply).
    fn scaled_norm(v: &SVector<f64, N>, inv_scale: &SVector<f64, N>) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let r = v[i] * inv_scale[i];
            s += r * r;
        }
        (s / N as f64).sqrt()
    }

    fn norm(&self, v: &SVector<f64, N>, w: &SVector<f64, N>) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.atol[i] + self.opt.rtol * self.y[i].abs().max(w[i].abs());
            s += (v[i] / sc).powi(2);
        }
        (s / N as f64).sqrt()
    }

    fn refresh_jacobian(&mut self, f0: &mut SVector<f64, N>) {
        self.sys.rhs_and_jacobian(
            self.t,
            self.y.as_slice(),
            f0.as_mut_slice(),
            self.jac.as_mut_slice(),
        );
        self.stats.rhs += 1;
        self.stats.jacobians += 1;
        self.jac_fresh = true;
        self.jac_stale = false;
        self.lu = None;
    }

    fn factor(&mut self, h: f64) -> PResult<()> {
        let hg = h * self.tab.gamma;
        let mut m = self.jac * (-hg);
        for i in 0..N {
            m[(i, i)] += 1.0;
        }
        let lu = m.lu();
        if !lu.is_invertible() {
            return Err(PhysicsError(format!(
                "ESDIRK: I - h gamma J singular at t = {} (h = {h:e})",
                self.t
            )));
        }
        self.lu = Some((h, lu));
        self.stats.lus += 1;
        Ok(())
    }

    /// Advance to `t_end`, stopping exactly there. The system (its inputs) may have changed
    /// since the last call: the first stage derivative is evaluated anew.
    pub fn advance(&mut self, t_end: f64) -> PResult<()> {
        let t0 = self.t;
        if !(t_end.is_finite() && t_end > t0) {
            return Err(PhysicsError(format!("t_end = {t_end} <= t = {t0}")));
        }
        let t_tol = 16.0 * f64::EPSILON * t_end.abs().max(t_end - t0);
        let mut f0 = SVector::<f64, N>::zeros();
        let mut need_f0 = true;
        let mut first = true;
        let mut attempts = 0usize;
        let mut h_wanted = if self.h_first > 0.0 {
            self.h.min(FIRST_STEP_GROWTH * self.h_first)
        } else {
            self.h
        };
        loop {
            let remaining = t_end - self.t;
            if remaining <= t_tol {
                break;
            }
            if self.jac_stale {
                self.refresh_jacobian(&mut f0);
                need_f0 = false;
            } else if need_f0 {
                self.sys.rhs(self.t, self.y.as_slice(), f0.as_mut_slice());
                self.stats.rhs += 1;
                need_f0 = false;
            }
            if h_wanted <= 0.0 {
                let d0 = self.norm(&self.y, &self.y);
                let d1 = self.norm(&f0, &self.y);
                h_wanted = if d0 < 1e-5 || d1 < 1e-5 {
                    1e-6
                } else {
                    0.01 * d0 / d1
                }
                .min(remaining);
            }
            // RADAU5's rule: a small increase is not worth a new factorization.
            if let Some((h_lu, _)) = self.lu {
                if h_wanted >= h_lu && h_wanted <= 1.2 * h_lu {
                    h_wanted = h_lu;
                }
            }
            let (h, truncated) = if self.opt.equal_steps {
                let n = (remaining / h_wanted * (1.0 - 1e-9)).ceil().max(1.0);
                (remaining / n, n == 1.0)
            } else if h_wanted * 1.1 >= remaining {
                (remaining, true)
            } else {
                (h_wanted, false)
            };
            if h < self.opt.h_min {
                return Err(PhysicsError(format!(
                    "ESDIRK: step {h:e} below h_min at t = {}",
                    self.t
                )));
            }
            attempts += 1;
            if attempts > self.opt.max_steps_per_advance {
                return Err(PhysicsError(format!(
                    "ESDIRK: too many steps at t = {}",
                    self.t
                )));
            }
            let refactor = match self.lu {
                Some((h_lu, _)) => {
                    let r = h / h_lu;
                    r > self.opt.lu_band || r < 1.0 / self.opt.lu_band
                }
                None => true,
            };
            if refactor {
                self.factor(h)?;
            }
            match self.attempt(h, &f0) {
                Attempt::NewtonFailed => {
                    self.stats.newton_failures += 1;
                    self.stats.rejected += 1;
                    if self.jac_fresh {
                        h_wanted = 0.5 * h;
                        self.lu = None;
                    } else {
                        self.jac_stale = true;
                        h_wanted = h;
                    }
                    self.after_reject = true;
                }
                Attempt::Done {
                    err,
                    y_new,
                    k_last,
                    theta_max,
                } => {
                    let fac = if err > 0.0 {
                        // err^(-1/3) (embedded order 2): cbrt is a fraction of powf's cost.
                        (SAFETY / err.cbrt()).clamp(FAC_MIN, FAC_MAX)
                    } else {
                        FAC_MAX
                    };
                    if self.opt.accept_all || (err <= 1.0 && err.is_finite()) {
                        let fac = if self.after_reject { fac.min(1.0) } else { fac };
                        self.t = if truncated
                            || (self.opt.equal_steps && t_end - (self.t + h) <= t_tol)
                        {
                            t_end
                        } else {
                            self.t + h
                        };
                        self.y = y_new;
                        self.stats.steps += 1;
                        self.after_reject = false;
                        self.jac_fresh = false;
                        if first {
                            self.h_first = h;
                            first = false;
                        }
                        self.sys.check_state(self.t, self.y.as_slice())?;
                        f0 = k_last;
                        if theta_max > self.opt.theta_jac {
                            self.jac_stale = true;
                        }
                        h_wanted = if self.opt.accept_all {
                            h
                        } else if truncated {
                            (h * fac).max(h_wanted)
                        } else {
                            h * fac
                        };
                    } else {
                        self.stats.rejected += 1;
                        self.after_reject = true;
                        h_wanted = h * fac;
                    }
                }
            }
        }
        self.h = h_wanted;
        Ok(())
    }

    fn attempt(&mut self, h: f64, f0: &SVector<f64, N>) -> Attempt<N> {
        let tab = self.tab;
        // The matrix was factored for h_LU, within the band around h: the iteration
        // converges to the same stage values, at a rate that the test below watches.
        let lu = &self.lu.as_ref().expect("factored").1;
        let hg = h * tab.gamma;
        let mut k = [SVector::<f64, N>::zeros(); 4];
        k[0] = *f0;
        let mut z = SVector::<f64, N>::zeros();
        let mut theta_max: f64 = 0.0;
        let mut fz = SVector::<f64, N>::zeros();
        let mut inv_scale = SVector::<f64, N>::zeros();
        for i in 0..N {
            inv_scale[i] = 1.0 / (self.atol[i] + self.opt.rtol * self.y[i].abs());
        }
        // The rate of the last iteration, carried from step to step and stage to stage
        // (relaxed once per step, as RADAU5's FACCON).
        let mut eta = self.eta.max(f64::EPSILON).powf(0.8);
        for i in 1..4 {
            let mut s = self.y;
            for j in 0..i {
                s.axpy(h * tab.a[i][j], &k[j], 1.0);
            }
            z.copy_from(&s);
            z.axpy(hg, &k[i - 1], 1.0);
            if self.opt.extrapolate && i == 2 {
                // k_3 ~ k_2 + (k_2 - k_1) (c_3 - c_2) / c_2
                let r = (tab.c[2] - tab.c[1]) / tab.c[1];
                z.axpy(hg * r, &k[1], 1.0);
                z.axpy(-hg * r, &k[0], 1.0);
            }
            let ti = self.t + tab.c[i] * h;
            let mut prev = 0.0;
            let mut converged = false;
            for it in 0..self.opt.max_newton {
                self.sys.rhs(ti, z.as_slice(), fz.as_mut_slice());
                self.stats.rhs += 1;
                self.stats.newton += 1;
                // Residual of Z = s + h gamma f(Z), solved with the frozen matrix.
                let mut dz = s - z;
                dz.axpy(hg, &fz, 1.0);
                if !lu.solve_mut(&mut dz) || !dz.iter().all(|v| v.is_finite()) {
                    return Attempt::NewtonFailed;
                }
                z += dz;
                let nrm = Self::scaled_norm(&dz, &inv_scale);
                if it > 0 {
                    let theta = nrm / prev;
                    theta_max = theta_max.max(theta);
                    if theta >= 0.99 {
                        return Attempt::NewtonFailed;
                    }
                    eta = theta / (1.0 - theta);
                    let left = (self.opt.max_newton - 1 - it) as i32;
                    if theta.powi(left) / (1.0 - theta) * nrm > self.opt.kappa {
                        return Attempt::NewtonFailed;
                    }
                }
                prev = nrm;
                if eta * nrm <= self.opt.kappa || nrm == 0.0 {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Attempt::NewtonFailed;
            }
            self.eta = eta;
            k[i] = (z - s) / hg;
        }
        let mut err = SVector::<f64, N>::zeros();
        for j in 0..4 {
            err.axpy(h * tab.e[j], &k[j], 1.0);
        }
        let err = self.norm(&err, &z);
        Attempt::Done {
            err,
            y_new: z,
            k_last: k[3],
            theta_max,
        }
    }
}

enum Attempt<const N: usize> {
    NewtonFailed,
    Done {
        err: f64,
        y_new: SVector<f64, N>,
        k_last: SVector<f64, N>,
        theta_max: f64,
    },
}
