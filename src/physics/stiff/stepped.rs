//! [`Stepped`]: a stiff model advanced one communication step at a time, the one layer between
//! the integrator and a component. It owns
//! * the inputs over the step, value and derivative ([`Driven`]: `u(t) = u_0 + (t - t_0) du`,
//!   FMI input derivatives, `du = 0` when the master holds its inputs);
//! * the advance to the communication point, with the caller's clock (below);
//! * undo on error: a failed step leaves the model, its state, clock and inputs as they were,
//!   so the caller can retry or continue;
//! * the one serializable checkpoint: `(model with its inputs, options, integrator state)`,
//!   which continues bit-identically after deserialization (module doc of [`super`]).
//!
//! A model plugs in by implementing [`DrivenSystem`]: its right-hand side and Jacobian at given
//! inputs, `df/dt` from the input derivatives, its state checks and, optionally, a structured
//! solve of the iteration matrix. The inputs are a small struct of real signals
//! ([`InputSignals`]).

use super::{FixedStiffIntegrator, IntegratorState, StiffOptions, StiffStats, StiffSystem};
use crate::physics::error::{PResult, PhysicsError, require_positive};
use nalgebra::{Const, DimMin};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The inputs of a [`DrivenSystem`]: a fixed set of real signals.
pub trait InputSignals:
    Copy + Default + PartialEq + std::fmt::Debug + Serialize + DeserializeOwned
{
    /// `self + s rate`, signal by signal: the inputs a time `s` into a step.
    fn along(&self, rate: &Self, s: f64) -> Self;
    /// Each signal with its name.
    fn signals(&self) -> impl IntoIterator<Item = (&'static str, f64)>;
}

/// A stiff model `dy/dt = f(y, u)` driven by inputs `u` (which [`Driven`] makes functions of
/// time over a step).
pub trait DrivenSystem: Clone + Serialize + DeserializeOwned {
    /// The input signals.
    type Inputs: InputSignals;
    /// `true`: each step starts at the caller's time (within the tolerance of
    /// [`Stepped::advance`]), so the integrator's clock is the master's; `false`: from the
    /// integrator's own sum of intervals, the inputs still referred to the caller's time. The
    /// two differ by rounding only (a master computes `t_0 + k h`); each model keeps the clock
    /// its results were validated with.
    const ADOPT_CALLER_TIME: bool = true;
    /// Number of states.
    fn n_states(&self) -> usize;
    /// `dy = f(y, u)`; finite for every state the solver may try (see
    /// [`StiffSystem::rhs`]).
    fn rhs(&self, y: &[f64], u: &Self::Inputs, dy: &mut [f64]);
    /// `dy = f(y, u)` and the Jacobian `df/dy` (column-major, arriving in any state) in one
    /// evaluation.
    fn rhs_and_jacobian(&self, y: &[f64], u: &Self::Inputs, dy: &mut [f64], jac: &mut [f64]);
    /// `df/dt = df/du du` at `(y, u)` given `f = f(y, u)`; returns the right-hand sides
    /// spent. Default: a forward difference along the input derivatives (one right-hand side;
    /// zero with the inputs held).
    fn time_derivative(
        &self,
        y: &[f64],
        u: &Self::Inputs,
        du: &Self::Inputs,
        f: &[f64],
        dfdt: &mut [f64],
    ) -> u64 {
        if *du == Self::Inputs::default() {
            dfdt.fill(0.0);
            return 0;
        }
        let dt = f64::EPSILON.sqrt();
        self.rhs(y, &u.along(du, dt), dfdt);
        for (d, &f0) in dfdt.iter_mut().zip(f) {
            *d = (*d - f0) / dt;
        }
        1
    }
    /// See [`StiffSystem::factor_structured`].
    fn factor_structured(&self, _g: f64, _jac: &[f64], _factor: &mut [f64]) -> Option<bool> {
        None
    }
    /// See [`StiffSystem::solve_structured`].
    fn solve_structured(&self, _factor: &[f64], _b: &mut [f64]) -> bool {
        false
    }
    /// Reject a state the model cannot be in at time `t` with inputs `u` (see
    /// [`StiffSystem::check_state`]); the error names the time, inputs and cause.
    fn check_state(&self, _t: f64, _y: &[f64], _u: &Self::Inputs) -> PResult<()> {
        Ok(())
    }
}

/// A [`DrivenSystem`] with its inputs over the current step, `u(t) = u_0 + (t - t_0) du`: the
/// [`StiffSystem`] the integrator advances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "", deserialize = ""))]
pub struct Driven<M: DrivenSystem> {
    model: M,
    t_0: f64,
    u_0: M::Inputs,
    du: M::Inputs,
}

impl<M: DrivenSystem> Driven<M> {
    /// The model with inputs `u_0 + (t - t_0) du`.
    pub fn new(model: M, t_0: f64, u_0: M::Inputs, du: M::Inputs) -> Self {
        Driven {
            model,
            t_0,
            u_0,
            du,
        }
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Set the inputs of the next step: `u_0 + (t - t_0) du`.
    pub fn set_inputs(&mut self, t_0: f64, u_0: M::Inputs, du: M::Inputs) {
        (self.t_0, self.u_0, self.du) = (t_0, u_0, du);
    }

    /// `(t_0, u_0, du)`.
    pub fn inputs(&self) -> (f64, M::Inputs, M::Inputs) {
        (self.t_0, self.u_0, self.du)
    }

    /// The inputs at time `t`.
    #[inline]
    pub fn inputs_at(&self, t: f64) -> M::Inputs {
        self.u_0.along(&self.du, t - self.t_0)
    }
}

impl<M: DrivenSystem> StiffSystem for Driven<M> {
    #[inline]
    fn n_states(&self) -> usize {
        self.model.n_states()
    }
    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.model.rhs(y, &self.inputs_at(t), dy)
    }
    #[inline]
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        let mut dy = vec![0.0; y.len()];
        self.model
            .rhs_and_jacobian(y, &self.inputs_at(t), &mut dy, jac)
    }
    #[inline]
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.model.rhs_and_jacobian(y, &self.inputs_at(t), dy, jac)
    }
    #[inline]
    fn time_derivative(&self, t: f64, y: &[f64], f: &[f64], dfdt: &mut [f64]) -> u64 {
        self.model
            .time_derivative(y, &self.inputs_at(t), &self.du, f, dfdt)
    }
    #[inline]
    fn factor_structured(&self, g: f64, jac: &[f64], factor: &mut [f64]) -> Option<bool> {
        self.model.factor_structured(g, jac, factor)
    }
    #[inline]
    fn solve_structured(&self, factor: &[f64], b: &mut [f64]) -> bool {
        self.model.solve_structured(factor, b)
    }
    #[inline]
    fn check_state(&self, t: f64, y: &[f64]) -> PResult<()> {
        self.model.check_state(t, y, &self.inputs_at(t))
    }
}

/// A [`DrivenSystem`] of `N` states with its fixed-size integrator, advanced by communication
/// steps. Serialized as `(model and inputs, options, integrator state)` and rebuilt on
/// deserialization.
#[derive(Clone)]
pub struct Stepped<M: DrivenSystem, const N: usize> {
    integrator: FixedStiffIntegrator<Driven<M>, N>,
}

impl<M: DrivenSystem, const N: usize> Stepped<M, N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    /// The model at `(t_0, y_0)` with inputs `u_0` (held until the first step).
    pub fn start(
        model: M,
        t_0: f64,
        y_0: &[f64],
        u_0: M::Inputs,
        options: StiffOptions,
    ) -> PResult<Self> {
        let system = Driven::new(model, t_0, u_0, M::Inputs::default());
        Ok(Stepped {
            integrator: FixedStiffIntegrator::new(system, t_0, y_0, options)?,
        })
    }

    /// Advance from `t` (the current time, within `1e-9` relative) by `h` with inputs
    /// `u(t') = u + (t' - t) du`. Transactional: on error the model is unchanged (state, clock,
    /// inputs), so the caller can continue or retry.
    pub fn advance(&mut self, t: f64, h: f64, u: M::Inputs, du: M::Inputs) -> PResult<()> {
        Self::check_call(self.integrator.t(), t, h, &u, &du)?;
        let (clock, inputs) = (self.integrator.t(), self.integrator.system().inputs());
        let result = self.run(t, h, u, du);
        if result.is_err() {
            // The integrator keeps its state on error; put the inputs and the clock back.
            let (t_0, u_0, du_0) = inputs;
            self.integrator.system_mut().set_inputs(t_0, u_0, du_0);
            self.integrator.sync_time(clock);
        }
        result
    }

    /// [`Self::advance`], then `accept(model, y, u_end)` at the end (`u_end = u + h du`, the
    /// inputs the caller holds there): an error of `accept` undoes the step as well, e.g.
    /// outputs that cannot be evaluated at the new state.
    pub fn advance_then<T>(
        &mut self,
        t: f64,
        h: f64,
        u: M::Inputs,
        du: M::Inputs,
        accept: impl FnOnce(&M, &[f64], &M::Inputs) -> PResult<T>,
    ) -> PResult<T> {
        Self::check_call(self.integrator.t(), t, h, &u, &du)?;
        let (start, inputs) = (
            self.integrator.checkpoint(),
            self.integrator.system().inputs(),
        );
        let u_end = u.along(&du, h);
        let result = self.run(t, h, u, du).and_then(|()| {
            let i = &self.integrator;
            accept(i.system().model(), i.y(), &u_end)
        });
        if result.is_err() {
            // The checkpoint holds the clock too.
            self.integrator.rollback(start);
            let (t_0, u_0, du_0) = inputs;
            self.integrator.system_mut().set_inputs(t_0, u_0, du_0);
        }
        result
    }

    /// The checks of a call at `t` by `h` of a model at `now`.
    #[inline]
    fn check_call(now: f64, t: f64, h: f64, u: &M::Inputs, du: &M::Inputs) -> PResult<()> {
        // A master computes communication points as t_0 + k h, the integrator sums its
        // intervals: the two differ by rounding (~1e-11 s after 1e5 steps). Within 1e-9
        // (the FMI layer's tolerance for currentCommunicationPoint) the call is at the
        // current time; beyond, it is an error.
        let on_time = (t - now).abs() <= 1e-9 * now.abs().max(h.abs()).max(1.0);
        // One test for all signals: `x * 0` is 0 for a finite `x`, NaN otherwise.
        let zero = |s: &M::Inputs| s.signals().into_iter().map(|(_, v)| v * 0.0).sum::<f64>();
        if on_time && h > 0.0 && h < f64::INFINITY && zero(u) + zero(du) == 0.0 {
            return Ok(());
        }
        Self::refuse(now, t, h, u, du)
    }

    /// The error of a call [`Self::check_call`] refuses.
    #[cold]
    fn refuse(now: f64, t: f64, h: f64, u: &M::Inputs, du: &M::Inputs) -> PResult<()> {
        if !((t - now).abs() <= 1e-9 * now.abs().max(h.abs()).max(1.0)) {
            return Err(PhysicsError(format!(
                "t = {t} s: the model is at t = {now} s"
            )));
        }
        require_positive("h (communication step)", h)?;
        let bad = |s: &M::Inputs| s.signals().into_iter().find(|(_, v)| !v.is_finite());
        if let Some((name, v)) = bad(u) {
            return Err(PhysicsError(format!("input {name} = {v}: must be finite")));
        }
        if let Some((name, v)) = bad(du) {
            return Err(PhysicsError(format!(
                "input derivative d{name}/dt = {v}: must be finite"
            )));
        }
        Ok(())
    }

    /// Adopt the caller's clock (see [`DrivenSystem::ADOPT_CALLER_TIME`]), set the inputs of
    /// the step, check the state at its start (the inputs may have jumped) and advance to
    /// `t + h`. On error the integrator keeps its state; the caller puts the inputs back.
    fn run(&mut self, t: f64, h: f64, u: M::Inputs, du: M::Inputs) -> PResult<()> {
        let i = &mut self.integrator;
        if M::ADOPT_CALLER_TIME {
            i.sync_time(t);
        }
        i.system_mut().set_inputs(t, u, du);
        i.system().check_state(t, i.y())?;
        i.advance(t + h)
    }

    /// The model.
    pub fn model(&self) -> &M {
        self.integrator.system().model()
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.integrator.t()
    }

    /// Current state vector.
    pub fn y(&self) -> &[f64] {
        self.integrator.y()
    }

    /// The integrator's options (tolerances, method).
    pub fn options(&self) -> &StiffOptions {
        self.integrator.options()
    }

    /// Work counts of the integrator so far (steps, right-hand sides, Jacobians, LUs).
    pub fn stats(&self) -> StiffStats {
        self.integrator.stats()
    }
}

#[derive(Serialize)]
#[serde(bound(serialize = ""))]
struct SavedRef<'a, M: DrivenSystem>(&'a Driven<M>, &'a StiffOptions, &'a IntegratorState);
#[derive(Deserialize)]
#[serde(bound(deserialize = ""))]
struct Saved<M: DrivenSystem>(Driven<M>, StiffOptions, IntegratorState);

impl<M: DrivenSystem, const N: usize> Serialize for Stepped<M, N> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let i = &self.integrator;
        SavedRef(i.system(), i.options(), &i.state()).serialize(s)
    }
}

impl<'de, M: DrivenSystem, const N: usize> Deserialize<'de> for Stepped<M, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let Saved(system, options, state) = Saved::<M>::deserialize(d)?;
        let mut i = FixedStiffIntegrator::new(system, state.t, state.y.as_slice(), options)
            .map_err(serde::de::Error::custom)?;
        i.set_state(&state).map_err(serde::de::Error::custom)?;
        Ok(Stepped { integrator: i })
    }
}
