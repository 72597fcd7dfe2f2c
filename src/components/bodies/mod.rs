//! The four rigid bodies of the thesis as co-simulation components, over
//! [`crate::physics::bodies`]: [`SdofBody`], [`QuarterCarBody`], [`PitchPlaneBody`],
//! [`RollPlaneBody`].
//!
//! Each integrates its rigid-body states exactly over the communication step (the element
//! forces follow their input derivatives, `fmi2SetRealInputDerivatives`), takes the element
//! forces as inputs and outputs the motions the elements need. Motions are measured from static
//! equilibrium, vertical up positive; element forces are dynamic, positive in tension.
//!
//! All equations are linear without offset, so the time derivative of every output is the same
//! output map applied to the state derivative and the input rates: that is how
//! `output_derivative` is exact for every output (position -> velocity -> acceleration -> jerk).
//! The physics structs are serialized with the FMU state, cached matrix exponential included
//! (about 1-5 KB): a deserialized state is then the saved one bit for bit, including the
//! discretization a step reuses for a step size within a few ulps of the cached one.

mod pitch_plane;
mod quarter_car;
mod roll_plane;
mod sdof;

pub use pitch_plane::{PitchPlaneBody, PitchPlaneBodyVars};
pub use quarter_car::{QuarterCarBody, QuarterCarBodyVars};
pub use roll_plane::{RollPlaneBody, RollPlaneBodyVars};
pub use sdof::{SdofBody, SdofBodyVars};

use serde::{Deserialize, Serialize};

use crate::model::{Causality, Context, Continuous, Model, ModelError, ModelInfo, Value, VarStore};
use crate::physics::bodies::{BodyState, RigidBody};

/// A physics body as a co-simulation component: its variable table and how the variables
/// map to the physics' parameters, inputs and outputs (one [`body_component!`] per body).
pub trait BodyModel: RigidBody {
    type Vars: VarStore;
    const INFO: ModelInfo;
    /// The physics parameter block in the variables (taken whole by the table: `@params`).
    fn params(v: &Self::Vars) -> &Self::Params;
    /// The inputs now (their values in the variables).
    fn inputs(v: &Self::Vars) -> Self::Inputs;
    /// The inputs at `t + s` when they follow the rates `du` (by value reference).
    fn inputs_at(v: &Self::Vars, du: impl Fn(u32) -> f64, s: f64) -> Self::Inputs;
    /// The input rates `du` (by value reference) as physics inputs.
    fn rates(du: impl Fn(u32) -> f64) -> Self::Inputs;
    /// Copy the physics outputs into the output variables.
    fn store(v: &mut Self::Vars, o: &Self::Outputs);
}

/// `body_component! { /// doc  pub type Name = phys::Body, vars NameVars; inputs list; outputs
/// list; params Params; info "Identifier", "description", include_str!("doc.html"),
/// (start, stop, step, tolerance); }`: the co-simulation component of physics body
/// `phys::Body`: its variable table (the body's input and output signal blocks, fields `u`
/// and `y`, and its parameter block, field `p`, taken whole), its [`ModelInfo`] and the
/// [`BodyModel`] that maps the variables to the physics.
macro_rules! body_component {
    (
        $(#[$doc:meta])*
        pub type $Name:ident = $Body:ty, vars $Vars:ident;
        inputs $inputs:ident;
        outputs $outputs:ident;
        params $Params:ty;
        info $id:literal, $description:literal, $html:expr, $experiment:expr;
    ) => {
        $crate::variables! {
            #[doc = concat!("Variables of [`", stringify!($Name), "`].")]
            pub struct $Vars;
            #[doc = concat!("Value references of [`", stringify!($Name), "`].")]
            pub mod vr;
            @inputs u = $inputs;
            @outputs y = $outputs;
            @params p: $Params;
        }

        $(#[$doc])*
        pub type $Name = $crate::components::bodies::Body<$Body>;

        impl $crate::components::bodies::BodyModel for $Body {
            type Vars = $Vars;
            const INFO: $crate::model::ModelInfo = $crate::model::ModelInfo {
                identifier: $id,
                description: $description,
                version: env!("CARGO_PKG_VERSION"),
                documentation_html: $html,
                default_experiment: $experiment,
            };
            fn params(v: &$Vars) -> &$Params {
                &v.p
            }
            #[inline]
            fn inputs(v: &$Vars) -> <$Body as $crate::physics::bodies::RigidBody>::Inputs {
                v.u
            }
            #[inline]
            fn inputs_at(
                v: &$Vars,
                du: impl Fn(u32) -> f64,
                s: f64,
            ) -> <$Body as $crate::physics::bodies::RigidBody>::Inputs {
                let u = v.u.to_array();
                $crate::signals::Signals::from_fn(|k| u[k] + s * du(vr::u::FIRST + k as u32))
            }
            #[inline]
            fn rates(du: impl Fn(u32) -> f64) -> <$Body as $crate::physics::bodies::RigidBody>::Inputs {
                $crate::signals::Signals::from_fn(|k| du(vr::u::FIRST + k as u32))
            }
            #[inline]
            fn store(v: &mut $Vars, o: &<$Body as $crate::physics::bodies::RigidBody>::Outputs) {
                $crate::signals::Signals::assign(&mut v.y, o);
            }
        }
    };
}
pub(crate) use body_component;

/// The inputs at which the outputs stored in a body's variables were computed: `holds(u)`
/// means the stored outputs are those of the current state at inputs `u`.
///
/// A flag beside always-initialized inputs rather than an `Option`: the payload of `None` is
/// uninitialized memory, and the optimized derived comparison of two `Option`s reads it
/// before the discriminant (valgrind: "conditional jump depends on uninitialised value").
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub(crate) struct OutputsAt<I> {
    valid: bool,
    inputs: I,
}

impl<I: Copy + Default + PartialEq> OutputsAt<I> {
    #[inline]
    pub(crate) fn holds(&self, inputs: &I) -> bool {
        self.valid && self.inputs == *inputs
    }
    #[inline]
    pub(crate) fn set(&mut self, inputs: I) {
        *self = OutputsAt {
            valid: true,
            inputs,
        };
    }
    #[inline]
    pub(crate) fn clear(&mut self) {
        *self = OutputsAt::default();
    }
}

/// The co-simulation component of physics body `B` (the FMUs [`SdofBody`],
/// [`QuarterCarBody`], [`PitchPlaneBody`], [`RollPlaneBody`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Body<B: BodyModel> {
    v: B::Vars,
    state: B::State,
    /// Built from the parameters at initialization (or when missing before it); serialized
    /// with the FMU state, cached discretization included, so a restored state steps as the
    /// saved one did.
    body: Option<B>,
    /// The inputs of the outputs stored in the variables, which belong to the current state:
    /// `do_step` stores the outputs at the end of its step with the inputs there, so the
    /// layer's `update_outputs` right after the step (it moved the inputs along their rates
    /// to exactly these) has nothing to compute: no output is computed twice per step. Every
    /// other change of the state (initialization, `set_states`) clears it.
    outputs_at: OutputsAt<B::Inputs>,
}

impl<B: BodyModel> Body<B> {
    fn body(&mut self) -> Result<&mut B, ModelError> {
        if self.body.is_none() {
            self.body = Some(B::build(B::params(&self.v).clone())?);
        }
        self.body
            .as_mut()
            .ok_or_else(|| ModelError(format!("internal: {} not built", B::INFO.identifier)))
    }
}

impl<B: BodyModel> Model for Body<B> {
    type Vars = B::Vars;
    const INFO: ModelInfo = B::INFO;
    /// Every output is linear in the state and inputs (module doc).
    const EXACT_OUTPUT_DERIVATIVES: bool = true;

    fn new() -> Self {
        Body {
            v: B::Vars::default(),
            state: B::State::default(),
            body: None,
            outputs_at: OutputsAt::default(),
        }
    }

    fn vars(&self) -> &B::Vars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut B::Vars {
        &mut self.v
    }

    fn initialize(&mut self, _ctx: &mut Context) -> Result<(), ModelError> {
        self.body = Some(B::build(B::params(&self.v).clone())?);
        self.state = B::State::default();
        self.outputs_at.clear();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        let (inputs, state) = (B::inputs(&self.v), self.state);
        if !self.outputs_at.holds(&inputs) {
            let outputs = self.body()?.outputs(&state, &inputs)?;
            B::store(&mut self.v, &outputs);
            self.outputs_at.set(inputs);
        }
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let du = |r| ctx.du(r);
        let (inputs, rates) = (B::inputs(&self.v), B::rates(du));
        let end = B::inputs_at(&self.v, du, ctx.h);
        let mut state = self.state;
        let body = self.body()?;
        body.step_at(&mut state, ctx.t, &inputs, &rates, ctx.h)?;
        // The outputs at the end must exist too (finite inputs there): computed once, kept.
        let outputs = body.outputs(&state, &end)?;
        self.state = state;
        B::store(&mut self.v, &outputs);
        self.outputs_at.set(end);
        Ok(())
    }

    fn output_derivative(&self, r: u32, order: u32, du: &[f64]) -> Option<f64> {
        let body = self.body.as_ref().filter(|_| order == 1)?;
        let rate_of = |k: u32| du.get(k as usize).copied().unwrap_or(0.0);
        let o = body
            .output_rates(&self.state, &B::inputs(&self.v), &B::rates(rate_of))
            .ok()?;
        let mut d = self.v.clone();
        B::store(&mut d, &o);
        match (B::Vars::vars().get(r as usize)?.causality, d.get(r)?) {
            (Causality::Output, Value::Real(x)) => Some(x),
            _ => None,
        }
    }
}

/// Continuous-time view for the monolithic reference: the states of the body's state-space
/// model, derivatives from the same equations of motion that the exact step integrates.
impl<B: BodyModel> Continuous for Body<B> {
    fn n_states(&self) -> usize {
        B::State::N
    }
    fn get_states(&self, x: &mut [f64]) {
        self.state.write_to(x);
    }
    fn set_states(&mut self, x: &[f64]) {
        self.outputs_at.clear();
        self.state = B::State::read_from(x);
    }
    fn derivatives(&mut self, t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        let (inputs, s) = (B::inputs(&self.v), self.state);
        self.body()?.state_rate(t, &s, &inputs)?.write_to(dx);
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use crate::model::{Context, Model, Value, VarStore};

    /// Set Real variable `vr` of `m`.
    pub fn set<M: Model>(m: &mut M, vr: u32, x: f64) {
        assert!(m.vars_mut().set(vr, Value::Real(x)));
    }

    /// The value reference of parameter `name` of `M` (parameter blocks have no `vr` constants).
    pub fn par<M: Model>(name: &str) -> u32 {
        M::Vars::vr_of(name).unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// Real variable `vr` of `m`.
    pub fn get<M: Model>(m: &M, vr: u32) -> f64 {
        match m.vars().get(vr) {
            Some(Value::Real(x)) => x,
            other => panic!("vr {vr}: {other:?}"),
        }
    }

    /// Initialize as the FMI layer does at `fmi2ExitInitializationMode`.
    pub fn init<M: Model>(m: &mut M) -> Result<(), String> {
        let mut log = |_: crate::model::Severity, _: &str| {};
        let mut ctx = Context::new(0.0, 0.0, 1e-6, &[], &mut log);
        m.initialize(&mut ctx).map_err(|e| e.0)?;
        m.update_outputs(0.0).unwrap();
        Ok(())
    }

    /// One `fmi2DoStep` as the FMI layer does it: step with the input rates `du` (by value
    /// reference), move the inputs along their rates to `t + h`, recompute the outputs.
    pub fn step<M: Model>(m: &mut M, t: f64, h: f64, du: &[f64]) -> Result<(), String> {
        let mut log = |_: crate::model::Severity, _: &str| {};
        let mut ctx = Context::new(t, h, 1e-6, du, &mut log);
        m.do_step(&mut ctx).map_err(|e| e.0)?;
        for (k, &d) in du.iter().enumerate() {
            if d != 0.0 {
                let u = get(m, k as u32);
                set(m, k as u32, u + h * d);
            }
        }
        m.update_outputs(t + h).unwrap();
        Ok(())
    }

    /// A vector of input rates for `M`, zero but for the given `(vr, rate)` pairs.
    pub fn rates<M: Model>(pairs: &[(u32, f64)]) -> Vec<f64> {
        let mut du = vec![0.0; M::Vars::vars().len()];
        for &(k, d) in pairs {
            du[k as usize] = d;
        }
        du
    }

    /// Check `output_derivative` of every Real output against a central difference of two
    /// steps of length `dt` forward and backward in time from a copy of `m` at time `t`
    /// (backward by stepping a copy from `t - dt`, given as `before`).
    pub fn check_output_derivatives<M: Model>(before: &M, t: f64, dt: f64, du: &[f64], rel: f64) {
        let mut now = before.clone();
        step(&mut now, t - dt, dt, du).unwrap();
        let mut after = now.clone();
        step(&mut after, t, dt, du).unwrap();
        for var in M::Vars::vars() {
            if var.causality != crate::model::Causality::Output {
                continue;
            }
            let exact = now.output_derivative(var.vr, 1, du).expect(var.name);
            let central = (get(&after, var.vr) - get(before, var.vr)) / (2.0 * dt);
            let scale = exact.abs().max(central.abs()).max(1e-9);
            assert!(
                (exact - central).abs() <= rel * scale,
                "{}: output_derivative {exact} vs central difference {central}",
                var.name
            );
        }
    }
}
