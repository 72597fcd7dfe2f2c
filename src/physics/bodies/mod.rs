//! Rigid-body models of H. Su (1990) with exact stepping:
//!
//! * [`SdofBody`]: the base-excited SDOF isolator of chapters 2-4 (2.1-2.3, 3.1-3.3, 4.1), Table 3.1;
//! * [`QuarterCarBody`]: the quarter vehicle (5.1, 5.2), Table 5.1;
//! * [`PitchPlaneBody`]: the in-plane bounce-pitch two-axle vehicle (5.3-5.8), Table 5.2;
//! * [`RollPlaneBody`]: the roll-plane vehicle with beam axle (6.1-6.12) and the steady-turning
//!   roll moment (6.133-6.136), Table 6.1.
//!
//! # Conventions (binding for the product)
//! Motions are measured from static equilibrium, vertical up positive. Element forces (dampers,
//! struts, tires, actuators) are *dynamic* forces, positive in TENSION: a force `f` between an upper
//! body point and a lower point pulls the upper point down (`-f`) and the lower point up (`+f`).
//! The built-in linear springs contribute `k z` like any element, `z = x_upper - x_lower`. The
//! thesis writes its equations in exactly this convention (`m xddot + k z + f = 0`), so (2.1),
//! (3.1), (5.1)-(5.6) and (6.1)-(6.4) are used literally; only the element forces are inputs here.
//! Tires are elements too: a tire force `f_t = k_t (x_wheel - x_road) + ...` pulls the wheel down.
//!
//! # Exact stepping
//! Every body is linear time-invariant, `xdot = A x + B u`. The FMI layer gives each input as a
//! value at the start of a step plus a rate, `u(t + s) = u0 + u1 s`, so one step is exactly
//! `x(h) = Phi x0 + Gamma_0 u0 + Gamma_1 u1` with `Phi = e^{A h}`, `Gamma_0 = int e^{A(h-s)} B ds`,
//! `Gamma_1 = int e^{A(h-s)} B s ds`: the blocks of the exponential of the augmented matrix
//! `[[A, B, 0], [0, 0, I], [0, 0, 0]] h` (Van Loan). They are computed once per step size and
//! cached ([`ExactStepper`]); a step is then three small matrix-vector products.
//! `A` and `B` are not written by hand: they are the columns of the (linear) equations of motion
//! evaluated on unit vectors, so the physics of each body is written once, in its `accelerations`.
#![allow(non_snake_case)]

mod pitch_plane;
mod quarter_car;
mod roll_plane;
mod sdof;

pub use pitch_plane::*;
pub use quarter_car::*;
pub use roll_plane::*;
pub use sdof::*;

use std::fmt::Debug;

use nalgebra::{DMatrix, SMatrix, SVector};
use serde::{Deserialize, Serialize, de::DeserializeOwned};

use super::error::{PResult, PhysicsError, require_finite, require_positive};
use crate::signals::Signals;

/// `x` at which the rounded step `1 - e^{-x} (1 + x)` of (3.38) reaches 99 % of its final value.
/// The roll-plane maneuver uses `lambda = ROUNDED_STEP_99_PERCENT / t_rise`.
pub const ROUNDED_STEP_99_PERCENT: f64 = 6.638352067993817;

// ---------------------------------------------------------------------------------------------
// The interface every body offers (the one generic co-simulation component drives it)
// ---------------------------------------------------------------------------------------------

/// A rigid body of this module: what the generic body component
/// (`components::bodies::Body`) needs to step it, read its outputs and offer its
/// continuous-time view. Every body is linear without offset (module doc), which
/// [`RigidBody::output_rates`] relies on.
pub trait RigidBody: Clone + Debug + Send + Serialize + DeserializeOwned + 'static {
    /// The parameters; `Default` is the thesis table.
    type Params: Clone + Debug + Default + PartialEq;
    type State: BodyState;
    /// The inputs, also used for their rates `d/dt` over a step: the body FMU's input
    /// variables (a [`signals!`](crate::signals) block).
    type Inputs: Signals;
    /// Every output: the body FMU's output variables (a [`signals!`](crate::signals) block).
    type Outputs: Signals;

    /// Validates `params` and builds the state-space model (the body's `new`).
    fn build(params: Self::Params) -> PResult<Self>;

    /// Exact step from time `t` to `t + h` for inputs `inputs + rates * s`; on error the state
    /// is unchanged. `t` matters only to a body with a built-in time function (the roll plane's
    /// maneuver); the others' `step` does not take it.
    fn step_at(
        &mut self,
        state: &mut Self::State,
        t: f64,
        inputs: &Self::Inputs,
        rates: &Self::Inputs,
        h: f64,
    ) -> PResult<()>;

    /// Every output at the current instant (an error names a non-finite input).
    fn outputs(&self, state: &Self::State, inputs: &Self::Inputs) -> PResult<Self::Outputs>;

    /// Time derivative of the state at time `t`: the velocities and the accelerations of the
    /// equations of motion (an error names a non-finite input).
    fn state_rate(
        &self,
        t: f64,
        state: &Self::State,
        inputs: &Self::Inputs,
    ) -> PResult<Self::State>;

    /// Time derivative of every output: the outputs are linear in state and inputs without
    /// offset, so it is the output map applied to the state rate and the input `rates`. The
    /// default takes the state rate at `t = 0`, exact for a time-invariant body; the roll plane,
    /// whose maneuver filter reads the time, overrides it.
    fn output_rates(
        &self,
        state: &Self::State,
        inputs: &Self::Inputs,
        rates: &Self::Inputs,
    ) -> PResult<Self::Outputs> {
        self.outputs(&self.state_rate(0.0, state, inputs)?, rates)
    }
}

/// The continuous-time linear model of a body, `xdot = A x + B u`, `y = C x + D u`, for the
/// frequency-domain analyses (the harmonic linearization of section 5.4): `A`, `B` are the
/// matrices its [`ExactStepper`] integrates, `C`, `D` the columns of its `outputs` on unit
/// vectors (exact: the outputs are linear without offset). One source of the physics.
pub trait LinearBody: RigidBody {
    /// Names of the output vector `y`, those of the body FMU's output variables.
    const OUTPUTS: &'static [&'static str] = <Self::Outputs as Signals>::NAMES;
    /// Names of the input vector `u`, those of the body FMU's input variables.
    const INPUTS: &'static [&'static str] = <Self::Inputs as Signals>::NAMES;

    /// `A` (states x states) and `B` (states x inputs).
    fn state_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>);

    /// `C` (outputs x states) and `D` (outputs x inputs).
    fn output_matrices(&self) -> PResult<(DMatrix<f64>, DMatrix<f64>)> {
        let (n, m, p) = (Self::State::N, Self::INPUTS.len(), Self::OUTPUTS.len());
        let zero_u = Self::Inputs::default();
        let mut C = DMatrix::zeros(p, n);
        for i in 0..n {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            let y = self.outputs(&Self::State::read_from(&e), &zero_u)?.values();
            C.set_column(i, &nalgebra::DVector::from_vec(y));
        }
        let zero_x = Self::State::read_from(&vec![0.0; n]);
        let mut D = DMatrix::zeros(p, m);
        for j in 0..m {
            let mut e = vec![0.0; m];
            e[j] = 1.0;
            let y = self
                .outputs(&zero_x, &Self::Inputs::from_slice(&e))?
                .values();
            D.set_column(j, &nalgebra::DVector::from_vec(y));
        }
        Ok((C, D))
    }
}

// ---------------------------------------------------------------------------------------------
// The time-invariant bodies: their physics is one function, the rest is generic
// ---------------------------------------------------------------------------------------------

/// The physics of a time-invariant body whose state struct is the state vector of its
/// state-space model (`N` states, `M` model inputs): every output from the parameters, the
/// state and the inputs, and the state rate. [`ExactBody`] builds the state-space model from
/// [`LinearPhysics::rate`] and steps it exactly; the SDOF isolator, the quarter vehicle and
/// the pitch plane are such bodies (the roll plane, with its time-dependent maneuver, is not).
pub trait LinearPhysics<const N: usize, const M: usize>:
    Clone + Debug + Send + Serialize + DeserializeOwned + 'static
{
    /// The body's name in error messages (its FMU's model identifier).
    const NAME: &'static str;
    /// Whether the inputs are checked before a step: needed when an input does not enter the
    /// step (then a non-finite value of it would not show in the result).
    const CHECK_INPUTS_BEFORE_STEP: bool = false;
    type Params: Clone + Debug + Default + PartialEq + Send + Serialize + DeserializeOwned;
    type State: BodyState + ToVector<N> + FromVector<N>;
    type Inputs: Signals + ToVector<M>;
    type Outputs: Signals;

    /// Refuses parameters outside the physics' domain, naming them.
    fn validate(p: &Self::Params) -> PResult<()>;
    /// The inputs of the model's input vector `u` (the inverse of [`ToVector::to_vector`]):
    /// by default the signals in declaration order.
    fn inputs_of(u: &SVector<f64, M>) -> Self::Inputs {
        Self::Inputs::from_slice(u.as_slice())
    }
    /// Every output at an instant, accelerations included (inputs unchecked).
    fn evaluate(p: &Self::Params, s: &Self::State, i: &Self::Inputs) -> Self::Outputs;
    /// The state's time derivative (inputs unchecked).
    fn rate(p: &Self::Params, s: &Self::State, i: &Self::Inputs) -> Self::State;
}

/// A time-invariant body of physics `P` with its exact stepper: the SDOF isolator, quarter
/// vehicle and pitch plane ([`SdofBody`], [`QuarterCarBody`], [`PitchPlaneBody`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ExactBody<P: LinearPhysics<N, M>, const N: usize, const M: usize> {
    params: P::Params,
    stepper: ExactStepper<N, M>,
}

impl<P: LinearPhysics<N, M>, const N: usize, const M: usize> ExactBody<P, N, M> {
    /// Validates `params` and builds the state-space model (`A`, `B` from
    /// [`LinearPhysics::rate`] on unit vectors).
    pub fn new(params: P::Params) -> PResult<Self> {
        P::validate(&params)?;
        let p = params.clone();
        let stepper = ExactStepper::from_linear_rhs(|x, u| {
            P::rate(&p, &P::State::from_vector(x), &P::inputs_of(u)).to_vector()
        });
        Ok(Self { params, stepper })
    }

    pub fn params(&self) -> &P::Params {
        &self.params
    }

    /// Exact step of length `h` for inputs `inputs + rates * s`. On error the state is unchanged.
    pub fn step(
        &mut self,
        state: &mut P::State,
        inputs: &P::Inputs,
        rates: &P::Inputs,
        h: f64,
    ) -> PResult<()> {
        if P::CHECK_INPUTS_BEFORE_STEP {
            inputs.validate(false)?;
            rates.validate(true)?;
        }
        self.stepper.step_state(P::NAME, state, inputs, rates, h)
    }

    /// `A` and `B` of the stepper as dynamic matrices.
    fn matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let (A, B) = (self.stepper.A(), self.stepper.B());
        (
            DMatrix::from_column_slice(N, N, A.as_slice()),
            DMatrix::from_column_slice(N, M, B.as_slice()),
        )
    }
}

impl<P: LinearPhysics<N, M>, const N: usize, const M: usize> RigidBody for ExactBody<P, N, M> {
    type Params = P::Params;
    type State = P::State;
    type Inputs = P::Inputs;
    type Outputs = P::Outputs;

    fn build(params: P::Params) -> PResult<Self> {
        Self::new(params)
    }

    #[inline]
    fn step_at(
        &mut self,
        state: &mut P::State,
        _t: f64,
        inputs: &P::Inputs,
        rates: &P::Inputs,
        h: f64,
    ) -> PResult<()> {
        self.step(state, inputs, rates, h)
    }

    #[inline]
    fn outputs(&self, state: &P::State, inputs: &P::Inputs) -> PResult<P::Outputs> {
        inputs.validate(false)?;
        Ok(P::evaluate(&self.params, state, inputs))
    }

    fn state_rate(&self, _t: f64, s: &P::State, inputs: &P::Inputs) -> PResult<P::State> {
        inputs.validate(false)?;
        Ok(P::rate(&self.params, s, inputs))
    }
}

/// The state of a body as a flat vector (the order of its state-space model).
pub trait BodyState:
    Copy + Debug + Default + PartialEq + Send + Serialize + DeserializeOwned + 'static
{
    /// Number of states.
    const N: usize;
    /// Copy the states into `x` (`x.len() == N`).
    fn write_to(&self, x: &mut [f64]);
    /// The state of the flat vector `x` (`x.len() == N`).
    fn read_from(x: &[f64]) -> Self;
}

/// A state or input struct as the vector of its body's state-space model.
pub trait ToVector<const N: usize>: Copy {
    fn to_vector(self) -> SVector<f64, N>;
}

/// A state struct from the state vector of its body's state-space model.
pub trait FromVector<const N: usize> {
    fn from_vector(v: &SVector<f64, N>) -> Self;
}

/// `state_vector!(T, N; a, b, ..)`: state struct `T` as the flat vector `[a, b, ..]`
/// ([`ToVector`], [`FromVector`], [`BodyState`]).
macro_rules! state_vector {
    ($T:ident, $n:literal; $($f:ident),+) => {
        impl super::ToVector<$n> for $T {
            #[inline]
            fn to_vector(self) -> SVector<f64, $n> {
                SVector::from([$(self.$f),+])
            }
        }
        impl super::FromVector<$n> for $T {
            #[inline]
            fn from_vector(v: &SVector<f64, $n>) -> Self {
                let [$($f),+]: [f64; $n] = (*v).into();
                Self { $($f),+ }
            }
        }
        impl super::BodyState for $T {
            const N: usize = $n;
            fn write_to(&self, x: &mut [f64]) {
                x.copy_from_slice(super::ToVector::to_vector(*self).as_slice());
            }
            fn read_from(x: &[f64]) -> Self {
                super::FromVector::from_vector(&SVector::from_column_slice(x))
            }
        }
    };
}
pub(crate) use state_vector;

// ---------------------------------------------------------------------------------------------
// Generic exact discretization
// ---------------------------------------------------------------------------------------------

/// Largest 1-norm of the augmented matrix accepted by [`Discretization::new`]; far beyond any
/// sensible co-simulation step (the stiffest default, the quarter car's `k_s / m_u`, gives ~450 h).
const MAX_AUGMENTED_NORM: f64 = 1e12;

/// `Phi`, `Gamma_0`, `Gamma_1` of one step size `h` (see the module doc).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Discretization<const N: usize, const M: usize> {
    h: f64,
    Phi: SMatrix<f64, N, N>,
    Gamma_0: SMatrix<f64, N, M>,
    Gamma_1: SMatrix<f64, N, M>,
}

impl<const N: usize, const M: usize> Discretization<N, M> {
    /// Out of line: it runs only when the step size changes.
    #[cold]
    #[inline(never)]
    fn new(A: &SMatrix<f64, N, N>, B: &SMatrix<f64, N, M>, h: f64) -> PResult<Self> {
        require_positive("h (step size, s)", h)?;
        let n = N + 2 * M;
        let mut augmented = DMatrix::<f64>::zeros(n, n);
        augmented.view_mut((0, 0), (N, N)).copy_from(&(A * h));
        augmented.view_mut((0, N), (N, M)).copy_from(&(B * h));
        for j in 0..M {
            augmented[(N + j, N + M + j)] = h; // d(u)/ds = u1
        }
        // nalgebra's scaling-and-squaring loops ~log2(norm) times and never ends for an infinite
        // norm: refuse absurd steps (or overflowed coefficients) before calling it.
        let norm = augmented
            .column_iter()
            .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        if norm.is_nan() || norm > MAX_AUGMENTED_NORM {
            return Err(PhysicsError::new(format!(
                "h = {h} s: step size too large for this body (|A h| = {norm:e} > {MAX_AUGMENTED_NORM:e})"
            )));
        }
        let e = augmented.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(PhysicsError::new(format!(
                "h = {h} s: the transition matrix e^(A h) overflows (step size far too large)"
            )));
        }
        Ok(Self {
            h,
            Phi: e.fixed_view::<N, N>(0, 0).into_owned(),
            Gamma_0: e.fixed_view::<N, M>(0, N).into_owned(),
            Gamma_1: e.fixed_view::<N, M>(0, N + M).into_owned(),
        })
    }

    /// `Phi x + Gamma_0 u0 + Gamma_1 u1`, written as column sweeps over the column-major storage
    /// (measured ~25 % faster than nalgebra's generic products for the 10-state roll plane).
    /// On x86-64 CPUs with AVX2 the same sweep is compiled for 4-wide vectors (chosen at run
    /// time, so the library still runs on any x86-64). Rust does not contract `a * b + c` into
    /// fused multiply-adds, so both paths round identically: results do not depend on the CPU.
    #[inline]
    fn apply(
        &self,
        x: &SVector<f64, N>,
        u0: &SVector<f64, M>,
        u1: &SVector<f64, M>,
    ) -> SVector<f64, N> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return SVector::from(unsafe { self.sweeps_avx2(x, u0, u1) });
        }
        SVector::from(self.sweeps(x, u0, u1))
    }

    #[inline(always)]
    fn sweeps(&self, x: &SVector<f64, N>, u0: &SVector<f64, M>, u1: &SVector<f64, M>) -> [f64; N] {
        let mut y = [0.0; N];
        let mut sweep = |matrix: &[f64], v: &[f64]| {
            for (column, &vj) in matrix.chunks_exact(N).zip(v) {
                for (yi, &aij) in y.iter_mut().zip(column) {
                    *yi += aij * vj;
                }
            }
        };
        sweep(self.Phi.as_slice(), x.as_slice());
        sweep(self.Gamma_0.as_slice(), u0.as_slice());
        sweep(self.Gamma_1.as_slice(), u1.as_slice());
        y
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn sweeps_avx2(
        &self,
        x: &SVector<f64, N>,
        u0: &SVector<f64, M>,
        u1: &SVector<f64, M>,
    ) -> [f64; N] {
        self.sweeps(x, u0, u1)
    }
}

/// Exact stepper of `xdot = A x + B u` for inputs linear in time over the step; caches the
/// discretization of the last step size (FMUs mostly use one constant step size).
/// Serializable, cache included: an FMU state restored from bytes reuses the same
/// discretization as the saved one.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ExactStepper<const N: usize, const M: usize> {
    A: SMatrix<f64, N, N>,
    B: SMatrix<f64, N, M>,
    cache: Option<Discretization<N, M>>,
}

impl<const N: usize, const M: usize> ExactStepper<N, M> {
    /// Builds `A`, `B` from a linear right-hand side `f(x, u) = A x + B u` by evaluating it on
    /// unit vectors (exact for a linear `f` without offset).
    fn from_linear_rhs(f: impl Fn(&SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>) -> Self {
        let (zero_x, zero_u) = (SVector::<f64, N>::zeros(), SVector::<f64, M>::zeros());
        let mut A = SMatrix::<f64, N, N>::zeros();
        let mut B = SMatrix::<f64, N, M>::zeros();
        for i in 0..N {
            let mut e = zero_x;
            e[i] = 1.0;
            A.set_column(i, &f(&e, &zero_u));
        }
        for j in 0..M {
            let mut e = zero_u;
            e[j] = 1.0;
            B.set_column(j, &f(&zero_x, &e));
        }
        Self { A, B, cache: None }
    }

    /// State matrix `A`.
    pub fn A(&self) -> &SMatrix<f64, N, N> {
        &self.A
    }

    /// Input matrix `B`.
    pub fn B(&self) -> &SMatrix<f64, N, M> {
        &self.B
    }

    /// `x(t + h)` from `x(t)` for `u(t + s) = u0 + u1 s`; uses (and refreshes) the cache.
    pub fn advance(
        &mut self,
        x: &SVector<f64, N>,
        u0: &SVector<f64, M>,
        u1: &SVector<f64, M>,
        h: f64,
    ) -> PResult<SVector<f64, N>> {
        // Reuse within a few ulps: a master that passes `t_next - t` as the step wobbles
        // by an ulp from step to step, and the exponential would be rebuilt every time
        // (the relative change of the discretization is ~1e-16, far below any tolerance).
        let cached = matches!(&self.cache, Some(d) if (d.h - h).abs() <= 4.0 * f64::EPSILON * h);
        if !cached {
            self.cache = Some(Discretization::new(&self.A, &self.B, h)?);
        }
        match &self.cache {
            Some(d) => Ok(d.apply(x, u0, u1)),
            None => Err(PhysicsError::new("internal: missing discretization")),
        }
    }

    /// [`advance`](Self::advance) of a body whose state and input structs are the vectors of
    /// its model (all but the roll plane, whose input vector adds the maneuver target); the
    /// state is overwritten only by a finite result (see [`require_finite_step`]).
    fn step_state<S, I>(
        &mut self,
        body: &str,
        state: &mut S,
        inputs: &I,
        rates: &I,
        h: f64,
    ) -> PResult<()>
    where
        S: ToVector<N> + FromVector<N>,
        I: ToVector<M> + BodyInputs,
    {
        let x = self.advance(
            &state.to_vector(),
            &inputs.to_vector(),
            &rates.to_vector(),
            h,
        )?;
        require_finite_step(&x, body, inputs, rates)?;
        *state = S::from_vector(&x);
        Ok(())
    }

    /// As [`advance`](Self::advance) but without touching the cache (one-off sub-steps).
    pub fn advance_uncached(
        &self,
        x: &SVector<f64, N>,
        u0: &SVector<f64, M>,
        u1: &SVector<f64, M>,
        h: f64,
    ) -> PResult<SVector<f64, N>> {
        Ok(Discretization::new(&self.A, &self.B, h)?.apply(x, u0, u1))
    }
}

/// The error naming the first non-finite input value (or input rate, `rate = true`).
#[cold]
#[inline(never)]
fn non_finite_input(names: &[&str], values: &[f64], rate: bool) -> PResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) if rate => Err(PhysicsError::new(format!(
            "d({})/dt = {}: the rate of an input must be finite",
            names[i], values[i]
        ))),
        Some(i) => require_finite(names[i], values[i]),
    }
}

/// The inputs of a body (also used for their rates): finite values, named in the error.
trait BodyInputs {
    /// The first non-finite value as an error naming it (`rate`: as the rate of an input).
    fn validate(&self, rate: bool) -> PResult<()>;
}

impl<I: Signals> BodyInputs for I {
    #[inline]
    fn validate(&self, rate: bool) -> PResult<()> {
        if self.all_finite() {
            Ok(())
        } else {
            non_finite_input(I::NAMES, &self.values(), rate)
        }
    }
}

/// Rejects a step result that is not finite (overflow, or a non-finite input) instead of
/// storing it. Every input of a body's step (all but the SDOF isolator's base acceleration,
/// which that body checks up front) multiplies a whole column of `Gamma_0` or `Gamma_1`, so
/// a non-finite input or rate always gives a non-finite result (`NaN * 0 = NaN`,
/// `inf * 0 = NaN`): the inputs are checked only then, to name the culprit, and a good step
/// pays for one check of the result.
#[inline]
fn require_finite_step<I: BodyInputs, const N: usize>(
    x: &SVector<f64, N>,
    body: &str,
    inputs: &I,
    rates: &I,
) -> PResult<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        non_finite_step(x.as_slice(), body, inputs, rates)
    }
}

#[cold]
#[inline(never)]
fn non_finite_step(
    x: &[f64],
    body: &str,
    inputs: &dyn BodyInputs,
    rates: &dyn BodyInputs,
) -> PResult<()> {
    inputs.validate(false)?;
    rates.validate(true)?;
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(PhysicsError::new(format!(
            "{body}: state component {i} = {} after the step: must be finite (diverging inputs?)",
            x[i]
        ))),
        None => Ok(()),
    }
}

fn require_positive_sum(name_a: &str, a: f64, name_b: &str, b: f64, what: &str) -> PResult<()> {
    require_finite(name_a, a)?;
    require_finite(name_b, b)?;
    if a + b > 0.0 {
        Ok(())
    } else {
        Err(PhysicsError::new(format!(
            "{name_a} + {name_b} = {a} + {b} = {} m: {what} must be positive",
            a + b
        )))
    }
}

/// The 3.38 rounded step `1 - e^{-lambda tau} (1 + lambda tau)` for `tau >= 0`, 0 before.
pub fn rounded_step(lambda: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        0.0
    } else {
        let x = lambda * tau;
        1.0 - (-x).exp() * (1.0 + x)
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use nalgebra::SVector;

    /// Classical RK4 over `[0, h]` of `xdot = f(x, s)` with `n` sub-steps (the reference).
    pub fn rk4<const N: usize>(
        mut x: SVector<f64, N>,
        h: f64,
        n: usize,
        f: impl Fn(&SVector<f64, N>, f64) -> SVector<f64, N>,
    ) -> SVector<f64, N> {
        let dt = h / n as f64;
        for k in 0..n {
            let s = k as f64 * dt;
            let k1 = f(&x, s);
            let k2 = f(&(x + k1 * (dt / 2.0)), s + dt / 2.0);
            let k3 = f(&(x + k2 * (dt / 2.0)), s + dt / 2.0);
            let k4 = f(&(x + k3 * dt), s + dt);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        x
    }

    /// Composite Simpson rule of equally spaced samples (even number of intervals).
    pub fn simpson(samples: &[f64], dt: f64) -> f64 {
        assert!(samples.len() % 2 == 1);
        let n = samples.len() - 1;
        let inner: f64 = (1..n)
            .map(|i| samples[i] * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (samples[0] + samples[n] + inner) * dt / 3.0
    }
}
