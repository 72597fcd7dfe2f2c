//! One attempted Rosenbrock-Wanner step: the iteration matrix (the system's structured
//! factorization or a dense LU), the stages, the new solution and its (filtered) error
//! estimate.

use super::{StiffIntegrator, StiffSystem, Tableau, format_state};
use crate::physics::error::{PResult, PhysicsError};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimMin, OVector};

/// Filter the error estimate through `(I - h gamma J)^-1` (one solve more per step, see the
/// module doc): on for the measured fewer steps with the inputs held.
const FILTER_ERROR: bool = true;

impl<S: StiffSystem, D: Dim + DimMin<D, Output = D>> StiffIntegrator<S, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// One attempted step of size `h` from `(t, y)` with `f0`, `dfdt`, `jac` in the work;
    /// writes the candidate into `work.y_new` and returns the error norm (infinite when a
    /// stage is not finite).
    pub(super) fn attempt<const NS: usize>(
        &mut self,
        tab: &Tableau<NS>,
        t: f64,
        h: f64,
    ) -> PResult<f64> {
        let w = &mut self.work;
        let n = self.cur.y.len();
        let singular = |y: &OVector<f64, D>| {
            PhysicsError(format!(
                "stiff integration failed at t = {t} s: the iteration matrix I/(h gamma) - J is singular (h = {h:e} s); y = {}",
                format_state(y.as_slice())
            ))
        };
        let fac = 1.0 / (h * tab.gamma);
        // The system's structured factorization if it has one, else a dense LU.
        let dense =
            match self
                .system
                .factor_structured(fac, w.jac.as_slice(), w.factor.as_mut_slice())
            {
                Some(true) => None,
                Some(false) => return Err(singular(&self.cur.y)),
                None => {
                    let mut m = w.jac.clone();
                    for x in m.as_mut_slice() {
                        *x = -*x;
                    }
                    for i in 0..n {
                        m[(i, i)] += fac;
                    }
                    Some(m.lu())
                }
            };
        // Slice axpys, one per non-zero coefficient (a fused pass per element with the
        // coefficient loop inside measured 8 % more instructions per communication step).
        let y = self.cur.y.as_slice();
        let inv_h = 1.0 / h;
        for i in 0..NS {
            let (done, rest) = w.u.split_at_mut(i);
            let ui = &mut rest[0];
            if i == 0 {
                ui.copy_from(&w.f0);
            } else if !tab.new_f[i] {
                ui.copy_from(&w.f_last);
            } else {
                let stage = w.stage.as_mut_slice();
                stage.copy_from_slice(y);
                for (j, uj) in done.iter().enumerate() {
                    if tab.a[i][j] != 0.0 {
                        axpy(tab.a[i][j], uj.as_slice(), stage);
                    }
                }
                self.system
                    .rhs(t + tab.alpha[i] * h, stage, ui.as_mut_slice());
                self.cur.stats.rhs += 1;
            }
            if i + 1 < NS && !tab.new_f[i + 1] {
                w.f_last.copy_from(ui);
            }
            let ui_s = ui.as_mut_slice();
            for (j, uj) in done.iter().enumerate() {
                if tab.c[i][j] != 0.0 {
                    axpy(tab.c[i][j] * inv_h, uj.as_slice(), ui_s);
                }
            }
            if tab.gamma_i[i] != 0.0 {
                axpy(tab.gamma_i[i] * h, w.dfdt.as_slice(), ui_s);
            }
            let solved = match &dense {
                Some(lu) => lu.solve_mut(ui),
                None => self
                    .system
                    .solve_structured(w.factor.as_slice(), ui.as_mut_slice()),
            };
            if !solved {
                return Err(singular(&self.cur.y));
            }
            if !ui.as_slice().iter().all(|v| v.is_finite()) {
                return Ok(f64::INFINITY);
            }
        }
        let (y_new, err) = (w.y_new.as_mut_slice(), w.err.as_mut_slice());
        y_new.copy_from_slice(y);
        err.fill(0.0);
        for (i, ui) in w.u[..NS].iter().enumerate() {
            if tab.m[i] != 0.0 {
                axpy(tab.m[i], ui.as_slice(), y_new);
            }
            if tab.e[i] != 0.0 {
                axpy(tab.e[i], ui.as_slice(), err);
            }
        }
        if FILTER_ERROR {
            // RADAU5-style filter (Hairer & Wanner IV.8): (I - h gamma J)^-1 err = g W^-1 err.
            for x in err.iter_mut() {
                *x *= fac;
            }
            let solved = match &dense {
                Some(lu) => lu.solve_mut(&mut w.err),
                None => self
                    .system
                    .solve_structured(w.factor.as_slice(), w.err.as_mut_slice()),
            };
            if !solved {
                return Err(singular(&self.cur.y));
            }
        }
        let (err, y_new) = (&self.work.err, &self.work.y_new);
        Ok(self.norm(err, &self.cur.y, y_new))
    }
}

/// `y += a x` on slices.
#[inline(always)]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
