//! `TireRoad`: point-contact tire with the road input under it (thesis eqs. 3.38, 5.2,
//! 5.5, 5.10, 5.11, 5.29-5.38, 6.3).

use serde::{Deserialize, Serialize};

use crate::model::{Context, EnumType, Model, ModelError, ModelInfo};
use crate::physics::road::{RoadKind, RoadParams, RoadPoint, RoadProfile};
use crate::physics::tire::{TireParams, tire_force, tire_force_rate};
use crate::variables;

pub static ROAD_KIND: EnumType = EnumType {
    name: "RoadKind",
    description: "Road input under the tire",
    items: &[
        ("flat", "No excitation"),
        (
            "harmonic",
            "X_1 sin(2 pi f t), optional logarithmic sweep to f_end over t_sweep",
        ),
        ("rounded_step", "Rounded step (3.38)"),
        (
            "half_round_bump",
            "Half-round bump (5.10, 5.11) with filleted edges",
        ),
        (
            "random",
            "Random road from the PSD (5.33, 5.34), sum of sinusoids (5.29, 5.30)",
        ),
        ("external", "Road taken from the inputs x_r_in, xdot_r_in"),
    ],
};

variables! {
    /// Variables of [`TireRoad`].
    pub struct TireRoadVars;
    /// Value references of [`TireRoad`].
    pub mod vr;
    @groups {
        // The tire law (5.2, 5.5, 6.3) with its lift-off limit.
        TIRE = k_t, c_t, lift_off, F_static;
        // The road profile at the start time (every kind's parameters).
        ROAD = road, X_1, f_exc, f_end, t_sweep, X_max, eta, omega_n, r, u_0, v, r_f, S_0, w_1,
            w_2, f_min, f_max, n_freq, seed, delay;
    }
    x_u: Real, input, 0.0, "m", "Vertical displacement of the wheel contact point from static equilibrium (5.2)";
    xdot_u: Real, input, 0.0, "m/s", "Vertical velocity of the wheel contact point (5.2)";
    x_r_in: Real, input, 0.0, "m", "Road elevation, used when road = external";
    xdot_r_in: Real, input, 0.0, "m/s", "Road velocity, used when road = external";
    f: Real, output(x_u, xdot_u, x_r_in, xdot_r_in) init(TIRE, ROAD), 0.0, "N", "Tire dynamic force, positive in tension: k_t (x_u - x_r) + c_t (xdot_u - xdot_r) (5.2, 5.5, 6.3)";
    x_r: Real, output(x_r_in) init(ROAD), 0.0, "m", "Road elevation under the tire";
    xdot_r: Real, output(xdot_r_in) init(ROAD), 0.0, "m/s", "Road elevation rate under the tire";
    xddot_r: Real, output init(ROAD), 0.0, "m/s2", "Road elevation acceleration under the tire";
    contact: Boolean, output(x_u, xdot_u, x_r_in, xdot_r_in) init(TIRE, ROAD), 1, "", "False while the tire has lifted off (lift_off on)";
    k_t: Real, parameter, 160000.0, "N/m", "Tire stiffness (Table 5.1)";
    c_t: Real, parameter, 0.0, "N.s/m", "Tire damping (Table 5.1: negligible; Table 5.2: 800, Table 6.1: 200)";
    road: Enumeration(&ROAD_KIND), parameter, 1, "", "Road input under the tire";
    X_1: Real, parameter, 0.0186, "m", "Harmonic amplitude (section 5.3.1)";
    f_exc: Real, parameter, 1.0, "Hz", "Harmonic frequency, or start frequency of the sweep";
    f_end: Real, parameter, 0.0, "Hz", "End frequency of a logarithmic sweep (0: no sweep)";
    t_sweep: Real, parameter, 0.0, "s", "Duration of the logarithmic sweep (0: no sweep)";
    X_max: Real, parameter, 0.025, "m", "Rounded step height (3.38)";
    eta: Real, parameter, 10.0, "", "Shock severity parameter of the rounded step (3.38)";
    omega_n: Real, parameter, 7.844645405527362, "rad/s", "Natural frequency scaling the rounded step (3.38); default sqrt(k/m) of Table 3.1";
    r: Real, parameter, 0.1016, "m", "Half-round bump radius (5.11)";
    u_0: Real, parameter, -0.2524, "m", "Initial position of the contact point relative to the bump centre (5.10)";
    v: Real, parameter, 20.0, "m/s", "Vehicle speed (5.10, 5.34, 5.36)";
    r_f: Real, parameter, 0.01, "m", "Radius of the tangent fillet rounding the bump edges (not in the thesis: keeps the slope finite)";
    S_0: Real, parameter, 252.8e-6, "m3/cycle", "Road roughness coefficient s(mu_0) (5.33, Table 5.3)";
    w_1: Real, parameter, 2.1, "", "Waviness exponent below mu_0 (5.33, Table 5.3)";
    w_2: Real, parameter, 1.4, "", "Waviness exponent above mu_0 (5.33, Table 5.3)";
    f_min: Real, parameter, 0.5, "Hz", "Lowest temporal frequency of the random road";
    f_max: Real, parameter, 25.0, "Hz", "Highest temporal frequency of the random road";
    n_freq: Integer, parameter, 200, "", "Number of sinusoids of the random road (5.30)";
    seed: Integer, parameter, 1, "", "Seed of the random phases";
    delay: Real, parameter, 0.0, "s", "The profile is evaluated at t - delay (rear wheel following the front, 5.36)";
    lift_off: Boolean, parameter, 0, "", "When true the tire cannot pull: the dynamic force is limited to F_static";
    F_static: Real, parameter, crate::physics::tire::TABLE_5_1_F_STATIC, "N", "Static tire load (Table 5.1: (m_s + m_u) g), the lift-off limit";
}

/// The tire/road contact: no internal state, outputs are algebraic in time and inputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TireRoad {
    v: TireRoadVars,
    tire: TireParams,
    profile: Option<RoadProfile>,
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("doc/tire_road.html");

impl TireRoad {
    fn road_params(v: &TireRoadVars) -> Result<RoadParams, ModelError> {
        let kind = RoadKind::from_code(v.road as i64)?;
        if v.n_freq < 1 {
            return Err(ModelError(format!(
                "n_freq = {}: must be at least 1",
                v.n_freq
            )));
        }
        Ok(RoadParams {
            road: kind,
            X_1: v.X_1,
            f_exc: v.f_exc,
            f_end: v.f_end,
            t_sweep: v.t_sweep,
            X_max: v.X_max,
            eta: v.eta,
            omega_n: v.omega_n,
            r: v.r,
            u_0: v.u_0,
            v: v.v,
            r_f: v.r_f,
            S_0: v.S_0,
            w_1: v.w_1,
            w_2: v.w_2,
            f_min: v.f_min,
            f_max: v.f_max,
            n_freq: v.n_freq as u32,
            seed: v.seed as u32 as u64,
            delay: v.delay,
        })
    }

    /// The road under the tire at time t: the profile, or the external inputs.
    fn road_at(&self, t: f64) -> RoadPoint {
        match &self.profile {
            Some(p) if p.params().road != RoadKind::External => p.eval(t),
            _ => RoadPoint {
                x_r: self.v.x_r_in,
                xdot_r: self.v.xdot_r_in,
                xddot_r: self.v.xddot_r,
            },
        }
    }
}

impl Model for TireRoad {
    type Vars = TireRoadVars;
    const INFO: ModelInfo = ModelInfo {
        identifier: "TireRoad",
        description: "Point-contact tire with the road inputs of H. Su (1990): harmonic, rounded step, half-round bump, random road, external",
        version: env!("CARGO_PKG_VERSION"),
        documentation_html: DOC,
        default_experiment: (0.0, 2.0, 1e-3, 1e-6),
    };

    fn new() -> Self {
        TireRoad {
            v: TireRoadVars::default(),
            tire: TireParams::default(),
            profile: None,
        }
    }

    fn vars(&self) -> &TireRoadVars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut TireRoadVars {
        &mut self.v
    }

    fn initialize(&mut self, _ctx: &mut Context) -> Result<(), ModelError> {
        let tire = TireParams {
            k_t: self.v.k_t,
            c_t: self.v.c_t,
            lift_off: self.v.lift_off,
            F_static: self.v.F_static,
        };
        tire.validate()?;
        let params = Self::road_params(&self.v)?;
        self.profile = Some(RoadProfile::new(&params)?);
        self.tire = tire;
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError> {
        let road = self.road_at(t);
        let force = tire_force(&self.tire, self.v.x_u, self.v.xdot_u, road.x_r, road.xdot_r);
        let v = &mut self.v;
        v.x_r = road.x_r;
        v.xdot_r = road.xdot_r;
        if self
            .profile
            .as_ref()
            .is_some_and(|p| p.params().road != RoadKind::External)
        {
            v.xddot_r = road.xddot_r;
        }
        v.f = force.f;
        v.contact = force.contact;
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        // No state. For an external road, xddot_r is the slope of xdot_r_in over the step.
        if self
            .profile
            .as_ref()
            .is_some_and(|p| p.params().road == RoadKind::External)
        {
            self.v.xddot_r = ctx.du(vr::xdot_r_in);
        }
        Ok(())
    }

    fn output_derivative(&self, r: u32, order: u32, du: &[f64]) -> Option<f64> {
        let d = |k: u32| du.get(k as usize).copied().unwrap_or(0.0);
        let external = self
            .profile
            .as_ref()
            .is_none_or(|p| p.params().road == RoadKind::External);
        let (xdot_r, xddot_r) = if external {
            (d(vr::x_r_in), d(vr::xdot_r_in))
        } else {
            (self.v.xdot_r, self.v.xddot_r)
        };
        match (r, order) {
            (vr::x_r, 1) => Some(xdot_r),
            (vr::xdot_r, 1) => Some(xddot_r),
            (vr::f, 1) => Some(tire_force_rate(
                &self.tire,
                self.v.x_u,
                self.v.xdot_u,
                d(vr::xdot_u),
                self.v.x_r,
                self.v.xdot_r,
                xddot_r,
            )),
            _ => None,
        }
    }
}

/// Continuous-time view for the monolithic reference: no state, outputs algebraic in `t` and
/// the inputs. (With `road = external`, `xddot_r` keeps its last value: the monolithic
/// reference has no input slopes.)
impl crate::model::Continuous for TireRoad {}
