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
//! * Variants 4 and 5 are stiff (`beta_e / V` ~ 1e13 Pa/m^3) and are integrated by the
//!   fixed-size Rosenbrock integrator of [`crate::physics::stiff`] ([`DEFAULT_METHOD`],
//!   ROS3), 10 and 6 states, at the relative tolerance of
//!   `fmi2SetupExperiment` (default [`DEFAULT_RTOL`], 1e-3), per-state absolute tolerance
//!   `rtol * nominal` ([`HydroStruts::nominal_magnitudes`]).

use nalgebra::{Const, DimMin};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::params::ParamEnum;
use crate::physics::error::{PResult, PhysicsError};
use crate::physics::hydropneumatic::{
    HydroOutputs, HydroParams, HydroStruts, StrutInputs, SuspensionModel,
};
use crate::physics::stiff::{
    FixedStiffIntegrator, IntegratorState, StiffMethod, StiffOptions, StiffStats, StiffSystem,
    blocks,
};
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
    z_l: Real, input, 0.0, "m", "Left strut deflection from static equilibrium, extension positive";
    zdot_l: Real, input, 0.0, "m/s", "Left strut deflection rate, extension positive";
    z_r: Real, input, 0.0, "m", "Right strut deflection from static equilibrium, extension positive";
    zdot_r: Real, input, 0.0, "m/s", "Right strut deflection rate, extension positive";
    f_l: Real, output(zdot_l, zdot_r) init(z_l, z_r, PIPE, LIMIT, STATIC_L, STATIC_R, a_1l, a_2l, a_2r), 0.0, "N", "Left total dynamic strut force from static equilibrium, tension positive: -f_ds of (6.28), (6.78), (6.125)";
    f_r: Real, output(zdot_l, zdot_r) init(z_l, z_r, PIPE, LIMIT, STATIC_L, STATIC_R, a_1r, a_2l, a_2r), 0.0, "N", "Right total dynamic strut force from static equilibrium, tension positive: -f_ds of (6.29), (6.79), (6.126)";
    p_1l: Real, output(zdot_l, zdot_r) init(z_l, z_r, PIPE, LIMIT, STATIC_R, a_2r), 0.0, "Pa", "Gauge pressure in chamber I (annulus) of the left strut; 0 (vented) for independent struts (6.61), (6.115)";
    p_2l: Real, output(zdot_l, zdot_r) init(z_l, z_r, rho, C_d, LIMIT, STATIC_L, a_1l, a_2l), 0.0, "Pa", "Gauge pressure in chamber II (full bore) of the left strut (6.72), (6.117)";
    p_3l: Real, output init(z_l, z_r, STATIC_L), 0.0, "Pa", "Gauge gas pressure in the left accumulator (6.21), (6.70), (6.119)";
    p_1r: Real, output(zdot_l, zdot_r) init(z_l, z_r, PIPE, LIMIT, STATIC_L, a_2l), 0.0, "Pa", "Gauge pressure in chamber I of the right strut (6.62), (6.116)";
    p_2r: Real, output(zdot_l, zdot_r) init(z_l, z_r, rho, C_d, LIMIT, STATIC_R, a_1r, a_2r), 0.0, "Pa", "Gauge pressure in chamber II of the right strut (6.73), (6.118)";
    p_3r: Real, output init(z_l, z_r, STATIC_R), 0.0, "Pa", "Gauge gas pressure in the right accumulator (6.71), (6.120)";
    y_l: Real, output, 0.0, "m", "Left valve spool displacement (6.129); 0 without spools (variants 1, 2, 3, 5)";
    y_r: Real, output, 0.0, "m", "Right valve spool displacement (6.131); 0 without spools";
    Q_pipe_l: Real, output(zdot_r) init(suspension_model, A_cr, A_rr), 0.0, "m3/s", "Pipe flow from chamber II_l to chamber I_r (6.63), (6.92); 0 for independent struts";
    Q_pipe_r: Real, output(zdot_l) init(suspension_model, A_cl, A_rl), 0.0, "m3/s", "Pipe flow from chamber II_r to chamber I_l (6.64), (6.93); 0 for independent struts";
    X_stl: Real, calculated init(STATIC_L, STATIC_R), 0.0, "m", "Left static deflection from the charge state, compression positive (6.16), (6.38)";
    X_str: Real, calculated init(STATIC_L, STATIC_R), 0.0, "m", "Right static deflection from the charge state, compression positive (6.16), (6.39)";
    p_0l: Real, calculated init(LOADS), 0.0, "Pa", "Static gauge pressure of the left strut (6.13) / of circuit II_l-III_l-I_r (6.30), (6.32)";
    p_0r: Real, calculated init(LOADS), 0.0, "Pa", "Static gauge pressure of the right strut (6.13) / of circuit II_r-III_r-I_l (6.31), (6.33)";
    V_0l: Real, calculated init(STATIC_L), 0.0, "m3", "Static gas volume of the left accumulator (6.15), (6.34)";
    V_0r: Real, calculated init(STATIC_R), 0.0, "m3", "Static gas volume of the right accumulator (6.15), (6.35)";
    p_23_0l: Real, calculated init(STATIC_L, LIMIT), 0.0, "Pa", "Limiting pressure of the left valves in use: p_23_0_set if > 0, else the tuning rule (variants 3, 4)";
    p_23_0r: Real, calculated init(STATIC_R, LIMIT), 0.0, "Pa", "Limiting pressure of the right valves in use (variants 3, 4)";
    suspension_model: Enumeration(SuspensionModel::TYPE), parameter, 2, "", "Strut variant (ch. 6)";
    @params params: HydroParams;
}

/// Default relative tolerance of the stiff variants 4 and 5 (the FMI default experiment
/// tolerance; `fmi2SetupExperiment`'s tolerance replaces it when given), chosen with
/// [`DEFAULT_METHOD`] from the work-precision study of `docs/stiff-integrator-choice.md`:
/// the cheapest setting whose peak-force and energy-per-cycle errors stay below half the
/// 1e-3 rule (a margin of 2) on the benchmark runs of variant 4 in both input modes.
pub const DEFAULT_RTOL: f64 = 1e-3;
/// Default tableau of the stiff variants (see [`DEFAULT_RTOL`]).
pub const DEFAULT_METHOD: StiffMethod = StiffMethod::Ros3;

/// The stiff system handed to the integrator: the struts with inputs linear in time over
/// the current interval, `u(t) = u_0 + (t - t_0) du`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrutSystem {
    struts: HydroStruts,
    t_0: f64,
    u_0: StrutInputs,
    du: StrutInputs,
}

impl StrutSystem {
    /// The struts with inputs `u_0 + (t - t_0) du`.
    pub fn new(struts: HydroStruts, t_0: f64, u_0: StrutInputs, du: StrutInputs) -> Self {
        StrutSystem {
            struts,
            t_0,
            u_0,
            du,
        }
    }

    /// The struts.
    pub fn struts(&self) -> &HydroStruts {
        &self.struts
    }

    /// Set the inputs of the next interval: `u_0 + (t - t_0) du`.
    pub fn set_inputs(&mut self, t_0: f64, u_0: StrutInputs, du: StrutInputs) {
        (self.t_0, self.u_0, self.du) = (t_0, u_0, du);
    }

    /// The inputs at time `t`.
    pub fn inputs(&self, t: f64) -> StrutInputs {
        let s = t - self.t_0;
        StrutInputs {
            z_l: self.u_0.z_l + s * self.du.z_l,
            z_r: self.u_0.z_r + s * self.du.z_r,
            zdot_l: self.u_0.zdot_l + s * self.du.zdot_l,
            zdot_r: self.u_0.zdot_r + s * self.du.zdot_r,
        }
    }
}

impl StiffSystem for StrutSystem {
    fn n_states(&self) -> usize {
        self.struts.state_len()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.struts.rhs_total_into(t, y, &self.inputs(t), dy)
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        self.struts.jacobian_into(t, y, &self.inputs(t), jac)
    }
    /// One evaluation for both (measured: one right-hand side fewer per step).
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.struts
            .rhs_and_jacobian_into(y, &self.inputs(t), dy, jac)
    }
    /// Analytic ([`HydroStruts::input_time_derivative`]); zero with the inputs held.
    fn time_derivative(&self, t: f64, y: &[f64], f: &[f64], dfdt: &mut [f64]) -> u64 {
        self.struts
            .input_time_derivative(y, &self.inputs(t), &self.du, f, dfdt);
        0
    }
    /// The two circuits' blocks ([`HydroStruts::circuits`]), each an LU on the stack.
    fn factor_structured(&self, g: f64, jac: &[f64], factor: &mut [f64]) -> Option<bool> {
        if let Some(b) = self.struts.circuits::<5>() {
            Some(blocks::factor_blocks(&b, g, jac, factor))
        } else {
            let b = self.struts.circuits::<3>()?;
            Some(blocks::factor_blocks(&b, g, jac, factor))
        }
    }
    fn solve_structured(&self, factor: &[f64], b: &mut [f64]) -> bool {
        if let Some(c) = self.struts.circuits::<5>() {
            blocks::solve_blocks(&c, factor, b)
        } else if let Some(c) = self.struts.circuits::<3>() {
            blocks::solve_blocks(&c, factor, b)
        } else {
            false
        }
    }
    fn check_state(&self, t: f64, y: &[f64]) -> PResult<()> {
        let u = self.inputs(t);
        self.struts
            .check_state(y, &u)
            .map_err(|e| PhysicsError(format!("t = {t} s, {}: {e}", describe(&u))))
    }
}

fn describe(u: &StrutInputs) -> String {
    format!(
        "z_l = {} m, zdot_l = {} m/s, z_r = {} m, zdot_r = {} m/s",
        u.z_l, u.zdot_l, u.z_r, u.zdot_r
    )
}

/// The integrator of a stiff variant with `N` states; serialized as (system, options, state)
/// and rebuilt on deserialization, which continues bit-identically (see `physics::stiff`).
#[derive(Clone)]
struct Stiff<const N: usize>(FixedStiffIntegrator<StrutSystem, N>);

#[derive(Serialize)]
struct StiffRef<'a>(&'a StrutSystem, &'a StiffOptions, &'a IntegratorState);
#[derive(Deserialize)]
struct StiffOwned(StrutSystem, StiffOptions, IntegratorState);

impl<const N: usize> Serialize for Stiff<N> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let i = &self.0;
        StiffRef(i.system(), i.options(), &i.state()).serialize(s)
    }
}

impl<'de, const N: usize> Deserialize<'de> for Stiff<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let StiffOwned(system, options, state) = StiffOwned::deserialize(d)?;
        let mut i = FixedStiffIntegrator::new(system, state.t, state.y.as_slice(), options)
            .map_err(serde::de::Error::custom)?;
        i.set_state(&state).map_err(serde::de::Error::custom)?;
        Ok(Stiff(i))
    }
}

impl<const N: usize> Stiff<N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    /// Advance over `[t, t + h]` with inputs `u + (t' - t) du`; outputs at the end (inputs
    /// `u_end`). Transactional: on error the integrator and its inputs are unchanged.
    fn step(
        &mut self,
        t: f64,
        h: f64,
        u: StrutInputs,
        du: StrutInputs,
        u_end: &StrutInputs,
    ) -> Result<HydroOutputs, ModelError> {
        let integ = &mut self.0;
        let start = integ.checkpoint();
        let sys = integ.system_mut();
        let inputs_before = (sys.t_0, sys.u_0, sys.du);
        sys.set_inputs(t, u, du);
        let result = integ
            .system()
            .check_state(t, integ.y())
            .and_then(|_| integ.advance(t + h))
            .map_err(|e| ModelError(e.0))
            .and_then(|_| {
                (integ.system().struts.outputs(integ.y(), u_end))
                    .map_err(|e| ModelError(format!("t = {} s, {}: {e}", t + h, describe(u_end))))
            });
        if result.is_err() {
            integ.rollback(start);
            let (t_0, u_0, du) = inputs_before;
            integ.system_mut().set_inputs(t_0, u_0, du);
        }
        result
    }
}

/// Integration state of the selected variant.
#[derive(Clone, Serialize, Deserialize)]
enum Dynamics {
    /// Before initialization.
    None,
    /// Variants 1-3: struts and swept volumes `V_23l, V_23r`.
    Kinematic(Box<HydroStruts>, [f64; 2]),
    /// Variant 4 (10 states).
    HigherOrder(Box<Stiff<10>>),
    /// Variant 5 (6 states).
    Compliant(Box<Stiff<6>>),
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
    fn inputs(&self) -> StrutInputs {
        let v = &self.v;
        StrutInputs {
            z_l: v.z_l,
            z_r: v.z_r,
            zdot_l: v.zdot_l,
            zdot_r: v.zdot_r,
        }
    }

    /// Outputs at the current state for inputs `u`.
    fn evaluate(&self, u: &StrutInputs) -> PResult<Option<HydroOutputs>> {
        match &self.dyn_ {
            Dynamics::None => Ok(None),
            Dynamics::Kinematic(st, y) => st.outputs(y, u).map(Some),
            Dynamics::HigherOrder(i) => i.0.system().struts.outputs(i.0.y(), u).map(Some),
            Dynamics::Compliant(i) => i.0.system().struts.outputs(i.0.y(), u).map(Some),
        }
    }

    /// Number of accepted internal steps of the stiff integrator (0 for variants 1-3).
    pub fn internal_steps(&self) -> u64 {
        self.integrator_stats().steps
    }

    /// Work counts of the stiff integrator (all zero for variants 1-3).
    pub fn integrator_stats(&self) -> StiffStats {
        match &self.dyn_ {
            Dynamics::HigherOrder(i) => i.0.stats(),
            Dynamics::Compliant(i) => i.0.stats(),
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
        let model = SuspensionModel::from_index(self.v.suspension_model).ok_or_else(|| {
            ModelError(format!(
                "suspension_model = {}: must be {}",
                self.v.suspension_model,
                SuspensionModel::items_text()
            ))
        })?;
        let struts = HydroStruts::new(self.v.params.clone(), model)?;
        for w in struts.warnings() {
            ctx.warn(&w);
        }
        let u = self.inputs();
        let y = struts
            .quasi_static_state(u.z_l, u.z_r)
            .and_then(|y| struts.outputs(&y, &u).map(|_| y))
            .map_err(|e| ModelError(format!("t = {} s, {}: {e}", ctx.t, describe(&u))))?;
        let s = &struts.statics;
        let v = &mut self.v;
        (v.X_stl, v.X_str, v.p_0l, v.p_0r) = (s.X_stl, s.X_str, s.p_0l, s.p_0r);
        (v.V_0l, v.V_0r) = (s.V_0l, s.V_0r);
        [v.p_23_0l, v.p_23_0r] = struts.p_23_0;
        let options = StiffOptions {
            method: DEFAULT_METHOD,
            ..StiffOptions::new(ctx.tolerance, struts.nominal_magnitudes())
        };
        let system = |struts| StrutSystem::new(struts, ctx.t, u, StrutInputs::default());
        self.dyn_ = match model {
            SuspensionModel::TunableHigherOrder => Dynamics::HigherOrder(Box::new(Stiff(
                FixedStiffIntegrator::new(system(struts), ctx.t, &y, options)?,
            ))),
            SuspensionModel::InterconnectedCompliant => Dynamics::Compliant(Box::new(Stiff(
                FixedStiffIntegrator::new(system(struts), ctx.t, &y, options)?,
            ))),
            _ => Dynamics::Kinematic(Box::new(struts), [y[0], y[1]]),
        };
        self.reynolds_warned = false;
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError> {
        let u = self.inputs();
        let Some(o) = self
            .evaluate(&u)
            .map_err(|e| ModelError(format!("t = {t} s, {}: {e}", describe(&u))))?
        else {
            return Ok(());
        };
        let v = &mut self.v;
        (v.f_l, v.f_r) = (o.f_l, o.f_r);
        (v.p_1l, v.p_2l, v.p_3l) = (o.p_1l, o.p_2l, o.p_3l);
        (v.p_1r, v.p_2r, v.p_3r) = (o.p_1r, o.p_2r, o.p_3r);
        (v.y_l, v.y_r, v.Q_pipe_l, v.Q_pipe_r) = (o.y_l, o.y_r, o.Q_pipe_l, o.Q_pipe_r);
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let (t, h) = (ctx.t, ctx.h);
        let u = self.inputs();
        let du = StrutInputs {
            z_l: ctx.du(vr::z_l),
            z_r: ctx.du(vr::z_r),
            zdot_l: ctx.du(vr::zdot_l),
            zdot_r: ctx.du(vr::zdot_r),
        };
        let at = |s: f64| StrutInputs {
            z_l: u.z_l + s * du.z_l,
            z_r: u.z_r + s * du.z_r,
            zdot_l: u.zdot_l + s * du.zdot_l,
            zdot_r: u.zdot_r + s * du.zdot_r,
        };
        let u_end = at(h);
        let fail = |e: PhysicsError, t: f64, u: &StrutInputs| {
            ModelError(format!("t = {t} s, {}: {e}", describe(u)))
        };
        let out = match &mut self.dyn_ {
            Dynamics::None => return Err(ModelError("do_step before initialization".into())),
            Dynamics::Kinematic(st, y) => {
                // Flows linear in the rates, rates linear in time: the midpoint rule is exact.
                let mut q = [0.0; 2];
                st.rhs_into(t, &y[..], &at(0.5 * h), &mut q)
                    .map_err(|e| fail(e, t, &u))?;
                let y_new = [y[0] + h * q[0], y[1] + h * q[1]];
                let out = st
                    .outputs(&y_new, &u_end)
                    .map_err(|e| fail(e, t + h, &u_end))?;
                *y = y_new;
                out
            }
            Dynamics::HigherOrder(i) => i.step(t, h, u, du, &u_end)?,
            Dynamics::Compliant(i) => i.step(t, h, u, du, &u_end)?,
        };
        if !self.reynolds_warned
            && let Some(w) = out.reynolds_warning()
        {
            ctx.warn(&format!("t = {} s: {w} (reported once per run)", t + h));
            self.reynolds_warned = true;
        }
        Ok(())
    }
}

#[cfg(test)]
#[allow(non_snake_case)]
mod tests {
    use super::*;
    use crate::model::{Severity, VarStore};
    use std::f64::consts::PI;

    const ALL: [i32; 5] = [1, 2, 3, 4, 5];
    const U: [u32; 4] = [vr::z_l, vr::zdot_l, vr::z_r, vr::zdot_r];

    /// Value reference of a parameter of the block (rows have `vr` constants).
    fn p(name: &str) -> u32 {
        HydroVars::vr_of(name).expect(name)
    }

    /// The model driven as the FMI layer drives it: do_step, inputs advanced along their
    /// derivatives, update_outputs.
    struct Sim {
        m: HydroPneumaticSuspension,
        t: f64,
        log: Vec<String>,
    }

    impl Sim {
        fn new(model: i32, params: &[(u32, f64)]) -> Result<Sim, String> {
            Self::configured(model, params, |_| {})
        }
        fn configured(
            model: i32,
            params: &[(u32, f64)],
            configure: impl FnOnce(&mut HydroVars),
        ) -> Result<Sim, String> {
            Self::with_rtol(model, params, configure, 1e-6)
        }
        fn with_rtol(
            model: i32,
            params: &[(u32, f64)],
            configure: impl FnOnce(&mut HydroVars),
            rtol: f64,
        ) -> Result<Sim, String> {
            let mut m = HydroPneumaticSuspension::new();
            m.v.suspension_model = model;
            configure(&mut m.v);
            for (r, x) in params {
                assert!(m.v.set(*r, crate::model::Value::Real(*x)));
            }
            let mut log = Vec::new();
            let mut sink = |_: Severity, s: &str| log.push(s.to_string());
            let mut ctx = Context::new(0.0, 0.0, rtol, &[], &mut sink);
            m.initialize(&mut ctx).map_err(|e| e.0)?;
            m.update_outputs(0.0).map_err(|e| e.0)?;
            Ok(Sim { m, t: 0.0, log })
        }
        fn set(&mut self, u: [f64; 4]) {
            for (r, x) in U.iter().zip(u) {
                self.m.v.set(*r, crate::model::Value::Real(x));
            }
        }
        fn step(&mut self, h: f64, du: [f64; 4]) -> Result<(), String> {
            let mut der = vec![0.0; HydroVars::vars().len()];
            for (r, d) in U.iter().zip(du) {
                der[*r as usize] = d;
            }
            let mut log = Vec::new();
            let mut sink = |_: Severity, s: &str| log.push(s.to_string());
            // The integrator keeps the tolerance of initialization; this one is not read.
            let mut ctx = Context::new(self.t, h, 1e-6, &der, &mut sink);
            let r = self.m.do_step(&mut ctx);
            self.log.extend(log);
            r.map_err(|e| e.0)?;
            let u = self.u();
            self.set(std::array::from_fn(|i| u[i] + h * du[i]));
            self.t += h;
            self.m.update_outputs(self.t).map_err(|e| e.0)
        }
        fn u(&self) -> [f64; 4] {
            let v = &self.m.v;
            [v.z_l, v.zdot_l, v.z_r, v.zdot_r]
        }
        fn f(&self) -> [f64; 2] {
            [self.m.v.f_l, self.m.v.f_r]
        }
        /// Harmonic deflections z_l = a_l sin(w t), z_r = a_r sin(w t) over `n` steps of `h`,
        /// inputs exact at every communication point with their derivatives.
        fn harmonic(
            &mut self,
            a: [f64; 2],
            w: f64,
            h: f64,
            n: usize,
        ) -> Result<Vec<[f64; 2]>, String> {
            let mut out = Vec::new();
            for _ in 0..n {
                let (s, c) = (w * self.t).sin_cos();
                self.set([a[0] * s, a[0] * w * c, a[1] * s, a[1] * w * c]);
                let du = [
                    a[0] * w * c,
                    -a[0] * w * w * s,
                    a[1] * w * c,
                    -a[1] * w * w * s,
                ];
                self.step(h, du)?;
                out.push(self.f());
            }
            Ok(out)
        }
    }

    /// Forces after ramping to constant deflections (z_l, z_r) over 0.2 s and holding them
    /// for 0.5 s (flows settled).
    fn held(model: i32, params: &[(u32, f64)], z: [f64; 2]) -> [f64; 2] {
        let mut s = Sim::new(model, params).unwrap();
        let (T, n) = (0.2, 200);
        let rate = [z[0] / T, z[1] / T];
        s.set([0.0, rate[0], 0.0, rate[1]]);
        for _ in 0..n {
            s.step(T / n as f64, [rate[0], 0.0, rate[1], 0.0]).unwrap();
        }
        s.set([z[0], 0.0, z[1], 0.0]);
        for _ in 0..50 {
            s.step(0.01, [0.0; 4]).unwrap();
        }
        s.f()
    }

    /// Independent formula: absolute static pressure and gas volume, (6.13)-(6.15).
    fn independent_gas() -> (f64, f64) {
        let (W, A_c, p_a, V_a, p_at, gamma) =
            (1460.0 * 9.81 / 2.0, 9.5e-3, 12e5, 1.5e-3, 101300.0, 1.4);
        let p = W / A_c + p_at;
        (p, V_a * ((p_a + p_at) / p).powf(1.0 / gamma))
    }

    /// `conserve_mass` reaches the physics: under a sustained 2 Hz roll input the accumulator
    /// gas pressure, sampled at the same phase of each cycle, drifts with the thesis's volume
    /// balance (liquid created every cycle) and stays put with the mass balance.
    #[test]
    fn conserve_mass_stops_the_drift_of_the_compliant_variants() {
        for model in [4, 5] {
            let drift = |conserve_mass: bool| {
                let mut sim =
                    Sim::configured(model, &[], |v| v.params.conserve_mass = conserve_mass)
                        .unwrap();
                let (w, h, per_cycle) = (2.0 * PI * 2.0, 1e-3, 500);
                sim.harmonic([0.02, -0.02], w, h, 2 * per_cycle).unwrap();
                let before = [sim.m.v.p_3l, sim.m.v.p_3r];
                sim.harmonic([0.02, -0.02], w, h, 4 * per_cycle).unwrap();
                [sim.m.v.p_3l - before[0], sim.m.v.p_3r - before[1]]
            };
            let (thesis, mass) = (drift(false), drift(true));
            eprintln!(
                "variant {model}: p_3 drift over 4 cycles {thesis:?} Pa (thesis), {mass:?} Pa (mass)"
            );
            for s in 0..2 {
                assert!(
                    thesis[s].abs() > 1e3 && mass[s].abs() < 1e-2 * thesis[s].abs(),
                    "variant {model}, side {s}: p_3 drifts by {} Pa (volume balance), {} Pa (mass balance) over 4 cycles",
                    thesis[s],
                    mass[s]
                );
            }
        }
    }

    #[test]
    fn zero_inputs_give_zero_dynamic_forces_in_every_variant() {
        for model in ALL {
            let mut s = Sim::new(model, &[]).unwrap();
            for _ in 0..20 {
                s.step(1e-3, [0.0; 4]).unwrap();
                assert!(
                    s.f().iter().all(|f| f.abs() < 1e-9),
                    "variant {model}: {:?}",
                    s.f()
                );
            }
            let v = &s.m.v;
            assert!(v.V_0l > 0.0 && v.p_0l > 0.0 && v.X_stl.is_finite());
            // Table 6.2 puts the independent strut's p_0 below p_a: warned, not refused.
            let warned = s
                .log
                .iter()
                .any(|w| w.contains("below the accumulator charge pressure"));
            assert_eq!(warned, model == 1, "variant {model}: {:?}", s.log);
        }
    }

    #[test]
    fn independent_struts_have_the_gas_spring_stiffness_in_bounce_and_roll() {
        let (p, V_0) = independent_gas();
        let k = 1.4 * p * 9.5e-3f64.powi(2) / V_0;
        let d = 1e-4;
        for dir in [[1.0, 1.0], [-1.0, 1.0]] {
            let plus = held(1, &[], [d * dir[0], d * dir[1]]);
            let minus = held(1, &[], [-d * dir[0], -d * dir[1]]);
            for s in 0..2 {
                let k_num = (plus[s] - minus[s]) / (2.0 * d * dir[s]);
                assert!((k_num / k - 1.0).abs() < 1e-5, "{k_num} vs {k}");
            }
        }
    }

    /// Per strut: bounce gamma p A_r^2 / V_0, roll gamma p (2 A_c - A_r)^2 / V_0, ratio 7.84.
    #[test]
    fn interconnected_roll_stiffness_exceeds_the_bounce_value() {
        let d = 1e-4;
        let k = |model: i32, dir: [f64; 2]| {
            let (plus, minus) = (
                held(model, &[], [d * dir[0], d * dir[1]]),
                held(model, &[], [-d * dir[0], -d * dir[1]]),
            );
            (plus[1] - minus[1]) / (2.0 * d)
        };
        for model in [2, 3] {
            let (bounce, roll) = (k(model, [1.0, 1.0]), k(model, [-1.0, 1.0]));
            assert!(bounce > 0.0 && roll > bounce, "{bounce} {roll}");
            assert!(
                (roll / bounce - (14.0f64 / 5.0).powi(2)).abs() < 1e-3,
                "{}",
                roll / bounce
            );
        }
    }

    #[test]
    fn tunable_ideal_equals_interconnected_below_the_preset_and_limits_above() {
        let w = 2.0 * PI * 1.5;
        for (a, equal) in [(0.002, true), (0.05, false)] {
            let mut runs = [2, 3].map(|m| Sim::new(m, &[]).unwrap());
            let f = runs
                .each_mut()
                .map(|s| s.harmonic([-a, a], w, 1e-3, 700).unwrap());
            let same = f[0] == f[1];
            assert_eq!(same, equal, "amplitude {a}");
            let p_23_0 = runs[1].m.v.p_23_0l;
            let v = &runs[1].m.v;
            assert!((v.p_2l - v.p_3l).abs() <= p_23_0 * (1.0 + 1e-12));
        }
    }

    /// Max force difference relative to the peak force of the reference, same motion.
    fn trace_error(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
        let peak = b.iter().flatten().fold(0.0f64, |m, f| m.max(f.abs()));
        a.iter()
            .zip(b)
            .flat_map(|(x, y)| [(x[0] - y[0]).abs(), (x[1] - y[1]).abs()])
            .fold(0.0, f64::max)
            / peak
    }

    /// Variant 5 approaches variant 2 as beta_e grows (compared after the first 0.1 s: at
    /// t = 0 the incompressible force jumps with the rate, the compliant one builds up).
    /// Variant 4 against variant 3: a stiffer fluid, a lighter spool and a wider port bring
    /// them closer, but not together: the spool displacement flow 2 a_r ydot is a compliance
    /// 2 a_r^2 / k_r (Table 6.4: 2e-10 m^3/Pa, a third of the gas spring's) that the ideal
    /// limiter lacks, and a finite port needs a drop above p_23_0 to pass the flow.
    #[test]
    fn compliant_variants_approach_the_incompressible_ones() {
        let w = 2.0 * PI * 2.0;
        let run = |model: i32, p: &[(u32, f64)]| {
            let f = Sim::new(model, p)
                .unwrap()
                .harmonic([-0.02, 0.02], w, 1e-3, 500)
                .unwrap();
            f[100..].to_vec()
        };
        let (r2, r3) = (run(2, &[]), run(3, &[]));
        let e5 = [6.9e8, 6.9e10].map(|b| trace_error(&run(5, &[(p("beta_e"), b)]), &r2));
        assert!(e5[1] < e5[0] / 5.0 && e5[1] < 2e-3, "{e5:?}");
        let light = [(p("beta_e"), 6.9e10), (p("m_rl"), 5e-4), (p("m_rr"), 5e-4)];
        let wide = [light.as_slice(), &[(p("R_r"), 0.02), (p("L_r"), 0.1)]].concat();
        let e4 = [run(4, &[]), run(4, &wide)].map(|r| trace_error(&r, &r3));
        assert!(e4[1] < 0.6 * e4[0], "{e4:?}");
    }

    /// Constant opposite deflections held until the flows stop: the valves (variants 3, 4,
    /// any tuning) leave the steady forces of their valve-less counterparts (2, 5) unchanged.
    /// Fluid compliance softens the steady roll stiffness of 4 and 5 by about 1 % against 2
    /// (liquid volume V / beta_e in series with the gas, `physics::hydropneumatic` note 11).
    #[test]
    fn tuning_valves_do_not_change_the_steady_roll_forces() {
        let z = [-0.01, 0.01];
        let (f2, f5) = (held(2, &[], z), held(5, &[], z));
        assert!(f2[1] > 1000.0 && f2[0] < -1000.0, "{f2:?}");
        let cases: [(i32, &[(u32, f64)], [f64; 2], f64); 5] = [
            (3, &[], f2, 1e-9),
            (3, &[(p("nu"), 0.3)], f2, 1e-9),
            (4, &[], f5, 1e-4),
            (4, &[(p("nu"), 0.4)], f5, 1e-4),
            (4, &[(p("p_23_0_set"), 2e4)], f5, 1e-4),
        ];
        for (model, p, reference, tol) in cases {
            let f = held(model, p, z);
            for s in 0..2 {
                assert!(
                    (f[s] / reference[s] - 1.0).abs() < tol,
                    "variant {model} {p:?}: {f:?} vs {reference:?}"
                );
                assert!((f5[s] / f2[s] - 1.0).abs() < 2e-2 && f5[s].abs() < f2[s].abs());
            }
        }
    }

    #[test]
    fn bad_parameters_fail_initialization_naming_the_variable() {
        for (r, x, name) in [
            (p("A_cl"), 0.0, "A_cl"),
            (p("A_rr"), -1e-3, "A_rr"),
            (p("D"), 0.0, "D"),
            (p("mu"), -0.006, "mu"),
            (p("V_al"), 0.0, "V_al"),
            (p("p_23_0_set"), -1.0, "p_23_0_set"),
        ] {
            for model in [1, 4] {
                let msg = Sim::new(model, &[(r, x)]).err().unwrap();
                assert!(msg.contains(name), "{msg}");
            }
        }
        let mut m = HydroPneumaticSuspension::new();
        m.v.suspension_model = 6;
        let mut sink = |_: Severity, _: &str| {};
        let msg = m
            .initialize(&mut Context::new(0.0, 0.0, 1e-4, &[], &mut sink))
            .unwrap_err()
            .0;
        assert!(msg.contains("suspension_model"), "{msg}");
    }

    /// Compressing the left strut at 1 m/s collapses its gas volume: the failing step names
    /// the cause, time and inputs, and leaves the model at its last good state.
    #[test]
    fn collapsed_gas_volume_fails_the_step_and_keeps_the_last_good_state() {
        for model in ALL {
            let mut s = Sim::new(model, &[]).unwrap();
            s.set([0.0, -1.0, 0.0, 0.0]);
            let mut failed = None;
            for _ in 0..100 {
                let before = postcard::to_stdvec(&s.m).unwrap();
                if let Err(e) = s.step(5e-3, [-1.0, 0.0, 0.0, 0.0]) {
                    assert_eq!(
                        postcard::to_stdvec(&s.m).unwrap(),
                        before,
                        "variant {model}"
                    );
                    failed = Some(e);
                    break;
                }
            }
            let msg = failed.unwrap_or_else(|| panic!("variant {model} never failed"));
            assert!(msg.contains("t = ") && msg.contains("z_l = -"), "{msg}");
            assert!(
                msg.contains("collapsed") || msg.contains("emptied"),
                "{msg}"
            );
            // Back off: the model continues from the last good point.
            s.set([s.u()[0], 1.0, 0.0, 0.0]);
            s.step(1e-3, [1.0, 0.0, 0.0, 0.0]).unwrap();
        }
    }

    #[test]
    fn pipe_reynolds_violation_is_logged_once() {
        let mut s = Sim::new(2, &[]).unwrap();
        s.harmonic([-0.02, 0.02], 2.0 * PI * 2.0, 1e-3, 500)
            .unwrap();
        let n = s.log.iter().filter(|w| w.contains("Reynolds")).count();
        assert_eq!(n, 1, "{:?}", s.log);
        let mut slow = Sim::new(2, &[]).unwrap();
        slow.harmonic([-0.001, 0.001], 2.0 * PI, 1e-3, 500).unwrap();
        assert!(!slow.log.iter().any(|w| w.contains("Reynolds")));
    }

    /// Variant 4 under the benchmark input `z_l = -z_r = 0.02 sin(2 pi 2 t)`, smooth in time.
    #[derive(Clone)]
    struct SmoothStrut(HydroStruts);
    fn bench_inputs(t: f64) -> StrutInputs {
        let w = 2.0 * PI * 2.0;
        let (s, c) = (w * t).sin_cos();
        StrutInputs {
            z_l: -0.02 * s,
            zdot_l: -0.02 * w * c,
            z_r: 0.02 * s,
            zdot_r: 0.02 * w * c,
        }
    }
    impl StiffSystem for SmoothStrut {
        fn n_states(&self) -> usize {
            self.0.state_len()
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            self.0.rhs_total_into(t, y, &bench_inputs(t), dy)
        }
        fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
            self.0.jacobian_into(t, y, &bench_inputs(t), jac)
        }
    }

    /// ROS34PW2 at rtol 1e-10 against diffsol's BDF at rtol 1e-10 over the first cycle of the
    /// benchmark input (valves opening): every state within 1e-6 of its range at every ms.
    #[test]
    fn rosenbrock_matches_diffsol_bdf_at_tight_tolerance() {
        let struts =
            HydroStruts::new(HydroParams::default(), SuspensionModel::TunableHigherOrder).unwrap();
        let (y0, nominal) = (
            struts.quasi_static_state(0.0, 0.0).unwrap(),
            struts.nominal_magnitudes(),
        );
        let times: Vec<f64> = (1..=500).map(|k| k as f64 * 1e-3).collect();
        crate::physics::stiff::reference::assert_matches_diffsol::<_, 10>(
            SmoothStrut(struts),
            &y0,
            &nominal,
            1e-10,
            &times,
        );
    }

    /// The accuracy rule (within 1e-3 of an rtol 1e-10 run) on the benchmark run (variant 4, 1 ms communication
    /// steps), with input derivatives and with the inputs held: at the default tolerance and
    /// method the peak strut force over 1 s and the energy dissipated by both struts in the
    /// last cycle (`sum of f dz`) lie within 5e-4 (the 1e-3 rule with a margin of 2) of a run
    /// at rtol 1e-10.
    #[test]
    fn default_tolerance_keeps_peak_force_and_energy_within_1e_3_of_a_tight_run() {
        let h = 1e-3;
        let run = |rtol: f64, derivatives: bool| {
            let mut s = Sim::with_rtol(4, &[], |_| {}, rtol).unwrap();
            let (mut peak, mut energy) = (0.0f64, 0.0);
            let mut prev = (s.u(), s.f());
            for k in 0..1000 {
                let t = k as f64 * h;
                let u = bench_inputs(t);
                s.set([u.z_l, u.zdot_l, u.z_r, u.zdot_r]);
                // d/dt of (z, zdot) = (zdot, -w^2 z) for the harmonic input.
                let w2 = (2.0 * PI * 2.0f64).powi(2);
                let du = [u.zdot_l, -w2 * u.z_l, u.zdot_r, -w2 * u.z_r];
                s.step(h, if derivatives { du } else { [0.0; 4] }).unwrap();
                let now = (s.u(), s.f());
                peak = peak.max(now.1[0].abs()).max(now.1[1].abs());
                if k >= 500 {
                    // Trapezoidal sum of f_l dz_l + f_r dz_r between communication points.
                    let end = bench_inputs((k + 1) as f64 * h);
                    let z_prev = bench_inputs(k as f64 * h);
                    energy += 0.5 * (prev.1[0] + now.1[0]) * (end.z_l - z_prev.z_l)
                        + 0.5 * (prev.1[1] + now.1[1]) * (end.z_r - z_prev.z_r);
                }
                prev = now;
            }
            (peak, energy, s.m.integrator_stats())
        };
        for derivatives in [true, false] {
            let (p4, e4, st) = run(DEFAULT_RTOL, derivatives);
            let (p10, e10, _) = run(1e-10, derivatives);
            eprintln!(
                "derivatives {derivatives}: peak {p4} vs {p10} N, energy {e4} vs {e10} J; {st:?}"
            );
            // The rule (1e-3) with the margin of 2 the defaults were chosen with.
            assert!((p4 - p10).abs() < 5e-4 * p10, "peak {p4} vs {p10} N");
            assert!(
                (e4 - e10).abs() < 5e-4 * e10.abs(),
                "energy {e4} vs {e10} J"
            );
        }
    }

    #[test]
    fn saved_state_continues_bit_identically() {
        let w = 2.0 * PI * 2.0;
        let mut a = Sim::new(4, &[]).unwrap();
        a.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap();
        let bytes = postcard::to_stdvec(&a.m).unwrap();
        let mut b = Sim {
            m: postcard::from_bytes(&bytes).unwrap(),
            t: a.t,
            log: vec![],
        };
        let mut c = Sim {
            m: a.m.clone(),
            t: a.t,
            log: vec![],
        };
        let fa = a.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap();
        assert_eq!(b.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap(), fa);
        assert_eq!(c.harmonic([-0.02, 0.02], w, 1e-3, 100).unwrap(), fa);
    }
}
