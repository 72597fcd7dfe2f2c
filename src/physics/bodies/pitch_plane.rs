//! In-plane bounce-pitch two-axle vehicle (5.3)-(5.8); Table 5.2.
#![allow(non_snake_case)]

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::super::error::{PResult, require_non_negative, require_positive};
use super::{ExactBody, LinearBody, LinearPhysics, ToVector, require_positive_sum, state_vector};

crate::params! {
    /// Parameters of the in-plane two-axle vehicle. Defaults: Table 5.2. The tires (`k_t1, k_t2` =
    /// 351000 N/m, `c_t1, c_t2` = 800 N s/m in Table 5.2) are separate elements (forces `f_t1, f_t2`).
    pub struct PitchPlaneParams {
        m_s: f64 = 1460.0, "kg", "Sprung mass (Table 5.2)", min = crate::params::POSITIVE;
        I_s: f64 = 2460.0, "kg.m2", "Pitch moment of inertia of the sprung mass (Table 5.2)", min = crate::params::POSITIVE;
        m_u1: f64 = 80.0, "kg", "Front unsprung mass (Table 5.2)", min = crate::params::POSITIVE;
        m_u2: f64 = 71.0, "kg", "Rear unsprung mass (Table 5.2)", min = crate::params::POSITIVE;
        k_s1: f64 = 39920.0, "N/m", "Front suspension spring (Table 5.2)", min = 0.0;
        k_s2: f64 = 35500.0, "N/m", "Rear suspension spring (Table 5.2)", min = 0.0;
        c_s1: f64 = 0.0, "N.s/m", "Optional linear front suspension damper; not in the thesis (damping is the element force f_s1)", min = 0.0;
        c_s2: f64 = 0.0, "N.s/m", "Optional linear rear suspension damper; not in the thesis (damping is the element force f_s2)", min = 0.0;
        l_f: f64 = 1.01, "m", "Distance of the front axle from the sprung-mass cg (Table 5.2)";
        l_r: f64 = 1.803, "m", "Distance of the rear axle from the sprung-mass cg (Table 5.2)";
    }
}

impl PitchPlaneParams {
    /// Masses and inertia > 0, springs and dampers >= 0, `l_f + l_r > 0`, all finite.
    pub fn validate(&self) -> PResult<()> {
        require_positive("m_s", self.m_s)?;
        require_positive("I_s", self.I_s)?;
        require_positive("m_u1", self.m_u1)?;
        require_positive("m_u2", self.m_u2)?;
        require_non_negative("k_s1", self.k_s1)?;
        require_non_negative("k_s2", self.k_s2)?;
        require_non_negative("c_s1", self.c_s1)?;
        require_non_negative("c_s2", self.c_s2)?;
        require_positive_sum("l_f", self.l_f, "l_r", self.l_r, "the wheelbase")
    }

    /// `[z_1, z_2] = T q` for `q = [x_s, theta_p, x_1, x_2]`: (5.7) `z_1 = x_s - l_f theta_p - x_1`,
    /// (5.8) `z_2 = x_s + l_r theta_p - x_2`. The front axle is at `-l_f` along the body.
    fn suspension_transform(&self) -> SMatrix<f64, 2, 4> {
        SMatrix::<f64, 2, 4>::new(
            1.0, -self.l_f, -1.0, 0.0, //
            1.0, self.l_r, 0.0, -1.0,
        )
    }
}

/// State of the in-plane vehicle. Symbols of (5.3)-(5.6): `x_1`, `x_2` are the front and rear
/// unsprung (axle) displacements, also the upper points of the tires.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PitchPlaneState {
    pub x_s: f64,
    /// Pitch angle `theta_p` (rad), positive when the rear rises (front goes down), see (5.7).
    pub theta_p: f64,
    pub x_1: f64,
    pub x_2: f64,
    pub xdot_s: f64,
    pub thetadot_p: f64,
    pub xdot_1: f64,
    pub xdot_2: f64,
}

state_vector!(PitchPlaneState, 8; x_s, theta_p, x_1, x_2, xdot_s, thetadot_p, xdot_1, xdot_2);

crate::signals! {
    /// Inputs of the in-plane vehicle (also used for their rates). All forces in N, tension +.
    pub struct PitchPlaneInputs, list pitch_plane_inputs {
        f_s1: "N", "Front shock-absorber (suspension element) force, positive in tension (5.3-5.5, 5.9)";
        f_s2: "N", "Rear shock-absorber (suspension element) force, positive in tension (5.3, 5.4, 5.6, 5.9)";
        f_t1: "N", "Front tire force on the front wheel, positive in tension: k_t1 (x_1 - x_11) + c_t1 (xdot_1 - xdot_11) (5.5)";
        f_t2: "N", "Rear tire force on the rear wheel, positive in tension: k_t2 (x_2 - x_21) + c_t2 (xdot_2 - xdot_21) (5.6)";
    }
}

impl ToVector<4> for PitchPlaneInputs {
    #[inline]
    fn to_vector(self) -> SVector<f64, 4> {
        SVector::from(self.to_array())
    }
}

crate::signals! {
    /// Outputs of the in-plane vehicle (the wheel motions for the tires are `x_1, xdot_1, x_2, xdot_2`).
    pub struct PitchPlaneOutputs, list pitch_plane_outputs {
        x_s: "m", "Bounce of the sprung-mass cg from static equilibrium, up positive (5.3)";
        theta_p: "rad", "Pitch angle of the sprung mass, positive when the rear rises / front goes down (5.4, 5.7, 5.8)";
        x_1: "m", "Front wheel (unsprung mass) displacement, up positive: upper point of the front tire (5.5)";
        x_2: "m", "Rear wheel (unsprung mass) displacement, up positive: upper point of the rear tire (5.6)";
        xdot_s: "m/s", "Bounce velocity";
        thetadot_p: "rad/s", "Pitch rate";
        xdot_1: "m/s", "Front wheel velocity";
        xdot_2: "m/s", "Rear wheel velocity";
        xddot_s: "m/s2", "Bounce acceleration (5.3)", depends(f_s1, f_s2), init(m_s);
        thetaddot_p: "rad/s2", "Pitch acceleration (5.4)", depends(f_s1, f_s2), init(I_s, l_f, l_r);
        xddot_1: "m/s2", "Front wheel acceleration (5.5)", depends(f_s1, f_t1), init(m_u1);
        xddot_2: "m/s2", "Rear wheel acceleration (5.6)", depends(f_s2, f_t2), init(m_u2);
        z_1: "m", "Front suspension deflection z_1 = x_s - l_f theta_p - x_1, extension positive (5.7)";
        z_2: "m", "Rear suspension deflection z_2 = x_s + l_r theta_p - x_2, extension positive (5.8)";
        zdot_1: "m/s", "Front suspension deflection rate (5.7)";
        zdot_2: "m/s", "Rear suspension deflection rate (5.8)";
    }
}

/// The physics of the in-plane bounce-pitch vehicle (5.3)-(5.8) with built-in springs
/// `k_s1`, `k_s2`: the body is [`PitchPlaneBody`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PitchPlane;

/// In-plane bounce-pitch vehicle (5.3)-(5.8), stepped exactly.
pub type PitchPlaneBody = ExactBody<PitchPlane, 8, 4>;

impl LinearPhysics<8, 4> for PitchPlane {
    const NAME: &'static str = "PitchPlaneBody";
    type Params = PitchPlaneParams;
    type State = PitchPlaneState;
    type Inputs = PitchPlaneInputs;
    type Outputs = PitchPlaneOutputs;

    fn validate(p: &PitchPlaneParams) -> PResult<()> {
        p.validate()
    }

    /// (5.3)-(5.6) as `M qddot = -T^T (k_s z + c_s zdot + f_s) - [0, 0, f_t1, f_t2]`, with
    /// `z = T q` (5.7, 5.8) and `M = diag(m_s, I_s, m_u1, m_u2)`: the tension forces' virtual work is
    /// `-f . dz`, so the same matrix `T` gives the deflections and the generalized forces.
    fn evaluate(
        p: &PitchPlaneParams,
        s: &PitchPlaneState,
        i: &PitchPlaneInputs,
    ) -> PitchPlaneOutputs {
        let T = p.suspension_transform();
        let q = SVector::<f64, 4>::from([s.x_s, s.theta_p, s.x_1, s.x_2]);
        let qdot = SVector::<f64, 4>::from([s.xdot_s, s.thetadot_p, s.xdot_1, s.xdot_2]);
        let (z, zdot) = (T * q, T * qdot);
        let suspension_tension = SVector::<f64, 2>::from([
            p.k_s1 * z[0] + p.c_s1 * zdot[0] + i.f_s1,
            p.k_s2 * z[1] + p.c_s2 * zdot[1] + i.f_s2,
        ]);
        let Q = -(T.transpose() * suspension_tension)
            - SVector::<f64, 4>::from([0.0, 0.0, i.f_t1, i.f_t2]);
        PitchPlaneOutputs {
            x_s: s.x_s,
            theta_p: s.theta_p,
            x_1: s.x_1,
            x_2: s.x_2,
            xdot_s: s.xdot_s,
            thetadot_p: s.thetadot_p,
            xdot_1: s.xdot_1,
            xdot_2: s.xdot_2,
            xddot_s: Q[0] / p.m_s,
            thetaddot_p: Q[1] / p.I_s,
            xddot_1: Q[2] / p.m_u1,
            xddot_2: Q[3] / p.m_u2,
            z_1: z[0],
            z_2: z[1],
            zdot_1: zdot[0],
            zdot_2: zdot[1],
        }
    }

    /// The state's time derivative: velocities and the accelerations (5.3)-(5.6).
    fn rate(p: &PitchPlaneParams, s: &PitchPlaneState, i: &PitchPlaneInputs) -> PitchPlaneState {
        let o = Self::evaluate(p, s, i);
        PitchPlaneState {
            x_s: s.xdot_s,
            theta_p: s.thetadot_p,
            x_1: s.xdot_1,
            x_2: s.xdot_2,
            xdot_s: o.xddot_s,
            thetadot_p: o.thetaddot_p,
            xdot_1: o.xddot_1,
            xdot_2: o.xddot_2,
        }
    }
}

impl LinearBody for PitchPlaneBody {
    fn state_matrices(&self) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
        self.matrices()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::bodies::test_support::{rk4, simpson};
    use crate::physics::bodies::{FromVector, RigidBody};
    use approx::assert_relative_eq;

    #[test]
    fn pitch_plane_newton_at_t0_by_hand() {
        let body = PitchPlaneBody::new(PitchPlaneParams::default()).unwrap();
        let at_rest = PitchPlaneState::default();
        // Front shock absorber pulling 100 N: body front down, front wheel up, nose-down pitch +.
        let a = body
            .outputs(
                &at_rest,
                &PitchPlaneInputs {
                    f_s1: 100.0,
                    ..Default::default()
                },
            )
            .unwrap();
        assert_relative_eq!(a.xddot_s, -100.0 / 1460.0, max_relative = 1e-14);
        assert_relative_eq!(a.thetaddot_p, 100.0 * 1.01 / 2460.0, max_relative = 1e-14);
        assert_relative_eq!(a.xddot_1, 100.0 / 80.0, max_relative = 1e-14);
        assert_eq!(a.xddot_2, 0.0);
        // Rear tire pulling 200 N: only the rear wheel accelerates (down).
        let a = body
            .outputs(
                &at_rest,
                &PitchPlaneInputs {
                    f_t2: 200.0,
                    ..Default::default()
                },
            )
            .unwrap();
        assert_eq!((a.xddot_s, a.thetaddot_p, a.xddot_1), (0.0, 0.0, 0.0));
        assert_relative_eq!(a.xddot_2, -200.0 / 71.0, max_relative = 1e-14);
        // Built-in spring: rear deflection z_2 = 0.01 (body rear up 0.01) gives tension k_s2 z_2.
        let s = PitchPlaneState {
            x_s: 0.01 * 1.01 / 2.813,
            theta_p: 0.01 / 2.813,
            ..Default::default()
        };
        let o = body.outputs(&s, &PitchPlaneInputs::default()).unwrap();
        assert_relative_eq!(o.z_1, 0.0, epsilon = 1e-16);
        assert_relative_eq!(o.z_2, 0.01, max_relative = 1e-14);
        assert_relative_eq!(o.xddot_2, 355.0 / 71.0, max_relative = 1e-13);
        assert_relative_eq!(o.thetaddot_p, -355.0 * 1.803 / 2460.0, max_relative = 1e-13);
    }

    /// With `I_s = m_s l_f l_r` (dynamic index 1) the axles decouple: the sprung mass acts as
    /// `m_f = m_s l_r / L` over the front axle, and a front-only zero-momentum mode oscillates at
    /// `omega_1^2 = k_s1 (1/m_f + 1/m_u1)` while the rear sprung point and rear wheel stay still.
    #[test]
    fn pitch_plane_decoupled_corner_frequency() {
        let mut p = PitchPlaneParams::default();
        p.I_s = p.m_s * p.l_f * p.l_r;
        let L = p.l_f + p.l_r;
        let m_f = p.m_s * p.l_r / L;
        let omega_1 = (p.k_s1 * (1.0 / m_f + 1.0 / p.m_u1)).sqrt();
        let (a, b) = (0.03 * p.m_u1 / (m_f + p.m_u1), -0.03 * m_f / (m_f + p.m_u1)); // front point, wheel
        let mut s = PitchPlaneState {
            x_s: a * p.l_r / L,
            theta_p: -a / L,
            x_1: b,
            ..Default::default()
        };
        let mut body = PitchPlaneBody::new(p).unwrap();
        let zero = PitchPlaneInputs::default();
        let h = 1e-3;
        for k in 1..=3000 {
            body.step(&mut s, &zero, &zero, h).unwrap();
            let o = body.outputs(&s, &zero).unwrap();
            assert!(
                (o.z_1 - 0.03 * (omega_1 * k as f64 * h).cos()).abs() < 1e-13 * k as f64,
                "k={k}"
            );
            assert!(o.z_2.abs() < 1e-13 * k as f64 && s.x_2.abs() < 1e-13 * k as f64);
        }
    }

    #[test]
    fn pitch_plane_rk4_momentum_and_energy() {
        let p = PitchPlaneParams::default();
        let body = PitchPlaneBody::new(p.clone()).unwrap();
        let mut s = PitchPlaneState {
            x_s: 0.01,
            theta_p: -0.005,
            xdot_1: 0.2,
            ..Default::default()
        };
        let (L, H) = (
            |s: &PitchPlaneState| p.m_s * s.xdot_s + p.m_u1 * s.xdot_1 + p.m_u2 * s.xdot_2,
            // Angular momentum about the cg's nominal station: the wheels sit at -l_f and +l_r.
            |s: &PitchPlaneState| {
                p.I_s * s.thetadot_p - p.l_f * p.m_u1 * s.xdot_1 + p.l_r * p.m_u2 * s.xdot_2
            },
        );
        let energy = |s: &PitchPlaneState| {
            let o = body.outputs(s, &PitchPlaneInputs::default()).unwrap();
            0.5 * (p.m_s * s.xdot_s.powi(2)
                + p.I_s * s.thetadot_p.powi(2)
                + p.m_u1 * s.xdot_1.powi(2)
                + p.m_u2 * s.xdot_2.powi(2))
                + 0.5 * (p.k_s1 * o.z_1.powi(2) + p.k_s2 * o.z_2.powi(2))
        };
        let (L0, H0, E0) = (L(&s), H(&s), energy(&s));
        let i = PitchPlaneInputs {
            f_s1: 300.0,
            f_s2: -200.0,
            f_t1: 500.0,
            f_t2: 100.0,
        };
        let r = PitchPlaneInputs {
            f_s1: -900.0,
            f_s2: 400.0,
            f_t1: -1000.0,
            f_t2: 700.0,
        };
        let at = |t: f64| PitchPlaneInputs {
            f_s1: i.f_s1 + r.f_s1 * t,
            f_s2: i.f_s2 + r.f_s2 * t,
            f_t1: i.f_t1 + r.f_t1 * t,
            f_t2: i.f_t2 + r.f_t2 * t,
        };
        let (h, n) = (1e-3, 1000);
        let reference = rk4(s.to_vector(), h * n as f64, 20 * n, |x, t| {
            let st = PitchPlaneState::from_vector(x);
            let a = PitchPlane::evaluate(&p, &st, &at(t));
            SVector::from([
                x[4],
                x[5],
                x[6],
                x[7],
                a.xddot_s,
                a.thetaddot_p,
                a.xddot_1,
                a.xddot_2,
            ])
        });
        let power = |s: &PitchPlaneState, t: f64| {
            let (f, o) = (
                at(t),
                body.outputs(s, &PitchPlaneInputs::default()).unwrap(),
            );
            -f.f_s1 * o.zdot_1 - f.f_s2 * o.zdot_2 - f.f_t1 * s.xdot_1 - f.f_t2 * s.xdot_2
        };
        let mut samples = vec![power(&s, 0.0)];
        let mut stepper = body.clone();
        for k in 0..n {
            let t = k as f64 * h;
            stepper.step(&mut s, &at(t), &r, h).unwrap();
            samples.push(power(&s, t + h));
        }
        let T_end = h * n as f64;
        for (got, want) in s.to_vector().iter().zip(reference.iter()) {
            assert_relative_eq!(*got, *want, epsilon = 1e-11, max_relative = 1e-9);
        }
        let impulse = |f0: f64, f1: f64| f0 * T_end + 0.5 * f1 * T_end * T_end;
        assert_relative_eq!(
            L(&s) - L0,
            -impulse(i.f_t1, r.f_t1) - impulse(i.f_t2, r.f_t2),
            max_relative = 1e-10
        );
        assert_relative_eq!(
            H(&s) - H0,
            p.l_f * impulse(i.f_t1, r.f_t1) - p.l_r * impulse(i.f_t2, r.f_t2),
            max_relative = 1e-10
        );
        assert_relative_eq!(energy(&s) - E0, simpson(&samples, h), max_relative = 1e-8);
    }

    #[test]
    fn pitch_plane_validation() {
        let e = PitchPlaneParams {
            l_f: 1.0,
            l_r: -1.0,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.0.starts_with("l_f + l_r"), "{e}");
        let e = PitchPlaneParams {
            I_s: 0.0,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.0.starts_with("I_s = 0"), "{e}");
        assert!(
            PitchPlaneBody::new(PitchPlaneParams {
                m_u2: f64::NAN,
                ..Default::default()
            })
            .is_err()
        );
    }
}
