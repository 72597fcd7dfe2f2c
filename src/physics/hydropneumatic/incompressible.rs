//! Incompressible variants 1-3: kinematic flows (6.17)-(6.19), (6.59)-(6.64) and the pressures
//! (6.51)-(6.58), (6.61), (6.62) that follow from them.
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;

impl HydroStruts {
    /// Kinematic flows of the incompressible variants: `(Q_m2, Q_23, Q_pipe_out)` with
    /// (6.17)-(6.19) for independent struts and (6.59), (6.60), (6.63), (6.64) otherwise.
    pub(super) fn incompressible_flows(&self, u: &StrutInputs) -> ([f64; 2], [f64; 2], [f64; 2]) {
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

    pub(super) fn incompressible_pressures(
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
}

pub(super) struct IncompressiblePressures {
    pub(super) p_1: [f64; 2],
    pub(super) p_2: [f64; 2],
    pub(super) p_3: [f64; 2],
    pub(super) Q_23: [f64; 2],
    pub(super) Q_pipe: [f64; 2],
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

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
}
