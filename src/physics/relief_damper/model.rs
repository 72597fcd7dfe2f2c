//! The right-hand side (4.6)-(4.44), its Jacobian and the structured solve: the model as a
//! [`DrivenSystem`].
#![allow(non_snake_case)]

use super::super::damper::{self, DamperOutputs, StaticEquilibrium};
use super::super::elements::{self, jet_velocity, port_opening_area, stop_contact_force};
use super::super::error::{PResult, PhysicsError};
use super::super::stiff::{DrivenSystem, InputSignals};
use super::*;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// The inputs of the damper: the relative displacement and velocity across it. Over a
/// communication step they are linear in time (FMI input derivatives), `z(t) = z + dz/dt (t -
/// t_0)`: a [`Driven`](super::super::stiff::Driven) damper holds the values at `t_0` and their derivatives, each a
/// `DamperInputs`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DamperInputs {
    /// Relative displacement `z` (m), extension positive.
    pub z: f64,
    /// Relative velocity `zdot` (m/s).
    pub zdot: f64,
}

impl InputSignals for DamperInputs {
    #[inline]
    fn along(&self, rate: &Self, s: f64) -> Self {
        DamperInputs {
            z: self.z + rate.z * s,
            zdot: self.zdot + rate.zdot * s,
        }
    }
    fn signals(&self) -> impl IntoIterator<Item = (&'static str, f64)> {
        [("z", self.z), ("zdot", self.zdot)]
    }
}

/// The model as a stiff system of its inputs ([`DrivenSystem`]): parameters, static
/// equilibrium and the constants derived from them. Serialized as its parameters and rebuilt
/// from them (the same constants, bit for bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "ReliefDamperParams", try_from = "ReliefDamperParams")]
pub struct ReliefDamperModel {
    params: ReliefDamperParams,
    eq: StaticEquilibrium,
    k: Derived,
}

impl From<ReliefDamperModel> for ReliefDamperParams {
    fn from(m: ReliefDamperModel) -> Self {
        m.params
    }
}

impl TryFrom<ReliefDamperParams> for ReliefDamperModel {
    type Error = PhysicsError;
    fn try_from(params: ReliefDamperParams) -> PResult<Self> {
        ReliefDamperModel::new(params)
    }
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
            K_or: d.n_f64() * d.C_d1 * d.a_1,
            K_cy: d.C_d2 * d.a_2,
            V_3_floor: GAS_COLLAPSE_FRACTION * GAS_COLLAPSE_FRACTION * eq.V_0,
            Y_0: [c.Y_0(), e.Y_0()],
            inv_m_r: [1.0 / c.m_r, 1.0 / e.m_r],
            stroke: damper::stroke_limits(d, &eq),
        };
        Ok(ReliefDamperModel { params, eq, k })
    }

    /// Parameters.
    pub fn params(&self) -> &ReliefDamperParams {
        &self.params
    }

    /// Static equilibrium (3.5)-(3.7).
    pub fn equilibrium(&self) -> &StaticEquilibrium {
        &self.eq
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
    /// [`DrivenSystem::check_state`] rejects such states.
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
        let (p_3, dp3_dVcy) = if V_3_raw > V_3_floor {
            elements::polytropic_pressure_at_change(self.eq.p_0, self.eq.V_0, V_cy, d.gamma)
        } else {
            let p = elements::polytropic_pressure(self.eq.p_0, self.eq.V_0, V_3_floor, d.gamma);
            (p.0, 0.0)
        };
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
        let spool = |v: &Valve, inv_m_r: f64, sign: f64, pos: f64, vel: f64| {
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
    pub fn outputs(&self, y: &[f64]) -> DamperOutputs {
        let d = &self.params.damper;
        let (p_3, _) = if self.eq.V_0 + y[V_CY] > self.k.V_3_floor {
            elements::polytropic_pressure_at_change(self.eq.p_0, self.eq.V_0, y[V_CY], d.gamma)
        } else {
            elements::polytropic_pressure(self.eq.p_0, self.eq.V_0, self.k.V_3_floor, d.gamma)
        };
        let p_12 = y[P_1] - y[P_2];
        let p_32 = p_3 - y[P_2];
        let f_d = p_12 * d.A_p + p_32 * d.A_r; // (4.5)
        let f_a = (self.eq.p_0 - p_3) * d.A_r; // (4.4) with (4.44): -p_30 A_r
        let ((a_c, _), (a_ee, _)) = self.port_areas(y);
        DamperOutputs {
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
pub(super) const ARROWHEAD_SPOOLS: [[usize; 2]; 2] = [[Y_C, YDOT_C], [Y_E, YDOT_E]];

fn describe(y: &[f64]) -> String {
    format!(
        "p_1 = {:.6e} Pa, p_2 = {:.6e} Pa, V_cy = {:.6e} m^3, y_c = {:.6e} m, ydot_c = {:.6e} m/s, y_e = {:.6e} m, ydot_e = {:.6e} m/s",
        y[P_1], y[P_2], y[V_CY], y[Y_C], y[YDOT_C], y[Y_E], y[YDOT_E]
    )
}

impl DrivenSystem for ReliefDamperModel {
    type Inputs = DamperInputs;
    fn n_states(&self) -> usize {
        N_STATES
    }
    fn rhs(&self, y: &[f64], u: &DamperInputs, dy: &mut [f64]) {
        self.evaluate(y, u.z, u.zdot, dy, None);
    }
    /// One [`Self::evaluate`] for both: the Jacobian shares every term of the right-hand side.
    fn rhs_and_jacobian(&self, y: &[f64], u: &DamperInputs, dy: &mut [f64], jac: &mut [f64]) {
        jac.fill(0.0);
        self.evaluate(y, u.z, u.zdot, dy, Some(jac));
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
    fn time_derivative(
        &self,
        y: &[f64],
        u: &DamperInputs,
        du: &DamperInputs,
        f: &[f64],
        dfdt: &mut [f64],
    ) -> u64 {
        dfdt.fill(0.0);
        if du.z == 0.0 && du.zdot == 0.0 {
            return 0;
        }
        let (d, c) = (&self.params.damper, &self.params.compliance);
        let ((V_1, dV1), (V_2, dV2)) = self.floored_volumes(y, u.z);
        let A_2 = d.A_p + d.A_r;
        dfdt[P_1] = f[P_1] * d.A_p / V_1 * dV1 * du.z + c.beta_e1 / V_1 * d.A_p * du.zdot;
        dfdt[P_2] = -f[P_2] * A_2 / V_2 * dV2 * du.z - c.beta_e2 / V_2 * A_2 * du.zdot;
        0
    }
    /// Rejects a collapsed gas volume (`V_3 < GAS_COLLAPSE_FRACTION V_0`), an exceeded
    /// stroke (`z` outside `(X_st - l, X_st)`, (4.20), (4.25)) and non-finite states.
    fn check_state(&self, t: f64, y: &[f64], u: &DamperInputs) -> PResult<()> {
        let z = u.z;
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
