//! The integrator the stiff FMUs used before the fixed-size integrator, kept (moved out of the product) as the
//! baseline of the stiff benchmarks: a thin, deterministic wrapper around diffsol's TR-BDF2
//! (`Sdirk` with `Tableau::tr_bdf2`), with a fresh diffsol solver built from `(t, y, h, dy)` at
//! every communication interval. It drives any `suspension::physics::stiff::StiffSystem`.
//!
//! Design notes of the time (abridged): TR-BDF2 is a one-step method, so restarting it from
//! `(t, y, h)` is exact; the start derivative of an interval is the first-same-as-last
//! derivative of the last step corrected by the change of the right-hand side due to the new
//! inputs, `dy + f_new(t, y) - f_old(t, y)` (with `f(t, y)` alone the embedded error estimate
//! of very stiff components stalls the step-size control).
#![allow(non_snake_case, dead_code)]

use diffsol::{
    ConstantOp, Matrix, NalgebraContext, NalgebraLU, NalgebraMat, NalgebraVec, NonLinearOp,
    NonLinearOpJacobian, OdeBuilder, OdeEquations, OdeEquationsRef, OdeSolverMethod,
    OdeSolverProblem, OdeSolverState, Op, ParameterisedOp, RkState, Tableau, UnitCallable, Vector,
    VectorCommon, ode_solver::state::StateCommon,
};
use suspension::physics::error::{PResult, PhysicsError};
use suspension::physics::stiff::{StiffSystem, check_start, format_state};

type M = NalgebraMat<f64>;
type V = NalgebraVec<f64>;

/// The product's options ([`StiffOptions::validate`] checks them the same way): `rtol`,
/// `nominal`, `h_min` and `max_steps_per_advance` mean what they mean there; `method` (a
/// Rosenbrock tableau) does not apply, this is TR-BDF2.
pub use suspension::physics::stiff::StiffOptions;

/// First trial step size (s), at the start and after a restore with `h = 0`.
const H_INITIAL: f64 = 1e-5;

/// Everything needed to continue an integration bit-identically.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegratorState {
    /// Time (s).
    pub t: f64,
    /// State vector.
    pub y: Vec<f64>,
    /// Step size to try first in the next call (s); 0 means [`H_INITIAL`].
    pub h: f64,
    /// Derivative of the discrete solution at `t` from the last stage of the last step
    /// (first-same-as-last); empty before the first step.
    pub dy: Vec<f64>,
    /// `f(t, y)` evaluated at the end of the last interval with that interval's inputs; the
    /// next interval starts from `dy + f_new(t, y) - f_end` (see [`StiffIntegrator::advance`]).
    pub f_end: Vec<f64>,
    /// Accepted internal steps so far (statistics only).
    pub n_steps: u64,
}

/// diffsol equations wrapping a [`StiffSystem`].
struct SystemEqn<S: StiffSystem> {
    system: S,
    n: usize,
    ctx: NalgebraContext,
    y0: Vec<f64>,
}

struct SystemRhs<'a, S: StiffSystem>(&'a SystemEqn<S>);
struct SystemInit<'a, S: StiffSystem>(&'a SystemEqn<S>);

macro_rules! impl_op {
    ($name:ident) => {
        impl<S: StiffSystem> Op for $name<'_, S> {
            type M = M;
            type V = V;
            type T = f64;
            type C = NalgebraContext;
            fn nstates(&self) -> usize {
                self.0.n
            }
            fn nout(&self) -> usize {
                self.0.n
            }
            fn nparams(&self) -> usize {
                0
            }
            fn context(&self) -> &Self::C {
                &self.0.ctx
            }
        }
    };
}
impl_op!(SystemRhs);
impl_op!(SystemInit);

impl<S: StiffSystem> Op for SystemEqn<S> {
    type M = M;
    type V = V;
    type T = f64;
    type C = NalgebraContext;
    fn nstates(&self) -> usize {
        self.n
    }
    fn nout(&self) -> usize {
        self.n
    }
    fn nparams(&self) -> usize {
        0
    }
    fn context(&self) -> &Self::C {
        &self.ctx
    }
}

impl<S: StiffSystem> NonLinearOp for SystemRhs<'_, S> {
    fn call_inplace(&self, x: &V, t: f64, y: &mut V) {
        let x = x.inner().as_slice();
        self.0.system.rhs(t, x, y.inner_mut().as_mut_slice());
    }
}

impl<S: StiffSystem> NonLinearOpJacobian for SystemRhs<'_, S> {
    fn jac_mul_inplace(&self, x: &V, t: f64, v: &V, y: &mut V) {
        // J v from the dense Jacobian; diffsol only calls this outside the Newton loop.
        let n = self.0.n;
        let mut jac = vec![0.0; n * n];
        self.0.system.jacobian(t, x.inner().as_slice(), &mut jac);
        let v = v.inner().as_slice();
        let y = y.inner_mut().as_mut_slice();
        for i in 0..n {
            y[i] = (0..n).map(|j| jac[i + n * j] * v[j]).sum();
        }
    }
    fn jacobian_inplace(&self, x: &V, t: f64, y: &mut M) {
        let data = y.inner_mut().as_mut_slice();
        data.fill(0.0);
        self.0.system.jacobian(t, x.inner().as_slice(), data);
    }
}

impl<S: StiffSystem> ConstantOp for SystemInit<'_, S> {
    fn call_inplace(&self, _t: f64, y: &mut V) {
        y.inner_mut().as_mut_slice().copy_from_slice(&self.0.y0);
    }
}

impl<'a, S: StiffSystem> OdeEquationsRef<'a> for SystemEqn<S> {
    type Rhs = SystemRhs<'a, S>;
    type Init = SystemInit<'a, S>;
    type Mass = ParameterisedOp<'a, UnitCallable<M>>;
    type Root = ParameterisedOp<'a, UnitCallable<M>>;
    type Out = ParameterisedOp<'a, UnitCallable<M>>;
    type Reset = ParameterisedOp<'a, UnitCallable<M>>;
}

impl<S: StiffSystem> OdeEquations for SystemEqn<S> {
    fn rhs(&self) -> SystemRhs<'_, S> {
        SystemRhs(self)
    }
    fn mass(&self) -> Option<<Self as OdeEquationsRef<'_>>::Mass> {
        None
    }
    fn init(&self) -> SystemInit<'_, S> {
        SystemInit(self)
    }
    fn set_params(&mut self, _p: &V) {}
    fn get_params(&self, _p: &mut V) {}
}

/// A stiff integrator that owns its system and advances it interval by interval.
pub struct StiffIntegrator<S: StiffSystem> {
    problem: OdeSolverProblem<SystemEqn<S>>,
    /// TR-BDF2 (built once, cloned into each interval's solver).
    tableau: Tableau<f64>,
    options: StiffOptions,
    state: IntegratorState,
}

impl<S: StiffSystem> StiffIntegrator<S> {
    /// An integrator at time `t0` and state `y0`.
    pub fn new(system: S, t0: f64, y0: &[f64], options: StiffOptions) -> PResult<Self> {
        let n = system.n_states();
        options.validate(n)?;
        check_start(n, t0, y0)?;
        let atol: Vec<f64> = options.nominal.iter().map(|s| s * options.rtol).collect();
        let eqn = SystemEqn {
            system,
            n,
            ctx: NalgebraContext::default(),
            y0: y0.to_vec(),
        };
        let builder = OdeBuilder::<M>::new()
            .t0(t0)
            .h0(H_INITIAL)
            .rtol(options.rtol)
            .atol(atol);
        let mut problem = builder
            .build_from_eqn(eqn)
            .map_err(|e| PhysicsError(format!("stiff integrator setup failed: {e}")))?;
        problem.ode_options.min_timestep = options.h_min;
        problem.ode_options.max_number_timesteps = options.max_steps_per_advance;
        Ok(StiffIntegrator {
            problem,
            tableau: Tableau::<f64>::tr_bdf2(),
            state: IntegratorState {
                t: t0,
                y: y0.to_vec(),
                h: 0.0,
                dy: Vec::new(),
                f_end: Vec::new(),
                n_steps: 0,
            },
            options,
        })
    }

    /// The system (read access, e.g. to evaluate outputs at the current state).
    pub fn system(&self) -> &S {
        &self.problem.eqn.system
    }

    /// Mutable access to the system, e.g. to set the inputs of the next interval.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.problem.eqn.system
    }

    /// Current state vector.
    pub fn y(&self) -> &[f64] {
        &self.state.y
    }

    /// The state between intervals (the step counts are read from it).
    pub fn state(&self) -> &IntegratorState {
        &self.state
    }

    /// Advance from the current time to `t_end` (> current time), stopping exactly there.
    ///
    /// Start derivative: the first (explicit) stage of TR-BDF2 uses `dy` at the start. After
    /// a previous interval it is the first-same-as-last derivative of the discrete solution,
    /// corrected by the change of the right-hand side due to new inputs,
    /// `dy + f_new(t, y) - f_old(t, y)`; on the very first interval it is `f(t, y)`. Using
    /// `f(t, y)` on every restart instead makes the embedded error estimate see the tiny
    /// off-manifold error of very stiff components (relative size ~rtol, multiplied by
    /// eigenvalues ~1e6 /s) as a large derivative, which stalls the step-size control.
    pub fn advance(&mut self, t_end: f64) -> PResult<()> {
        let t0 = self.state.t;
        if !(t_end.is_finite() && t_end > t0) {
            return Err(PhysicsError(format!(
                "t_end = {t_end}: must be finite and > t = {t0}"
            )));
        }
        let n = self.problem.eqn.n;
        let ctx = NalgebraContext::default();
        let y = V::from_slice(&self.state.y, ctx);
        let mut dy = V::zeros(n, ctx);
        self.problem
            .eqn
            .system
            .rhs(t0, &self.state.y, dy.inner_mut().as_mut_slice());
        if !self.state.dy.is_empty() {
            let d = dy.inner_mut().as_mut_slice();
            for i in 0..n {
                d[i] += self.state.dy[i] - self.state.f_end[i];
            }
        }
        if dy.inner().iter().any(|v| !v.is_finite()) {
            return Err(PhysicsError(format!(
                "t = {t0} s: the right-hand side is not finite at y = {}",
                format_state(&self.state.y)
            )));
        }
        let empty = || V::zeros(0, ctx);
        let h_try = if self.state.h > 0.0 {
            self.state.h
        } else {
            H_INITIAL
        };
        let h = h_try;
        let common = StateCommon {
            y,
            dy,
            g: empty(),
            dg: empty(),
            s: empty(),
            ds: empty(),
            sg: empty(),
            dsg: empty(),
            t: t0,
            h,
        };
        let rk_state: RkState<V> = RkState::new_from_common(common);
        let fail = |what: String, t: f64, y: &[f64]| {
            PhysicsError(format!(
                "stiff integration failed at t = {t} s (interval {t0} -> {t_end}): {what}; y = {}",
                format_state(y)
            ))
        };
        let mut solver = self
            .problem
            .sdirk_solver::<NalgebraLU<f64>, M>(rk_state, self.tableau.clone())
            .map_err(|e| fail(e.to_string(), t0, &self.state.y))?;
        // Hit t_end by shortening (or stretching by at most 10 %, to avoid a sliver step) the
        // step that would cross it, remembering the controller's untruncated proposal for the
        // next interval. (diffsol's own stop time truncates the proposal itself, so the step
        // size would never grow past the first step of an interval.)
        let t_tol = 16.0 * f64::EPSILON * t_end.abs().max(t_end - t0);
        let mut steps = 0u64;
        let mut h_wanted = h_try;
        let mut last_truncated = false;
        loop {
            let (t_now, h_prop) = {
                let st = solver.state();
                (st.t, st.h)
            };
            let remaining = t_end - t_now;
            if remaining <= t_tol {
                break;
            }
            h_wanted = h_prop;
            last_truncated = h_prop * 1.1 >= remaining;
            if last_truncated {
                *solver.state_mut().h = remaining;
            }
            let reason = solver.step();
            let st = solver.state();
            let (t_now, y_now) = (st.t, st.y.inner().as_slice());
            if let Err(e) = reason {
                // A physically impossible state usually explains a solver failure.
                if let Err(pe) = self.problem.eqn.system.check_state(t_now, y_now) {
                    return Err(PhysicsError(format!("{} (solver: {e})", pe.0)));
                }
                return Err(fail(e.to_string(), t_now, y_now));
            }
            steps += 1;
            if steps > self.options.max_steps_per_advance as u64 {
                return Err(fail(
                    format!("more than {} steps", self.options.max_steps_per_advance),
                    t_now,
                    y_now,
                ));
            }
            self.problem.eqn.system.check_state(t_now, y_now)?;
        }
        let st = solver.state();
        let y_end = st.y.inner().as_slice().to_vec();
        let dy_end = st.dy.inner().as_slice().to_vec();
        let mut f_end = vec![0.0; n];
        self.problem.eqn.system.rhs(t_end, &y_end, &mut f_end);
        let h_next = if last_truncated {
            st.h.max(h_wanted)
        } else {
            st.h
        };
        self.state = IntegratorState {
            t: t_end,
            y: y_end,
            h: h_next,
            dy: dy_end,
            f_end,
            n_steps: self.state.n_steps + steps,
        };
        Ok(())
    }
}
