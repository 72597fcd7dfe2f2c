//! `HydroPneumaticSuspension`: the left and right hydro-pneumatic struts of one beam axle of
//! H. Su (1990), chapter 6, in the five variants of
//! [`SuspensionModel`](crate::physics::hydropneumatic::SuspensionModel): independent (6.13)-(6.29),
//! interconnected (6.30)-(6.85), tunable interconnected with ideal pressure limiting, tunable
//! interconnected of higher order (6.86)-(6.132), interconnected with compliance.
//!
//! The physics (static equilibrium, element laws, right-hand sides, Jacobians, outputs) is in
//! [`crate::physics::hydropneumatic`]; this file only maps it onto the FMI interface and
//! integrates it over communication steps:
//!
//! * Variants 1-3 have the swept gas volumes `V_23l, V_23r` as states, with the kinematic
//!   flows (6.19), (6.59), (6.60) as derivatives; these are linear in the input rates, which
//!   are linear in time over a step, so the midpoint rule integrates them **exactly**.
//! * Variants 4 and 5 are stiff (`beta_e / V` ~ 1e13 Pa/m^3) and are advanced by
//!   [`Stepped`] (inputs over the step, undo on error, the saved state) with the
//!   fixed-size Rosenbrock integrator of [`crate::physics::stiff`] ([`DEFAULT_METHOD`],
//!   ROS3), 10 and 6 states, at the relative tolerance of
//!   `fmi2SetupExperiment` (default [`DEFAULT_RTOL`], 1e-3), per-state absolute tolerance
//!   `rtol * nominal` ([`HydroStruts::nominal_magnitudes`]).

use serde::{Deserialize, Serialize};

use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::physics::error::{PResult, PhysicsError};
use crate::physics::hydropneumatic::{
    HydroOutputs, HydroStruts, HydroSuspensionParams, StrutInputs, StrutOutputs, SuspensionModel,
    strut_inputs, strut_outputs,
};
use crate::physics::stiff::{InputSignals, Stepped, StiffMethod, StiffOptions, StiffStats};
use crate::signals::Signals;
use crate::variables;

variables! {
    /// Variables of [`HydroPneumaticSuspension`].
    pub struct HydroVars;
    /// Value references of [`HydroPneumaticSuspension`].
    pub mod vr;
    @groups {
        // The static loads of both struts on their areas: p_0l, p_0r.
        LOADS = suspension_model, W_l, W_r, A_cl, A_cr, A_rl, A_rr;
        // The static balance of each strut with its accumulator: X_st, V_0 (ch. 6).
        STATIC_L = suspension_model, W_l, W_r, A_cl, A_cr, A_rl, A_rr, gamma, p_at, p_al, V_al;
        STATIC_R = suspension_model, W_l, W_r, A_cl, A_cr, A_rl, A_rr, gamma, p_at, p_ar, V_ar;
        // The interconnecting pipe (laminar, 6.63) and the orifice law.
        PIPE = rho, mu, D, L, C_d;
        // The limiting pressure p_23_0 of the tunable variants (3.37).
        LIMIT = nu, X_1, p_23_0_set;
    }
    @inputs u = strut_inputs;
    @outputs y = strut_outputs;
    X_stl: Real, calculated init(STATIC_L, STATIC_R), 0.0, "m", "Left static deflection from the charge state, compression positive (6.16), (6.38)";
    X_str: Real, calculated init(STATIC_L, STATIC_R), 0.0, "m", "Right static deflection from the charge state, compression positive (6.16), (6.39)";
    p_0l: Real, calculated init(LOADS), 0.0, "Pa", "Static gauge pressure of the left strut (6.13) / of circuit II_l-III_l-I_r (6.30), (6.32)";
    p_0r: Real, calculated init(LOADS), 0.0, "Pa", "Static gauge pressure of the right strut (6.13) / of circuit II_r-III_r-I_l (6.31), (6.33)";
    V_0l: Real, calculated init(STATIC_L), 0.0, "m3", "Static gas volume of the left accumulator (6.15), (6.34)";
    V_0r: Real, calculated init(STATIC_R), 0.0, "m3", "Static gas volume of the right accumulator (6.15), (6.35)";
    p_23_0l: Real, calculated init(STATIC_L, LIMIT), 0.0, "Pa", "Limiting pressure of the left valves in use: p_23_0_set if > 0, else the tuning rule (variants 3, 4)";
    p_23_0r: Real, calculated init(STATIC_R, LIMIT), 0.0, "Pa", "Limiting pressure of the right valves in use (variants 3, 4)";
    @params params: HydroSuspensionParams;
}

/// Default relative tolerance of the stiff variants 4 and 5 (the FMI default experiment
/// tolerance; `fmi2SetupExperiment`'s tolerance replaces it when given), chosen with
/// [`DEFAULT_METHOD`] from the work-precision study of `docs/stiff-integrator-choice.md`:
/// the cheapest setting whose peak-force and energy-per-cycle errors stay below half the
/// 1e-3 rule (a margin of 2) on the benchmark runs of variant 4 in both input modes.
pub const DEFAULT_RTOL: f64 = 1e-3;
/// Default tableau of the stiff variants (see [`DEFAULT_RTOL`]).
pub const DEFAULT_METHOD: StiffMethod = StiffMethod::Ros3;

/// Integration state of the selected variant.
#[derive(Clone, Serialize, Deserialize)]
enum Dynamics {
    /// Before initialization.
    None,
    /// Variants 1-3: struts and swept volumes `V_23l, V_23r`.
    Kinematic(Box<HydroStruts>, [f64; 2]),
    /// Variant 4 (10 states).
    HigherOrder(Box<Stepped<HydroStruts, 10>>),
    /// Variant 5 (6 states).
    Compliant(Box<Stepped<HydroStruts, 6>>),
}

/// The two struts of one axle: inputs the strut deflections and rates, outputs the forces,
/// pressures, spool displacements and pipe flows.
#[derive(Clone, Serialize, Deserialize)]
pub struct HydroPneumaticSuspension {
    v: HydroVars,
    dyn_: Dynamics,
    /// The Reynolds check (6.44) is logged once per run.
    reynolds_warned: bool,
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("doc/hydropneumatic.html");

impl HydroPneumaticSuspension {
    /// Outputs at the current state for inputs `u`.
    fn evaluate(&self, u: &StrutInputs) -> PResult<Option<HydroOutputs>> {
        match &self.dyn_ {
            Dynamics::None => Ok(None),
            Dynamics::Kinematic(st, y) => st.outputs(y, u).map(Some),
            Dynamics::HigherOrder(s) => s.model().outputs(s.y(), u).map(Some),
            Dynamics::Compliant(s) => s.model().outputs(s.y(), u).map(Some),
        }
    }

    /// Number of accepted internal steps of the stiff integrator (0 for variants 1-3).
    pub fn internal_steps(&self) -> u64 {
        self.integrator_stats().steps
    }

    /// Work counts of the stiff integrator (all zero for variants 1-3).
    pub fn integrator_stats(&self) -> StiffStats {
        match &self.dyn_ {
            Dynamics::HigherOrder(s) => s.stats(),
            Dynamics::Compliant(s) => s.stats(),
            _ => StiffStats::default(),
        }
    }
}

impl Model for HydroPneumaticSuspension {
    type Vars = HydroVars;
    const INFO: ModelInfo = ModelInfo {
        identifier: "HydroPneumaticSuspension",
        description: "Left and right hydro-pneumatic struts of H. Su (1990), ch. 6: independent, interconnected, tunable (ideal and higher order), compliant",
        version: env!("CARGO_PKG_VERSION"),
        documentation_html: DOC,
        default_experiment: (0.0, 10.0, 1e-3, DEFAULT_RTOL),
    };

    fn new() -> Self {
        HydroPneumaticSuspension {
            v: HydroVars::default(),
            dyn_: Dynamics::None,
            reynolds_warned: false,
        }
    }

    fn vars(&self) -> &HydroVars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut HydroVars {
        &mut self.v
    }

    fn initialize(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let model = self.v.params.suspension_model;
        let struts = HydroStruts::new(self.v.params.struts.clone(), model)?;
        for w in struts.warnings() {
            ctx.warn(&w);
        }
        let u = self.v.u;
        let y = struts
            .quasi_static_state(u.z_l, u.z_r)
            .and_then(|y| struts.outputs(&y, &u).map(|_| y))
            .map_err(|e| ModelError(format!("t = {} s, {u}: {e}", ctx.t)))?;
        let s = &struts.statics;
        let v = &mut self.v;
        (v.X_stl, v.X_str, v.p_0l, v.p_0r) = (s.X_stl, s.X_str, s.p_0l, s.p_0r);
        (v.V_0l, v.V_0r) = (s.V_0l, s.V_0r);
        [v.p_23_0l, v.p_23_0r] = struts.p_23_0;
        let options = StiffOptions {
            method: DEFAULT_METHOD,
            ..StiffOptions::new(ctx.tolerance, struts.nominal_magnitudes())
        };
        self.dyn_ = match model {
            SuspensionModel::TunableHigherOrder => {
                Dynamics::HigherOrder(Box::new(Stepped::start(struts, ctx.t, &y, u, options)?))
            }
            SuspensionModel::InterconnectedCompliant => {
                Dynamics::Compliant(Box::new(Stepped::start(struts, ctx.t, &y, u, options)?))
            }
            _ => Dynamics::Kinematic(Box::new(struts), [y[0], y[1]]),
        };
        self.reynolds_warned = false;
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError> {
        let u = self.v.u;
        let Some(o) = self
            .evaluate(&u)
            .map_err(|e| ModelError(format!("t = {t} s, {u}: {e}")))?
        else {
            return Ok(());
        };
        self.v.y.assign(&o.outputs);
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let (t, h) = (ctx.t, ctx.h);
        let u = self.v.u;
        let du: StrutInputs = Signals::from_fn(|k| ctx.du(vr::u::FIRST + k as u32));
        let u_end = u.along(&du, h);
        let fail =
            |e: PhysicsError, t: f64, u: &StrutInputs| ModelError(format!("t = {t} s, {u}: {e}"));
        // The Reynolds check (6.44) of the outputs at the end, once per run.
        let warned = self.reynolds_warned;
        let reynolds = move |o: &HydroOutputs| if warned { None } else { o.reynolds_warning() };
        // The stiff variants: outputs at the end, whose failure undoes the step too; only
        // the warning leaves (moving the outputs out cost 60 instructions a step).
        let outputs = |st: &HydroStruts, y: &[f64], u_end: &StrutInputs| {
            st.outputs(y, u_end)
                .map(|o| reynolds(&o))
                .map_err(|e| PhysicsError(format!("t = {} s, {u_end}: {e}", t + h)))
        };
        let warning = match &mut self.dyn_ {
            Dynamics::None => return Err(ModelError("do_step before initialization".into())),
            Dynamics::Kinematic(st, y) => {
                // Flows linear in the rates, rates linear in time: the midpoint rule is exact.
                let mut q = [0.0; 2];
                st.rhs_into(t, &y[..], &u.along(&du, 0.5 * h), &mut q)
                    .map_err(|e| fail(e, t, &u))?;
                let y_new = [y[0] + h * q[0], y[1] + h * q[1]];
                let out = st
                    .outputs(&y_new, &u_end)
                    .map_err(|e| fail(e, t + h, &u_end))?;
                *y = y_new;
                reynolds(&out)
            }
            Dynamics::HigherOrder(s) => s
                .advance_then(t, h, u, du, outputs)
                .map_err(ModelError::from)?,
            Dynamics::Compliant(s) => s
                .advance_then(t, h, u, du, outputs)
                .map_err(ModelError::from)?,
        };
        if let Some(w) = warning {
            ctx.warn(&format!("t = {} s: {w} (reported once per run)", t + h));
            self.reynolds_warned = true;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
