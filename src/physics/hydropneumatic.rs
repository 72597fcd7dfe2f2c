//! Hydro-pneumatic suspension struts of thesis chapter 6: independent struts (§6.3),
//! interconnected struts (§6.4) and tunable interconnected struts (§6.5), for the left (`l`)
//! and right (`r`) units of one beam axle.
//!
//! # Conventions (binding for the whole module)
//!
//! * **Inputs** are the strut deflections `z_l, z_r` (m, extension positive, measured from
//!   static equilibrium, `z = x_upper - x_lower`) and their rates `zdot_l, zdot_r` (m/s).
//! * **Forces** `f_l, f_r` are *dynamic* (static load removed) and positive in *tension*
//!   (they pull the two ends together), so an extended strut (`z > 0`) meets `f > 0`.
//!   The thesis writes the push of the fluid on the piston, `f_ds` of (6.25)/(6.78)/(6.125);
//!   here `f = -f_ds`. Every force is derived from the pressures acting on the piston:
//!   push = `p_2 A_c - p_1 (A_c - A_r)` (gauge), see [`strut_tension_force`].
//! * **Pressures** are *gauge* pressures (relative to `p_at`) everywhere in the interface,
//!   including the charge pressures `p_a`. The force balances (6.13), (6.30), (6.31) are then
//!   exact (atmosphere acts on the outside of the rod). The polytropic gas laws (6.15),
//!   (6.21), (6.34), (6.35), (6.70), (6.119) are applied to *absolute* pressure
//!   `p + p_at`. Setting `p_at = 0` reproduces the thesis equations literally.
//! * **Sign of the orifice drop.** `p_23 = p_2 - p_3` always has the sign of the flow
//!   `Q_23` from chamber II to chamber III (6.18), (6.40). (6.20) gives `p_23` the sign of
//!   `zdot`; with (6.19) `Q_23 = -A_c zdot`, so the consistent sign is that of `-zdot`
//!   (an extending strut draws fluid out of the accumulator). This module uses the
//!   consistent sign; the orifice then always dissipates (`p_23 Q_23 >= 0`).
//! * `X_st` is the thesis' static deflection, positive in *compression* from the charge
//!   state (6.16), (6.36)-(6.39). `V_23` is the gas volume swept into chamber III (6.69).
//! * Units are SI; Tables 6.1-6.4 are already in SI.
//!
//! # Variants ([`SuspensionModel`])
//!
//! | variant | states | equations |
//! |---|---|---|
//! | 1 independent | `V_23l, V_23r` | (6.13)-(6.29) |
//! | 2 interconnected, incompressible | `V_23l, V_23r` | (6.30)-(6.85) |
//! | 3 tunable, ideal pressure limiting | `V_23l, V_23r` | variant 2 + ideal limit of `p_23` as (3.31) |
//! | 4 tunable, higher order | `p_1, p_2, V_23, y, ydot` per side | (6.86)-(6.132) |
//! | 5 interconnected with compliance | `p_1, p_2, V_23` per side | (6.86)-(6.124) without valves |
//!
//! The thesis gives the pipes no inertia (laminar resistance (6.42), (6.43) only), so the
//! incompressible variants carry only the swept gas volumes; their derivatives are the
//! kinematic flows (6.59), (6.60) and their Jacobian is zero. The compliant variants are
//! stiff (`beta_e / V` ~ 3e11 Pa/m^3); integrate them with an implicit method (stiff.rs).
//!
//! # Readings of the thesis and deviations (all deliberate)
//!
//! 1. (6.20) sign of `p_23`: corrected to the sign of the flow (see Conventions).
//! 2. (6.28)/(6.78) are pushes; the outputs are tensions `f = -f_ds` (extension restored).
//! 3. (6.79) last area read as `A_cr - A_rr`; (6.124) read like (6.123)
//!    (`docs/thesis-readings.md#interconnected-areas`).
//! 4. Gas laws on absolute pressure, interface in gauge pressure (`p_at = 0` = thesis).
//! 5. Static equilibrium (6.30)-(6.39) is triangular and solved exactly, not iterated.
//! 6. Independent struts with Table 6.2 put `p_0 = W/A_c` (7.54e5 Pa) below `p_a` (12e5 Pa),
//!    so `V_0 > V_a` and `X_st < 0`. Kept, and reported in [`StaticEquilibrium::warnings`].
//! 7. (6.107), (6.108): spool term of `V_2` read as `+2 a_r y` (consistent with (6.117),
//!    (6.121)); the `2 a_r` is the compression/extension valve pair moving as one, as (4.13).
//! 8. The valve flow (6.90), (6.91) uses one formula: port area `a_e = 0` for `|y| <= Y_0`,
//!    `Y_0 = p_23_0 a_r / k_r` (4.15); port geometry (4.31)-(4.40) with Table 4.2's `R_r, L_r`.
//! 9. Regularizations (variants 4, 5 only): square-root law linear below `p_lam`
//!    ([`regularized_orifice_flow`]); spool stops as a penalty spring `k_stop` at
//!    `|y| = Y_0 + s_stop`. The valve threshold itself needs none: `a_e` is C1 at `Y_0`.
//! 10. Tuning rule for `p_23_0`: derived in [`tuned_limiting_pressure`] (the thesis gives none).
//! 11. Compliance (6.115)-(6.122): liquid leaving chamber II compressed enters chamber III as
//!     incompressible volume, so steady states depend on the path at `O(p/beta_e)` (~1e-5).
//! 12. The laminar pipe law is kept, but (6.44) is checked at run time: with Table 6.3 the
//!     pipe flow is turbulent (R > 2000) above a chamber-I rate of about 0.05 m/s, contrary
//!     to the thesis' statement; [`HydroOutputs::pipe_flow_laminar`] flags it.
//! 13. (6.115)-(6.122) are volume balances: the geometric liquid volume of a circuit changes
//!     by `-(V_1 dp_1 + V_2 dp_2) / beta_e`, whose loop integral over a dissipative cycle is not
//!     zero, so they create (or destroy) liquid every cycle: the ride height drifts under
//!     sustained excitation (tested: -4.0e-6 m^3 per circuit and cycle, variant 5, 0.02 m
//!     2 Hz roll). Kept by default (the thesis's equations); `conserve_mass` switches to a
//!     mass balance that conserves each circuit's liquid (see `evaluate_compliant`).

#![allow(non_snake_case)]
// The side index `s` also gives state offsets `s * n` and the other side `1 - s`.
#![allow(clippy::needless_range_loop)]

use super::elements::{
    self, OrificeLaw, liquid_pressure_rate, polytropic_pressure, polytropic_volume, port_opening_area,
    regularized_orifice_flow, stop_contact_force,
};
use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Table 6.1: sprung mass m_1 (kg).
pub const TABLE_6_1_M_1: f64 = 1460.0;
/// Table 6.1: lateral distances of the struts from the sprung-mass cg, l_l = l_r (m).
pub const TABLE_6_1_L_STRUT: f64 = 0.6;
/// Upper Reynolds number of laminar pipe flow used for the check of (6.44).
pub const RE_LAMINAR_LIMIT: f64 = 2000.0;

/// The five strut models; the discriminant is the FMU's integer parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SuspensionModel {
    /// 1: independent struts, chamber I vented (6.13)-(6.29).
    Independent = 1,
    /// 2: interconnected struts, incompressible fluid, laminar pipes (6.30)-(6.85).
    Interconnected = 2,
    /// 3: variant 2 with ideal limiting of the strut-to-accumulator drop `|p_23| <= p_23_0`.
    TunableIdeal = 3,
    /// 4: tunable interconnected, higher order: compliance, spools, valve flows (6.86)-(6.132).
    TunableHigherOrder = 4,
    /// 5: interconnected with fluid/mechanical compliance, no valves (variant 4 without spools).
    InterconnectedCompliant = 5,
}

impl SuspensionModel {
    /// The model with FMU index 1..=5.
    pub fn from_index(index: i64) -> PResult<Self> {
        match index {
            1 => Ok(Self::Independent),
            2 => Ok(Self::Interconnected),
            3 => Ok(Self::TunableIdeal),
            4 => Ok(Self::TunableHigherOrder),
            5 => Ok(Self::InterconnectedCompliant),
            _ => Err(PhysicsError(format!(
                "SuspensionModel = {index}: must be 1, 2, 3, 4 or 5"
            ))),
        }
    }

    /// Names of the state vector entries, in order (SI units: Pa, m^3, m, m/s).
    pub fn state_names(self) -> &'static [&'static str] {
        match self {
            Self::Independent | Self::Interconnected | Self::TunableIdeal => &["V_23l", "V_23r"],
            Self::InterconnectedCompliant => &["p_1l", "p_2l", "V_23l", "p_1r", "p_2r", "V_23r"],
            Self::TunableHigherOrder => &[
                "p_1l", "p_2l", "V_23l", "y_l", "ydot_l", "p_1r", "p_2r", "V_23r", "y_r", "ydot_r",
            ],
        }
    }

    /// Length of the state vector.
    pub fn state_len(self) -> usize {
        self.state_names().len()
    }

    fn is_compliant(self) -> bool {
        matches!(
            self,
            Self::TunableHigherOrder | Self::InterconnectedCompliant
        )
    }

    fn has_spools(self) -> bool {
        self == Self::TunableHigherOrder
    }

    /// States per side in the compliant layouts (`p_1, p_2, V_23[, y, ydot]`).
    fn per_side(self) -> usize {
        if self.has_spools() { 5 } else { 3 }
    }
}

/// Parameters of both struts. Defaults: Tables 6.2, 6.3 (identical common entries), 6.4;
/// static loads from Table 6.1 via (6.14); port geometry `R_r, L_r` from Table 4.2 (Table
/// 6.4 does not give one; §6.5.1 refers back to chapter 3/4 for the port). Entries not in
/// the thesis (`nu`, `X_1`, `s_stop`, `k_stop`, `p_lam`) are documented one by one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HydroParams {
    /// Static load on the left strut, N (6.14): m_1 g l_r / (l_l + l_r).
    pub W_l: f64,
    /// Static load on the right strut, N (6.14): m_1 g l_l / (l_l + l_r).
    pub W_r: f64,
    /// Fluid density, kg/m^3 (Tables 6.2-6.4).
    pub rho: f64,
    /// Absolute viscosity, N s/m^2 (Table 6.3).
    pub mu: f64,
    /// Inside diameter of the connecting pipes, m (Table 6.3).
    pub D: f64,
    /// Length of each connecting pipe, m (Table 6.3).
    pub L: f64,
    /// Discharge coefficient of orifices and valve ports (Tables 6.2, 6.3; (6.90)).
    pub C_d: f64,
    /// Polytropic exponent, 1 (isothermal) .. 1.4 (adiabatic) (Table 6.2).
    pub gamma: f64,
    /// Atmospheric pressure, Pa (Table 6.2).
    pub p_at: f64,
    /// Piston areas, m^2 (Tables 6.2, 6.3).
    pub A_cl: f64,
    pub A_cr: f64,
    /// Rod cross-section areas, m^2 (Table 6.3); chamber I is the annulus `A_c - A_r`.
    pub A_rl: f64,
    pub A_rr: f64,
    /// Orifice areas of the independent struts, m^2 (Table 6.2, (6.18)).
    pub a_1l: f64,
    pub a_1r: f64,
    /// Orifice areas strut-to-accumulator of the interconnected struts, m^2 (Table 6.3).
    pub a_2l: f64,
    pub a_2r: f64,
    /// Accumulator charge pressures (gauge), Pa (Tables 6.2, 6.3).
    pub p_al: f64,
    pub p_ar: f64,
    /// Accumulator charge gas volumes, m^3 (Tables 6.2, 6.3).
    pub V_al: f64,
    pub V_ar: f64,
    /// Effective bulk modulus (6.98), Pa (Table 6.4).
    pub beta_e: f64,
    /// Spool end areas, m^2 (Table 6.4).
    pub a_rl: f64,
    pub a_rr: f64,
    /// Spool masses, kg (Table 6.4).
    pub m_rl: f64,
    pub m_rr: f64,
    /// Valve spring rates, N/m (Table 6.4).
    pub k_rl: f64,
    pub k_rr: f64,
    /// Spool viscous damping, N s/m (Table 6.4).
    pub c_rl: f64,
    pub c_rr: f64,
    /// Equivalent pipe volumes added to chambers I and II, m^3 (Table 6.4; (6.99), (6.107)).
    pub V_r01l: f64,
    pub V_r02l: f64,
    pub V_r01r: f64,
    pub V_r02r: f64,
    /// Strokes (lengths at the charge state) of chambers I and II, m (Table 6.4).
    pub l_1l: f64,
    pub l_1r: f64,
    pub l_2l: f64,
    pub l_2r: f64,
    /// Port arc radius of the relief valves, m (Table 4.2; (4.31)-(4.40)).
    pub R_r: f64,
    /// Distance between the port arc centres, m (Table 4.2).
    pub L_r: f64,
    /// Tuning factor of the pressure limiting valves (3.37); thesis uses 0.3..1.3, default 1.
    pub nu: f64,
    /// Design excitation amplitude of the tuning rule, m. Default: the equivalent vertical
    /// excitation (6.138) of the right-tire input X_1r = 0.025 m of §6.7 with
    /// l_wl = l_wr = 1.25 m (Table 6.1): 0.0125 m. See [`tuned_limiting_pressure`].
    pub X_1: f64,
    /// Override of the limiting pressure p_23_0 (Pa) for both sides; `None` = tuning rule.
    pub p_23_0_set: Option<f64>,
    /// Spool travel beyond the opening edge `Y_0` at which the spool meets its stop, m.
    /// Not in the thesis; default `L_r + 2 R_r` = port fully open (4.40).
    pub s_stop: f64,
    /// Stiffness of the spool stop (one-sided penalty spring), N/m. Not in the thesis;
    /// default 100 k_r.
    pub k_stop: f64,
    /// Laminar-transition pressure of the regularized orifice law, Pa (see
    /// [`regularized_orifice_flow`]); used only by the compliant variants 4 and 5.
    pub p_lam: f64,
    /// Liquid balance of the compliant variants 4 and 5. `false` (default): the thesis's
    /// volume balances (6.115)-(6.122), which create liquid at `-(loop integral of V dp) /
    /// beta_e` per dissipative cycle (a slow ride-height drift under sustained excitation).
    /// `true`: a mass balance that conserves the liquid of each circuit exactly (see
    /// `HydroStruts::evaluate_compliant`). Not a thesis option.
    pub conserve_mass: bool,
}

impl Default for HydroParams {
    fn default() -> Self {
        let W = TABLE_6_1_M_1 * elements::G * TABLE_6_1_L_STRUT / (2.0 * TABLE_6_1_L_STRUT);
        let (R_r, L_r) = (0.0025, 0.02);
        Self {
            W_l: W,
            W_r: W,
            rho: 797.0,
            mu: 0.006,
            D: 0.02,
            L: 1.2,
            C_d: 0.7,
            gamma: 1.4,
            p_at: 101_300.0,
            A_cl: 9.5e-3,
            A_cr: 9.5e-3,
            A_rl: 5.0e-3,
            A_rr: 5.0e-3,
            a_1l: 5.1e-5,
            a_1r: 5.1e-5,
            a_2l: 5.1e-5,
            a_2r: 5.1e-5,
            p_al: 12.0e5,
            p_ar: 12.0e5,
            V_al: 1.5e-3,
            V_ar: 1.5e-3,
            beta_e: 6.9e8,
            a_rl: 5.5e-4,
            a_rr: 5.5e-4,
            m_rl: 0.05,
            m_rr: 0.05,
            k_rl: 3000.0,
            k_rr: 3000.0,
            c_rl: 9.7,
            c_rr: 9.7,
            V_r01l: 5e-5,
            V_r02l: 5e-5,
            V_r01r: 5e-5,
            V_r02r: 5e-5,
            l_1l: 0.25,
            l_1r: 0.25,
            l_2l: 0.25,
            l_2r: 0.25,
            R_r,
            L_r,
            nu: 1.0,
            X_1: 0.0125,
            p_23_0_set: None,
            s_stop: L_r + 2.0 * R_r,
            k_stop: 100.0 * 3000.0,
            p_lam: 1000.0,
            conserve_mass: false,
        }
    }
}

impl HydroParams {
    /// Every parameter physically possible; the message names the thesis symbol.
    pub fn validate(&self) -> PResult<()> {
        let positive = [
            ("W_l", self.W_l),
            ("W_r", self.W_r),
            ("rho", self.rho),
            ("mu", self.mu),
            ("D", self.D),
            ("L", self.L),
            ("C_d", self.C_d),
            ("A_cl", self.A_cl),
            ("A_cr", self.A_cr),
            ("A_rl", self.A_rl),
            ("A_rr", self.A_rr),
            ("a_1l", self.a_1l),
            ("a_1r", self.a_1r),
            ("a_2l", self.a_2l),
            ("a_2r", self.a_2r),
            ("p_al", self.p_al),
            ("p_ar", self.p_ar),
            ("beta_e", self.beta_e),
            ("a_rl", self.a_rl),
            ("a_rr", self.a_rr),
            ("m_rl", self.m_rl),
            ("m_rr", self.m_rr),
            ("k_rl", self.k_rl),
            ("k_rr", self.k_rr),
            ("l_1l", self.l_1l),
            ("l_1r", self.l_1r),
            ("l_2l", self.l_2l),
            ("l_2r", self.l_2r),
            ("R_r", self.R_r),
            ("nu", self.nu),
            ("X_1", self.X_1),
            ("s_stop", self.s_stop),
            ("k_stop", self.k_stop),
            ("p_lam", self.p_lam),
        ];
        for (name, value) in positive {
            require_positive(name, value)?;
        }
        let non_negative = [
            ("p_at", self.p_at),
            ("c_rl", self.c_rl),
            ("c_rr", self.c_rr),
            ("L_r", self.L_r),
            ("V_r01l", self.V_r01l),
            ("V_r02l", self.V_r02l),
            ("V_r01r", self.V_r01r),
            ("V_r02r", self.V_r02r),
        ];
        for (name, value) in non_negative {
            require_non_negative(name, value)?;
        }
        for (name, V) in [("V_al", self.V_al), ("V_ar", self.V_ar)] {
            if !(V.is_finite() && V > 0.0) {
                return Err(PhysicsError(format!(
                    "{name} = {V} m^3: collapsed gas volume, the accumulator charge volume must be positive"
                )));
            }
        }
        if self.C_d > 1.0 {
            return Err(PhysicsError(format!(
                "C_d = {}: a discharge coefficient cannot exceed 1",
                self.C_d
            )));
        }
        if !(1.0..=5.0 / 3.0).contains(&self.gamma) {
            return Err(PhysicsError(format!(
                "gamma = {}: polytropic exponent must lie in [1, 5/3] (1 isothermal, 1.4 adiabatic)",
                self.gamma
            )));
        }
        for (side, A_c, A_r) in [("l", self.A_cl, self.A_rl), ("r", self.A_cr, self.A_rr)] {
            if A_r >= A_c {
                return Err(PhysicsError(format!(
                    "A_r{side} = {A_r} m^2: rod area must be smaller than the piston area A_c{side} = {A_c} m^2 (chamber I is the annulus A_c - A_r)"
                )));
            }
        }
        if let Some(p) = self.p_23_0_set {
            require_positive("p_23_0_set", p)?;
        }
        Ok(())
    }

    fn sides(&self) -> [Side; 2] {
        [
            Side {
                name: 'l',
                W: self.W_l,
                A_c: self.A_cl,
                A_r: self.A_rl,
                a_1: self.a_1l,
                a_2: self.a_2l,
                p_a: self.p_al,
                V_a: self.V_al,
                a_r: self.a_rl,
                m_r: self.m_rl,
                k_r: self.k_rl,
                c_r: self.c_rl,
                V_r01: self.V_r01l,
                V_r02: self.V_r02l,
                l_1: self.l_1l,
                l_2: self.l_2l,
            },
            Side {
                name: 'r',
                W: self.W_r,
                A_c: self.A_cr,
                A_r: self.A_rr,
                a_1: self.a_1r,
                a_2: self.a_2r,
                p_a: self.p_ar,
                V_a: self.V_ar,
                a_r: self.a_rr,
                m_r: self.m_rr,
                k_r: self.k_rr,
                c_r: self.c_rr,
                V_r01: self.V_r01r,
                V_r02: self.V_r02r,
                l_1: self.l_1r,
                l_2: self.l_2r,
            },
        ]
    }
}

/// One strut's parameters, so that left/right code is written once (index 0 = l, 1 = r).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Side {
    name: char,
    W: f64,
    A_c: f64,
    A_r: f64,
    a_1: f64,
    a_2: f64,
    p_a: f64,
    V_a: f64,
    a_r: f64,
    m_r: f64,
    k_r: f64,
    c_r: f64,
    V_r01: f64,
    V_r02: f64,
    l_1: f64,
    l_2: f64,
}

impl Side {
    /// Annulus area of chamber I.
    fn A_annulus(&self) -> f64 {
        self.A_c - self.A_r
    }
}

// ---------------------------------------------------------------------------------------
// Element laws
// ---------------------------------------------------------------------------------------

/// Gauge gas pressure and its derivative `d p_3 / d V_23` for the swept volume `V_23`,
/// (6.70), (6.71), (6.119), (6.120) on absolute pressure; `V_3 = V_0 - V_23` (6.67).
/// (6.124) is read with the same form and sign as (6.123)
/// (`docs/thesis-readings.md#interconnected-areas`).
pub fn gas_pressure(
    p_0: f64,
    V_0: f64,
    V_23: f64,
    p_at: f64,
    gamma: f64,
    side: char,
) -> PResult<(f64, f64)> {
    let V_3 = V_0 - V_23;
    if !V_3.is_finite() || V_3 <= 0.0 {
        return Err(PhysicsError(format!(
            "V_3{side} = {V_3} m^3: gas volume collapsed (V_0{side} = {V_0} m^3, V_23{side} = {V_23} m^3)"
        )));
    }
    let (p_abs, dp_dV_3) = polytropic_pressure(p_0 + p_at, V_0, V_3, gamma);
    Ok((p_abs - p_at, -dp_dV_3))
}

/// Ideal pressure limiting of the orifice drop, the analogue of (3.31) for the valves
/// between chambers II and III (§6.5): `p_23` is held at `p_23_0 sgn(p_23)` once exceeded.
pub fn pressure_limited_drop(p_23: f64, p_23_0: f64) -> f64 {
    p_23.clamp(-p_23_0, p_23_0)
}

/// Laminar conductance of one connecting pipe, m^3/(s Pa): `pi D^4 / (128 mu L)` (6.42).
pub fn pipe_conductance(D: f64, mu: f64, L: f64) -> f64 {
    std::f64::consts::PI * D.powi(4) / (128.0 * mu * L)
}

/// Pipe Reynolds number (6.44): `R = 4 rho |Q| / (pi mu D)`.
pub fn pipe_reynolds(Q: f64, rho: f64, mu: f64, D: f64) -> f64 {
    4.0 * rho * Q.abs() / (std::f64::consts::PI * mu * D)
}

/// Dynamic strut force, positive in tension, from the pressures acting on the piston:
/// `-[(p_2 - p_20) A_c - (p_1 - p_10)(A_c - A_r)]`, i.e. minus (6.25), (6.78), (6.79)
/// (with (6.79)'s last area read as `A_cr - A_rr`, `docs/thesis-readings.md#interconnected-areas`) and (6.125), (6.126) with the
/// static push removed. For the independent strut chamber I is vented: `p_1 = p_10 = 0`.
pub fn strut_tension_force(p_2: f64, p_20: f64, p_1: f64, p_10: f64, A_c: f64, A_r: f64) -> f64 {
    -((p_2 - p_20) * A_c - (p_1 - p_10) * (A_c - A_r))
}

/// Limiting pressure of the strut-to-accumulator valves from the tuning rule (derived here
/// in the spirit of (3.35)-(3.37); the thesis states no rule for chapter 6):
///
/// `p_23_0 = nu k X_1 / alpha = nu gamma (p_0 + p_at) alpha X_1 / V_0`.
///
/// Derivation. For an SDOF isolator of stiffness `k` the linear damping force at resonance is
/// `2 beta_eq sqrt(m k) |zdot| = sqrt(m k) omega_n X_1 = k X_1` by (3.35); limiting the
/// damping force `alpha p_12` to this value gives (3.36), and the tuning factor (3.37). For
/// one interconnected strut in bounce (`z_l = z_r`, the ride mode the valves are meant to
/// tune), (6.59) gives `Q_23 = -A_r zdot` and (6.82) gives the orifice force
/// `p_23 A_c - p_23 (A_c - A_r) = alpha p_23` with `alpha = A_r`; linearizing (6.70), (6.72)
/// with `V_23 = -A_r z` gives the gas stiffness `k = gamma (p_0 + p_at) A_r^2 / V_0`. So the
/// limit is `nu` times the gas-pressure change caused by a strut deflection `X_1`.
/// For an independent strut the same rule holds with `alpha = A_c`.
pub fn tuned_limiting_pressure(
    nu: f64,
    gamma: f64,
    p_0: f64,
    p_at: f64,
    V_0: f64,
    alpha: f64,
    X_1: f64,
) -> f64 {
    nu * gamma * (p_0 + p_at) * alpha * X_1 / V_0
}

// ---------------------------------------------------------------------------------------
// Static equilibrium
// ---------------------------------------------------------------------------------------

/// Static equilibrium of both struts. For the interconnected struts `p_0l` is the pressure
/// of the circuit II_l-III_l-I_r (`p_2l0 = p_3l0 = p_1r0`, (6.32)) and `p_0r` that of
/// II_r-III_r-I_l (6.33). Pressures are gauge; `X_st` is positive in compression.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticEquilibrium {
    pub X_stl: f64,
    pub X_str: f64,
    pub p_0l: f64,
    pub p_0r: f64,
    pub V_0l: f64,
    pub V_0r: f64,
    /// Physically doubtful but computable states, for the FMU log (e.g. `p_0 < p_a`).
    pub warnings: Vec<String>,
}

fn static_warnings(sides: &[Side; 2], p_0: [f64; 2], V_0: [f64; 2], X_st: [f64; 2]) -> Vec<String> {
    let mut warnings = Vec::new();
    for s in 0..2 {
        let c = sides[s].name;
        if p_0[s] < sides[s].p_a {
            warnings.push(format!(
                "static strut pressure p_0{c} = {:.4e} Pa is below the accumulator charge pressure p_a{c} = {:.4e} Pa: \
                 the polytropic law gives V_0{c} = {:.4e} m^3 > V_a{c} = {:.4e} m^3 (a real accumulator would rest on its separator stop); \
                 following the equations as the thesis does",
                p_0[s], sides[s].p_a, V_0[s], sides[s].V_a
            ));
        }
        if X_st[s] < 0.0 {
            warnings.push(format!(
                "static deflection X_st{c} = {:.4e} m is negative: the loaded strut is longer than at its charge state", X_st[s]
            ));
        }
    }
    warnings
}

/// Independent struts, (6.13)-(6.16) in closed form: `p_0 = W / A_c`, `V_0` from (6.15),
/// `X_st = (V_a - V_0) / A_c`.
pub fn static_equilibrium_independent(params: &HydroParams) -> PResult<StaticEquilibrium> {
    params.validate()?;
    let sides = params.sides();
    let mut p_0 = [0.0; 2];
    let mut V_0 = [0.0; 2];
    let mut X_st = [0.0; 2];
    for s in 0..2 {
        let side = &sides[s];
        p_0[s] = side.W / side.A_c;
        V_0[s] = polytropic_volume(side.p_a + params.p_at, side.V_a, p_0[s] + params.p_at, params.gamma)?;
        X_st[s] = (side.V_a - V_0[s]) / side.A_c;
    }
    let warnings = static_warnings(&sides, p_0, V_0, X_st);
    Ok(StaticEquilibrium {
        X_stl: X_st[0],
        X_str: X_st[1],
        p_0l: p_0[0],
        p_0r: p_0[1],
        V_0l: V_0[0],
        V_0r: V_0[1],
        warnings,
    })
}

/// Interconnected struts, (6.30)-(6.39). The system is triangular, so it is solved exactly
/// rather than by the thesis' iteration: with (6.32), (6.33) the force balances (6.30),
/// (6.31) are linear in the two circuit pressures (Cramer's rule; determinant
/// `A_cl A_cr - (A_cl - A_rl)(A_cr - A_rr) > 0` for `0 < A_r < A_c`), then (6.34), (6.35)
/// give the volumes and (6.38), (6.39) the deflections.
pub fn static_equilibrium_interconnected(params: &HydroParams) -> PResult<StaticEquilibrium> {
    params.validate()?;
    let sides = params.sides();
    let [l, r] = &sides;
    let det = l.A_c * r.A_c - l.A_annulus() * r.A_annulus();
    // (6.30): p_0l A_cl - p_0r (A_cl - A_rl) = W_l ; (6.31): p_0r A_cr - p_0l (A_cr - A_rr) = W_r
    let p_0l = (l.W * r.A_c + r.W * l.A_annulus()) / det;
    let p_0r = (r.W * l.A_c + l.W * r.A_annulus()) / det;
    let V_0l = polytropic_volume(l.p_a + params.p_at, l.V_a, p_0l + params.p_at, params.gamma)?;
    let V_0r = polytropic_volume(r.p_a + params.p_at, r.V_a, p_0r + params.p_at, params.gamma)?;
    let X_stl = ((l.V_a - V_0l) * r.A_c + (r.V_a - V_0r) * r.A_annulus()) / det; // (6.38)
    let X_str = ((r.V_a - V_0r) * l.A_c + (l.V_a - V_0l) * l.A_annulus()) / det; // (6.39)
    let warnings = static_warnings(&sides, [p_0l, p_0r], [V_0l, V_0r], [X_stl, X_str]);
    Ok(StaticEquilibrium {
        X_stl,
        X_str,
        p_0l,
        p_0r,
        V_0l,
        V_0r,
        warnings,
    })
}

/// Static equilibrium of the chosen model (variants 3-5 share (6.30)-(6.39), §6.5).
pub fn static_equilibrium(
    params: &HydroParams,
    model: SuspensionModel,
) -> PResult<StaticEquilibrium> {
    match model {
        SuspensionModel::Independent => static_equilibrium_independent(params),
        _ => static_equilibrium_interconnected(params),
    }
}

// ---------------------------------------------------------------------------------------
// Dynamics
// ---------------------------------------------------------------------------------------

/// Inputs of both struts (m, m/s; extension positive, from static equilibrium).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StrutInputs {
    pub z_l: f64,
    pub z_r: f64,
    pub zdot_l: f64,
    pub zdot_r: f64,
}

/// Outputs. Forces dynamic, tension positive; pressures gauge. `Q_pipe_l = Q_2l1r` (from
/// chamber II_l to I_r), `Q_pipe_r = Q_2r1l`. Spool displacements are 0 in models without
/// spools, pipe flows 0 for independent struts, `p_1 = 0` (vented) for independent struts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HydroOutputs {
    pub f_l: f64,
    pub f_r: f64,
    pub p_1l: f64,
    pub p_2l: f64,
    pub p_3l: f64,
    pub p_1r: f64,
    pub p_2r: f64,
    pub p_3r: f64,
    pub y_l: f64,
    pub y_r: f64,
    pub Q_pipe_l: f64,
    pub Q_pipe_r: f64,
    /// Total flows chamber II -> III (orifice + valve), m^3/s.
    pub Q_23l: f64,
    pub Q_23r: f64,
    /// Larger of the two pipe Reynolds numbers (6.44).
    pub Re_pipe: f64,
    /// `Re_pipe <= 2000`: the laminar pipe law (6.42), (6.43) is valid.
    pub pipe_flow_laminar: bool,
}

impl HydroOutputs {
    /// A log message when the laminar-pipe assumption of (6.42)-(6.44) is violated.
    pub fn reynolds_warning(&self) -> Option<String> {
        (!self.pipe_flow_laminar).then(|| {
            format!(
                "pipe Reynolds number R = {:.0} exceeds {RE_LAMINAR_LIMIT}: the laminar pipe law (6.42), (6.43) underestimates the pipe pressure drop",
                self.Re_pipe
            )
        })
    }
}

/// A prepared pair of struts: parameters, model, static equilibrium and valve presets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HydroStruts {
    pub params: HydroParams,
    pub model: SuspensionModel,
    pub statics: StaticEquilibrium,
    /// Limiting pressures p_23_0 (l, r), Pa: `p_23_0_set` or [`tuned_limiting_pressure`].
    pub p_23_0: [f64; 2],
    /// Spool overlaps Y_0 = p_23_0 a_r / k_r (4.15) (l, r), m.
    pub Y_0: [f64; 2],
    sides: [Side; 2],
}

/// Everything one evaluation produces; shared by `rhs`, `outputs` and `jacobian`.
#[derive(Debug, Clone, Copy, Default)]
struct SideEval {
    p_1: f64,
    p_2: f64,
    p_3: f64,
    dp3_dV23: f64,
    V_1: f64,
    V_2: f64,
    /// orifice + valve flow II -> III (includes the spool displacement flow 2 a_r ydot)
    Q_23: f64,
    /// dV_23/dt: `Q_23`, or with `conserve_mass` `q_3 (Q_23 - 2 a_r ydot) + 2 a_r ydot`
    dV_23: f64,
    /// Mass-balance factors (1 without `conserve_mass`): `r_1 = rho(p_2o) / rho(p_1)` for the
    /// pipe inflow of chamber I, `q_3 = rho(p_2) / rho(p_0)` for the liquid entering III.
    r_1: f64,
    q_3: f64,
    /// d(Q_or + Q_re,port) / d p_23
    dQ_dp23: f64,
    /// d Q_re,port / d y
    dQ_dy: f64,
    Q_pipe_out: f64,
    y: f64,
    ydot: f64,
    dF_stop_dy: f64,
    dp_1: f64,
    dp_2: f64,
    dv: f64,
}

impl HydroStruts {
    /// Validates the parameters, solves the static equilibrium and presets the valves.
    /// For the compliant variants the chamber volumes at equilibrium must be positive.
    pub fn new(params: HydroParams, model: SuspensionModel) -> PResult<Self> {
        let statics = static_equilibrium(&params, model)?;
        let sides = params.sides();
        let p_0 = [statics.p_0l, statics.p_0r];
        let V_0 = [statics.V_0l, statics.V_0r];
        let X_st = [statics.X_stl, statics.X_str];
        let mut p_23_0 = [0.0; 2];
        let mut Y_0 = [0.0; 2];
        for s in 0..2 {
            let alpha = if model == SuspensionModel::Independent {
                sides[s].A_c
            } else {
                sides[s].A_r
            };
            p_23_0[s] = params.p_23_0_set.unwrap_or_else(|| {
                tuned_limiting_pressure(
                    params.nu,
                    params.gamma,
                    p_0[s],
                    params.p_at,
                    V_0[s],
                    alpha,
                    params.X_1,
                )
            });
            Y_0[s] = p_23_0[s] * sides[s].a_r / sides[s].k_r;
            if model.is_compliant() {
                let (V_1, V_2) = chamber_volumes(&sides[s], X_st[s], 0.0, 0.0);
                if !(V_1 > 0.0 && V_2 > 0.0) {
                    return Err(PhysicsError(format!(
                        "X_st{} = {} m: static deflection outside the strokes l_1{c} = {}, l_2{c} = {} m (V_1{c} = {V_1}, V_2{c} = {V_2} m^3)",
                        sides[s].name,
                        X_st[s],
                        sides[s].l_1,
                        sides[s].l_2,
                        c = sides[s].name
                    )));
                }
            }
        }
        Ok(Self {
            params,
            model,
            statics,
            p_23_0,
            Y_0,
            sides,
        })
    }

    /// Warnings for the FMU log: static-state warnings and the valve presets in use.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = self.statics.warnings.clone();
        if matches!(
            self.model,
            SuspensionModel::TunableIdeal | SuspensionModel::TunableHigherOrder
        ) {
            let origin = if self.params.p_23_0_set.is_some() {
                "p_23_0_set"
            } else {
                "tuning rule"
            };
            w.push(format!(
                "limiting pressures p_23_0l = {:.4e} Pa, p_23_0r = {:.4e} Pa ({origin}); spool overlaps Y_0l = {:.4e} m, Y_0r = {:.4e} m",
                self.p_23_0[0], self.p_23_0[1], self.Y_0[0], self.Y_0[1]
            ));
        }
        w
    }

    /// Length of the state vector.
    pub fn state_len(&self) -> usize {
        self.model.state_len()
    }

    /// State names in order (see [`SuspensionModel::state_names`]).
    pub fn state_names(&self) -> &'static [&'static str] {
        self.model.state_names()
    }

    /// Nominal magnitude of each state (1e6 Pa, 1e-4 m^3, 1e-2 m, 1 m/s), for the
    /// per-state absolute tolerance `rtol * nominal` of `stiff::StiffOptions`.
    pub fn nominal_magnitudes(&self) -> Vec<f64> {
        self.state_names()
            .iter()
            .map(|n| match n.as_bytes()[0] {
                b'p' => 1e6,
                b'V' => 1e-4,
                _ if n.starts_with("ydot") => 1.0,
                _ => 1e-2,
            })
            .collect()
    }

    /// `Ok` if `y` and `u` are a physically possible state (finite, gas volumes and chamber
    /// volumes positive); the error names the variable. Pairs with [`Self::rhs_total_into`].
    pub fn check_state(&self, y: &[f64], u: &StrutInputs) -> PResult<()> {
        self.outputs(y, u).map(|_| ())
    }

    /// Never-failing right-hand side for a solver that must get finite values at trial
    /// states (stiff.rs): equal to [`Self::rhs_into`] on physically possible states; beyond
    /// them the gas volumes are clamped to `1e-3 V_0` and the chamber volumes to `1e-3` of
    /// their static value (huge but finite restoring derivatives). Impossible states must be
    /// reported through [`Self::check_state`]. Wrong slice lengths leave `dy` untouched.
    pub fn rhs_total_into(&self, _t: f64, y: &[f64], u: &StrutInputs, dy: &mut [f64]) {
        if y.len() == self.state_len() && dy.len() == y.len() {
            self.rhs_impl(y, u, dy, false).ok();
        }
    }

    /// Never-failing analytic Jacobian written column-major (`jac[i + n j] = d f_i / d y_j`,
    /// `jac` zero-filled on entry), with the clamping of [`Self::rhs_total_into`].
    pub fn jacobian_into(&self, _t: f64, y: &[f64], u: &StrutInputs, jac: &mut [f64]) {
        let n = y.len();
        if n == self.state_len() && jac.len() == n * n {
            self.jacobian_impl(y, u, false, |i, j, v| jac[i + n * j] = v)
                .ok();
        }
    }

    /// State at static equilibrium (all inputs zero): `V_23 = 0`; in the compliant
    /// variants `p_2s = p_0s`, `p_1s = p_0o` (6.32), (6.33), spools centred and at rest.
    pub fn initial_state(&self) -> Vec<f64> {
        if !self.model.is_compliant() {
            return vec![0.0; 2];
        }
        let p_0 = [self.statics.p_0l, self.statics.p_0r];
        let n = self.model.per_side();
        let mut y = vec![0.0; 2 * n];
        for s in 0..2 {
            y[s * n] = p_0[1 - s];
            y[s * n + 1] = p_0[s];
        }
        y
    }

    /// Equilibrium state for constant deflections `z_l, z_r` held long enough for all flows
    /// to stop, with the fluid treated as incompressible: `V_23` from the kinematics of
    /// (6.59), (6.60) (or (6.22) for independent struts), `p_2 = p_3`, `p_1` equal to the
    /// connected chamber II, spools centred. An exact steady state of every variant.
    pub fn quasi_static_state(&self, z_l: f64, z_r: f64) -> PResult<Vec<f64>> {
        require_finite("z_l", z_l)?;
        require_finite("z_r", z_r)?;
        let V_23 = self.kinematic_swept_volumes(z_l, z_r);
        let p_0 = [self.statics.p_0l, self.statics.p_0r];
        let V_0 = [self.statics.V_0l, self.statics.V_0r];
        let mut p_3 = [0.0; 2];
        for s in 0..2 {
            p_3[s] = gas_pressure(
                p_0[s],
                V_0[s],
                V_23[s],
                self.params.p_at,
                self.params.gamma,
                self.sides[s].name,
            )?
            .0;
        }
        if !self.model.is_compliant() {
            return Ok(V_23.to_vec());
        }
        let n = self.model.per_side();
        let mut y = vec![0.0; 2 * n];
        for s in 0..2 {
            y[s * n + 1] = p_3[s]; // p_2s
            y[(1 - s) * n] = p_3[s]; // chamber I of the other side is connected to II_s
            y[s * n + 2] = V_23[s];
        }
        Ok(y)
    }

    /// Swept gas volumes for deflections from equilibrium: (6.22) `V_23 = -A_c z` for
    /// independent struts; integral of (6.59), (6.60) for interconnected ones.
    pub fn kinematic_swept_volumes(&self, z_l: f64, z_r: f64) -> [f64; 2] {
        let z = [z_l, z_r];
        let interconnected = self.model != SuspensionModel::Independent;
        std::array::from_fn(|s| {
            let other = if interconnected {
                self.sides[1 - s].A_annulus() * z[1 - s]
            } else {
                0.0
            };
            -self.sides[s].A_c * z[s] + other
        })
    }

    fn check_inputs(&self, y: &[f64], u: &StrutInputs) -> PResult<()> {
        if y.len() != self.state_len() {
            return Err(PhysicsError(format!(
                "state length = {}: model {:?} has {} states",
                y.len(),
                self.model,
                self.state_len()
            )));
        }
        for (name, v) in [
            ("z_l", u.z_l),
            ("z_r", u.z_r),
            ("zdot_l", u.zdot_l),
            ("zdot_r", u.zdot_r),
        ] {
            require_finite(name, v)?;
        }
        for (name, v) in self.state_names().iter().zip(y) {
            require_finite(name, *v)?;
        }
        Ok(())
    }

    /// Time derivative of the state, written into `dy` (same layout as `y`).
    pub fn rhs_into(&self, _t: f64, y: &[f64], u: &StrutInputs, dy: &mut [f64]) -> PResult<()> {
        self.check_inputs(y, u)?;
        if dy.len() != y.len() {
            return Err(PhysicsError(format!(
                "dy length = {}: must equal the state length {}",
                dy.len(),
                y.len()
            )));
        }
        self.rhs_impl(y, u, dy, true)
    }

    fn rhs_impl(&self, y: &[f64], u: &StrutInputs, dy: &mut [f64], strict: bool) -> PResult<()> {
        if !self.model.is_compliant() {
            if strict {
                // the kinematic flows need no pressure, but a collapsed gas volume is an error
                self.incompressible_pressures(y, u)?;
            }
            let (_, Q_23, _) = self.incompressible_flows(u);
            dy.copy_from_slice(&Q_23);
            return Ok(());
        }
        let ev = self.evaluate_compliant(y, u, strict)?;
        let n = self.model.per_side();
        for s in 0..2 {
            let o = s * n;
            dy[o] = ev[s].dp_1;
            dy[o + 1] = ev[s].dp_2;
            dy[o + 2] = ev[s].dV_23; // (6.121), (6.122)
            if self.model.has_spools() {
                dy[o + 3] = ev[s].ydot;
                dy[o + 4] = ev[s].dv;
            }
        }
        Ok(())
    }

    /// Time derivative of the state (allocating convenience over [`Self::rhs_into`]).
    pub fn rhs(&self, t: f64, y: &[f64], u: &StrutInputs) -> PResult<Vec<f64>> {
        let mut dy = vec![0.0; y.len()];
        self.rhs_into(t, y, u, &mut dy)?;
        Ok(dy)
    }

    /// Analytic Jacobian `d rhs / d y` (zero for the incompressible variants, whose
    /// derivatives are the kinematic flows).
    pub fn jacobian(&self, _t: f64, y: &[f64], u: &StrutInputs) -> PResult<DMatrix<f64>> {
        self.check_inputs(y, u)?;
        let mut J = DMatrix::zeros(y.len(), y.len());
        self.jacobian_impl(y, u, true, |i, j, v| J[(i, j)] = v)?;
        Ok(J)
    }

    /// Writes the non-zero entries `(i, j, d f_i / d y_j)` through `set`.
    fn jacobian_impl(
        &self,
        y: &[f64],
        u: &StrutInputs,
        strict: bool,
        mut set: impl FnMut(usize, usize, f64),
    ) -> PResult<()> {
        if !self.model.is_compliant() {
            return Ok(());
        }
        let ev = self.evaluate_compliant(y, u, strict)?;
        let beta = self.params.beta_e;
        let G = pipe_conductance(self.params.D, self.params.mu, self.params.L);
        let n = self.model.per_side();
        let spools = self.model.has_spools();
        for s in 0..2 {
            let e = &ev[s];
            let side = &self.sides[s];
            let (i1, i2, iV, iy, iv) = (s * n, s * n + 1, s * n + 2, s * n + 3, s * n + 4);
            let (o1, o2) = ((1 - s) * n, (1 - s) * n + 1);
            // (6.115)/(6.116): dp_1 = beta/V_1 (r_1 G (p_2o - p_1) + (A_c - A_r) zdot), with
            // r_1 = e^{(p_2o - p_1) / beta} (or 1): d(r_1 dp)/d(dp) = r_1 (1 + dp / beta)
            let o = &ev[1 - s];
            let dr = if self.params.conserve_mass {
                e.r_1 * (1.0 + (o.p_2 - e.p_1) / beta)
            } else {
                1.0
            };
            set(i1, i1, -beta * G * dr / e.V_1);
            set(i1, o2, beta * G * dr / e.V_1);
            // (6.117)/(6.118): dp_2 = -beta/V_2 N, N = Q_23 + G (p_2 - p_1o) + A_c zdot
            set(i2, i2, -beta / e.V_2 * (e.dQ_dp23 + G));
            set(i2, o1, beta * G / e.V_2);
            set(i2, iV, beta / e.V_2 * e.dQ_dp23 * e.dp3_dV23);
            // (6.121)/(6.122): dV_23 = q_3 (Q_or + Q_re) + 2 a_r ydot, q_3 = e^{(p_2 - p_0)/beta}
            // (or 1)
            let Q_v = e.Q_23 - 2.0 * side.a_r * e.ydot;
            let dq3_dp2 = if self.params.conserve_mass {
                e.q_3 / beta
            } else {
                0.0
            };
            set(iV, i2, e.q_3 * e.dQ_dp23 + dq3_dp2 * Q_v);
            set(iV, iV, -e.q_3 * e.dQ_dp23 * e.dp3_dV23);
            if spools {
                let N = e.Q_23 + e.Q_pipe_out + side.A_c * self.input_rate(u, s);
                set(
                    i2,
                    iy,
                    -beta / e.V_2 * e.dQ_dy + beta * N / (e.V_2 * e.V_2) * 2.0 * side.a_r,
                );
                set(i2, iv, -beta / e.V_2 * 2.0 * side.a_r);
                set(iV, iy, e.q_3 * e.dQ_dy);
                set(iV, iv, 2.0 * side.a_r);
                set(iy, iv, 1.0);
                // (6.129)-(6.132)
                set(iv, i2, side.a_r / side.m_r);
                set(iv, iV, -side.a_r * e.dp3_dV23 / side.m_r);
                set(iv, iy, -(side.k_r + e.dF_stop_dy) / side.m_r);
                set(iv, iv, -side.c_r / side.m_r);
            }
        }
        Ok(())
    }

    /// Outputs (forces, pressures, spools, pipe flows, Reynolds check) for state `y`.
    pub fn outputs(&self, y: &[f64], u: &StrutInputs) -> PResult<HydroOutputs> {
        self.check_inputs(y, u)?;
        let p_0 = [self.statics.p_0l, self.statics.p_0r];
        let (p_1, p_2, p_3, Q_23, Q_pipe, y_spool);
        if self.model.is_compliant() {
            let ev = self.evaluate_compliant(y, u, true)?;
            p_1 = [ev[0].p_1, ev[1].p_1];
            p_2 = [ev[0].p_2, ev[1].p_2];
            p_3 = [ev[0].p_3, ev[1].p_3];
            Q_23 = [ev[0].Q_23, ev[1].Q_23];
            Q_pipe = [ev[0].Q_pipe_out, ev[1].Q_pipe_out];
            y_spool = [ev[0].y, ev[1].y];
        } else {
            let pr = self.incompressible_pressures(y, u)?;
            (p_1, p_2, p_3) = (pr.p_1, pr.p_2, pr.p_3);
            (Q_23, Q_pipe) = (pr.Q_23, pr.Q_pipe);
            y_spool = [0.0; 2];
        }
        let f: [f64; 2] = std::array::from_fn(|s| {
            let (p_1s, p_10) = match self.model {
                SuspensionModel::Independent => (0.0, 0.0),
                _ => (p_1[s], p_0[1 - s]), // I_l belongs to circuit r, (6.33)
            };
            strut_tension_force(
                p_2[s],
                p_0[s],
                p_1s,
                p_10,
                self.sides[s].A_c,
                self.sides[s].A_r,
            )
        });
        let Re_pipe = Q_pipe
            .iter()
            .map(|Q| pipe_reynolds(*Q, self.params.rho, self.params.mu, self.params.D))
            .fold(0.0, f64::max);
        Ok(HydroOutputs {
            f_l: f[0],
            f_r: f[1],
            p_1l: p_1[0],
            p_2l: p_2[0],
            p_3l: p_3[0],
            p_1r: p_1[1],
            p_2r: p_2[1],
            p_3r: p_3[1],
            y_l: y_spool[0],
            y_r: y_spool[1],
            Q_pipe_l: Q_pipe[0],
            Q_pipe_r: Q_pipe[1],
            Q_23l: Q_23[0],
            Q_23r: Q_23[1],
            Re_pipe,
            pipe_flow_laminar: Re_pipe <= RE_LAMINAR_LIMIT,
        })
    }

    /// The three components of (6.82), (6.83) for the incompressible interconnected variants,
    /// converted to the tension convention (each term negated): `[own, pipe, feedback]` per
    /// side, with own = `-(p_23 + p_30) A_c`, pipe = `-p_2o1s (A_c - A_r)`, feedback =
    /// `+(p_23o + p_30o)(A_c - A_r)`. Their sum equals `f` of [`Self::outputs`].
    pub fn force_components(&self, y: &[f64], u: &StrutInputs) -> PResult<[[f64; 3]; 2]> {
        self.check_inputs(y, u)?;
        if !matches!(
            self.model,
            SuspensionModel::Interconnected | SuspensionModel::TunableIdeal
        ) {
            return Err(PhysicsError(format!(
                "force_components: model {:?} is not variant 2 or 3",
                self.model
            )));
        }
        let pr = self.incompressible_pressures(y, u)?;
        let p_0 = [self.statics.p_0l, self.statics.p_0r];
        let R_pipe = 1.0 / pipe_conductance(self.params.D, self.params.mu, self.params.L);
        Ok(std::array::from_fn(|s| {
            let o = 1 - s;
            let A_a = self.sides[s].A_annulus();
            let own_push = (pr.p_2[s] - p_0[s]) * self.sides[s].A_c; // (p_23 + p_30) A_c
            let pipe_push = R_pipe * pr.Q_pipe[o] * A_a; // p_2o1s (A_c - A_r)
            let feedback_push = -(pr.p_2[o] - p_0[o]) * A_a; // -(p_23o + p_30o)(A_c - A_r)
            [-own_push, -pipe_push, -feedback_push]
        }))
    }

    fn input_rate(&self, u: &StrutInputs, s: usize) -> f64 {
        if s == 0 { u.zdot_l } else { u.zdot_r }
    }

    fn input_deflection(&self, u: &StrutInputs, s: usize) -> f64 {
        if s == 0 { u.z_l } else { u.z_r }
    }

    /// Kinematic flows of the incompressible variants: `(Q_m2, Q_23, Q_pipe_out)` with
    /// (6.17)-(6.19) for independent struts and (6.59), (6.60), (6.63), (6.64) otherwise.
    fn incompressible_flows(&self, u: &StrutInputs) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let interconnected = self.model != SuspensionModel::Independent;
        let Q_m2 = std::array::from_fn(|s| self.sides[s].A_c * self.input_rate(u, s));
        let Q_pipe_out: [f64; 2] = std::array::from_fn(|s| {
            if interconnected {
                -self.sides[1 - s].A_annulus() * self.input_rate(u, 1 - s)
            } else {
                0.0
            }
        });
        let Q_23 = std::array::from_fn(|s| -Q_m2[s] - Q_pipe_out[s]); // (6.51), (6.52)
        (Q_m2, Q_23, Q_pipe_out)
    }

    fn incompressible_pressures(
        &self,
        y: &[f64],
        u: &StrutInputs,
    ) -> PResult<IncompressiblePressures> {
        let (_, Q_23, Q_pipe) = self.incompressible_flows(u);
        let p_0 = [self.statics.p_0l, self.statics.p_0r];
        let V_0 = [self.statics.V_0l, self.statics.V_0r];
        let R_pipe = 1.0 / pipe_conductance(self.params.D, self.params.mu, self.params.L);
        let mut p_3 = [0.0; 2];
        let mut p_2 = [0.0; 2];
        for s in 0..2 {
            let side = &self.sides[s];
            p_3[s] = gas_pressure(
                p_0[s],
                V_0[s],
                y[s],
                self.params.p_at,
                self.params.gamma,
                side.name,
            )?
            .0;
            let a = if self.model == SuspensionModel::Independent {
                side.a_1
            } else {
                side.a_2
            };
            // (6.57), (6.58)
            let orifice = OrificeLaw {
                rho: self.params.rho,
                C_d: self.params.C_d,
                a,
                u_t: 0.0,
            };
            let mut p_23 = orifice.pressure_drop(Q_23[s]);
            if self.model == SuspensionModel::TunableIdeal {
                p_23 = pressure_limited_drop(p_23, self.p_23_0[s]);
            }
            p_2[s] = p_3[s] + p_23;
        }
        let p_1 = if self.model == SuspensionModel::Independent {
            [0.0; 2] // chamber I vented (§6.3)
        } else {
            // I_s is fed from II_o through the pipe: p_1s = p_2o - R Q_2o1s, (6.61), (6.62)
            std::array::from_fn(|s| p_2[1 - s] - R_pipe * Q_pipe[1 - s])
        };
        Ok(IncompressiblePressures {
            p_1,
            p_2,
            p_3,
            Q_23,
            Q_pipe,
        })
    }

    /// `strict`: physically impossible volumes are errors; otherwise they are clamped
    /// (see [`Self::rhs_total_into`]).
    fn evaluate_compliant(
        &self,
        y: &[f64],
        u: &StrutInputs,
        strict: bool,
    ) -> PResult<[SideEval; 2]> {
        let prm = &self.params;
        let n = self.model.per_side();
        let G = pipe_conductance(prm.D, prm.mu, prm.L);
        let p_0 = [self.statics.p_0l, self.statics.p_0r];
        let V_0 = [self.statics.V_0l, self.statics.V_0r];
        let X_st = [self.statics.X_stl, self.statics.X_str];
        let mut ev = [SideEval::default(); 2];
        for s in 0..2 {
            let side = &self.sides[s];
            let c = side.name;
            let e = &mut ev[s];
            e.p_1 = y[s * n];
            e.p_2 = y[s * n + 1];
            let mut V_23 = y[s * n + 2];
            if !strict {
                V_23 = V_23.min((1.0 - 1e-3) * V_0[s]);
            }
            if self.model.has_spools() {
                e.y = y[s * n + 3];
                e.ydot = y[s * n + 4];
            }
            (e.p_3, e.dp3_dV23) = gas_pressure(p_0[s], V_0[s], V_23, prm.p_at, prm.gamma, c)?;
            let z = self.input_deflection(u, s);
            (e.V_1, e.V_2) = chamber_volumes(side, X_st[s], z, e.y);
            if !strict {
                let (V_1s, V_2s) = chamber_volumes(side, X_st[s], 0.0, 0.0);
                e.V_1 = e.V_1.max(1e-3 * V_1s);
                e.V_2 = e.V_2.max(1e-3 * V_2s);
            }
            if e.V_1.is_nan() || e.V_1 <= 0.0 {
                return Err(PhysicsError(format!(
                    "V_1{c} = {} m^3: chamber I emptied, strut at its extension stop (z_{c} = {z} m)",
                    e.V_1
                )));
            }
            if e.V_2.is_nan() || e.V_2 <= 0.0 {
                return Err(PhysicsError(format!(
                    "V_2{c} = {} m^3: chamber II emptied, strut at its bump stop (z_{c} = {z} m)",
                    e.V_2
                )));
            }
            let p_23 = e.p_2 - e.p_3;
            let (g, dg) = regularized_orifice_flow(p_23, prm.rho, prm.p_lam);
            // (6.88)/(6.89) fixed orifice and (6.90)/(6.91) valve port, a_e(|y| - Y_0)
            let (a_e, dae_ds) = if self.model.has_spools() {
                port_opening_area(e.y.abs() - self.Y_0[s], prm.R_r, prm.L_r)
            } else {
                (0.0, 0.0)
            };
            let Q_or = prm.C_d * side.a_2 * g;
            let Q_port = prm.C_d * a_e * g;
            e.Q_23 = Q_or + Q_port + 2.0 * side.a_r * e.ydot;
            e.dQ_dp23 = prm.C_d * (side.a_2 + a_e) * dg;
            e.dQ_dy = prm.C_d * dae_ds * e.y.signum() * g;
            e.Q_pipe_out = G * (e.p_2 - y[(1 - s) * n]); // (6.92)/(6.93): II_s -> I_o
            e.q_3 = if prm.conserve_mass {
                ((e.p_2 - p_0[s]) / prm.beta_e).exp()
            } else {
                1.0
            };
            e.dV_23 = e.q_3 * (Q_or + Q_port) + 2.0 * side.a_r * e.ydot;
            if self.model.has_spools() {
                // (6.129)-(6.132) plus the spool-stop penalty (not in the thesis)
                let (F_stop, dF, _) =
                    stop_contact_force(e.y.abs() - (self.Y_0[s] + prm.s_stop), 0.0, prm.k_stop, 0.0);
                let F_stop = F_stop * e.y.signum();
                e.dF_stop_dy = dF;
                e.dv = (side.a_r * p_23 - side.c_r * e.ydot - side.k_r * e.y - F_stop) / side.m_r;
            }
        }
        // Mass balance (`conserve_mass`): with rho(p) = rho_0 e^{p / beta_e}, the density law
        // of a constant bulk modulus, a chamber's liquid mass rho V changes by
        // rho (dV/dt + V dp/dt / beta_e). Flows carry the density of the chamber they leave
        // (II for the pipe and the orifices), so chamber I receives its pipe inflow scaled by
        // r_1 = rho(p_2o) / rho(p_1), and the incompressible liquid of III (held at the
        // density of the static pressure p_0) grows by q_3 = rho(p_2) / rho(p_0) times the
        // orifice flows. Outflows leave at the chamber's own density: unchanged. The factors
        // differ from 1 by O(p / beta_e) ~ 1e-3; the total liquid mass of each circuit,
        // rho(p_1s) V_1s + rho(p_2o) V_2o + rho(p_0o) V_liquid,IIIo, is then conserved.
        for s in 0..2 {
            let side = &self.sides[s];
            let Q_in_1 = ev[1 - s].Q_pipe_out; // Q_2o1s
            ev[s].r_1 = if prm.conserve_mass {
                ((ev[1 - s].p_2 - ev[s].p_1) / prm.beta_e).exp()
            } else {
                1.0
            };
            let zdot = self.input_rate(u, s);
            // (6.115)/(6.116) and (6.117)/(6.118)
            ev[s].dp_1 = liquid_pressure_rate(
                prm.beta_e,
                ev[s].V_1,
                ev[s].r_1 * Q_in_1 + side.A_annulus() * zdot,
            );
            ev[s].dp_2 = -liquid_pressure_rate(
                prm.beta_e,
                ev[s].V_2,
                ev[s].Q_23 + ev[s].Q_pipe_out + side.A_c * zdot,
            );
        }
        Ok(ev)
    }
}

struct IncompressiblePressures {
    p_1: [f64; 2],
    p_2: [f64; 2],
    p_3: [f64; 2],
    Q_23: [f64; 2],
    Q_pipe: [f64; 2],
}

/// Chamber volumes (6.99), (6.100) and (6.107), (6.108).
/// Deviation: the spool term of chamber II is read as `+2 a_r y`. (6.107) prints
/// `-2 a_r y`, but (6.117) with (6.90) removes `2 a_r ydot` from chamber II and (6.121) adds it
/// to chamber III, i.e. a spool pushed by `p_23 > 0` (6.131) enlarges chamber II.
fn chamber_volumes(side: &Side, X_st: f64, z: f64, y: f64) -> (f64, f64) {
    let V_1 = (side.l_1 + X_st - z) * side.A_annulus() + side.V_r01;
    let V_2 = (side.l_2 - X_st + z) * side.A_c + side.V_r02 + 2.0 * side.a_r * y;
    (V_1, V_2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    fn struts(model: SuspensionModel) -> HydroStruts {
        HydroStruts::new(HydroParams::default(), model).expect("default parameters are valid")
    }

    const ALL: [SuspensionModel; 5] = [
        SuspensionModel::Independent,
        SuspensionModel::Interconnected,
        SuspensionModel::TunableIdeal,
        SuspensionModel::TunableHigherOrder,
        SuspensionModel::InterconnectedCompliant,
    ];

    /// Deterministic pseudo-random numbers in [-1, 1) (keeps the build free of extra crates).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// Quasi-static force of a deflection (flows settled): outputs at the quasi-static state.
    fn static_force(st: &HydroStruts, z_l: f64, z_r: f64) -> [f64; 2] {
        let y = st.quasi_static_state(z_l, z_r).unwrap();
        let o = st
            .outputs(
                &y,
                &StrutInputs {
                    z_l,
                    z_r,
                    ..Default::default()
                },
            )
            .unwrap();
        [o.f_l, o.f_r]
    }

    /// Absolute gas pressure and volume at equilibrium of side `s`.
    fn gas_static(st: &HydroStruts, s: usize) -> (f64, f64) {
        let p = [st.statics.p_0l, st.statics.p_0r][s] + st.params.p_at;
        (p, [st.statics.V_0l, st.statics.V_0r][s])
    }

    /// TEST-ONLY fixed-step backward Euler with Newton on the analytic Jacobian, to get
    /// trajectories of the stiff variants; the product integrates with stiff.rs.
    fn backward_euler(
        st: &HydroStruts,
        mut y: Vec<f64>,
        dt: f64,
        steps: usize,
        input: impl Fn(f64) -> StrutInputs,
    ) -> (Vec<f64>, StrutInputs) {
        let n = y.len();
        let tol: Vec<f64> = st.nominal_magnitudes().iter().map(|m| 1e-6 * m).collect();
        let mut u = input(0.0);
        for k in 0..steps {
            let t = (k + 1) as f64 * dt;
            u = input(t);
            let y_old = y.clone();
            for _ in 0..40 {
                let f = st.rhs(t, &y, &u).unwrap();
                let J = st.jacobian(t, &y, &u).unwrap();
                let r = DVector::from_fn(n, |i, _| y[i] - y_old[i] - dt * f[i]);
                let delta = (DMatrix::identity(n, n) - J * dt).lu().solve(&r).unwrap();
                for i in 0..n {
                    y[i] -= delta[i];
                }
                if (0..n).all(|i| delta[i].abs() < 1e-3 * tol[i]) {
                    break;
                }
            }
        }
        (y, u)
    }

    #[test]
    fn zero_inputs_give_zero_forces_and_derivatives_in_every_variant() {
        for model in ALL {
            let st = struts(model);
            let y = st.initial_state();
            let u = StrutInputs::default();
            let dy = st.rhs(0.0, &y, &u).unwrap();
            let o = st.outputs(&y, &u).unwrap();
            assert!(dy.iter().all(|d| *d == 0.0), "{model:?}: dy = {dy:?}");
            assert!(o.f_l.abs() < 1e-9 && o.f_r.abs() < 1e-9, "{model:?}: {o:?}");
            // and the static pressures are the equilibrium ones
            assert!(rel(o.p_2l, st.statics.p_0l) < 1e-12 && rel(o.p_3r, st.statics.p_0r) < 1e-12);
        }
    }

    #[test]
    fn independent_bounce_and_roll_stiffness_equal_gas_spring_per_strut() {
        for p_at in [101_300.0, 0.0] {
            let params = HydroParams {
                p_at,
                ..HydroParams::default()
            };
            let st = HydroStruts::new(params, SuspensionModel::Independent).unwrap();
            let h = 1e-6;
            for (mode, sign_r) in [("bounce", 1.0), ("roll", -1.0)] {
                let fp = static_force(&st, h, sign_r * h);
                let fm = static_force(&st, -h, -sign_r * h);
                for s in 0..2 {
                    let dz = if s == 0 { 2.0 * h } else { 2.0 * sign_r * h };
                    let k_fd = (fp[s] - fm[s]) / dz;
                    let (p_abs, V_0) = gas_static(&st, s);
                    let k = st.params.gamma * p_abs * st.sides[s].A_c.powi(2) / V_0;
                    assert!(rel(k_fd, k) < 1e-6, "{mode} side {s}: {k_fd} vs {k}");
                    assert!(k > 4.0e4 && k < 6.0e4, "k = {k}"); // ~53.4 kN/m (p_at) / 45.6 kN/m (p_at = 0)
                }
            }
            // extension meets a restoring (tension) force
            assert!(
                static_force(&st, 0.01, 0.01)[0] > 0.0 && static_force(&st, -0.01, -0.01)[0] < 0.0
            );
        }
    }

    #[test]
    fn interconnected_roll_stiffness_exceeds_bounce_and_matches_closed_form() {
        let st = struts(SuspensionModel::Interconnected);
        let h = 1e-6;
        let (p_abs, V_0) = gas_static(&st, 0);
        let (A_c, A_r, gamma) = (st.sides[0].A_c, st.sides[0].A_r, st.params.gamma);
        let k_bounce = (static_force(&st, h, h)[0] - static_force(&st, -h, -h)[0]) / (2.0 * h);
        let k_roll = (static_force(&st, h, -h)[0] - static_force(&st, -h, h)[0]) / (2.0 * h);
        // linearized (6.72), (6.82): bounce sweeps A_r z, roll sweeps (2 A_c - A_r) z per strut
        assert!(
            rel(k_bounce, gamma * p_abs * A_r * A_r / V_0) < 1e-6,
            "{k_bounce}"
        );
        assert!(
            rel(k_roll, gamma * p_abs * (2.0 * A_c - A_r).powi(2) / V_0) < 1e-6,
            "{k_roll}"
        );
        assert!(k_roll > 7.8 * k_bounce, "{k_roll} vs {k_bounce}"); // ratio (14/5)^2 = 7.84
        // and the independent strut with the same piston lies in between
        let own = gamma * p_abs * A_c * A_c / V_0;
        assert!(k_bounce < own && own < k_roll);
    }

    #[test]
    fn interconnected_force_components_have_the_signs_the_thesis_describes() {
        let st = struts(SuspensionModel::Interconnected);
        let mut rng = Lcg(7);
        for _ in 0..200 {
            let (z_l, z_r) = (0.03 * rng.next(), 0.03 * rng.next());
            let u = StrutInputs {
                z_l,
                z_r,
                zdot_l: 0.5 * rng.next(),
                zdot_r: 0.5 * rng.next(),
            };
            let y = st.kinematic_swept_volumes(z_l, z_r).to_vec();
            let c = st.force_components(&y, &u).unwrap();
            let o = st.outputs(&y, &u).unwrap();
            // (6.82), (6.83) re-derived from the piston pressures (6.78), (6.79)
            for (s, f) in [(0, o.f_l), (1, o.f_r)] {
                assert!(
                    (c[s].iter().sum::<f64>() - f).abs() < 1e-8 * f.abs().max(1.0),
                    "{c:?} {f}"
                );
            }
            // (ii) the pipe term is a damping force: it never feeds power in
            assert!(c[0][1] * u.zdot_l >= 0.0 && c[1][1] * u.zdot_r >= 0.0);
            // (iii) negative feedback: opposite to the other unit's own term
            assert!(c[0][2] * c[1][0] <= 0.0 && c[1][2] * c[0][0] <= 0.0);
        }
        // quasi-static: in bounce the feedback weakens each strut, in roll it stiffens it
        let u0 = StrutInputs::default();
        for (z_r, stiffer) in [(0.01, false), (-0.01, true)] {
            let y = st.kinematic_swept_volumes(0.01, z_r).to_vec();
            let c = st
                .force_components(
                    &y,
                    &StrutInputs {
                        z_l: 0.01,
                        z_r,
                        ..u0
                    },
                )
                .unwrap();
            assert_eq!(c[0][0] * c[0][2] > 0.0, stiffer, "{c:?}");
        }
        // compressing only the right strut pulls the undeflected left strut in (tension)
        assert!(static_force(&st, 0.0, -0.01)[0] > 0.0);
    }

    /// The antisymmetric roll input of the liquid-balance tests: z_l = -z_r = 0.02 sin(2 pi 2 t).
    fn roll_input(t: f64) -> StrutInputs {
        let (w, big_z) = (2.0 * std::f64::consts::PI * 2.0, 0.02);
        StrutInputs {
            z_l: big_z * (w * t).sin(),
            z_r: -big_z * (w * t).sin(),
            zdot_l: big_z * w * (w * t).cos(),
            zdot_r: -big_z * w * (w * t).cos(),
        }
    }

    /// Liquid bookkeeping of the compliant variants (6.115)-(6.122). Each circuit `s` is
    /// chamber I of side `s`, the pipe, chamber II and the accumulator liquid of the other side
    /// `o`. Its geometric liquid volume `G_s = V_1s + V_2o + V_23o - 2 a_r y_o` (the spool terms
    /// cancel: the spool moves liquid between II and III) changes only by compression:
    /// `dG_s = -(V_1s dp_1s + V_2o dp_2o) / beta_e`. The test integrates with backward Euler and
    /// sums the compression term of every step, evaluated at the step's end as backward Euler
    /// does: `G_s + C_s` must stay constant, up to the O(dt) mismatch between the input
    /// displacement increments and `dt zdot`.
    ///
    /// Over a dissipative cycle `closed-loop integral of V dp` is not zero (it is the p-V loop),
    /// so these volume-balance equations create (or remove) liquid at
    /// `-(loop integral of V dp) / beta_e` per cycle: the slow ride-height drift of variants 4
    /// and 5 under harmonic input. The test measures that drift and checks it is this term,
    /// not a bookkeeping error.
    #[test]
    fn compliant_liquid_balance_closes_and_explains_the_drift() {
        for model in [
            SuspensionModel::InterconnectedCompliant,
            SuspensionModel::TunableHigherOrder,
        ] {
            let st = struts(model);
            let n = st.model.per_side();
            let input = roll_input;
            let X_st = [st.statics.X_stl, st.statics.X_str];
            let spool = |y: &[f64], s: usize| {
                if st.model.has_spools() {
                    y[s * n + 3]
                } else {
                    0.0
                }
            };
            let volumes = |y: &[f64], u: &StrutInputs, s: usize| {
                let z = [u.z_l, u.z_r][s];
                chamber_volumes(&st.sides[s], X_st[s], z, spool(y, s))
            };
            // G_s for both circuits
            let geometric = |y: &[f64], u: &StrutInputs| -> [f64; 2] {
                std::array::from_fn(|s| {
                    let o = 1 - s;
                    let (V_1s, _) = volumes(y, u, s);
                    let (_, V_2o) = volumes(y, u, o);
                    V_1s + V_2o + y[o * n + 2] - 2.0 * st.sides[o].a_r * spool(y, o)
                })
            };
            let (dt, cycles) = (5e-5, 4);
            let steps = (cycles as f64 / 2.0 / dt).round() as usize;
            let mut y = st.initial_state();
            let mut u = input(0.0);
            let G_start = geometric(&y, &u);
            let mut compression = [0.0; 2];
            let per_cycle = steps / cycles;
            let mut G_cycles = vec![];
            for k in 0..steps {
                if k % per_cycle == 0 {
                    G_cycles.push(geometric(&y, &u));
                }
                let y_old = y.clone();
                let (y_new, u_new) = backward_euler(&st, y, dt, 1, |s| input(k as f64 * dt + s));
                y = y_new;
                u = u_new;
                for s in 0..2 {
                    let o = 1 - s;
                    let (V_1s, _) = volumes(&y, &u, s);
                    let (_, V_2o) = volumes(&y, &u, o);
                    compression[s] -= (V_1s * (y[s * n] - y_old[s * n])
                        + V_2o * (y[o * n + 1] - y_old[o * n + 1]))
                        / st.params.beta_e;
                }
            }
            let G_end = geometric(&y, &u);
            G_cycles.push(G_end);
            let per: Vec<String> = G_cycles
                .windows(2)
                .map(|g| format!("{:.3e}/{:.3e}", g[1][0] - g[0][0], g[1][1] - g[0][1]))
                .collect();
            eprintln!(
                "{model:?}: G change per cycle (circuit 0/1, m^3): {}",
                per.join(", ")
            );
            // After the first cycle the drift is a steady loss per cycle, the same in both
            // circuits (the roll input is antisymmetric, the struts mirror images).
            let last = [
                G_end[0] - G_cycles[cycles - 1][0],
                G_end[1] - G_cycles[cycles - 1][1],
            ];
            assert!(
                rel(last[0], last[1]) < 0.01,
                "{model:?}: last-cycle drift differs between circuits: {last:?}"
            );
            for s in 0..2 {
                let drift = G_end[s] - G_start[s];
                let residual = drift - compression[s];
                // The liquid volume per circuit is ~1e-3 m^3; the drift over 4 cycles is
                // ~1e-8..1e-7 m^3 and must be the compression term to within a few per cent.
                assert!(
                    drift.abs() > 1e-10,
                    "{model:?} circuit {s}: no drift ({drift:e} m^3): test not sensitive"
                );
                assert!(
                    residual.abs() < 0.05 * drift.abs(),
                    "{model:?} circuit {s}: drift {drift:e} m^3, compression term {:e} m^3",
                    compression[s]
                );
                eprintln!(
                    "{model:?} circuit {s}: G drift {drift:.4e} m^3 over {cycles} cycles, compression term {:.4e} m^3, residual {residual:.2e} m^3",
                    compression[s]
                );
            }
        }
    }

    /// With `conserve_mass` the liquid mass of each circuit,
    /// `e^{p_1s/beta} V_1s + e^{p_2o/beta} V_2o + e^{p_0o/beta} (V_23o - 2 a_r y_o)` (in units of
    /// rho_0 m^3), stays constant where the volume balance of the thesis loses the
    /// `compliant_liquid_balance_closes_and_explains_the_drift` amount per cycle.
    #[test]
    fn mass_balance_option_conserves_the_liquid_of_each_circuit() {
        for (model, thesis_loss_per_cycle) in [
            (SuspensionModel::InterconnectedCompliant, 4.0e-6),
            (SuspensionModel::TunableHigherOrder, 4.9e-7),
        ] {
            let params = HydroParams {
                conserve_mass: true,
                ..HydroParams::default()
            };
            let st = HydroStruts::new(params, model).unwrap();
            let n = st.model.per_side();
            let beta = st.params.beta_e;
            let input = roll_input;
            let X_st = [st.statics.X_stl, st.statics.X_str];
            let p_0 = [st.statics.p_0l, st.statics.p_0r];
            let spool = |y: &[f64], s: usize| {
                if st.model.has_spools() {
                    y[s * n + 3]
                } else {
                    0.0
                }
            };
            let mass = |y: &[f64], u: &StrutInputs| -> [f64; 2] {
                std::array::from_fn(|s| {
                    let o = 1 - s;
                    let z = [u.z_l, u.z_r];
                    let (V_1s, _) = chamber_volumes(&st.sides[s], X_st[s], z[s], spool(y, s));
                    let (_, V_2o) = chamber_volumes(&st.sides[o], X_st[o], z[o], spool(y, o));
                    let V_3 = y[o * n + 2] - 2.0 * st.sides[o].a_r * spool(y, o);
                    (y[s * n] / beta).exp() * V_1s
                        + (y[o * n + 1] / beta).exp() * V_2o
                        + (p_0[o] / beta).exp() * V_3
                })
            };
            let (dt, cycles) = (5e-5, 4);
            let steps = (cycles as f64 / 2.0 / dt).round() as usize;
            let per_cycle = steps / cycles;
            let mut y = st.initial_state();
            let mut u = input(0.0);
            let mut masses = vec![mass(&y, &u)];
            for k in 0..steps {
                (y, u) = backward_euler(&st, y, dt, 1, |s| input(k as f64 * dt + s));
                if (k + 1) % per_cycle == 0 {
                    masses.push(mass(&y, &u));
                }
            }
            for cycle in masses.windows(2) {
                for s in 0..2 {
                    let change = cycle[1][s] - cycle[0][s];
                    eprintln!(
                        "{model:?} circuit {s}: mass change per cycle {change:.3e} rho_0 m^3"
                    );
                    assert!(
                        change.abs() < 1e-3 * thesis_loss_per_cycle,
                        "{model:?} circuit {s}: mass changes by {change:e} rho_0 m^3 in a cycle"
                    );
                }
            }
        }
    }

    #[test]
    fn tunable_ideal_equals_interconnected_below_the_preset_and_holds_it_above() {
        let v2 = struts(SuspensionModel::Interconnected);
        let v3 = struts(SuspensionModel::TunableIdeal);
        let mut rng = Lcg(11);
        let (mut below, mut above) = (0, 0);
        for _ in 0..400 {
            let (z_l, z_r) = (0.03 * rng.next(), 0.03 * rng.next());
            let u = StrutInputs {
                z_l,
                z_r,
                zdot_l: 0.15 * rng.next(),
                zdot_r: 0.15 * rng.next(),
            };
            let y = v2.kinematic_swept_volumes(z_l, z_r).to_vec();
            let (o2, o3) = (v2.outputs(&y, &u).unwrap(), v3.outputs(&y, &u).unwrap());
            assert_eq!(v2.rhs(0.0, &y, &u).unwrap(), v3.rhs(0.0, &y, &u).unwrap());
            let drops = [o2.p_2l - o2.p_3l, o2.p_2r - o2.p_3r];
            if drops.iter().zip(v3.p_23_0).all(|(d, p0)| d.abs() < p0) {
                below += 1;
                assert_eq!(o2, o3);
            } else {
                above += 1;
                for (d3, d2, p0) in [
                    (o3.p_2l - o3.p_3l, drops[0], v3.p_23_0[0]),
                    (o3.p_2r - o3.p_3r, drops[1], v3.p_23_0[1]),
                ] {
                    assert!(d3.abs() <= p0 * (1.0 + 1e-12) && d3 * d2 >= 0.0);
                    assert!(d3.abs() >= d2.abs().min(p0) * (1.0 - 1e-9));
                }
            }
        }
        assert!(below > 20 && above > 20, "{below} {above}");
    }

    #[test]
    fn orifices_and_pipes_always_dissipate() {
        let mut rng = Lcg(3);
        for _ in 0..2000 {
            let (p, p_lam) = (1e6 * rng.next().powi(3), 10.0 + 1e4 * rng.next().abs());
            let (g, dg) = regularized_orifice_flow(p, 797.0, p_lam);
            assert!(p * g >= 0.0 && dg > 0.0);
            let Q = 1e-3 * rng.next();
            let orifice = OrificeLaw {
                rho: 797.0,
                C_d: 0.7,
                a: 5.1e-5,
                u_t: 0.0,
            };
            assert!(orifice.pressure_drop(Q) * Q >= 0.0);
        }
        for model in ALL {
            let st = struts(model);
            let y0 = st.initial_state();
            for _ in 0..300 {
                let (z_l, z_r) = (0.03 * rng.next(), 0.03 * rng.next());
                let u = StrutInputs {
                    z_l,
                    z_r,
                    zdot_l: rng.next(),
                    zdot_r: rng.next(),
                };
                let mut y = st.quasi_static_state(z_l, z_r).unwrap();
                if model.is_compliant() {
                    let n = model.per_side();
                    for s in 0..2 {
                        y[s * n] += 2e5 * rng.next();
                        y[s * n + 1] += 2e5 * rng.next();
                        if model.has_spools() {
                            y[s * n + 3] = 0.05 * rng.next(); // spool position, valve may be open
                        }
                    }
                } else {
                    assert_eq!(y0.len(), y.len());
                }
                let o = st.outputs(&y, &u).unwrap();
                // spools at rest, so Q_23 is pure orifice + port flow
                assert!(
                    (o.p_2l - o.p_3l) * o.Q_23l >= 0.0 && (o.p_2r - o.p_3r) * o.Q_23r >= 0.0,
                    "{model:?} {o:?}"
                );
                assert!(
                    (o.p_2l - o.p_1r) * o.Q_pipe_l >= 0.0 && (o.p_2r - o.p_1l) * o.Q_pipe_r >= 0.0,
                    "{model:?}"
                );
            }
        }
    }

    #[test]
    fn power_balance_of_incompressible_variants() {
        // sum f zdot = orifice + pipe dissipation + rate of gas energy, with
        // d/dt U_gas = (p_3 - p_0) Q_23: checks every sign convention at once
        let mut rng = Lcg(5);
        for model in [
            SuspensionModel::Independent,
            SuspensionModel::Interconnected,
            SuspensionModel::TunableIdeal,
        ] {
            let st = struts(model);
            let p_0 = [st.statics.p_0l, st.statics.p_0r];
            for _ in 0..300 {
                let u = StrutInputs {
                    z_l: 0.03 * rng.next(),
                    z_r: 0.03 * rng.next(),
                    zdot_l: rng.next(),
                    zdot_r: rng.next(),
                };
                let y = [1e-4 * rng.next(), 1e-4 * rng.next()];
                let o = st.outputs(&y, &u).unwrap();
                let power_in = o.f_l * u.zdot_l + o.f_r * u.zdot_r;
                let dissipated = (o.p_2l - o.p_3l) * o.Q_23l
                    + (o.p_2r - o.p_3r) * o.Q_23r
                    + (o.p_2l - o.p_1r) * o.Q_pipe_l
                    + (o.p_2r - o.p_1l) * o.Q_pipe_r;
                let stored = (o.p_3l - p_0[0]) * o.Q_23l + (o.p_3r - p_0[1]) * o.Q_23r;
                assert!(
                    (power_in - dissipated - stored).abs() < 1e-8 * power_in.abs().max(1.0),
                    "{model:?}"
                );
                assert!(dissipated >= 0.0);
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let mut rng = Lcg(13);
        for (model, conserve_mass) in [
            (SuspensionModel::TunableHigherOrder, false),
            (SuspensionModel::InterconnectedCompliant, false),
            (SuspensionModel::TunableHigherOrder, true),
            (SuspensionModel::InterconnectedCompliant, true),
        ] {
            let params = HydroParams {
                conserve_mass,
                ..HydroParams::default()
            };
            let st = HydroStruts::new(params, model).unwrap();
            let n = model.per_side();
            for case in 0..40 {
                let (z_l, z_r) = (0.03 * rng.next(), 0.03 * rng.next());
                let u = StrutInputs {
                    z_l,
                    z_r,
                    zdot_l: 0.5 * rng.next(),
                    zdot_r: 0.5 * rng.next(),
                };
                let mut y = st.quasi_static_state(z_l, z_r).unwrap();
                for s in 0..2 {
                    y[s * n] += 1e5 * rng.next();
                    y[s * n + 1] += 1e5 * rng.next();
                    if model.has_spools() {
                        // sweep closed, regions A-D of (4.31)-(4.40) and the stop
                        let travel = st.Y_0[s] + 0.035 * (case as f64 / 40.0) + 1e-4 * rng.next();
                        y[s * n + 3] = travel * rng.next().signum();
                        y[s * n + 4] = 0.2 * rng.next();
                    }
                }
                let J = st.jacobian(0.0, &y, &u).unwrap();
                let typical: Vec<f64> = st.nominal_magnitudes().iter().map(|m| 0.1 * m).collect();
                for j in 0..y.len() {
                    let h = 1e-6 * typical[j].max(y[j].abs());
                    let (mut yp, mut ym) = (y.clone(), y.clone());
                    yp[j] += h;
                    ym[j] -= h;
                    let (fp, fm) = (st.rhs(0.0, &yp, &u).unwrap(), st.rhs(0.0, &ym, &u).unwrap());
                    for i in 0..y.len() {
                        let fd = (fp[i] - fm[i]) / (2.0 * h);
                        let tol = 1e-6 * J[(i, j)].abs() + 1e-11 * (fp[i].abs() + fm[i].abs()) / h;
                        assert!(
                            (fd - J[(i, j)]).abs() <= tol,
                            "{model:?} case {case}: J[{i},{j}] = {} vs fd {fd}",
                            J[(i, j)]
                        );
                    }
                }
            }
        }
    }

    fn roll_ramp(t: f64) -> StrutInputs {
        // smooth ramp to a constant roll deflection of 0.02 m in 0.5 s (valves open on the way)
        let (d, T) = (0.02, 0.5);
        let (s, sdot) = if t < T {
            (
                0.5 * (1.0 - (std::f64::consts::PI * t / T).cos()),
                0.5 * std::f64::consts::PI / T * (std::f64::consts::PI * t / T).sin(),
            )
        } else {
            (1.0, 0.0)
        };
        StrutInputs {
            z_l: -d * s,
            z_r: d * s,
            zdot_l: -d * sdot,
            zdot_r: d * sdot,
        }
    }

    /// TRAJECTORY TEST (test-only backward Euler): after a roll ramp that opens the relief
    /// valves, the settled forces with valves (variant 4) equal those without (variant 5):
    /// the valves leave the static roll stiffness unchanged (§6.6.2).
    #[test]
    fn steady_roll_force_is_unchanged_by_the_tuning_valves() {
        let v4 = struts(SuspensionModel::TunableHigherOrder);
        let v5 = struts(SuspensionModel::InterconnectedCompliant);
        let (mut opened, mut f) = (false, Vec::new());
        for st in [&v4, &v5] {
            let (mut y, mut u) = (st.initial_state(), roll_ramp(0.0));
            for k in 0..13 {
                // integrate in chunks of 0.1 s, watching the spools
                let t0 = k as f64 * 0.1;
                (y, u) = backward_euler(st, y, 1e-3, 100, |t| roll_ramp(t0 + t));
                let o = st.outputs(&y, &u).unwrap();
                opened |= o.y_l.abs() > st.Y_0[0];
            }
            let o = st.outputs(&y, &u).unwrap();
            f.push([o.f_l, o.f_r]);
        }
        assert!(opened, "the ramp should open a relief valve of variant 4");
        let f2 = static_force(&struts(SuspensionModel::Interconnected), -0.02, 0.02);
        for s in 0..2 {
            // equal up to the O(p/beta_e) path dependence of (6.115)-(6.122): liquid leaves
            // chamber II compressed and enters chamber III as incompressible volume (0.1 N
            // of 7 kN here, shrinking as 1/beta_e)
            assert!(rel(f[0][s], f[1][s]) < 1e-4, "{f:?}");
            // fluid compliance softens the gas spring by ~1 % (liquid V/beta_e vs gas V_0/(gamma p))
            assert!(
                rel(f[1][s], f2[s]) < 2e-2 && f[1][s].abs() < f2[s].abs(),
                "{f:?} vs {f2:?}"
            );
        }
        assert!(f2[1] > 0.0 && f2[0] < 0.0); // extended right strut pulls, compressed left pushes
    }

    /// TRAJECTORY TEST (test-only backward Euler): variant 5 approaches variant 2 as the
    /// bulk modulus grows (same discretization for both).
    #[test]
    fn compliant_model_approaches_incompressible_as_beta_e_grows() {
        let input = |t: f64| {
            let w = 2.0 * std::f64::consts::PI * 1.5;
            let (a, b) = (0.01, 0.006);
            StrutInputs {
                z_l: a * (w * t).sin(),
                z_r: b * (w * t).sin(),
                zdot_l: a * w * (w * t).cos(),
                zdot_r: b * w * (w * t).cos(),
            }
        };
        let (dt, steps) = (1e-3, 400);
        let v2 = struts(SuspensionModel::Interconnected);
        let (y2, u2) = backward_euler(&v2, v2.initial_state(), dt, steps, input);
        let o2 = v2.outputs(&y2, &u2).unwrap();
        let mut err = Vec::new();
        for beta_e in [6.9e8, 6.9e10] {
            let params = HydroParams {
                beta_e,
                ..HydroParams::default()
            };
            let v5 = HydroStruts::new(params, SuspensionModel::InterconnectedCompliant).unwrap();
            let (y5, u5) = backward_euler(&v5, v5.initial_state(), dt, steps, input);
            let o5 = v5.outputs(&y5, &u5).unwrap();
            err.push(
                ((o5.f_l - o2.f_l).abs() + (o5.f_r - o2.f_r).abs()) / (o2.f_l.abs() + o2.f_r.abs()),
            );
        }
        assert!(err[1] < err[0] / 5.0 && err[1] < 2e-3, "{err:?}");
    }

    #[test]
    fn total_rhs_and_column_major_jacobian_agree_with_the_strict_ones_and_stay_finite() {
        let mut rng = Lcg(23);
        for model in ALL {
            let st = struts(model);
            let n = st.state_len();
            for _ in 0..20 {
                let (z_l, z_r) = (0.03 * rng.next(), 0.03 * rng.next());
                let u = StrutInputs {
                    z_l,
                    z_r,
                    zdot_l: 0.3 * rng.next(),
                    zdot_r: 0.3 * rng.next(),
                };
                let y = st.quasi_static_state(z_l, z_r).unwrap();
                let mut dy = vec![0.0; n];
                st.rhs_total_into(0.0, &y, &u, &mut dy);
                assert_eq!(dy, st.rhs(0.0, &y, &u).unwrap());
                let mut jac = vec![0.0; n * n];
                st.jacobian_into(0.0, &y, &u, &mut jac);
                let J = st.jacobian(0.0, &y, &u).unwrap();
                assert!((0..n).all(|i| (0..n).all(|j| jac[i + n * j] == J[(i, j)])));
                assert!(st.check_state(&y, &u).is_ok());
            }
            // impossible trial states: finite values from the total versions, errors from check_state
            let mut y = st.initial_state();
            let iV = if model.is_compliant() { 2 } else { 0 };
            y[iV] = 3.0 * st.statics.V_0l;
            let u = StrutInputs {
                z_l: if model.is_compliant() { 0.6 } else { 0.0 },
                ..Default::default()
            };
            let (mut dy, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
            st.rhs_total_into(0.0, &y, &u, &mut dy);
            st.jacobian_into(0.0, &y, &u, &mut jac);
            assert!(dy.iter().chain(&jac).all(|v| v.is_finite()), "{model:?}");
            assert!(st.check_state(&y, &u).is_err());
        }
    }

    #[test]
    fn validate_rejects_impossible_parameters_naming_the_symbol() {
        let base = HydroParams::default();
        let cases: Vec<(HydroParams, &str)> = vec![
            (
                HydroParams {
                    V_al: 0.0,
                    ..base.clone()
                },
                "V_al",
            ),
            (
                HydroParams {
                    V_ar: -1e-3,
                    ..base.clone()
                },
                "V_ar",
            ),
            (
                HydroParams {
                    A_cl: 0.0,
                    ..base.clone()
                },
                "A_cl",
            ),
            (
                HydroParams {
                    A_rr: -1e-3,
                    ..base.clone()
                },
                "A_rr",
            ),
            (
                HydroParams {
                    A_rl: 9.5e-3,
                    ..base.clone()
                },
                "A_rl",
            ),
            (
                HydroParams {
                    a_2r: 0.0,
                    ..base.clone()
                },
                "a_2r",
            ),
            (
                HydroParams {
                    D: 0.0,
                    ..base.clone()
                },
                "D",
            ),
            (
                HydroParams {
                    mu: -0.006,
                    ..base.clone()
                },
                "mu",
            ),
            (
                HydroParams {
                    mu: f64::NAN,
                    ..base.clone()
                },
                "mu",
            ),
            (
                HydroParams {
                    gamma: 0.9,
                    ..base.clone()
                },
                "gamma",
            ),
            (
                HydroParams {
                    C_d: 1.2,
                    ..base.clone()
                },
                "C_d",
            ),
            (
                HydroParams {
                    p_23_0_set: Some(0.0),
                    ..base.clone()
                },
                "p_23_0_set",
            ),
        ];
        for (p, name) in cases {
            let msg = p.validate().unwrap_err().0;
            assert!(msg.starts_with(name), "{msg}");
            assert!(HydroStruts::new(p, SuspensionModel::Interconnected).is_err());
        }
        assert!(base.validate().is_ok());
        let collapsed = HydroParams { V_al: 0.0, ..base };
        assert!(collapsed.validate().unwrap_err().0.contains("collapsed"));
    }

    #[test]
    fn bad_states_and_inputs_give_errors_not_nan() {
        for model in ALL {
            let st = struts(model);
            let mut y = st.initial_state();
            let u = StrutInputs {
                zdot_l: f64::NAN,
                ..Default::default()
            };
            assert!(st.rhs(0.0, &y, &u).unwrap_err().0.contains("zdot_l"));
            let iV = if model.is_compliant() { 2 } else { 0 };
            y[iV] = 2.0 * st.statics.V_0l; // more gas swept than there is
            let msg = st.rhs(0.0, &y, &StrutInputs::default()).unwrap_err().0;
            assert!(msg.contains("V_3l") && msg.contains("collapsed"), "{msg}");
            assert!(st.rhs(0.0, &[0.0], &StrutInputs::default()).is_err());
        }
        let st = struts(SuspensionModel::InterconnectedCompliant);
        let u = StrutInputs {
            z_l: 0.5,
            ..Default::default()
        }; // beyond the 0.25 m stroke
        assert!(
            st.rhs(0.0, &st.initial_state(), &u)
                .unwrap_err()
                .0
                .contains("V_1l")
        );
    }

    #[test]
    fn static_equilibrium_satisfies_the_thesis_equations() {
        let p = HydroParams::default();
        let ic = static_equilibrium_interconnected(&p).unwrap();
        let (l, r) = (&p.sides()[0], &p.sides()[1]);
        // (6.30), (6.31) with (6.32), (6.33)
        assert!((ic.p_0l * l.A_c - ic.p_0r * l.A_annulus() - l.W).abs() < 1e-9 * l.W);
        assert!((ic.p_0r * r.A_c - ic.p_0l * r.A_annulus() - r.W).abs() < 1e-9 * r.W);
        // (6.34), (6.35) on absolute pressure
        let law = |p0: f64, V0: f64, s: &Side| {
            ((p0 + p.p_at) * V0.powf(p.gamma)) / ((s.p_a + p.p_at) * s.V_a.powf(p.gamma)) - 1.0
        };
        assert!(law(ic.p_0l, ic.V_0l, l).abs() < 1e-12 && law(ic.p_0r, ic.V_0r, r).abs() < 1e-12);
        // (6.36), (6.37)
        assert!((l.A_c * ic.X_stl - r.A_annulus() * ic.X_str - (l.V_a - ic.V_0l)).abs() < 1e-15);
        assert!((-l.A_annulus() * ic.X_stl + r.A_c * ic.X_str - (r.V_a - ic.V_0r)).abs() < 1e-15);
        // symmetric axle: p_0 = W / A_r = 1.4323e6 Pa, X_st = 3.3 cm, no warnings
        assert!(
            rel(ic.p_0l, p.W_l / p.A_rl) < 1e-12 && (ic.X_stl - 0.0332).abs() < 5e-4,
            "{ic:?}"
        );
        assert!(ic.warnings.is_empty());
        // independent: p_0 = W / A_c = 7.54e5 Pa < p_a = 12e5 Pa -> warned, V_0 > V_a
        let ind = static_equilibrium_independent(&p).unwrap();
        assert!(rel(ind.p_0l, 7161.3 / 9.5e-3) < 1e-12);
        assert!(ind.V_0l > p.V_al && ind.X_stl < 0.0);
        assert!(
            ind.warnings
                .iter()
                .any(|w| w.contains("below the accumulator charge pressure p_al"))
        );
        // the warnings reach the FMU through HydroStruts::warnings
        assert!(!struts(SuspensionModel::Independent).warnings().is_empty());
    }

    /// Thesis §6.6.2: steady roll angle 0.6e-2 rad for the interconnected suspension at
    /// a_l = 0.5 m/s^2. Static roll balance of the roll-plane model (6.2), (6.4), (6.133)-
    /// (6.136) with Table 6.1: phi_s = m_1 a_l h_2 / (K_series - m_1 g h_2).
    #[test]
    fn interconnected_steady_roll_angle_matches_the_thesis_magnitude() {
        let st = struts(SuspensionModel::Interconnected);
        let (l_s, l_w, k_t, h_2, m_1) = (0.6, 1.25, 451_000.0, 1.4, TABLE_6_1_M_1);
        let d = 1e-5;
        let k_roll = static_force(&st, -d, d)[1] / d; // per strut
        let K_susp = 2.0 * k_roll * l_s * l_s;
        let K_tire = 2.0 * k_t * l_w * l_w;
        let K_series = 1.0 / (1.0 / K_susp + 1.0 / K_tire);
        let phi = m_1 * 0.5 * h_2 / (K_series - m_1 * elements::G * h_2);
        assert!((phi - 0.6e-2).abs() < 0.1 * 0.6e-2, "phi = {phi}");
    }

    #[test]
    fn pipe_reynolds_check_flags_turbulent_pipe_flow() {
        let st = struts(SuspensionModel::Interconnected);
        let y = st.initial_state();
        let slow = st
            .outputs(
                &y,
                &StrutInputs {
                    zdot_r: 0.01,
                    ..Default::default()
                },
            )
            .unwrap();
        let Q = (st.params.A_cr - st.params.A_rr) * 0.01;
        assert!(
            rel(
                slow.Re_pipe,
                4.0 * 797.0 * Q / (std::f64::consts::PI * 0.006 * 0.02)
            ) < 1e-12
        );
        assert!(slow.pipe_flow_laminar && slow.reynolds_warning().is_none()); // R = 380
        let fast = st
            .outputs(
                &y,
                &StrutInputs {
                    zdot_r: 0.5,
                    ..Default::default()
                },
            )
            .unwrap();
        assert!(!fast.pipe_flow_laminar && fast.reynolds_warning().unwrap().contains("Reynolds")); // R = 19000
        assert!((slow.Q_pipe_l + Q).abs() < 1e-18); // (6.63): Q_2l1r = -(A_cr - A_rr) zdot_r
    }

    #[test]
    fn tuning_rule_limits_the_drop_to_nu_times_the_gas_pressure_change_of_x_1() {
        let st = struts(SuspensionModel::TunableHigherOrder);
        let (p_abs, V_0) = gas_static(&st, 0);
        let dp_gas = st.params.gamma * p_abs * st.params.A_rl * st.params.X_1 / V_0;
        assert!(
            rel(st.p_23_0[0], dp_gas) < 1e-12 && (st.p_23_0[0] - 1.006e5).abs() < 1e3,
            "{}",
            st.p_23_0[0]
        );
        assert!(rel(st.Y_0[0], st.p_23_0[0] * 5.5e-4 / 3000.0) < 1e-12); // (4.15)
        let set = HydroParams {
            p_23_0_set: Some(2e5),
            nu: 0.7,
            ..HydroParams::default()
        };
        assert_eq!(
            HydroStruts::new(set, SuspensionModel::TunableIdeal)
                .unwrap()
                .p_23_0,
            [2e5, 2e5]
        );
        let half = HydroParams {
            nu: 0.5,
            ..HydroParams::default()
        };
        let p_half = HydroStruts::new(half, SuspensionModel::TunableIdeal)
            .unwrap()
            .p_23_0[1];
        assert!(rel(p_half, 0.5 * st.p_23_0[1]) < 1e-12);
    }

    #[test]
    fn parameters_model_and_state_round_trip_bit_exactly() {
        let st = struts(SuspensionModel::TunableHigherOrder);
        // postcard is the crate's state-serialization format
        let bytes = postcard::to_stdvec(&st).unwrap();
        let back: HydroStruts = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(back, st);
        let y: Vec<f64> = vec![
            1.0 / 3.0,
            1e6 + 0.1,
            -1.234567890123e-5,
            0.01,
            -0.2,
            5.0,
            6.0,
            7.0,
            8.0,
            9.0,
        ];
        let y_back: Vec<f64> = postcard::from_bytes(&postcard::to_stdvec(&y).unwrap()).unwrap();
        assert!(
            y.iter()
                .zip(&y_back)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert_eq!(
            SuspensionModel::from_index(4).unwrap(),
            SuspensionModel::TunableHigherOrder
        );
        assert!(SuspensionModel::from_index(6).is_err());
    }
}
