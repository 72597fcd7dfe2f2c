//! `TunableDamper`: the monotube hydraulic damper with gas spring of H. Su (1990), in the
//! variants of chapter 3 (fixed orifice, ideal pressure-limited, semi-active on-off I and II;
//! eqs. 3.1-3.37) and the higher-order relief-valve damper of chapter 4 (4.1-4.44), with or
//! without its relief valves (variants 5, 6).
//!
//! Variants 1-4 are algebraic in the inputs: no state, every output is evaluated from
//! `(z, zdot, xdot)` at the communication point, exactly (no integration error). The on-off
//! switching (3.25), (3.27) and the pressure limit (3.31) are evaluated at each point too:
//! for algebraic outputs the value at a point does not depend on when the switch happened
//! in between, so no event location is needed.
//!
//! Variants 5 and 6 (chapter 4) have seven states, integrated inside `fmi2DoStep` by the
//! error-controlled, fixed-size Rosenbrock integrator ([`crate::physics::stiff`], RODAS4 by
//! default) of [`crate::physics::relief_damper::HigherOrderDamper`] at the experiment
//! tolerance, with the inputs following their derivatives over the step (held when the master
//! sets none).
//! Their outputs depend on the state only. Defaults are Tables 4.1 and 4.2.

use serde::{Deserialize, Serialize};

use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::params::ParamEnum;
use crate::physics::damper::{
    DamperOutputs, DamperParams, StaticEquilibrium, damper_output_signals,
    damper_outputs_validated, force_rate, static_equilibrium, stroke_limits,
};
use crate::physics::relief_damper::{
    DEFAULT_RTOL, DamperInputs, DamperVariant, HigherOrderDamper, ResolvedDamper,
    TunableDamperParams,
};
use crate::signals::Signals;
use crate::variables;

variables! {
    /// Variables of [`TunableDamper`].
    pub struct TunableDamperVars;
    /// Value references of [`TunableDamper`].
    pub mod vr;
    @groups {
        // The static balance (3.5)-(3.7): X_st, p_0, V_0.
        STATIC = m, k, A_r, gamma, p_a, V_a, p_at, g;
        // The orifice laws (3.11)-(3.18).
        FLOW = rho, A_p, A_r, C_d1, C_d2, a_1, a_2, n, u_t;
        // The limiting pressure (3.36), (3.37).
        LIMIT = k, A_p, A_r, C_d1, C_d2, a_1, a_2, n, nu, X_1, p_12_0_set;
    }
    z: Real, input, 0.0, "m", "Relative displacement across the damper from static equilibrium, extension positive: z = x - x_1 (3.3)";
    zdot: Real, input, 0.0, "m/s", "Relative velocity across the damper, extension positive (3.3)";
    xdot: Real, input, 0.0, "m/s", "Absolute velocity of the upper (sprung) mass; used by on-off scheme II only (3.27)";
    @outputs y = damper_output_signals;
    X_st: Real, calculated init(STATIC), 0.0, "m", "Static deflection, compression positive (3.5), (3.7)";
    p_0: Real, calculated init(STATIC), 0.0, "Pa", "Static absolute gas and fluid pressure (3.6)";
    V_0: Real, calculated init(STATIC), 0.0, "m3", "Static gas volume (3.6), (3.7)";
    p_12_0: Real, calculated init(LIMIT), 0.0, "Pa", "Limiting pressure (p_12)_0 in use: p_12_0_set if > 0, else the tuning rule nu k X_1 / alpha (3.36), (3.37)";
    @params params: TunableDamperParams;
}

/// The damper between two bodies: inputs `(z, zdot, xdot)`, outputs the force and pressures.
#[derive(Clone, Serialize, Deserialize)]
pub struct TunableDamper {
    v: TunableDamperVars,
    params: DamperParams,
    eq: StaticEquilibrium,
    variant: DamperVariant,
    /// The last evaluation `((z, zdot, xdot), outputs)`: a step with unchanged inputs, and the
    /// outputs after a step whose end inputs [`Model::do_step`] checked, cost nothing.
    last: Option<([f64; 3], DamperOutputs)>,
    /// The stroke warning is logged once per run.
    stroke_warned: bool,
    /// Variants 5 and 6: the seven-state damper (None for variants 1-4).
    ho: Option<HigherOrderDamper>,
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("doc/tunable_damper.html");

impl TunableDamper {
    /// The outputs at inputs `u = (z, zdot, xdot)`; the error names the values.
    /// Returned by reference into the cache: the outputs are not copied per call.
    fn evaluate(&mut self, u: [f64; 3]) -> Result<&DamperOutputs, String> {
        if !matches!(&self.last, Some((at, _)) if *at == u) {
            let Some(model) = self.variant.chapter_3() else {
                return Err("variants 5, 6 have no algebraic outputs".into());
            };
            let [z, zdot, xdot] = u;
            let out = damper_outputs_validated(model, z, zdot, xdot, &self.params, &self.eq)
                .map_err(|e| {
                    format!("inputs z = {z} m, zdot = {zdot} m/s, xdot = {xdot} m/s: {e}")
                })?;
            self.last = Some((u, out.outputs));
        }
        match &self.last {
            Some((_, out)) => Ok(out),
            None => Err("no damper evaluation".into()),
        }
    }

    fn check_stroke(&mut self, z: f64, ctx: &mut Context) {
        let (z_min, z_max) = stroke_limits(&self.params, &self.eq);
        if !self.stroke_warned && !(z_min..=z_max).contains(&z) {
            self.stroke_warned = true;
            ctx.warn(&format!(
                "t = {}: z = {z} m leaves the stroke [X_st - l, X_st] = [{z_min}, {z_max}] m \
                 (not enforced by the ideal models; warned once)",
                ctx.t + ctx.h
            ));
        }
    }
}

impl Model for TunableDamper {
    type Vars = TunableDamperVars;
    const INFO: ModelInfo = ModelInfo {
        identifier: "TunableDamper",
        description: "Monotube hydraulic damper with gas spring of H. Su (1990): fixed orifice, ideal tunable pressure-limited, semi-active on-off I and II (ch. 3); higher-order relief-valve damper with compliance, with valves active or closed (ch. 4)",
        version: env!("CARGO_PKG_VERSION"),
        documentation_html: DOC,
        default_experiment: (0.0, 2.0, 1e-3, DEFAULT_RTOL),
    };

    fn new() -> Self {
        let params = DamperParams::default();
        TunableDamper {
            v: TunableDamperVars::default(),
            eq: StaticEquilibrium {
                X_st: 0.0,
                p_0: params.p_a,
                V_0: params.V_a,
            },
            params,
            variant: DamperVariant::IdealPressureLimited,
            last: None,
            stroke_warned: false,
            ho: None,
        }
    }

    fn vars(&self) -> &TunableDamperVars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut TunableDamperVars {
        &mut self.v
    }

    fn initialize(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let p = &self.v.params;
        let resolved = p.resolve()?;
        let (variant, params) = (p.damper_model, p.damper.clone());
        let eq = static_equilibrium(&params)?;
        if eq.X_st < 0.0 || eq.X_st > params.l {
            ctx.warn(&format!(
                "static deflection X_st = {} m lies outside the stroke [0, l = {}] m \
                 (p_0 = {} Pa, V_0 = {} m3): the gas {} the load",
                eq.X_st,
                params.l,
                eq.p_0,
                eq.V_0,
                if eq.X_st < 0.0 {
                    "alone over-supports"
                } else {
                    "and spring cannot carry"
                }
            ));
        }
        self.v.X_st = eq.X_st;
        self.v.p_0 = eq.p_0;
        self.v.V_0 = eq.V_0;
        self.v.p_12_0 = params.p_12_0();
        self.ho = match resolved {
            ResolvedDamper::Chapter3(_) => None,
            ResolvedDamper::Chapter4(rp) => {
                if self.v.z != 0.0 {
                    ctx.warn(&format!(
                        "z = {} m at initialization: variants 5, 6 start from the static state \
                         (all pressures p_0, gas volume V_0) whatever z is",
                        self.v.z
                    ));
                }
                Some(HigherOrderDamper::new(rp, ctx.t, ctx.tolerance)?)
            }
        };
        (self.params, self.eq, self.variant) = (params, eq, variant);
        (self.stroke_warned, self.last) = (false, None);
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        if let Some(h) = &self.ho {
            // State outputs, no direct feedthrough: valid whatever the inputs are.
            self.v.y.assign(&h.outputs());
            return Ok(());
        }
        // On error the outputs keep their last good values; the layer reports it.
        let o = *self
            .evaluate([self.v.z, self.v.zdot, self.v.xdot])
            .map_err(ModelError)?;
        self.v.y.assign(&o);
        Ok(())
    }

    /// No state. The layer has checked the inputs at `ctx.t`; the inputs at `ctx.t + ctx.h`
    /// (extrapolated with their derivatives) are checked here, so that the step fails
    /// instead of the outputs after it.
    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let (h, v) = (ctx.h, &self.v);
        if let Some(ho) = &mut self.ho {
            // Transactional: `advance` leaves the damper unchanged on error.
            let (dz, dzdot) = (ctx.du(vr::z), ctx.du(vr::zdot));
            let u = DamperInputs {
                z: v.z,
                zdot: v.zdot,
            };
            let du = DamperInputs { z: dz, zdot: dzdot };
            return ho.advance(ctx.t, h, u, du).map_err(|e| {
                ModelError(format!(
                    "damper_model = {} (inputs z = {} m, zdot = {} m/s, dz/dt = {dz} m/s, \
                         dzdot/dt = {dzdot} m/s2 at the step start): {}",
                    self.v.params.damper_model.index(),
                    v.z,
                    v.zdot,
                    e.0
                ))
            });
        }
        let end = [
            v.z + h * ctx.du(vr::z),
            v.zdot + h * ctx.du(vr::zdot),
            v.xdot + h * ctx.du(vr::xdot),
        ];
        self.evaluate(end)
            .map_err(|e| ModelError(format!("at the end of the step: {e}")))?;
        self.check_stroke(end[0], ctx);
        Ok(())
    }

    fn output_derivative(&self, r: u32, order: u32, du: &[f64]) -> Option<f64> {
        if order != 1 || !matches!(r, vr::f | vr::f_d | vr::f_a) {
            return None;
        }
        let Some(model) = self.variant.chapter_3() else {
            return None; // variants 5, 6: backward differences of the layer
        };
        let zddot = du.get(vr::zdot as usize).copied().unwrap_or(0.0);
        let (v, p, eq) = (&self.v, &self.params, &self.eq);
        let rate = |zddot| force_rate(model, v.z, v.zdot, zddot, v.xdot, p, eq).ok();
        match r {
            vr::f => rate(zddot),
            // The gas force rate is the part without zddot.
            vr::f_a => rate(0.0),
            _ => Some(rate(zddot)? - rate(0.0)?),
        }
    }
}

/// Continuous-time view for the monolithic reference: variants 1-4 have no state, their
/// outputs are algebraic in the inputs (the on-off switching and the pressure limit are
/// non-smooth in the inputs; a tight-tolerance integrator steps through them).
impl crate::model::Continuous for TunableDamper {}
