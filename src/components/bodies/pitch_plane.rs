//! `PitchPlaneBody`: the in-plane bounce-pitch two-axle vehicle (5.3)-(5.8), Table 5.2.

use serde::{Deserialize, Serialize};

use super::{OutputsAt, input_rates, inputs_at, inputs_now, output_value, rate_of, store_outputs};
use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::physics::bodies::{
    self as phys, PitchPlaneInputs, PitchPlaneOutputs, PitchPlaneParams, PitchPlaneState,
};
use crate::variables;

variables! {
    /// Variables of [`PitchPlaneBody`].
    pub struct PitchPlaneBodyVars;
    /// Value references of [`PitchPlaneBody`].
    pub mod vr;
    f_s1: Real, input, 0.0, "N", "Front shock-absorber (suspension element) force, positive in tension (5.3-5.5, 5.9)";
    f_s2: Real, input, 0.0, "N", "Rear shock-absorber (suspension element) force, positive in tension (5.3, 5.4, 5.6, 5.9)";
    f_t1: Real, input, 0.0, "N", "Front tire force on the front wheel, positive in tension: k_t1 (x_1 - x_11) + c_t1 (xdot_1 - xdot_11) (5.5)";
    f_t2: Real, input, 0.0, "N", "Rear tire force on the rear wheel, positive in tension: k_t2 (x_2 - x_21) + c_t2 (xdot_2 - xdot_21) (5.6)";
    x_s: Real, output, 0.0, "m", "Bounce of the sprung-mass cg from static equilibrium, up positive (5.3)";
    theta_p: Real, output, 0.0, "rad", "Pitch angle of the sprung mass, positive when the rear rises / front goes down (5.4, 5.7, 5.8)";
    x_1: Real, output, 0.0, "m", "Front wheel (unsprung mass) displacement, up positive: upper point of the front tire (5.5)";
    x_2: Real, output, 0.0, "m", "Rear wheel (unsprung mass) displacement, up positive: upper point of the rear tire (5.6)";
    xdot_s: Real, output, 0.0, "m/s", "Bounce velocity";
    thetadot_p: Real, output, 0.0, "rad/s", "Pitch rate";
    xdot_1: Real, output, 0.0, "m/s", "Front wheel velocity";
    xdot_2: Real, output, 0.0, "m/s", "Rear wheel velocity";
    xddot_s: Real, output(f_s1, f_s2) init(m_s), 0.0, "m/s2", "Bounce acceleration (5.3)";
    thetaddot_p: Real, output(f_s1, f_s2) init(I_s, l_f, l_r), 0.0, "rad/s2", "Pitch acceleration (5.4)";
    xddot_1: Real, output(f_s1, f_t1) init(m_u1), 0.0, "m/s2", "Front wheel acceleration (5.5)";
    xddot_2: Real, output(f_s2, f_t2) init(m_u2), 0.0, "m/s2", "Rear wheel acceleration (5.6)";
    z_1: Real, output, 0.0, "m", "Front suspension deflection z_1 = x_s - l_f theta_p - x_1, extension positive (5.7)";
    z_2: Real, output, 0.0, "m", "Rear suspension deflection z_2 = x_s + l_r theta_p - x_2, extension positive (5.8)";
    zdot_1: Real, output, 0.0, "m/s", "Front suspension deflection rate (5.7)";
    zdot_2: Real, output, 0.0, "m/s", "Rear suspension deflection rate (5.8)";
    m_s: Real, parameter, 1460.0, "kg", "Sprung mass (Table 5.2)";
    I_s: Real, parameter, 2460.0, "kg.m2", "Pitch moment of inertia of the sprung mass (Table 5.2)";
    m_u1: Real, parameter, 80.0, "kg", "Front unsprung mass (Table 5.2)";
    m_u2: Real, parameter, 71.0, "kg", "Rear unsprung mass (Table 5.2)";
    k_s1: Real, parameter, 39920.0, "N/m", "Front suspension spring (Table 5.2)";
    k_s2: Real, parameter, 35500.0, "N/m", "Rear suspension spring (Table 5.2)";
    c_s1: Real, parameter, 0.0, "N.s/m", "Optional linear front suspension damper; not in the thesis (damping is the element force f_s1)";
    c_s2: Real, parameter, 0.0, "N.s/m", "Optional linear rear suspension damper; not in the thesis (damping is the element force f_s2)";
    l_f: Real, parameter, 1.01, "m", "Distance of the front axle from the sprung-mass cg (Table 5.2)";
    l_r: Real, parameter, 1.803, "m", "Distance of the rear axle from the sprung-mass cg (Table 5.2)";
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("../doc/pitch_plane.html");

/// The in-plane bounce-pitch vehicle (5.3)-(5.8).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PitchPlaneBody {
    v: PitchPlaneBodyVars,
    state: PitchPlaneState,
    /// Built from the parameters at initialization (or when missing before it); serialized
    /// with the FMU state, cached discretization included, so a restored state steps as the
    /// saved one did.
    body: Option<phys::PitchPlaneBody>,
    /// The inputs of the outputs stored in the variables, which belong to the current state:
    /// `do_step` stores the outputs at the end of its step with the inputs there, so the
    /// layer's `update_outputs` right after the step (it moved the inputs along their rates
    /// to exactly these) has nothing to compute: no output is computed twice per step. Every
    /// other change of the state (initialization, `set_states`) clears it.
    outputs_at: OutputsAt<PitchPlaneInputs>,
}

impl PitchPlaneBody {
    fn params(v: &PitchPlaneBodyVars) -> PitchPlaneParams {
        PitchPlaneParams {
            m_s: v.m_s,
            I_s: v.I_s,
            m_u1: v.m_u1,
            m_u2: v.m_u2,
            k_s1: v.k_s1,
            k_s2: v.k_s2,
            c_s1: v.c_s1,
            c_s2: v.c_s2,
            l_f: v.l_f,
            l_r: v.l_r,
        }
    }

    fn body(&mut self) -> Result<&mut phys::PitchPlaneBody, ModelError> {
        if self.body.is_none() {
            self.body = Some(phys::PitchPlaneBody::new(Self::params(&self.v))?);
        }
        self.body
            .as_mut()
            .ok_or_else(|| ModelError("internal: PitchPlaneBody not built".into()))
    }

    /// The inputs now (their values in the variables).
    fn current_inputs(v: &PitchPlaneBodyVars) -> PitchPlaneInputs {
        inputs_now!(PitchPlaneInputs, v; f_s1, f_s2, f_t1, f_t2)
    }

    fn inputs(v: &PitchPlaneBodyVars, du: impl Fn(u32) -> f64, s: f64) -> PitchPlaneInputs {
        inputs_at!(PitchPlaneInputs, v, du, s; f_s1, f_s2, f_t1, f_t2)
    }

    fn rates(du: impl Fn(u32) -> f64) -> PitchPlaneInputs {
        input_rates!(PitchPlaneInputs, du; f_s1, f_s2, f_t1, f_t2)
    }

    fn store(v: &mut PitchPlaneBodyVars, o: &PitchPlaneOutputs) {
        store_outputs!(v, o; x_s, theta_p, x_1, x_2, xdot_s, thetadot_p, xdot_1, xdot_2,
            xddot_s, thetaddot_p, xddot_1, xddot_2, z_1, z_2, zdot_1, zdot_2);
    }
}

impl Model for PitchPlaneBody {
    type Vars = PitchPlaneBodyVars;
    const INFO: ModelInfo = ModelInfo {
        identifier: "PitchPlaneBody",
        description: "Bounce-pitch two-axle vehicle of H. Su (1990), ch. 5: sprung mass with pitch, two wheels, suspension springs; suspension and tire forces as inputs",
        version: env!("CARGO_PKG_VERSION"),
        documentation_html: DOC,
        default_experiment: (0.0, 2.0, 1e-3, 1e-6),
    };
    /// Every output is linear in the state and inputs (module doc of `bodies`).
    const EXACT_OUTPUT_DERIVATIVES: bool = true;

    fn new() -> Self {
        PitchPlaneBody {
            v: PitchPlaneBodyVars::default(),
            state: PitchPlaneState::default(),
            body: None,
            outputs_at: OutputsAt::default(),
        }
    }

    fn vars(&self) -> &PitchPlaneBodyVars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut PitchPlaneBodyVars {
        &mut self.v
    }

    fn initialize(&mut self, _ctx: &mut Context) -> Result<(), ModelError> {
        self.body = Some(phys::PitchPlaneBody::new(Self::params(&self.v))?);
        self.state = PitchPlaneState::default();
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
        body.step(&mut state, &inputs, &rates, ctx.h)?;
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
        let state_rate = PitchPlaneState {
            x_s: s.xdot_s,
            theta_p: s.thetadot_p,
            x_1: s.xdot_1,
            x_2: s.xdot_2,
            xdot_s: a.xddot_s,
            thetadot_p: a.thetaddot_p,
            xdot_1: a.xddot_1,
            xdot_2: a.xddot_2,
        };
        let o = body.outputs(&state_rate, &Self::rates(rate_of(du))).ok()?;
        let mut d = self.v.clone();
        Self::store(&mut d, &o);
        output_value(&d, r)
    }
}

/// Continuous-time view for the monolithic reference: states
/// `(x_s, theta_p, x_1, x_2, xdot_s, thetadot_p, xdot_1, xdot_2)`, derivatives from the
/// accelerations (5.3)-(5.6) that the exact step integrates.
impl crate::model::Continuous for PitchPlaneBody {
    fn n_states(&self) -> usize {
        8
    }
    fn get_states(&self, x: &mut [f64]) {
        let s = &self.state;
        x.copy_from_slice(&[
            s.x_s,
            s.theta_p,
            s.x_1,
            s.x_2,
            s.xdot_s,
            s.thetadot_p,
            s.xdot_1,
            s.xdot_2,
        ]);
    }
    fn set_states(&mut self, x: &[f64]) {
        self.outputs_at.clear();
        self.state = PitchPlaneState {
            x_s: x[0],
            theta_p: x[1],
            x_1: x[2],
            x_2: x[3],
            xdot_s: x[4],
            thetadot_p: x[5],
            xdot_1: x[6],
            xdot_2: x[7],
        };
    }
    fn derivatives(&mut self, _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        let (inputs, s) = (Self::current_inputs(&self.v), self.state);
        let a = self.body()?.accelerations(&s, &inputs)?;
        dx.copy_from_slice(&[
            s.xdot_s,
            s.thetadot_p,
            s.xdot_1,
            s.xdot_2,
            a.xddot_s,
            a.thetaddot_p,
            a.xddot_1,
            a.xddot_2,
        ]);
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
        let v = PitchPlaneBodyVars::default();
        assert_eq!(PitchPlaneBody::params(&v), PitchPlaneParams::default());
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
        set(&mut m, vr::I_s, p.m_s * p.l_f * p.l_r);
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
        set(&mut m, vr::c_s1, 1000.0);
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
            (vr::m_s, 0.0, "m_s ="),
            (vr::I_s, -1.0, "I_s ="),
            (vr::m_u2, 0.0, "m_u2 ="),
            (vr::l_f, -1.803, "l_f + l_r"),
        ] {
            let mut m = PitchPlaneBody::new();
            set(&mut m, r, x);
            let e = init(&mut m).unwrap_err();
            assert!(e.starts_with(name), "{e}");
        }
    }
}
