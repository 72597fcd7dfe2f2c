//! `TireRoad`: point-contact tire with the road input under it (thesis eqs. 3.38, 5.2,
//! 5.5, 5.10, 5.11, 5.29-5.38, 6.3).

use serde::{Deserialize, Serialize};

use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::physics::road::{RoadKind, RoadParams, RoadPoint, RoadProfile};
use crate::physics::tire::{
    TireParams, TireRoadInputs, TireRoadOutputs, tire_force_rate, tire_on_road, tire_road_inputs,
    tire_road_outputs,
};
use crate::signals::Signals;
use crate::variables;

variables! {
    /// Variables of [`TireRoad`].
    pub struct TireRoadVars;
    /// Value references of [`TireRoad`].
    pub mod vr;
    @inputs u = tire_road_inputs;
    @outputs y = tire_road_outputs;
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
                x_r: self.v.u.x_r_in,
                xdot_r: self.v.u.xdot_r_in,
                xddot_r: self.v.y.xddot_r,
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
        // For the external road, `road_at` carries the held xddot_r through unchanged.
        let (y, contact) = tire_on_road(&self.v.tire, &self.v.u, &self.road_at(t));
        self.v.y.assign(&y);
        self.v.contact = contact;
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        // No state. For an external road, xddot_r is the slope of xdot_r_in over the step.
        if self
            .profile
            .as_ref()
            .is_some_and(|p| p.params().road == RoadKind::External)
        {
            self.v.y.xddot_r = ctx.du(vr::xdot_r_in);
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
            (self.v.y.xdot_r, self.v.y.xddot_r)
        };
        match (r, order) {
            (vr::x_r, 1) => Some(xdot_r),
            (vr::xdot_r, 1) => Some(xddot_r),
            (vr::f, 1) => Some(tire_force_rate(
                &self.v.tire,
                self.v.u.x_u,
                self.v.u.xdot_u,
                d(vr::xdot_u),
                self.v.y.x_r,
                self.v.y.xdot_r,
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
