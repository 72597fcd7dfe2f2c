//! Chapter-4 higher-order tunable pressure-limited damper of H. Su (1990): relief-valve spool
//! dynamics (4.6)-(4.9), piston-orifice, relief-valve and cylinder-orifice flows
//! (4.10)-(4.16), port opening area for the four spool regimes (4.31)-(4.40), fluid and
//! mechanical compliance of chambers I and II (4.17)-(4.26), (4.41), (4.42), gas chamber III
//! (4.27)-(4.30), (4.43), (4.44), and the forces (4.3)-(4.5).
//!
//! Geometry, static equilibrium (3.5)-(3.7), the gas law (3.19) and the (regularized) orifice
//! law come from the chapter-3 module [`super::damper`]; its conventions hold here too:
//! motions from static equilibrium, `z = x_upper - x_lower` extension positive, forces
//! DYNAMIC and positive in TENSION (`f` = thesis `f_ds`, (4.1): `m x'' + k z + f_ds = 0`),
//! pressures ABSOLUTE (`p_at` enters the static balance only).
//!
//! # States (7, not the thesis's 5 damper states)
//! `y = [p_1, p_2, V_cy, y_c, ydot_c, y_e, ydot_e]` (Pa, Pa, m^3, m, m/s, m, m/s).
//! The thesis writes the spool equations (4.6)-(4.9) for both spools, then assumes identical
//! valves and symmetric characteristics to reduce them to one coordinate, `y_c = -y_e = y`
//! (4.13); that needs the idle spool to move *backwards*, past its closed position, by the
//! same amount. We keep both spools, each on its own seat (`y = 0`, unpreloaded spring as in
//! the thesis: the overlap `Y_0` of (4.15) sets the opening pressure) with its own travel stop
//! `y_max`, and each with its own parameters (compression and extension valves may be tuned
//! differently). Consequences, all documented deviations from the thesis:
//! * the idle spool rests on its seat instead of moving to `-y`; the displaced volume is
//!   `a_rc y_c - a_re y_e` (thesis `2 a_r y`, (4.14), (4.20), (4.25)), about half the thesis's;
//! * with the seats and stops switched off (`k_stop = c_stop = 0`) and identical valves the
//!   model is the thesis's 5-state model exactly, `y_e = -y_c` (tested);
//! * each valve's port opens only for its own spool moving off the seat beyond `Y_0`:
//!   `a_e(y_c - Y_0c) + a_e(y_e - Y_0e)`, the thesis's `a_e(|y|, Y_0)`.
//!
//! # Regularizations (each with a physical scale, each smooth enough that results converge
//! as the tolerance tightens)
//! * Square-root orifice law (4.12), (4.14), (4.16): the laminar/turbulent series law of
//!   [`super::elements::OrificeLaw`] with jet velocity `u_t` (`DamperParams::u_t`; default
//!   from [`super::elements::laminar_transition_velocity`] with `Re_t = 10`,
//!   `nu_k = 2e-5 m^2/s` and the piston orifice of Table 4.1: 0.10 m/s, a pressure drop of
//!   `~rho u_t^2 = 8 Pa`). `u_t > 0` is required here: the pure law has an infinite slope at
//!   zero pressure drop, where this model sits at rest.
//! * Valve opening threshold: none needed. The port area (4.31) grows like `s^(3/2)` from
//!   the threshold `s = |y| - Y_0 = 0` and is C^1 across all four regimes (tested); the two
//!   branches of (4.14) coincide because `a_e = 0` for `|y| < Y_0`.
//! * Seat (`y = 0`) and travel stop (`y = y_max`): a stiff one-sided contact
//!   [`super::elements::stop_contact_force`], `k_stop = 1e6 N/m` (a penetration of 0.2 mm under the largest
//!   spool force of ~200 N, small against the port radius `R_r = 2.5 mm`; contact mode at
//!   670 Hz) with critical damping `c_stop = 2 sqrt(k_stop m_r)` that ramps in over the first
//!   micrometre of penetration, so that the contact force is continuous.
//!
//! # Compliance and initial state
//! The effective bulk moduli `beta_e1`, `beta_e2` (4.19), (4.24) are given directly (Table
//! 4.2). The chamber volumes (4.20), (4.25) are the instantaneous geometric volumes, with
//! (4.25) read as `V_2 = [(l - X_st) + z](A_p + A_r) + V_ro - 2 a_r y`
//! (`docs/thesis-readings.md#chamber-volumes`). The static
//! state has all pressures at `p_0`, `V_cy = 0` and the spools on their seats: an exact
//! equilibrium of the model for any bulk modulus. (The thesis reports a gas-spring force
//! "shifted up" by compressibility (Figs. 4.9-4.11), which implies an initial fluid state it
//! does not state; we do not reproduce that shift.)
//!
//! # Units
//! SI throughout; Tables 4.1 and 4.2 are already SI.
#![allow(non_snake_case)]

mod integrator;
mod model;
mod params;
mod quasi_static;
#[cfg(test)]
mod tests;
mod tunable;

pub use integrator::*;
pub use model::*;
pub use params::*;
pub use quasi_static::*;
pub use tunable::*;

/// Number of states of the model.
pub const N_STATES: usize = 7;
/// State index of `p_1` (Pa, absolute), chamber I.
pub const P_1: usize = 0;
/// State index of `p_2` (Pa, absolute), chamber II.
pub const P_2: usize = 1;
/// State index of `V_cy` (m^3), gas-volume change (4.29)-(4.30).
pub const V_CY: usize = 2;
/// State index of the compression-spool position `y_c` (m).
pub const Y_C: usize = 3;
/// State index of the compression-spool velocity `ydot_c` (m/s).
pub const YDOT_C: usize = 4;
/// State index of the extension-spool position `y_e` (m).
pub const Y_E: usize = 5;
/// State index of the extension-spool velocity `ydot_e` (m/s).
pub const YDOT_E: usize = 6;

/// Gas volume, as a fraction of `V_0`, below which chamber III counts as collapsed
/// (`p_3 > 630 p_0` for `gamma = 1.4`).
pub const GAS_COLLAPSE_FRACTION: f64 = 1e-2;
/// Default relative tolerance of [`HigherOrderDamper`] (FMI default experiment tolerance;
/// `fmi2SetupExperiment`'s tolerance replaces it when given), chosen with [`DEFAULT_METHOD`]
/// and [`ATOL_CAP`] from the work-precision study of `docs/stiff-integrator-choice.md` and the
/// chapter-4 studies: the cheapest setting measured whose errors stay within the 1e-3 rule with
/// a margin of 2.5 on the studies (Fig. 4.15, the acceleration transmissibility `T_a`, is the
/// binding one: 3.9e-4 at 3e-4, 1.5e-3 at 1e-3, 3.1e-3 at 1e-2) and of 2 on the benchmark runs.
pub const DEFAULT_RTOL: f64 = 3e-4;
/// Cap on the factor of the nominal scales in the absolute tolerance (`StiffOptions::atol_cap`):
/// pressures are resolved to at least 1e-4 of `p_12_0` (37 Pa for Table 4.2) at any `rtol`, which
/// the low-frequency transmissibility runs of Fig. 4.15 need (there the `p_12` amplitude is about
/// 240 Pa: at rtol 1e-2 without the cap its error was 37 %).
pub const ATOL_CAP: f64 = 1e-4;
/// Default tableau of [`HigherOrderDamper`] (see [`DEFAULT_RTOL`]).
pub const DEFAULT_METHOD: super::stiff::StiffMethod = super::stiff::StiffMethod::Rodas4;
