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
//! error-controlled, fixed-size Rosenbrock integrator (ROS34PW2, [`crate::physics::stiff`]) of
//! [`crate::physics::relief_damper::HigherOrderDamper`] at the experiment tolerance, with the
//! inputs following their derivatives over the step (held when the master sets none).
//! Their outputs depend on the state only. Defaults are Tables 4.1 and 4.2.

use serde::{Deserialize, Serialize};

use crate::model::{Context, EnumType, Model, ModelError, ModelInfo};
use crate::physics::damper::{
    DamperOutputs, DamperParams, StaticEquilibrium, damper_outputs_validated, force_rate,
    static_equilibrium, stroke_limits,
};
use crate::physics::relief_damper::{
    ComplianceParams, DEFAULT_RTOL, DamperVariant, HigherOrderDamper, HigherOrderDamperState,
    ReliefDamperParams, ResolvedDamper, TunableDamperParams, ValveParams,
};
use crate::variables;

pub static DAMPER_MODEL: EnumType = EnumType {
    name: "DamperModel",
    description: "Damper variant of chapters 3 and 4",
    items: &[
        (
            "fixed_orifice",
            "Passive fixed-orifice damper with gas spring (3.22)-(3.24)",
        ),
        (
            "ideal_pressure_limited",
            "Ideal tunable pressure-limited damper (3.29)-(3.31), (3.37)",
        ),
        (
            "on_off_I",
            "Semi-active on-off scheme I, relative-displacement switching (3.25)",
        ),
        (
            "on_off_II",
            "Semi-active on-off scheme II, skyhook-type switching (3.27)",
        ),
        (
            "higher_order_tunable",
            "Higher-order tunable damper: relief-valve dynamics and compliance (4.1)-(4.44)",
        ),
        (
            "higher_order_fixed_orifice",
            "Higher-order fixed-orifice damper: compliance, relief valves closed (4.1)-(4.44)",
        ),
    ],
};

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
    f: Real, output(z, zdot, xdot) init(damper_model, epsilon, STATIC, FLOW, LIMIT), 0.0, "N", "Total dynamic damper force from static equilibrium, tension positive: f = f_d + f_a (3.1), (3.4), (4.1), (5.1)";
    f_d: Real, output(z, zdot, xdot) init(damper_model, epsilon, FLOW, LIMIT), 0.0, "N", "Damping force f_d = p_12 A_p + p_32 A_r (3.10), (3.23), (3.25), (3.27), (3.31), (4.5)";
    f_a: Real, output(z) init(damper_model, STATIC), 0.0, "N", "Gas-spring force f_a = (p_0 - p_3) A_r (3.21), (3.24), (4.4)";
    p_1: Real, output(z, zdot, xdot) init(damper_model, epsilon, STATIC, FLOW, LIMIT), 0.0, "Pa", "Absolute pressure in chamber I (rod side)";
    p_2: Real, output(z, zdot, xdot) init(damper_model, epsilon, STATIC, FLOW, LIMIT), 0.0, "Pa", "Absolute pressure in chamber II (full bore)";
    p_3: Real, output(z) init(damper_model, STATIC), 0.0, "Pa", "Absolute gas pressure in chamber III (3.19), (4.43)";
    p_12: Real, output(z, zdot, xdot) init(damper_model, epsilon, FLOW, LIMIT), 0.0, "Pa", "Pressure differential across the piston p_1 - p_2 (3.17), limited by (3.31)";
    y_c: Real, output, 0.0, "m", "Compression relief-valve spool displacement (4.6); 0 for variants 1-4";
    y_e: Real, output, 0.0, "m", "Extension relief-valve spool displacement (4.7); 0 for variants 1-4";
    a_e: Real, output, 0.0, "m2", "Relief-valve opening area (4.31)-(4.40); 0 for variants 1-4";
    X_st: Real, calculated init(STATIC), 0.0, "m", "Static deflection, compression positive (3.5), (3.7)";
    p_0: Real, calculated init(STATIC), 0.0, "Pa", "Static absolute gas and fluid pressure (3.6)";
    V_0: Real, calculated init(STATIC), 0.0, "m3", "Static gas volume (3.6), (3.7)";
    p_12_0: Real, calculated init(LIMIT), 0.0, "Pa", "Limiting pressure (p_12)_0 in use: p_12_0_set if > 0, else the tuning rule nu k X_1 / alpha (3.36), (3.37)";
    damper_model: Enumeration(&DAMPER_MODEL), parameter, 2, "", "Damper variant (ch. 3, 4)";
    m: Real, parameter, 365.0, "kg", "Static load mass of the static balance (3.5) and the tuning rule (Table 4.1; Table 3.1: 65)";
    k: Real, parameter, 18730.0, "N/m", "Parallel spring stiffness of the static balance (3.5) and the tuning rule (3.37) (Table 4.1; Table 3.1: 4000)";
    rho: Real, parameter, 797.0, "kg/m3", "Fluid mass density (3.11), (Tables 3.1, 4.1)";
    A_p: Real, parameter, 2.5e-3, "m2", "Area of the piston on the rod side (chamber I annulus) (Table 4.1; Table 3.1: 2.03e-3)";
    A_r: Real, parameter, 3.14e-4, "m2", "Rod cross-section area (Table 4.1; Table 3.1: 1.27e-4)";
    C_d1: Real, parameter, 0.7, "", "Discharge coefficient of the piston orifices (3.11) (Tables 3.1, 4.1)";
    C_d2: Real, parameter, 0.7, "", "Discharge coefficient of the cylinder orifice (3.12) (Tables 3.1, 4.1)";
    a_1: Real, parameter, 3.14e-6, "m2", "Area of one piston orifice (3.11) (Table 4.1; Table 3.1: 1.35e-5)";
    a_2: Real, parameter, 6.28e-6, "m2", "Area of the cylinder orifice (3.12) (Table 4.1; Table 3.1: 1.35e-5)";
    n: Integer, parameter, 4, "", "Number of piston orifices (3.11) (Tables 3.1, 4.1)";
    gamma: Real, parameter, 1.4, "", "Polytropic exponent of the gas (3.6), (3.19) (Tables 3.1, 4.1)";
    p_a: Real, parameter, 15e5, "Pa", "Absolute gas charge pressure at V_a (3.6) (Tables 3.1, 4.1)";
    V_a: Real, parameter, 3.0e-4, "m3", "Gas charge volume (3.6), (3.7) (Table 4.1; Table 3.1: 2.8e-4)";
    p_at: Real, parameter, 101300.0, "Pa", "Atmospheric pressure on the rod end, static balance (3.5) only (Tables 3.1, 4.1); 0 gives the thesis's literal (3.5)";
    g: Real, parameter, crate::physics::elements::G, "m/s2", "Gravitational acceleration of the static balance (3.5) (not stated in the thesis)";
    nu: Real, parameter, 1.0, "", "Tuning factor of the limiting pressure (3.37); nu = 1 is the rule (3.36) of section 3.7";
    X_1: Real, parameter, 0.05, "m", "Design amplitude of the tuning rule (3.36), (3.37) (Tables 3.1, 4.1)";
    p_12_0_set: Real, parameter, 0.0, "Pa", "Limiting pressure (p_12)_0 set directly when > 0; 0 uses the tuning rule (3.37) (not a thesis quantity)";
    epsilon: Real, parameter, 0.3, "", "Force-reduction coefficient of the on-off 'off' state (3.25), (3.27), in [0, 1]; not given in the thesis, calibrated on section 3.7";
    u_t: Real, parameter, 0.0, "m/s", "Laminar-turbulent transition jet velocity of the regularized orifice law (not in the thesis); 0 gives the pure square-root law (3.11), (3.12) in variants 1-4 and the default 0.10 m/s (Re_t = 10) in variants 5, 6, which need a finite slope";
    l: Real, parameter, 0.4, "m", "Damper stroke (4.25) (Table 4.1); the admissible z is [X_st - l, X_st]";
    beta_e1: Real, parameter, 6.9e8, "Pa", "Effective bulk modulus of chamber I (4.18), (4.19) (Table 4.2); variants 5, 6";
    beta_e2: Real, parameter, 6.9e8, "Pa", "Effective bulk modulus of chamber II (4.23), (4.24) (Table 4.2); variants 5, 6";
    V_ro: Real, parameter, 5e-6, "m3", "Equivalent volume of the connecting pipes, in each of chambers I and II (4.20), (4.25) (Table 4.2); variants 5, 6";
    m_r_c: Real, parameter, 0.056, "kg", "Spool mass of the compression relief valve (4.6) (Table 4.2); variant 5";
    m_r_e: Real, parameter, 0.056, "kg", "Spool mass of the extension relief valve (4.7) (Table 4.2); variant 5";
    k_r_c: Real, parameter, 2000.0, "N/m", "Spring stiffness of the compression relief valve (4.6), (4.15) (Table 4.2); variant 5";
    k_r_e: Real, parameter, 2000.0, "N/m", "Spring stiffness of the extension relief valve (4.7), (4.15) (Table 4.2); variant 5";
    c_r_c: Real, parameter, 8.5, "N.s/m", "Viscous damping of the compression relief-valve spool (4.6) (Table 4.2); variant 5";
    c_r_e: Real, parameter, 8.5, "N.s/m", "Viscous damping of the extension relief-valve spool (4.7) (Table 4.2); variant 5";
    a_r_c: Real, parameter, 2.0e-4, "m2", "Spool end area of the compression relief valve (4.8), (4.14) (Table 4.2); variant 5";
    a_r_e: Real, parameter, 2.0e-4, "m2", "Spool end area of the extension relief valve (4.9), (4.14) (Table 4.2); variant 5";
    R_r_c: Real, parameter, 0.0025, "m", "Port arc radius of the compression relief valve (4.31)-(4.40) (Table 4.2); variant 5";
    R_r_e: Real, parameter, 0.0025, "m", "Port arc radius of the extension relief valve (4.31)-(4.40) (Table 4.2); variant 5";
    L_r_c: Real, parameter, 0.02, "m", "Distance between the port arc centres, compression valve (4.35)-(4.40) (Table 4.2); variant 5";
    L_r_e: Real, parameter, 0.02, "m", "Distance between the port arc centres, extension valve (4.35)-(4.40) (Table 4.2); variant 5";
    C_dr_c: Real, parameter, 0.7, "", "Discharge coefficient of the compression relief-valve opening (4.14) (Table 4.2); variant 5";
    C_dr_e: Real, parameter, 0.7, "", "Discharge coefficient of the extension relief-valve opening (4.14) (Table 4.2); variant 5";
    y_max_c: Real, parameter, 0.033, "m", "Spool stop of the compression valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5";
    y_max_e: Real, parameter, 0.033, "m", "Spool stop of the extension valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5";
    p_12_0_set_c: Real, parameter, 0.0, "Pa", "Preset pressure (p_12)_0 of the compression valve, setting its overlap Y_0 = (p_12)_0 a_r / k_r (4.15), when > 0; 0 uses p_12_0; variant 5";
    p_12_0_set_e: Real, parameter, 0.0, "Pa", "Preset pressure (p_12)_0 of the extension valve (4.15) when > 0; 0 uses p_12_0; variant 5";
    conserve_mass: Boolean, parameter, 0, "", "Variants 5, 6: liquid mass balance instead of the thesis's volume balances (4.21), (4.26), which create liquid at -(loop integral of V dp)/beta_e per dissipative cycle (drifting mean deflection and gas force); not a thesis option";
}

/// The chapter-4 damper with its integrator. Serialized as `(parameters, rtol, state)` and
/// rebuilt on deserialization; [`HigherOrderDamper::restore`] continues bit-identically.
#[derive(Clone)]
struct Chapter4(HigherOrderDamper);

impl Serialize for Chapter4 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (self.0.model().params(), self.0.rtol(), self.0.save()).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Chapter4 {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let (params, rtol, state): (ReliefDamperParams, f64, HigherOrderDamperState) =
            Deserialize::deserialize(d)?;
        let mut h = HigherOrderDamper::new(params, state.integrator.t, rtol)
            .map_err(|e| D::Error::custom(e.0))?;
        h.restore(&state).map_err(|e| D::Error::custom(e.0))?;
        Ok(Chapter4(h))
    }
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
    ho: Option<Chapter4>,
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("doc/tunable_damper.html");

impl TunableDamper {
    /// The parameter block from the variables (copied field by field until the variable
    /// table takes the block whole).
    #[allow(non_snake_case)]
    fn params_from(v: &TunableDamperVars) -> Result<TunableDamperParams, ModelError> {
        let valve = |m_r, k_r, c_r, a_r, R_r, L_r, C_dr, y_max, p_12_0_set| ValveParams {
            m_r,
            k_r,
            c_r,
            a_r,
            R_r,
            L_r,
            C_dr,
            y_max,
            p_12_0_set,
        };
        Ok(TunableDamperParams {
            damper_model: DamperVariant::from_code(v.damper_model)?,
            damper: DamperParams {
                m: v.m,
                k: v.k,
                rho: v.rho,
                A_p: v.A_p,
                A_r: v.A_r,
                C_d1: v.C_d1,
                C_d2: v.C_d2,
                a_1: v.a_1,
                a_2: v.a_2,
                n: v.n,
                gamma: v.gamma,
                p_a: v.p_a,
                V_a: v.V_a,
                p_at: v.p_at,
                nu: v.nu,
                X_1: v.X_1,
                p_12_0_set: v.p_12_0_set,
                epsilon: v.epsilon,
                l: v.l,
                g: v.g,
                u_t: v.u_t,
            },
            compliance: ComplianceParams {
                beta_e1: v.beta_e1,
                beta_e2: v.beta_e2,
                V_ro: v.V_ro,
                conserve_mass: v.conserve_mass,
            },
            compression: valve(
                v.m_r_c,
                v.k_r_c,
                v.c_r_c,
                v.a_r_c,
                v.R_r_c,
                v.L_r_c,
                v.C_dr_c,
                v.y_max_c,
                v.p_12_0_set_c,
            ),
            extension: valve(
                v.m_r_e,
                v.k_r_e,
                v.c_r_e,
                v.a_r_e,
                v.R_r_e,
                v.L_r_e,
                v.C_dr_e,
                v.y_max_e,
                v.p_12_0_set_e,
            ),
        })
    }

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
            self.last = Some((u, out));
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
        let p = Self::params_from(&self.v)?;
        let resolved = p.resolve()?;
        let (variant, params) = (p.damper_model, p.damper);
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
                let h = HigherOrderDamper::new(rp, ctx.t, ctx.tolerance)?;
                Some(Chapter4(h))
            }
        };
        (self.params, self.eq, self.variant) = (params, eq, variant);
        (self.stroke_warned, self.last) = (false, None);
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        if let Some(Chapter4(h)) = &self.ho {
            // State outputs, no direct feedthrough: valid whatever the inputs are.
            let o = h.outputs();
            let v = &mut self.v;
            (v.f, v.f_d, v.f_a) = (o.f, o.f_d, o.f_a);
            (v.p_1, v.p_2, v.p_3, v.p_12) = (o.p_1, o.p_2, o.p_3, o.p_12);
            (v.y_c, v.y_e, v.a_e) = (o.y_c, o.y_e, o.a_e);
            return Ok(());
        }
        // On error the outputs keep their last good values; the layer reports it.
        let o = *self
            .evaluate([self.v.z, self.v.zdot, self.v.xdot])
            .map_err(ModelError)?;
        let v = &mut self.v;
        (v.f, v.f_d, v.f_a) = (o.f, o.f_d, o.f_a);
        (v.p_1, v.p_2, v.p_3, v.p_12) = (o.p_1, o.p_2, o.p_3, o.p_12);
        (v.y_c, v.y_e, v.a_e) = (0.0, 0.0, 0.0);
        Ok(())
    }

    /// No state. The layer has checked the inputs at `ctx.t`; the inputs at `ctx.t + ctx.h`
    /// (extrapolated with their derivatives) are checked here, so that the step fails
    /// instead of the outputs after it.
    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let (h, v) = (ctx.h, &self.v);
        if let Some(Chapter4(ho)) = &mut self.ho {
            // Transactional: `advance` leaves the damper unchanged on error.
            let (dz, dzdot) = (ctx.du(vr::z), ctx.du(vr::zdot));
            return ho.advance(ctx.t, h, v.z, dz, v.zdot, dzdot).map_err(|e| {
                ModelError(format!(
                    "damper_model = {} (inputs z = {} m, zdot = {} m/s, dz/dt = {dz} m/s, \
                         dzdot/dt = {dzdot} m/s2 at the step start): {}",
                    self.v.damper_model, v.z, v.zdot, e.0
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
