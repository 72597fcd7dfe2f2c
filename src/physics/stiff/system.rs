//! The interface between a stiff model and the integrator: [`StiffSystem`] (right-hand side,
//! analytic Jacobian, `df/dt`, the structured-solve hooks of the iteration matrix, state
//! checks), and the finite differences a system without its own derivatives falls back on.

use crate::physics::error::PResult;

/// A stiff ODE `dy/dt = f(t, y)` with an analytic Jacobian.
pub trait StiffSystem: Clone {
    /// Number of states.
    fn n_states(&self) -> usize;
    /// `dy = f(t, y)`. Must be finite for every state the solver may try; report physically
    /// impossible states through [`Self::check_state`] rather than by returning NaN.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// The Jacobian `df/dy`, written column-major into `jac` (`jac[i + n * j] = df_i/dy_j`),
    /// which arrives zero-filled.
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]);
    /// `dy = f(t, y)` and the Jacobian in one call, as the integrator needs them at the start
    /// of every step; `jac` arrives in any state (the default zero-fills it before
    /// [`Self::jacobian`]). A system whose Jacobian is computed alongside its right-hand side
    /// overrides this to evaluate the shared terms once (measured on the higher-order damper:
    /// one right-hand side and one `powf` fewer per Jacobian).
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, y, dy);
        jac.fill(0.0);
        self.jacobian(t, y, jac);
    }
    /// `df/dt` at `(t, y)`, given `f = f(t, y)`. Default: a forward difference (one
    /// right-hand side); a system that knows it is autonomous over the current interval
    /// (e.g. inputs held) should write zeros, one that knows the derivative analytically
    /// should write it. Returns the number of right-hand sides spent (statistics).
    fn time_derivative(&self, t: f64, y: &[f64], f: &[f64], dfdt: &mut [f64]) -> u64 {
        forward_difference_in_time(self, t, y, f, dfdt);
        1
    }
    /// Factor the iteration matrix `W = g I - J` (`g = 1/(h gamma)`, `jac` as written by
    /// [`Self::rhs_and_jacobian`], column-major) using the sparsity of `J`, into `factor`
    /// (`n * n` values, any content on entry), for [`Self::solve_structured`]. Returns `None`
    /// (the default) for a system with no structure to exploit: the integrator then factors
    /// `W` densely (nalgebra's LU with partial pivoting); `Some(false)` if `W` is singular.
    /// A system that overrides this must override [`Self::solve_structured`] too.
    fn factor_structured(&self, _g: f64, _jac: &[f64], _factor: &mut [f64]) -> Option<bool> {
        None
    }
    /// Solve `W x = b` in place with the factorization written by
    /// [`Self::factor_structured`]. Returns `false` if the system has none (the default: the
    /// integrator then reports a failed step rather than use an unsolved vector).
    fn solve_structured(&self, _factor: &[f64], _b: &mut [f64]) -> bool {
        false
    }
    /// Called after every accepted internal step: an error stops the integration and is
    /// returned by [`StiffIntegrator::advance`] (e.g. a collapsed gas volume).
    fn check_state(&self, _t: f64, _y: &[f64]) -> PResult<()> {
        Ok(())
    }
}

/// `dfdt = (f(t + dt, y) - f) / dt` with `dt = sqrt(eps) max(|t|, 1 s)`: the default of
/// [`StiffSystem::time_derivative`].
pub fn forward_difference_in_time<S: StiffSystem + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64],
    f: &[f64],
    dfdt: &mut [f64],
) {
    let dt = f64::EPSILON.sqrt() * t.abs().max(1.0);
    let t1 = t + dt;
    let dt = t1 - t; // the representable increment
    sys.rhs(t1, y, dfdt);
    for (d, &f0) in dfdt.iter_mut().zip(f) {
        *d = (*d - f0) / dt;
    }
}

/// Fill `jac` (column-major, `n x n`) by central differences of `rhs`: for tests of analytic
/// Jacobians and for systems without one. `rel_step` is the relative perturbation,
/// `scale[j]` the minimum perturbation.
pub fn finite_difference_jacobian<S: StiffSystem>(
    sys: &S,
    t: f64,
    y: &[f64],
    scale: &[f64],
    rel_step: f64,
) -> Vec<f64> {
    let n = y.len();
    let mut jac = vec![0.0; n * n];
    let mut f_plus = vec![0.0; n];
    let mut f_minus = vec![0.0; n];
    let mut yp = y.to_vec();
    for j in 0..n {
        let dh = rel_step * y[j].abs().max(scale[j]);
        yp[j] = y[j] + dh;
        sys.rhs(t, &yp, &mut f_plus);
        yp[j] = y[j] - dh;
        sys.rhs(t, &yp, &mut f_minus);
        yp[j] = y[j];
        for i in 0..n {
            jac[i + n * j] = (f_plus[i] - f_minus[i]) / (2.0 * dh);
        }
    }
    jac
}
