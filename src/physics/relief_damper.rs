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
//!   [`stop_contact_force`], `k_stop = 1e6 N/m` (a penetration of 0.2 mm under the largest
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

use super::damper::{self, DamperParams, StaticEquilibrium};
use super::elements::{self, jet_velocity, port_opening_area, stop_contact_force};
use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};
use super::stiff::{FixedStiffIntegrator, IntegratorState, StiffOptions, StiffStats, StiffSystem};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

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
/// Default relative tolerance of [`HigherOrderDamper`] (FMI default experiment tolerance).
pub const DEFAULT_RTOL: f64 = 1e-4;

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
    /// liquid (see [`ReliefDamperModel::evaluate`]). Not a thesis option.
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

/// The inputs over one communication interval, linear in time from `t_0` (FMI input
/// derivatives): `z(t) = z + z_der (t - t_0)`, `zdot(t) = zdot + zdot_der (t - t_0)`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DamperInputs {
    /// Start of the interval (s).
    pub t_0: f64,
    /// Relative displacement `z` at `t_0` (m), extension positive.
    pub z: f64,
    /// Its time derivative over the interval (m/s).
    pub z_der: f64,
    /// Relative velocity `zdot` at `t_0` (m/s).
    pub zdot: f64,
    /// Its time derivative over the interval (m/s^2).
    pub zdot_der: f64,
}

impl DamperInputs {
    /// `(z(t), zdot(t))`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let s = t - self.t_0;
        (self.z + self.z_der * s, self.zdot + self.zdot_der * s)
    }
}

/// Everything the higher-order damper publishes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReliefDamperOutputs {
    /// Total dynamic force `f = f_d + f_a` (N), tension positive, (4.1), (4.3).
    pub f: f64,
    /// Damping force `f_d = p_12 A_p + p_32 A_r` (N), (4.5).
    pub f_d: f64,
    /// Gas-spring force `f_a = -p_30 A_r` (N), (4.4), (4.44).
    pub f_a: f64,
    /// Chamber I pressure `p_1` (Pa, absolute).
    pub p_1: f64,
    /// Chamber II pressure `p_2` (Pa, absolute).
    pub p_2: f64,
    /// Gas pressure `p_3` (Pa, absolute), (4.43).
    pub p_3: f64,
    /// Pressure differential across the piston `p_12` (Pa).
    pub p_12: f64,
    /// Compression-spool position `y_c` (m).
    pub y_c: f64,
    /// Extension-spool position `y_e` (m).
    pub y_e: f64,
    /// Total open port area of both relief valves `a_e` (m^2), (4.31)-(4.40).
    pub a_e: f64,
}

/// The model as a stiff system: parameters, static equilibrium and the current inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct ReliefDamperModel {
    params: ReliefDamperParams,
    eq: StaticEquilibrium,
    inputs: DamperInputs,
    k: Derived,
}

/// Constants of the right-hand side, computed once per parameter set (each is written where
/// it is computed; the right-hand side and its Jacobian only read them).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Derived {
    /// Piston-orifice flow coefficient `n C_d1 a_1` (m^2), (4.12).
    K_or: f64,
    /// Cylinder-orifice flow coefficient `C_d2 a_2` (m^2), (4.16).
    K_cy: f64,
    /// Floor of the gas volume on trial states, `GAS_COLLAPSE_FRACTION^2 V_0` (m^3).
    V_3_floor: f64,
    /// Overlaps `Y_0` (4.15) of the compression and extension valves (m).
    Y_0: [f64; 2],
    /// `1 / m_r` of the compression and extension spools (1/kg).
    inv_m_r: [f64; 2],
    /// Stroke limits of `z` (m), [`damper::stroke_limits`].
    stroke: (f64, f64),
}

impl ReliefDamperModel {
    /// Validate the parameters and solve the static equilibrium (3.5)-(3.7).
    pub fn new(params: ReliefDamperParams) -> PResult<Self> {
        params.validate()?;
        let eq = damper::static_equilibrium(&params.damper)?;
        let (d, c, e) = (&params.damper, &params.compression, &params.extension);
        let k = Derived {
            K_or: d.n * d.C_d1 * d.a_1,
            K_cy: d.C_d2 * d.a_2,
            V_3_floor: GAS_COLLAPSE_FRACTION * GAS_COLLAPSE_FRACTION * eq.V_0,
            Y_0: [c.Y_0(), e.Y_0()],
            inv_m_r: [1.0 / c.m_r, 1.0 / e.m_r],
            stroke: damper::stroke_limits(d, &eq),
        };
        Ok(ReliefDamperModel {
            params,
            eq,
            inputs: DamperInputs::default(),
            k,
        })
    }

    /// Parameters.
    pub fn params(&self) -> &ReliefDamperParams {
        &self.params
    }

    /// Static equilibrium (3.5)-(3.7).
    pub fn equilibrium(&self) -> &StaticEquilibrium {
        &self.eq
    }

    /// Current inputs.
    pub fn inputs(&self) -> &DamperInputs {
        &self.inputs
    }

    /// Set the inputs of the next interval.
    pub fn set_inputs(&mut self, inputs: DamperInputs) -> PResult<()> {
        for (name, v) in [
            ("t_0", inputs.t_0),
            ("z", inputs.z),
            ("z_der", inputs.z_der),
            ("zdot", inputs.zdot),
            ("zdot_der", inputs.zdot_der),
        ] {
            require_finite(name, v)?;
        }
        self.inputs = inputs;
        Ok(())
    }

    /// The static equilibrium state: all pressures `p_0`, `V_cy = 0`, spools at rest on their
    /// seats.
    pub fn equilibrium_state(&self) -> [f64; N_STATES] {
        [self.eq.p_0, self.eq.p_0, 0.0, 0.0, 0.0, 0.0, 0.0]
    }

    /// Nominal magnitudes of the states (absolute tolerance = rtol x nominal): pressures
    /// `(p_12)_0`, gas volume `A_r X_1`, spool travel `R_r`, spool velocity `R_r omega_r`.
    pub fn nominal_scales(&self) -> Vec<f64> {
        let (d, c, e) = (
            &self.params.damper,
            &self.params.compression,
            &self.params.extension,
        );
        let p_nom = c.p_12_0.min(e.p_12_0);
        let v_c = c.R_r * (c.k_r / c.m_r).sqrt();
        let v_e = e.R_r * (e.k_r / e.m_r).sqrt();
        vec![
            p_nom,
            p_nom,
            d.A_r * d.X_1.abs().max(1e-3),
            c.R_r,
            v_c,
            e.R_r,
            v_e,
        ]
    }

    /// Chamber volumes `(V_1, V_2, V_3)` (m^3), (4.20), (4.25), (4.29).
    pub fn volumes(&self, y: &[f64], z: f64) -> (f64, f64, f64) {
        let (d, c) = (&self.params.damper, &self.params.compliance);
        let (a_rc, a_re) = self.displacing_areas();
        let V_1 = (self.eq.X_st - z) * d.A_p + c.V_ro + a_rc * y[Y_C] - a_re * y[Y_E];
        let V_2 =
            ((d.l - self.eq.X_st) + z) * (d.A_p + d.A_r) + c.V_ro - a_rc * y[Y_C] + a_re * y[Y_E];
        (V_1, V_2, self.eq.V_0 + y[V_CY])
    }

    /// `V_1`, `V_2` of [`Self::volumes`] floored at 1e-12 m^3 (trial states of the solver),
    /// each with its slope factor (1 above the floor, 0 on it).
    fn floored_volumes(&self, y: &[f64], z: f64) -> ((f64, f64), (f64, f64)) {
        const V_FLOOR: f64 = 1e-12;
        let (V_1, V_2, _) = self.volumes(y, z);
        let floor = |V: f64| (V.max(V_FLOOR), if V > V_FLOOR { 1.0 } else { 0.0 });
        (floor(V_1), floor(V_2))
    }

    fn displacing_areas(&self) -> (f64, f64) {
        if self.params.relief_valves_enabled {
            (self.params.compression.a_r, self.params.extension.a_r)
        } else {
            (0.0, 0.0)
        }
    }

    /// Port areas and slopes `((a_c, da_c/dy_c), (a_e, da_e/dy_e))`.
    fn port_areas(&self, y: &[f64]) -> ((f64, f64), (f64, f64)) {
        if !self.params.relief_valves_enabled {
            return ((0.0, 0.0), (0.0, 0.0));
        }
        let (c, e) = (&self.params.compression, &self.params.extension);
        (
            port_opening_area(y[Y_C] - self.k.Y_0[0], c.R_r, c.L_r),
            port_opening_area(y[Y_E] - self.k.Y_0[1], e.R_r, e.L_r),
        )
    }

    /// Right-hand side `dy` at inputs `(z, zdot)` and, if `jac` is given (column-major 7x7,
    /// zero-filled), its Jacobian. Implements (4.6)-(4.9) for both spools, (4.10)-(4.12),
    /// (4.14), (4.16), (4.17), (4.20)-(4.22), (4.25), (4.28)-(4.30), (4.41)-(4.43), with the
    /// regularizations of the module doc. Volumes are floored (1e-12 m^3, `V_3` at
    /// `GAS_COLLAPSE_FRACTION^2 V_0`) so the rhs stays finite on trial states of the solver;
    /// [`StiffSystem::check_state`] rejects such states.
    pub fn evaluate(
        &self,
        y: &[f64],
        z: f64,
        zdot: f64,
        dy: &mut [f64],
        mut jac: Option<&mut [f64]>,
    ) {
        let d = &self.params.damper;
        let comp = &self.params.compliance;
        let (vc, ve) = (&self.params.compression, &self.params.extension);
        let enabled = self.params.relief_valves_enabled;
        let (p_1, p_2, V_cy) = (y[P_1], y[P_2], y[V_CY]);
        let (y_c, ydot_c, y_e, ydot_e) = (y[Y_C], y[YDOT_C], y[Y_E], y[YDOT_E]);
        let p_12 = p_1 - p_2;

        // Gas chamber (4.29), (4.43).
        let V_3_floor = self.k.V_3_floor;
        let V_3_raw = self.eq.V_0 + V_cy;
        let V_3 = V_3_raw.max(V_3_floor);
        let (p_3, dp3_dV3) = elements::polytropic_pressure(self.eq.p_0, self.eq.V_0, V_3, d.gamma);
        let dp3_dVcy = if V_3_raw > V_3_floor { dp3_dV3 } else { 0.0 };
        let p_32 = p_3 - p_2;

        // Orifice flows (4.12), (4.16) and relief-valve flows (4.14).
        let (u_12, du_12) = jet_velocity(d.rho, p_12, d.u_t);
        let (u_32, du_32) = jet_velocity(d.rho, p_32, d.u_t);
        let (K_or, K_cy) = (self.k.K_or, self.k.K_cy);
        let ((a_c, da_c), (a_ee, da_ee)) = self.port_areas(y);
        let K_v = vc.C_dr * a_c + ve.C_dr * a_ee;
        let (Q_or, G_or) = (K_or * u_12, K_or * du_12);
        let (Q_v, G_v) = (K_v * u_12, K_v * du_12);
        let (dQv_dyc, dQv_dye) = (vc.C_dr * da_c * u_12, ve.C_dr * da_ee * u_12);
        let (Q_cy, G_cy) = (K_cy * u_32, K_cy * du_32);

        // Chambers I and II (4.20), (4.25); continuity (4.21), (4.26); pressures (4.41), (4.42).
        // The spool terms of Q_re (4.14) are -dV/dt of the spools' displaced volumes.
        let (a_rc, a_re) = self.displacing_areas();
        let ((V_1, dV1), (V_2, dV2)) = self.floored_volumes(y, z);
        // Mass balance (`conserve_mass`): with rho_i(p) = rho_0 e^{p / beta_ei}, a chamber's
        // liquid mass changes by rho_i (dV_i/dt + V_i dp_i/dt / beta_ei). The flows I <-> II
        // carry the density of chamber I and the flow III -> II that of the gas-side liquid,
        // held incompressible at the static pressure p_0; chamber II receives them scaled by
        // r_12 = rho_1 / rho_2 and r_32 = rho(p_0) / rho_2 (outflows leave at the chamber's own
        // density, unchanged). The factors differ from 1 by O(p / beta_e); the liquid mass
        // rho_1 V_1 + rho_2 V_2 - rho(p_0) V_cy is then conserved.
        let (r_12, r_32) = if comp.conserve_mass {
            (
                (p_1 / comp.beta_e1 - p_2 / comp.beta_e2).exp(),
                ((self.eq.p_0 - p_2) / comp.beta_e2).exp(),
            )
        } else {
            (1.0, 1.0)
        };
        let N_1 = d.A_p * zdot - Q_or - Q_v - a_rc * ydot_c + a_re * ydot_e;
        let N_2 = r_12 * (Q_or + Q_v) + r_32 * Q_cy - (d.A_p + d.A_r) * zdot + a_rc * ydot_c
            - a_re * ydot_e;
        let (b_1, b_2) = (comp.beta_e1 / V_1, comp.beta_e2 / V_2);
        dy[P_1] = b_1 * N_1;
        dy[P_2] = b_2 * N_2;
        dy[V_CY] = Q_cy; // (4.28), (4.30)

        // Spools (4.6)-(4.9) with seat and stop contacts.
        let spool = |v: &ValveParams, inv_m_r: f64, sign: f64, pos: f64, vel: f64| {
            let (f_seat, ds_d, ds_v) = stop_contact_force(-pos, -vel, v.k_stop, v.c_stop);
            let (f_stop, dt_d, dt_v) = stop_contact_force(pos - v.y_max, vel, v.k_stop, v.c_stop);
            let force = sign * v.a_r * p_12 - v.c_r * vel - v.k_r * pos + f_seat - f_stop;
            // d(force)/d(pos), d(force)/d(vel)
            (
                force * inv_m_r,
                (-v.k_r - ds_d - dt_d) * inv_m_r,
                (-v.c_r - ds_v - dt_v) * inv_m_r,
            )
        };
        let [inv_m_c, inv_m_e] = self.k.inv_m_r;
        let (acc_c, dacc_c_dy, dacc_c_dv) = spool(vc, inv_m_c, 1.0, y_c, ydot_c);
        let (acc_e, dacc_e_dy, dacc_e_dv) = spool(ve, inv_m_e, -1.0, y_e, ydot_e);
        if enabled {
            dy[Y_C] = ydot_c;
            dy[YDOT_C] = acc_c;
            dy[Y_E] = ydot_e;
            dy[YDOT_E] = acc_e;
        } else {
            dy[Y_C..=YDOT_E].fill(0.0);
        }

        if let Some(jac) = jac.as_deref_mut() {
            let mut set = |i: usize, j: usize, v: f64| jac[i + N_STATES * j] += v;
            let G = G_or + G_v;
            // Row p_1: b_1 N_1 with V_1(y_c, y_e).
            set(P_1, P_1, -b_1 * G);
            set(P_1, P_2, b_1 * G);
            set(P_1, Y_C, -b_1 * dQv_dyc - b_1 * N_1 / V_1 * a_rc * dV1);
            set(P_1, YDOT_C, -b_1 * a_rc);
            set(P_1, Y_E, -b_1 * dQv_dye + b_1 * N_1 / V_1 * a_re * dV1);
            set(P_1, YDOT_E, b_1 * a_re);
            // Row p_2, with the mass-balance factors (d r_12 / d p_1 = r_12 / beta_e1, ...).
            let (e_12, e_32) = if comp.conserve_mass {
                (r_12 * (Q_or + Q_v), r_32 * Q_cy)
            } else {
                (0.0, 0.0)
            };
            set(P_2, P_1, b_2 * (r_12 * G + e_12 / comp.beta_e1));
            set(
                P_2,
                P_2,
                -b_2 * (r_12 * G + r_32 * G_cy + (e_12 + e_32) / comp.beta_e2),
            );
            set(P_2, V_CY, b_2 * r_32 * G_cy * dp3_dVcy);
            set(
                P_2,
                Y_C,
                b_2 * r_12 * dQv_dyc + b_2 * N_2 / V_2 * a_rc * dV2,
            );
            set(P_2, YDOT_C, b_2 * a_rc);
            set(
                P_2,
                Y_E,
                b_2 * r_12 * dQv_dye - b_2 * N_2 / V_2 * a_re * dV2,
            );
            set(P_2, YDOT_E, -b_2 * a_re);
            // Row V_cy.
            set(V_CY, P_2, -G_cy);
            set(V_CY, V_CY, G_cy * dp3_dVcy);
            if enabled {
                set(Y_C, YDOT_C, 1.0);
                set(YDOT_C, P_1, vc.a_r * inv_m_c);
                set(YDOT_C, P_2, -vc.a_r * inv_m_c);
                set(YDOT_C, Y_C, dacc_c_dy);
                set(YDOT_C, YDOT_C, dacc_c_dv);
                set(Y_E, YDOT_E, 1.0);
                set(YDOT_E, P_1, -ve.a_r * inv_m_e);
                set(YDOT_E, P_2, ve.a_r * inv_m_e);
                set(YDOT_E, Y_E, dacc_e_dy);
                set(YDOT_E, YDOT_E, dacc_e_dv);
            }
        }
    }

    /// Right-hand side at time `t` with explicit inputs (see [`Self::evaluate`]).
    pub fn rhs_at(&self, y: &[f64], z: f64, zdot: f64) -> [f64; N_STATES] {
        let mut dy = [0.0; N_STATES];
        self.evaluate(y, z, zdot, &mut dy, None);
        dy
    }

    /// Jacobian (column-major) at explicit inputs (see [`Self::evaluate`]).
    pub fn jacobian_at(&self, y: &[f64], z: f64, zdot: f64) -> [f64; N_STATES * N_STATES] {
        let mut dy = [0.0; N_STATES];
        let mut jac = [0.0; N_STATES * N_STATES];
        self.evaluate(y, z, zdot, &mut dy, Some(&mut jac));
        jac
    }

    /// Outputs at state `y`: forces (4.3)-(4.5), (4.44), pressures, spool positions and the
    /// open port area. They depend on the state only (no direct feedthrough of `z`, `zdot`).
    pub fn outputs(&self, y: &[f64]) -> ReliefDamperOutputs {
        let d = &self.params.damper;
        let V_3 = (self.eq.V_0 + y[V_CY]).max(self.k.V_3_floor);
        let (p_3, _) = elements::polytropic_pressure(self.eq.p_0, self.eq.V_0, V_3, d.gamma);
        let p_12 = y[P_1] - y[P_2];
        let p_32 = p_3 - y[P_2];
        let f_d = p_12 * d.A_p + p_32 * d.A_r; // (4.5)
        let f_a = (self.eq.p_0 - p_3) * d.A_r; // (4.4) with (4.44): -p_30 A_r
        let ((a_c, _), (a_ee, _)) = self.port_areas(y);
        ReliefDamperOutputs {
            f: f_d + f_a,
            f_d,
            f_a,
            p_1: y[P_1],
            p_2: y[P_2],
            p_3,
            p_12,
            y_c: y[Y_C],
            y_e: y[Y_E],
            a_e: a_c + a_ee,
        }
    }
}

/// The states the structured solve of the iteration matrix keeps dense: the chamber
/// pressures and the gas volume. The Jacobian couples each spool `{y, ydot}`
/// ([`ARROWHEAD_SPOOLS`]) to them both ways ((4.6)-(4.9) through `p_12`, (4.21), (4.26)
/// through the displaced volumes and the port flow) but never one spool to the other: `W`
/// is a block arrowhead, two 2x2 blocks around a 3x3 core.
const ARROWHEAD_CORE: [usize; 3] = [P_1, P_2, V_CY];
/// The two spool blocks of the structured solve (see [`ARROWHEAD_CORE`]).
const ARROWHEAD_SPOOLS: [[usize; 2]; 2] = [[Y_C, YDOT_C], [Y_E, YDOT_E]];

fn describe(y: &[f64]) -> String {
    format!(
        "p_1 = {:.6e} Pa, p_2 = {:.6e} Pa, V_cy = {:.6e} m^3, y_c = {:.6e} m, ydot_c = {:.6e} m/s, y_e = {:.6e} m, ydot_e = {:.6e} m/s",
        y[P_1], y[P_2], y[V_CY], y[Y_C], y[YDOT_C], y[Y_E], y[YDOT_E]
    )
}

impl StiffSystem for ReliefDamperModel {
    fn n_states(&self) -> usize {
        N_STATES
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (z, zdot) = self.inputs.at(t);
        self.evaluate(y, z, zdot, dy, None);
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        let (z, zdot) = self.inputs.at(t);
        let mut dy = [0.0; N_STATES];
        self.evaluate(y, z, zdot, &mut dy, Some(jac));
    }
    /// One [`Self::evaluate`] for both: the Jacobian shares every term of the right-hand side.
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        let (z, zdot) = self.inputs.at(t);
        jac.fill(0.0);
        self.evaluate(y, z, zdot, dy, Some(jac));
    }
    /// Block elimination on the structure of `W = g I - J` (see [`ARROWHEAD_CORE`]): each
    /// spool's 2x2 block is inverted and eliminated into the 3x3 core `{p_1, p_2, V_cy}`
    /// (a Schur complement), whose inverse comes from nalgebra (cofactors). Measured: 0.47 k
    /// instructions per factorization and 0.11 k per solve, against 1.5 k and 0.26 k for
    /// nalgebra's dense 7x7 LU (callgrind, module doc of `physics::stiff`).
    fn factor_structured(&self, g: f64, jac: &[f64], factor: &mut [f64]) -> Option<bool> {
        // Fixed sizes: no bounds checks in the loops below.
        let (Ok(jac), Ok(factor)) = (
            <&[f64; N_STATES * N_STATES]>::try_from(jac),
            <&mut [f64; N_STATES * N_STATES]>::try_from(factor),
        ) else {
            return None;
        };
        let J = |i: usize, j: usize| jac[i + N_STATES * j];
        let mut core = Matrix3::from_fn(|r, c| {
            (if r == c { g } else { 0.0 }) - J(ARROWHEAD_CORE[r], ARROWHEAD_CORE[c])
        });
        for (k, s) in ARROWHEAD_SPOOLS.iter().enumerate() {
            let f = &mut factor[16 * k..16 * (k + 1)];
            // S = g I - J[s, s] (2x2): det > 0 for the spool's damped oscillator.
            let (a, b) = (g - J(s[0], s[0]), -J(s[0], s[1]));
            let (c, d) = (-J(s[1], s[0]), g - J(s[1], s[1]));
            let det = a * d - b * c;
            if !(det.is_finite() && det != 0.0) {
                return Some(false);
            }
            let r = 1.0 / det;
            let inv = [d * r, -b * r, -c * r, a * r];
            f[..4].copy_from_slice(&inv);
            for (col, &q) in ARROWHEAD_CORE.iter().enumerate() {
                // S^-1 W[s, core] (2x3, row-major at 4..10) and W[core, s] (3x2 at 10..16).
                let (w0, w1) = (-J(s[0], q), -J(s[1], q));
                f[4 + col] = inv[0] * w0 + inv[1] * w1;
                f[7 + col] = inv[2] * w0 + inv[3] * w1;
                f[10 + 2 * col] = -J(q, s[0]);
                f[11 + 2 * col] = -J(q, s[1]);
            }
            for r in 0..3 {
                for c in 0..3 {
                    core[(r, c)] -= f[10 + 2 * r] * f[4 + c] + f[11 + 2 * r] * f[7 + c];
                }
            }
        }
        match core.try_inverse() {
            Some(inv) if inv.iter().all(|v| v.is_finite()) => {
                factor[32..41].copy_from_slice(inv.as_slice());
                Some(true)
            }
            _ => Some(false),
        }
    }
    /// The solve of [`Self::factor_structured`]: spools eliminated, core solved, spools
    /// back-substituted.
    fn solve_structured(&self, factor: &[f64], b: &mut [f64]) -> bool {
        let (Ok(factor), Ok(b)) = (
            <&[f64; N_STATES * N_STATES]>::try_from(factor),
            <&mut [f64; N_STATES]>::try_from(b),
        ) else {
            return false;
        };
        let mut r = ARROWHEAD_CORE.map(|q| b[q]);
        let mut t = [[0.0; 2]; 2];
        for (k, s) in ARROWHEAD_SPOOLS.iter().enumerate() {
            let f = &factor[16 * k..16 * (k + 1)];
            let (b0, b1) = (b[s[0]], b[s[1]]);
            t[k] = [f[0] * b0 + f[1] * b1, f[2] * b0 + f[3] * b1];
            for (i, ri) in r.iter_mut().enumerate() {
                *ri -= f[10 + 2 * i] * t[k][0] + f[11 + 2 * i] * t[k][1];
            }
        }
        let ci = &factor[32..41]; // column-major
        let x: [f64; 3] =
            std::array::from_fn(|i| ci[i] * r[0] + ci[3 + i] * r[1] + ci[6 + i] * r[2]);
        for (&q, &v) in ARROWHEAD_CORE.iter().zip(&x) {
            b[q] = v;
        }
        for (k, s) in ARROWHEAD_SPOOLS.iter().enumerate() {
            let f = &factor[16 * k..16 * (k + 1)];
            b[s[0]] = t[k][0] - (f[4] * x[0] + f[5] * x[1] + f[6] * x[2]);
            b[s[1]] = t[k][1] - (f[7] * x[0] + f[8] * x[1] + f[9] * x[2]);
        }
        true
    }
    /// Analytic, from `f` (no right-hand side): the inputs enter (4.21), (4.26) through the
    /// chamber volumes (4.20), (4.25) (`dV_1/dz = -A_p`, `dV_2/dz = A_p + A_r`) and the
    /// swept flows `A_p zdot`, `(A_p + A_r) zdot`, so with `f_1 = b_1 N_1`, `b_1 = beta_e1 / V_1`:
    /// `d f_1/dt = f_1 A_p / V_1 dz/dt + b_1 A_p dzdot/dt`, and for chamber II
    /// `d f_2/dt = -f_2 (A_p + A_r) / V_2 dz/dt - b_2 (A_p + A_r) dzdot/dt`. Zero with the
    /// inputs held.
    fn time_derivative(&self, t: f64, y: &[f64], f: &[f64], dfdt: &mut [f64]) -> u64 {
        dfdt.fill(0.0);
        let u = &self.inputs;
        if u.z_der == 0.0 && u.zdot_der == 0.0 {
            return 0;
        }
        let (d, c) = (&self.params.damper, &self.params.compliance);
        let ((V_1, dV1), (V_2, dV2)) = self.floored_volumes(y, u.at(t).0);
        let A_2 = d.A_p + d.A_r;
        dfdt[P_1] = f[P_1] * d.A_p / V_1 * dV1 * u.z_der + c.beta_e1 / V_1 * d.A_p * u.zdot_der;
        dfdt[P_2] = -f[P_2] * A_2 / V_2 * dV2 * u.z_der - c.beta_e2 / V_2 * A_2 * u.zdot_der;
        0
    }
    /// Rejects a collapsed gas volume (`V_3 < GAS_COLLAPSE_FRACTION V_0`), an exceeded
    /// stroke (`z` outside `(X_st - l, X_st)`, (4.20), (4.25)) and non-finite states.
    fn check_state(&self, t: f64, y: &[f64]) -> PResult<()> {
        let (z, _) = self.inputs.at(t);
        let (V_1, V_2, V_3) = self.volumes(y, z);
        if y.iter().any(|v| !v.is_finite()) {
            return Err(PhysicsError(format!(
                "t = {t} s: non-finite state ({})",
                describe(y)
            )));
        }
        if V_3 < GAS_COLLAPSE_FRACTION * self.eq.V_0 {
            return Err(PhysicsError(format!(
                "t = {t} s: gas volume collapsed: V_3 = V_0 + V_cy = {:.6e} m^3 < {GAS_COLLAPSE_FRACTION} V_0 = {:.6e} m^3 (z = {z} m; {})",
                V_3,
                GAS_COLLAPSE_FRACTION * self.eq.V_0,
                describe(y)
            )));
        }
        let (z_min, z_max) = self.k.stroke;
        if !(z > z_min && z < z_max) || V_1 <= 0.0 || V_2 <= 0.0 {
            return Err(PhysicsError(format!(
                "t = {t} s: stroke exceeded: z = {z} m outside ({z_min}, {z_max}) or a chamber volume V_1 = {V_1:.6e}, V_2 = {V_2:.6e} m^3 <= 0 ({})",
                describe(y)
            )));
        }
        Ok(())
    }
}

/// Saved state of a [`HigherOrderDamper`] (serializable, restores bit-exactly).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HigherOrderDamperState {
    /// Integrator state (time, states, step size, start derivative).
    pub integrator: IntegratorState,
    /// Inputs of the last interval.
    pub inputs: DamperInputs,
}

/// The higher-order damper with its stiff integrator, advanced by communication steps.
#[derive(Clone)]
pub struct HigherOrderDamper {
    integrator: FixedStiffIntegrator<ReliefDamperModel, N_STATES>,
}

impl HigherOrderDamper {
    /// At static equilibrium at time `t_0`, integrated with relative tolerance `rtol`.
    pub fn new(params: ReliefDamperParams, t_0: f64, rtol: f64) -> PResult<Self> {
        let model = ReliefDamperModel::new(params)?;
        let y_0 = model.equilibrium_state();
        let options = StiffOptions::new(rtol, model.nominal_scales());
        let mut integrator = FixedStiffIntegrator::new(model, t_0, &y_0, options)?;
        integrator.system_mut().set_inputs(DamperInputs {
            t_0,
            ..Default::default()
        })?;
        Ok(HigherOrderDamper { integrator })
    }

    /// Advance from `t` (must be the current time) by `h`, with `z(t') = z_0 + z_der (t'-t)`
    /// and `zdot(t') = zdot_0 + zdot_der (t'-t)` over the step. Transactional: on error the
    /// damper is unchanged (same state, same inputs), so the caller can continue or retry.
    pub fn advance(
        &mut self,
        t: f64,
        h: f64,
        z_0: f64,
        z_der: f64,
        zdot_0: f64,
        zdot_der: f64,
    ) -> PResult<()> {
        let now = self.integrator.t();
        // A master computes communication points as t_0 + k h, the integrator sums its
        // intervals: the two differ by rounding (~1e-11 s after 1e5 steps). Within 1e-9
        // (the FMI layer's tolerance for currentCommunicationPoint) the integrator adopts
        // the master's time; beyond, the call is an error.
        if !((t - now).abs() <= 1e-9 * now.abs().max(h.abs()).max(1.0)) {
            return Err(PhysicsError(format!(
                "t = {t} s: the damper is at t = {now} s"
            )));
        }
        let clock = now;
        self.integrator.sync_time(t);
        let now = t;
        require_positive("h (communication step)", h)?;
        let before = *self.integrator.system().inputs();
        self.integrator.system_mut().set_inputs(DamperInputs {
            t_0: now,
            z: z_0,
            z_der,
            zdot: zdot_0,
            zdot_der,
        })?;
        let result = self
            .integrator
            .system()
            .check_state(now, self.integrator.y())
            .and_then(|()| self.integrator.advance(now + h));
        if result.is_err() {
            // Transactional: the integrator keeps its state on error; put the inputs and
            // the clock back.
            self.integrator.system_mut().inputs = before;
            self.integrator.sync_time(clock);
        }
        result
    }

    /// Relative tolerance of the integrator.
    pub fn rtol(&self) -> f64 {
        self.integrator.options().rtol
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> ReliefDamperOutputs {
        self.integrator.system().outputs(self.integrator.y())
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.integrator.t()
    }

    /// Current state vector (see the state indices).
    pub fn y(&self) -> &[f64] {
        self.integrator.y()
    }

    /// The model (parameters, equilibrium, inputs).
    pub fn model(&self) -> &ReliefDamperModel {
        self.integrator.system()
    }

    /// Accepted internal steps so far.
    pub fn n_steps(&self) -> u64 {
        self.integrator.stats().steps
    }

    /// Work counts of the integrator so far (steps, right-hand sides, Jacobians, LUs).
    pub fn stats(&self) -> StiffStats {
        self.integrator.stats()
    }

    /// Snapshot for FMI get/set FMU state.
    pub fn save(&self) -> HigherOrderDamperState {
        HigherOrderDamperState {
            integrator: self.integrator.state(),
            inputs: *self.integrator.system().inputs(),
        }
    }

    /// Restore a snapshot from [`Self::save`] (same parameters).
    pub fn restore(&mut self, state: &HigherOrderDamperState) -> PResult<()> {
        self.integrator.system_mut().set_inputs(state.inputs)?;
        self.integrator.set_state(&state.integrator)
    }
}

/// Quasi-static relief-valve damper: incompressible fluid, massless spool in equilibrium
/// `y = a_r p_12 / k_r` (4.6) and (4.15) with `ydot = 0`, continuity of chamber I (4.21):
/// `A_p zdot = Q_or(p_12) + C_dr a_e(y - Y_0) u(p_12)`, solved for `p_12` by bisection: the
/// limit variant 5 approaches as the fluid stiffens and the spools get lighter (the ideal
/// limiter (3.31) plus the droop `k_r s / a_r`), for `zdot >= 0`.
pub fn quasi_static_p_12(d: &DamperParams, v: &ValveParams, zdot: f64) -> f64 {
    let residual = |p: f64| {
        let (u, _) = jet_velocity(d.rho, p, d.u_t);
        let (a_e, _) = port_opening_area(v.a_r * p / v.k_r - v.Y_0(), v.R_r, v.L_r);
        d.A_p * zdot - (d.n * d.C_d1 * d.a_1 + v.C_dr * a_e) * u
    };
    let (mut lo, mut hi) = (0.0, 1e8);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::stiff::finite_difference_jacobian;
    use std::f64::consts::PI;

    fn model(params: ReliefDamperParams) -> ReliefDamperModel {
        ReliefDamperModel::new(params).unwrap()
    }

    #[test]
    fn static_equilibrium_is_a_rest_point_with_zero_force() {
        let m = model(ReliefDamperParams::default());
        let y = m.equilibrium_state();
        let dy = m.rhs_at(&y, 0.0, 0.0);
        assert!(dy.iter().all(|v| *v == 0.0), "{dy:?}");
        let o = m.outputs(&y);
        assert_eq!((o.f, o.f_d, o.f_a, o.a_e), (0.0, 0.0, 0.0, 0.0));
        // Table 4.1 equilibrium: m g = k X_st + (p_0 - p_at) A_r (3.5).
        let (d, eq) = (&m.params().damper, m.equilibrium());
        assert!((d.m * d.g - d.k * eq.X_st - (eq.p_0 - d.p_at) * d.A_r).abs() < 1e-6);
        // Preset pressure (3.37) for Table 4.1: 3.72e5 Pa; overlap (4.15) 37 mm.
        let v = &m.params().compression;
        assert!((v.p_12_0 - 3.716e5).abs() < 1e3, "{}", v.p_12_0);
        assert!((v.Y_0() - 0.03716).abs() < 1e-4);
    }

    fn check_jacobian(m: &ReliefDamperModel, y: &[f64], label: &str, rel_step: f64) {
        let mut m = m.clone();
        m.set_inputs(DamperInputs {
            t_0: 0.0,
            z: 0.02,
            z_der: 0.0,
            zdot: -0.4,
            zdot_der: 0.0,
        })
        .unwrap();
        let mut jac = vec![0.0; N_STATES * N_STATES];
        m.jacobian(0.0, y, &mut jac);
        let scale = [1e3, 1e3, 1e-9, 1e-6, 1e-4, 1e-6, 1e-4];
        let fd = finite_difference_jacobian(&m, 0.0, y, &scale, rel_step);
        for i in 0..N_STATES {
            let row_max = (0..N_STATES)
                .map(|j| fd[i + N_STATES * j].abs() * scale[j].max(y[j].abs()))
                .fold(0.0, f64::max);
            for j in 0..N_STATES {
                let (a, b) = (jac[i + N_STATES * j], fd[i + N_STATES * j]);
                let tol = 1e-5 * row_max / scale[j].max(y[j].abs()) + 1e-6 * b.abs();
                assert!(
                    (a - b).abs() <= tol,
                    "{label}: J[{i}][{j}] analytic {a:e} vs fd {b:e}"
                );
            }
        }
    }

    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let m = model(ReliefDamperParams::default());
        let (p0, Y0) = (m.equilibrium().p_0, m.params().compression.Y_0());
        // Compression valve open in regime A, extension spool pressed on its seat.
        check_jacobian(
            &m,
            &[p0 + 4.2e5, p0 - 1e4, 2e-6, Y0 + 0.001, 0.3, -1.7e-4, -0.01],
            "open A, seat",
            1e-7,
        );
        // Compression valve in regime B, extension spool off its seat (lagging).
        check_jacobian(
            &m,
            &[p0 + 3e5, p0 + 2e4, -3e-6, Y0 + 0.01, -0.5, 0.002, 0.1],
            "open B",
            1e-7,
        );
        // Regime C and the travel stop.
        check_jacobian(
            &m,
            &[p0 + 6e5, p0, 1e-6, Y0 + 0.021, 0.2, -1e-4, 0.0],
            "open C",
            1e-7,
        );
        check_jacobian(
            &m,
            &[p0 + 7e5, p0, 1e-6, 0.07 + 3e-5, 0.05, -1e-4, 0.0],
            "stop",
            1e-7,
        );
        // Small pressure differences (laminar part of the orifice law).
        check_jacobian(
            &m,
            &[p0 + 3.0, p0 - 2.0, 0.0, 1e-6, 1e-3, 2e-7, 0.0],
            "laminar",
            1e-10,
        );
        let mut p = ReliefDamperParams::default();
        p.relief_valves_enabled = false;
        check_jacobian(
            &model(p.clone()),
            &[p0 + 2e6, p0 - 1e5, 1e-5, 0.0, 0.0, 0.0, 0.0],
            "variant 6",
            1e-7,
        );
        // The mass balance, with different bulk moduli in the two chambers.
        p.compliance.conserve_mass = true;
        p.compliance.beta_e2 = 2e8;
        check_jacobian(
            &model(p.clone()),
            &[p0 + 2e6, p0 - 1e5, 1e-5, 0.0, 0.0, 0.0, 0.0],
            "variant 6, mass balance",
            1e-7,
        );
        p.relief_valves_enabled = true;
        check_jacobian(
            &model(p),
            &[p0 + 3e5, p0 + 2e4, -3e-6, Y0 + 0.01, -0.5, 0.002, 0.1],
            "open B, mass balance",
            1e-7,
        );
    }

    /// The thesis's volume balances (4.21), (4.26) create liquid every dissipative cycle:
    /// under a sustained 5 omega_n input of 0.03 m (Table 4.1, variant 6) the mean gas force
    /// drifts from 37 to 442 N over 40 cycles and the liquid mass falls by 36 % (it made the
    /// ch. 4 sweeps above 1.5 omega_n unsettled). With `conserve_mass` the liquid mass `rho_1 V_1 + rho_2 V_2 - rho(p_0) V_cy`
    /// stays constant and the mean gas force with it.
    #[test]
    fn mass_balance_stops_the_drift_of_the_compliant_damper() {
        let mean_f_a = |conserve_mass: bool| -> (f64, f64, f64) {
            let mut p = ReliefDamperParams::default();
            p.relief_valves_enabled = false;
            p.compliance.conserve_mass = conserve_mass;
            let m = model(p.clone());
            let (p_0, beta_1, beta_2) = (m.equilibrium().p_0, 6.9e8, 6.9e8);
            let mass = |d: &HigherOrderDamper, z: f64| {
                let y = d.y();
                let (V_1, V_2, _) = d.model().volumes(y, z);
                (y[P_1] / beta_1).exp() * V_1 + (y[P_2] / beta_2).exp() * V_2
                    - (p_0 / beta_2).exp() * y[V_CY]
            };
            let mut d = HigherOrderDamper::new(p, 0.0, 1e-6).unwrap();
            let (Z, w, n) = (0.03, 5.0 * (18730.0f64 / 365.0).sqrt(), 100);
            let dt = 2.0 * PI / w / n as f64;
            let mut cycle_means = Vec::new();
            let m_start = mass(&d, 0.0);
            for c in 0..40 {
                let mut s = 0.0;
                for k in 0..n {
                    let t = (c * n + k) as f64 * dt;
                    let (sn, cs) = (w * t).sin_cos();
                    d.advance(t, dt, Z * sn, Z * w * cs, Z * w * cs, -Z * w * w * sn)
                        .unwrap();
                    s += d.outputs().f_a;
                }
                cycle_means.push(s / n as f64);
            }
            let m_end = mass(&d, 0.0);
            (cycle_means[1], cycle_means[39], (m_end - m_start) / m_start)
        };
        let (thesis_2, thesis_40, dm_thesis) = mean_f_a(false);
        let (mass_2, mass_40, dm) = mean_f_a(true);
        eprintln!(
            "mean f_a, cycle 2 -> 40: {thesis_2:.2} -> {thesis_40:.2} N (volume balance), {mass_2:.2} -> {mass_40:.2} N (mass balance); relative mass change {dm_thesis:.3e} / {dm:.3e}"
        );
        assert!(
            (thesis_40 - thesis_2).abs() > 50.0,
            "volume balance: mean f_a {thesis_2} -> {thesis_40} N (expected a drift)"
        );
        assert!(
            (mass_40 - mass_2).abs() < 0.02 * (thesis_40 - thesis_2).abs(),
            "mass balance: mean f_a {mass_2} -> {mass_40} N against {thesis_2} -> {thesis_40} N"
        );
        // The integrator conserves linear invariants only: the mass, nonlinear in p, moves
        // at the level of its tolerance, 1e-4 of what the volume balance loses.
        assert!(
            dm.abs() < 1e-4 * dm_thesis.abs(),
            "relative mass change {dm:e} against {dm_thesis:e}"
        );
    }

    /// Run `z = Z sin(w t)` with communication step `dt` for `cycles`; return the force
    /// history of the last cycle as (z, zdot, outputs) samples.
    fn run_harmonic(
        params: ReliefDamperParams,
        Z: f64,
        w: f64,
        cycles: usize,
        steps_per_cycle: usize,
        rtol: f64,
    ) -> Vec<(f64, f64, ReliefDamperOutputs)> {
        let mut dmp = HigherOrderDamper::new(params, 0.0, rtol).unwrap();
        let dt = 2.0 * PI / w / steps_per_cycle as f64;
        let mut last = Vec::new();
        for k in 0..cycles * steps_per_cycle {
            let t = k as f64 * dt;
            let (s, c) = (w * t).sin_cos();
            dmp.advance(t, dt, Z * s, Z * w * c, Z * w * c, -Z * w * w * s)
                .unwrap();
            if k >= (cycles - 1) * steps_per_cycle {
                let t1 = t + dt;
                last.push((Z * (w * t1).sin(), Z * w * (w * t1).cos(), dmp.outputs()));
            }
        }
        last
    }

    fn omega_n() -> f64 {
        let d = table_4_1_damper();
        (d.k / d.m).sqrt()
    }

    /// Energy dissipated in one cycle, E = closed integral of f dz (trapezoidal in time).
    fn energy_per_cycle(
        samples: &[(f64, f64, ReliefDamperOutputs)],
        force: impl Fn(&ReliefDamperOutputs) -> f64,
    ) -> f64 {
        let n = samples.len();
        (0..n)
            .map(|i| {
                let (a, b) = (&samples[i], &samples[(i + 1) % n]);
                0.5 * (force(&a.2) + force(&b.2)) * (b.0 - a.0)
            })
            .sum()
    }

    #[test]
    fn stiff_fluid_and_fast_valves_approach_the_pressure_limited_damper() {
        // omega/omega_n = 2 (Figs. 4.3-4.4), Z = X_1. As beta_e grows and the spool mass
        // shrinks, the peak p_12 approaches the quasi-static valve characteristic at the peak
        // velocity. (The ideal limiter (3.31) holds p_12 at (p_12)_0 = 3.72e5 Pa exactly; a real
        // valve needs the extra k_r s / a_r to open the port by s: the "droop" that makes the
        // higher-order force "considerably larger" than the ideal one, section 4.3.)
        let w = 2.0 * omega_n();
        let d = table_4_1_damper();
        let v = ValveParams::default();
        let p_qs = quasi_static_p_12(&d, &v, d.X_1 * w);
        assert!(
            p_qs > v.p_12_0 && p_qs < 1.6 * v.p_12_0,
            "droop {p_qs} vs preset {}",
            v.p_12_0
        );
        let mut errs = Vec::new();
        for (beta_factor, mass_factor) in [(1.0, 1.0), (10.0, 0.1)] {
            let mut p = ReliefDamperParams::default();
            p.compliance.beta_e1 *= beta_factor;
            p.compliance.beta_e2 *= beta_factor;
            for v in [&mut p.compression, &mut p.extension] {
                v.m_r *= mass_factor;
                v.c_r *= mass_factor.sqrt(); // keep the spool damping ratio
                v.c_stop = 2.0 * (v.k_stop * v.m_r).sqrt();
            }
            let s = run_harmonic(p, d.X_1, w, 2, 400, 1e-5);
            let peak = s.iter().map(|x| x.2.p_12).fold(0.0, f64::max);
            errs.push((peak - p_qs).abs() / p_qs);
        }
        // Measured: 2.5e-2 for Tables 4.1/4.2 (spool overshoot), 2.1e-5 for beta_e x 10 and
        // m_r / 10 (tolerance floor; 3.6e-5 for x 100, / 100).
        assert!(errs[1] < errs[0] / 20.0, "approach: {errs:?}");
        assert!(
            errs[0] < 0.05 && errs[1] < 2e-3,
            "{errs:?} (quasi-static peak {p_qs} Pa)"
        );
    }

    #[test]
    fn closed_valves_with_stiff_fluid_approach_the_fixed_orifice_damper() {
        let w = 0.5 * omega_n();
        let d = table_4_1_damper();
        let eq = damper::static_equilibrium(&d).unwrap();
        let mut p = ReliefDamperParams::default();
        p.relief_valves_enabled = false;
        p.compliance.beta_e1 *= 100.0;
        p.compliance.beta_e2 *= 100.0;
        let s = run_harmonic(p, d.X_1, w, 2, 200, 1e-5);
        let mut worst: f64 = 0.0;
        let scale = s.iter().map(|x| x.2.f.abs()).fold(0.0, f64::max);
        for (z, zdot, o) in &s {
            let ideal = damper::fixed_orifice(*z, *zdot, &d, &eq).unwrap();
            worst = worst.max((o.f - ideal.f).abs() / scale);
        }
        // Measured: 0.10 % of the 2.6 kN peak.
        assert!(worst < 0.01, "max deviation {worst} of peak {scale} N");
    }

    #[test]
    fn energy_per_cycle_falls_with_bulk_modulus_at_high_frequency() {
        // Fig. 4.8 trend, omega/omega_n = 5, beta_e vs beta_e/16; relative motion ~ -x_1.
        let w = 5.0 * omega_n();
        let run = |div: f64| {
            let mut p = ReliefDamperParams::default();
            p.compliance.beta_e1 /= div;
            p.compliance.beta_e2 /= div;
            let s = run_harmonic(p, 0.05, w, 2, 200, 1e-5);
            energy_per_cycle(&s, |o| o.f)
        };
        // Measured: 530 J at beta_e = 6.9e8 Pa, 393 J at beta_e/16 (-26 %).
        let (e_1, e_16) = (run(1.0), run(16.0));
        assert!(e_1 > 0.0 && e_16 > 0.0, "{e_1} {e_16}");
        assert!(e_16 < e_1, "E(beta_e) = {e_1} J, E(beta_e/16) = {e_16} J");
    }

    #[test]
    fn halving_the_tolerance_moves_the_peak_force_by_less_than_0_1_percent() {
        let w = 2.0 * omega_n();
        let peak = |rtol: f64| {
            run_harmonic(ReliefDamperParams::default(), 0.05, w, 2, 400, rtol)
                .iter()
                .map(|x| x.2.f.abs())
                .fold(0.0, f64::max)
        };
        // Measured: 1548.003 N vs 1548.034 N (2e-5).
        let (a, b) = (peak(DEFAULT_RTOL), peak(DEFAULT_RTOL / 2.0));
        assert!((a - b).abs() < 1e-3 * b, "peak force {a} N vs {b} N");
    }

    #[test]
    fn gas_collapse_returns_an_error_naming_time_and_values() {
        let mut p = ReliefDamperParams::default();
        // Small gas charge (V_0 = 5.7e-6 m^3, collapses at z ~ -1.8 cm) and a nearly
        // incompressible fluid: with beta_e = 6.9e8 Pa the fluid itself would absorb the rod
        // volume at ~4e7 Pa and the gas would never reach 1 % of V_0.
        p.damper.V_a = 2e-5;
        p.compliance.beta_e1 *= 1e4;
        p.compliance.beta_e2 *= 1e4;
        let mut dmp = HigherOrderDamper::new(p, 0.0, DEFAULT_RTOL).unwrap();
        let mut err = None;
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            if let Err(e) = dmp.advance(t, 1e-3, -0.5 * t, -0.5, -0.5, 0.0) {
                err = Some(e);
                break;
            }
        }
        let e = err.expect("compressing the small gas charge must fail").0;
        assert!(
            e.contains("t = ") && e.contains("V_3") && e.contains("p_1 ="),
            "{e}"
        );
    }

    #[test]
    fn save_and_restore_continue_bit_identically() {
        let w = 3.0 * omega_n();
        let dt = 1e-3;
        let step = |d: &mut HigherOrderDamper, k: usize| {
            let t = k as f64 * dt;
            let (s, c) = (w * t).sin_cos();
            d.advance(
                t,
                dt,
                0.05 * s,
                0.05 * w * c,
                0.05 * w * c,
                -0.05 * w * w * s,
            )
            .unwrap();
        };
        let mut a =
            HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, DEFAULT_RTOL).unwrap();
        for k in 0..300 {
            step(&mut a, k);
        }
        let saved = a.save();
        let mut b =
            HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, DEFAULT_RTOL).unwrap();
        b.restore(&saved).unwrap();
        for k in 300..600 {
            step(&mut a, k);
            step(&mut b, k);
        }
        assert_eq!(a.save(), b.save());
        assert_eq!(a.outputs(), b.outputs());
    }

    #[test]
    fn without_seats_identical_valves_reduce_to_the_thesis_single_spool_4_13() {
        let mut p = ReliefDamperParams::default();
        for v in [&mut p.compression, &mut p.extension] {
            v.k_stop = 0.0;
            v.c_stop = 0.0;
            v.y_max = 1.0;
        }
        let w = 2.0 * omega_n();
        let s = run_harmonic(p, 0.05, w, 1, 200, 1e-6);
        let y_max = s.iter().map(|x| x.2.y_c.abs()).fold(0.0, f64::max);
        for (_, _, o) in &s {
            assert!(
                (o.y_c + o.y_e).abs() < 1e-6 * y_max,
                "y_c = {}, y_e = {}",
                o.y_c,
                o.y_e
            );
        }
        assert!(y_max > 0.03, "spools move: {y_max}");
    }

    #[test]
    fn bad_parameters_are_rejected_with_names() {
        let mut p = ReliefDamperParams::default();
        p.extension.m_r = -1.0;
        assert!(
            ReliefDamperModel::new(p)
                .unwrap_err()
                .0
                .contains("extension valve: m_r = -1")
        );
        let mut p = ReliefDamperParams::default();
        p.compression.y_max = 0.01;
        assert!(ReliefDamperModel::new(p).unwrap_err().0.contains("y_max"));
        let mut p = ReliefDamperParams::default();
        p.damper.u_t = 0.0;
        assert!(ReliefDamperModel::new(p).unwrap_err().0.contains("u_t"));
        let mut p = ReliefDamperParams::default();
        p.compliance.beta_e1 = f64::NAN;
        assert!(ReliefDamperModel::new(p).unwrap_err().0.contains("beta_e1"));
        let mut d =
            HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, DEFAULT_RTOL).unwrap();
        assert!(
            d.advance(0.0, 1e-3, f64::NAN, 0.0, 0.0, 0.0)
                .unwrap_err()
                .0
                .contains("z = NaN")
        );
        assert!(
            d.advance(1.0, 1e-3, 0.0, 0.0, 0.0, 0.0)
                .unwrap_err()
                .0
                .contains("t = 1")
        );
    }

    /// A master's clock t_0 + k h and the integrator's sum of intervals differ by rounding
    /// (a study run failed at t = 18.69 s on 1.9e-11 s): the damper adopts the master's time
    /// within 1e-9 relative, and refuses a real mismatch.
    #[test]
    fn the_master_clock_wins_within_rounding() {
        let mut d =
            HigherOrderDamper::new(ReliefDamperParams::default(), 18.69, DEFAULT_RTOL).unwrap();
        d.advance(18.69, 5e-4, 0.0, 0.01, 0.01, 0.0).unwrap();
        let t = 18.69 + 5e-4 + 2e-11;
        d.advance(t, 5e-4, 5e-6, 0.01, 0.01, 0.0).unwrap();
        assert_eq!(d.t(), t + 5e-4);
        assert!(d.advance(d.t() + 1e-6, 5e-4, 0.0, 0.0, 0.0, 0.0).is_err());
    }

    /// The damper of the benchmark (Tables 4.1, 4.2) under `z = 0.05 sin(2 pi 5 t)` as a smooth
    /// function of time: one ODE for two integrators.
    #[derive(Clone)]
    struct Smooth(ReliefDamperModel);
    fn bench_input(t: f64) -> (f64, f64) {
        let w = 2.0 * PI * 5.0;
        (0.05 * (w * t).sin(), 0.05 * w * (w * t).cos())
    }
    impl StiffSystem for Smooth {
        fn n_states(&self) -> usize {
            N_STATES
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            let (z, zdot) = bench_input(t);
            self.0.evaluate(y, z, zdot, dy, None);
        }
        fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
            let (z, zdot) = bench_input(t);
            self.0.evaluate(y, z, zdot, &mut [0.0; N_STATES], Some(jac));
        }
    }

    /// ROS34PW2 at rtol 1e-10 against diffsol's BDF at rtol 1e-10 over the first cycle of the
    /// benchmark input (valves opening and closing, spools on seat and off): every state
    /// within 1e-6 of its range at every millisecond.
    #[test]
    fn rosenbrock_matches_diffsol_bdf_at_tight_tolerance() {
        let model = model(ReliefDamperParams::default());
        let (y0, nominal) = (model.equilibrium_state(), model.nominal_scales());
        let times: Vec<f64> = (1..=200).map(|k| k as f64 * 1e-3).collect();
        crate::physics::stiff::reference::assert_matches_diffsol::<_, N_STATES>(
            Smooth(model),
            &y0,
            &nominal,
            1e-10,
            &times,
        );
    }

    /// The accuracy rule of issue 13 on the benchmark run (z = 0.05 sin(2 pi 5 t), 1 ms
    /// communication steps), with input derivatives and with the inputs held: at the default
    /// tolerance the peak force over 1 s and the energy dissipated in the last cycle lie within
    /// 1e-3 of a run at rtol 1e-10.
    #[test]
    fn default_tolerance_keeps_peak_force_and_energy_within_1e_3_of_a_tight_run() {
        let w = 2.0 * PI * 5.0;
        let run = |rtol: f64, derivatives: bool| {
            let mut d = HigherOrderDamper::new(ReliefDamperParams::default(), 0.0, rtol).unwrap();
            let (dt, n) = (1e-3, 1000);
            let mut peak: f64 = 0.0;
            let mut last = Vec::new();
            for k in 0..n {
                let t = k as f64 * dt;
                let (s, c) = (w * t).sin_cos();
                let (dz, dzdot) = if derivatives {
                    (0.05 * w * c, -0.05 * w * w * s)
                } else {
                    (0.0, 0.0)
                };
                d.advance(t, dt, 0.05 * s, dz, 0.05 * w * c, dzdot).unwrap();
                peak = peak.max(d.outputs().f.abs());
                if k >= n - 200 {
                    let t1 = t + dt;
                    last.push((0.05 * (w * t1).sin(), 0.0, d.outputs()));
                }
            }
            (peak, energy_per_cycle(&last, |o| o.f), d.stats())
        };
        for derivatives in [true, false] {
            let (p4, e4, s) = run(DEFAULT_RTOL, derivatives);
            let (p10, e10, _) = run(1e-10, derivatives);
            eprintln!(
                "derivatives {derivatives}: peak {p4} vs {p10} N, energy {e4} vs {e10} J; {s:?}"
            );
            assert!((p4 - p10).abs() < 1e-3 * p10, "peak {p4} vs {p10} N");
            assert!(
                (e4 - e10).abs() < 1e-3 * e10.abs(),
                "energy {e4} vs {e10} J"
            );
        }
    }

    /// The structured solve of `W = g I - J` against nalgebra's dense LU with partial pivoting,
    /// on random states (valves closed and open in every regime, spools on seat and stop, both
    /// volume balances, both variants) and step sizes 1e-8 to 1e-2 s: the Jacobian has the
    /// block-arrowhead pattern the solve assumes, and the two solutions agree within 1e-12
    /// relative (max norm scaled by the nominal magnitudes; measured 2.5e-15 against the LU
    /// refined once, up to 7e-12 against the plain LU, whose residual is the larger).
    #[test]
    fn structured_solve_matches_dense_lu_on_random_states() {
        use nalgebra::{SMatrix, SVector};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
        let mut worst: f64 = 0.0;
        for enabled in [true, false] {
            for conserve_mass in [false, true] {
                let mut p = ReliefDamperParams::default();
                p.relief_valves_enabled = enabled;
                p.compliance.conserve_mass = conserve_mass;
                p.compliance.beta_e2 = 4e8;
                let mut m = model(p);
                let (p0, nominal) = (m.equilibrium().p_0, m.nominal_scales());
                let scaled = |v: &SVector<f64, N_STATES>| {
                    (0..N_STATES)
                        .map(|i| v[i].abs() / nominal[i])
                        .fold(0.0, f64::max)
                };
                for _ in 0..500 {
                    m.set_inputs(DamperInputs {
                        t_0: 0.0,
                        z: rng.random_range(-0.1..0.04),
                        z_der: 0.0,
                        zdot: rng.random_range(-1.5..1.5),
                        zdot_der: 0.0,
                    })
                    .unwrap();
                    let mut y = [0.0; N_STATES];
                    y[P_1] = p0 + rng.random_range(-3e5..1e6);
                    y[P_2] = p0 + rng.random_range(-3e5..1e6);
                    y[V_CY] = rng.random_range(-1e-5..1e-5);
                    for [pos, vel] in ARROWHEAD_SPOOLS {
                        y[pos] = rng.random_range(-1e-4..0.0701);
                        y[vel] = rng.random_range(-2.0..2.0);
                    }
                    let (mut f, mut jac) = ([0.0; N_STATES], [0.0; N_STATES * N_STATES]);
                    m.rhs_and_jacobian(0.0, &y, &mut f, &mut jac);
                    for (k, a) in ARROWHEAD_SPOOLS.iter().enumerate() {
                        for &i in a {
                            for &j in &ARROWHEAD_SPOOLS[1 - k] {
                                assert_eq!(jac[i + N_STATES * j], 0.0, "J[{i}][{j}] at {y:?}");
                            }
                        }
                    }
                    let h = 10f64.powf(rng.random_range(-8.0..-2.0));
                    let g = 1.0 / (h * crate::physics::stiff::ROS34PW2.gamma);
                    let w = SMatrix::<f64, N_STATES, N_STATES>::from_fn(|i, j| {
                        (if i == j { g } else { 0.0 }) - jac[i + N_STATES * j]
                    });
                    let b = SVector::<f64, N_STATES>::from_fn(|i, _| {
                        g * nominal[i] * rng.random_range(-1.0..1.0)
                    });
                    // Dense LU with one step of iterative refinement: W is badly scaled
                    // (pressures against volumes, condition ~1e15 unscaled), so the plain LU
                    // leaves scaled residuals up to 7e-12, the structured solve 3e-16.
                    let lu = w.lu();
                    let mut dense = lu.solve(&b).unwrap();
                    dense += lu.solve(&(b - w * dense)).unwrap();
                    let mut factor = [0.0; N_STATES * N_STATES];
                    assert_eq!(m.factor_structured(g, &jac, &mut factor), Some(true));
                    let mut x = b;
                    assert!(m.solve_structured(&factor, x.as_mut_slice()));
                    let e = scaled(&(x - dense)) / scaled(&dense);
                    assert!(e < 1e-12, "{e:e} at h = {h:e}, y = {y:?}");
                    worst = worst.max(e);
                }
            }
        }
        eprintln!("structured vs dense solve: worst scaled deviation {worst:.1e}");
    }

    #[test]
    fn analytic_time_derivative_matches_a_difference_quotient() {
        let mut m = model(ReliefDamperParams::default());
        let (p0, Y0) = (m.equilibrium().p_0, m.params().compression.Y_0());
        m.set_inputs(DamperInputs {
            t_0: 0.0,
            z: 0.02,
            z_der: 0.7,
            zdot: -0.4,
            zdot_der: 30.0,
        })
        .unwrap();
        let y = [p0 + 3e5, p0 + 2e4, -3e-6, Y0 + 0.01, -0.5, 0.002, 0.1];
        let t = 1e-4;
        let f = m.rhs_at(&y, m.inputs().at(t).0, m.inputs().at(t).1);
        let mut analytic = [0.0; N_STATES];
        assert_eq!(m.time_derivative(t, &y, &f, &mut analytic), 0);
        let dt = 1e-7;
        let (fp, fm) = (
            m.rhs_at(&y, m.inputs().at(t + dt).0, m.inputs().at(t + dt).1),
            m.rhs_at(&y, m.inputs().at(t - dt).0, m.inputs().at(t - dt).1),
        );
        for i in 0..N_STATES {
            let fd = (fp[i] - fm[i]) / (2.0 * dt);
            assert!(
                (analytic[i] - fd).abs() <= 1e-6 * fd.abs().max(1.0),
                "{i}: {} vs {fd}",
                analytic[i]
            );
        }
        assert!(analytic[P_1] != 0.0 && analytic[P_2] != 0.0);
    }
}
