//! Point-contact tire: linear spring k_t and viscous damper c_t between the unsprung mass
//! (wheel) and the road, (5.2), (5.5), (5.6), (6.3), (6.4).
//!
//! Sign convention (binding): the returned force is the DYNAMIC force from static
//! equilibrium, positive in TENSION, f = k_t (x_u - x_r) + c_t (xdot_u - xdot_r). It acts
//! as -f on the wheel: (5.2) reads m_u xddot_u = ... - k_t (x_u - x_1), (5.5)
//! m_u1 xddot_1 = ... - k_t1 (x_1 - x_11) - c_t1 (xdot_1 - xdot_11), and (6.3) subtracts
//! k_t z_t + c_t zdot_t with z_t = (wheel point) - x_1. The total compressive contact force
//! is F_static - f.
#![allow(non_snake_case)]

use serde::{Deserialize, Serialize};

use super::bodies::{QuarterCarParams, RollPlaneParams};
use super::error::{PResult, PhysicsError, require_non_negative};
use super::road::RoadPoint;

crate::params! {
    /// Tire parameters.
    ///
    /// Defaults: k_t = 160000 N/m (Table 5.1); c_t = 0, since the quarter car's tire has
    /// "negligible damping" (section 5.2.1; Table 5.1 lists no c_t); lift-off off (the thesis
    /// tire is linear); F_static = (m_s + m_u) g = 276 kg * 9.81 m/s^2 = 2707.56 N (Table 5.1
    /// masses), used only with lift-off on. Other thesis tires: [`TireParams::in_plane_table_5_2`],
    /// [`TireParams::roll_plane_table_6_1`].
    pub struct TireParams {
        k_t: f64 = 160_000.0, "N/m", "Tire stiffness (Table 5.1)", min = 0.0;
        c_t: f64 = 0.0, "N.s/m", "Tire damping (Table 5.1: negligible; Table 5.2: 800, Table 6.1: 200)", min = 0.0;
        lift_off: bool = false, "", "When true the tire cannot pull: the dynamic force is limited to F_static";
        F_static: f64 = QuarterCarParams::default().static_tire_load(), "N", "Static tire load (Table 5.1: (m_s + m_u) g), the lift-off limit", min = 0.0;
    }
}

impl TireParams {
    /// Front and rear tire of the in-plane vehicle, Table 5.2: k_t = 351000 N/m,
    /// c_t = 800 N s/m; F_static is left at the quarter-car default (set it for the axle).
    pub fn in_plane_table_5_2() -> Self {
        TireParams {
            k_t: 351_000.0,
            c_t: 800.0,
            ..Default::default()
        }
    }

    /// Left and right tire of the roll-plane vehicle, Table 6.1: k_t = 451000 N/m,
    /// c_t = 200 N s/m; F_static = (m_1 + m_2) g / 2 = (1460 + 120) kg g / 2 = 7749.9 N
    /// ([`RollPlaneParams::static_tire_load`]).
    pub fn roll_plane_table_6_1() -> Self {
        TireParams {
            k_t: 451_000.0,
            c_t: 200.0,
            lift_off: false,
            F_static: RollPlaneParams::default().static_tire_load(),
        }
    }

    /// k_t >= 0, c_t >= 0, F_static >= 0 and finite; with lift-off, F_static > 0.
    pub fn validate(&self) -> PResult<()> {
        require_non_negative("k_t", self.k_t)?;
        require_non_negative("c_t", self.c_t)?;
        require_non_negative("F_static", self.F_static)?;
        if self.lift_off && self.F_static <= 0.0 {
            return Err(PhysicsError(format!(
                "F_static = {} N: must be positive when lift_off is on (the wheel would never touch)",
                self.F_static
            )));
        }
        Ok(())
    }
}

/// Result of [`tire_force`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TireForce {
    /// Dynamic tire force, positive in tension (N); acts as -f on the wheel.
    pub f: f64,
    /// False while the wheel is off the ground (only possible with lift-off on).
    pub contact: bool,
    /// Total compressive contact force F_static - f (N); >= 0 with lift-off on.
    pub F_contact: f64,
}

/// Unlimited linear tire force k_t (x_u - x_r) + c_t (xdot_u - xdot_r) (5.2), (5.5), (6.3).
fn linear_tire_force(p: &TireParams, x_u: f64, xdot_u: f64, x_r: f64, xdot_r: f64) -> f64 {
    p.k_t * (x_u - x_r) + p.c_t * (xdot_u - xdot_r)
}

/// Dynamic tire force (positive in tension) of (5.2), (5.5), (6.3), with optional lift-off.
///
/// x_u, xdot_u: wheel (contact point) displacement and velocity from equilibrium;
/// x_r, xdot_r: road. Extension x_u - x_r > 0 unloads the tire, so f > 0.
/// With lift-off on, the tire cannot pull: f = min(f_linear, F_static), and `contact` is
/// false while the limit is active (the contact force is then exactly 0). Deviation: the
/// thesis tire is always linear; lift-off is an option of the product, off by default.
/// Inputs are taken as given (finite states from the integrator); the result is finite for
/// finite inputs and validated parameters.
pub fn tire_force(p: &TireParams, x_u: f64, xdot_u: f64, x_r: f64, xdot_r: f64) -> TireForce {
    let f_linear = linear_tire_force(p, x_u, xdot_u, x_r, xdot_r);
    let (f, contact) = if p.lift_off && f_linear >= p.F_static {
        (p.F_static, false)
    } else {
        (f_linear, true)
    };
    TireForce {
        f,
        contact,
        F_contact: p.F_static - f,
    }
}

crate::signals! {
    /// Inputs of the tire on its road (the `TireRoad` component): the wheel contact point
    /// and, for the external road, the road under it.
    pub struct TireRoadInputs, list tire_road_inputs {
        x_u: "m", "Vertical displacement of the wheel contact point from static equilibrium (5.2)";
        xdot_u: "m/s", "Vertical velocity of the wheel contact point (5.2)";
        x_r_in: "m", "Road elevation, used when road = external";
        xdot_r_in: "m/s", "Road velocity, used when road = external";
    }
}

crate::signals! {
    /// What the tire on its road publishes at an instant ([`tire_on_road`]); the contact flag
    /// of [`TireForce`] is published beside it (a Boolean). Initial values: the tire law
    /// (5.2, 5.5, 6.3) with its lift-off limit (`tire`, the [`TireParams`]), and the road
    /// profile at the start time (`profile`, every kind's parameters).
    pub struct TireRoadOutputs, list tire_road_outputs {
        f: "N", "Tire dynamic force, positive in tension: k_t (x_u - x_r) + c_t (xdot_u - xdot_r) (5.2, 5.5, 6.3)", depends(x_u, xdot_u, x_r_in, xdot_r_in), init(tire, profile);
        x_r: "m", "Road elevation under the tire", depends(x_r_in), init(profile);
        xdot_r: "m/s", "Road elevation rate under the tire", depends(xdot_r_in), init(profile);
        xddot_r: "m/s2", "Road elevation acceleration under the tire", init(profile);
    }
}

/// The tire at inputs `u` on the road point `road` (the profile's, or the external inputs
/// with their acceleration): the outputs ([`tire_force`] and the road) and whether the
/// tire touches.
pub fn tire_on_road(
    p: &TireParams,
    u: &TireRoadInputs,
    road: &RoadPoint,
) -> (TireRoadOutputs, bool) {
    let force = tire_force(p, u.x_u, u.xdot_u, road.x_r, road.xdot_r);
    let outputs = TireRoadOutputs {
        f: force.f,
        x_r: road.x_r,
        xdot_r: road.xdot_r,
        xddot_r: road.xddot_r,
    };
    (outputs, force.contact)
}

/// Time derivative df/dt of [`tire_force`]: k_t (xdot_u - xdot_r) + c_t (xddot_u - xddot_r)
/// in contact, 0 while lifted off (for FMU output derivatives).
pub fn tire_force_rate(
    p: &TireParams,
    x_u: f64,
    xdot_u: f64,
    xddot_u: f64,
    x_r: f64,
    xdot_r: f64,
    xddot_r: f64,
) -> f64 {
    if tire_force(p, x_u, xdot_u, x_r, xdot_r).contact {
        p.k_t * (xdot_u - xdot_r) + p.c_t * (xddot_u - xddot_r)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_is_tension_positive_and_matches_5_2() {
        let p = TireParams::default();
        // Wheel 1 cm above the road surface: tire extends, force +k_t * 0.01 (tension).
        let tf = tire_force(&p, 0.01, 0.0, 0.0, 0.0);
        assert_eq!(tf.f, 1600.0);
        assert!(tf.contact);
        assert_eq!(tf.F_contact, p.F_static - 1600.0);
        // (5.2): m_u xddot_u = -k_t x_u + k_t x_1 + suspension terms; the tire part is -f.
        let (x_u, x_1) = (0.004, 0.012);
        assert_eq!(
            -tire_force(&p, x_u, 0.0, x_1, 0.0).f,
            -p.k_t * x_u + p.k_t * x_1
        );
        // (5.5) with damping, Table 5.2: c_t xdot_1 + k_t x_1 on the left = f.
        let q = TireParams::in_plane_table_5_2();
        let f = tire_force(&q, 0.002, -0.3, 0.001, 0.5).f;
        assert!((f - (351_000.0 * 0.001 + 800.0 * -0.8)).abs() < 1e-9);
        // A damper moving apart (extension rate > 0) is in tension too.
        assert!(tire_force(&q, 0.0, 1.0, 0.0, 0.0).f > 0.0);
    }

    #[test]
    fn lift_off_limits_force() {
        let p = TireParams {
            lift_off: true,
            c_t: 200.0,
            ..Default::default()
        };
        let dx_lift = p.F_static / p.k_t; // extension at which the static load is used up
        let just_touching = tire_force(&p, 0.99 * dx_lift, 0.0, 0.0, 0.0);
        assert!(just_touching.contact && just_touching.F_contact > 0.0);
        let airborne = tire_force(&p, 2.0 * dx_lift, 0.0, 0.0, 0.0);
        assert_eq!(
            (airborne.f, airborne.contact, airborne.F_contact),
            (p.F_static, false, 0.0)
        );
        // Damping can also lift the wheel: fast rebound at small extension.
        assert!(!tire_force(&p, 0.0, 20.0, 0.0, 0.0).contact);
        // Compression is never limited.
        let hard = tire_force(&p, -0.05, -3.0, 0.0, 0.0);
        assert!(hard.contact && hard.f == -0.05 * p.k_t - 3.0 * 200.0);
        // Without lift-off the same state pulls on the road (negative contact force).
        let linear = tire_force(
            &TireParams {
                lift_off: false,
                ..p.clone()
            },
            2.0 * dx_lift,
            0.0,
            0.0,
            0.0,
        );
        assert!(linear.contact && linear.F_contact < 0.0);
    }

    #[test]
    fn force_rate_matches_finite_difference() {
        let p = TireParams::roll_plane_table_6_1();
        // Harmonic wheel and road motions; d f/dt against a central difference.
        let wheel = |t: f64| {
            (
                0.01 * (3.0 * t).sin(),
                0.03 * (3.0 * t).cos(),
                -0.09 * (3.0 * t).sin(),
            )
        };
        let road = |t: f64| {
            (
                0.02 * (5.0 * t).sin(),
                0.1 * (5.0 * t).cos(),
                -0.5 * (5.0 * t).sin(),
            )
        };
        let f_at = |t: f64| {
            let ((xu, vu, _), (xr, vr, _)) = (wheel(t), road(t));
            tire_force(&p, xu, vu, xr, vr).f
        };
        for t in [0.1, 0.7, 1.9] {
            let ((xu, vu, au), (xr, vr, ar)) = (wheel(t), road(t));
            let rate = tire_force_rate(&p, xu, vu, au, xr, vr, ar);
            let h = 1e-6;
            let fd = (f_at(t + h) - f_at(t - h)) / (2.0 * h);
            assert!(
                (rate - fd).abs() < 1e-5 * rate.abs().max(1.0),
                "t={t}: {rate} vs {fd}"
            );
        }
        let lifted = TireParams {
            lift_off: true,
            ..p
        };
        assert_eq!(tire_force_rate(&lifted, 1.0, 0.0, 5.0, 0.0, 0.0, 0.0), 0.0);
    }

    #[test]
    fn validation_names_the_variable() {
        let err = |p: TireParams| p.validate().unwrap_err().0;
        assert!(
            err(TireParams {
                k_t: -1.0,
                ..Default::default()
            })
            .starts_with("k_t = -1")
        );
        assert!(
            err(TireParams {
                c_t: -5.0,
                ..Default::default()
            })
            .starts_with("c_t = -5")
        );
        assert!(
            err(TireParams {
                F_static: -2.0,
                ..Default::default()
            })
            .starts_with("F_static = -2")
        );
        assert!(
            err(TireParams {
                k_t: f64::NAN,
                ..Default::default()
            })
            .starts_with("k_t = NaN")
        );
        assert!(
            err(TireParams {
                lift_off: true,
                F_static: 0.0,
                ..Default::default()
            })
            .starts_with("F_static = 0")
        );
        assert!(
            TireParams {
                F_static: 0.0,
                ..Default::default()
            }
            .validate()
            .is_ok()
        );
        assert!(TireParams::default().validate().is_ok());
        assert!((TireParams::default().F_static - 2707.56).abs() < 1e-9);
    }
}
