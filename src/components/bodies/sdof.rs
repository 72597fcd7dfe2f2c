//! `SdofBody`: the base-excited single-degree-of-freedom isolator of chapters 2-4,
//! `m xddot + k z + c zdot + f_1 + f_2 + f_3 = 0`, `z = x - x_1` (2.1-2.3, 3.1-3.3, 4.1),
//! Table 3.1.

use super::body_component;
use crate::physics::bodies::{
    self as phys, SdofInputs, SdofOutputs, SdofParams, sdof_inputs, sdof_outputs,
};

body_component! {
    /// The base-excited SDOF isolator (2.1-2.3, 3.1-3.3, 4.1).
    pub type SdofBody = phys::SdofBody, vars SdofBodyVars;
    inputs sdof_inputs;
    outputs sdof_outputs;
    params SdofParams;
    info "SdofBody", "Base-excited single-degree-of-freedom isolator of H. Su (1990), ch. 2-4: mass, spring, optional damper, element forces as inputs",
        include_str!("../doc/sdof.html"), (0.0, 2.0, 1e-3, 1e-6);
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use crate::model::Model;
    use approx::assert_relative_eq;

    /// The value reference of parameter `name`.
    fn par_vr(name: &str) -> u32 {
        par::<SdofBody>(name)
    }

    /// (2.1) by hand: k z = 4000 * 0.01 = 40 N, c zdot = 100 * 0.2 = 20 N, forces 12 N.
    #[test]
    fn newton_at_t0() {
        let mut m = SdofBody::new();
        set(&mut m, par_vr("c"), 100.0);
        init(&mut m).unwrap();
        for (k, x) in [(vr::f_1, 10.0), (vr::f_2, -3.0), (vr::f_3, 5.0)] {
            set(&mut m, k, x);
        }
        set(&mut m, vr::x_1, -0.01);
        set(&mut m, vr::xdot_1, -0.2);
        set(&mut m, vr::xddot_1, 1.5);
        m.update_outputs(0.0).unwrap();
        assert_relative_eq!(get(&m, vr::xddot), -72.0 / 65.0, max_relative = 1e-14);
        assert_relative_eq!(get(&m, vr::zddot), -72.0 / 65.0 - 1.5, max_relative = 1e-14);
        assert_eq!((get(&m, vr::z), get(&m, vr::zdot)), (0.01, 0.2));
        assert_eq!((get(&m, vr::x), get(&m, vr::xdot)), (0.0, 0.0));
    }

    /// `do_step` stores the outputs at the end of its step; inputs set after the step (as a
    /// master does before reading the feedthrough acceleration) must be seen, and a restored
    /// or deserialized model must not reuse outputs of another state.
    #[test]
    fn outputs_after_a_step_follow_new_inputs() {
        let mut m = SdofBody::new();
        init(&mut m).unwrap();
        set(&mut m, vr::f_1, 6.5);
        let du = rates::<SdofBody>(&[(vr::f_1, 1.0)]);
        step(&mut m, 0.0, 0.01, &du).unwrap();
        let before = get(&m, vr::xddot);
        let kz = 4000.0 * get(&m, vr::z);
        assert_relative_eq!(before, -(kz + 6.51) / 65.0, max_relative = 1e-12);
        set(&mut m, vr::f_1, -13.0);
        m.update_outputs(0.01).unwrap();
        assert_relative_eq!(
            get(&m, vr::xddot),
            -(kz - 13.0) / 65.0,
            max_relative = 1e-12
        );
        let mut copy: SdofBody = postcard::from_bytes(&postcard::to_stdvec(&m).unwrap()).unwrap();
        copy.update_outputs(0.01).unwrap();
        assert_eq!(get(&copy, vr::xddot), get(&m, vr::xddot));
    }

    /// A base step x_1 = X at t = 0, c = 0: x(t) = X (1 - cos(omega_n t)).
    #[test]
    fn base_step_response_is_the_analytic_free_vibration() {
        let mut m = SdofBody::new();
        init(&mut m).unwrap();
        let (big_x, omega_n, h) = (0.02, (4000.0_f64 / 65.0).sqrt(), 1e-3);
        set(&mut m, vr::x_1, big_x);
        let zero = rates::<SdofBody>(&[]);
        for k in 0..3000 {
            step(&mut m, k as f64 * h, h, &zero).unwrap();
            let t = (k + 1) as f64 * h;
            let x = big_x * (1.0 - (omega_n * t).cos());
            assert!((get(&m, vr::x) - x).abs() < 1e-13, "t = {t}");
            let xdot = big_x * omega_n * (omega_n * t).sin();
            assert!((get(&m, vr::xdot) - xdot).abs() < 1e-12, "t = {t}");
        }
    }

    /// k = c = 0: the momentum change is the impulse of a linearly varying force.
    #[test]
    fn momentum_balance_with_ramped_forces() {
        let mut m = SdofBody::new();
        set(&mut m, par_vr("k"), 0.0);
        init(&mut m).unwrap();
        set(&mut m, vr::f_1, 20.0);
        set(&mut m, vr::f_3, -5.0);
        let du = rates::<SdofBody>(&[(vr::f_1, -10.0), (vr::f_2, 4.0)]);
        let (h, n) = (0.01, 150);
        for k in 0..n {
            step(&mut m, k as f64 * h, h, &du).unwrap();
        }
        let t: f64 = h * n as f64;
        let impulse = -(15.0 * t + 0.5 * (-10.0 + 4.0) * t * t);
        assert_relative_eq!(65.0 * get(&m, vr::xdot), impulse, max_relative = 1e-11);
        assert_relative_eq!(get(&m, vr::f_1), 20.0 - 10.0 * t, max_relative = 1e-12);
    }

    #[test]
    fn zero_inputs_stay_at_rest_exactly() {
        let mut m = SdofBody::new();
        set(&mut m, par_vr("c"), 50.0);
        init(&mut m).unwrap();
        for k in 0..1000 {
            step(&mut m, k as f64 * 1e-2, 1e-2, &rates::<SdofBody>(&[])).unwrap();
        }
        for r in [vr::x, vr::xdot, vr::xddot, vr::z, vr::zdot, vr::zddot] {
            assert_eq!(get(&m, r), 0.0);
        }
    }

    #[test]
    fn output_derivatives_match_central_differences() {
        let mut m = SdofBody::new();
        set(&mut m, par_vr("c"), 80.0);
        init(&mut m).unwrap();
        set(&mut m, vr::f_1, 30.0);
        set(&mut m, vr::x_1, 0.01);
        let du = rates::<SdofBody>(&[
            (vr::f_2, 200.0),
            (vr::x_1, 0.1),
            (vr::xdot_1, -0.5),
            (vr::xddot_1, 3.0),
        ]);
        for k in 0..100 {
            step(&mut m, k as f64 * 1e-3, 1e-3, &du).unwrap();
        }
        check_output_derivatives(&m, 0.1 + 1e-5, 1e-5, &du, 1e-6);
        assert_eq!(m.output_derivative(vr::x, 2, &du), None);
        assert_eq!(m.output_derivative(par_vr("m"), 1, &du), None);
    }

    #[test]
    fn bad_parameters_are_named() {
        for (r, x, name) in [
            (par_vr("m"), 0.0, "m ="),
            (par_vr("m"), -65.0, "m ="),
            (par_vr("k"), -1.0, "k ="),
        ] {
            let mut m = SdofBody::new();
            set(&mut m, r, x);
            let e = init(&mut m).unwrap_err();
            assert!(e.starts_with(name), "{e}");
        }
    }

    /// A restored (deserialized) model, whose physics is rebuilt, continues identically.
    #[test]
    fn serialized_state_continues_identically() {
        let mut m = SdofBody::new();
        init(&mut m).unwrap();
        set(&mut m, vr::f_1, 40.0);
        let du = rates::<SdofBody>(&[(vr::f_1, -100.0)]);
        step(&mut m, 0.0, 0.01, &du).unwrap();
        let bytes = postcard::to_stdvec(&m).unwrap();
        let mut copy: SdofBody = postcard::from_bytes(&bytes).unwrap();
        copy.update_outputs(0.01).unwrap();
        for k in 1..20 {
            step(&mut m, k as f64 * 0.01, 0.01, &du).unwrap();
            step(&mut copy, k as f64 * 0.01, 0.01, &du).unwrap();
        }
        assert_eq!(m.vars(), copy.vars());
    }
}
