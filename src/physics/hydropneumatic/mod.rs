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
//! stiff (`beta_e / V` ~ 3e11 Pa/m^3); integrate them with an implicit method (`physics::stiff`).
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
//! 9. Regularizations (variants 4, 5 only): square-root law linear below [`P_LAM`]
//!    ([`regularized_orifice_flow`]); spool stops as a penalty spring [`K_STOP`] at
//!    `|y| = Y_0 +` [`S_STOP`]. The valve threshold itself needs none: `a_e` is C1 at `Y_0`.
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
    OrificeLaw, liquid_pressure_rate, polytropic_pressure_at_change, polytropic_volume,
    port_opening_area, regularized_orifice_flow, stop_contact_force,
};
use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

mod compliant;
mod driven;
mod incompressible;
mod laws;
mod params;
mod statics;
mod struts;
#[cfg(test)]
mod test_support;

use compliant::chamber_volumes;
pub use laws::*;
pub use params::*;
pub use statics::*;
pub use struts::*;

/// Upper Reynolds number of laminar pipe flow used for the check of (6.44).
pub const RE_LAMINAR_LIMIT: f64 = 2000.0;

crate::param_enum! {
    /// The five strut models, numbered as the FMU's `suspension_model` (1..5).
    pub enum SuspensionModel: "SuspensionModel", "Hydro-pneumatic strut variant of chapter 6" {
        /// 1: independent struts, chamber I vented (6.13)-(6.29).
        Independent = "independent", "Independent struts, chamber I vented (6.13)-(6.29)";
        /// 2: interconnected struts, incompressible fluid, laminar pipes (6.30)-(6.85).
        Interconnected = "interconnected",
            "Interconnected struts, incompressible fluid, laminar pipes (6.30)-(6.85)";
        /// 3: variant 2 with ideal limiting of the strut-to-accumulator drop `|p_23| <= p_23_0`.
        TunableIdeal = "tunable_ideal",
            "Tunable interconnected struts, ideal limiting of p_23 to p_23_0 (6.30)-(6.85) with (3.31)";
        /// 4: tunable interconnected, higher order: compliance, spools, valve flows (6.86)-(6.132).
        TunableHigherOrder = "tunable_higher_order",
            "Tunable interconnected struts of higher order: compliance, spools, valve flows (6.86)-(6.132)";
        /// 5: interconnected with fluid/mechanical compliance, no valves (variant 4 without spools).
        InterconnectedCompliant = "interconnected_compliant",
            "Interconnected struts with fluid and mechanical compliance, no valves (6.86)-(6.124)";
    }
}

impl SuspensionModel {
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
