//! The integrator type ([`StiffIntegrator`], [`FixedStiffIntegrator`] for the FMUs): its
//! construction, accessors, and the persistent state (save/restore as a serializable
//! [`IntegratorState`], rollback through a copy of it on the stack). The step-size
//! control is in `controller.rs`, one Rosenbrock step in `step.rs`.

use super::{StiffOptions, StiffStats, StiffSystem, format_state};
use crate::physics::error::{PResult, PhysicsError};
use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector, U1};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Everything that persists between the steps of a [`StiffIntegrator`], i.e. everything
/// needed to continue an integration bit-identically: one type in two forms.
/// * `IntegratorState<D>` of the integrator's own dimension (on the stack for
///   `D = Const<N>`): [`StiffIntegrator::checkpoint`] copies it, [`StiffIntegrator::rollback`]
///   puts it back, for a caller that must undo a successful [`StiffIntegrator::advance`]
///   within one communication step (no heap allocation on that path).
/// * `IntegratorState` (`D = Dyn`, the vector on the heap): [`StiffIntegrator::state`] and
///   [`StiffIntegrator::set_state`] (which checks it), the form a saved FMU state holds
///   without naming the dimension. Serialized as `t, y (a sequence), h, after_reject,
///   h_first, stats` in either form, so the bytes of a saved FMU state are the same.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "", deserialize = ""))]
pub struct IntegratorState<D: Dim = Dyn>
where
    DefaultAllocator: Allocator<D>,
{
    /// Time (s).
    pub t: f64,
    /// State vector.
    #[serde(serialize_with = "serialize_y", deserialize_with = "deserialize_y")]
    pub y: OVector<f64, D>,
    /// Step size to try first in the next call (s); 0 means the initial-step heuristic.
    pub h: f64,
    /// The last step was rejected: the next may not grow.
    pub after_reject: bool,
    /// The first accepted step of the last call of `advance` (s; 0: none yet).
    pub h_first: f64,
    /// Work counts (statistics only).
    pub stats: StiffStats,
}

fn serialize_y<D: Dim, Se: Serializer>(y: &OVector<f64, D>, s: Se) -> Result<Se::Ok, Se::Error>
where
    DefaultAllocator: Allocator<D>,
{
    y.as_slice().serialize(s)
}

fn deserialize_y<'de, D: Dim, De: Deserializer<'de>>(d: De) -> Result<OVector<f64, D>, De::Error>
where
    DefaultAllocator: Allocator<D>,
{
    let y = Vec::<f64>::deserialize(d)?;
    match D::try_to_usize() {
        Some(n) if n != y.len() => Err(serde::de::Error::custom(format!(
            "IntegratorState.y: {} values for {n} states",
            y.len()
        ))),
        _ => Ok(OVector::from_vec_generic(D::from_usize(y.len()), U1, y)),
    }
}

/// Check a start `(t0, y0)` for a system of `n` states: `n` values, all finite.
pub fn check_start(n: usize, t0: f64, y0: &[f64]) -> PResult<()> {
    if y0.len() != n {
        return Err(PhysicsError(format!(
            "y0: {} values given for {n} states",
            y0.len()
        )));
    }
    if !t0.is_finite() || y0.iter().any(|v| !v.is_finite()) {
        return Err(PhysicsError(format!(
            "t0 = {t0}, y0 = {}: must be finite",
            format_state(y0)
        )));
    }
    Ok(())
}

/// Work vectors of one step (overwritten before being read: not part of the state).
#[derive(Clone)]
pub(super) struct Work<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    pub(super) f0: OVector<f64, D>,
    pub(super) dfdt: OVector<f64, D>,
    pub(super) stage: OVector<f64, D>,
    pub(super) y_new: OVector<f64, D>,
    pub(super) err: OVector<f64, D>,
    /// The right-hand side of the last stage, for a stage that reuses it.
    pub(super) f_last: OVector<f64, D>,
    pub(super) u: [OVector<f64, D>; 6],
    pub(super) jac: OMatrix<f64, D, D>,
    /// Storage of [`StiffSystem::factor_structured`].
    pub(super) factor: OMatrix<f64, D, D>,
}

/// A stiff integrator of a system of dimension `D` ([`Const<N>`] or [`Dyn`]) that owns its
/// system and advances it interval by interval.
#[derive(Clone)]
pub struct StiffIntegrator<S: StiffSystem, D: Dim = Dyn>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    pub(super) system: S,
    pub(super) options: StiffOptions,
    pub(super) atol: OVector<f64, D>,
    /// Everything that persists between steps (a checkpoint is a copy of it).
    pub(super) cur: IntegratorState<D>,
    pub(super) work: Work<D>,
}

/// The integrator of a system of `N` states, everything on the stack.
pub type FixedStiffIntegrator<S, const N: usize> = StiffIntegrator<S, Const<N>>;

impl<S: StiffSystem, D: Dim> StiffIntegrator<S, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// An integrator at time `t0` and state `y0`. For `D = Const<N>` the system must have
    /// `N` states.
    pub fn new(system: S, t0: f64, y0: &[f64], options: StiffOptions) -> PResult<Self> {
        let n = system.n_states();
        let d = D::try_to_usize().map_or_else(
            || Ok(D::from_usize(n)),
            |m| {
                if m == n {
                    Ok(D::from_usize(n))
                } else {
                    Err(PhysicsError(format!(
                        "the system has {n} states, the integrator is built for {m}"
                    )))
                }
            },
        )?;
        options.validate(n)?;
        check_start(n, t0, y0)?;
        let zeros = || OVector::<f64, D>::zeros_generic(d, U1);
        let atol = OVector::<f64, D>::from_iterator_generic(
            d,
            U1,
            options
                .nominal
                .iter()
                .map(|s| s * options.rtol.min(options.atol_cap)),
        );
        Ok(StiffIntegrator {
            system,
            atol,
            cur: IntegratorState {
                t: t0,
                y: OVector::<f64, D>::from_column_slice_generic(d, U1, y0),
                h: 0.0,
                after_reject: false,
                h_first: 0.0,
                stats: StiffStats::default(),
            },
            work: Work {
                f0: zeros(),
                dfdt: zeros(),
                stage: zeros(),
                y_new: zeros(),
                err: zeros(),
                f_last: zeros(),
                u: std::array::from_fn(|_| zeros()),
                jac: OMatrix::<f64, D, D>::zeros_generic(d, d),
                factor: OMatrix::<f64, D, D>::zeros_generic(d, d),
            },
            options,
        })
    }

    /// The system (read access, e.g. to evaluate outputs at the current state).
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Mutable access to the system, e.g. to set the inputs of the next interval.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.cur.t
    }

    /// Current state vector.
    pub fn y(&self) -> &[f64] {
        self.cur.y.as_slice()
    }

    /// The options the integrator was built with.
    pub fn options(&self) -> &StiffOptions {
        &self.options
    }

    /// Work counts since the start.
    pub fn stats(&self) -> StiffStats {
        self.cur.stats
    }

    /// Snapshot for save/restore (serializable, bit-exact): the persistent state with the
    /// vector on the heap.
    pub fn state(&self) -> IntegratorState {
        let c = &self.cur;
        IntegratorState::<Dyn> {
            y: OVector::<f64, Dyn>::from_column_slice(c.y.as_slice()),
            t: c.t,
            h: c.h,
            after_reject: c.after_reject,
            h_first: c.h_first,
            stats: c.stats,
        }
    }

    /// Restore a snapshot taken with [`Self::state`]; the integration continues exactly as
    /// from the moment the snapshot was taken.
    pub fn set_state(&mut self, state: &IntegratorState) -> PResult<()> {
        let n = self.cur.y.len();
        if state.y.len() != n {
            return Err(PhysicsError(format!(
                "IntegratorState.y: {} values for {n} states",
                state.y.len()
            )));
        }
        if !state.t.is_finite()
            || !state.h.is_finite()
            || state.h < 0.0
            || !(state.h_first.is_finite() && state.h_first >= 0.0)
            || state.y.iter().any(|v| !v.is_finite())
        {
            return Err(PhysicsError(format!(
                "IntegratorState t = {}, h = {}, y = {}: must be finite (h >= 0)",
                state.t,
                state.h,
                format_state(state.y.as_slice())
            )));
        }
        let c = &mut self.cur;
        c.y.as_mut_slice().copy_from_slice(state.y.as_slice());
        (c.t, c.h, c.after_reject) = (state.t, state.h, state.after_reject);
        (c.h_first, c.stats) = (state.h_first, state.stats);
        Ok(())
    }

    /// Move the current time to `t` without changing the state: for a caller whose clock
    /// differs from the sum of the integrated intervals by rounding only.
    pub fn sync_time(&mut self, t: f64) {
        self.cur.t = t;
    }

    /// Overwrite the state vector at the current time (e.g. re-initialization); the next
    /// step starts from the initial-step heuristic.
    pub fn reset_y(&mut self, y: &[f64]) -> PResult<()> {
        let st = IntegratorState::<Dyn> {
            t: self.cur.t,
            y: OVector::<f64, Dyn>::from_column_slice(y),
            h: 0.0,
            after_reject: false,
            h_first: 0.0,
            stats: self.cur.stats,
        };
        self.set_state(&st)
    }

    /// Weighted RMS norm `sqrt(mean((v_i / (atol_i + rtol max(|y_i|, |w_i|)))^2))`.
    pub(super) fn norm(
        &self,
        v: &OVector<f64, D>,
        y: &OVector<f64, D>,
        w: &OVector<f64, D>,
    ) -> f64 {
        let rtol = self.options.rtol;
        let mut s = 0.0;
        for i in 0..v.len() {
            let sc = self.atol[i] + rtol * y[i].abs().max(w[i].abs());
            let r = v[i] / sc;
            s += r * r;
        }
        (s / v.len() as f64).sqrt()
    }

    /// The state, on the stack for `D = Const<N>`: for a caller that
    /// must undo a successful [`Self::advance`] (see [`Self::rollback`]).
    pub fn checkpoint(&self) -> IntegratorState<D> {
        self.cur.clone()
    }

    /// Return to a [`Self::checkpoint`] of this integrator.
    pub fn rollback(&mut self, c: IntegratorState<D>) {
        self.cur = c;
    }
}
