//! `PitchPlaneBody`: the in-plane bounce-pitch two-axle vehicle (5.3)-(5.8), Table 5.2.

use super::body_component;
use crate::physics::bodies::{
    self as phys, PitchPlaneInputs, PitchPlaneOutputs, PitchPlaneParams, pitch_plane_inputs,
    pitch_plane_outputs,
};

body_component! {
    /// The in-plane bounce-pitch vehicle (5.3)-(5.8).
    pub type PitchPlaneBody = phys::PitchPlaneBody, vars PitchPlaneBodyVars;
    inputs pitch_plane_inputs;
    outputs pitch_plane_outputs;
    params PitchPlaneParams;
    info "PitchPlaneBody", "Bounce-pitch two-axle vehicle of H. Su (1990), ch. 5: sprung mass with pitch, two wheels, suspension springs; suspension and tire forces as inputs",
        include_str!("../doc/pitch_plane.html"), (0.0, 2.0, 1e-3, 1e-6);
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use crate::model::Model;
    use approx::assert_relative_eq;

    /// The value reference of parameter `name`.
    fn par_vr(name: &str) -> u32 {
        par::<PitchPlaneBody>(name)
    }

    /// (5.3)-(5.6) at t = 0 from equilibrium, by hand.
    #[test]
    fn newton_at_t0() {
        let mut m = PitchPlaneBody::new();
        set(&mut m, vr::f_s1, 100.0);
        set(&mut m, vr::f_s2, -40.0);
        set(&mut m, vr::f_t1, 30.0);
        set(&mut m, vr::f_t2, 20.0);
        init(&mut m).unwrap();
        let r = 1e-14;
        assert_relative_eq!(get(&m, vr::xddot_s), -60.0 / 1460.0, max_relative = r);
        let moment = 100.0 * 1.01 + 40.0 * 1.803;
        assert_relative_eq!(get(&m, vr::thetaddot_p), moment / 2460.0, max_relative = r);
        assert_relative_eq!(
            get(&m, vr::xddot_1),
            (100.0 - 30.0) / 80.0,
            max_relative = r
        );
        assert_relative_eq!(
            get(&m, vr::xddot_2),
            (-40.0 - 20.0) / 71.0,
            max_relative = r
        );
    }

    /// With I_s = m_s l_f l_r the axles decouple: after a front suspension force pulse the front
    /// deflection oscillates at omega_1^2 = k_s1 (1/m_f + 1/m_u1), m_f = m_s l_r / (l_f + l_r),
    /// and the rear stays at rest; energy is constant after the pulse.
    #[test]
    fn decoupled_front_corner_free_vibration() {
        let mut m = PitchPlaneBody::new();
        let p = PitchPlaneParams::default();
        set(&mut m, par_vr("I_s"), p.m_s * p.l_f * p.l_r);
        init(&mut m).unwrap();
        let m_f = p.m_s * p.l_r / (p.l_f + p.l_r);
        let omega_1 = (p.k_s1 * (1.0 / m_f + 1.0 / p.m_u1)).sqrt();
        let (h, zero) = (1e-3, rates::<PitchPlaneBody>(&[]));
        set(&mut m, vr::f_s1, 800.0);
        step(&mut m, 0.0, h, &zero).unwrap();
        set(&mut m, vr::f_s1, 0.0);
        let (z0, zdot0) = (get(&m, vr::z_1), get(&m, vr::zdot_1));
        let energy = |m: &PitchPlaneBody| {
            let sq = |r| get(m, r) * get(m, r);
            0.5 * (p.m_s * sq(vr::xdot_s)
                + p.m_s * p.l_f * p.l_r * sq(vr::thetadot_p)
                + p.m_u1 * sq(vr::xdot_1)
                + p.m_u2 * sq(vr::xdot_2)
                + p.k_s1 * sq(vr::z_1)
                + p.k_s2 * sq(vr::z_2))
        };
        let (e0, amplitude) = (energy(&m), z0.hypot(zdot0 / omega_1));
        for k in 1..3000 {
            step(&mut m, k as f64 * h, h, &zero).unwrap();
            let tau = k as f64 * h;
            let z = z0 * (omega_1 * tau).cos() + zdot0 / omega_1 * (omega_1 * tau).sin();
            assert!((get(&m, vr::z_1) - z).abs() < 1e-10 * amplitude, "{tau}");
            let rear = get(&m, vr::z_2).abs().max(get(&m, vr::x_2).abs());
            assert!(rear < 1e-10 * amplitude, "{tau}: rear moves by {rear}");
        }
        assert_relative_eq!(energy(&m), e0, max_relative = 1e-10);
    }

    /// Vertical momentum changes by the impulse of the (ramped) tire forces only.
    #[test]
    fn momentum_balance_with_ramped_forces() {
        let mut m = PitchPlaneBody::new();
        init(&mut m).unwrap();
        set(&mut m, vr::f_t1, 300.0);
        set(&mut m, vr::f_s2, 100.0);
        let du = rates::<PitchPlaneBody>(&[(vr::f_t2, 500.0), (vr::f_s1, -700.0)]);
        let (h, n) = (2e-3, 400);
        for k in 0..n {
            step(&mut m, k as f64 * h, h, &du).unwrap();
        }
        let t = h * n as f64;
        let momentum =
            1460.0 * get(&m, vr::xdot_s) + 80.0 * get(&m, vr::xdot_1) + 71.0 * get(&m, vr::xdot_2);
        assert_relative_eq!(momentum, -(300.0 * t + 250.0 * t * t), max_relative = 1e-10);
    }

    #[test]
    fn zero_inputs_stay_at_rest_exactly() {
        let mut m = PitchPlaneBody::new();
        init(&mut m).unwrap();
        for k in 0..500 {
            step(&mut m, k as f64 * 1e-2, 1e-2, &rates::<PitchPlaneBody>(&[])).unwrap();
        }
        for var in <PitchPlaneBodyVars as crate::model::VarStore>::vars() {
            if var.causality == crate::model::Causality::Output {
                assert_eq!(get(&m, var.vr), 0.0, "{}", var.name);
            }
        }
    }

    #[test]
    fn output_derivatives_match_central_differences() {
        let mut m = PitchPlaneBody::new();
        set(&mut m, par_vr("c_s1"), 1000.0);
        init(&mut m).unwrap();
        set(&mut m, vr::f_s2, 80.0);
        let du = rates::<PitchPlaneBody>(&[(vr::f_s1, -300.0), (vr::f_t2, 2000.0)]);
        for k in 0..100 {
            step(&mut m, k as f64 * 1e-3, 1e-3, &du).unwrap();
        }
        check_output_derivatives(&m, 0.1 + 1e-5, 1e-5, &du, 1e-6);
    }

    #[test]
    fn bad_parameters_are_named() {
        for (r, x, name) in [
            (par_vr("m_s"), 0.0, "m_s ="),
            (par_vr("I_s"), -1.0, "I_s ="),
            (par_vr("m_u2"), 0.0, "m_u2 ="),
            (par_vr("l_f"), -1.803, "l_f + l_r"),
        ] {
            let mut m = PitchPlaneBody::new();
            set(&mut m, r, x);
            let e = init(&mut m).unwrap_err();
            assert!(e.starts_with(name), "{e}");
        }
    }
}
