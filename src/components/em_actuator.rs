//! `EmActuator`: the electro-magnetic active force generator of the hybrid isolator (thesis
//! ch. 2, eqs. 2.4-2.7, 2.15, 2.17, 2.18, 2.21, 2.22), driven by an external voltage or by the
//! general control law built in. Physics: [`crate::physics::actuator`].

use serde::{Deserialize, Serialize};

use crate::model::{Context, Model, ModelError, ModelInfo};
use crate::physics::actuator::{
    ActuatorOutputs, ActuatorParams, ActuatorState, ControlMode, ControlSignals, IsolatorPlant,
    NormalizedDesign, actuator_outputs, closed_loop_stability, control_signals,
};
use crate::physics::error::require_non_negative;
use crate::signals::Signals;
use crate::variables;

variables! {
    /// Variables of [`EmActuator`].
    pub struct EmActuatorVars;
    /// Value references of [`EmActuator`].
    pub mod vr;
    @groups {
        // The demanded voltage (2.15) or v_in, and its limit.
        LAW = control_mode, k_1, k_2, k_3, k_4, k_5, k_6, v_max;
        // The armature circuit (2.7) with its current limit: i_a = (v - e) / R when L = 0.
        CIRCUIT = R, L, K_e, i_max;
    }
    @inputs u = control_signals;
    @outputs y = actuator_outputs;
    saturated: Boolean, output(v_in, x, xdot, xddot, z, zdot, zddot) init(LAW, CIRCUIT), 0, "", "True while the voltage limit v_max or the current limit i_max is active";
    m_plant: Real, parameter, 0.0, "kg", "Isolated mass m the loop is closed around, for the Routh-Hurwitz check (2.22) at initialization; 0 = unknown, no check", min = 0.0;
    k_plant: Real, parameter, 0.0, "N/m", "Passive stiffness k of that isolator (2.2), for the check (2.22); 0 = unknown, no check", min = 0.0;
    c_plant: Real, parameter, 0.0, "N.s/m", "Passive damping c of that isolator (2.2), for the check (2.22)", min = 0.0;
    @params act: ActuatorParams;
}

/// The force generator: one state, the armature current.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EmActuator {
    v: EmActuatorVars,
    state: ActuatorState,
}

/// The model's equations and notes (`documentation/index.html` of the FMU).
const DOC: &str = include_str!("doc/em_actuator.html");

/// The FMU parameter values (variable name, value) that realise the normalized design
/// `design` (2.21) on `plant` with the chosen force constant `K_a` and resistance `R`:
/// `L = R tau'/w_n` (2.18), `k_i = R G_i / K_a` (2.17), and `m_plant`, `k_plant`, `c_plant`
/// so that initialization checks (2.22). Set `control_mode = 2` as well to use the law.
#[allow(non_snake_case)]
pub fn design_parameters(
    design: &NormalizedDesign,
    plant: &IsolatorPlant,
    K_a: f64,
    R: f64,
) -> Result<[(&'static str, f64); 12], ModelError> {
    let p = design.to_params(plant, K_a, R)?;
    Ok([
        ("K_a", p.K_a),
        ("R", p.R),
        ("L", p.L),
        ("k_1", p.k_1),
        ("k_2", p.k_2),
        ("k_3", p.k_3),
        ("k_4", p.k_4),
        ("k_5", p.k_5),
        ("k_6", p.k_6),
        ("m_plant", plant.m),
        ("k_plant", plant.k),
        ("c_plant", plant.c),
    ])
}

impl EmActuator {
    /// The control-law signals at the start of the step (`h = 0`) or, following the input
    /// derivatives, at its end.
    fn signals(&self, ctx: Option<&Context>) -> ControlSignals {
        let Some(c) = ctx else {
            return self.v.u;
        };
        let u = self.v.u.to_array();
        Signals::from_fn(|k| u[k] + c.h * c.du(vr::u::FIRST + k as u32))
    }
}

impl Model for EmActuator {
    type Vars = EmActuatorVars;
    const INFO: ModelInfo = ModelInfo {
        identifier: "EmActuator",
        description: "Electro-magnetic active force generator of H. Su (1990), ch. 2: armature R-L circuit, external voltage or general control law (2.15), optional voltage and current limits",
        version: env!("CARGO_PKG_VERSION"),
        documentation_html: DOC,
        default_experiment: (0.0, 1.0, 1e-3, 1e-6),
    };

    fn new() -> Self {
        EmActuator {
            v: EmActuatorVars::default(),
            state: ActuatorState::default(),
        }
    }

    fn vars(&self) -> &EmActuatorVars {
        &self.v
    }

    fn vars_mut(&mut self) -> &mut EmActuatorVars {
        &mut self.v
    }

    fn initialize(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let v = &self.v;
        let p = &v.act;
        p.validate()?;
        for (name, value) in [
            ("m_plant", v.m_plant),
            ("k_plant", v.k_plant),
            ("c_plant", v.c_plant),
        ] {
            require_non_negative(name, value)?;
        }
        if v.m_plant > 0.0 && v.k_plant > 0.0 {
            let plant = IsolatorPlant {
                m: v.m_plant,
                k: v.k_plant,
                c: v.c_plant,
            };
            if let Err(e) = closed_loop_stability(p, &plant) {
                ctx.warn(&format!(
                    "with m_plant = {} kg, k_plant = {} N/m, c_plant = {} N.s/m: {e}",
                    plant.m, plant.k, plant.c
                ));
            }
        }
        if p.L == 0.0 && p.control_mode == ControlMode::GeneralLaw && (p.k_3 != 0.0 || p.k_6 != 0.0)
        {
            ctx.info("L = 0 with acceleration feedback (k_3, k_6): f depends algebraically on xddot, zddot, an algebraic loop through the mass");
        }
        self.state = ActuatorState::default();
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        let (y, limits) = self.v.act.outputs(&self.state, &self.v.u)?;
        self.v.y.assign(&y);
        self.v.saturated = limits.voltage_limited || limits.current_limited;
        Ok(())
    }

    fn do_step(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        let (start, end) = (self.signals(None), self.signals(Some(ctx)));
        self.state.advance(&self.v.act, ctx.h, &start, &end)?;
        Ok(())
    }

    /// `di_a/dt = (v - e - R i_a)/L` from (2.7) (zero while the current limit holds, since
    /// then `v = R i_a + e`), and `df/dt = K_a di_a/dt`; for `L > 0` only.
    fn output_derivative(&self, r: u32, order: u32, _du: &[f64]) -> Option<f64> {
        let p = &self.v.act;
        if order != 1 || p.L == 0.0 {
            return None;
        }
        let rate = (self.v.y.v - p.counter_emf(self.v.u.zdot) - p.R * self.v.y.i_a) / p.L;
        match r {
            vr::i_a => Some(rate),
            vr::f => Some(p.K_a * rate),
            _ => None,
        }
    }
}

/// Continuous-time view for the monolithic reference: the armature current `i_a` (2.7) for
/// `L > 0` (no state for the ideal generator `L = 0`), with
/// `di_a/dt = (v - e - R i_a)/L` ([`ActuatorParams::current_rate`], voltage limit applied) and
/// the current limit as a state constraint: the rate is zero while `|i_a| >= i_max` and the
/// drive pushes further out (the amplifier holds the current).
impl crate::model::Continuous for EmActuator {
    fn n_states(&self) -> usize {
        usize::from(self.v.act.L > 0.0)
    }
    fn get_states(&self, x: &mut [f64]) {
        if let Some(x) = x.first_mut() {
            *x = self.state.i_a;
        }
    }
    fn set_states(&mut self, x: &[f64]) {
        if let Some(&i_a) = x.first() {
            self.state.i_a = i_a;
        }
    }
    fn derivatives(&mut self, _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        if let Some(d) = dx.first_mut() {
            let (p, s, i_a) = (&self.v.act, self.signals(None), self.state.i_a);
            let rate = p.current_rate(i_a, p.demanded_voltage(&s), s.zdot)?;
            let held = p.i_max > 0.0 && i_a.abs() >= p.i_max && rate * i_a > 0.0;
            *d = if held { 0.0 } else { rate };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Severity, Value, VarStore};

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// A model with the given parameters set, initialized; returns it with the log.
    fn init(params: &[(&str, f64)]) -> Result<(EmActuator, Vec<(Severity, String)>), ModelError> {
        let mut m = EmActuator::new();
        for (name, value) in params {
            let var = EmActuatorVars::vars()
                .iter()
                .find(|v| v.name == *name)
                .unwrap();
            let value = match var.kind {
                crate::model::Kind::Real => Value::Real(*value),
                _ => Value::Integer(*value as i32),
            };
            assert!(m.vars_mut().set(var.vr, value), "{name}");
        }
        let mut log = Vec::new();
        let mut sink = |s: Severity, msg: &str| log.push((s, msg.to_string()));
        let mut ctx = Context::new(0.0, 0.0, 1e-6, &[], &mut sink);
        m.initialize(&mut ctx)?;
        m.update_outputs(0.0).unwrap();
        Ok((m, log))
    }

    /// What the FMI layer does for one step: do_step with input slopes `du` (by value
    /// reference), inputs moved along them, outputs recomputed.
    fn step(m: &mut EmActuator, t: f64, h: f64, du: &[(u32, f64)]) -> Result<(), ModelError> {
        let mut slopes = vec![0.0; EmActuatorVars::vars().len()];
        for &(r, d) in du {
            slopes[r as usize] = d;
        }
        let mut sink = |_: Severity, _: &str| {};
        let mut ctx = Context::new(t, h, 1e-6, &slopes, &mut sink);
        m.do_step(&mut ctx)?;
        for (r, d) in slopes.iter().enumerate() {
            if let Some(Value::Real(u)) = m.vars().get(r as u32)
                && *d != 0.0
            {
                m.vars_mut().set(r as u32, Value::Real(u + h * d));
            }
        }
        m.update_outputs(t + h).unwrap();
        Ok(())
    }

    /// Run to `t_end` in steps of `h`, calling `check(t, model)` after every step.
    fn run(
        m: &mut EmActuator,
        h: f64,
        t_end: f64,
        du: &[(u32, f64)],
        mut check: impl FnMut(f64, &EmActuator),
    ) {
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            step(m, k as f64 * h, h, du).unwrap();
            check((k + 1) as f64 * h, m);
        }
    }

    #[test]
    fn defaults_are_the_physics_default_design() {
        // The FMU's parameters are the physics block: the section 2.6.5 design, bit for
        // bit, with the voltage from the input until the law is selected.
        let m = EmActuator::new();
        assert_eq!(
            m.vars().act,
            ActuatorParams {
                control_mode: ControlMode::External,
                ..crate::physics::actuator::default_design()
            }
        );
        let start = |name: &str| {
            EmActuatorVars::vars()
                .iter()
                .find(|v| v.name == name)
                .unwrap()
                .start
        };
        assert_eq!(start("k_2").to_bits(), m.vars().act.k_2.to_bits());
        assert_eq!(start("control_mode"), 1.0);
    }

    #[test]
    fn voltage_step_follows_the_exponential_at_any_step_size() {
        let (big_r, l, volts) = (2.0, 0.05, 12.0);
        for h in [1e-4, 1e-3, 0.01, 0.1] {
            let (mut m, _) = init(&[("R", big_r), ("L", l), ("K_a", 50.0)]).unwrap();
            m.vars_mut().u.v_in = volts;
            m.update_outputs(0.0).unwrap();
            assert_eq!((m.vars().y.i_a, m.vars().y.v), (0.0, volts));
            run(&mut m, h, 0.2, &[], |t, m| {
                let exact = volts / big_r * (1.0 - (-t * big_r / l).exp());
                let o = m.vars();
                assert!(
                    rel(o.y.i_a, exact) < 1e-13,
                    "h={h} t={t}: {} vs {exact}",
                    o.y.i_a
                );
                assert_eq!(o.y.f, 50.0 * o.y.i_a);
                assert_eq!(o.y.P_el, volts * o.y.i_a);
                assert!(!o.saturated);
            });
        }
    }

    #[test]
    fn built_in_law_computes_the_voltage_exactly() {
        let gains = [1.5, -2.0, 0.25, 3.0, -0.5, 0.125];
        let (mut m, _) = init(&[
            ("control_mode", 2.0),
            ("k_1", gains[0]),
            ("k_2", gains[1]),
            ("k_3", gains[2]),
            ("k_4", gains[3]),
            ("k_5", gains[4]),
            ("k_6", gains[5]),
        ])
        .unwrap();
        let signals = [0.01, -0.2, 3.0, 0.004, 0.05, -1.0];
        let o = m.vars_mut();
        (o.u.x, o.u.xdot, o.u.xddot, o.u.z, o.u.zdot, o.u.zddot) = (
            signals[0], signals[1], signals[2], signals[3], signals[4], signals[5],
        );
        o.u.v_in = 99.0; // ignored by the law
        m.update_outputs(0.0).unwrap();
        let expected: f64 = gains.iter().zip(signals).map(|(k, s)| k * s).sum();
        assert!(
            (m.vars().y.v - expected).abs() < 1e-15,
            "{} vs {expected}",
            m.vars().y.v
        );
        // The current then rises towards v/R as for a voltage step.
        let (r, l) = (m.v.act.R, m.v.act.L);
        run(&mut m, 0.01, 0.1, &[], |t, m| {
            let exact = expected / r * (1.0 - (-t * r / l).exp());
            assert!(rel(m.vars().y.i_a, exact) < 1e-12);
        });
    }

    #[test]
    fn voltage_limit_clips_v_and_the_current() {
        let (mut m, _) = init(&[("R", 2.0), ("L", 0.01), ("v_max", 5.0)]).unwrap();
        m.vars_mut().u.v_in = -12.0;
        m.update_outputs(0.0).unwrap();
        assert_eq!((m.vars().y.v, m.vars().saturated), (-5.0, true));
        run(&mut m, 0.01, 0.2, &[], |t, m| {
            let exact = -2.5 * (1.0 - (-t * 200.0).exp());
            assert!(rel(m.vars().y.i_a, exact) < 1e-12);
            assert!(m.vars().saturated);
        });
        m.vars_mut().u.v_in = 4.0;
        m.update_outputs(0.2).unwrap();
        assert_eq!((m.vars().y.v, m.vars().saturated), (4.0, false));
    }

    #[test]
    fn current_limit_clips_the_current_and_the_voltage() {
        let (r, i_max, k_e, zdot) = (2.0, 1.5, 10.0, 0.1);
        for l in [0.0, 0.01] {
            let (mut m, _) = init(&[("R", r), ("L", l), ("i_max", i_max), ("K_e", k_e)]).unwrap();
            let o = m.vars_mut();
            (o.u.v_in, o.u.zdot) = (12.0, zdot);
            run(&mut m, 0.01, 0.5, &[], |_, _| {});
            let o = m.vars();
            assert_eq!((o.y.i_a, o.saturated), (i_max, true), "L={l}");
            // The amplifier applies what holds the current: v = R i_a + e, e = -K_e zdot.
            assert!((o.y.v - (r * i_max - k_e * zdot)).abs() < 1e-14);
            assert!((o.y.P_el - o.y.v * i_max).abs() < 1e-14);
            // Below the limit the current is free again.
            m.vars_mut().u.v_in = 1.0;
            run(&mut m, 0.01, 0.5, &[], |_, _| {});
            let free = (1.0 + k_e * zdot) / r;
            assert!((m.vars().y.i_a - free).abs() < 1e-9 && !m.vars().saturated);
        }
    }

    #[test]
    fn counter_emf_opposes_the_motion_the_force_drives() {
        // Positive current = tension, which drives contraction (zdot < 0): then e = -K_e zdot
        // > 0 and the current is reduced to (V - K_e |zdot|)/R.
        let (r, l, k_e, volts, zdot) = (2.0, 0.05, 20.0, 12.0, -0.2);
        let (mut with, _) = init(&[("R", r), ("L", l), ("K_e", k_e)]).unwrap();
        let (mut without, _) = init(&[("R", r), ("L", l)]).unwrap();
        for m in [&mut with, &mut without] {
            let o = m.vars_mut();
            (o.u.v_in, o.u.zdot) = (volts, zdot);
        }
        run(&mut without, 0.01, 0.3, &[], |_, _| {});
        run(&mut with, 0.01, 0.3, &[], |t, m| {
            let exact = (volts + k_e * zdot) / r * (1.0 - (-t * r / l).exp());
            assert!(rel(m.vars().y.i_a, exact) < 1e-12);
        });
        assert!(with.vars().y.i_a < 0.7 * without.vars().y.i_a);
        // A shorted coil is a damper: f = (K_a K_e / R) zdot, dissipating f zdot > 0.
        let (mut short, _) = init(&[("R", r), ("L", 0.0), ("K_e", k_e), ("K_a", 80.0)]).unwrap();
        short.vars_mut().u.zdot = 0.3;
        short.update_outputs(0.0).unwrap();
        assert!((short.vars().y.f - 80.0 * k_e / r * 0.3).abs() < 1e-12);
        assert!(short.vars().y.f * 0.3 > 0.0 && short.vars().y.P_el == 0.0);
    }

    /// i for `L di/dt + R i = a t`, `i(0) = 0`: `(a/R)(t - tau (1 - e^(-t/tau)))`.
    fn ramp_response(a: f64, r: f64, l: f64, t: f64) -> f64 {
        let tau = l / r;
        a / r * (t + tau * (-t / tau).exp_m1())
    }

    #[test]
    fn linear_inputs_with_derivatives_are_exact_at_any_step_size() {
        let (r, l, a) = (2.0, 0.05, 30.0);
        for h in [1e-3, 0.01, 0.05, 0.25] {
            // External voltage ramp v_in = a t.
            let (mut m, _) = init(&[("R", r), ("L", l)]).unwrap();
            run(&mut m, h, 0.5, &[(vr::v_in, a)], |t, m| {
                assert!(rel(m.vars().y.v, a * t) < 1e-12);
                assert!(
                    rel(m.vars().y.i_a, ramp_response(a, r, l, t)) < 1e-12,
                    "h={h} t={t}"
                );
            });
            // The law with a position ramp x = t and the emf from a velocity ramp zdot = -t:
            // v - e = k_1 t - K_e t.
            let (mut m, _) = init(&[
                ("R", r),
                ("L", l),
                ("control_mode", 2.0),
                ("k_1", a),
                ("k_2", 0.0),
                ("k_4", 0.0),
                ("K_e", 5.0),
            ])
            .unwrap();
            run(&mut m, h, 0.5, &[(vr::x, 1.0), (vr::zdot, -1.0)], |t, m| {
                let exact = ramp_response(a - 5.0, r, l, t);
                assert!(rel(m.vars().y.i_a, exact) < 1e-12, "h={h} t={t}");
            });
        }
    }

    #[test]
    fn ideal_generator_follows_the_current_inputs_algebraically() {
        let (mut m, _) = init(&[("R", 4.0), ("L", 0.0), ("K_a", 10.0), ("K_e", 2.0)]).unwrap();
        let o = m.vars_mut();
        (o.u.v_in, o.u.zdot) = (8.0, 0.5);
        m.update_outputs(0.0).unwrap();
        assert_eq!((m.vars().y.i_a, m.vars().y.f), (2.25, 22.5)); // (8 + 2 * 0.5)/4
        // After a step the outputs are those of the inputs at t + h (ramped v_in).
        step(&mut m, 0.0, 0.1, &[(vr::v_in, 10.0)]).unwrap();
        assert_eq!(m.vars().y.i_a, 2.5);
        assert_eq!(m.output_derivative(vr::f, 1, &[]), None);
    }

    #[test]
    fn output_derivative_is_the_armature_equation() {
        let (mut m, _) = init(&[("R", 2.0), ("L", 0.05), ("K_a", 10.0)]).unwrap();
        m.vars_mut().u.v_in = 6.0;
        step(&mut m, 0.0, 0.01, &[]).unwrap();
        let t = 0.01_f64;
        let exact = 6.0 / 0.05 * (-t * 40.0).exp(); // d/dt of (V/R)(1 - e^(-t R/L))
        assert!(rel(m.output_derivative(vr::i_a, 1, &[]).unwrap(), exact) < 1e-12);
        assert!(rel(m.output_derivative(vr::f, 1, &[]).unwrap(), 10.0 * exact) < 1e-12);
    }

    #[test]
    fn bad_parameters_are_errors_naming_the_variable() {
        let message = |params: &[(&str, f64)]| init(params).unwrap_err().0;
        assert!(message(&[("R", 0.0)]).starts_with("R = 0"));
        assert!(message(&[("R", -1.0)]).starts_with("R = -1"));
        assert!(message(&[("L", -0.1)]).starts_with("L = -0.1"));
        assert!(message(&[("k_3", f64::NAN)]).starts_with("k_3 = NaN"));
        assert!(message(&[("K_e", -1.0)]).starts_with("K_e = -1"));
        assert!(message(&[("i_max", -1.0)]).starts_with("i_max = -1"));
        assert!(message(&[("m_plant", -65.0)]).starts_with("m_plant = -65"));
        // Overflowing inputs fail the step, naming the voltage, and leave the state alone.
        let (mut m, _) = init(&[("control_mode", 2.0), ("k_1", 1e300), ("k_4", -1e300)]).unwrap();
        let o = m.vars_mut();
        (o.u.x, o.u.z) = (1e300, 1e300);
        // It may fail on the overflowing inputs; the outputs stay finite either way.
        let _ = m.update_outputs(0.0);
        assert!(m.vars().y.i_a.is_finite() && m.vars().y.v.is_finite());
        let err = step(&mut m, 0.0, 0.01, &[]).unwrap_err().0;
        assert!(err.starts_with("v (start of step)"), "{err}");
        assert_eq!(m.state.i_a, 0.0);
    }

    #[test]
    fn routh_hurwitz_warning_at_initialization() {
        let plant = IsolatorPlant::default();
        let warnings = |design: NormalizedDesign, mode: f64| {
            let mut params = design_parameters(&design, &plant, 100.0, 1.0)
                .unwrap()
                .to_vec();
            params.push(("control_mode", mode));
            let (m, log) = init(&params).unwrap();
            (
                m,
                log.into_iter()
                    .filter(|(s, _)| *s == Severity::Warning)
                    .collect::<Vec<_>>(),
            )
        };
        // The helper's parameters reach the FMU unchanged: its actuator is the physics'
        // realisation of the design (whose round trip `physics::actuator::design` tests with
        // this design), and its plant parameters are the plant's.
        let design = NormalizedDesign {
            mu_x: 0.2,
            zeta_z: 0.1,
            mu_z: -0.1,
            ..Default::default()
        };
        let (m, log) = warnings(design.clone(), 2.0);
        assert!(log.is_empty(), "{log:?}");
        assert_eq!(m.v.act, design.to_params(&plant, 100.0, 1.0).unwrap());
        assert_eq!(
            (m.v.m_plant, m.v.k_plant, m.v.c_plant),
            (plant.m, plant.k, plant.c)
        );
        // nu_x + nu_z < -1 violates the first condition of (2.22).
        let unstable = NormalizedDesign {
            nu_z: -1.7,
            ..Default::default()
        };
        let (_, log) = warnings(unstable.clone(), 2.0);
        assert_eq!(log.len(), 1);
        assert!(
            log[0].1.contains("Routh-Hurwitz") && log[0].1.contains("nu_x + nu_z = -1.2"),
            "{}",
            log[0].1
        );
        // External voltage: the law is not in the loop, nothing to warn about; unknown plant: no check.
        assert!(warnings(unstable.clone(), 1.0).1.is_empty());
        let mut params = design_parameters(&unstable, &plant, 100.0, 1.0)
            .unwrap()
            .to_vec();
        params.extend([("control_mode", 2.0), ("m_plant", 0.0)]);
        assert!(init(&params).unwrap().1.is_empty());
    }
}
