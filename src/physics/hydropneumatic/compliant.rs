//! Compliant variants 4 and 5: chamber pressures with fluid/mechanical compliance
//! (6.86)-(6.124), relief-valve spools (6.125)-(6.132), and their analytic Jacobian.
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;

impl HydroStruts {
    /// Writes the non-zero entries `(i, j, d f_i / d y_j)` through `set`.
    pub(super) fn jacobian_impl(
        &self,
        y: &[f64],
        u: &StrutInputs,
        strict: bool,
        set: impl FnMut(usize, usize, f64),
    ) -> PResult<()> {
        if !self.model.is_compliant() {
            return Ok(());
        }
        let ev = self.evaluate_compliant(y, u, strict)?;
        self.jacobian_of(&ev, u, set);
        Ok(())
    }

    /// The Jacobian of [`Self::jacobian_impl`] from an evaluation `ev` at the inputs `u`.
    pub(super) fn jacobian_of(
        &self,
        ev: &[SideEval; 2],
        u: &StrutInputs,
        mut set: impl FnMut(usize, usize, f64),
    ) {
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
    }

    /// The two hydraulic circuits of the compliant variants as state indices: circuit `s` is
    /// chamber II, the accumulator `V_23` (and the spool `y, ydot` of variant 4) of side `s`,
    /// and chamber I of the other side, which its pipe feeds (6.92), (6.93). The Jacobian of
    /// (6.115)-(6.132) couples no state of one circuit to one of the other (tested): the
    /// circuits meet only through the inputs, so `W = g I - J` is block diagonal after this
    /// permutation. `M` is 5 for variant 4, 3 for variant 5; `None` for another `M` or
    /// variant.
    pub fn circuits<const M: usize>(&self) -> Option<[[usize; M]; 2]> {
        let n = self.model.per_side();
        if !self.model.is_compliant() || M != n {
            return None;
        }
        Some(std::array::from_fn(|s| {
            std::array::from_fn(|k| {
                if k + 1 < M {
                    s * n + 1 + k
                } else {
                    (1 - s) * n
                }
            })
        }))
    }

    /// `df/dt` at `(y, u)` for inputs moving at the rates `du` (`du.z_l = dz_l/dt`,
    /// `du.zdot_l = dzdot_l/dt`, ...), given `f` = the right-hand side there, analytically:
    /// the inputs enter (6.115)-(6.118) only through the chamber volumes (6.99), (6.100),
    /// (6.107), (6.108) (`dV_1/dz = -(A_c - A_r)`, `dV_2/dz = A_c`) and the swept flows
    /// `(A_c - A_r) zdot`, `A_c zdot`, so with `f_1 = beta N_1 / V_1`,
    /// `df_1/dt = -f_1 / V_1 dV_1/dt + beta (A_c - A_r) / V_1 dzdot/dt` and
    /// `df_2/dt = -f_2 / V_2 dV_2/dt - beta A_c / V_2 dzdot/dt`; the other rows do not depend
    /// on the inputs. Volumes clamped as in [`Self::rhs_total_into`] (slope 0 on the clamp).
    pub fn input_time_derivative(
        &self,
        y: &[f64],
        u: &StrutInputs,
        du: &StrutInputs,
        f: &[f64],
        dfdt: &mut [f64],
    ) {
        dfdt.fill(0.0);
        if !self.model.is_compliant() || y.len() != self.state_len() || f.len() != y.len() {
            return;
        }
        let n = self.model.per_side();
        let X_st = [self.statics.X_stl, self.statics.X_str];
        let beta = self.params.beta_e;
        for s in 0..2 {
            let side = &self.sides[s];
            let spool = if self.model.has_spools() {
                y[s * n + 3]
            } else {
                0.0
            };
            let z = self.input_deflection(u, s);
            let (V_1, V_2) = chamber_volumes(side, X_st[s], z, spool);
            let (V_1s, V_2s) = chamber_volumes(side, X_st[s], 0.0, 0.0);
            let (dz, dzdot) = (self.input_deflection(du, s), self.input_rate(du, s));
            let A_a = side.A_annulus();
            let (V_1, dV_1) = if V_1 > 1e-3 * V_1s {
                (V_1, -A_a * dz)
            } else {
                (1e-3 * V_1s, 0.0)
            };
            let (V_2, dV_2) = if V_2 > 1e-3 * V_2s {
                (V_2, side.A_c * dz)
            } else {
                (1e-3 * V_2s, 0.0)
            };
            dfdt[s * n] = -f[s * n] / V_1 * dV_1 + beta * A_a / V_1 * dzdot;
            dfdt[s * n + 1] = -f[s * n + 1] / V_2 * dV_2 - beta * side.A_c / V_2 * dzdot;
        }
    }

    /// `strict`: physically impossible volumes are errors; otherwise they are clamped
    /// (see [`Self::rhs_total_into`]).
    pub(super) fn evaluate_compliant(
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
            let (g, dg) = regularized_orifice_flow(p_23, prm.rho, P_LAM);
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
                    stop_contact_force(e.y.abs() - (self.Y_0[s] + S_STOP), 0.0, K_STOP, 0.0);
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

/// Chamber volumes (6.99), (6.100) and (6.107), (6.108).
/// Deviation: the spool term of chamber II is read as `+2 a_r y`. (6.107) prints
/// `-2 a_r y`, but (6.117) with (6.90) removes `2 a_r ydot` from chamber II and (6.121) adds it
/// to chamber III, i.e. a spool pushed by `p_23 > 0` (6.131) enlarges chamber II.
pub(super) fn chamber_volumes(side: &Side, X_st: f64, z: f64, y: f64) -> (f64, f64) {
    let V_1 = (side.l_1 + X_st - z) * side.A_annulus() + side.V_r01;
    let V_2 = (side.l_2 - X_st + z) * side.A_c + side.V_r02 + 2.0 * side.a_r * y;
    (V_1, V_2)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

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
    fn jacobian_matches_finite_differences() {
        let mut rng = Lcg(13);
        for (model, conserve_mass) in COMPLIANT_CASES {
            let params = HydroParams {
                conserve_mass,
                ..HydroParams::default()
            };
            let st = HydroStruts::new(params, model).unwrap();
            for (case, (y, u)) in random_states(&st, &mut rng, 40).into_iter().enumerate() {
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

    /// The compliant variants, with and without the mass balance.
    const COMPLIANT_CASES: [(SuspensionModel, bool); 4] = [
        (SuspensionModel::TunableHigherOrder, false),
        (SuspensionModel::InterconnectedCompliant, false),
        (SuspensionModel::TunableHigherOrder, true),
        (SuspensionModel::InterconnectedCompliant, true),
    ];

    /// Random states of a compliant variant around the quasi-static state of random
    /// deflections, spools swept over their regimes, with random input rates.
    fn random_states(
        st: &HydroStruts,
        rng: &mut Lcg,
        cases: usize,
    ) -> Vec<(Vec<f64>, StrutInputs)> {
        let n = st.model.per_side();
        (0..cases)
            .map(|case| {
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
                    if st.model.has_spools() {
                        // sweep closed, regions A-D of (4.31)-(4.40) and the stop
                        let travel =
                            st.Y_0[s] + 0.035 * (case as f64 / cases as f64) + 1e-4 * rng.next();
                        y[s * n + 3] = travel * rng.next().signum();
                        y[s * n + 4] = 0.2 * rng.next();
                    }
                }
                (y, u)
            })
            .collect()
    }

    /// The block structure the stiff solve relies on ([`HydroStruts::circuits`]): no
    /// Jacobian entry couples the two circuits, and every state is in exactly one of them;
    /// the shared evaluation gives the same right-hand side and Jacobian as the separate ones.
    #[test]
    fn jacobian_is_block_diagonal_over_the_two_circuits() {
        let mut rng = Lcg(29);
        for (model, conserve_mass) in COMPLIANT_CASES {
            let params = HydroParams {
                conserve_mass,
                ..HydroParams::default()
            };
            let st = HydroStruts::new(params, model).unwrap();
            let n = st.state_len();
            let circuit: Vec<usize> = match (st.circuits::<5>(), st.circuits::<3>()) {
                (Some(c), None) => (0..n)
                    .map(|i| c.iter().position(|b| b.contains(&i)).unwrap())
                    .collect(),
                (None, Some(c)) => (0..n)
                    .map(|i| c.iter().position(|b| b.contains(&i)).unwrap())
                    .collect(),
                _ => panic!("{model:?}: one block size"),
            };
            let mut coupled = 0;
            for (y, u) in random_states(&st, &mut rng, 40) {
                let (mut dy, mut jac) = (vec![0.0; n], vec![f64::NAN; n * n]);
                st.rhs_and_jacobian_into(&y, &u, &mut dy, &mut jac);
                assert_eq!(dy, st.rhs(0.0, &y, &u).unwrap(), "{model:?}");
                let J = st.jacobian(0.0, &y, &u).unwrap();
                for i in 0..n {
                    for j in 0..n {
                        assert_eq!(jac[i + n * j], J[(i, j)], "{model:?} J[{i},{j}]");
                        if circuit[i] != circuit[j] {
                            assert_eq!(
                                J[(i, j)],
                                0.0,
                                "{model:?}: J[{i},{j}] couples the circuits"
                            );
                        } else if J[(i, j)] != 0.0 {
                            coupled += 1;
                        }
                    }
                }
            }
            assert!(coupled > 40 * 2 * n, "{model:?}: the blocks are not empty");
        }
        assert!(
            struts(SuspensionModel::Interconnected)
                .circuits::<3>()
                .is_none()
        );
    }

    /// The analytic `df/dt` against a central difference of the right-hand side along the
    /// inputs `u + s du`.
    #[test]
    fn input_time_derivative_matches_a_difference_along_the_inputs() {
        let mut rng = Lcg(31);
        for model in [
            SuspensionModel::TunableHigherOrder,
            SuspensionModel::InterconnectedCompliant,
        ] {
            let st = struts(model);
            let n = st.state_len();
            for (y, u) in random_states(&st, &mut rng, 30) {
                let du = StrutInputs {
                    z_l: u.zdot_l,
                    z_r: u.zdot_r,
                    zdot_l: 40.0 * rng.next(),
                    zdot_r: 40.0 * rng.next(),
                };
                let at = |s: f64| StrutInputs {
                    z_l: u.z_l + s * du.z_l,
                    z_r: u.z_r + s * du.z_r,
                    zdot_l: u.zdot_l + s * du.zdot_l,
                    zdot_r: u.zdot_r + s * du.zdot_r,
                };
                let f = st.rhs(0.0, &y, &u).unwrap();
                let mut dfdt = vec![0.0; n];
                st.input_time_derivative(&y, &u, &du, &f, &mut dfdt);
                let h = 1e-6;
                let (fp, fm) = (
                    st.rhs(0.0, &y, &at(h)).unwrap(),
                    st.rhs(0.0, &y, &at(-h)).unwrap(),
                );
                for i in 0..n {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    let tol = 1e-6 * fd.abs() + 1e-9 * f[i].abs() / h;
                    assert!(
                        (fd - dfdt[i]).abs() <= tol,
                        "{model:?}: df_{i}/dt = {} vs {fd}",
                        dfdt[i]
                    );
                }
                assert!(
                    dfdt[0] != 0.0 && dfdt[1] != 0.0,
                    "{model:?}: the test moves the inputs"
                );
            }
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
}
