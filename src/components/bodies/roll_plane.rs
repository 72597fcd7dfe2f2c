//! `RollPlaneBody`: the roll-plane vehicle with beam axle (6.1)-(6.12) and the steady-turning
//! roll moment (6.133)-(6.136), Table 6.1.

use super::body_component;
use crate::physics::bodies::{
    self as phys, RollPlaneInputs, RollPlaneOutputs, RollPlaneParams, roll_plane_inputs,
    roll_plane_outputs,
};

body_component! {
    /// The roll-plane vehicle (6.1)-(6.12), (6.133)-(6.136).
    pub type RollPlaneBody = phys::RollPlaneBody, vars RollPlaneBodyVars;
    inputs roll_plane_inputs;
    outputs roll_plane_outputs;
    params RollPlaneParams;
    info "RollPlaneBody", "Roll-plane vehicle with beam axle of H. Su (1990), ch. 6, with the steady-turning roll moment; strut and tire forces as inputs",
        include_str!("../doc/roll_plane.html"), (0.0, 4.0, 1e-3, 1e-6);
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use crate::model::Model;
    use approx::assert_relative_eq;

    /// The value reference of parameter `name`.
    fn par_vr(name: &str) -> u32 {
        par::<RollPlaneBody>(name)
    }

    /// (6.1)-(6.4) at t = 0 from equilibrium, by hand (left strut at -0.6 m, tires at +-1.25 m).
    #[test]
    fn newton_at_t0() {
        let mut m = RollPlaneBody::new();
        set(&mut m, vr::f_l, 100.0);
        set(&mut m, vr::f_tr, 50.0);
        set(&mut m, vr::a_lat_in, 0.3);
        init(&mut m).unwrap();
        let r = 1e-14;
        assert_relative_eq!(get(&m, vr::xddot_s), -100.0 / 1460.0, max_relative = r);
        let t_sphi = 1460.0 * 1.4 * 0.3;
        assert_relative_eq!(get(&m, vr::T_sphi), t_sphi, max_relative = r);
        let roll = (100.0 * 0.6 + t_sphi) / 2020.0; // left pulled down: right rises, phi_s > 0
        assert_relative_eq!(get(&m, vr::phiddot_s), roll, max_relative = r);
        assert_relative_eq!(
            get(&m, vr::xddot_u),
            (100.0 - 50.0) / 120.0,
            max_relative = r
        );
        let axle = (-100.0 * 0.6 - 50.0 * 1.25) / 140.0; // left pulled up, right pulled down
        assert_relative_eq!(get(&m, vr::phiddot_u), axle, max_relative = r);
        assert_eq!(get(&m, vr::a_l), 0.3);
    }

    /// Antisymmetric strut forces (a pure roll moment) give no bounce; symmetric strut and tire
    /// forces give no roll; the vertical momentum changes by the tire impulse only.
    #[test]
    fn pure_moment_no_bounce_symmetric_forces_no_roll() {
        let (h, n) = (2e-3, 500);
        let mut m = RollPlaneBody::new();
        init(&mut m).unwrap();
        set(&mut m, vr::f_l, 200.0);
        set(&mut m, vr::f_r, -200.0);
        let du = rates::<RollPlaneBody>(&[(vr::f_l, -50.0), (vr::f_r, 50.0)]);
        for k in 0..n {
            step(&mut m, k as f64 * h, h, &du).unwrap();
            for r in [vr::x_s, vr::xdot_s, vr::xddot_s, vr::x_u, vr::xdot_u] {
                assert_eq!(get(&m, r), 0.0);
            }
        }
        assert!(get(&m, vr::phi_s).abs() > 1e-3);

        let mut m = RollPlaneBody::new();
        init(&mut m).unwrap();
        for r in [vr::f_l, vr::f_r] {
            set(&mut m, r, 150.0);
        }
        let du = rates::<RollPlaneBody>(&[(vr::f_tl, 300.0), (vr::f_tr, 300.0)]);
        for k in 0..n {
            step(&mut m, k as f64 * h, h, &du).unwrap();
            for r in [vr::phi_s, vr::phidot_s, vr::phi_u, vr::phidot_u, vr::z_l] {
                let twin = if r == vr::z_l { get(&m, vr::z_r) } else { 0.0 };
                assert_eq!(get(&m, r), twin);
            }
        }
        let t = h * n as f64;
        let momentum = 1460.0 * get(&m, vr::xdot_s) + 120.0 * get(&m, vr::xdot_u);
        assert_relative_eq!(momentum, -300.0 * t * t, max_relative = 1e-10);
    }

    /// The built-in turn follows the rounded step (3.38) in closed form, and T_sphi is (6.136).
    #[test]
    fn built_in_turn_is_the_rounded_step() {
        let mut m = RollPlaneBody::new();
        set(&mut m, par_vr("a_lat"), 0.5);
        set(&mut m, par_vr("t_turn"), 0.1234);
        init(&mut m).unwrap();
        let p = m.vars().p.clone();
        let h = 1e-2;
        for k in 0..150 {
            step(&mut m, k as f64 * h, h, &rates::<RollPlaneBody>(&[])).unwrap();
            let t = (k + 1) as f64 * h;
            let a_l = p.maneuver_lateral_acceleration(t);
            assert!((get(&m, vr::a_l) - a_l).abs() < 1e-12, "t = {t}");
            let t_sphi = 1460.0 * 1.4 * (a_l + 9.81 * get(&m, vr::phi_s));
            assert_relative_eq!(
                get(&m, vr::T_sphi),
                t_sphi,
                epsilon = 1e-9,
                max_relative = 1e-9
            );
        }
        assert!(get(&m, vr::phi_s) > 0.0);
    }

    #[test]
    fn zero_inputs_stay_at_rest_exactly() {
        let mut m = RollPlaneBody::new();
        init(&mut m).unwrap();
        for k in 0..500 {
            step(&mut m, k as f64 * 1e-2, 1e-2, &rates::<RollPlaneBody>(&[])).unwrap();
        }
        for var in <RollPlaneBodyVars as crate::model::VarStore>::vars() {
            if var.causality == crate::model::Causality::Output {
                assert_eq!(get(&m, var.vr), 0.0, "{}", var.name);
            }
        }
    }

    #[test]
    fn output_derivatives_match_central_differences() {
        let mut m = RollPlaneBody::new();
        set(&mut m, par_vr("a_lat"), 1.0);
        init(&mut m).unwrap();
        set(&mut m, vr::f_l, 80.0);
        let du =
            rates::<RollPlaneBody>(&[(vr::f_r, -300.0), (vr::f_tl, 2000.0), (vr::a_lat_in, 0.5)]);
        for k in 0..100 {
            step(&mut m, k as f64 * 1e-3, 1e-3, &du).unwrap();
        }
        check_output_derivatives(&m, 0.1 + 1e-5, 1e-5, &du, 1e-6);
    }

    #[test]
    fn bad_parameters_are_named() {
        for (r, x, name) in [
            (par_vr("m_1"), 0.0, "m_1 ="),
            (par_vr("I_1"), -1.0, "I_1 ="),
            (par_vr("m_2"), -1.0, "m_2 ="),
            (par_vr("I_2"), 0.0, "I_2 ="),
            (par_vr("l_l"), -0.6, "l_l + l_r"),
            (par_vr("t_rise"), 0.0, "t_rise ="),
        ] {
            let mut m = RollPlaneBody::new();
            set(&mut m, r, x);
            let e = init(&mut m).unwrap_err();
            assert!(e.starts_with(name), "{e}");
        }
    }
}
