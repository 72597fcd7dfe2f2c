//! `TireRoad`: point-contact tire with the road input under it (thesis eqs. 3.38, 5.2,
//! 5.5, 5.10, 5.11, 5.29-5.38, 6.3).

use serde::{Deserialize, Serialize};

use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::physics::road::{RoadKind, RoadParams, RoadPoint, RoadProfile};
use crate::physics::tire::{TireParams, tire_force, tire_force_rate};
use crate::variables;

variables! {
    /// Variables of [`TireRoad`].
    pub struct TireRoadVars;
    /// Value references of [`TireRoad`].
    pub mod vr;
    x_u: Real, input, 0.0, "m", "Vertical displacement of the wheel contact point from static equilibrium (5.2)";
    xdot_u: Real, input, 0.0, "m/s", "Vertical velocity of the wheel contact point (5.2)";
    x_r_in: Real, input, 0.0, "m", "Road elevation, used when road = external";
    xdot_r_in: Real, input, 0.0, "m/s", "Road velocity, used when road = external";
    // Initial values: the tire law (5.2, 5.5, 6.3) with its lift-off limit, and the road
    // profile at the start time (every kind's parameters).
    f: Real, output(x_u, xdot_u, x_r_in, xdot_r_in) init(tire, profile), 0.0, "N", "Tire dynamic force, positive in tension: k_t (x_u - x_r) + c_t (xdot_u - xdot_r) (5.2, 5.5, 6.3)";
    x_r: Real, output(x_r_in) init(profile), 0.0, "m", "Road elevation under the tire";
    xdot_r: Real, output(xdot_r_in) init(profile), 0.0, "m/s", "Road elevation rate under the tire";
    xddot_r: Real, output init(profile), 0.0, "m/s2", "Road elevation acceleration under the tire";
    contact: Boolean, output(x_u, xdot_u, x_r_in, xdot_r_in) init(tire, profile), 1, "", "False while the tire has lifted off (lift_off on)";
    @params tire: TireParams;
    @params profile: RoadParams;
}

/// The tire/road contact: no internal state, outputs are algebraic in time and inputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TireRoad {
    v: TireRoadVars,
    /// The road prepared at initialization from `v.profile` (`None` before).
    profile: Option<RoadProfile>,
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("doc/tire_road.html");

impl TireRoad {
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
        self.v.tire.validate()?;
        self.profile = Some(RoadProfile::new(&self.v.profile)?);
        Ok(())
    }

    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError> {
        let road = self.road_at(t);
        let force = tire_force(
            &self.v.tire,
            self.v.x_u,
            self.v.xdot_u,
            road.x_r,
            road.xdot_r,
        );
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
                &self.v.tire,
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
