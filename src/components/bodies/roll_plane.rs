//! `RollPlaneBody`: the roll-plane vehicle with beam axle (6.1)-(6.12) and the steady-turning
//! roll moment (6.133)-(6.136), Table 6.1.

use serde::{Deserialize, Serialize};

use super::{OutputsAt, input_rates, inputs_at, inputs_now, output_value, rate_of, store_outputs};
use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::physics::bodies::{
    self as phys, RollPlaneInputs, RollPlaneOutputs, RollPlaneParams, RollPlaneState,
};
use crate::variables;

variables! {
    /// Variables of [`RollPlaneBody`].
    pub struct RollPlaneBodyVars;
    /// Value references of [`RollPlaneBody`].
    pub mod vr;
    f_l: Real, input, 0.0, "N", "Left strut force f_kl + f_dl between body and axle, positive in tension (6.1-6.4)";
    f_r: Real, input, 0.0, "N", "Right strut force f_kr + f_dr between body and axle, positive in tension (6.1-6.4)";
    f_tl: Real, input, 0.0, "N", "Left tire force on the axle, positive in tension: k_tl z_tl + c_tl zdot_tl (6.3, 6.4, 6.12)";
    f_tr: Real, input, 0.0, "N", "Right tire force on the axle, positive in tension: k_tr z_tr + c_tr zdot_tr (6.3, 6.4, 6.12)";
    a_lat_in: Real, input, 0.0, "m/s2", "External lateral acceleration, added to the built-in maneuver; positive toward the right side (6.135)";
    x_s: Real, output, 0.0, "m", "Bounce of the sprung-mass cg from static equilibrium, up positive (6.1, 6.5)";
    xdot_s: Real, output, 0.0, "m/s", "Sprung-mass bounce velocity";
    xddot_s: Real, output(f_l, f_r) init(m_1), 0.0, "m/s2", "Sprung-mass bounce acceleration (6.1)";
    phi_s: Real, output, 0.0, "rad", "Roll angle of the sprung mass, positive when the right side rises (6.2, 6.5)";
    phidot_s: Real, output, 0.0, "rad/s", "Sprung-mass roll rate";
    phiddot_s: Real, output(f_l, f_r, a_lat_in) init(m_1, I_1, l_l, l_r, h_2), 0.0, "rad/s2", "Sprung-mass roll acceleration (6.2)";
    x_u: Real, output, 0.0, "m", "Bounce of the axle (unsprung mass) cg, up positive (6.3, 6.5)";
    xdot_u: Real, output, 0.0, "m/s", "Axle bounce velocity";
    xddot_u: Real, output(f_l, f_r, f_tl, f_tr) init(m_2), 0.0, "m/s2", "Axle bounce acceleration (6.3)";
    phi_u: Real, output, 0.0, "rad", "Roll angle of the axle, positive when the right side rises (6.4, 6.5)";
    phidot_u: Real, output, 0.0, "rad/s", "Axle roll rate";
    phiddot_u: Real, output(f_l, f_r, f_tl, f_tr) init(I_2, l_l, l_r, l_wl, l_wr), 0.0, "rad/s2", "Axle roll acceleration (6.4)";
    z_l: Real, output, 0.0, "m", "Left strut deflection, extension positive (6.8, 6.10)";
    zdot_l: Real, output, 0.0, "m/s", "Left strut deflection rate (6.10)";
    z_r: Real, output, 0.0, "m", "Right strut deflection, extension positive (6.8, 6.10)";
    zdot_r: Real, output, 0.0, "m/s", "Right strut deflection rate (6.10)";
    x_tl: Real, output, 0.0, "m", "Left tire upper (axle) point displacement x_u - l_wl phi_u (6.9, 6.11)";
    xdot_tl: Real, output, 0.0, "m/s", "Left tire upper point velocity (6.11)";
    x_tr: Real, output, 0.0, "m", "Right tire upper (axle) point displacement x_u + l_wr phi_u (6.9, 6.11)";
    xdot_tr: Real, output, 0.0, "m/s", "Right tire upper point velocity (6.11)";
    a_l: Real, output(a_lat_in), 0.0, "m/s2", "Total lateral acceleration: built-in maneuver (rounded step 3.38) plus a_lat_in";
    T_sphi: Real, output(a_lat_in) init(m_1, h_2), 0.0, "N.m", "External roll moment on the sprung mass m_1 h_2 (a_l + g phi_s) (6.133-6.136)";
    m_1: Real, parameter, 1460.0, "kg", "Sprung mass (Table 6.1)";
    I_1: Real, parameter, 2020.0, "kg.m2", "Roll inertia of the sprung mass (Table 6.1)";
    m_2: Real, parameter, 120.0, "kg", "Unsprung (beam axle) mass (Table 6.1)";
    I_2: Real, parameter, 140.0, "kg.m2", "Roll inertia of the axle (Table 6.1)";
    l_l: Real, parameter, 0.6, "m", "Lateral distance of the left strut from the cg (Table 6.1)";
    l_r: Real, parameter, 0.6, "m", "Lateral distance of the right strut from the cg (Table 6.1)";
    l_wl: Real, parameter, 1.25, "m", "Lateral distance of the left tire from the axle cg (Table 6.1)";
    l_wr: Real, parameter, 1.25, "m", "Lateral distance of the right tire from the axle cg (Table 6.1)";
    h_1: Real, parameter, 1.2, "m", "Height of the sprung-mass cg above ground (Table 6.1); not used by any equation of the model, listed for the interface";
    h_2: Real, parameter, 1.4, "m", "Height of the sprung-mass cg above the roll centre (Table 6.1; 6.135, 6.136)";
    g: Real, parameter, crate::physics::elements::G, "m/s2", "Acceleration of gravity in (6.136) (not stated in the thesis)";
    a_lat: Real, parameter, 0.0, "m/s2", "Steady lateral acceleration of the built-in turn (0: no turn; Figs. 6.8, 6.9, 6.13, 6.14: 0.5; Figs. 6.10-6.12, 6.15: 1.0)";
    t_turn: Real, parameter, 0.0, "s", "Onset time of the built-in turn";
    t_rise: Real, parameter, 0.5, "s", "Time for the turn's rounded step (3.38) to reach 99 % of a_lat (assumed: Fig. 6.7 is lost)";
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("../doc/roll_plane.html");

/// The roll-plane vehicle (6.1)-(6.12), (6.133)-(6.136).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RollPlaneBody {
    v: RollPlaneBodyVars,
    state: RollPlaneState,
    /// Built from the parameters at initialization (or when missing before it); serialized
    /// with the FMU state, cached discretization included, so a restored state steps as the
    /// saved one did.
    body: Option<phys::RollPlaneBody>,
    /// The inputs of the outputs stored in the variables, which belong to the current state:
    /// `do_step` stores the outputs at the end of its step with the inputs there, so the
    /// layer's `update_outputs` right after the step (it moved the inputs along their rates
    /// to exactly these) has nothing to compute: no output is computed twice per step. Every
    /// other change of the state (initialization, `set_states`) clears it.
    outputs_at: OutputsAt<RollPlaneInputs>,
}

impl RollPlaneBody {
    fn params(v: &RollPlaneBodyVars) -> RollPlaneParams {
        RollPlaneParams {
            m_1: v.m_1,
            m_2: v.m_2,
            I_1: v.I_1,
            I_2: v.I_2,
            l_l: v.l_l,
            l_r: v.l_r,
            l_wl: v.l_wl,
            l_wr: v.l_wr,
            h_2: v.h_2,
            g: v.g,
            a_lat: v.a_lat,
            t_turn: v.t_turn,
            t_rise: v.t_rise,
        }
    }

    fn body(&mut self) -> Result<&mut phys::RollPlaneBody, ModelError> {
        if self.body.is_none() {
            self.body = Some(phys::RollPlaneBody::new(Self::params(&self.v))?);
        }
        self.body
            .as_mut()
            .ok_or_else(|| ModelError("internal: RollPlaneBody not built".into()))
    }

    /// The inputs now (their values in the variables).
    fn current_inputs(v: &RollPlaneBodyVars) -> RollPlaneInputs {
        inputs_now!(RollPlaneInputs, v; f_l, f_r, f_tl, f_tr, a_lat_in)
    }

    fn inputs(v: &RollPlaneBodyVars, du: impl Fn(u32) -> f64, s: f64) -> RollPlaneInputs {
        inputs_at!(RollPlaneInputs, v, du, s; f_l, f_r, f_tl, f_tr, a_lat_in)
    }

    fn rates(du: impl Fn(u32) -> f64) -> RollPlaneInputs {
        input_rates!(RollPlaneInputs, du; f_l, f_r, f_tl, f_tr, a_lat_in)
    }

    fn store(v: &mut RollPlaneBodyVars, o: &RollPlaneOutputs) {
        store_outputs!(v, o; x_s, xdot_s, xddot_s, phi_s, phidot_s, phiddot_s, x_u, xdot_u,
            xddot_u, phi_u, phidot_u, phiddot_u, z_l, zdot_l, z_r, zdot_r, x_tl, xdot_tl, x_tr,
            xdot_tr, a_l, T_sphi);
    }
}

impl Model for RollPlaneBody {
    type Vars = RollPlaneBodyVars;
    const INFO: ModelInfo = ModelInfo {
        identifier: "RollPlaneBody",
        description: "Roll-plane vehicle with beam axle of H. Su (1990), ch. 6, with the steady-turning roll moment; strut and tire forces as inputs",
        version: env!("CARGO_PKG_VERSION"),
        documentation_html: DOC,
        default_experiment: (0.0, 4.0, 1e-3, 1e-6),
    };
    /// Every output is linear in the state and inputs (module doc of `bodies`).
    const EXACT_OUTPUT_DERIVATIVES: bool = true;

    fn new() -> Self {
        RollPlaneBody {
            v: RollPlaneBodyVars::default(),
            state: RollPlaneState::default(),
            body: None,
            outputs_at: OutputsAt::default(),
        }
    }

    fn vars(&self) -> &RollPlaneBodyVars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut RollPlaneBodyVars {
        &mut self.v
    }

    fn initialize(&mut self, _ctx: &mut Context) -> Result<(), ModelError> {
        self.body = Some(phys::RollPlaneBody::new(Self::params(&self.v))?);
        self.state = RollPlaneState::default();
        self.outputs_at.clear();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        let (inputs, state) = (Self::current_inputs(&self.v), self.state);
        if !self.outputs_at.holds(&inputs) {
            let outputs = self.body()?.outputs(&state, &inputs)?;
            Self::store(&mut self.v, &outputs);
            self.outputs_at.set(inputs);
        }
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let du = |r| ctx.du(r);
        let (inputs, rates) = (Self::current_inputs(&self.v), Self::rates(du));
        let end = Self::inputs(&self.v, du, ctx.h);
        let mut state = self.state;
        let body = self.body()?;
        body.step(&mut state, ctx.t, &inputs, &rates, ctx.h)?;
        // The outputs at the end must exist too (finite inputs there): computed once, kept.
        let outputs = body.outputs(&state, &end)?;
        self.state = state;
        Self::store(&mut self.v, &outputs);
        self.outputs_at.set(end);
        Ok(())
    }

    fn output_derivative(&self, r: u32, order: u32, du: &[f64]) -> Option<f64> {
        let body = self.body.as_ref().filter(|_| order == 1)?;
        let s = self.state;
        let a = body
            .accelerations(&s, &Self::current_inputs(&self.v))
            .ok()?;
        // The outputs read the maneuver only through a_man (a_l, T_sphi): its rate is adot_man.
        let state_rate = RollPlaneState {
            x_s: s.xdot_s,
            x_u: s.xdot_u,
            phi_s: s.phidot_s,
            phi_u: s.phidot_u,
            xdot_s: a.xddot_s,
            xdot_u: a.xddot_u,
            phidot_s: a.phiddot_s,
            phidot_u: a.phiddot_u,
            a_man: s.adot_man,
            adot_man: 0.0,
        };
        let o = body.outputs(&state_rate, &Self::rates(rate_of(du))).ok()?;
        let mut d = self.v.clone();
        Self::store(&mut d, &o);
        output_value(&d, r)
    }
}

/// Continuous-time view for the monolithic reference: states
/// `(x_s, x_u, phi_s, phi_u, xdot_s, xdot_u, phidot_s, phidot_u, a_man, adot_man)`: the
/// accelerations (6.1)-(6.4) and the critically damped maneuver filter of
/// [`phys::RollPlaneBody`], `a_man'' = lambda^2 (w - a_man) - 2 lambda a_man'` with
/// `w = a_lat` from `t_turn` on (0 before), which generates the rounded step (3.38).
impl crate::model::Continuous for RollPlaneBody {
    fn n_states(&self) -> usize {
        10
    }
    fn get_states(&self, x: &mut [f64]) {
        let s = &self.state;
        x.copy_from_slice(&[
            s.x_s, s.x_u, s.phi_s, s.phi_u, s.xdot_s, s.xdot_u, s.phidot_s, s.phidot_u, s.a_man,
            s.adot_man,
        ]);
    }
    fn set_states(&mut self, x: &[f64]) {
        self.outputs_at.clear();
        self.state = RollPlaneState {
            x_s: x[0],
            x_u: x[1],
            phi_s: x[2],
            phi_u: x[3],
            xdot_s: x[4],
            xdot_u: x[5],
            phidot_s: x[6],
            phidot_u: x[7],
            a_man: x[8],
            adot_man: x[9],
        };
    }
    fn derivatives(&mut self, t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        let (inputs, s) = (Self::current_inputs(&self.v), self.state);
        let rate = self.body()?.derivatives(t, &s, &inputs)?;
        dx.copy_from_slice(rate.as_slice());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn start_values_are_the_physics_defaults() {
        let v = RollPlaneBodyVars::default();
        assert_eq!(RollPlaneBody::params(&v), RollPlaneParams::default());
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
        set(&mut m, vr::a_lat, 0.5);
        set(&mut m, vr::t_turn, 0.1234);
        init(&mut m).unwrap();
        let p = RollPlaneBody::params(m.vars());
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
        set(&mut m, vr::a_lat, 1.0);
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
            (vr::m_1, 0.0, "m_1 ="),
            (vr::I_1, -1.0, "I_1 ="),
            (vr::m_2, -1.0, "m_2 ="),
            (vr::I_2, 0.0, "I_2 ="),
            (vr::l_l, -0.6, "l_l + l_r"),
            (vr::t_rise, 0.0, "t_rise ="),
        ] {
            let mut m = RollPlaneBody::new();
            set(&mut m, r, x);
            let e = init(&mut m).unwrap_err();
            assert!(e.starts_with(name), "{e}");
        }
    }
}
