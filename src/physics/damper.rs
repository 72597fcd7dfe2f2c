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

/// Parameters of the chapter-3 damper and of the SDOF system it belongs to.
///
/// Defaults: Table 3.1 (line 1336 of the OCR). Fields Table 3.1 is silent on:
/// `l` (stroke) from Table 4.1; `g`, `epsilon`, `p_12_0_set`, `u_t` are not in the thesis
/// tables (see each field).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DamperParams {
    /// Static load mass `m` (kg), (3.1), (3.5). Table 3.1: 65 kg.
    pub m: f64,
    /// Stiffness `k` of the parallel linear spring (N/m), (3.2), (3.5). Table 3.1: 4000 N/m.
    pub k: f64,
    /// Fluid mass density `rho` (kg/m^3), (3.11). Table 3.1: 797.
    pub rho: f64,
    /// Area of the piston on the rod side `A_p` (m^2) = annulus area of chamber I
    /// (the full bore is `A_p + A_r`, (3.8), (3.14)). Table 3.1: 2.03e-3.
    pub A_p: f64,
    /// Rod cross-section area `A_r` (m^2). Table 3.1: 1.27e-4.
    pub A_r: f64,
    /// Discharge coefficient of the piston orifices `C_d1`, (3.11). Table 3.1: 0.7.
    pub C_d1: f64,
    /// Discharge coefficient of the cylinder orifice `C_d2`, (3.12). Table 3.1: 0.7.
    pub C_d2: f64,
    /// Area of ONE piston orifice `a_1` (m^2), (3.11). Table 3.1: 1.35e-5.
    pub a_1: f64,
    /// Area of the cylinder orifice `a_2` (m^2), (3.12). Table 3.1: 1.35e-5.
    pub a_2: f64,
    /// Number `n` of identical piston orifices, (3.11). Table 3.1: 4.
    pub n: f64,
    /// Polytropic exponent `gamma`, (3.6), (3.19). Table 3.1: 1.4 (thesis range 1..1.4).
    pub gamma: f64,
    /// Absolute gas charge pressure `p_a` (Pa) at volume `V_a`, (3.6). Table 3.1: 15e5.
    pub p_a: f64,
    /// Gas charge volume `V_a` (m^3), (3.6), (3.7). Table 3.1: 2.8e-4.
    pub V_a: f64,
    /// Atmospheric pressure `p_at` (Pa), used in the static balance (3.5) only (see module
    /// doc). Table 3.1: 101300.
    pub p_at: f64,
    /// Tuning factor `nu` of the limiting pressure, (3.37). Not fixed by Table 3.1; the
    /// thesis's reference case is `nu = 1` (section 3.7), the default.
    pub nu: f64,
    /// Design amplitude `X_1` (m) of the base excitation in the tuning rule (3.36)-(3.37).
    /// Table 3.1: 0.05 m.
    pub X_1: f64,
    /// Override of the limiting pressure `(p_12)_0` (Pa): used when > 0, otherwise the
    /// tuning rule (3.37) gives it. Not a thesis quantity; default 0 (tuning rule).
    pub p_12_0_set: f64,
    /// Force-reduction coefficient `epsilon` of the 'off' state of the on-off schemes
    /// (3.25), (3.27), 0 <= epsilon <= 1. The thesis does not state its value; default 0.3,
    /// calibrated so that scheme II reproduces the thesis's acceleration ratio 0.79 at
    /// omega/omega_n = 3 (section 3.7; our SDOF simulation gives 0.78).
    pub epsilon: f64,
    /// Damper stroke `l` (m). Not in Table 3.1; Table 4.1: 0.4 m. Only used by
    /// [`stroke_limits`] (and by the chapter-4 model).
    pub l: f64,
    /// Gravitational acceleration `g` (m/s^2) of the static balance (3.5). Not stated in the
    /// thesis; default [`elements::G`].
    pub g: f64,
    /// Regularization (not in the thesis): orifice jet velocity `u_t` (m/s) of the
    /// laminar-turbulent transition, see [`OrificeLaw`]. 0 (default) gives the
    /// thesis's pure turbulent square-root law (3.11), (3.12).
    pub u_t: f64,
}

impl Default for DamperParams {
    /// Table 3.1, plus `l` from Table 4.1 and the non-thesis defaults documented per field.
    fn default() -> Self {
        DamperParams {
            m: 65.0,
            k: 4000.0,
            rho: 797.0,
            A_p: 2.03e-3,
            A_r: 1.27e-4,
            C_d1: 0.7,
            C_d2: 0.7,
            a_1: 1.35e-5,
            a_2: 1.35e-5,
            n: 4.0,
            gamma: 1.4,
            p_a: 15e5,
            V_a: 2.8e-4,
            p_at: 101300.0,
            nu: 1.0,
            X_1: 0.05,
            p_12_0_set: 0.0,
            epsilon: 0.3,
            l: 0.4,
            g: elements::G,
            u_t: 0.0,
        }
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
        if !(self.n.is_finite() && self.n >= 1.0) {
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

    /// The piston orifices (`n` of area `a_1`, `C_d1`) and the cylinder orifice (`a_2`,
    /// `C_d2`) of (3.11), (3.12), with the regularization `u_t`.
    pub fn orifices(&self) -> (OrificeLaw, OrificeLaw) {
        (
            OrificeLaw {
                rho: self.rho,
                C_d: self.C_d1,
                a: self.n * self.a_1,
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
            * (self.A_p / (self.n * self.n * self.C_d1 * self.C_d1) * (self.A_p / self.a_1).powi(2)
                + self.A_r / (self.C_d2 * self.C_d2) * (self.A_r / self.a_2).powi(2))
    }

    /// The constant ratio `p_32 / p_12` of (3.28) (thesis pure square-root law).
    pub fn p_32_over_p_12(&self) -> f64 {
        (self.C_d1 / self.C_d2 * self.n * self.a_1 / self.a_2 * self.A_r / self.A_p).powi(2)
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

/// The four chapter-3 damper variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DamperModel {
    /// Passive fixed-orifice damper (3.22)-(3.24).
    FixedOrifice,
    /// Ideal tunable pressure-limited damper (3.29)-(3.31), (3.37).
    PressureLimited,
    /// Semi-active on-off scheme I (Rakheja), relative-displacement switching (3.25).
    OnOffI,
    /// Semi-active on-off scheme II (Margolis et al.), skyhook-type switching (3.27).
    OnOffII,
}

/// Everything the damper FMU publishes at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DamperOutputs {
    /// Total dynamic force `f = f_d + f_a` (N), tension positive, (3.4) (thesis `f_ds`).
    pub f: f64,
    /// Orifice damping force `f_d = p_12 A_p + p_32 A_r` (N), (3.10), (3.23), (3.25), (3.27), (3.31).
    pub f_d: f64,
    /// Gas-spring force `f_a = -p_30 A_r = (p_0 - p_3) A_r` (N), (3.21), (3.24).
    pub f_a: f64,
    /// Absolute pressure in chamber I (rod side) `p_1 = p_2 + p_12` (Pa).
    pub p_1: f64,
    /// Absolute pressure in chamber II (full bore) `p_2 = p_3 - p_32` (Pa).
    pub p_2: f64,
    /// Absolute gas pressure in chamber III `p_3` (Pa), (3.19).
    pub p_3: f64,
    /// Pressure differential across the piston `p_12` (Pa), (3.17), limited by (3.31).
    pub p_12: f64,
    /// Pressure differential across the cylinder orifice `p_32` (Pa), (3.18).
    pub p_32: f64,
    /// The constant ratio `p_32 / p_12` of (3.28) (a parameter function; with `u_t > 0` the
    /// instantaneous ratio deviates from it at small velocities).
    pub p_32_over_p_12: f64,
    /// Gas volume `V_3 = V_0 + A_r z` (m^3), (3.20).
    pub V_3: f64,
    /// Factor applied to the fixed-orifice pressure drops: 1 ('on' / below the limit),
    /// `epsilon` (on-off 'off'), `(p_12)_0/|p_12|` (pressure limit active).
    pub damping_scale: f64,
}

/// Fixed-orifice pressure drops `(p_12, p_32)` for the relative velocity `zdot`:
/// (3.13)-(3.18) (flows `Q_12 = A_p zdot`, `Q_32 = A_r zdot`), regularized when `u_t > 0`.
fn orifice_pressures(p: &DamperParams, zdot: f64) -> (f64, f64) {
    let (piston, cylinder) = p.orifices();
    (
        piston.pressure_drop(p.A_p * zdot),
        cylinder.pressure_drop(p.A_r * zdot),
    )
}

/// `(dp_12/dzdot, dp_32/dzdot)` of [`orifice_pressures`].
fn orifice_pressure_slopes(p: &DamperParams, zdot: f64) -> (f64, f64) {
    let (piston, cylinder) = p.orifices();
    (
        p.A_p * piston.pressure_drop_slope(p.A_p * zdot),
        p.A_r * cylinder.pressure_drop_slope(p.A_r * zdot),
    )
}

/// The damping scale of each variant (see [`DamperOutputs::damping_scale`]).
///
/// On the switching boundaries (`z zdot = 0` for (3.25), `xdot zdot = 0` for (3.27)), which
/// the thesis leaves open, the damper is 'on' (full damping).
fn damping_scale(
    model: DamperModel,
    p: &DamperParams,
    z: f64,
    zdot: f64,
    xdot: f64,
    p_12_raw: f64,
) -> f64 {
    match model {
        DamperModel::FixedOrifice => 1.0,
        DamperModel::OnOffI => {
            if z * zdot > 0.0 {
                p.epsilon
            } else {
                1.0
            }
        }
        DamperModel::OnOffII => {
            if xdot * zdot < 0.0 {
                p.epsilon
            } else {
                1.0
            }
        }
        DamperModel::PressureLimited => {
            let p_12_0 = p.p_12_0();
            if p_12_raw.abs() > p_12_0 {
                p_12_0 / p_12_raw.abs()
            } else {
                1.0
            }
        }
    }
}

/// Damper force and pressures of `model` at relative displacement `z`, relative velocity
/// `zdot` and (scheme II only; ignored otherwise) absolute velocity `xdot` of the upper mass.
///
/// * gas spring (3.19)-(3.21), (3.24): `f_a = (p_0 - p_3) A_r`, `p_3 = p_0 (V_0/(V_0 + A_r z))^gamma`;
/// * fixed orifice (3.17), (3.18), (3.23): `f_d = p_12 A_p + p_32 A_r = C |zdot| zdot`;
/// * on-off I (3.25) / II (3.27): `f_d` multiplied by `epsilon` in the 'off' state;
/// * pressure limited (3.31): `f_d = alpha p_12` while `|p_12| <= (p_12)_0`, else
///   `alpha (p_12)_0 sgn(p_12)` with `(p_12)_0` from (3.37) or `p_12_0_set`.
///
/// Readings: in the reduced states the thesis scales the whole damping force, i.e. both
/// `p_12` and `p_32` (this keeps `f_d = p_12 A_p + p_32 A_r` and (3.28)); we report the
/// pressures scaled alike. (A relief valve across the piston would physically leave
/// `p_32 = f(A_r zdot)` unchanged; the difference is `(1 - s) p_32 A_r`, about 0.4 % of `f_d`
/// for Table 3.1.) With `u_t > 0` the pressure drops follow the regularized orifice law.
pub fn damper_outputs(
    model: DamperModel,
    z: f64,
    zdot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<DamperOutputs> {
    p.validate()?;
    damper_outputs_validated(model, z, zdot, xdot, p, eq)
}

/// [`damper_outputs`] for parameters already accepted by [`DamperParams::validate`] (the
/// FMU checks them once at initialization; this is its per-step path). Inputs are checked.
pub fn damper_outputs_validated(
    model: DamperModel,
    z: f64,
    zdot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<DamperOutputs> {
    require_finite("z", z)?;
    require_finite("zdot", zdot)?;
    require_finite("xdot", xdot)?;
    let V_3 = eq.V_0 + gas_volume_change(p, z);
    let p_3 = gas_pressure(eq, p, gas_volume_change(p, z))
        .map_err(|e| PhysicsError(format!("z = {z} m: {e}")))?;
    let (p_12_raw, p_32_raw) = orifice_pressures(p, zdot);
    let s = damping_scale(model, p, z, zdot, xdot, p_12_raw);
    let (p_12, p_32) = (s * p_12_raw, s * p_32_raw);
    let f_d = p_12 * p.A_p + p_32 * p.A_r;
    let f_a = (eq.p_0 - p_3) * p.A_r;
    let p_2 = p_3 - p_32;
    let out = DamperOutputs {
        f: f_d + f_a,
        f_d,
        f_a,
        p_1: p_2 + p_12,
        p_2,
        p_3,
        p_12,
        p_32,
        p_32_over_p_12: p.p_32_over_p_12(),
        V_3,
        damping_scale: s,
    };
    for (name, v) in [
        ("f", out.f),
        ("p_1", out.p_1),
        ("p_2", out.p_2),
        ("p_12", out.p_12),
    ] {
        require_finite(name, v)
            .map_err(|e| PhysicsError(format!("z = {z}, zdot = {zdot}: {e}")))?;
    }
    Ok(out)
}

/// Fixed-orifice damper with gas spring, (3.22)-(3.24).
pub fn fixed_orifice(
    z: f64,
    zdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<DamperOutputs> {
    damper_outputs(DamperModel::FixedOrifice, z, zdot, 0.0, p, eq)
}

/// Ideal tunable pressure-limited damper with gas spring, (3.24), (3.29)-(3.31), (3.37).
pub fn pressure_limited(
    z: f64,
    zdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<DamperOutputs> {
    damper_outputs(DamperModel::PressureLimited, z, zdot, 0.0, p, eq)
}

/// Semi-active on-off scheme I with gas spring, (3.24), (3.25): 'off' when `z zdot > 0`.
pub fn on_off_scheme_1(
    z: f64,
    zdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<DamperOutputs> {
    damper_outputs(DamperModel::OnOffI, z, zdot, 0.0, p, eq)
}

/// Semi-active on-off scheme II with gas spring, (3.24), (3.27): 'off' when `xdot zdot < 0`.
pub fn on_off_scheme_2(
    z: f64,
    zdot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<DamperOutputs> {
    damper_outputs(DamperModel::OnOffII, z, zdot, xdot, p, eq)
}

/// Time derivative `df/dt` (N/s) of the total force for the motion `(z, zdot, zddot)`:
/// `df/dt = (df_d/dzdot) zddot + (df_a/dz) zdot`, with `df_a/dz = gamma p_3 A_r^2 / V_3`
/// (from (3.19)-(3.20), (3.24)) and `df_d/dzdot` the derivative of the current mode: `2 s C |zdot|`
/// for the thesis law (zero inside the pressure limit, where `f_d = alpha (p_12)_0 sgn`).
/// The jumps of the on-off force at switching instants (Dirac terms) are not included: this
/// is the derivative within the mode selected by `(z, zdot, xdot)`.
pub fn force_rate(
    model: DamperModel,
    z: f64,
    zdot: f64,
    zddot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<f64> {
    require_finite("zddot", zddot)?;
    let out = damper_outputs(model, z, zdot, xdot, p, eq)?;
    let df_a_dz = p.gamma * out.p_3 * p.A_r * p.A_r / out.V_3;
    let (p_12_raw, p_32_raw) = orifice_pressures(p, zdot);
    let (dp_12, dp_32) = orifice_pressure_slopes(p, zdot);
    let df_d_dzdot = if model == DamperModel::PressureLimited && out.damping_scale < 1.0 {
        // f_d = (p_12)_0 sgn(p_12) (A_p + A_r p_32/p_12); only the ratio can vary (u_t > 0).
        let ratio_slope = (dp_32 * p_12_raw - p_32_raw * dp_12) / (p_12_raw * p_12_raw);
        p.p_12_0() * p_12_raw.signum() * p.A_r * ratio_slope
    } else {
        out.damping_scale * (dp_12 * p.A_p + dp_32 * p.A_r)
    };
    let rate = df_d_dzdot * zddot + df_a_dz * zdot;
    require_finite("df/dt", rate)?;
    Ok(rate)
}

/// Damping parameter `beta = f_d / (2 sqrt(m k) |zdot|)`, (3.32). Error at `zdot = 0`.
pub fn damping_parameter(p: &DamperParams, f_d: f64, zdot: f64) -> PResult<f64> {
    require_finite("f_d", f_d)?;
    if !(zdot.is_finite() && zdot != 0.0) {
        return Err(PhysicsError(format!(
            "zdot = {zdot}: the damping parameter (3.32) needs a finite non-zero zdot"
        )));
    }
    Ok(f_d / (2.0 * (p.m * p.k).sqrt() * zdot.abs()))
}

/// `rho/(2 n^2 C_d1^2) (A_p/a_1)^2`, the factor of `|zdot| zdot` in `p_12`, (3.17).
fn piston_pressure_coefficient(p: &DamperParams) -> f64 {
    p.rho / (2.0 * (p.n * p.C_d1).powi(2)) * (p.A_p / p.a_1).powi(2)
}

/// Closed form (3.33) of the fixed-orifice damping parameter (thesis law, `u_t` ignored).
pub fn damping_parameter_fixed(p: &DamperParams, zdot: f64) -> f64 {
    p.alpha() / (2.0 * (p.m * p.k).sqrt()) * piston_pressure_coefficient(p) * zdot.abs()
}

/// Closed form (3.34) of the ideal pressure-limited damping parameter (thesis law).
pub fn damping_parameter_limited(p: &DamperParams, zdot: f64) -> f64 {
    let p_12 = piston_pressure_coefficient(p) * zdot * zdot;
    if p_12 < p.p_12_0() {
        damping_parameter_fixed(p, zdot)
    } else {
        p.alpha() * p.p_12_0() / (2.0 * (p.m * p.k).sqrt() * zdot.abs())
    }
}

fn require_amplitude_and_frequency(Z: f64, omega: f64) -> PResult<()> {
    require_non_negative("Z (displacement amplitude)", Z)?;
    require_positive("omega", omega)
}

/// Energy (J) dissipated per cycle by the fixed-orifice damper under `z = Z sin(omega t)`,
/// (5.16): `E_d = (8/3) C omega^2 Z^3` (thesis law, `u_t` ignored), equivalent to
/// `c_eq = 8 c_2 omega Z / (3 pi)` (5.17) with `c_2 = C` ((5.18) equals (3.26)).
pub fn fixed_orifice_energy_per_cycle(p: &DamperParams, Z: f64, omega: f64) -> PResult<f64> {
    p.validate()?;
    require_amplitude_and_frequency(Z, omega)?;
    Ok(8.0 / 3.0 * p.C() * omega * omega * Z.powi(3))
}

/// Energy (J) dissipated per cycle by the ideal pressure-limited damper under
/// `z = Z sin(omega t)`, (5.20)-(5.21) with `F_0 = alpha (p_12)_0`:
/// `E_d = 4 [c_2 Z^3 omega^2 (2/3 - cos th_0 + cos^3 th_0 / 3) + F_0 Z cos th_0]`,
/// `th_0 = omega t_0 = asin(sqrt(F_0/c_2) / (Z omega))`; `(8/3) C omega^2 Z^3` if the limit is
/// never reached (`c_2 Z^2 omega^2 <= F_0`). (5.20)-(5.21) measure `t` from a zero of the
/// velocity (`zdot = Z omega sin(omega t)`); the energy does not depend on that phase.
pub fn pressure_limited_energy_per_cycle(p: &DamperParams, Z: f64, omega: f64) -> PResult<f64> {
    p.validate()?;
    require_amplitude_and_frequency(Z, omega)?;
    let (c_2, F_0) = (p.C(), p.alpha() * p.p_12_0());
    let peak_force = c_2 * (Z * omega).powi(2);
    if peak_force <= F_0 {
        return fixed_orifice_energy_per_cycle(p, Z, omega);
    }
    let cos_th_0 = (1.0 - F_0 / peak_force).sqrt(); // cos(asin(sqrt(F_0/c_2)/(Z omega)))
    Ok(4.0
        * (c_2 * Z.powi(3) * omega * omega * (2.0 / 3.0 - cos_th_0 + cos_th_0.powi(3) / 3.0)
            + F_0 * Z * cos_th_0))
}

/// Equivalent viscous damping `c_eq = E_d / (pi omega Z^2)` (N s/m) of an energy `E_d`
/// dissipated per cycle at amplitude `Z`, the energy-similarity rule behind (5.17), (5.22).
///
/// Found wrong in the thesis: the prefactor of the second branch of (5.22) is printed
/// `4/(pi omega Z)`; the dimensions (N s/m) and continuity with the first branch at the onset
/// of limiting require `4/(pi omega Z^2)`, which this function implies.
pub fn equivalent_damping(E_d: f64, Z: f64, omega: f64) -> PResult<f64> {
    require_finite("E_d", E_d)?;
    require_positive("Z (displacement amplitude)", Z)?;
    require_positive("omega", omega)?;
    Ok(E_d / (std::f64::consts::PI * omega * Z * Z))
}

/// Energy (J) processed per cycle by the gas spring under `z = Z sin(omega t)`, (5.26)-(5.27):
/// `E_k = -2 p_0 V_0 [h(1 + r) + h(1 - r)]`, `r = A_r Z / V_0`, `h(x) = (x^(1-gamma) - 1)/(1-gamma)`
/// (`= ln x` for `gamma = 1`), which is the thesis's two-case formula written in one
/// cancellation-free form. Independent of `omega`. Error if `Z >= V_0 / A_r` (gas collapse).
pub fn gas_spring_processed_energy(
    eq: &StaticEquilibrium,
    p: &DamperParams,
    Z: f64,
) -> PResult<f64> {
    p.validate()?;
    require_non_negative("Z (displacement amplitude)", Z)?;
    require_positive("V_0", eq.V_0)?;
    require_positive("p_0", eq.p_0)?;
    let r = p.A_r * Z / eq.V_0;
    if r >= 1.0 {
        return Err(PhysicsError(format!(
            "Z = {Z} m: A_r Z / V_0 = {r} >= 1, the gas volume collapses at z = -Z"
        )));
    }
    let s = 1.0 - p.gamma;
    let h = |x: f64| {
        if s == 0.0 {
            x.ln()
        } else {
            (s * x.ln()).exp_m1() / s
        }
    };
    Ok(-2.0 * eq.p_0 * eq.V_0 * (h(1.0 + r) + h(1.0 - r)))
}

/// Equivalent linear stiffness `k_eq = E_k / (2 Z^2)` (N/m) of the gas spring, (5.25), (5.28).
pub fn gas_spring_equivalent_stiffness(
    eq: &StaticEquilibrium,
    p: &DamperParams,
    Z: f64,
) -> PResult<f64> {
    require_positive("Z (displacement amplitude)", Z)?;
    Ok(gas_spring_processed_energy(eq, p, Z)? / (2.0 * Z * Z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const ALL: [DamperModel; 4] = [
        DamperModel::FixedOrifice,
        DamperModel::PressureLimited,
        DamperModel::OnOffI,
        DamperModel::OnOffII,
    ];

    fn setup() -> (DamperParams, StaticEquilibrium) {
        let p = DamperParams::default();
        let eq = static_equilibrium(&p).unwrap();
        (p, eq)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    /// Trapezoid rule on `n` equal panels of [0, t_end].
    fn trapezoid(t_end: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
        let h = t_end / n as f64;
        let inner: f64 = (1..n).map(|i| f(i as f64 * h)).sum();
        h * (0.5 * f(0.0) + inner + 0.5 * f(t_end))
    }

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
    fn zero_dynamic_force_at_equilibrium_in_all_variants() {
        let (p, eq) = setup();
        for model in ALL {
            let o = damper_outputs(model, 0.0, 0.0, 0.0, &p, &eq).unwrap();
            assert_eq!(
                (o.f, o.f_d, o.f_a, o.p_12, o.p_32),
                (0.0, 0.0, 0.0, 0.0, 0.0),
                "{model:?}"
            );
            assert_eq!(
                (o.p_1, o.p_2, o.p_3, o.V_3),
                (eq.p_0, eq.p_0, eq.p_0, eq.V_0),
                "{model:?}"
            );
        }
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
    fn on_off_schemes_switch_as_3_25_and_3_27() {
        let (p, eq) = setup();
        let full = |zdot: f64| p.C() * zdot.abs() * zdot;
        for (z, zdot, on) in [
            (0.02, 0.3, false),
            (0.02, -0.3, true),
            (-0.02, -0.3, false),
            (-0.02, 0.3, true),
        ] {
            let o = on_off_scheme_1(z, zdot, &p, &eq).unwrap();
            let expected = if on {
                full(zdot)
            } else {
                p.epsilon * full(zdot)
            };
            assert!(
                rel(o.f_d, expected) < 1e-12,
                "scheme I z = {z}, zdot = {zdot}"
            );
        }
        for (xdot, zdot, on) in [
            (0.5, 0.3, true),
            (-0.5, 0.3, false),
            (0.5, -0.3, false),
            (-0.5, -0.3, true),
        ] {
            let o = on_off_scheme_2(0.01, zdot, xdot, &p, &eq).unwrap();
            let expected = if on {
                full(zdot)
            } else {
                p.epsilon * full(zdot)
            };
            assert!(
                rel(o.f_d, expected) < 1e-12,
                "scheme II xdot = {xdot}, zdot = {zdot}"
            );
        }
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
    fn dissipated_energy_matches_5_16_to_5_22() {
        let (p, eq) = setup();
        let Z = 0.06;
        let limit_omega = (p.alpha() * p.p_12_0() / p.C()).sqrt() / Z; // onset of limiting
        for omega in [0.5 * limit_omega, 1.5 * limit_omega, 6.0 * limit_omega] {
            let period = 2.0 * PI / omega;
            for (model, closed) in [
                (
                    DamperModel::FixedOrifice,
                    fixed_orifice_energy_per_cycle(&p, Z, omega).unwrap(),
                ),
                (
                    DamperModel::PressureLimited,
                    pressure_limited_energy_per_cycle(&p, Z, omega).unwrap(),
                ),
            ] {
                let numeric = trapezoid(period, 40_000, |t| {
                    let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                    damper_outputs(model, z, zdot, 0.0, &p, &eq).unwrap().f_d * zdot
                });
                assert!(
                    rel(numeric, closed) < 1e-6,
                    "{model:?} omega = {omega}: {numeric} vs {closed}"
                );
            }
        }
        // (5.17), and continuity of the corrected (5.22) with it at the onset of limiting.
        let omega = 10.0;
        let c_eq = equivalent_damping(
            fixed_orifice_energy_per_cycle(&p, Z, omega).unwrap(),
            Z,
            omega,
        )
        .unwrap();
        assert!(rel(c_eq, 8.0 * p.C() * omega * Z / (3.0 * PI)) < 1e-14);
        let at_onset =
            pressure_limited_energy_per_cycle(&p, Z, limit_omega * (1.0 + 1e-9)).unwrap();
        assert!(
            rel(
                at_onset,
                fixed_orifice_energy_per_cycle(&p, Z, limit_omega).unwrap()
            ) < 1e-6
        );
        // Well above the limit the damper acts like a friction damper: E -> 4 F_0 Z.
        let far = pressure_limited_energy_per_cycle(&p, Z, 1e3 * limit_omega).unwrap();
        assert!(rel(far, 4.0 * p.alpha() * p.p_12_0() * Z) < 1e-5);
    }

    #[test]
    fn gas_spring_processed_energy_matches_5_26_to_5_28() {
        for gamma in [1.4, 1.0, 1.0 + 1e-9] {
            let p = DamperParams {
                gamma,
                ..Default::default()
            };
            let eq = static_equilibrium(&p).unwrap();
            for Z in [0.05, 1.5] {
                let omega = 7.0;
                // The four same-orientation intervals of (5.26) are the quarters of the cycle.
                let numeric = trapezoid(2.0 * PI / omega, 40_000, |t| {
                    let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                    (fixed_orifice(z, 0.0, &p, &eq).unwrap().f_a * zdot).abs()
                });
                let closed = gas_spring_processed_energy(&eq, &p, Z).unwrap();
                assert!(
                    rel(numeric, closed) < 1e-6,
                    "gamma = {gamma}, Z = {Z}: {numeric} vs {closed}"
                );
            }
            // Small amplitude: k_eq tends to the linearized gas stiffness gamma p_0 A_r^2 / V_0.
            let k_lin = gamma * eq.p_0 * p.A_r * p.A_r / eq.V_0;
            assert!(
                rel(
                    gas_spring_equivalent_stiffness(&eq, &p, 1e-4).unwrap(),
                    k_lin
                ) < 1e-6
            );
        }
        let (p, eq) = setup();
        assert!(gas_spring_processed_energy(&eq, &p, 1.01 * eq.V_0 / p.A_r).is_err());
    }

    #[test]
    fn damping_parameters_3_33_3_34_and_tuning_rule_3_35_3_36() {
        let (p, eq) = setup();
        for zdot in [0.05, 0.2, 0.29, 0.3, 1.0, 3.0] {
            let fixed = fixed_orifice(0.0, zdot, &p, &eq).unwrap();
            let limited = pressure_limited(0.0, zdot, &p, &eq).unwrap();
            assert!(
                rel(
                    damping_parameter(&p, fixed.f_d, zdot).unwrap(),
                    damping_parameter_fixed(&p, zdot)
                ) < 1e-12
            );
            assert!(
                rel(
                    damping_parameter(&p, limited.f_d, zdot).unwrap(),
                    damping_parameter_limited(&p, zdot)
                ) < 1e-12
            );
        }
        // With nu = 1 (3.36), in the limited regime beta equals the resonant linear damping
        // ratio |x_1'| / (2 |z'|) of (3.35), |x_1'| = X_1 omega_n.
        let omega_n = (p.k / p.m).sqrt();
        for zdot in [0.5, 1.0, 2.0] {
            assert!(
                rel(
                    damping_parameter_limited(&p, zdot),
                    p.X_1 * omega_n / (2.0 * zdot)
                ) < 1e-12
            );
        }
        assert!(damping_parameter(&p, 1.0, 0.0).is_err());
    }

    #[test]
    fn force_rate_matches_finite_differences() {
        let (p, eq) = setup();
        let reg = DamperParams {
            u_t: 0.05,
            ..Default::default()
        };
        let (Z, omega, xdot) = (0.04f64, 9.0f64, 0.3);
        for params in [&p, &reg] {
            for model in ALL {
                for t in [0.05f64, 0.13, 0.3, 0.41] {
                    let (z, zdot, zddot) = (
                        Z * (omega * t).sin(),
                        Z * omega * (omega * t).cos(),
                        -Z * omega * omega * (omega * t).sin(),
                    );
                    let f_at = |t: f64| {
                        let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                        damper_outputs(model, z, zdot, xdot, params, &eq).unwrap().f
                    };
                    let h = 1e-6;
                    let numeric = (f_at(t + h) - f_at(t - h)) / (2.0 * h);
                    let rate = force_rate(model, z, zdot, zddot, xdot, params, &eq).unwrap();
                    assert!(
                        (rate - numeric).abs() < 1e-4 * rate.abs().max(1.0),
                        "{model:?} t = {t}: {rate} vs {numeric}"
                    );
                }
            }
        }
    }

    #[test]
    fn regularized_orifice_law_adds_the_laminar_term_to_the_damper_force() {
        // Regularized damper force (u_t from Re_t = 10, nu_k = 2e-5 m^2/s) vs the thesis law.
        let (p, eq) = setup();
        let reg = DamperParams {
            u_t: elements::laminar_transition_velocity(10.0, 2e-5, p.a_1).unwrap(),
            ..Default::default()
        };
        assert!((reg.u_t - 0.0482).abs() < 1e-3);
        let (thesis, regularized) = (
            fixed_orifice(0.0, 0.5, &p, &eq).unwrap().f_d,
            fixed_orifice(0.0, 0.5, &reg, &eq).unwrap().f_d,
        );
        // Exactly the laminar term (rho/2) u_t (A_p u_1 + A_r u_2) with the jet velocities u_i.
        let (u_1, u_2) = (
            p.A_p * 0.5 / (p.n * p.C_d1 * p.a_1),
            p.A_r * 0.5 / (p.C_d2 * p.a_2),
        );
        let laminar = 0.5 * p.rho * reg.u_t * (p.A_p * u_1 + p.A_r * u_2);
        assert!(rel(regularized - thesis, laminar) < 1e-9 && laminar / thesis < 2e-3);
        // ...and gives finite damping at small velocity where the thesis law gives none.
        let small = 1e-5;
        let c_small = fixed_orifice(0.0, small, &reg, &eq).unwrap().f_d / small;
        assert!(c_small > 1.0 && fixed_orifice(0.0, small, &p, &eq).unwrap().f_d / small < 0.1);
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

    /// Section 3.7 (magnitude, not digits): at omega/omega_n = 3 the thesis reports
    /// acceleration ratios 0.31 (tunable, nu = 1), 0.711 (on-off I), 0.79 (on-off II).
    /// SDOF (3.1) under x_1 = X_1 sin(omega t), fixed-step RK4 (test only).
    #[test]
    fn sdof_acceleration_ratio_at_three_omega_n_has_the_thesis_magnitude() {
        let (p, eq) = setup();
        let omega = 3.0 * (p.k / p.m).sqrt();
        let ratio = |model: DamperModel| {
            let (steps, cycles) = (400usize, 30usize);
            let dt = 2.0 * PI / omega / steps as f64;
            let acc = |t: f64, x: f64, v: f64| {
                let (x_1, v_1) = (p.X_1 * (omega * t).sin(), p.X_1 * omega * (omega * t).cos());
                let f = damper_outputs(model, x - x_1, v - v_1, v, &p, &eq)
                    .unwrap()
                    .f;
                -(p.k * (x - x_1) + f) / p.m
            };
            let (mut x, mut v, mut peak) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..steps * cycles {
                let t = i as f64 * dt;
                let (k1x, k1v) = (v, acc(t, x, v));
                let (k2x, k2v) = (
                    v + 0.5 * dt * k1v,
                    acc(t + 0.5 * dt, x + 0.5 * dt * k1x, v + 0.5 * dt * k1v),
                );
                let (k3x, k3v) = (
                    v + 0.5 * dt * k2v,
                    acc(t + 0.5 * dt, x + 0.5 * dt * k2x, v + 0.5 * dt * k2v),
                );
                let (k4x, k4v) = (v + dt * k3v, acc(t + dt, x + dt * k3x, v + dt * k3v));
                x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
                if i >= steps * (cycles - 5) {
                    peak = peak.max(acc(t + dt, x, v).abs());
                }
            }
            peak / (p.X_1 * omega * omega)
        };
        let (fixed, tunable, scheme_2) = (
            ratio(DamperModel::FixedOrifice),
            ratio(DamperModel::PressureLimited),
            ratio(DamperModel::OnOffII),
        );
        assert!(
            (0.2..0.4).contains(&tunable),
            "tunable {tunable} (thesis 0.31)"
        );
        assert!(
            (0.7..0.85).contains(&scheme_2),
            "on-off II {scheme_2} (thesis 0.79)"
        );
        assert!(tunable < scheme_2 && scheme_2 < fixed, "fixed {fixed}");
    }
}
