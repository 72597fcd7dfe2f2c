//! Static equilibrium of the struts (6.13)-(6.16), (6.30)-(6.39).
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;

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

pub(super) fn static_warnings(
    sides: &[Side; 2],
    p_0: [f64; 2],
    V_0: [f64; 2],
    X_st: [f64; 2],
) -> Vec<String> {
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
        V_0[s] = polytropic_volume(
            side.p_a + params.p_at,
            side.V_a,
            p_0[s] + params.p_at,
            params.gamma,
        )?;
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

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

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
        let body = crate::physics::bodies::RollPlaneParams::default();
        let k_t = crate::physics::tire::TireParams::roll_plane_table_6_1().k_t;
        let (l_s, l_w, h_2, m_1) = (body.l_l, body.l_wl, body.h_2, body.m_1);
        let d = 1e-5;
        let k_roll = static_force(&st, -d, d)[1] / d; // per strut
        let K_susp = 2.0 * k_roll * l_s * l_s;
        let K_tire = 2.0 * k_t * l_w * l_w;
        let K_series = 1.0 / (1.0 / K_susp + 1.0 / K_tire);
        let phi = m_1 * 0.5 * h_2 / (K_series - m_1 * crate::physics::elements::G * h_2);
        assert!((phi - 0.6e-2).abs() < 0.1 * 0.6e-2, "phi = {phi}");
    }
}
