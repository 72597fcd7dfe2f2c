//! The strut model: inputs, outputs, state layout, right-hand side and Jacobian of the five
//! variants; the incompressible variants are evaluated in `incompressible.rs`, the compliant
//! ones in `compliant.rs`.
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::signals::Signals;

crate::signals! {
    /// Inputs of both struts (m, m/s; extension positive, from static equilibrium), also used
    /// for their rates over a step.
    pub struct StrutInputs, list strut_inputs {
        z_l: "m", "Left strut deflection from static equilibrium, extension positive";
        zdot_l: "m/s", "Left strut deflection rate, extension positive";
        z_r: "m", "Right strut deflection from static equilibrium, extension positive";
        zdot_r: "m/s", "Right strut deflection rate, extension positive";
    }
}

crate::signals! {
    /// What the struts publish at an instant ([`HydroStruts::outputs`]). Forces dynamic,
    /// tension positive; pressures gauge. `Q_pipe_l = Q_2l1r` (from chamber II_l to I_r),
    /// `Q_pipe_r = Q_2r1l`. Spool displacements are 0 in models without spools, pipe flows 0
    /// for independent struts, `p_1 = 0` (vented) for independent struts.
    ///
    /// Direct feedthrough: the rates, through the kinematic flows of the incompressible
    /// variants 1-3 (the compliant variants 4, 5 depend on their state only; the declared
    /// dependencies are those of variants 1-3, which include all of theirs). The initial
    /// values follow the quasi-static start state from `z_l, z_r`; the names are the FMU's
    /// parameters and groups: `LOADS` (the static loads on their areas), `STATIC_L`,
    /// `STATIC_R` (the static balance of each strut with its accumulator), `PIPE` (the
    /// laminar pipe (6.63) and the orifice law), `LIMIT` (the limiting pressure (3.37)).
    pub struct StrutOutputs, list strut_outputs {
        f_l: "N", "Left total dynamic strut force from static equilibrium, tension positive: -f_ds of (6.28), (6.78), (6.125)", depends(zdot_l, zdot_r), init(z_l, z_r, PIPE, LIMIT, STATIC_L, STATIC_R, a_1l, a_2l, a_2r);
        f_r: "N", "Right total dynamic strut force from static equilibrium, tension positive: -f_ds of (6.29), (6.79), (6.126)", depends(zdot_l, zdot_r), init(z_l, z_r, PIPE, LIMIT, STATIC_L, STATIC_R, a_1r, a_2l, a_2r);
        p_1l: "Pa", "Gauge pressure in chamber I (annulus) of the left strut; 0 (vented) for independent struts (6.61), (6.115)", depends(zdot_l, zdot_r), init(z_l, z_r, PIPE, LIMIT, STATIC_R, a_2r);
        p_2l: "Pa", "Gauge pressure in chamber II (full bore) of the left strut (6.72), (6.117)", depends(zdot_l, zdot_r), init(z_l, z_r, rho, C_d, LIMIT, STATIC_L, a_1l, a_2l);
        p_3l: "Pa", "Gauge gas pressure in the left accumulator (6.21), (6.70), (6.119)", init(z_l, z_r, STATIC_L);
        p_1r: "Pa", "Gauge pressure in chamber I of the right strut (6.62), (6.116)", depends(zdot_l, zdot_r), init(z_l, z_r, PIPE, LIMIT, STATIC_L, a_2l);
        p_2r: "Pa", "Gauge pressure in chamber II of the right strut (6.73), (6.118)", depends(zdot_l, zdot_r), init(z_l, z_r, rho, C_d, LIMIT, STATIC_R, a_1r, a_2r);
        p_3r: "Pa", "Gauge gas pressure in the right accumulator (6.71), (6.120)", init(z_l, z_r, STATIC_R);
        y_l: "m", "Left valve spool displacement (6.129); 0 without spools (variants 1, 2, 3, 5)";
        y_r: "m", "Right valve spool displacement (6.131); 0 without spools";
        Q_pipe_l: "m3/s", "Pipe flow from chamber II_l to chamber I_r (6.63), (6.92); 0 for independent struts", depends(zdot_r), init(suspension_model, A_cr, A_rr);
        Q_pipe_r: "m3/s", "Pipe flow from chamber II_r to chamber I_l (6.64), (6.93); 0 for independent struts", depends(zdot_l), init(suspension_model, A_cl, A_rl);
    }
}

/// The struts at one instant: what they publish ([`StrutOutputs`], read through `Deref`:
/// `o.f_l`, `o.p_2r`) and the flows and the Reynolds check of the same evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HydroOutputs {
    /// The published outputs.
    pub outputs: StrutOutputs,
    /// Total flows chamber II -> III (orifice + valve), m^3/s.
    pub Q_23l: f64,
    pub Q_23r: f64,
    /// Larger of the two pipe Reynolds numbers (6.44).
    pub Re_pipe: f64,
    /// `Re_pipe <= 2000`: the laminar pipe law (6.42), (6.43) is valid.
    pub pipe_flow_laminar: bool,
}

impl std::ops::Deref for HydroOutputs {
    type Target = StrutOutputs;
    fn deref(&self) -> &StrutOutputs {
        &self.outputs
    }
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
    pub(super) sides: [Side; 2],
}

/// Everything one evaluation produces; shared by `rhs`, `outputs` and `jacobian`.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct SideEval {
    pub(super) p_1: f64,
    pub(super) p_2: f64,
    pub(super) p_3: f64,
    pub(super) dp3_dV23: f64,
    pub(super) V_1: f64,
    pub(super) V_2: f64,
    /// orifice + valve flow II -> III (includes the spool displacement flow 2 a_r ydot)
    pub(super) Q_23: f64,
    /// dV_23/dt: `Q_23`, or with `conserve_mass` `q_3 (Q_23 - 2 a_r ydot) + 2 a_r ydot`
    pub(super) dV_23: f64,
    /// Mass-balance factors (1 without `conserve_mass`): `r_1 = rho(p_2o) / rho(p_1)` for the
    /// pipe inflow of chamber I, `q_3 = rho(p_2) / rho(p_0)` for the liquid entering III.
    pub(super) r_1: f64,
    pub(super) q_3: f64,
    /// d(Q_or + Q_re,port) / d p_23
    pub(super) dQ_dp23: f64,
    /// d Q_re,port / d y
    pub(super) dQ_dy: f64,
    pub(super) Q_pipe_out: f64,
    pub(super) y: f64,
    pub(super) ydot: f64,
    pub(super) dF_stop_dy: f64,
    pub(super) dp_1: f64,
    pub(super) dp_2: f64,
    pub(super) dv: f64,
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
            p_23_0[s] = if params.p_23_0_set != 0.0 {
                params.p_23_0_set
            } else {
                tuned_limiting_pressure(
                    params.nu,
                    params.gamma,
                    p_0[s],
                    params.p_at,
                    V_0[s],
                    alpha,
                    params.X_1,
                )
            };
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
            let origin = if self.params.p_23_0_set != 0.0 {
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
    /// states ([`crate::physics::stiff`]): equal to [`Self::rhs_into`] on physically possible states; beyond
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

    /// [`Self::rhs_total_into`] and [`Self::jacobian_into`] from one evaluation (the
    /// Jacobian shares every term of the right-hand side); `jac` in any state on entry.
    pub fn rhs_and_jacobian_into(
        &self,
        y: &[f64],
        u: &StrutInputs,
        dy: &mut [f64],
        jac: &mut [f64],
    ) {
        let n = y.len();
        if n != self.state_len() || dy.len() != n || jac.len() != n * n {
            return;
        }
        jac.fill(0.0);
        if !self.model.is_compliant() {
            self.rhs_impl(y, u, dy, false).ok();
            return;
        }
        if let Ok(ev) = self.evaluate_compliant(y, u, false) {
            self.write_rhs(&ev, dy);
            self.jacobian_of(&ev, u, |i, j, v| jac[i + n * j] = v);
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

    pub(super) fn check_inputs(&self, y: &[f64], u: &StrutInputs) -> PResult<()> {
        if y.len() != self.state_len() {
            return Err(PhysicsError(format!(
                "state length = {}: model {:?} has {} states",
                y.len(),
                self.model,
                self.state_len()
            )));
        }
        for (name, v) in StrutInputs::NAMES.iter().zip(u.to_array()) {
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

    pub(super) fn rhs_impl(
        &self,
        y: &[f64],
        u: &StrutInputs,
        dy: &mut [f64],
        strict: bool,
    ) -> PResult<()> {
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
        self.write_rhs(&ev, dy);
        Ok(())
    }

    /// The right-hand side of the compliant variants from an evaluation.
    fn write_rhs(&self, ev: &[SideEval; 2], dy: &mut [f64]) {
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
            outputs: StrutOutputs {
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
            },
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

    pub(super) fn input_rate(&self, u: &StrutInputs, s: usize) -> f64 {
        if s == 0 { u.zdot_l } else { u.zdot_r }
    }

    pub(super) fn input_deflection(&self, u: &StrutInputs, s: usize) -> f64 {
        if s == 0 { u.z_l } else { u.z_r }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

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
}
