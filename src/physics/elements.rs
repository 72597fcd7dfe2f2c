//! Element laws shared by the chapters: the one place where each law of the thesis that more
//! than one model uses is written. Every chapter's model calls these functions; none keeps a
//! copy.
//!
//! | element | thesis equations | used by |
//! |---|---|---|
//! | gravity [`G`] | (3.5), (6.13), (6.136), Table 5.1 loads | dampers, struts, tires, roll plane |
//! | polytropic gas [`polytropic_pressure`], [`polytropic_pressure_at_change`], [`polytropic_volume`] | (3.6), (3.19), (4.43), (6.15), (6.34), (6.35), (6.70), (6.119) | ch. 3, 4, 6 |
//! | turbulent orifice [`OrificeLaw`], [`jet_velocity`] | (3.11), (3.12), (4.12), (4.14), (4.16), (6.57), (6.58), (6.88)-(6.91) | ch. 3, 4, 6 |
//! | relief-valve port [`port_opening_area`] | (4.31)-(4.40) | ch. 4, 6 |
//! | spool seat and stop [`stop_contact_force`] | none (the thesis has no stops) | ch. 4, 6 |
//! | liquid compliance [`effective_bulk_modulus`], [`liquid_pressure_rate`] | (4.18)-(4.26), (6.115)-(6.122) | ch. 4, 6 |
//!
//! Pressures are absolute wherever a gas law is evaluated; a caller working in gauge
//! pressure adds `p_at` before the call (chapter 6 does).
#![allow(non_snake_case)]

use super::error::{PResult, PhysicsError, require_positive};
use std::f64::consts::PI;

/// Acceleration of gravity `g` (m/s^2) of every model: the static balances (3.5), (6.13),
/// (6.30), the strut loads `W = m_1 g / 2` of Table 6.1, the tire loads of Tables 5.1, 6.1
/// and the gravity moment of (6.136).
///
/// The thesis names `g` but never states its value. We use 9.81 m/s^2, the rounded value
/// of engineering practice (and of the thesis era's textbooks), rather than the standard
/// gravity 9.80665 m/s^2: the two differ by 3.4e-4 relative, less than local gravity varies
/// over the earth (9.78-9.83 m/s^2) and far below the precision of any thesis table, and
/// 9.81 is the value the chapter-3, 4 and 6 models, their SciPy references
/// (`benches/*_scipy.py`), the Python tests and the example systems already used. (Before
/// this constant existed, the tire and roll-plane defaults used 9.80665.)
pub const G: f64 = 9.81;

// ---------------------------------------------------------------------------------------
// Polytropic gas
// ---------------------------------------------------------------------------------------

/// Polytropic gas law `p V^gamma = p_ref V_ref^gamma` on ABSOLUTE pressure, (3.6), (3.19),
/// (4.43), (6.15), (6.21), (6.70), (6.119): the pressure at volume `V` and its slope,
/// `(p, dp/dV)` with `p = p_ref (V_ref / V)^gamma`, `dp/dV = -gamma p / V`.
/// The caller checks `V > 0` (a collapsed gas volume is a model-specific error).
#[inline]
pub fn polytropic_pressure(p_ref: f64, V_ref: f64, V: f64, gamma: f64) -> (f64, f64) {
    let p = p_ref * (V_ref / V).powf(gamma);
    (p, -gamma * p / V)
}

/// [`polytropic_pressure`] at `V = V_ref + dV`, written for the right-hand sides of the stiff
/// models, whose gas volume stays near its static value: `p = p_ref exp(-gamma ln(1 + dV /
/// V_ref))`, `dp/dV = -gamma p / V`. The same law to round-off (a few ulp: `ln_1p` of the small
/// relative change keeps every bit that `V_ref / V` rounds away), and cheaper: glibc's `exp`
/// and `log1p` cost 99 instructions per call against 124 for its `pow` (callgrind of a loop
/// over volumes within 10 % of `V_ref`). The caller checks `V > 0`.
#[inline]
pub fn polytropic_pressure_at_change(p_ref: f64, V_ref: f64, dV: f64, gamma: f64) -> (f64, f64) {
    let p = p_ref * (-gamma * (dV / V_ref).ln_1p()).exp();
    (p, -gamma * p / (V_ref + dV))
}

/// Inverse of [`polytropic_pressure`]: the gas volume at ABSOLUTE pressure `p` of a charge
/// `(p_ref, V_ref)`, `V = V_ref (p_ref / p)^(1/gamma)`, (3.7), (6.15), (6.34), (6.35).
/// Error when `p` is not positive.
pub fn polytropic_volume(p_ref: f64, V_ref: f64, p: f64, gamma: f64) -> PResult<f64> {
    if p.is_nan() || p <= 0.0 {
        return Err(PhysicsError(format!(
            "absolute gas pressure p = {p} Pa: must be positive"
        )));
    }
    Ok(V_ref * (p_ref / p).powf(1.0 / gamma))
}

// ---------------------------------------------------------------------------------------
// Orifice
// ---------------------------------------------------------------------------------------

/// Turbulent orifice flow (3.11), (3.12), (4.12), (4.14), (4.16), (6.57), (6.58),
/// (6.88)-(6.91): `Q = C_d a u` with the jet velocity `u` of `dp = (rho/2) u |u|`, so that
/// `dp Q >= 0` (the orifice always dissipates). For `n` identical orifices pass `a = n a_1`.
///
/// Regularization (deviation, off when `u_t = 0`): `dp = (rho/2) u (|u| + u_t)`, a laminar
/// (viscous, linear) loss in series with the turbulent (quadratic) loss. Below the jet
/// velocity `u_t` the law is linear with the finite resistance `rho u_t / 2`, so the flow is
/// C^1 in `dp` with finite slope at `dp = 0` (the pure law has infinite slope there, which
/// a Newton-based stiff solver cannot use); above it the relative change of `dp` is
/// `u_t/|u|`. Choose `u_t` with [`laminar_transition_velocity`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrificeLaw {
    /// Fluid density `rho` (kg/m^3).
    pub rho: f64,
    /// Discharge coefficient `C_d`.
    pub C_d: f64,
    /// Total flow area `a` (m^2).
    pub a: f64,
    /// Laminar-turbulent transition jet velocity `u_t` (m/s); 0 = the thesis's law.
    pub u_t: f64,
}

impl OrificeLaw {
    /// Pressure drop `dp` (Pa) for the flow `Q` (m^3/s): the inverse of (3.11), (3.12),
    /// `dp = (rho/2) u (|u| + u_t)` with `u = Q / (C_d a)`; same sign as `Q`.
    #[inline]
    pub fn pressure_drop(&self, Q: f64) -> f64 {
        let u = Q / (self.C_d * self.a);
        0.5 * self.rho * u * (u.abs() + self.u_t)
    }

    /// `d(dp)/dQ` of [`OrificeLaw::pressure_drop`]: `(rho/2)(2|u| + u_t)/(C_d a)`.
    #[inline]
    pub fn pressure_drop_slope(&self, Q: f64) -> f64 {
        let u = Q / (self.C_d * self.a);
        0.5 * self.rho * (2.0 * u.abs() + self.u_t) / (self.C_d * self.a)
    }

    /// Flow `Q` (m^3/s) under the pressure drop `dp` (Pa): (3.11), (3.12),
    /// `Q = C_d a sqrt(2|dp|/rho) sgn(dp)`, or with `u_t > 0` the exact inverse of
    /// [`OrificeLaw::pressure_drop`] (see [`jet_velocity`]).
    #[inline]
    pub fn flow(&self, dp: f64) -> f64 {
        self.C_d * self.a * jet_velocity(self.rho, dp, self.u_t).0
    }
}

/// Jet velocity `u` (m/s) of the orifice law of [`OrificeLaw`] (`Q = C_d a u`,
/// `dp = (rho/2) u (|u| + u_t)`) for the pressure drop `dp`, and `du/d(dp)`. Written in the
/// cancellation-free form `u = 4 q / (u_t + sqrt(u_t^2 + 8 q)) sgn(dp)`, `q = |dp| / rho`.
/// `du/d(dp)` is infinite at `dp = 0` when `u_t = 0`.
#[inline]
pub fn jet_velocity(rho: f64, dp: f64, u_t: f64) -> (f64, f64) {
    let q = dp.abs() / rho;
    let u = dp.signum() * 4.0 * q / (u_t + (u_t * u_t + 8.0 * q).sqrt());
    let u = if dp == 0.0 { 0.0 } else { u };
    (u, 1.0 / (0.5 * rho * (2.0 * u.abs() + u_t)))
}

/// Jet velocity `u_t = Re_t nu_k / d` (m/s) at which the orifice Reynolds number reaches
/// `Re_t`, with the hydraulic diameter `d = sqrt(4 a / pi)` of one orifice of area `a`, for
/// the regularization of [`OrificeLaw`] (not in the thesis). The thesis judges laminar
/// against turbulent flow by the Reynolds number (6.44); with `Re_t = 10` and
/// `nu_k = 2e-5 m^2/s` (a damper oil of `rho = 797 kg/m^3` at ~16 mPa s; the thesis gives no
/// viscosity for chapter 3) for `a_1 = 1.35e-5 m^2` (d = 4.1 mm) this gives
/// `u_t ~ 0.05 m/s`, a transition pressure drop `rho u_t^2 ~ 2 Pa` and, through the piston
/// orifices of Table 3.1, a relative velocity `u_t n C_d1 a_1 / A_p ~ 1 mm/s`: far below
/// the velocities of interest (0.1-1 m/s).
pub fn laminar_transition_velocity(Re_t: f64, nu_k: f64, a: f64) -> PResult<f64> {
    require_positive("Re_t", Re_t)?;
    require_positive("nu_k", nu_k)?;
    require_positive("a (orifice area)", a)?;
    Ok(Re_t * nu_k / (4.0 * a / PI).sqrt())
}

/// Regularized square-root orifice law per unit effective area `C_d a`: returns
/// `(g, dg/dp)` with `Q = C_d a g(p)`, `g = sqrt(2/rho) p / (p^2 + p_lam^2)^(1/4)`.
///
/// Regularization (not in the thesis), used by the compliant chapter-6 struts: (6.88)-(6.91)
/// have an infinite slope at `p = 0`, which a Newton-based stiff solver cannot use. Below
/// `|p| ~ p_lam` the law turns linear (conductance `sqrt(2/rho)/sqrt(p_lam)`), above it
/// approaches the square root with relative flow error `< (p_lam/p)^2 / 4` (0.25 % at
/// `p = 10 p_lam`). `g` is odd and increasing, so the orifice still always dissipates.
pub fn regularized_orifice_flow(p: f64, rho: f64, p_lam: f64) -> (f64, f64) {
    let k = (2.0 / rho).sqrt();
    let s = p * p + p_lam * p_lam;
    // s^(1/4) by two square roots (correctly rounded, 27 instructions against 148 for
    // `powf(0.25)`, callgrind), s^(5/4) = s s^(1/4).
    let q = s.sqrt().sqrt();
    let g = k * p / q;
    let dg = k * (0.5 * p * p + p_lam * p_lam) / (s * q);
    (g, dg)
}

// ---------------------------------------------------------------------------------------
// Relief valve
// ---------------------------------------------------------------------------------------

/// Port opening area `a_e` (m^2) and its slope `da_e/ds` (m) for the spool travel `s` beyond
/// the overlap (`s = |y| - Y_0`, (4.15)), (4.31)-(4.40), a slot of two arcs of radius `R_r`
/// joined by straight edges `L_r` apart: (A) circular segment `0 < s <= R_r`,
/// (B) rectangle `R_r < s <= L_r + R_r`, (C) second arc `L_r + R_r < s <= L_r + 2 R_r`,
/// (D) fully open. `a_e = 0` for `s <= 0`. `alpha_1 = atan(x_2/x_1)` (4.34) and
/// `alpha_2 = atan(x_4/x_3)` (4.39) are evaluated with `atan2`, which equals them on their
/// regimes and stays finite at `x_1 = 0`, `x_3 = 0`. The slope is the chord length (2 x_2,
/// 2 R_r, 2 x_4, 0), so `a_e` is C^1 across the regime boundaries (tested) and grows like
/// `s^(3/2)` from the opening edge: the valve threshold needs no regularization.
pub fn port_opening_area(s: f64, R_r: f64, L_r: f64) -> (f64, f64) {
    if s <= 0.0 {
        (0.0, 0.0)
    } else if s <= R_r {
        let x_1 = R_r - s; // (4.32)
        let x_2 = (R_r * R_r - x_1 * x_1).max(0.0).sqrt(); // (4.33)
        let alpha_1 = x_2.atan2(x_1); // (4.34)
        (alpha_1 * R_r * R_r - x_1 * x_2, 2.0 * x_2) // (4.31)
    } else if s <= L_r + R_r {
        (0.5 * PI * R_r * R_r + 2.0 * R_r * (s - R_r), 2.0 * R_r) // (4.35)
    } else if s <= L_r + 2.0 * R_r {
        let x_3 = s - (L_r + R_r); // (4.37)
        let x_4 = (R_r * R_r - x_3 * x_3).max(0.0).sqrt(); // (4.38)
        let alpha_2 = x_4.atan2(x_3); // (4.39)
        (
            PI * R_r * R_r - (alpha_2 * R_r * R_r - x_3 * x_4) + 2.0 * R_r * L_r,
            2.0 * x_4,
        ) // (4.36)
    } else {
        (PI * R_r * R_r + 2.0 * R_r * L_r, 0.0) // (4.40)
    }
}

/// Penetration over which the contact damping of [`stop_contact_force`] ramps in (m).
pub const CONTACT_DAMPING_RAMP: f64 = 1e-6;

/// One-sided contact force (N, pushing out of the contact) of a spool seat or travel stop,
/// which the thesis does not model (its spools travel freely), for a penetration `delta` (m)
/// and penetration rate `delta_dot` (m/s), with its partial derivatives:
/// `f = max(0, k_stop delta + c_stop delta_dot delta/(delta + CONTACT_DAMPING_RAMP))` for
/// `delta > 0`, else 0. Continuous in `(delta, delta_dot)`; never pulls (no sticking).
/// `c_stop = 0` gives the undamped penalty spring `k_stop delta`.
/// Returns `(f, df/ddelta, df/ddelta_dot)`.
#[inline]
pub fn stop_contact_force(delta: f64, delta_dot: f64, k_stop: f64, c_stop: f64) -> (f64, f64, f64) {
    if delta <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let ramp = delta / (delta + CONTACT_DAMPING_RAMP);
    let dramp = CONTACT_DAMPING_RAMP / (delta + CONTACT_DAMPING_RAMP).powi(2);
    let f = k_stop * delta + c_stop * delta_dot * ramp;
    if f <= 0.0 {
        (0.0, 0.0, 0.0)
    } else {
        (f, k_stop + c_stop * delta_dot * dramp, c_stop * ramp)
    }
}

// ---------------------------------------------------------------------------------------
// Liquid compliance
// ---------------------------------------------------------------------------------------

/// Effective bulk modulus of a chamber from container and fluid moduli, (4.19), (4.24):
/// `1/beta_e = 1/beta_c + 1/beta_fluid`.
pub fn effective_bulk_modulus(beta_c: f64, beta_fluid: f64) -> PResult<f64> {
    require_positive("beta_c", beta_c)?;
    require_positive("beta_1 (fluid)", beta_fluid)?;
    Ok(1.0 / (1.0 / beta_c + 1.0 / beta_fluid))
}

/// Pressure rate of a liquid-filled chamber of volume `V` and effective bulk modulus
/// `beta_e` under the net volume inflow `Q_net` (inflow minus the rate of the chamber's
/// geometric volume), (4.21), (4.26), (6.115)-(6.118): `dp/dt = beta_e / V Q_net`.
#[inline]
pub fn liquid_pressure_rate(beta_e: f64, V: f64, Q_net: f64) -> f64 {
    beta_e / V * Q_net
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn polytropic_law_and_its_inverse() {
        // p V^gamma constant; the slope by central differences; the inverse maps back.
        let (p_a, V_a, gamma) = (15e5, 3.0e-4, 1.4);
        for V in [1e-4, 3.0e-4, 9e-4] {
            let (p, dp) = polytropic_pressure(p_a, V_a, V, gamma);
            assert!(rel(p * V.powf(gamma), p_a * V_a.powf(gamma)) < 1e-13);
            let h = 1e-9 * V;
            let fd = (polytropic_pressure(p_a, V_a, V + h, gamma).0
                - polytropic_pressure(p_a, V_a, V - h, gamma).0)
                / (2.0 * h);
            assert!(rel(fd, dp) < 1e-6, "V = {V}");
            assert!(rel(polytropic_volume(p_a, V_a, p, gamma).unwrap(), V) < 1e-13);
            // The form for the stiff right-hand sides: the same law to a few ulp.
            let (p_c, dp_c) = polytropic_pressure_at_change(p_a, V_a, V - V_a, gamma);
            assert!(rel(p_c, p) < 8.0 * f64::EPSILON, "V = {V}: {p_c} vs {p}");
            assert!(
                rel(dp_c, dp) < 8.0 * f64::EPSILON,
                "V = {V}: {dp_c} vs {dp}"
            );
        }
        // Near the static volume, where the stiff models evaluate it.
        for k in -50..=50 {
            let dV = V_a * 1e-3 * k as f64;
            let (p, _) = polytropic_pressure(p_a, V_a, V_a + dV, gamma);
            let (p_c, _) = polytropic_pressure_at_change(p_a, V_a, dV, gamma);
            assert!(rel(p_c, p) < 4.0 * f64::EPSILON, "dV = {dV}: {p_c} vs {p}");
        }
        // Isothermal gamma = 1: Boyle's law.
        assert!(rel(polytropic_volume(2e5, 1e-3, 4e5, 1.0).unwrap(), 5e-4) < 1e-15);
        let err = polytropic_volume(p_a, V_a, -1.0, gamma).unwrap_err().0;
        assert!(err.contains("must be positive"), "{err}");
    }

    #[test]
    fn regularized_orifice_law_is_invertible_and_tends_to_the_thesis_law() {
        let law = |u_t| OrificeLaw {
            rho: 797.0,
            C_d: 0.7,
            a: 4.0 * 1.35e-5,
            u_t,
        };
        for u_t in [0.0, 0.05] {
            for Q in [-2e-3, -1e-7, 3e-9, 4e-4] {
                let o = law(u_t);
                let dp = o.pressure_drop(Q);
                assert!(dp * Q > 0.0);
                assert!(rel(o.flow(dp), Q) < 1e-12, "u_t = {u_t}, Q = {Q}");
                let h = 1e-6 * Q.abs();
                let fd = (o.pressure_drop(Q + h) - o.pressure_drop(Q - h)) / (2.0 * h);
                assert!(rel(fd, o.pressure_drop_slope(Q)) < 1e-6, "slope at {Q}");
            }
        }
        // (3.11) for u_t = 0.
        let o = law(0.0);
        assert!(rel(o.flow(2e5), o.C_d * o.a * (2.0 * 2e5 / o.rho).sqrt()) < 1e-14);
        assert_eq!(o.flow(0.0), 0.0);
        // Finite laminar conductance 2 C_d a / (rho u_t) at zero pressure drop.
        let o = law(0.05);
        let dp = 1e-9;
        assert!(rel(o.flow(dp) / dp, 2.0 * o.C_d * o.a / (o.rho * 0.05)) < 1e-6);
        // u_t from Re_t: Re_t nu_k / d with d = sqrt(4 a / pi).
        let d = (4.0 * 1.35e-5 / PI).sqrt();
        assert!(
            rel(
                laminar_transition_velocity(10.0, 2e-5, 1.35e-5).unwrap(),
                10.0 * 2e-5 / d
            ) < 1e-15
        );
        assert!(laminar_transition_velocity(0.0, 2e-5, 1.35e-5).is_err());
    }

    #[test]
    fn jet_velocity_is_the_inverse_of_the_orifice_law_with_its_slope() {
        let (rho, u_t) = (797.0, 0.1);
        for dp in [-3e6, -1e3, -1.0, 0.0, 2.0, 5e4, 4e6] {
            let (u, du) = jet_velocity(rho, dp, u_t);
            assert!((0.5 * rho * u * (u.abs() + u_t) - dp).abs() <= 1e-12 * dp.abs().max(1e-9));
            let h = 1e-6 * dp.abs().max(1.0);
            let fd =
                (jet_velocity(rho, dp + h, u_t).0 - jet_velocity(rho, dp - h, u_t).0) / (2.0 * h);
            assert!((fd - du).abs() < 1e-5 * du, "du/dp at {dp}: {fd} vs {du}");
        }
    }

    #[test]
    fn square_root_regularization_approaches_the_thesis_law_and_dissipates() {
        for p in [1e4, 1e5, 1e6] {
            let (g, _) = regularized_orifice_flow(p, 797.0, 1000.0);
            let exact = (2.0 * p / 797.0).sqrt();
            assert!(
                rel(g, exact) <= 0.25 * (1000.0 / p).powi(2) * 1.01,
                "p = {p}"
            );
        }
        for (p, p_lam) in [
            (-3e5, 10.0),
            (-1.0, 1e4),
            (0.0, 1e3),
            (2.0, 1e3),
            (7e5, 50.0),
        ] {
            let (g, dg) = regularized_orifice_flow(p, 797.0, p_lam);
            assert!(p * g >= 0.0 && dg > 0.0);
            let h = 1e-6 * p.abs().max(1.0);
            let fd = (regularized_orifice_flow(p + h, 797.0, p_lam).0
                - regularized_orifice_flow(p - h, 797.0, p_lam).0)
                / (2.0 * h);
            assert!(rel(fd, dg) < 1e-5, "p = {p}");
        }
    }

    #[test]
    fn port_area_is_continuous_and_c1_across_regimes() {
        let (R, L) = (0.0025, 0.02);
        let full = PI * R * R + 2.0 * R * L;
        for &b in &[0.0, R, L + R, L + 2.0 * R] {
            let eps = 1e-12;
            let (a_lo, s_lo) = port_opening_area(b - eps, R, L);
            let (a_hi, s_hi) = port_opening_area(b + eps, R, L);
            assert!(
                (a_hi - a_lo).abs() < 1e-13,
                "area jump at s = {b}: {a_lo} {a_hi}"
            );
            assert!(
                (s_hi - s_lo).abs() < 1e-4 * 2.0 * R,
                "slope jump at s = {b}: {s_lo} {s_hi}"
            );
        }
        // Closed forms: half circle at s = R (4.35), full area (4.40).
        assert!((port_opening_area(R, R, L).0 - 0.5 * PI * R * R).abs() < 1e-15);
        assert!((port_opening_area(L + 2.0 * R, R, L).0 - full).abs() < 1e-15);
        assert_eq!(port_opening_area(1.0, R, L).0, full);
        assert_eq!(port_opening_area(-1.0, R, L), (0.0, 0.0));
        // Segment of (4.31) against the circle-segment area R^2 acos(1 - s/R) - (R - s) sqrt(2 R s - s^2).
        let s = 0.4 * R;
        let seg = R * R * (1.0 - s / R).acos() - (R - s) * (2.0 * R * s - s * s).sqrt();
        assert!(rel(port_opening_area(s, R, L).0, seg) < 1e-13);
        // Slope = d(area)/ds by central differences inside each regime.
        for &s in &[0.3 * R, 0.9 * R, R + 0.5 * L, L + 1.2 * R, L + 1.8 * R] {
            let h = 1e-8;
            let fd =
                (port_opening_area(s + h, R, L).0 - port_opening_area(s - h, R, L).0) / (2.0 * h);
            assert!(
                (fd - port_opening_area(s, R, L).1).abs() < 1e-6 * 2.0 * R,
                "slope at {s}"
            );
        }
    }

    #[test]
    fn stop_contact_pushes_only_and_is_continuous() {
        let (k, c) = (1e6, 447.0);
        assert_eq!(stop_contact_force(-1e-3, 5.0, k, c), (0.0, 0.0, 0.0));
        // Undamped: the penalty spring k delta.
        assert_eq!(stop_contact_force(2e-4, 3.0, k, 0.0), (k * 2e-4, k, 0.0));
        // Continuous at delta = 0 for any rate (the damping ramps in).
        assert!(stop_contact_force(1e-15, -10.0, k, c).0 < 1e-8);
        assert!(stop_contact_force(1e-15, 10.0, k, c).0 < 1e-5);
        // Never pulls: separating fast out of a shallow contact gives zero force.
        assert_eq!(stop_contact_force(1e-6, -100.0, k, c).0, 0.0);
        // Partial derivatives by central differences.
        let (d, v) = (3e-6, 0.2);
        let (_, dfd, dfv) = stop_contact_force(d, v, k, c);
        let h = 1e-10;
        let fd_d = (stop_contact_force(d + h, v, k, c).0 - stop_contact_force(d - h, v, k, c).0)
            / (2.0 * h);
        let fd_v = (stop_contact_force(d, v + 1e-6, k, c).0
            - stop_contact_force(d, v - 1e-6, k, c).0)
            / 2e-6;
        assert!(rel(fd_d, dfd) < 1e-5 && rel(fd_v, dfv) < 1e-6);
    }

    #[test]
    fn liquid_compliance_combines_moduli_in_series() {
        // Equal moduli in series halve; a rigid container leaves the fluid modulus.
        assert!(rel(effective_bulk_modulus(1.4e9, 1.4e9).unwrap(), 0.7e9) < 1e-15);
        assert!(rel(effective_bulk_modulus(1e30, 1.4e9).unwrap(), 1.4e9) < 1e-15);
        assert!(effective_bulk_modulus(0.0, 1.4e9).is_err());
        // dp/dt V / beta_e = Q_net: 1 cm^3/s into 1 litre at 6.9e8 Pa gives 6.9e5 Pa/s.
        assert!(rel(liquid_pressure_rate(6.9e8, 1e-3, 1e-6), 6.9e5) < 1e-15);
    }
}
