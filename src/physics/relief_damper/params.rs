//! Parameters of the higher-order damper (Tables 4.1, 4.2) and their validation.
#![allow(non_snake_case)]

use super::super::damper::DamperParams;
use super::super::elements;
use super::super::error::{PResult, PhysicsError, require_non_negative, require_positive};
use serde::{Deserialize, Serialize};

/// Table 4.1 as [`DamperParams`] (mass, spring, damper geometry of chapter 4), with the
/// chapter-3 fields Table 4.1 does not set at the chapter-3 defaults (`p_at`, `g`, `nu = 1`,
/// `epsilon`), and the orifice regularization `u_t` of the module doc (0.10 m/s).
pub fn table_4_1_damper() -> DamperParams {
    let a_1 = 3.14e-6;
    DamperParams {
        m: 365.0,
        k: 18730.0,
        rho: 797.0,
        A_p: 2.5e-3,
        A_r: 3.14e-4,
        C_d1: 0.7,
        C_d2: 0.7,
        a_1,
        a_2: 6.28e-6,
        n: 4.0,
        gamma: 1.4,
        p_a: 15e5,
        V_a: 3.0e-4,
        p_at: 101300.0,
        nu: 1.0,
        X_1: 0.05,
        p_12_0_set: 0.0,
        epsilon: 0.1,
        l: 0.4,
        g: elements::G,
        u_t: elements::laminar_transition_velocity(10.0, 2e-5, a_1).unwrap_or(0.1),
    }
}

/// One pressure-relief valve (Table 4.2; Figure 4.2 port geometry).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValveParams {
    /// Spool mass `m_r` (kg), (4.6)/(4.7). Table 4.2: 0.056.
    pub m_r: f64,
    /// Spring rate `k_r` (N/m), (4.6)/(4.7), (4.15). Table 4.2: 2000.
    pub k_r: f64,
    /// Viscous damping `c_r` (N s/m), (4.6)/(4.7). Table 4.2: 8.5.
    pub c_r: f64,
    /// Spool end area `a_r` (m^2), (4.8)/(4.9), (4.14). Table 4.2: 2.0e-4.
    pub a_r: f64,
    /// Radius of the port arc `R_r` (m), (4.31)-(4.40). Table 4.2: 0.0025.
    pub R_r: f64,
    /// Distance between the two arc centres `L_r` (m), (4.35)-(4.40). Table 4.2: 0.02.
    pub L_r: f64,
    /// Discharge coefficient of the valve opening `C_dr`, (4.14). Table 4.2: 0.7.
    pub C_dr: f64,
    /// Preset limiting pressure `(p_12)_0` (Pa), giving the overlap `Y_0 = (p_12)_0 a_r / k_r`
    /// (4.15). Default: the tuning rule (3.37) with `nu = 1` for Table 4.1, 3.72e5 Pa.
    pub p_12_0: f64,
    /// Travel stop `y_max` (m), measured from the seat. Not in the thesis; default 0.07 m,
    /// 7.8 mm beyond full opening `Y_0 + L_r + 2 R_r = 0.062 m` at the default preset.
    pub y_max: f64,
    /// Contact stiffness of seat and stop (N/m) (regularization, see module doc). 1e6.
    pub k_stop: f64,
    /// Contact damping of seat and stop (N s/m). Default critical: `2 sqrt(k_stop m_r)`.
    pub c_stop: f64,
}

impl Default for ValveParams {
    /// Table 4.2, preset pressure by (3.37) for Table 4.1 with `nu = 1`.
    fn default() -> Self {
        let (m_r, k_stop) = (0.056, 1e6);
        ValveParams {
            m_r,
            k_r: 2000.0,
            c_r: 8.5,
            a_r: 2.0e-4,
            R_r: 0.0025,
            L_r: 0.02,
            C_dr: 0.7,
            p_12_0: table_4_1_damper().p_12_0(),
            y_max: 0.07,
            k_stop,
            c_stop: 2.0 * (k_stop * m_r).sqrt(),
        }
    }
}

impl ValveParams {
    /// Spool overlap `Y_0 = (p_12)_0 a_r / k_r` (m), (4.15).
    pub fn Y_0(&self) -> f64 {
        self.p_12_0 * self.a_r / self.k_r
    }

    /// Check the valve parameters; `which` ("compression"/"extension") prefixes the message.
    pub fn validate(&self, which: &str) -> PResult<()> {
        let named = |e: PhysicsError| PhysicsError(format!("{which} valve: {}", e.0));
        for (name, v) in [
            ("m_r", self.m_r),
            ("k_r", self.k_r),
            ("a_r", self.a_r),
            ("R_r", self.R_r),
            ("p_12_0", self.p_12_0),
            ("y_max", self.y_max),
        ] {
            require_positive(name, v).map_err(named)?;
        }
        for (name, v) in [
            ("c_r", self.c_r),
            ("L_r", self.L_r),
            ("k_stop", self.k_stop),
            ("c_stop", self.c_stop),
        ] {
            require_non_negative(name, v).map_err(named)?;
        }
        if !(self.C_dr.is_finite() && self.C_dr > 0.0 && self.C_dr <= 1.0) {
            return Err(named(PhysicsError(format!(
                "C_dr = {}: must lie in (0, 1]",
                self.C_dr
            ))));
        }
        if self.y_max <= self.Y_0() {
            return Err(named(PhysicsError(format!(
                "y_max = {} m: must exceed the overlap Y_0 = p_12_0 a_r / k_r = {} m (4.15), else the valve never opens",
                self.y_max,
                self.Y_0()
            ))));
        }
        Ok(())
    }
}

/// Fluid and mechanical compliance (Table 4.2). The stroke `l` of (4.25) is
/// `DamperParams::l` (Table 4.1), not repeated here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComplianceParams {
    /// Effective bulk modulus of chamber I `beta_e1` (Pa), (4.18), (4.19). Table 4.2: 6.9e8.
    pub beta_e1: f64,
    /// Effective bulk modulus of chamber II `beta_e2` (Pa), (4.23), (4.24). Table 4.2: 6.9e8.
    pub beta_e2: f64,
    /// Equivalent volume of the connecting pipes `V_ro` (m^3), (4.20), (4.25). Table 4.2: 5e-6.
    pub V_ro: f64,
    /// `false` (default): the thesis's volume balances (4.21), (4.26), which create liquid at
    /// `-(loop integral of V dp) / beta_e` per dissipative cycle, so the mean deflection and
    /// gas force drift under sustained excitation. `true`: a mass balance that conserves the
    /// liquid (see [`super::ReliefDamperModel::evaluate`]). Not a thesis option.
    pub conserve_mass: bool,
}

impl Default for ComplianceParams {
    /// Table 4.2.
    fn default() -> Self {
        ComplianceParams {
            beta_e1: 6.9e8,
            beta_e2: 6.9e8,
            V_ro: 5e-6,
            conserve_mass: false,
        }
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

/// All parameters of the higher-order damper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReliefDamperParams {
    /// Damper and SDOF parameters (Table 4.1: [`table_4_1_damper`]).
    pub damper: DamperParams,
    /// Compression valve (opens for `p_12 > 0`), Table 4.2.
    pub compression: ValveParams,
    /// Extension valve (opens for `p_12 < 0`), Table 4.2 (identical, as the thesis assumes
    /// for (4.13)).
    pub extension: ValveParams,
    /// Compliance, Table 4.2.
    pub compliance: ComplianceParams,
    /// `false`: "variant 6", the fixed-orifice damper with compliance (Fig. 4.5): ports closed
    /// and spools locked on their seats (`a_e = 0`, no displaced volume).
    pub relief_valves_enabled: bool,
}

impl Default for ReliefDamperParams {
    /// Tables 4.1 and 4.2.
    fn default() -> Self {
        ReliefDamperParams {
            damper: table_4_1_damper(),
            compression: ValveParams::default(),
            extension: ValveParams::default(),
            compliance: ComplianceParams::default(),
            relief_valves_enabled: true,
        }
    }
}

impl ReliefDamperParams {
    /// Check every parameter (the message names the thesis symbol, value and reason).
    pub fn validate(&self) -> PResult<()> {
        self.damper.validate()?;
        if !(self.damper.u_t > 0.0) {
            return Err(PhysicsError(format!(
                "u_t = {}: the higher-order model needs the laminar transition velocity u_t > 0 (the pure square-root law has infinite slope at p_12 = 0)",
                self.damper.u_t
            )));
        }
        self.compression.validate("compression")?;
        self.extension.validate("extension")?;
        self.compliance.validate()
    }
}
