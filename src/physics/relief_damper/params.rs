//! Parameters of the higher-order damper (Tables 4.1, 4.2) and their validation: the
//! user-facing valve parameters [`ValveParams`] (the FMU's, suffixed `_c`/`_e`), and what
//! the equations read, [`Valve`] and [`ReliefDamperParams`], derived from them by
//! [`ReliefDamperParams::resolve`].
#![allow(non_snake_case)]

use super::super::damper::DamperParams;
use super::super::elements;
use super::super::error::{PResult, PhysicsError, require_non_negative, require_positive};
use serde::{Deserialize, Serialize};

/// Table 4.1 as [`DamperParams`] (mass, spring, damper geometry of chapter 4); the fields
/// Table 4.1 does not set keep the chapter-3 defaults of [`DamperParams::default`] (`p_at`,
/// `g`, `nu = 1`, `epsilon`, `p_12_0_set = 0`, `u_t = 0`: in variants 5, 6 the default
/// transition velocity [`default_transition_velocity`], 0.10 m/s).
pub fn table_4_1_damper() -> DamperParams {
    DamperParams {
        m: 365.0,
        k: 18730.0,
        A_p: 2.5e-3,
        A_r: 3.14e-4,
        a_1: 3.14e-6,
        a_2: 6.28e-6,
        V_a: 3.0e-4,
        ..DamperParams::default()
    }
}

/// Transition Reynolds number `Re_t` of the default `u_t` of variants 5, 6 (module doc).
pub const RE_T: f64 = 10.0;
/// Kinematic viscosity `nu_k` (m^2/s) of the default `u_t` of variants 5, 6 (module doc).
pub const NU_K: f64 = 2e-5;
/// Contact stiffness of seat and stop (N/m), a regularization (module doc): 1e6.
pub const K_STOP: f64 = 1e6;
/// Port arc radius `R_r` of Table 4.2 (Figure 4.2), m: the default of both chapters' valves
/// (chapter 6 takes its port geometry from Table 4.2).
pub const PORT_R_R: f64 = 0.0025;
/// Distance `L_r` between the port arc centres of Table 4.2, m.
pub const PORT_L_R: f64 = 0.02;
/// Spool travel beyond the opening edge at which the Table 4.2 port is fully open,
/// `L_r + 2 R_r` (4.40), m.
pub const PORT_OPEN_TRAVEL: f64 = PORT_L_R + 2.0 * PORT_R_R;

/// The jet velocity `u_t` the higher-order model uses when `u_t = 0` is given (it needs a
/// finite slope at `p_12 = 0`): [`elements::laminar_transition_velocity`] with
/// [`RE_T`], [`NU_K`] and one piston orifice `a_1`; 0.10 m/s for Table 4.1.
pub fn default_transition_velocity(a_1: f64) -> PResult<f64> {
    elements::laminar_transition_velocity(RE_T, NU_K, a_1)
}

crate::params! {
    /// One pressure-relief valve as the user gives it (Table 4.2; Figure 4.2 port geometry):
    /// the FMU's parameters of one valve, whose names carry the suffix `_c` (compression) or
    /// `_e` (extension). Its nesting fills the descriptions' placeholders: `{valve}` (which
    /// valve), `{motion}` (its spool's equation of motion, (4.6) or (4.7)) and `{force}` (the
    /// pressure force on its spool, (4.8) or (4.9)). [`ValveParams::resolve`] derives the
    /// [`Valve`] the equations read.
    pub struct ValveParams {
        m_r: f64 = 0.056, "kg",
            "Spool mass of the {valve} relief valve {motion} (Table 4.2); variant 5", min = crate::params::POSITIVE;
        k_r: f64 = 2000.0, "N/m",
            "Spring stiffness of the {valve} relief valve {motion}, (4.15) (Table 4.2); variant 5", min = crate::params::POSITIVE;
        c_r: f64 = 8.5, "N.s/m",
            "Viscous damping of the {valve} relief-valve spool {motion} (Table 4.2); variant 5", min = 0.0;
        a_r: f64 = 2.0e-4, "m2",
            "Spool end area of the {valve} relief valve {force}, (4.14) (Table 4.2); variant 5", min = crate::params::POSITIVE;
        R_r: f64 = PORT_R_R, "m",
            "Port arc radius of the {valve} relief valve (4.31)-(4.40) (Table 4.2); variant 5", min = crate::params::POSITIVE;
        L_r: f64 = PORT_L_R, "m",
            "Distance between the port arc centres of the {valve} relief valve (4.35)-(4.40) (Table 4.2); variant 5", min = 0.0;
        C_dr: f64 = 0.7, "",
            "Discharge coefficient of the {valve} relief-valve opening (4.14) (Table 4.2); variant 5", min = crate::params::POSITIVE, max = 1.0;
        /// 0.033 m for Table 4.2.
        y_max: f64 = PORT_OPEN_TRAVEL + 0.008, "m",
            "Spool stop of the {valve} relief valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5", min = crate::params::POSITIVE;
        p_12_0_set: f64 = 0.0, "Pa",
            "Preset pressure (p_12)_0 of the {valve} relief valve, setting its overlap Y_0 = (p_12)_0 a_r / k_r (4.15), when > 0; 0 uses p_12_0; variant 5", min = 0.0;
    }
}

impl ValveParams {
    /// The valve the equations read, for the damper's limiting pressure `p_12_0` (3.37):
    /// the preset `p_12_0_set` if > 0, else `p_12_0`; the stop `Y_0 + y_max` from the seat;
    /// seat and stop contact [`K_STOP`] with critical damping `2 sqrt(K_STOP m_r)`. Checks
    /// what only the user-facing form has (`p_12_0_set >= 0`, `y_max > 0`), naming the
    /// variable with `suffix`; [`Valve::validate`] checks the rest.
    pub fn resolve(&self, p_12_0: f64, suffix: &str) -> PResult<Valve> {
        let preset = self.p_12_0_set;
        if !(preset.is_finite() && preset >= 0.0) {
            return Err(PhysicsError(format!(
                "p_12_0_set{suffix} = {preset}: must be >= 0 (0 uses p_12_0)"
            )));
        }
        if !(self.y_max > 0.0) {
            return Err(PhysicsError(format!(
                "y_max{suffix} = {}: the spool travel beyond the overlap must be > 0",
                self.y_max
            )));
        }
        let p_12_0 = if preset > 0.0 { preset } else { p_12_0 };
        Ok(Valve {
            m_r: self.m_r,
            k_r: self.k_r,
            c_r: self.c_r,
            a_r: self.a_r,
            R_r: self.R_r,
            L_r: self.L_r,
            C_dr: self.C_dr,
            p_12_0,
            y_max: p_12_0 * self.a_r / self.k_r + self.y_max,
            k_stop: K_STOP,
            c_stop: 2.0 * (K_STOP * self.m_r.max(0.0)).sqrt(),
        })
    }
}

/// One pressure-relief valve as the equations read it, derived by [`ValveParams::resolve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Valve {
    /// Spool mass `m_r` (kg), (4.6)/(4.7).
    pub m_r: f64,
    /// Spring rate `k_r` (N/m), (4.6)/(4.7), (4.15).
    pub k_r: f64,
    /// Viscous damping `c_r` (N s/m), (4.6)/(4.7).
    pub c_r: f64,
    /// Spool end area `a_r` (m^2), (4.8)/(4.9), (4.14).
    pub a_r: f64,
    /// Radius of the port arc `R_r` (m), (4.31)-(4.40).
    pub R_r: f64,
    /// Distance between the two arc centres `L_r` (m), (4.35)-(4.40).
    pub L_r: f64,
    /// Discharge coefficient of the valve opening `C_dr`, (4.14).
    pub C_dr: f64,
    /// Preset limiting pressure `(p_12)_0` (Pa), giving the overlap `Y_0 = (p_12)_0 a_r / k_r`
    /// (4.15). Default: the tuning rule (3.37) with `nu = 1` for Table 4.1, 3.72e5 Pa.
    pub p_12_0: f64,
    /// Travel stop `y_max` (m), measured from the seat: `Y_0` + the user's `y_max`.
    pub y_max: f64,
    /// Contact stiffness of seat and stop (N/m) (regularization, see module doc).
    pub k_stop: f64,
    /// Contact damping of seat and stop (N s/m), critical: `2 sqrt(k_stop m_r)`.
    pub c_stop: f64,
}

impl Valve {
    /// Spool overlap `Y_0 = (p_12)_0 a_r / k_r` (m), (4.15).
    pub fn Y_0(&self) -> f64 {
        self.p_12_0 * self.a_r / self.k_r
    }

    /// Check the valve; `suffix` (`_c`, `_e`) completes the FMU variable names.
    pub fn validate(&self, suffix: &str) -> PResult<()> {
        let name = |n: &str| format!("{n}{suffix}");
        for (n, v) in [
            ("m_r", self.m_r),
            ("k_r", self.k_r),
            ("a_r", self.a_r),
            ("R_r", self.R_r),
            ("p_12_0", self.p_12_0),
            ("y_max (from the seat)", self.y_max),
        ] {
            require_positive(&name(n), v)?;
        }
        for (n, v) in [
            ("c_r", self.c_r),
            ("L_r", self.L_r),
            ("k_stop", self.k_stop),
            ("c_stop", self.c_stop),
        ] {
            require_non_negative(&name(n), v)?;
        }
        if !(self.C_dr.is_finite() && self.C_dr > 0.0 && self.C_dr <= 1.0) {
            return Err(PhysicsError(format!(
                "C_dr{suffix} = {}: must lie in (0, 1]",
                self.C_dr
            )));
        }
        if self.y_max <= self.Y_0() {
            return Err(PhysicsError(format!(
                "valve {suffix}: the stop y_max = {} m from the seat must exceed the overlap Y_0 = p_12_0 a_r / k_r = {} m (4.15), else the valve never opens",
                self.y_max,
                self.Y_0()
            )));
        }
        Ok(())
    }
}

crate::params! {
    /// Fluid and mechanical compliance (Table 4.2). The stroke `l` of (4.25) is
    /// `DamperParams::l` (Table 4.1), not repeated here.
    pub struct ComplianceParams {
        /// Table 4.2: 6.9e8.
        beta_e1: f64 = 6.9e8, "Pa",
            "Effective bulk modulus of chamber I (4.18), (4.19) (Table 4.2); variants 5, 6", min = crate::params::POSITIVE;
        /// Table 4.2: 6.9e8.
        beta_e2: f64 = 6.9e8, "Pa",
            "Effective bulk modulus of chamber II (4.23), (4.24) (Table 4.2); variants 5, 6", min = crate::params::POSITIVE;
        /// Table 4.2: 5e-6.
        V_ro: f64 = 5e-6, "m3",
            "Equivalent volume of the connecting pipes, in each of chambers I and II (4.20), (4.25) (Table 4.2); variants 5, 6", min = crate::params::POSITIVE;
        /// `true`: the mass balance of [`super::ReliefDamperModel::evaluate`].
        conserve_mass: bool = false, "",
            "Variants 5, 6: liquid mass balance instead of the thesis's volume balances (4.21), (4.26), which create liquid at -(loop integral of V dp)/beta_e per dissipative cycle (drifting mean deflection and gas force); not a thesis option";
    }
}

impl ComplianceParams {
    /// Check the compliance parameters.
    pub fn validate(&self) -> PResult<()> {
        require_positive("beta_e1", self.beta_e1)?;
        require_positive("beta_e2", self.beta_e2)?;
        require_positive("V_ro", self.V_ro)
    }
}

/// All parameters of the higher-order damper, as the equations read them: derived from the
/// user-facing parameters by [`ReliefDamperParams::resolve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReliefDamperParams {
    /// Damper and SDOF parameters, `u_t > 0` (Table 4.1: [`table_4_1_damper`]).
    pub damper: DamperParams,
    /// Compression valve (opens for `p_12 > 0`), Table 4.2.
    pub compression: Valve,
    /// Extension valve (opens for `p_12 < 0`), Table 4.2 (identical, as the thesis assumes
    /// for (4.13)).
    pub extension: Valve,
    /// Compliance, Table 4.2.
    pub compliance: ComplianceParams,
    /// `false`: "variant 6", the fixed-orifice damper with compliance (Fig. 4.5): ports closed
    /// and spools locked on their seats (`a_e = 0`, no displaced volume).
    pub relief_valves_enabled: bool,
}

impl Default for ReliefDamperParams {
    /// Tables 4.1 and 4.2 (the defaults of the user-facing parameters, resolved).
    fn default() -> Self {
        let valve = ValveParams::default();
        ReliefDamperParams::resolve(
            &table_4_1_damper(),
            &ComplianceParams::default(),
            [&valve, &valve],
            true,
        )
        .expect("Tables 4.1 and 4.2 are valid parameters")
    }
}

impl ReliefDamperParams {
    /// What the equations need, from the user-facing parameters: `u_t = 0` becomes
    /// [`default_transition_velocity`], the valves `[compression, extension]` are resolved
    /// against the limiting pressure [`DamperParams::p_12_0`] (suffixes `_c`, `_e`), and the
    /// whole is validated (errors name the FMU variable).
    pub fn resolve(
        damper: &DamperParams,
        compliance: &ComplianceParams,
        [compression, extension]: [&ValveParams; 2],
        relief_valves_enabled: bool,
    ) -> PResult<Self> {
        damper.validate()?;
        let mut damper = damper.clone();
        if damper.u_t == 0.0 {
            damper.u_t = default_transition_velocity(damper.a_1)?;
        }
        let p_12_0 = damper.p_12_0();
        let params = ReliefDamperParams {
            damper,
            compression: compression.resolve(p_12_0, "_c")?,
            extension: extension.resolve(p_12_0, "_e")?,
            compliance: compliance.clone(),
            relief_valves_enabled,
        };
        params.validate()?;
        Ok(params)
    }

    /// Check every parameter (the message names the variable, value and reason).
    pub fn validate(&self) -> PResult<()> {
        self.damper.validate()?;
        if !(self.damper.u_t > 0.0) {
            return Err(PhysicsError(format!(
                "u_t = {}: the higher-order model needs the laminar transition velocity u_t > 0 (the pure square-root law has infinite slope at p_12 = 0)",
                self.damper.u_t
            )));
        }
        self.compression.validate("_c")?;
        self.extension.validate("_e")?;
        self.compliance.validate()
    }
}
