//! Tests of the roll-plane vehicle: closed forms, conservation laws and an RK4 reference.

use super::*;
use crate::physics::bodies::test_support::{rk4, simpson};
use approx::assert_relative_eq;

fn no_turn() -> RollPlaneParams {
    RollPlaneParams {
        a_lat: 0.0,
        ..Default::default()
    }
}

/// Without a maneuver the step runs on the 8 mechanical states; it must give the numbers of
/// the 10-state system (whose maneuver rows and columns only add zeros) up to the rounding
/// of the two matrix exponentials.
#[test]
fn the_mechanical_step_is_the_full_step_without_a_maneuver() {
    let params = RollPlaneParams {
        l_r: 0.7, // asymmetric: bounce and roll coupled
        l_wr: 1.1,
        ..no_turn()
    };
    let mut body = RollPlaneBody::new(params).unwrap();
    let (mut state, h) = (RollPlaneState::default(), 1e-3);
    for k in 0..400 {
        let t = k as f64 * h;
        let inputs = RollPlaneInputs {
            f_l: 300.0 * (7.0 * t).sin(),
            f_r: -120.0 * (3.0 * t).cos(),
            f_tl: 50.0 * (11.0 * t).sin(),
            f_tr: 80.0,
            a_lat_in: 0.4 * (2.0 * t).sin(),
        };
        let rates = RollPlaneInputs {
            f_l: 2100.0 * (7.0 * t).cos(),
            f_r: 360.0 * (3.0 * t).sin(),
            f_tl: 550.0 * (11.0 * t).cos(),
            f_tr: 0.0,
            a_lat_in: 0.8 * (2.0 * t).cos(),
        };
        let full = body
            .stepper
            .advance(
                &state.to_vector(),
                &inputs.to_vector(0.0),
                &rates.to_vector(0.0),
                h,
            )
            .unwrap();
        body.step_at(&mut state, t, &inputs, &rates, h).unwrap();
        let scale = full.amax();
        for (a, b) in state.to_vector().iter().zip(full.iter()) {
            assert!((a - b).abs() <= 1e-13 * scale, "step {k}: {a} vs {b}");
        }
        state = RollPlaneState::from_vector(&full); // compare single steps
    }
    assert!(
        state.phi_s.abs() > 1e-4 && state.x_s.abs() > 1e-5,
        "{state:?}"
    );
}

#[test]
fn roll_plane_newton_at_t0_by_hand() {
    let body = RollPlaneBody::new(no_turn()).unwrap();
    let at_rest = RollPlaneState::default();
    // Left strut pulling 100 N (at -0.6 m): body down and rolling + (left side down), axle up.
    let a = body
        .outputs(
            &at_rest,
            &RollPlaneInputs {
                f_l: 100.0,
                ..Default::default()
            },
        )
        .unwrap();
    assert_relative_eq!(a.xddot_s, -100.0 / 1460.0, max_relative = 1e-14);
    assert_relative_eq!(a.phiddot_s, 100.0 * 0.6 / 2020.0, max_relative = 1e-14);
    assert_relative_eq!(a.xddot_u, 100.0 / 120.0, max_relative = 1e-14);
    assert_relative_eq!(a.phiddot_u, -100.0 * 0.6 / 140.0, max_relative = 1e-14);
    // Right tire pulling 300 N (at +1.25 m): axle down and rolling -.
    let a = body
        .outputs(
            &at_rest,
            &RollPlaneInputs {
                f_tr: 300.0,
                ..Default::default()
            },
        )
        .unwrap();
    assert_relative_eq!(a.xddot_u, -300.0 / 120.0, max_relative = 1e-14);
    assert_relative_eq!(a.phiddot_u, -300.0 * 1.25 / 140.0, max_relative = 1e-14);
    assert_eq!((a.xddot_s, a.phiddot_s), (0.0, 0.0));
    // Lateral acceleration 1 m/s^2 and roll 0.01 rad: T = 1460 * 1.4 * (1 + 9.81 * 0.01).
    let s = RollPlaneState {
        phi_s: 0.01,
        ..Default::default()
    };
    let o = body
        .outputs(
            &s,
            &RollPlaneInputs {
                a_lat_in: 1.0,
                ..Default::default()
            },
        )
        .unwrap();
    assert_relative_eq!(o.T_sphi, 1460.0 * 1.4 * 1.0981, max_relative = 1e-14);
    assert_relative_eq!(
        o.phiddot_s,
        1460.0 * 1.4 * 1.0981 / 2020.0,
        max_relative = 1e-14
    );
    // Deflections (6.10) and contact points (6.11).
    let s = RollPlaneState {
        x_s: 0.01,
        x_u: 0.002,
        phi_s: 0.02,
        phi_u: -0.004,
        ..Default::default()
    };
    let o = body.outputs(&s, &RollPlaneInputs::default()).unwrap();
    assert_relative_eq!(
        o.z_l,
        (0.01 - 0.6 * 0.02) - (0.002 + 0.6 * 0.004),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        o.z_r,
        (0.01 + 0.6 * 0.02) - (0.002 - 0.6 * 0.004),
        max_relative = 1e-14
    );
    assert_relative_eq!(o.x_tl, 0.002 + 1.25 * 0.004, max_relative = 1e-14);
    assert_relative_eq!(o.x_tr, 0.002 - 1.25 * 0.004, max_relative = 1e-14);
}

/// Opposite strut forces roll without bounce; equal strut forces bounce without roll (l_l = l_r).
#[test]
fn roll_plane_pure_roll_and_pure_bounce() {
    let mut body = RollPlaneBody::new(RollPlaneParams {
        a_lat: 0.0,
        ..Default::default()
    })
    .unwrap();
    for (f_l, f_r, expect_roll) in [(500.0, -500.0, true), (500.0, 500.0, false)] {
        let (mut s, mut t) = (RollPlaneState::default(), 0.0);
        let i = RollPlaneInputs {
            f_l,
            f_r,
            f_tl: 0.2 * f_l,
            f_tr: 0.2 * f_r,
            a_lat_in: 0.0,
        };
        let r = RollPlaneInputs {
            f_l: -f_l,
            f_r: -f_r,
            ..Default::default()
        };
        let a = body.outputs(&s, &i).unwrap();
        for _ in 0..200 {
            body.step_at(&mut s, t, &i, &r, 5e-3).unwrap();
            t += 5e-3;
        }
        let (roll, bounce) = (s.phi_s.abs() + s.phi_u.abs(), s.x_s.abs() + s.x_u.abs());
        if expect_roll {
            assert!(a.xddot_s == 0.0 && a.xddot_u == 0.0 && a.phiddot_s != 0.0);
            assert!(
                roll > 1e-3 && bounce < 1e-14 * roll,
                "roll {roll}, bounce {bounce}"
            );
        } else {
            assert!(a.phiddot_s == 0.0 && a.phiddot_u == 0.0 && a.xddot_s != 0.0);
            assert!(
                bounce > 1e-3 && roll < 1e-14 * bounce,
                "roll {roll}, bounce {bounce}"
            );
        }
    }
}

/// Without strut forces (no built-in springs), (6.136) makes the sprung roll unstable:
/// `phi_s = phi_0 cosh(sqrt(m_1 g h_2 / I_1) t)`.
#[test]
fn roll_plane_gravity_roll_divergence_closed_form() {
    let p = no_turn();
    let rate = (p.m_1 * p.g * p.h_2 / p.I_1).sqrt();
    let mut body = RollPlaneBody::new(p).unwrap();
    let mut s = RollPlaneState {
        phi_s: 1e-3,
        ..Default::default()
    };
    let zero = RollPlaneInputs::default();
    for k in 1..=400 {
        body.step_at(&mut s, 0.0, &zero, &zero, 5e-3).unwrap();
        assert_relative_eq!(
            s.phi_s,
            1e-3 * (rate * k as f64 * 5e-3).cosh(),
            max_relative = 1e-12
        );
    }
    assert_eq!((s.x_s, s.x_u, s.phi_u), (0.0, 0.0, 0.0));
}

#[test]
fn roll_plane_zero_inputs_stay_at_rest() {
    let mut body = RollPlaneBody::new(no_turn()).unwrap();
    let mut s = RollPlaneState::default();
    for k in 0..1000 {
        body.step_at(
            &mut s,
            k as f64 * 1e-3,
            &RollPlaneInputs::default(),
            &RollPlaneInputs::default(),
            1e-3,
        )
        .unwrap();
    }
    assert_eq!(s, RollPlaneState::default());
}

/// The maneuver state follows the closed form (3.38) also across a split step at `t_turn`; the
/// angular momentum `I_1 phidot_s + I_2 phidot_u` gains exactly `int T dt` (g = 0, no forces).
#[test]
fn roll_plane_maneuver_exact_and_angular_impulse() {
    let p = RollPlaneParams {
        a_lat: 1.0,
        t_turn: 0.1234,
        t_rise: 0.4,
        g: 0.0,
        ..Default::default()
    };
    let lambda = p.maneuver_rate();
    assert_relative_eq!(rounded_step(lambda, p.t_rise), 0.99, max_relative = 1e-14);
    let mut body = RollPlaneBody::new(p.clone()).unwrap();
    let (mut s, h) = (RollPlaneState::default(), 0.01);
    let zero = RollPlaneInputs::default();
    for k in 0..150 {
        let t = k as f64 * h;
        body.step_at(&mut s, t, &zero, &zero, h).unwrap();
        assert_relative_eq!(
            s.a_man,
            p.maneuver_lateral_acceleration(t + h),
            epsilon = 1e-14,
            max_relative = 1e-12
        );
    }
    let tau = 1.5 - p.t_turn;
    let integral_a = p.a_lat
        * (tau - 2.0 / lambda * (1.0 - (-lambda * tau).exp()) + tau * (-lambda * tau).exp());
    let H = p.I_1 * s.phidot_s + p.I_2 * s.phidot_u;
    assert_relative_eq!(H, p.m_1 * p.h_2 * integral_a, max_relative = 1e-11);
}

/// Exact steps with forces, external lateral input and maneuver (split at t_turn) vs RK4 driven
/// by the closed-form maneuver; linear momentum balance and energy balance (g = 0).
#[test]
fn roll_plane_rk4_momentum_and_energy() {
    let p = RollPlaneParams {
        l_r: 0.7,
        l_wr: 1.3,
        g: 0.0,
        a_lat: 0.8,
        t_turn: 0.2555,
        t_rise: 0.3,
        ..Default::default()
    };
    let body = RollPlaneBody::new(p.clone()).unwrap();
    let i = RollPlaneInputs {
        f_l: 400.0,
        f_r: -150.0,
        f_tl: 100.0,
        f_tr: 250.0,
        a_lat_in: 0.2,
    };
    let r = RollPlaneInputs {
        f_l: -600.0,
        f_r: 900.0,
        f_tl: -300.0,
        f_tr: 100.0,
        a_lat_in: -0.4,
    };
    let at = |t: f64| RollPlaneInputs {
        f_l: i.f_l + r.f_l * t,
        f_r: i.f_r + r.f_r * t,
        f_tl: i.f_tl + r.f_tl * t,
        f_tr: i.f_tr + r.f_tr * t,
        a_lat_in: i.a_lat_in + r.a_lat_in * t,
    };
    let (h, n) = (1e-3, 1000);
    let mut s = RollPlaneState {
        x_s: 0.01,
        phi_u: 0.002,
        phidot_s: 0.01,
        ..Default::default()
    };
    let reference = rk4(
        SVector::<f64, 8>::from_iterator(s.to_vector().iter().copied().take(8)),
        h * n as f64,
        20 * n,
        |x, t| {
            let mut st = RollPlaneState::default();
            (
                st.x_s,
                st.x_u,
                st.phi_s,
                st.phi_u,
                st.xdot_s,
                st.xdot_u,
                st.phidot_s,
                st.phidot_u,
            ) = (x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
            st.a_man = p.maneuver_lateral_acceleration(t);
            let a = RollPlaneBody::evaluate(&p, &st, &at(t));
            SVector::from([
                x[4],
                x[5],
                x[6],
                x[7],
                a.xddot_s,
                a.xddot_u,
                a.phiddot_s,
                a.phiddot_u,
            ])
        },
    );
    let momentum = |s: &RollPlaneState| p.m_1 * s.xdot_s + p.m_2 * s.xdot_u;
    let kinetic = |s: &RollPlaneState| {
        0.5 * (p.m_1 * s.xdot_s.powi(2)
            + p.m_2 * s.xdot_u.powi(2)
            + p.I_1 * s.phidot_s.powi(2)
            + p.I_2 * s.phidot_u.powi(2))
    };
    let power = |s: &RollPlaneState, t: f64| {
        let f = at(t);
        let o = body.outputs(s, &f).unwrap();
        -f.f_l * o.zdot_l - f.f_r * o.zdot_r - f.f_tl * o.xdot_tl - f.f_tr * o.xdot_tr
            + o.T_sphi * s.phidot_s
    };
    let (P0, E0) = (momentum(&s), kinetic(&s));
    let mut samples = vec![power(&s, 0.0)];
    let mut stepper = body.clone();
    for k in 0..n {
        let t = k as f64 * h;
        stepper.step_at(&mut s, t, &at(t), &r, h).unwrap();
        samples.push(power(&s, t + h));
    }
    for (got, want) in s.to_vector().iter().zip(reference.iter()) {
        assert_relative_eq!(*got, *want, epsilon = 1e-11, max_relative = 1e-9);
    }
    let T_end = h * n as f64;
    let tire_impulse = (i.f_tl + i.f_tr) * T_end + 0.5 * (r.f_tl + r.f_tr) * T_end * T_end;
    assert_relative_eq!(momentum(&s) - P0, -tire_impulse, max_relative = 1e-10);
    // The maneuver's rate jumps in slope at t_turn = 0.2555 (C1): Simpson error stays small.
    assert_relative_eq!(kinetic(&s) - E0, simpson(&samples, h), max_relative = 1e-7);
}

/// Saving and restoring the state reproduces a run bit-exactly (also across the split step).
#[test]
fn roll_plane_state_restore_is_bit_exact() {
    let mut body = RollPlaneBody::new(RollPlaneParams {
        a_lat: 0.5,
        t_turn: 0.0125,
        ..Default::default()
    })
    .unwrap();
    let i = RollPlaneInputs {
        f_l: 10.0,
        f_r: -3.0,
        f_tl: 1.0,
        f_tr: 2.0,
        a_lat_in: 0.1,
    };
    let mut s = RollPlaneState::default();
    body.step_at(&mut s, 0.0, &i, &i, 0.01).unwrap();
    let saved = s;
    let mut first = s;
    for k in 1..5 {
        body.step_at(&mut first, k as f64 * 0.01, &i, &i, 0.01)
            .unwrap();
    }
    let mut again = saved;
    let mut fresh = RollPlaneBody::new(body.params().clone()).unwrap();
    for k in 1..5 {
        fresh
            .step_at(&mut again, k as f64 * 0.01, &i, &i, 0.01)
            .unwrap();
    }
    assert_eq!(first, again);
    assert!(first.a_man > 0.0);
}

#[test]
fn roll_plane_validation() {
    for (p, start) in [
        (
            RollPlaneParams {
                l_l: 0.0,
                l_r: 0.0,
                ..Default::default()
            },
            "l_l + l_r",
        ),
        (
            RollPlaneParams {
                l_wl: -2.0,
                ..Default::default()
            },
            "l_wl + l_wr",
        ),
        (
            RollPlaneParams {
                I_1: -1.0,
                ..Default::default()
            },
            "I_1 = -1",
        ),
        (
            RollPlaneParams {
                m_2: 0.0,
                ..Default::default()
            },
            "m_2 = 0",
        ),
        (
            RollPlaneParams {
                t_rise: 0.0,
                ..Default::default()
            },
            "t_rise = 0",
        ),
        (
            RollPlaneParams {
                h_2: f64::NAN,
                ..Default::default()
            },
            "h_2 = NaN",
        ),
    ] {
        let e = p.validate().unwrap_err();
        assert!(e.0.starts_with(start), "{e}");
        assert!(RollPlaneBody::new(p).is_err());
    }
    let mut body = RollPlaneBody::new(RollPlaneParams::default()).unwrap();
    let mut s = RollPlaneState::default();
    let bad = RollPlaneInputs {
        a_lat_in: f64::NAN,
        ..Default::default()
    };
    assert!(
        body.step_at(&mut s, 0.0, &bad, &RollPlaneInputs::default(), 0.01)
            .unwrap_err()
            .0
            .starts_with("a_lat_in")
    );
    assert!(
        body.step_at(
            &mut s,
            f64::NAN,
            &RollPlaneInputs::default(),
            &RollPlaneInputs::default(),
            0.01
        )
        .is_err()
    );
    // A step so large that e^(A h) overflows (the free roll is unstable) is an error, not inf.
    assert!(
        body.step_at(
            &mut s,
            0.0,
            &RollPlaneInputs::default(),
            &RollPlaneInputs::default(),
            1e6
        )
        .is_err()
    );
    assert_eq!(s, RollPlaneState::default());
}
