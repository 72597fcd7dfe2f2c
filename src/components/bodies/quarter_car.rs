//! `QuarterCarBody`: the quarter vehicle (5.1), (5.2), Table 5.1.

use super::body_component;
use crate::physics::bodies::{
    self as phys, QuarterCarInputs, QuarterCarOutputs, QuarterCarParams, quarter_car_inputs,
    quarter_car_outputs,
};

body_component! {
    /// The quarter vehicle (5.1), (5.2).
    pub type QuarterCarBody = phys::QuarterCarBody, vars QuarterCarBodyVars;
    inputs quarter_car_inputs;
    outputs quarter_car_outputs;
    params QuarterCarParams;
    info "QuarterCarBody", "Quarter vehicle of H. Su (1990), ch. 5: sprung and unsprung mass with suspension spring; suspension and tire forces as inputs",
        include_str!("../doc/quarter_car.html"), (0.0, 2.0, 1e-3, 1e-6);
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use crate::model::Model;
    use approx::assert_relative_eq;

    /// The value reference of parameter `name`.
    fn par_vr(name: &str) -> u32 {
        par::<QuarterCarBody>(name)
    }

    /// (5.1), (5.2) at t = 0 from equilibrium: only the element forces act.
    #[test]
    fn newton_at_t0() {
        let mut m = QuarterCarBody::new();
        set(&mut m, vr::f_s, 120.0);
        set(&mut m, vr::f_t, -300.0);
        init(&mut m).unwrap();
        assert_relative_eq!(get(&m, vr::xddot_s), -120.0 / 240.0, max_relative = 1e-15);
        assert_relative_eq!(get(&m, vr::xddot_u), 420.0 / 36.0, max_relative = 1e-15);
    }

    /// Zero-momentum free vibration from a suspension force pulse: after the pulse the
    /// deflection oscillates at omega^2 = k_s (1/m_s + 1/m_u), with constant total momentum 0
    /// and constant energy.
    #[test]
    fn free_vibration_after_an_internal_force_pulse() {
        let mut m = QuarterCarBody::new();
        init(&mut m).unwrap();
        let p = QuarterCarParams::default();
        let omega = (p.k_s * (1.0 / p.m_s + 1.0 / p.m_u)).sqrt();
        let h = 1e-3;
        set(&mut m, vr::f_s, 500.0);
        step(&mut m, 0.0, h, &rates::<QuarterCarBody>(&[])).unwrap();
        set(&mut m, vr::f_s, 0.0);
        let energy = |m: &QuarterCarBody| {
            let (vs, vu, z) = (get(m, vr::xdot_s), get(m, vr::xdot_u), get(m, vr::z));
            0.5 * (p.m_s * vs * vs + p.m_u * vu * vu + p.k_s * z * z)
        };
        let e0 = energy(&m);
        // With zero momentum, z obeys zddot = -omega^2 z: z(t) = z_0 cos + zdot_0 / omega sin.
        let (z0, zdot0) = (get(&m, vr::z), get(&m, vr::zdot));
        let amplitude = z0.hypot(zdot0 / omega);
        for k in 1..2000 {
            step(&mut m, k as f64 * h, h, &rates::<QuarterCarBody>(&[])).unwrap();
            let tau = k as f64 * h;
            let z = z0 * (omega * tau).cos() + zdot0 / omega * (omega * tau).sin();
            assert!((get(&m, vr::z) - z).abs() < 1e-10 * amplitude, "{tau}");
            let momentum = p.m_s * get(&m, vr::xdot_s) + p.m_u * get(&m, vr::xdot_u);
            assert!(momentum.abs() < 1e-12);
        }
        assert_relative_eq!(energy(&m), e0, max_relative = 1e-10);
    }

    /// The total momentum changes only by the impulse of the (ramped) tire force.
    #[test]
    fn momentum_balance_with_ramped_tire_force() {
        let mut m = QuarterCarBody::new();
        set(&mut m, par_vr("c_s"), 1500.0);
        init(&mut m).unwrap();
        set(&mut m, vr::f_t, 100.0);
        set(&mut m, vr::f_s, -60.0);
        let du = rates::<QuarterCarBody>(&[(vr::f_t, -400.0), (vr::f_s, 900.0)]);
        let (h, n) = (2e-3, 500);
        for k in 0..n {
            step(&mut m, k as f64 * h, h, &du).unwrap();
        }
        let t = h * n as f64;
        let momentum = 240.0 * get(&m, vr::xdot_s) + 36.0 * get(&m, vr::xdot_u);
        assert_relative_eq!(momentum, -(100.0 * t - 200.0 * t * t), max_relative = 1e-10);
    }

    #[test]
    fn zero_inputs_stay_at_rest_exactly() {
        let mut m = QuarterCarBody::new();
        set(&mut m, par_vr("c_s"), 1000.0);
        init(&mut m).unwrap();
        for k in 0..1000 {
            step(&mut m, k as f64 * 1e-2, 1e-2, &rates::<QuarterCarBody>(&[])).unwrap();
        }
        for r in [
            vr::x_s,
            vr::xdot_s,
            vr::xddot_s,
            vr::x_u,
            vr::xdot_u,
            vr::xddot_u,
            vr::z,
        ] {
            assert_eq!(get(&m, r), 0.0);
        }
    }

    #[test]
    fn output_derivatives_match_central_differences() {
        let mut m = QuarterCarBody::new();
        set(&mut m, par_vr("c_s"), 800.0);
        init(&mut m).unwrap();
        set(&mut m, vr::f_s, 50.0);
        let du = rates::<QuarterCarBody>(&[(vr::f_s, -300.0), (vr::f_t, 2000.0)]);
        for k in 0..100 {
            step(&mut m, k as f64 * 1e-3, 1e-3, &du).unwrap();
        }
        check_output_derivatives(&m, 0.1 + 1e-5, 1e-5, &du, 1e-6);
    }

    #[test]
    fn bad_parameters_are_named() {
        for (r, x, name) in [
            (par_vr("m_s"), 0.0, "m_s ="),
            (par_vr("m_u"), -1.0, "m_u ="),
            (par_vr("k_s"), -1.0, "k_s ="),
        ] {
            let mut m = QuarterCarBody::new();
            set(&mut m, r, x);
            let e = init(&mut m).unwrap_err();
            assert!(e.starts_with(name), "{e}");
        }
    }
}
