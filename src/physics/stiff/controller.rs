//! The step-size controller: [`StiffIntegrator::advance`] steps from the current time to the
//! end of the interval, proposing each step from the error estimate of the last (the
//! standard controller `h_new = h * clamp(SAFETY err^(-1/(p+1)), FAC_MIN, FAC_MAX)`, no
//! growth right after a rejection), the first step of an interval bounded by the first
//! accepted step of the last one (module doc of [`super`]).

use super::{
    RODAS4, ROS2, ROS3, ROS34PW2, StiffIntegrator, StiffMethod, StiffSystem, Tableau, format_state,
};
use crate::physics::error::{PResult, PhysicsError};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimMin};

/// Rejections of a step by [`StiffSystem::check_state`] before its error is returned.
const STATE_RETRIES: u32 = 6;
/// Step-size factor bounds of the controller.
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
const SAFETY: f64 = 0.9;
/// The first step of an interval may exceed the first accepted step of the last one by this.
const FIRST_STEP_GROWTH: f64 = 1.25;

/// The dimension bound of nalgebra's LU (`min(D, D) = D`); holds for every concrete
/// `Const<N>` and for `Dyn`, and must be repeated by code generic over `N`.
impl<S: StiffSystem, D: Dim + DimMin<D, Output = D>> StiffIntegrator<S, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Advance from the current time to `t_end` (> current time), stopping exactly there.
    /// On error the integrator keeps the state of the start of the call.
    pub fn advance(&mut self, t_end: f64) -> PResult<()> {
        match self.options.method {
            StiffMethod::Ros34Pw2 => self.advance_with(&ROS34PW2, t_end),
            StiffMethod::Rodas4 => self.advance_with(&RODAS4, t_end),
            StiffMethod::Ros3 => self.advance_with(&ROS3, t_end),
            StiffMethod::Ros2 => self.advance_with(&ROS2, t_end),
        }
    }

    fn advance_with<const NS: usize>(&mut self, tab: &Tableau<NS>, t_end: f64) -> PResult<()> {
        let t0 = self.cur.t;
        if !(t_end.is_finite() && t_end > t0) {
            return Err(PhysicsError(format!(
                "t_end = {t_end}: must be finite and > t = {t0}"
            )));
        }
        let start = self.checkpoint();
        let result = self.run(tab, t0, t_end);
        if result.is_err() {
            // Transactional: the state (statistics included) goes back.
            self.rollback(start);
        }
        result
    }

    fn run<const NS: usize>(&mut self, tab: &Tableau<NS>, t0: f64, t_end: f64) -> PResult<()> {
        let fail = |what: String, t: f64, y: &[f64]| {
            PhysicsError(format!(
                "stiff integration failed at t = {t} s (interval {t0} -> {t_end}): {what}; y = {}",
                format_state(y)
            ))
        };
        let t_tol = 16.0 * f64::EPSILON * t_end.abs().max(t_end - t0);
        let mut attempts = 0usize;
        // The step the controller wants, before truncation to the communication point. The
        // first step of a call starts at most a little above the first accepted step of the
        // last call: inputs that jump at communication points excite the same fast transient
        // at the start of every interval, which the last step of an interval knows nothing of.
        let mut h_wanted = if self.cur.h_first > 0.0 {
            self.cur.h.min(FIRST_STEP_GROWTH * self.cur.h_first)
        } else {
            self.cur.h
        };
        let mut first = true;
        let mut state_rejects = 0u32;
        let mut need_f0 = true;
        loop {
            let remaining = t_end - self.cur.t;
            if remaining <= t_tol {
                break;
            }
            let t = self.cur.t;
            let w = &mut self.work;
            if need_f0 {
                // f, df/dt and J at the start of the step (kept across a rejection).
                // Through slices: nalgebra's generic matrix iterators cost ~15 instructions
                // per element here (callgrind), a plain slice loop one or two.
                self.system.rhs_and_jacobian(
                    t,
                    self.cur.y.as_slice(),
                    w.f0.as_mut_slice(),
                    w.jac.as_mut_slice(),
                );
                if !w.f0.as_slice().iter().all(|v| v.is_finite()) {
                    return Err(fail(
                        "the right-hand side is not finite".into(),
                        t,
                        self.cur.y.as_slice(),
                    ));
                }
                let extra = if tab.gamma_i.iter().any(|&g| g != 0.0) {
                    self.system.time_derivative(
                        t,
                        self.cur.y.as_slice(),
                        w.f0.as_slice(),
                        w.dfdt.as_mut_slice(),
                    )
                } else {
                    0
                };
                self.cur.stats.rhs += 1 + extra;
                self.cur.stats.jacobians += 1;
                need_f0 = false;
                if h_wanted <= 0.0 {
                    // Initial step (Hairer, Norsett & Wanner II.4): 1 % of |y| / |f|.
                    let d0 = self.norm(&self.cur.y, &self.cur.y, &self.cur.y);
                    let d1 = self.norm(&self.work.f0, &self.cur.y, &self.cur.y);
                    h_wanted = if d0 < 1e-5 || d1 < 1e-5 {
                        1e-6
                    } else {
                        0.01 * d0 / d1
                    }
                    .min(remaining);
                }
            }
            let truncated = h_wanted * 1.1 >= remaining;
            let h = if truncated { remaining } else { h_wanted };
            if h < self.options.h_min {
                return Err(fail(
                    format!("step size {h:e} s below h_min = {:e} s", self.options.h_min),
                    t,
                    self.cur.y.as_slice(),
                ));
            }
            attempts += 1;
            if attempts > self.options.max_steps_per_advance {
                return Err(fail(
                    format!("more than {} steps", self.options.max_steps_per_advance),
                    t,
                    self.cur.y.as_slice(),
                ));
            }
            let err = self.attempt(tab, t, h)?;
            self.cur.stats.lus += 1;
            let mut accepted = err <= 1.0;
            let t_new = if truncated { t_end } else { t + h };
            if accepted && let Err(e) = self.system.check_state(t_new, self.work.y_new.as_slice()) {
                // A step the error estimate accepts may still land on a state the system
                // rejects (a gas volume collapsed within a loose tolerance's step): reject
                // it and shrink, and fail only if the state stays impossible at
                // FAC_MIN^STATE_RETRIES of the step.
                state_rejects += 1;
                if state_rejects > STATE_RETRIES {
                    return Err(e);
                }
                accepted = false;
            }
            let mut fac = if err.is_finite() && err > 0.0 {
                // `powf`: `1 / cbrt` measured 0.1 k instructions more per communication step.
                (SAFETY * err.powf(-tab.exponent)).clamp(FAC_MIN, FAC_MAX)
            } else if err == 0.0 {
                FAC_MAX
            } else {
                FAC_MIN
            };
            if accepted {
                if self.cur.after_reject {
                    fac = fac.min(1.0);
                }
                std::mem::swap(&mut self.cur.y, &mut self.work.y_new);
                self.cur.t = t_new;
                self.cur.stats.steps += 1;
                self.cur.after_reject = false;
                if first {
                    self.cur.h_first = h;
                    first = false;
                }
                // A truncated step says little about the step wanted next: keep the larger.
                h_wanted = if truncated {
                    (h * fac).max(h_wanted)
                } else {
                    h * fac
                };
                need_f0 = true;
            } else {
                self.cur.stats.rejected += 1;
                self.cur.after_reject = true;
                h_wanted = if err <= 1.0 { h * FAC_MIN } else { h * fac };
            }
        }
        self.cur.h = h_wanted;
        Ok(())
    }
}
