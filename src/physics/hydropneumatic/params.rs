//! Parameters of the chapter-6 struts (Tables 6.1-6.4) and their validation.
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::physics::bodies::RollPlaneParams;
use crate::physics::relief_damper::{PORT_L_R, PORT_OPEN_TRAVEL, PORT_R_R};

/// Spool travel beyond the opening edge `Y_0` at which the spool meets its stop, m (variant
/// 4). Not in the thesis: `L_r + 2 R_r` of Table 4.2, the port fully open (4.40), 0.025 m.
pub const S_STOP: f64 = PORT_OPEN_TRAVEL;
/// Valve spring rate `k_r` of Table 6.4, N/m: the default of `k_rl` and `k_rr`.
const K_R: f64 = 3000.0;
/// Stiffness of the spool stop (one-sided penalty spring), N/m. Not in the thesis: 100 k_r
/// of Table 6.4.
pub const K_STOP: f64 = 100.0 * K_R;
/// Laminar-transition pressure of the regularized orifice law, Pa (see
/// [`regularized_orifice_flow`]); used only by the compliant variants 4 and 5.
pub const P_LAM: f64 = 1000.0;

crate::params! {
    /// Parameters of both struts, as the user gives them (the parameters of the
    /// `HydroPneumaticSuspension` FMU, same names). Defaults: Tables 6.2, 6.3 (identical common
    /// entries), 6.4; static loads from Table 6.1 via (6.14); port geometry `R_r, L_r` from
    /// Table 4.2 (Table 6.4 does not give one; §6.5.1 refers back to chapter 3/4 for the port).
    /// Entries not in the thesis (`nu`, `X_1`, `p_23_0_set`) are documented one by one; the
    /// regularizations are [`S_STOP`], [`K_STOP`], [`P_LAM`].
    pub struct HydroParams {
        W_l: f64 = RollPlaneParams::default().static_strut_loads()[0], "N",
            "Static load on the left strut (6.14): m_1 g l_r/(l_l + l_r) with Table 6.1 (m_1 = 1460 kg, l_l = l_r = 0.6 m)", min = crate::params::POSITIVE;
        W_r: f64 = RollPlaneParams::default().static_strut_loads()[1], "N",
            "Static load on the right strut (6.14) with Table 6.1", min = crate::params::POSITIVE;
        rho: f64 = 797.0, "kg/m3",
            "Fluid density (Tables 6.2-6.4)", min = crate::params::POSITIVE;
        mu: f64 = 0.006, "Pa.s",
            "Absolute fluid viscosity of the laminar pipe law (6.42)-(6.44) (Table 6.3)", min = crate::params::POSITIVE;
        D: f64 = 0.02, "m",
            "Inside diameter of the connecting pipes (6.42) (Table 6.3)", min = crate::params::POSITIVE;
        L: f64 = 1.2, "m",
            "Length of each connecting pipe (6.42) (Table 6.3)", min = crate::params::POSITIVE;
        C_d: f64 = 0.7, "",
            "Discharge coefficient of orifices and valve ports (6.18), (6.40), (6.90) (Tables 6.2, 6.3)", min = crate::params::POSITIVE, max = 1.0;
        gamma: f64 = 1.4, "",
            "Polytropic exponent of the gas, in [1, 5/3] (6.15), (6.34) (Table 6.2)", min = 1.0, max = 5.0 / 3.0;
        p_at: f64 = 101_300.0, "Pa",
            "Atmospheric pressure: gas laws on absolute pressure p + p_at (Table 6.2); 0 gives the thesis's literal equations", min = 0.0;
        A_cl: f64 = 9.5e-3, "m2",
            "Left piston area (Tables 6.2, 6.3)", min = crate::params::POSITIVE;
        A_cr: f64 = 9.5e-3, "m2",
            "Right piston area (Tables 6.2, 6.3)", min = crate::params::POSITIVE;
        A_rl: f64 = 5.0e-3, "m2",
            "Left rod area; chamber I is the annulus A_cl - A_rl (Table 6.3)", min = crate::params::POSITIVE;
        A_rr: f64 = 5.0e-3, "m2",
            "Right rod area (Table 6.3)", min = crate::params::POSITIVE;
        a_1l: f64 = 5.1e-5, "m2",
            "Left strut-to-accumulator orifice area of the independent strut (6.18) (Table 6.2); variant 1", min = crate::params::POSITIVE;
        a_1r: f64 = 5.1e-5, "m2",
            "Right orifice area of the independent strut (6.18) (Table 6.2); variant 1", min = crate::params::POSITIVE;
        a_2l: f64 = 5.1e-5, "m2",
            "Left strut-to-accumulator orifice area of the interconnected strut (6.40), (6.88) (Table 6.3); variants 2-5", min = crate::params::POSITIVE;
        a_2r: f64 = 5.1e-5, "m2",
            "Right orifice area of the interconnected strut (6.41), (6.89) (Table 6.3); variants 2-5", min = crate::params::POSITIVE;
        p_al: f64 = 12.0e5, "Pa",
            "Left accumulator charge pressure, gauge (Tables 6.2, 6.3)", min = crate::params::POSITIVE;
        p_ar: f64 = 12.0e5, "Pa",
            "Right accumulator charge pressure, gauge (Tables 6.2, 6.3)", min = crate::params::POSITIVE;
        V_al: f64 = 1.5e-3, "m3",
            "Left accumulator charge gas volume (Tables 6.2, 6.3)", min = crate::params::POSITIVE;
        V_ar: f64 = 1.5e-3, "m3",
            "Right accumulator charge gas volume (Tables 6.2, 6.3)", min = crate::params::POSITIVE;
        beta_e: f64 = 6.9e8, "Pa",
            "Effective bulk modulus (6.98) (Table 6.4); variants 4, 5", min = crate::params::POSITIVE;
        a_rl: f64 = 5.5e-4, "m2",
            "Left spool end area (6.90), (6.129) (Table 6.4); variant 4", min = crate::params::POSITIVE;
        a_rr: f64 = 5.5e-4, "m2",
            "Right spool end area (6.91), (6.131) (Table 6.4); variant 4", min = crate::params::POSITIVE;
        m_rl: f64 = 0.05, "kg",
            "Left spool mass (6.129) (Table 6.4); variant 4", min = crate::params::POSITIVE;
        m_rr: f64 = 0.05, "kg",
            "Right spool mass (6.131) (Table 6.4); variant 4", min = crate::params::POSITIVE;
        k_rl: f64 = K_R, "N/m",
            "Left valve spring rate (6.129), (4.15) (Table 6.4); variant 4", min = crate::params::POSITIVE;
        k_rr: f64 = K_R, "N/m",
            "Right valve spring rate (6.131), (4.15) (Table 6.4); variant 4", min = crate::params::POSITIVE;
        c_rl: f64 = 9.7, "N.s/m",
            "Left spool viscous damping (6.129) (Table 6.4); variant 4", min = 0.0;
        c_rr: f64 = 9.7, "N.s/m",
            "Right spool viscous damping (6.131) (Table 6.4); variant 4", min = 0.0;
        V_r01l: f64 = 5e-5, "m3",
            "Equivalent pipe volume added to chamber I_l (6.99) (Table 6.4); variants 4, 5", min = 0.0;
        V_r02l: f64 = 5e-5, "m3",
            "Equivalent pipe volume added to chamber II_l (6.107) (Table 6.4); variants 4, 5", min = 0.0;
        V_r01r: f64 = 5e-5, "m3",
            "Equivalent pipe volume added to chamber I_r (6.100) (Table 6.4); variants 4, 5", min = 0.0;
        V_r02r: f64 = 5e-5, "m3",
            "Equivalent pipe volume added to chamber II_r (6.108) (Table 6.4); variants 4, 5", min = 0.0;
        l_1l: f64 = 0.25, "m",
            "Length of chamber I_l at the charge state (6.99) (Table 6.4); variants 4, 5", min = crate::params::POSITIVE;
        l_1r: f64 = 0.25, "m",
            "Length of chamber I_r at the charge state (6.100) (Table 6.4); variants 4, 5", min = crate::params::POSITIVE;
        l_2l: f64 = 0.25, "m",
            "Length of chamber II_l at the charge state (6.107) (Table 6.4); variants 4, 5", min = crate::params::POSITIVE;
        l_2r: f64 = 0.25, "m",
            "Length of chamber II_r at the charge state (6.108) (Table 6.4); variants 4, 5", min = crate::params::POSITIVE;
        R_r: f64 = PORT_R_R, "m",
            "Valve port arc radius (4.31)-(4.40) (Table 4.2; Table 6.4 gives none); variant 4", min = crate::params::POSITIVE;
        L_r: f64 = PORT_L_R, "m",
            "Distance between the port arc centres (4.35)-(4.40) (Table 4.2); variant 4", min = 0.0;
        nu: f64 = 1.0, "",
            "Tuning factor of the limiting pressure (3.37): p_23_0 = nu gamma (p_0 + p_at) alpha X_1 / V_0 (alpha = A_r, A_c independent)", min = crate::params::POSITIVE;
        X_1: f64 = 0.0125, "m",
            "Design amplitude of the tuning rule: equivalent vertical excitation (6.138) of X_1r = 0.025 m (section 6.7)", min = crate::params::POSITIVE;
        p_23_0_set: f64 = 0.0, "Pa",
            "Limiting pressure p_23_0 of both sides set directly when > 0; 0 uses the tuning rule (not a thesis quantity)", min = 0.0;
        conserve_mass: bool = false, "",
            "Variants 4, 5: liquid mass balance instead of the thesis's volume balance (6.115)-(6.122), which creates liquid at -(loop integral of V dp)/beta_e per dissipative cycle (slow ride-height drift); not a thesis option";
    }
}

crate::params! {
    /// Every parameter of the `HydroPneumaticSuspension` FMU, as the user gives it: the
    /// strut variant (default: variant 2, the interconnected struts of section 6.4) and the
    /// struts' parameters.
    pub struct HydroSuspensionParams {
        suspension_model: SuspensionModel = SuspensionModel::Interconnected, "",
            "Strut variant (ch. 6)";
    }
    nested {
        /// Both struts; Tables 6.1-6.4.
        struts: HydroParams = HydroParams::default(), "";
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
        if self.p_23_0_set != 0.0 {
            require_positive("p_23_0_set", self.p_23_0_set)?;
        }
        Ok(())
    }

    pub(super) fn sides(&self) -> [Side; 2] {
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
pub(super) struct Side {
    pub(super) name: char,
    pub(super) W: f64,
    pub(super) A_c: f64,
    pub(super) A_r: f64,
    pub(super) a_1: f64,
    pub(super) a_2: f64,
    pub(super) p_a: f64,
    pub(super) V_a: f64,
    pub(super) a_r: f64,
    pub(super) m_r: f64,
    pub(super) k_r: f64,
    pub(super) c_r: f64,
    pub(super) V_r01: f64,
    pub(super) V_r02: f64,
    pub(super) l_1: f64,
    pub(super) l_2: f64,
}

impl Side {
    /// Annulus area of chamber I.
    pub(super) fn A_annulus(&self) -> f64 {
        self.A_c - self.A_r
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use crate::params::ParamEnum;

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
                    p_23_0_set: -1.0,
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
        assert!(SuspensionModel::from_index(6).is_none());
        assert_eq!(SuspensionModel::TunableHigherOrder.index(), 4);
    }
}
