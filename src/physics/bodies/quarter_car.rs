//! Quarter vehicle (5.1), (5.2); Table 5.1.
#![allow(non_snake_case)]

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::super::elements::G;
use super::super::error::{PResult, require_non_negative, require_positive};
use super::{ExactBody, LinearBody, LinearPhysics, ToVector, state_vector};

crate::params! {
    /// Parameters of the quarter vehicle. Defaults: Table 5.1. The tire (`k_t` = 160000 N/m in
    /// Table 5.1) is a separate element whose force `f_t` is an input.
    pub struct QuarterCarParams {
        m_s: f64 = 240.0, "kg", "Sprung mass (Table 5.1)", min = crate::params::POSITIVE;
        m_u: f64 = 36.0, "kg", "Unsprung mass (Table 5.1)", min = crate::params::POSITIVE;
        k_s: f64 = 16000.0, "N/m", "Suspension spring (Table 5.1)", min = 0.0;
        c_s: f64 = 0.0, "N.s/m", "Optional linear suspension damper; not in the thesis, whose damping is the shock-absorber element force f_s", min = 0.0;
    }
}

impl QuarterCarParams {
    /// `m_s, m_u > 0`, `k_s, c_s >= 0`, all finite.
    pub fn validate(&self) -> PResult<()> {
        require_positive("m_s", self.m_s)?;
        require_positive("m_u", self.m_u)?;
        require_non_negative("k_s", self.k_s)?;
        require_non_negative("c_s", self.c_s)
    }

    /// The static load of the tire, `(m_s + m_u) g` with [`G`]: 2707.56 N with Table 5.1
    /// (the default `F_static` of [`crate::physics::tire::TireParams`]).
    pub fn static_tire_load(&self) -> f64 {
        (self.m_s + self.m_u) * G
    }
}

/// State of the quarter vehicle; `x_s` is the thesis' `x` of (5.1), `x_u` that of (5.2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct QuarterCarState {
    pub x_s: f64,
    pub x_u: f64,
    pub xdot_s: f64,
    pub xdot_u: f64,
}

state_vector!(QuarterCarState, 4; x_s, x_u, xdot_s, xdot_u);

crate::signals! {
    /// Inputs of the quarter vehicle (also used for their rates).
    pub struct QuarterCarInputs, list quarter_car_inputs {
        f_s: "N", "Suspension element force between sprung and unsprung mass, positive in tension, e.g. f_a + f_d (5.1, 5.2)";
        f_t: "N", "Tire force on the wheel, positive in tension (pulls the wheel down), k_t (x_u - x_r) in (5.2)";
    }
}

impl ToVector<2> for QuarterCarInputs {
    #[inline]
    fn to_vector(self) -> SVector<f64, 2> {
        SVector::from(self.to_array())
    }
}

crate::signals! {
    /// Outputs of the quarter vehicle.
    pub struct QuarterCarOutputs, list quarter_car_outputs {
        x_s: "m", "Sprung-mass displacement from static equilibrium, up positive (x of 5.1)";
        xdot_s: "m/s", "Sprung-mass velocity";
        xddot_s: "m/s2", "Sprung-mass acceleration, -(k_s z + c_s zdot + f_s) / m_s (5.1)", depends(f_s), init(m_s);
        x_u: "m", "Unsprung-mass (wheel) displacement from static equilibrium, up positive (5.2)";
        xdot_u: "m/s", "Unsprung-mass velocity";
        xddot_u: "m/s2", "Unsprung-mass acceleration, (k_s z + c_s zdot + f_s - f_t) / m_u (5.2)", depends(f_s, f_t), init(m_u);
        z: "m", "Suspension deflection z = x_s - x_u, extension positive";
        zdot: "m/s", "Suspension deflection rate zdot = xdot_s - xdot_u";
    }
}

/// The physics of the quarter vehicle (5.1), (5.2) with built-in spring `k_s` and optional
/// damper `c_s`: the body is [`QuarterCarBody`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct QuarterCar;

/// Quarter vehicle (5.1), (5.2), stepped exactly.
pub type QuarterCarBody = ExactBody<QuarterCar, 4, 2>;

impl LinearPhysics<4, 2> for QuarterCar {
    const NAME: &'static str = "QuarterCarBody";
    type Params = QuarterCarParams;
    type State = QuarterCarState;
    type Inputs = QuarterCarInputs;
    type Outputs = QuarterCarOutputs;

    fn validate(p: &QuarterCarParams) -> PResult<()> {
        p.validate()
    }

    /// (5.1): `m_s xddot_s = -(k_s z + c_s zdot + f_s)`; (5.2): `m_u xddot_u = k_s z + c_s zdot + f_s - f_t`.
    fn evaluate(
        p: &QuarterCarParams,
        s: &QuarterCarState,
        i: &QuarterCarInputs,
    ) -> QuarterCarOutputs {
        let suspension_tension = p.k_s * (s.x_s - s.x_u) + p.c_s * (s.xdot_s - s.xdot_u) + i.f_s;
        QuarterCarOutputs {
            x_s: s.x_s,
            xdot_s: s.xdot_s,
            xddot_s: -suspension_tension / p.m_s,
            x_u: s.x_u,
            xdot_u: s.xdot_u,
            xddot_u: (suspension_tension - i.f_t) / p.m_u,
            z: s.x_s - s.x_u,
            zdot: s.xdot_s - s.xdot_u,
        }
    }

    /// The state's time derivative: velocities and the accelerations (5.1), (5.2).
    fn rate(p: &QuarterCarParams, s: &QuarterCarState, i: &QuarterCarInputs) -> QuarterCarState {
        let o = Self::evaluate(p, s, i);
        QuarterCarState {
            x_s: s.xdot_s,
            x_u: s.xdot_u,
            xdot_s: o.xddot_s,
            xdot_u: o.xddot_u,
        }
    }
}

impl LinearBody for QuarterCarBody {
    fn state_matrices(&self) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
        self.matrices()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::bodies::RigidBody;
    use crate::physics::bodies::test_support::{rk4, simpson};
    use approx::assert_relative_eq;

    #[test]
    fn quarter_car_newton_at_t0_by_hand() {
        let body = QuarterCarBody::new(QuarterCarParams {
            c_s: 1000.0,
            ..Default::default()
        })
        .unwrap();
        let s = QuarterCarState {
            x_s: 0.02,
            x_u: -0.01,
            xdot_s: 0.1,
            xdot_u: 0.3,
        };
        let i = QuarterCarInputs {
            f_s: 150.0,
            f_t: -400.0,
        };
        // k_s z = 16000 * 0.03 = 480, c_s zdot = 1000 * (-0.2) = -200, + f_s = 150: tension 430 N.
        let a = body.outputs(&s, &i).unwrap();
        assert_relative_eq!(a.xddot_s, -430.0 / 240.0, max_relative = 1e-14);
        assert_relative_eq!(a.xddot_u, (430.0 + 400.0) / 36.0, max_relative = 1e-14);
        let o = body.outputs(&s, &i).unwrap();
        assert_relative_eq!(o.z, 0.03, max_relative = 1e-14);
        assert_relative_eq!(o.zdot, -0.2, max_relative = 1e-14);
    }

    /// Zero-momentum free vibration: `z(t) = z_0 cos(omega t)`, `omega^2 = k_s (1/m_s + 1/m_u)`.
    #[test]
    fn quarter_car_free_vibration_closed_form() {
        let p = QuarterCarParams::default();
        let omega = (p.k_s * (1.0 / p.m_s + 1.0 / p.m_u)).sqrt();
        let mut body = QuarterCarBody::new(p.clone()).unwrap();
        let z0 = 0.04;
        let mut s = QuarterCarState {
            x_s: z0 * p.m_u / (p.m_s + p.m_u),
            x_u: -z0 * p.m_s / (p.m_s + p.m_u),
            xdot_s: 0.0,
            xdot_u: 0.0,
        };
        let zero = QuarterCarInputs::default();
        let h = 2e-3;
        for k in 1..=5000 {
            body.step(&mut s, &zero, &zero, h).unwrap();
            let t = k as f64 * h;
            assert!((s.x_s - s.x_u - z0 * (omega * t).cos()).abs() < 1e-12 * z0 * k as f64);
            assert!((p.m_s * s.x_s + p.m_u * s.x_u).abs() < 1e-12);
        }
    }

    #[test]
    fn quarter_car_exact_step_matches_rk4_and_momentum_balance() {
        let p = QuarterCarParams {
            c_s: 800.0,
            ..Default::default()
        };
        let mut body = QuarterCarBody::new(p.clone()).unwrap();
        let mut s = QuarterCarState {
            x_s: 0.01,
            x_u: 0.0,
            xdot_s: 0.0,
            xdot_u: 0.2,
        };
        let h = 0.02;
        let mut impulse = 0.0;
        let momentum = |s: &QuarterCarState| p.m_s * s.xdot_s + p.m_u * s.xdot_u;
        let p0 = momentum(&s);
        for k in 0..25 {
            let kf = k as f64;
            let i = QuarterCarInputs {
                f_s: 300.0 * (0.7 * kf).sin(),
                f_t: 1000.0 * (0.3 * kf).cos(),
            };
            let r = QuarterCarInputs {
                f_s: 5000.0 * (1.1 * kf).cos(),
                f_t: -8000.0,
            };
            let reference = rk4(
                SVector::from([s.x_s, s.x_u, s.xdot_s, s.xdot_u]),
                h,
                200,
                |x, t| {
                    let st = QuarterCarState {
                        x_s: x[0],
                        x_u: x[1],
                        xdot_s: x[2],
                        xdot_u: x[3],
                    };
                    let a = QuarterCar::evaluate(
                        &p,
                        &st,
                        &QuarterCarInputs {
                            f_s: i.f_s + r.f_s * t,
                            f_t: i.f_t + r.f_t * t,
                        },
                    );
                    SVector::from([x[2], x[3], a.xddot_s, a.xddot_u])
                },
            );
            body.step(&mut s, &i, &r, h).unwrap();
            impulse -= i.f_t * h + 0.5 * r.f_t * h * h;
            for (got, want) in [s.x_s, s.x_u, s.xdot_s, s.xdot_u]
                .iter()
                .zip(reference.iter())
            {
                assert_relative_eq!(*got, *want, epsilon = 1e-11, max_relative = 1e-9);
            }
        }
        assert_relative_eq!(momentum(&s) - p0, impulse, max_relative = 1e-11);
    }

    /// c_s = 0: kinetic + spring energy change equals `-int (f_s zdot + f_t xdot_u) dt`.
    #[test]
    fn quarter_car_energy_balance() {
        let p = QuarterCarParams::default();
        let mut body = QuarterCarBody::new(p.clone()).unwrap();
        let energy = |s: &QuarterCarState| {
            0.5 * p.m_s * s.xdot_s.powi(2)
                + 0.5 * p.m_u * s.xdot_u.powi(2)
                + 0.5 * p.k_s * (s.x_s - s.x_u).powi(2)
        };
        let (f_s, f_t) = (|t: f64| 200.0 - 600.0 * t, |t: f64| -100.0 + 900.0 * t);
        let mut s = QuarterCarState {
            x_s: 0.0,
            x_u: 0.01,
            xdot_s: 0.05,
            xdot_u: 0.0,
        };
        let e0 = energy(&s);
        let (dt, n) = (2e-4, 5000);
        let power =
            |s: &QuarterCarState, t: f64| -f_s(t) * (s.xdot_s - s.xdot_u) - f_t(t) * s.xdot_u;
        let mut samples = vec![power(&s, 0.0)];
        for j in 0..n {
            let t = j as f64 * dt;
            body.step(
                &mut s,
                &QuarterCarInputs {
                    f_s: f_s(t),
                    f_t: f_t(t),
                },
                &QuarterCarInputs {
                    f_s: -600.0,
                    f_t: 900.0,
                },
                dt,
            )
            .unwrap();
            samples.push(power(&s, t + dt));
        }
        assert_relative_eq!(energy(&s) - e0, simpson(&samples, dt), max_relative = 1e-8);
    }

    #[test]
    fn quarter_car_validation() {
        let e = QuarterCarParams {
            m_u: -36.0,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.0.starts_with("m_u = -36"), "{e}");
        assert!(
            QuarterCarBody::new(QuarterCarParams {
                k_s: f64::NAN,
                ..Default::default()
            })
            .is_err()
        );
        assert!(QuarterCarParams::default().validate().is_ok());
    }
}
