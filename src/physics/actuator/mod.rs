//! Electro-magnetic active force generator of the hybrid SDOF isolator (thesis ch. 2).
//!
//! The generator is a stator (field current `i_f`, lumped with the base) and an armature
//! (lumped with the mass) whose R-L circuit is driven by a control voltage `v`:
//!
//! * force            `f_ca = K_a i_a`, `K_a = A_1 A_2 i_f`                (2.4)-(2.6)
//! * armature circuit `L di_a/dt + R i_a + e = v`                           (2.7)
//! * control law      `v = k_1 x + k_2 xdot + k_3 xddot + k_4 z + k_5 zdot + k_6 zddot` (2.15)
//! * normalized design `G_i = K_a k_i / R`, `tau = L / R`, `tau' = tau w_n`, ... (2.17), (2.18), (2.21)
//! * closed-loop transmissibility (2.16)/(2.20), static ratio (2.29), Routh-Hurwitz limits (2.22).
//!
//! # Sign conventions
//! Motions are measured from static equilibrium, up positive; `z = x - x_1` (2.3) is the
//! extension of the isolator (mass `x` above base `x_1`). The thesis writes the equation of
//! motion (2.1) as `m xddot + f_cp + f_ca = 0` with the passive force `f_cp = k z + c zdot`
//! (2.2): `f_cp` is the spring/damper TENSION (an extension decelerates the mass), and `f_ca`
//! enters in exactly the same way (also row 2 of (2.13): `-K_a/m`). So the thesis's
//! `f_ca = K_a i_a` is already the product's dynamic force, positive in tension: it pulls the
//! mass down and the base up, `m xddot = -k z - c zdot - f_ca`. No sign flip is needed.
//!
//! # Counter-emf (deviation, read this)
//! The thesis neglects the counter-emf (`e = 0`, text after (2.10)) and leaves its sign open.
//! Here `e = -K_e zdot` with `K_e >= 0`. With the tension-positive force the mechanical
//! power the generator delivers to the structure is `-f_ca zdot = -K_a i_a zdot`, which must
//! equal the electrical power `e i_a` absorbed by the emf; so an ideal machine has
//! `e = -K_a zdot`, i.e. `K_e = K_a` (SI units). With this sign a shorted coil (`v = 0`)
//! is a damper, `f_ca = (K_a K_e / R) zdot`. The literal form `e = +K_e zdot` with `K_e > 0`
//! would inject energy (negative damping); it is not offered. Default `K_e = 0` (thesis).
//! In the linear analysis the emf is indistinguishable from relative-velocity feedback:
//! `v - e = ... + (k_5 + K_e) zdot`, which is how [`NormalizedDesign::from_params`] folds it in.
//!
//! # Stepping
//! The armature ODE is linear, so [`ActuatorState::advance_with_voltage`] integrates it exactly
//! over a step in which the demanded voltage and `zdot` vary linearly (first-order hold;
//! zero-order hold is the special case start = end). Amplifier limits (0 = none, the
//! thesis's assumption): the voltage limit `v_max` clamps `v`, and the step is split at the
//! instants where the linear `v(t)` crosses `+-v_max`, so the result stays exact. The current
//! limit `i_max` is modelled as a current-limited amplifier: while the current sits at the limit
//! and the drive `v - e` would push it further (`|v - e| >= R i_max` with the same sign), the
//! amplifier holds `i_a = +-i_max`; the step is split at the instant the drive falls back
//! below `R i_max` (exact). Entering the limit is handled by clamping the current at the end
//! of the (sub)step (documented approximation: inside that step the current is not clamped,
//! so the timing error is at most one step).
//!
//! `L = 0` is the thesis's "ideal" generator (`tau = 0`): the current follows the drive
//! algebraically, `i_a = (v - e) / R`. With acceleration feedback (`k_3`, `k_6`) this is an
//! algebraic loop in co-simulation (v depends on xddot, which depends on `f_ca`); the FMU
//! layer must break it (e.g. delayed acceleration), this module does not.
//!
//! Units SI: N, A, V, Ohm, H, m, s.
#![allow(non_snake_case)]

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};

mod design;
#[cfg(test)]
mod test_support;

pub use design::*;

crate::param_enum! {
    /// Where the control voltage comes from (the FMU parameter `control_mode`).
    pub enum ControlMode: "ControlMode", "Source of the armature control voltage" {
        /// `v = v_in`, an input of the component.
        External = "external", "v = v_in";
        /// The generalized control law (2.15) from the motion signals.
        GeneralLaw = "general_law", "v = k_1 x + k_2 xdot + k_3 xddot + k_4 z + k_5 zdot + k_6 zddot (2.15)";
    }
}

crate::params! {
    /// Parameters of the electro-magnetic force generator and its control law.
    ///
    /// Chapter 2 of the thesis gives no dimensional values (no table): only `tau' = 0.3`
    /// (section 2.5) and normalized gains per figure. The defaults are therefore the section
    /// 2.6.5 design (absolute position, velocity and relative position control (2.32),
    /// `nu_x = 0.5`, `zeta_x = 1.0`, `nu_z = -0.5`, Figs. 2.16/2.17) with `tau' = 0.3`, realised
    /// on the Table 3.1 mass and spring (`m = 65 kg`, `k = 4000 N/m`) with a chosen
    /// `K_a = 100 N/A` and `R = 1 Ohm` (our choice, not the thesis's), see [`default_design`];
    /// the voltage comes from the input until `control_mode` selects the law. See
    /// [`IsolatorPlant`] and [`NormalizedDesign`] for the conversion.
    pub struct ActuatorParams {
        control_mode: ControlMode = ControlMode::External, "", "Source of the control voltage: the input v_in, or the general law (2.15)";
        K_a: f64 = DEFAULT_FORCE_CONSTANT, "N/A", "Force constant K_a = A_1 A_2 i_f (2.4-2.6); the thesis gives no value (our choice)", min = crate::params::POSITIVE;
        R: f64 = DEFAULT_RESISTANCE, "Ohm", "Armature resistance (2.7), > 0; the thesis gives no value (our choice)", min = crate::params::POSITIVE;
        L: f64 = default_design().L, "H", "Armature inductance (2.7), >= 0; 0 = ideal generator (tau = 0). Default: tau' = L w_n / R = 0.3 (section 2.5) on the Table 3.1 plant", min = 0.0;
        K_e: f64 = 0.0, "V.s/m", "Counter-emf constant, e = -K_e zdot (K_e >= 0: a shorted coil damps; K_e = K_a for an ideal machine; 0 = neglected, as in the thesis)", min = 0.0;
        k_1: f64 = default_design().k_1, "V/m", "Absolute position gain (2.15); default nu_x = 0.5 (section 2.6.5)";
        k_2: f64 = default_design().k_2, "V.s/m", "Absolute velocity gain (2.15); default zeta_x = 1 (section 2.6.5)";
        k_3: f64 = default_design().k_3, "V.s2/m", "Absolute acceleration gain (2.15)";
        k_4: f64 = default_design().k_4, "V/m", "Relative position gain (2.15); default nu_z = -0.5 (section 2.6.5)";
        k_5: f64 = default_design().k_5, "V.s/m", "Relative velocity gain (2.15)";
        k_6: f64 = default_design().k_6, "V.s2/m", "Relative acceleration gain (2.15)";
        v_max: f64 = 0.0, "V", "Amplifier voltage limit |v| <= v_max; 0 = none (thesis)", min = 0.0;
        i_max: f64 = 0.0, "A", "Amplifier current limit |i_a| <= i_max; 0 = none (thesis)", min = 0.0;
    }
}

/// `K_a` of the default actuator (N/A): our choice, the thesis gives no value.
pub const DEFAULT_FORCE_CONSTANT: f64 = 100.0;
/// `R` of the default actuator (Ohm): our choice, the thesis gives no value.
pub const DEFAULT_RESISTANCE: f64 = 1.0;

/// The default design of [`ActuatorParams`] (section 2.6.5 on the Table 3.1 plant, with
/// [`DEFAULT_FORCE_CONSTANT`] and [`DEFAULT_RESISTANCE`]), in general-law mode: where the
/// defaults of `L` and the gains `k_i` come from.
pub fn default_design() -> ActuatorParams {
    NormalizedDesign::default().params_unchecked(
        &IsolatorPlant::default(),
        DEFAULT_FORCE_CONSTANT,
        DEFAULT_RESISTANCE,
    )
}

crate::signals! {
    /// The inputs of the generator (the FMU's, also used for their values at the end of a
    /// step): the external voltage and the six instantaneous signals of the control law
    /// (2.15).
    pub struct ControlSignals, list control_signals {
        v_in: "V", "External control voltage, used when control_mode = external (2.7)";
        x: "m", "Absolute displacement of the isolated mass from static equilibrium, up positive (2.15)";
        xdot: "m/s", "Absolute velocity of the isolated mass (2.15)";
        xddot: "m/s2", "Absolute acceleration of the isolated mass (2.15)";
        z: "m", "Relative displacement z = x - x_1, extension positive (2.3, 2.15)";
        zdot: "m/s", "Relative velocity (2.15); also drives the counter-emf e = -K_e zdot";
        zddot: "m/s2", "Relative acceleration (2.15)";
    }
}

crate::signals! {
    /// What the generator publishes at an instant ([`ActuatorParams::outputs`]). Every output
    /// follows the inputs at once (the demanded voltage (2.15) or `v_in`, and `zdot` through
    /// the counter-emf). The initial dependencies name the FMU's parameter groups: `LAW`
    /// (the demanded voltage (2.15) or `v_in`, and its limit `v_max`) and `CIRCUIT` (the
    /// armature circuit (2.7) with its current limit: `R, L, K_e, i_max`).
    pub struct ActuatorOutputs, list actuator_outputs {
        f: "N", "Active force f_ca = K_a i_a, positive in tension: pulls the mass down and the base up (2.6, 2.1)", depends(v_in, x, xdot, xddot, z, zdot, zddot), init(K_a, LAW, CIRCUIT);
        i_a: "A", "Armature current, L di_a/dt + R i_a + e = v (2.7)", depends(v_in, x, xdot, xddot, z, zdot, zddot), init(LAW, CIRCUIT);
        v: "V", "Armature terminal voltage: the demanded voltage clamped to v_max, or R i_a + e while the current limit holds i_a", depends(v_in, x, xdot, xddot, z, zdot, zddot), init(LAW, CIRCUIT);
        P_el: "W", "Electrical power delivered by the amplifier, v i_a", depends(v_in, x, xdot, xddot, z, zdot, zddot), init(LAW, CIRCUIT);
    }
}

/// Which amplifier limits are active at the end of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct LimitStatus {
    /// The demanded voltage exceeds `v_max` (it is clamped).
    pub voltage_limited: bool,
    /// The armature current sits at `+-i_max`.
    pub current_limited: bool,
}

/// The full state of the generator: the armature current `i_a` (A), state `x_3` of (2.10).
/// Zero at static equilibrium (dynamic force zero).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ActuatorState {
    pub i_a: f64,
}

impl ActuatorParams {
    /// Checks every parameter; the error names the thesis symbol, its value and the reason.
    pub fn validate(&self) -> PResult<()> {
        require_positive("K_a", self.K_a)?;
        require_positive("R", self.R)?;
        require_non_negative("L", self.L)?;
        require_non_negative("K_e", self.K_e)?;
        for (name, gain) in [
            ("k_1", self.k_1),
            ("k_2", self.k_2),
            ("k_3", self.k_3),
            ("k_4", self.k_4),
            ("k_5", self.k_5),
            ("k_6", self.k_6),
        ] {
            require_finite(name, gain)?;
        }
        require_non_negative("v_max", self.v_max)?;
        require_non_negative("i_max", self.i_max)
    }

    /// Fast sufficient test for `validate().is_ok()` (a sum of finite numbers that
    /// overflows only makes it fall back to the full `validate`).
    fn looks_valid(&self) -> bool {
        let sum = self.K_a
            + self.R
            + self.L
            + self.K_e
            + self.k_1
            + self.k_2
            + self.k_3
            + self.k_4
            + self.k_5
            + self.k_6
            + self.v_max
            + self.i_max;
        sum.is_finite()
            && self.K_a > 0.0
            && self.R > 0.0
            && self.L >= 0.0
            && self.K_e >= 0.0
            && self.v_max >= 0.0
            && self.i_max >= 0.0
    }

    /// Electrical time constant `tau = L / R` (s), (2.18).
    pub fn tau(&self) -> f64 {
        self.L / self.R
    }

    /// Active force `f_ca = K_a i_a` (N, positive in tension), (2.6).
    pub fn force(&self, i_a: f64) -> f64 {
        self.K_a * i_a
    }

    /// Counter-emf `e = -K_e zdot` (V), the `epsilon` of (2.7); sign: see module doc.
    pub fn counter_emf(&self, zdot: f64) -> f64 {
        -self.K_e * zdot
    }

    /// Demanded (unlimited) control voltage (V): `v_in`, or the general law (2.15).
    pub fn demanded_voltage(&self, s: &ControlSignals) -> f64 {
        match self.control_mode {
            ControlMode::External => s.v_in,
            ControlMode::GeneralLaw => {
                self.k_1 * s.x
                    + self.k_2 * s.xdot
                    + self.k_3 * s.xddot
                    + self.k_4 * s.z
                    + self.k_5 * s.zdot
                    + self.k_6 * s.zddot
            }
        }
    }

    /// Voltage after the amplifier limit, and whether the limit is active (`v_max = 0`: none).
    pub fn limited_voltage(&self, v: f64) -> (f64, bool) {
        if self.v_max > 0.0 && v.abs() >= self.v_max {
            (self.v_max.copysign(v), true)
        } else {
            (v, false)
        }
    }

    /// Current after the amplifier limit, and whether the limit is active (`i_max = 0`: none).
    pub fn limited_current(&self, i_a: f64) -> (f64, bool) {
        if self.i_max > 0.0 && i_a.abs() >= self.i_max {
            (self.i_max.copysign(i_a), true)
        } else {
            (i_a, false)
        }
    }

    /// Drive of the armature circuit `v_limited - e` (V), the right side of (2.7) less `e`.
    fn drive(&self, v_demanded: f64, zdot: f64) -> f64 {
        self.limited_voltage(v_demanded).0 - self.counter_emf(zdot)
    }

    /// Quasi-static current `i_a = (v - e) / R` with both limits applied: the exact current of
    /// the ideal generator (`L = 0`, `tau = 0`, (2.19)), and the steady state for constant
    /// inputs when `L > 0`. Use it to initialise [`ActuatorState`] at equilibrium.
    pub fn quasi_static_current(&self, v_demanded: f64, zdot: f64) -> PResult<(f64, LimitStatus)> {
        self.validate()?;
        require_finite("v", v_demanded)?;
        require_finite("zdot", zdot)?;
        let (i_a, current_limited) = self.limited_current(self.drive(v_demanded, zdot) / self.R);
        let voltage_limited = self.limited_voltage(v_demanded).1;
        Ok((
            i_a,
            LimitStatus {
                voltage_limited,
                current_limited,
            },
        ))
    }

    /// `di_a/dt = (v - e - R i_a) / L` (A/s) from (2.7), for monolithic ODE integration
    /// (voltage limit applied; the current limit is a state constraint the caller must enforce).
    /// Requires `L > 0`.
    pub fn current_rate(&self, i_a: f64, v_demanded: f64, zdot: f64) -> PResult<f64> {
        self.validate()?;
        require_positive("L", self.L)?;
        require_finite("i_a", i_a)?;
        require_finite("v", v_demanded)?;
        require_finite("zdot", zdot)?;
        Ok((self.drive(v_demanded, zdot) - self.R * i_a) / self.L)
    }

    /// The outputs at an instant for the armature current `state` (used when `L > 0`) and
    /// the inputs `s`, with the limits active: the demanded voltage (2.15) or `v_in`
    /// clamped to `v_max`; the current `(v - e) / R` for the ideal generator `L = 0`
    /// ((2.7) with `L = 0`), else the state, clamped to `i_max`; while the current-limited
    /// amplifier holds `i_a` against a drive pushing past the limit, the terminal voltage is
    /// `R i_a + e`; `f_ca = K_a i_a` (2.6) and `P_el = v i_a`. An error if the voltage or the
    /// current is not finite (inputs overflowing the control law).
    #[inline]
    pub fn outputs(
        &self,
        state: &ActuatorState,
        s: &ControlSignals,
    ) -> PResult<(ActuatorOutputs, LimitStatus)> {
        let (v_demand, voltage_limited) = self.limited_voltage(self.demanded_voltage(s));
        let e = self.counter_emf(s.zdot);
        let free_current = if self.L == 0.0 {
            (v_demand - e) / self.R
        } else {
            state.i_a
        };
        let (i_a, current_limited) = self.limited_current(free_current);
        // The current-limited amplifier holds i_a while the drive pushes past the limit.
        let held = current_limited && (v_demand - e - self.R * i_a) * i_a >= 0.0;
        let v = if held { self.R * i_a + e } else { v_demand };
        if !(v.is_finite() && i_a.is_finite()) {
            return Err(overflowed_outputs(v, i_a));
        }
        let outputs = ActuatorOutputs {
            f: self.force(i_a),
            i_a,
            v,
            P_el: v * i_a,
        };
        let limits = LimitStatus {
            voltage_limited,
            current_limited,
        };
        Ok((outputs, limits))
    }
}

/// The error of [`ActuatorParams::outputs`] (out of line: the per-step path never builds it).
#[cold]
#[inline(never)]
fn overflowed_outputs(v: f64, i_a: f64) -> PhysicsError {
    PhysicsError(format!(
        "applied voltage v = {v} V, current i_a = {i_a} A: not finite (inputs overflow the control law)"
    ))
}

/// `1 - (1 - e^-x) / x` for `x > 0`, given `expm1_neg_x = e^-x - 1`: the weight of the
/// voltage ramp in the exact step. Taylor series for small `x`, where the direct form cancels.
fn ramp_weight(x: f64, expm1_neg_x: f64) -> f64 {
    if x < 1e-3 {
        x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x / 120.0)))
    } else {
        1.0 + expm1_neg_x / x
    }
}

/// Exact solution of `L di/dt + R i = u(t)` (2.7) after `dt`, for `u` linear from `u_a` to
/// `u_b`, `L > 0`, `dt >= 0`:
/// `i = i_0 E + (u_a/R)(1 - E) + ((u_b - u_a)/R)(1 - (1 - E)/x)`, `E = e^-x`, `x = dt R/L`.
/// Written with one `expm1` so it stays accurate for `x -> 0` and tends to `u_b / R` (the
/// algebraic `L = 0` case) for `x -> infinity`; an overflowing `x = inf` gives exactly that.
/// (`E = 1 + expm1(-x)` has an absolute error of ~1e-16, harmless as it multiplies `i_0`.)
fn free_response(L: f64, R: f64, i_0: f64, dt: f64, u_a: f64, u_b: f64) -> f64 {
    let x = dt * R / L;
    if x == 0.0 {
        return i_0;
    }
    let expm1_neg_x = (-x).exp_m1();
    let decay = 1.0 + expm1_neg_x;
    let rise = -expm1_neg_x;
    i_0 * decay + (u_a / R) * rise + ((u_b - u_a) / R) * ramp_weight(x, expm1_neg_x)
}

impl ActuatorState {
    /// Advances the armature current over `h` seconds with the control law evaluated from
    /// the signals at the start and at the end of the step (linear in between); see
    /// [`ActuatorState::advance_with_voltage`]. Implements (2.7) with (2.15).
    pub fn advance(
        &mut self,
        p: &ActuatorParams,
        h: f64,
        start: &ControlSignals,
        end: &ControlSignals,
    ) -> PResult<LimitStatus> {
        self.advance_with_voltage(
            p,
            h,
            p.demanded_voltage(start),
            p.demanded_voltage(end),
            start.zdot,
            end.zdot,
        )
    }

    /// Integrates (2.7) exactly over `h` seconds when the demanded voltage goes linearly from
    /// `v_start` to `v_end` and the relative velocity from `zdot_start` to `zdot_end`. The step
    /// is split where `v` crosses `+-v_max` and where a held current leaves `+-i_max` (see
    /// the module doc); limits are reported at the end of the step. For `L = 0` the current
    /// is algebraic, `(v - e)/R` at the step end. On error the state is unchanged.
    pub fn advance_with_voltage(
        &mut self,
        p: &ActuatorParams,
        h: f64,
        v_start: f64,
        v_end: f64,
        zdot_start: f64,
        zdot_end: f64,
    ) -> PResult<LimitStatus> {
        // Cheap combined test first (the FMU budget is ~100 ns per step); the detailed
        // checks only run to name the offending variable.
        let inputs_finite = (h + self.i_a + v_start + v_end + zdot_start + zdot_end).is_finite();
        if !(inputs_finite && h >= 0.0 && p.looks_valid()) {
            p.validate()?;
            require_non_negative("h", h)?;
            require_finite("i_a", self.i_a)?;
            require_finite("v (start of step)", v_start)?;
            require_finite("v (end of step)", v_end)?;
            require_finite("zdot (start of step)", zdot_start)?;
            require_finite("zdot (end of step)", zdot_end)?;
        }

        // Fractions of the step where the linear v(t) crosses -v_max or +v_max: inside each
        // piece the limited drive is linear, so the exact solution applies piecewise.
        let mut cuts = [0.0, 1.0, 1.0, 1.0];
        let mut n_cuts = 1;
        if p.v_max > 0.0 && v_end != v_start {
            for level in [-p.v_max, p.v_max] {
                let fraction = (level - v_start) / (v_end - v_start);
                if fraction > 0.0 && fraction < 1.0 {
                    cuts[n_cuts] = fraction;
                    n_cuts += 1;
                }
            }
            if n_cuts == 3 && cuts[1] > cuts[2] {
                cuts.swap(1, 2);
            }
        }
        cuts[n_cuts] = 1.0;

        let drive_at = |fraction: f64| {
            if fraction == 1.0 {
                p.drive(v_end, zdot_end)
            } else {
                p.drive(
                    v_start + (v_end - v_start) * fraction,
                    zdot_start + (zdot_end - zdot_start) * fraction,
                )
            }
        };

        let mut i_a = self.i_a;
        let mut current_limited = false;
        for piece in 0..n_cuts {
            let (a, b) = (cuts[piece], cuts[piece + 1]);
            (i_a, current_limited) = advance_piece(p, i_a, (b - a) * h, drive_at(a), drive_at(b));
        }
        if !i_a.is_finite() {
            return Err(PhysicsError(format!(
                "i_a = {i_a}: armature current overflowed (v from {v_start} to {v_end} V)"
            )));
        }
        self.i_a = i_a;
        Ok(LimitStatus {
            voltage_limited: p.limited_voltage(v_end).1,
            current_limited,
        })
    }
}

/// One piece with a linear drive `u_a -> u_b` over `dt`, with the current-limited amplifier.
fn advance_piece(p: &ActuatorParams, i_0: f64, dt: f64, u_a: f64, u_b: f64) -> (f64, bool) {
    if p.L == 0.0 {
        return p.limited_current(u_b / p.R);
    }
    if p.i_max > 0.0 && i_0.abs() >= p.i_max && dt > 0.0 {
        let sign = 1.0_f64.copysign(i_0);
        let holding_drive = sign * p.R * p.i_max;
        let push_a = sign * (u_a - holding_drive);
        let push_b = sign * (u_b - holding_drive);
        if push_a >= 0.0 {
            if push_b >= 0.0 {
                return (sign * p.i_max, true);
            }
            // Held until the drive falls back to R i_max, then free from the limit.
            let held = dt * push_a / (push_a - push_b);
            let i = free_response(p.L, p.R, sign * p.i_max, dt - held, holding_drive, u_b);
            return p.limited_current(i);
        }
    }
    p.limited_current(free_response(p.L, p.R, i_0, dt, u_a, u_b))
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;

    #[test]
    fn voltage_step_gives_exponential_rise_and_force() {
        let p = coil(2.0, 0.05); // tau = 25 ms
        let V = 12.0;
        for t in [1e-4, 0.01, 0.05, 0.2] {
            let expected = (V / p.R) * (1.0 - (-t * p.R / p.L).exp());
            let mut s = ActuatorState::default();
            s.advance_with_voltage(&p, t, V, V, 0.0, 0.0).unwrap();
            assert!(
                rel_diff(s.i_a, expected) < 1e-13,
                "t={t}: {} vs {expected}",
                s.i_a
            );
            assert!(
                rel_diff(
                    advance_in_substeps(&p, 0.0, t, 13, (V, V), (0.0, 0.0)),
                    expected
                ) < 1e-12
            );
            assert_eq!(p.force(s.i_a), 40.0 * s.i_a);
        }
    }

    #[test]
    fn linear_voltage_step_is_exact_against_fine_rk4() {
        let mut p = coil(2.0, 0.05);
        p.K_e = 5.0;
        let (h, v, zd) = (0.1, (3.0, -7.0), (0.2, -0.4));
        let drive = |t: f64| {
            let f = t / h;
            (v.0 + (v.1 - v.0) * f) + p.K_e * (zd.0 + (zd.1 - zd.0) * f)
        };
        let reference = rk4(&p, 0.7, h, 4000, drive);
        let exact = advance_in_substeps(&p, 0.7, h, 1, v, zd);
        assert!(rel_diff(exact, reference) < 1e-11, "{exact} vs {reference}");
    }

    #[test]
    fn result_is_independent_of_step_splitting() {
        // Slow (x = hR/L tiny, series branch), moderate, and stiff circuits; with a voltage
        // limit crossed twice inside the interval.
        for (L, v_max) in [
            (50.0, 0.0),
            (0.05, 0.0),
            (1e-6, 0.0),
            (0.05, 4.0),
            (2.0, 4.0),
        ] {
            let mut p = coil(2.0, L);
            p.K_e = 3.0;
            p.v_max = v_max;
            let one = advance_in_substeps(&p, -0.3, 0.1, 1, (9.0, -6.0), (0.5, -0.1));
            for n in [2, 7, 1000] {
                let many = advance_in_substeps(&p, -0.3, 0.1, n, (9.0, -6.0), (0.5, -0.1));
                assert!(
                    rel_diff(one, many) < 1e-12,
                    "L={L} v_max={v_max} n={n}: {one} vs {many}"
                );
            }
        }
    }

    #[test]
    fn general_law_computes_voltage_from_its_inputs() {
        let mut p = coil(1.0, 0.01);
        p.control_mode = ControlMode::GeneralLaw;
        (p.k_1, p.k_2, p.k_3, p.k_4, p.k_5, p.k_6) = (2.0, -3.0, 0.5, 7.0, 11.0, -0.25);
        let s = ControlSignals {
            v_in: 99.0,
            x: 0.01,
            xdot: -0.2,
            xddot: 3.0,
            z: 0.004,
            zdot: 0.1,
            zddot: -8.0,
        };
        let expected =
            2.0 * 0.01 + (-3.0) * (-0.2) + 0.5 * 3.0 + 7.0 * 0.004 + 11.0 * 0.1 + (-0.25) * (-8.0);
        assert!(rel_diff(p.demanded_voltage(&s), expected) < 1e-15);
        p.control_mode = ControlMode::External;
        assert_eq!(p.demanded_voltage(&s), 99.0);
        // advance() with constant signals reaches (v - e)/R.
        p.control_mode = ControlMode::GeneralLaw;
        let mut state = ActuatorState::default();
        state.advance(&p, 10.0, &s, &s).unwrap();
        assert!(rel_diff(state.i_a, expected / p.R) < 1e-12);
    }

    #[test]
    fn voltage_limit_clips_v() {
        let mut p = coil(2.0, 0.05);
        p.v_max = 24.0;
        let mut s = ActuatorState::default();
        let status = s
            .advance_with_voltage(&p, 5.0, 100.0, 100.0, 0.0, 0.0)
            .unwrap();
        assert!(status.voltage_limited && !status.current_limited);
        assert!(rel_diff(s.i_a, 24.0 / 2.0) < 1e-12);
        // A ramp crossing the limit inside one step equals RK4 on the clipped voltage.
        let h = 0.1;
        let clipped = |t: f64| (-30.0 + 600.0 * t).clamp(-24.0, 24.0);
        let mut s = ActuatorState::default();
        let status = s
            .advance_with_voltage(&p, h, -30.0, 30.0, 0.0, 0.0)
            .unwrap();
        assert!(status.voltage_limited);
        // RK4 on a kinked input is only second order at the kinks: a fine grid suffices.
        assert!(rel_diff(s.i_a, rk4(&p, 0.0, h, 200_000, clipped)) < 1e-8);
        assert_eq!(p.limited_voltage(-30.0), (-24.0, true));
        assert_eq!(p.limited_voltage(10.0), (10.0, false));
    }

    #[test]
    fn current_limit_clips_and_releases_at_the_right_time() {
        let mut p = coil(2.0, 0.05);
        p.i_max = 5.0;
        let mut s = ActuatorState::default();
        let status = s
            .advance_with_voltage(&p, 1.0, 40.0, 40.0, 0.0, 0.0)
            .unwrap();
        assert_eq!((s.i_a, status.current_limited), (5.0, true));
        // From the limit, v falls 40 -> 0 over 0.1 s: held until v = R i_max = 10 V at
        // t = 0.075 s, then the free response with slope s = -400 V/s for 0.025 s.
        let (tau, slope) = (p.L / p.R, -400.0);
        let particular = |u: f64| (u - tau * slope) / p.R;
        let expected = particular(0.0) + (5.0 - particular(10.0)) * (-0.025 / tau).exp();
        let status = s
            .advance_with_voltage(&p, 0.1, 40.0, 0.0, 0.0, 0.0)
            .unwrap();
        assert!(!status.current_limited);
        assert!(rel_diff(s.i_a, expected) < 1e-12, "{} vs {expected}", s.i_a);
        assert!(
            rel_diff(
                advance_in_substeps(&p, 5.0, 0.1, 1000, (40.0, 0.0), (0.0, 0.0)),
                expected
            ) < 1e-12
        );
        // Negative limit, ideal generator.
        p.L = 0.0;
        let (i, status) = p.quasi_static_current(-100.0, 0.0).unwrap();
        assert_eq!((i, status.current_limited), (-5.0, true));
    }

    #[test]
    fn counter_emf_reduces_current_and_dissipates() {
        let mut p = coil(2.0, 0.05);
        p.K_e = p.K_a; // ideal machine
        // Tension current (v > 0) while the ends approach (zdot < 0): the emf opposes it.
        let (v, zdot) = (10.0, -0.1);
        let mut s = ActuatorState::default();
        s.advance_with_voltage(&p, 10.0, v, v, zdot, zdot).unwrap();
        assert!(rel_diff(s.i_a, (v + p.K_e * zdot) / p.R) < 1e-12);
        assert!(rel_diff(s.i_a, 3.0) < 1e-12); // (10 - 4)/2 < 10/2
        // Shorted coil: a damper, c_e = K_a K_e / R, mechanical power in = R i^2.
        for zdot in [0.3, -0.2] {
            let (i, _) = p.quasi_static_current(0.0, zdot).unwrap();
            let force = p.force(i);
            assert!(rel_diff(force, p.K_a * p.K_e / p.R * zdot) < 1e-14);
            assert!(force * zdot > 0.0);
            assert!(rel_diff(force * zdot, p.R * i * i) < 1e-14);
        }
    }

    #[test]
    fn small_inductance_tends_to_the_ideal_generator() {
        let ideal = coil(2.0, 0.0);
        let (h, v, zd) = (1e-3, (3.0, 5.0), (0.0, 0.0));
        let algebraic = advance_in_substeps(&ideal, 0.4, h, 1, v, zd);
        assert_eq!(algebraic, 2.5);
        let mut previous_gap = f64::INFINITY;
        for L in [1e-6, 1e-9, 1e-12, 1e-200, 5e-324] {
            let i = advance_in_substeps(&coil(2.0, L), 0.4, h, 1, v, zd);
            let gap = (i - algebraic).abs();
            // Leading lag term: tau (dv/dt) / R = (L/R)(2000)/2.
            assert!(
                gap <= L / 2.0 * 2000.0 / 2.0 * 1.000001 + 1e-15,
                "L={L}: gap {gap}"
            );
            assert!(gap <= previous_gap);
            previous_gap = gap;
        }
        // h = 0 leaves the state unchanged; L = 0 with h = 0 is algebraic.
        assert_eq!(
            advance_in_substeps(&coil(2.0, 0.05), 0.4, 0.0, 1, v, zd),
            0.4
        );
        assert_eq!(advance_in_substeps(&ideal, 0.4, 0.0, 1, v, zd), 2.5);
    }

    #[test]
    fn bad_input_is_an_error_naming_the_variable() {
        let message = |r: PResult<()>| r.unwrap_err().0;
        let mut p = coil(0.0, 0.1);
        assert!(message(p.validate()).starts_with("R = 0"));
        p = coil(1.0, -1.0);
        assert!(message(p.validate()).starts_with("L = -1"));
        p = coil(1.0, 0.1);
        p.k_3 = f64::NAN;
        assert!(message(p.validate()).starts_with("k_3 = NaN"));
        p.k_3 = 0.0;
        p.K_e = -1.0;
        assert!(message(p.validate()).starts_with("K_e = -1"));
        p.K_e = 0.0;
        let mut s = ActuatorState { i_a: 1.0 };
        let err = s
            .advance_with_voltage(&p, 0.01, f64::NAN, 1.0, 0.0, 0.0)
            .unwrap_err();
        assert!(err.0.starts_with("v (start of step) = NaN"));
        assert!(
            s.advance_with_voltage(&p, -0.01, 1.0, 1.0, 0.0, 0.0)
                .unwrap_err()
                .0
                .starts_with("h = -0.01")
        );
        assert_eq!(s.i_a, 1.0);
        // Finite but overflowing: V / R > f64::MAX.
        let (huge, small_R) = (
            f64::MAX,
            ActuatorParams {
                R: 1e-3,
                ..p.clone()
            },
        );
        assert!(
            s.advance_with_voltage(&small_R, 0.01, huge, huge, 0.0, 0.0)
                .is_err()
        );
        assert_eq!(s.i_a, 1.0);
        assert!(ActuatorParams::default().validate().is_ok());
        assert!(
            NormalizedDesign {
                tau_prime: -0.1,
                ..Default::default()
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn state_and_params_round_trip_bit_exactly() {
        let p = ActuatorParams {
            v_max: 12.5,
            i_max: 0.1 + 0.2,
            ..ActuatorParams::default()
        };
        let s = ActuatorState {
            i_a: std::f64::consts::PI * 1e-7,
        };
        let back: ActuatorParams = postcard::from_bytes(&postcard::to_stdvec(&p).unwrap()).unwrap();
        let back_state: ActuatorState =
            postcard::from_bytes(&postcard::to_stdvec(&s).unwrap()).unwrap();
        assert_eq!(back, p);
        assert_eq!(back_state.i_a.to_bits(), s.i_a.to_bits());
    }
}
