//! Chapter-3 hydraulic damper models of H. Su (1990): fixed-orifice monotube damper with
//! gas spring (3.1)-(3.24), semi-active 'on-off' schemes I and II (3.25)-(3.27), the ideal
//! tunable pressure-limited damper (3.28)-(3.31) with its tuning rule (3.36)-(3.37), the
//! damping parameter (3.32)-(3.34), and the energy closed forms of section 5.4.2
//! (5.16)-(5.22), (5.26)-(5.28).
//!
//! # Geometry (Figure 3.2, Table 3.1)
//! Chamber I is the rod side of the piston (annulus area `A_p`, "area of piston on rod side"),
//! chamber II the full-bore side (area `A_p + A_r`), chamber III the gas chamber, connected to
//! chamber II through the cylinder orifice `a_2`. The piston carries `n` orifices of area `a_1`.
//!
//! # Sign conventions (binding for the product, identical to the thesis)
//! Motions are measured from static equilibrium, up positive; `z = x_upper - x_lower`
//! (thesis (3.3): `z = x - x_1`), extension positive. The force `f` (thesis `f_ds`, (3.4),
//! (3.8)) is the DYNAMIC force, positive in TENSION: the thesis writes `m x'' + k z + f_ds = 0`
//! (3.1), so a positive `f_ds` resists extension, as the product requires.
//!
//! # Pressure convention
//! All pressures (`p_a`, `p_0`, `p_1`, `p_2`, `p_3`) are ABSOLUTE, because the polytropic gas
//! law (3.6), (3.19) needs absolute pressure. `p_a` (Table 3.1: 15e5 Pa) is read as an
//! absolute charge pressure, so (3.6) is used literally. The only place where the atmosphere
//! enters is the static force balance (3.5): the rod end outside the damper sees `p_at`, so
//! the static rod force is `(p_0 - p_at) A_r` (gauge), i.e. we use
//! `m g = k X_st + (p_0 - p_at) A_r` instead of the thesis's `m g = k X_st + p_0 A_r`.
//! Setting `p_at = 0` reproduces the thesis's (3.5) literally. Dynamic forces contain only
//! pressure differences, so `p_at` does not enter them. The differences `p_12 = p_1 - p_2`,
//! `p_32`, `p_30` (3.9) are convention-free.
//!
//! # Units
//! SI throughout; Table 3.1 is already in SI.
//!
//! # Deviations and readings (details at each function)
//! * (3.5) uses the gauge rod force `(p_0 - p_at) A_r` (above).
//! * In the reduced states (on-off 'off', pressure limit active) both `p_12` and `p_32` are
//!   scaled, as the thesis's force laws (3.25), (3.27), (3.31) imply ([`damper_outputs`]).
//! * Switching boundaries `z zdot = 0`, `xdot zdot = 0` count as 'on'.
//! * Optional laminar regularization of the orifice law, off by default (`u_t = 0`):
//!   [`OrificeLaw`]. The models are algebraic (no states) and exact otherwise.
//! * (5.22): the printed prefactor `4/(pi omega Z)` must be `4/(pi omega Z^2)`
//!   ([`equivalent_damping`]).
//! * `epsilon` is not given in the thesis; the default 0.3 is calibrated on section 3.7.
#![allow(non_snake_case)]

use super::elements::{self, OrificeLaw, polytropic_pressure};
use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};
use serde::{Deserialize, Serialize};

mod energy;
#[cfg(test)]
mod test_support;
mod variants;

pub use energy::*;
pub use variants::*;

crate::signals! {
    /// What the damper publishes at an instant, in every variant: the forces and pressures of
    /// chapter 3 (variants 1-4, from `(z, zdot, xdot)` at the instant) and chapter 4 (variants
    /// 5, 6, from the state: the dependencies declared are those of chapter 3, which include
    /// none of chapter 4's), and the relief-valve motion of chapter 4. The dependency names are
    /// the damper FMU's inputs, parameters and groups of parameters (`STATIC` (3.5)-(3.7),
    /// `FLOW` (3.11)-(3.18), `LIMIT` (3.36), (3.37)).
    pub struct DamperOutputs, list damper_output_signals {
        f: "N", "Total dynamic damper force from static equilibrium, tension positive: f = f_d + f_a (3.1), (3.4), (4.1), (5.1)", depends(z, zdot, xdot), init(damper_model, epsilon, STATIC, FLOW, LIMIT);
        f_d: "N", "Damping force f_d = p_12 A_p + p_32 A_r (3.10), (3.23), (3.25), (3.27), (3.31), (4.5)", depends(z, zdot, xdot), init(damper_model, epsilon, FLOW, LIMIT);
        f_a: "N", "Gas-spring force f_a = (p_0 - p_3) A_r (3.21), (3.24), (4.4)", depends(z), init(damper_model, STATIC);
        p_1: "Pa", "Absolute pressure in chamber I (rod side)", depends(z, zdot, xdot), init(damper_model, epsilon, STATIC, FLOW, LIMIT);
        p_2: "Pa", "Absolute pressure in chamber II (full bore)", depends(z, zdot, xdot), init(damper_model, epsilon, STATIC, FLOW, LIMIT);
        p_3: "Pa", "Absolute gas pressure in chamber III (3.19), (4.43)", depends(z), init(damper_model, STATIC);
        p_12: "Pa", "Pressure differential across the piston p_1 - p_2 (3.17), limited by (3.31)", depends(z, zdot, xdot), init(damper_model, epsilon, FLOW, LIMIT);
        y_c: "m", "Compression relief-valve spool displacement (4.6); 0 for variants 1-4";
        y_e: "m", "Extension relief-valve spool displacement (4.7); 0 for variants 1-4";
        a_e: "m2", "Relief-valve opening area (4.31)-(4.40); 0 for variants 1-4";
    }
}

crate::params! {
    /// Parameters of the chapter-3 damper and of the SDOF system it belongs to.
    ///
    /// Defaults: Table 3.1 (line 1336 of the OCR). Fields Table 3.1 is silent on:
    /// `l` (stroke) from Table 4.1; `g`, `epsilon`, `p_12_0_set`, `u_t` are not in the thesis
    /// tables (see each field).
    ///
    /// Each field's first doc line is its FMU description (`TunableDamper`), then the notes.
    pub struct DamperParams {
        /// Static load mass `m` (kg), (3.1), (3.5). Table 3.1: 65 kg.
        m: f64 = 65.0, "kg",
            "Static load mass of the static balance (3.5) and the tuning rule (Table 4.1; Table 3.1: 65)", min = crate::params::POSITIVE;
        /// Stiffness `k` of the parallel linear spring (N/m), (3.2), (3.5). Table 3.1: 4000 N/m.
        k: f64 = 4000.0, "N/m",
            "Parallel spring stiffness of the static balance (3.5) and the tuning rule (3.37) (Table 4.1; Table 3.1: 4000)", min = crate::params::POSITIVE;
        /// Fluid mass density `rho` (kg/m^3), (3.11). Table 3.1: 797.
        rho: f64 = 797.0, "kg/m3",
            "Fluid mass density (3.11), (Tables 3.1, 4.1)", min = crate::params::POSITIVE;
        /// Area of the piston on the rod side `A_p` (m^2) = annulus area of chamber I
        /// (the full bore is `A_p + A_r`, (3.8), (3.14)). Table 3.1: 2.03e-3.
        A_p: f64 = 2.03e-3, "m2",
            "Area of the piston on the rod side (chamber I annulus) (Table 4.1; Table 3.1: 2.03e-3)", min = crate::params::POSITIVE;
        /// Rod cross-section area `A_r` (m^2). Table 3.1: 1.27e-4.
        A_r: f64 = 1.27e-4, "m2",
            "Rod cross-section area (Table 4.1; Table 3.1: 1.27e-4)", min = crate::params::POSITIVE;
        /// Discharge coefficient of the piston orifices `C_d1`, (3.11). Table 3.1: 0.7.
        C_d1: f64 = 0.7, "",
            "Discharge coefficient of the piston orifices (3.11) (Tables 3.1, 4.1)", min = crate::params::POSITIVE, max = 1.0;
        /// Discharge coefficient of the cylinder orifice `C_d2`, (3.12). Table 3.1: 0.7.
        C_d2: f64 = 0.7, "",
            "Discharge coefficient of the cylinder orifice (3.12) (Tables 3.1, 4.1)", min = crate::params::POSITIVE, max = 1.0;
        /// Area of ONE piston orifice `a_1` (m^2), (3.11). Table 3.1: 1.35e-5.
        a_1: f64 = 1.35e-5, "m2",
            "Area of one piston orifice (3.11) (Table 4.1; Table 3.1: 1.35e-5)", min = crate::params::POSITIVE;
        /// Area of the cylinder orifice `a_2` (m^2), (3.12). Table 3.1: 1.35e-5.
        a_2: f64 = 1.35e-5, "m2",
            "Area of the cylinder orifice (3.12) (Table 4.1; Table 3.1: 1.35e-5)", min = crate::params::POSITIVE;
        /// Number `n` of identical piston orifices, (3.11). Table 3.1: 4.
        n: i32 = 4, "",
            "Number of piston orifices (3.11) (Tables 3.1, 4.1)", min = 1;
        /// Polytropic exponent `gamma`, (3.6), (3.19). Table 3.1: 1.4 (thesis range 1..1.4).
        gamma: f64 = 1.4, "",
            "Polytropic exponent of the gas (3.6), (3.19) (Tables 3.1, 4.1)", min = 1.0, max = 5.0 / 3.0;
        /// Absolute gas charge pressure `p_a` (Pa) at volume `V_a`, (3.6). Table 3.1: 15e5.
        p_a: f64 = 15e5, "Pa",
            "Absolute gas charge pressure at V_a (3.6) (Tables 3.1, 4.1)", min = crate::params::POSITIVE;
        /// Gas charge volume `V_a` (m^3), (3.6), (3.7). Table 3.1: 2.8e-4.
        V_a: f64 = 2.8e-4, "m3",
            "Gas charge volume (3.6), (3.7) (Table 4.1; Table 3.1: 2.8e-4)", min = crate::params::POSITIVE;
        /// Atmospheric pressure `p_at` (Pa), used in the static balance (3.5) only (see module
        /// doc). Table 3.1: 101300.
        p_at: f64 = 101300.0, "Pa",
            "Atmospheric pressure on the rod end, static balance (3.5) only (Tables 3.1, 4.1); 0 gives the thesis's literal (3.5)", min = 0.0;
        /// Tuning factor `nu` of the limiting pressure, (3.37). Not fixed by Table 3.1; the
        /// thesis's reference case is `nu = 1` (section 3.7), the default.
        nu: f64 = 1.0, "",
            "Tuning factor of the limiting pressure (3.37); nu = 1 is the rule (3.36) of section 3.7", min = crate::params::POSITIVE;
        /// Design amplitude `X_1` (m) of the base excitation in the tuning rule (3.36)-(3.37).
        /// Table 3.1: 0.05 m.
        X_1: f64 = 0.05, "m",
            "Design amplitude of the tuning rule (3.36), (3.37) (Tables 3.1, 4.1)", min = crate::params::POSITIVE;
        /// Override of the limiting pressure `(p_12)_0` (Pa): used when > 0, otherwise the
        /// tuning rule (3.37) gives it. Not a thesis quantity; default 0 (tuning rule).
        p_12_0_set: f64 = 0.0, "Pa",
            "Limiting pressure (p_12)_0 set directly when > 0; 0 uses the tuning rule (3.37) (not a thesis quantity)", min = 0.0;
        /// Force-reduction coefficient `epsilon` of the 'off' state of the on-off schemes
        /// (3.25), (3.27), 0 <= epsilon <= 1. The thesis does not state its value; default 0.3,
        /// calibrated so that scheme II reproduces the thesis's acceleration ratio 0.79 at
        /// omega/omega_n = 3 (section 3.7; our SDOF simulation gives 0.78).
        epsilon: f64 = 0.3, "",
            "Force-reduction coefficient of the on-off 'off' state (3.25), (3.27), in [0, 1]; not given in the thesis, calibrated on section 3.7", min = 0.0, max = 1.0;
        /// Damper stroke `l` (m). Not in Table 3.1; Table 4.1: 0.4 m. Only used by
        /// [`stroke_limits`] (and by the chapter-4 model).
        l: f64 = 0.4, "m",
            "Damper stroke (4.25) (Table 4.1); the admissible z is [X_st - l, X_st]", min = crate::params::POSITIVE;
        /// Gravitational acceleration `g` (m/s^2) of the static balance (3.5). Not stated in the
        /// thesis; default [`elements::G`].
        g: f64 = elements::G, "m/s2",
            "Gravitational acceleration of the static balance (3.5) (not stated in the thesis)", min = crate::params::POSITIVE;
        /// Regularization (not in the thesis): orifice jet velocity `u_t` (m/s) of the
        /// laminar-turbulent transition, see [`OrificeLaw`]. 0 (default) gives the
        /// thesis's pure turbulent square-root law (3.11), (3.12).
        u_t: f64 = 0.0, "m/s",
            "Laminar-turbulent transition jet velocity of the regularized orifice law (not in the thesis); 0 gives the pure square-root law (3.11), (3.12) in variants 1-4 and the default 0.10 m/s (Re_t = 10) in variants 5, 6, which need a finite slope", min = 0.0;
    }
}

impl DamperParams {
    /// Check every parameter; the error names the thesis symbol, its value and the reason.
    pub fn validate(&self) -> PResult<()> {
        for (name, v) in [
            ("m", self.m),
            ("k", self.k),
            ("rho", self.rho),
            ("A_p", self.A_p),
            ("A_r", self.A_r),
            ("a_1", self.a_1),
            ("a_2", self.a_2),
            ("p_a", self.p_a),
            ("V_a", self.V_a),
            ("nu", self.nu),
            ("l", self.l),
            ("g", self.g),
        ] {
            require_positive(name, v)?;
        }
        for (name, v) in [
            ("p_at", self.p_at),
            ("p_12_0_set", self.p_12_0_set),
            ("u_t", self.u_t),
        ] {
            require_non_negative(name, v)?;
        }
        for (name, v) in [("C_d1", self.C_d1), ("C_d2", self.C_d2)] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(PhysicsError(format!(
                    "{name} = {v}: a discharge coefficient must lie in (0, 1]"
                )));
            }
        }
        if self.n < 1 {
            return Err(PhysicsError(format!(
                "n = {}: the number of piston orifices must be >= 1",
                self.n
            )));
        }
        // Thesis: 1 <= gamma <= 1.4; we admit up to 5/3 (monatomic adiabatic limit).
        if !(self.gamma.is_finite() && (1.0..=5.0 / 3.0).contains(&self.gamma)) {
            return Err(PhysicsError(format!(
                "gamma = {}: the polytropic exponent must lie in [1, 5/3] (thesis: 1 <= gamma <= 1.4)",
                self.gamma
            )));
        }
        if !(self.epsilon.is_finite() && (0.0..=1.0).contains(&self.epsilon)) {
            return Err(PhysicsError(format!(
                "epsilon = {}: the on-off force-reduction coefficient must lie in [0, 1]",
                self.epsilon
            )));
        }
        if self.p_12_0_set == 0.0 {
            require_positive("X_1 (tuning rule (3.37), p_12_0_set = 0)", self.X_1)?;
        } else {
            require_finite("X_1", self.X_1)?;
        }
        Ok(())
    }

    /// The number of piston orifices `n` as a real number.
    pub fn n_f64(&self) -> f64 {
        f64::from(self.n)
    }

    /// The piston orifices (`n` of area `a_1`, `C_d1`) and the cylinder orifice (`a_2`,
    /// `C_d2`) of (3.11), (3.12), with the regularization `u_t`.
    pub fn orifices(&self) -> (OrificeLaw, OrificeLaw) {
        (
            OrificeLaw {
                rho: self.rho,
                C_d: self.C_d1,
                a: self.n_f64() * self.a_1,
                u_t: self.u_t,
            },
            OrificeLaw {
                rho: self.rho,
                C_d: self.C_d2,
                a: self.a_2,
                u_t: self.u_t,
            },
        )
    }

    /// Orifice damping coefficient `C` (kg/m) of (3.23), (3.26); equal to `c_2` of (5.18).
    pub fn C(&self) -> f64 {
        0.5 * self.rho
            * (self.A_p / (self.n_f64().powi(2) * self.C_d1 * self.C_d1)
                * (self.A_p / self.a_1).powi(2)
                + self.A_r / (self.C_d2 * self.C_d2) * (self.A_r / self.a_2).powi(2))
    }

    /// The constant ratio `p_32 / p_12` of (3.28) (thesis pure square-root law).
    pub fn p_32_over_p_12(&self) -> f64 {
        (self.C_d1 / self.C_d2 * self.n_f64() * self.a_1 / self.a_2 * self.A_r / self.A_p).powi(2)
    }

    /// Damping force coefficient `alpha` (m^2) of (3.29)-(3.30), (5.19):
    /// `alpha = A_p + (p_32/p_12) A_r`, so that `f_d = alpha p_12`.
    pub fn alpha(&self) -> f64 {
        self.A_p + self.p_32_over_p_12() * self.A_r
    }

    /// Limiting pressure `(p_12)_0` (Pa): `p_12_0_set` if > 0, else the tuning rule (3.37)
    /// `nu k X_1 / alpha` ((3.36) for `nu = 1`).
    pub fn p_12_0(&self) -> f64 {
        if self.p_12_0_set > 0.0 {
            self.p_12_0_set
        } else {
            self.nu * self.k * self.X_1 / self.alpha()
        }
    }
}

/// Static equilibrium of the damper and spring under the load `m g`, (3.5)-(3.7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StaticEquilibrium {
    /// Static deflection `X_st` (m), compression positive, (3.5), (3.7).
    pub X_st: f64,
    /// Static (absolute) gas and fluid pressure `p_0` (Pa), (3.6).
    pub p_0: f64,
    /// Static gas volume `V_0` (m^3), (3.6), (3.7).
    pub V_0: f64,
}

/// Solve (3.5)-(3.7) for `V_0`, then `p_0 = p_a (V_a/V_0)^gamma`, `X_st = (V_a - V_0)/A_r`:
/// `m g = k (V_a - V_0)/A_r + (p_a (V_a/V_0)^gamma - p_at) A_r` (gauge rod force, see the
/// module doc; `p_at = 0` gives the thesis's literal (3.5)).
///
/// The residual is strictly decreasing in `V_0` on `(0, inf)`, from `+inf` to `-inf`, so the
/// root is unique; it is bracketed by doubling/halving and found by safeguarded Newton.
/// If the gas alone over-supports the load (`(p_a - p_at) A_r > m g`), the root has
/// `V_0 > V_a` and `X_st < 0` (the damper would be pushed past its charge position); the
/// equations are followed and the caller should report such a state (see [`stroke_limits`]).
pub fn static_equilibrium(p: &DamperParams) -> PResult<StaticEquilibrium> {
    p.validate()?;
    let residual = |V: f64| {
        p.k * (p.V_a - V) / p.A_r
            + (polytropic_pressure(p.p_a, p.V_a, V, p.gamma).0 - p.p_at) * p.A_r
            - p.m * p.g
    };
    let slope = |V: f64| -p.k / p.A_r - p.gamma * p.p_a * (p.V_a / V).powf(p.gamma) / V * p.A_r;
    let (mut lo, mut hi) = (p.V_a, p.V_a);
    for _ in 0..2000 {
        if residual(lo) > 0.0 {
            break;
        }
        lo *= 0.5;
    }
    for _ in 0..2000 {
        if residual(hi) < 0.0 {
            break;
        }
        hi *= 2.0;
    }
    if !(residual(lo) >= 0.0 && residual(hi) <= 0.0) {
        return Err(PhysicsError(format!(
            "static equilibrium (3.5)-(3.7): could not bracket V_0 (V_a = {}, m g = {})",
            p.V_a,
            p.m * p.g
        )));
    }
    let mut V = 0.5 * (lo + hi);
    for _ in 0..200 {
        let r = residual(V);
        if r == 0.0 {
            break;
        }
        if r > 0.0 {
            lo = V
        } else {
            hi = V
        }
        let newton = V - r / slope(V);
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - V).abs() <= 4.0 * f64::EPSILON * V {
            V = next;
            break;
        }
        V = next;
    }
    let eq = StaticEquilibrium {
        X_st: (p.V_a - V) / p.A_r,
        p_0: polytropic_pressure(p.p_a, p.V_a, V, p.gamma).0,
        V_0: V,
    };
    for (name, v) in [("X_st", eq.X_st), ("p_0", eq.p_0), ("V_0", eq.V_0)] {
        require_finite(name, v)?;
    }
    Ok(eq)
}

/// Absolute gas pressure `p_3 = p_0 (V_0 / V_3)^gamma` (3.19) for a gas-volume change
/// `delta_V` from static equilibrium, `V_3 = V_0 + delta_V` ((3.20): `delta_V = A_r z`, see
/// [`gas_volume_change`]; chapter 4: `delta_V = V_cy` (4.43)).
/// Error when the gas volume collapses (`V_3 <= 0`, stroke exceeded) or inputs are invalid.
pub fn gas_pressure(eq: &StaticEquilibrium, p: &DamperParams, delta_V: f64) -> PResult<f64> {
    require_finite("delta_V (gas volume change)", delta_V)?;
    require_positive("V_0", eq.V_0)?;
    require_positive("p_0", eq.p_0)?;
    if !(p.gamma.is_finite() && p.gamma > 0.0) {
        return Err(PhysicsError(format!(
            "gamma = {}: must be positive",
            p.gamma
        )));
    }
    let V_3 = eq.V_0 + delta_V;
    if V_3 <= 0.0 {
        return Err(PhysicsError(format!(
            "V_3 = V_0 + delta_V = {} + {} = {V_3} m^3: the gas volume has collapsed (stroke exceeded)",
            eq.V_0, delta_V
        )));
    }
    let p_3 = polytropic_pressure(eq.p_0, eq.V_0, V_3, p.gamma).0;
    require_finite("p_3", p_3)?;
    Ok(p_3)
}

/// Gas-volume change for a relative displacement `z`, (3.20): the rod leaving the cylinder
/// on extension (`z > 0`) frees the volume `A_r z` for the gas.
pub fn gas_volume_change(p: &DamperParams, z: f64) -> f64 {
    p.A_r * z
}

/// Admissible range `(z_min, z_max) = (X_st - l, X_st)` of the relative displacement.
///
/// Reading of (4.20), (4.25) (`docs/thesis-readings.md#chamber-volumes`): chamber I has length `X_st - z`, chamber II
/// `(l - X_st) + z`; both must be non-negative. The ideal chapter-3 models do not enforce
/// this range (the thesis does not); an FMU can use it to log an exceeded stroke. The models
/// fail only when the gas volume collapses (`z <= -V_0 / A_r`).
pub fn stroke_limits(p: &DamperParams, eq: &StaticEquilibrium) -> (f64, f64) {
    (eq.X_st - p.l, eq.X_st)
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;

    #[test]
    fn static_equilibrium_satisfies_3_5_to_3_7() {
        for p_at in [101300.0, 0.0] {
            for m in [65.0, 10.0] {
                // m = 10 kg: the gas alone over-supports the load, V_0 > V_a, X_st < 0.
                let p = DamperParams {
                    p_at,
                    m,
                    ..Default::default()
                };
                let eq = static_equilibrium(&p).unwrap();
                let load = p.m * p.g;
                assert!(
                    rel(p.k * eq.X_st + (eq.p_0 - p.p_at) * p.A_r, load) < 1e-12,
                    "(3.5)"
                );
                assert!(
                    rel(eq.p_0, p.p_a * (p.V_a / eq.V_0).powf(p.gamma)) < 1e-14,
                    "(3.6)"
                );
                assert!(rel(eq.X_st, (p.V_a - eq.V_0) / p.A_r) < 1e-14, "(3.7)");
                assert_eq!(eq.X_st < 0.0, m == 10.0);
            }
        }
        // Table 3.1: X_st = 0.1114 m, p_0 = 16.13 bar (absolute), V_0 = 2.658e-4 m^3.
        let (_, eq) = setup();
        assert!((eq.X_st - 0.11142).abs() < 1e-4 && (eq.p_0 - 16.13e5).abs() < 1e3);
    }

    #[test]
    fn fixed_orifice_force_is_C_zdot_squared_and_alpha_p_12() {
        let (p, eq) = setup();
        // Independent evaluation of (3.26) with the Table 3.1 numbers.
        let C = 0.5
            * 797.0
            * (2.03e-3 / (16.0 * 0.49) * (2.03e-3f64 / 1.35e-5).powi(2)
                + 1.27e-4 / 0.49 * (1.27e-4f64 / 1.35e-5).powi(2));
        assert!(rel(p.C(), C) < 1e-14 && (C - 2342.24).abs() < 0.01);
        // (5.18): c_2 = alpha rho/(2 n^2 C_d1^2) (A_p/a_1)^2 equals C.
        assert!(rel(p.alpha() * piston_pressure_coefficient(&p), p.C()) < 1e-14);
        for zdot in [-1.3, -0.2, 1e-4, 0.05, 0.7] {
            let o = fixed_orifice(0.01, zdot, &p, &eq).unwrap();
            assert!(rel(o.f_d, C * zdot.abs() * zdot) < 1e-12, "(3.23)");
            assert!(rel(o.f_d, p.alpha() * o.p_12) < 1e-12, "(3.29)");
            assert!(rel(o.p_32 / o.p_12, o.p_32_over_p_12) < 1e-12, "(3.28)");
            assert!(o.f_d * zdot > 0.0, "an orifice always dissipates");
            // Absolute pressures ~p_0: differences are exact to ~1e-15 p_0.
            assert!(
                (o.p_1 - o.p_2 - o.p_12).abs() < 1e-14 * eq.p_0
                    && (o.p_3 - o.p_2 - o.p_32).abs() < 1e-14 * eq.p_0
            );
            // Force balance on the piston (3.8) with the published pressures.
            let f_38 = (o.p_1 - eq.p_0) * p.A_p - (o.p_2 - eq.p_0) * (p.A_p + p.A_r);
            assert!((f_38 - o.f).abs() < 1e-7 * o.f.abs().max(1.0));
        }
    }

    #[test]
    fn pressure_limited_force_is_C_zdot_squared_below_and_alpha_p_12_0_above() {
        let (p, eq) = setup();
        let p_12_0 = p.nu * p.k * p.X_1 / p.alpha(); // (3.37)
        assert!(rel(p.p_12_0(), p_12_0) < 1e-15 && (p_12_0 - 98138.0).abs() < 1.0);
        let zdot_limit = (p_12_0 / piston_pressure_coefficient(&p)).sqrt();
        for factor in [0.3, 0.99, 1.01, 2.0, 10.0] {
            for sign in [1.0, -1.0] {
                let zdot = sign * factor * zdot_limit;
                let o = pressure_limited(-0.02, zdot, &p, &eq).unwrap();
                let expected = if factor < 1.0 {
                    p.C() * zdot * zdot.abs()
                } else {
                    sign * p.alpha() * p_12_0
                };
                assert!(rel(o.f_d, expected) < 1e-12, "zdot = {zdot}");
                assert!(o.p_12.abs() <= p_12_0 * (1.0 + 1e-12));
            }
        }
        // Override, and the limit force alpha (p_12)_0 = nu k X_1 = 200 N of the tuning rule.
        assert!(rel(p.alpha() * p.p_12_0(), 200.0) < 1e-12);
        let q = DamperParams {
            p_12_0_set: 5e4,
            ..Default::default()
        };
        let o = pressure_limited(0.0, 5.0, &q, &eq).unwrap();
        assert!(rel(o.f_d, q.alpha() * 5e4) < 1e-12 && rel(o.p_12, 5e4) < 1e-12);
    }

    #[test]
    fn gas_force_follows_3_24_and_the_polytropic_law() {
        let (p, eq) = setup();
        for z in [-0.25, -0.05, 0.0, 0.03, 0.11] {
            let o = fixed_orifice(z, 0.0, &p, &eq).unwrap();
            // Independently from the charge state: V_3 = V_a - A_r (X_st - z), p V^gamma = p_a V_a^gamma.
            let V_3 = p.V_a - p.A_r * (eq.X_st - z);
            let p_3 = p.p_a * (p.V_a / V_3).powf(p.gamma);
            assert!(rel(o.p_3, p_3) < 1e-12 && rel(o.V_3, V_3) < 1e-12);
            let f_324 = ((eq.V_0 + p.A_r * z).powf(p.gamma) - eq.V_0.powf(p.gamma))
                / (eq.V_0 + p.A_r * z).powf(p.gamma)
                * p.A_r
                * eq.p_0;
            assert!((o.f_a - (eq.p_0 - p_3) * p.A_r).abs() < 1e-9 && (o.f_a - f_324).abs() < 1e-9);
            assert!(o.f_a * z >= 0.0, "the gas spring restores");
        }
    }

    #[test]
    fn bad_input_is_rejected_with_the_symbol_named() {
        let cases: [(&str, DamperParams); 9] = [
            (
                "nu",
                DamperParams {
                    nu: 0.0,
                    ..Default::default()
                },
            ),
            (
                "nu",
                DamperParams {
                    nu: -1.0,
                    ..Default::default()
                },
            ),
            (
                "A_p",
                DamperParams {
                    A_p: 0.0,
                    ..Default::default()
                },
            ),
            (
                "a_1",
                DamperParams {
                    a_1: -1e-5,
                    ..Default::default()
                },
            ),
            (
                "a_2",
                DamperParams {
                    a_2: f64::NAN,
                    ..Default::default()
                },
            ),
            (
                "V_a",
                DamperParams {
                    V_a: 0.0,
                    ..Default::default()
                },
            ),
            (
                "epsilon",
                DamperParams {
                    epsilon: 1.5,
                    ..Default::default()
                },
            ),
            (
                "gamma",
                DamperParams {
                    gamma: 0.9,
                    ..Default::default()
                },
            ),
            (
                "C_d1",
                DamperParams {
                    C_d1: 1.2,
                    ..Default::default()
                },
            ),
        ];
        for (name, p) in cases {
            let err = p.validate().unwrap_err().0;
            assert!(err.starts_with(name), "{err}");
            assert!(static_equilibrium(&p).is_err());
        }
        assert!(DamperParams::default().validate().is_ok());
        // Gas collapse: z beyond -V_0/A_r (about -2.09 m here).
        let (p, eq) = setup();
        let err = gas_pressure(&eq, &p, -1.01 * eq.V_0).unwrap_err().0;
        assert!(err.contains("V_3") && err.contains("collapsed"), "{err}");
        for model in ALL {
            let err = damper_outputs(model, -2.2, 0.1, 0.0, &p, &eq)
                .unwrap_err()
                .0;
            assert!(err.starts_with("z = -2.2") && err.contains("V_3"), "{err}");
            assert!(
                damper_outputs(model, 0.0, f64::NAN, 0.0, &p, &eq)
                    .unwrap_err()
                    .0
                    .starts_with("zdot")
            );
        }
        assert!(gas_pressure(&eq, &p, -0.99 * eq.V_0).unwrap().is_finite());
        let (z_min, z_max) = stroke_limits(&p, &eq);
        assert!(rel(z_max - z_min, p.l) < 1e-14 && z_max == eq.X_st);
    }
}
