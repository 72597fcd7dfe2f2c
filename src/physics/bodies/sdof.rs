//! Base-excited SDOF isolator of chapters 2-4: (2.1)-(2.3), (3.1)-(3.3), (4.1); Table 3.1.
#![allow(non_snake_case)]

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::super::error::{PResult, require_non_negative, require_positive};
use super::{ExactBody, LinearPhysics, ToVector, state_vector};

crate::params! {
    /// Parameters of the base-excited SDOF isolator. Defaults: Table 3.1.
    pub struct SdofParams {
        m: f64 = 65.0, "kg", "Isolated mass (Table 3.1; Table 4.1 uses 365 kg)", min = crate::params::POSITIVE;
        k: f64 = 4000.0, "N/m", "Linear spring (2.2, 3.2; Table 3.1; Table 4.1 uses 18730 N/m)", min = 0.0;
        c: f64 = 0.0, "N.s/m", "Linear viscous damper (2.2); 0 for Table 3.1, whose damping is the damper element force", min = 0.0;
    }
}

impl SdofParams {
    /// `m > 0`, `k >= 0`, `c >= 0`, all finite.
    pub fn validate(&self) -> PResult<()> {
        require_positive("m", self.m)?;
        require_non_negative("k", self.k)?;
        require_non_negative("c", self.c)
    }
}

/// State of the SDOF isolator: absolute displacement and velocity of the mass (from equilibrium).
///
/// The thesis' state (2.8)-(2.9) is `(z, xdot)` with the base velocity as input; the absolute
/// `(x, xdot)` used here needs no base acceleration and lets a base velocity jump act through the
/// spring and damper as it physically does. The base enters through `x_1` and `xdot_1`, which the
/// FMI layer should keep consistent (rate of `x_1` = `xdot_1`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SdofState {
    /// `x` (m)
    pub x: f64,
    /// `xdot` (m/s)
    pub xdot: f64,
}

state_vector!(SdofState, 2; x, xdot);

crate::signals! {
    /// Inputs of the SDOF isolator (also used for their rates `d/dt` over a step): the element
    /// forces between mass and base (e.g. the damper force `f_ds` of (3.1)/(4.1) or the active
    /// force `f_ca` of (2.1)) and the base motion.
    pub struct SdofInputs, list sdof_inputs {
        f_1: "N", "Element force between mass and base, positive in tension (pulls the mass down), e.g. the damper force f_ds (3.1, 4.1) or the actuator force f_ca (2.1)";
        f_2: "N", "Second element force between mass and base, positive in tension (2.1, 3.1)";
        f_3: "N", "Third element force between mass and base, positive in tension (2.1, 3.1)";
        x_1: "m", "Base displacement from static equilibrium, up positive (2.3)";
        xdot_1: "m/s", "Base velocity (keep it consistent with the rate of x_1)";
        xddot_1: "m/s2", "Base acceleration, used only for the output zddot";
    }
}

/// Input vector of the state-space model (`xddot_1` enters only the output `zddot`).
impl ToVector<5> for SdofInputs {
    #[inline]
    fn to_vector(self) -> SVector<f64, 5> {
        SVector::from([self.x_1, self.xdot_1, self.f_1, self.f_2, self.f_3])
    }
}

crate::signals! {
    /// Outputs of the SDOF isolator.
    pub struct SdofOutputs, list sdof_outputs {
        x: "m", "Displacement of the mass from static equilibrium, up positive (2.1)";
        xdot: "m/s", "Velocity of the mass";
        xddot: "m/s2", "Acceleration of the mass, -(k z + c zdot + f_1 + f_2 + f_3) / m (2.1, 3.1, 4.1)", depends(f_1, f_2, f_3, x_1, xdot_1), init(m, k, c);
        z: "m", "Relative displacement z = x - x_1, extension positive (2.3)", depends(x_1);
        zdot: "m/s", "Relative velocity zdot = xdot - xdot_1 (2.3)", depends(xdot_1);
        zddot: "m/s2", "Relative acceleration zddot = xddot - xddot_1", depends(f_1, f_2, f_3, x_1, xdot_1, xddot_1), init(m, k, c);
    }
}

/// The physics of the SDOF isolator `m xddot + k z + c zdot + f_1 + f_2 + f_3 = 0`,
/// `z = x - x_1` (2.1-2.3, 3.1-3.3, 4.1): the body is [`SdofBody`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sdof;

/// The SDOF isolator, stepped exactly.
pub type SdofBody = ExactBody<Sdof, 2, 5>;

impl LinearPhysics<2, 5> for Sdof {
    const NAME: &'static str = "SdofBody";
    /// `xddot_1` does not enter the step, so a non-finite value of it would not show in the
    /// result: the inputs are checked up front, unlike the other bodies.
    const CHECK_INPUTS_BEFORE_STEP: bool = true;
    type Params = SdofParams;
    type State = SdofState;
    type Inputs = SdofInputs;
    type Outputs = SdofOutputs;

    fn validate(p: &SdofParams) -> PResult<()> {
        p.validate()
    }

    fn inputs_of(u: &SVector<f64, 5>) -> SdofInputs {
        SdofInputs {
            x_1: u[0],
            xdot_1: u[1],
            xddot_1: 0.0,
            f_1: u[2],
            f_2: u[3],
            f_3: u[4],
        }
    }

    /// (2.1)/(3.1) with (2.2)/(3.2): `xddot = -(k z + c zdot + f_1 + f_2 + f_3) / m`.
    fn evaluate(p: &SdofParams, s: &SdofState, i: &SdofInputs) -> SdofOutputs {
        let z = s.x - i.x_1;
        let zdot = s.xdot - i.xdot_1;
        let xddot = -(p.k * z + p.c * zdot + i.f_1 + i.f_2 + i.f_3) / p.m;
        SdofOutputs {
            x: s.x,
            xdot: s.xdot,
            xddot,
            z,
            zdot,
            zddot: xddot - i.xddot_1,
        }
    }

    /// The state's time derivative `(xdot, xddot)`.
    fn rate(p: &SdofParams, s: &SdofState, i: &SdofInputs) -> SdofState {
        SdofState {
            x: s.xdot,
            xdot: Self::evaluate(p, s, i).xddot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::bodies::RigidBody;
    use crate::physics::bodies::test_support::{rk4, simpson};
    use approx::assert_relative_eq;

    #[test]
    fn sdof_newton_at_t0_by_hand() {
        let body = SdofBody::new(SdofParams {
            m: 65.0,
            k: 4000.0,
            c: 150.0,
        })
        .unwrap();
        let s = SdofState { x: 0.01, xdot: 0.2 };
        let i = SdofInputs {
            x_1: 0.003,
            xdot_1: -0.1,
            xddot_1: 2.0,
            f_1: 10.0,
            f_2: -5.0,
            f_3: 2.5,
        };
        // k z = 4000 * 0.007 = 28, c zdot = 150 * 0.3 = 45, sum f = 7.5: xddot = -80.5 / 65.
        let o = body.outputs(&s, &i).unwrap();
        assert_relative_eq!(o.xddot, -80.5 / 65.0, max_relative = 1e-14);
        assert_relative_eq!(o.zddot, -80.5 / 65.0 - 2.0, max_relative = 1e-14);
        assert_relative_eq!(o.z, 0.007, max_relative = 1e-12);
        assert_relative_eq!(o.zdot, 0.3, max_relative = 1e-12);
    }

    /// Zero-crossing period over 20 cycles vs `2 pi / omega_d`, `omega_d = omega_n sqrt(1 - zeta^2)`.
    #[test]
    fn sdof_free_vibration_period() {
        for zeta in [0.0, 0.1] {
            let p = SdofParams {
                c: zeta * 2.0 * (65.0_f64 * 4000.0).sqrt(),
                ..SdofParams::default()
            };
            let omega_n = (p.k / p.m).sqrt();
            let omega_d = omega_n * (1.0 - zeta * zeta).sqrt();
            let mut body = SdofBody::new(p).unwrap();
            let mut s = SdofState { x: 0.05, xdot: 0.0 };
            let (h, zero) = (1e-3, SdofInputs::default());
            let mut crossings = Vec::new();
            let mut t = 0.0;
            while crossings.len() < 41 {
                let before = s;
                body.step(&mut s, &zero, &zero, h).unwrap();
                if before.x.signum() != s.x.signum() && s.x != 0.0 {
                    // Newton refinement of the crossing with the exact stepper (cubic Hermite start).
                    let mut dt = -before.x / before.xdot;
                    for _ in 0..3 {
                        let mut probe = before;
                        body.step(&mut probe, &zero, &zero, dt).unwrap();
                        dt -= probe.x / probe.xdot;
                    }
                    crossings.push(t + dt);
                }
                t += h;
            }
            let period = (crossings[40] - crossings[0]) / 20.0;
            assert_relative_eq!(
                period,
                2.0 * std::f64::consts::PI / omega_d,
                max_relative = 1e-10
            );
        }
    }

    #[test]
    fn sdof_exact_step_matches_rk4_for_piecewise_linear_inputs() {
        let mut body = SdofBody::new(SdofParams {
            c: 300.0,
            ..SdofParams::default()
        })
        .unwrap();
        let p = body.params().clone();
        let mut s = SdofState {
            x: 0.01,
            xdot: -0.05,
        };
        let h = 0.05;
        for k in 0..10 {
            let kf = k as f64;
            let i = SdofInputs {
                x_1: 0.01 * kf.sin(),
                xdot_1: 0.02 * kf.cos(),
                xddot_1: 0.0,
                f_1: 20.0 * kf,
                f_2: -3.0,
                f_3: 1.0,
            };
            let r = SdofInputs {
                x_1: 0.1,
                xdot_1: -0.3,
                xddot_1: 0.0,
                f_1: 200.0 * (-1.0f64).powi(k),
                f_2: 50.0,
                f_3: 0.0,
            };
            let reference = rk4(SVector::from([s.x, s.xdot]), h, 400, |x, t| {
                let st = SdofState {
                    x: x[0],
                    xdot: x[1],
                };
                let it = SdofInputs {
                    x_1: i.x_1 + r.x_1 * t,
                    xdot_1: i.xdot_1 + r.xdot_1 * t,
                    xddot_1: 0.0,
                    f_1: i.f_1 + r.f_1 * t,
                    f_2: i.f_2 + r.f_2 * t,
                    f_3: i.f_3 + r.f_3 * t,
                };
                SVector::from([x[1], Sdof::evaluate(&p, &st, &it).xddot])
            });
            body.step(&mut s, &i, &r, h).unwrap();
            assert_relative_eq!(s.x, reference[0], epsilon = 1e-13, max_relative = 1e-10);
            assert_relative_eq!(s.xdot, reference[1], epsilon = 1e-12, max_relative = 1e-10);
        }
    }

    /// k = c = 0: momentum change equals the impulse `-int (f_1 + f_2 + f_3) dt` (trapezoid exact).
    /// k > 0, c = 0, fixed base: energy change equals the work `-int f zdot dt`.
    #[test]
    fn sdof_momentum_and_energy_balance() {
        let mut free = SdofBody::new(SdofParams {
            k: 0.0,
            ..SdofParams::default()
        })
        .unwrap();
        let mut s = SdofState::default();
        let (i, r) = (
            SdofInputs {
                f_1: 30.0,
                f_2: -10.0,
                ..Default::default()
            },
            SdofInputs {
                f_1: -40.0,
                f_3: 25.0,
                ..Default::default()
            },
        );
        free.step(&mut s, &i, &r, 0.7).unwrap();
        let impulse = -(20.0 * 0.7 + 0.5 * (-15.0) * 0.49);
        assert_relative_eq!(65.0 * s.xdot, impulse, max_relative = 1e-12);

        let mut body = SdofBody::new(SdofParams::default()).unwrap();
        let (m, k) = (65.0, 4000.0);
        let energy = |s: &SdofState| 0.5 * m * s.xdot * s.xdot + 0.5 * k * s.x * s.x;
        let mut s = SdofState { x: 0.02, xdot: 0.1 };
        let e0 = energy(&s);
        let (dt, n) = (1e-3, 2000);
        // Continuous triangle wave with corners every 0.25 s = 250 steps (an even number, so each
        // Simpson panel lies on one linear piece); the rate changes sign at each corner.
        let force = |t: f64| {
            let phase = (t / 0.25).floor();
            let slope = if phase as i64 % 2 == 0 { 400.0 } else { -400.0 };
            let start = if phase as i64 % 2 == 0 { -50.0 } else { 50.0 };
            start + slope * (t - 0.25 * phase)
        };
        let mut power = vec![-force(0.0) * s.xdot];
        for j in 0..n {
            let t = j as f64 * dt;
            let slope = if (j / 250) % 2 == 0 { 400.0 } else { -400.0 };
            let (i, r) = (
                SdofInputs {
                    f_1: force(t),
                    ..Default::default()
                },
                SdofInputs {
                    f_1: slope,
                    ..Default::default()
                },
            );
            body.step(&mut s, &i, &r, dt).unwrap();
            power.push(-force(t + dt) * s.xdot);
        }
        let work = simpson(&power, dt);
        assert_relative_eq!(energy(&s) - e0, work, max_relative = 1e-8);
    }

    #[test]
    fn sdof_validation_and_bad_input() {
        for (p, name) in [
            (
                SdofParams {
                    m: 0.0,
                    ..Default::default()
                },
                "m =",
            ),
            (
                SdofParams {
                    k: -1.0,
                    ..Default::default()
                },
                "k =",
            ),
            (
                SdofParams {
                    c: f64::NAN,
                    ..Default::default()
                },
                "c =",
            ),
        ] {
            let e = p.validate().unwrap_err();
            assert!(e.0.starts_with(name), "{e}");
            assert!(SdofBody::new(p).is_err());
        }
        let mut body = SdofBody::new(SdofParams::default()).unwrap();
        let mut s = SdofState { x: 0.1, xdot: 0.0 };
        let bad = SdofInputs {
            f_2: f64::INFINITY,
            ..Default::default()
        };
        assert!(
            body.step(&mut s, &bad, &SdofInputs::default(), 0.01)
                .unwrap_err()
                .0
                .starts_with("f_2")
        );
        assert!(
            body.step(&mut s, &SdofInputs::default(), &bad, 0.01)
                .unwrap_err()
                .0
                .starts_with("d(f_2)/dt")
        );
        let zero = SdofInputs::default();
        for h in [0.0, -1.0, f64::NAN, 1e300] {
            // 1e300 s must be refused before nalgebra's expm, which would loop forever on it.
            let e = body.step(&mut s, &zero, &zero, h).unwrap_err();
            assert!(e.0.starts_with("h"), "{e}");
        }
        assert!(body.outputs(&s, &bad).is_err());
        assert_eq!(s, SdofState { x: 0.1, xdot: 0.0 });
    }
}
