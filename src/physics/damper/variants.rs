//! The four chapter-3 damper variants (3.22)-(3.31): fixed orifice, ideal pressure limited,
//! on-off schemes I and II; their outputs, force rate and damping parameter (3.32)-(3.37).
#![allow(non_snake_case)]

use super::*;

/// The four chapter-3 damper variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DamperModel {
    /// Passive fixed-orifice damper (3.22)-(3.24).
    FixedOrifice,
    /// Ideal tunable pressure-limited damper (3.29)-(3.31), (3.37).
    PressureLimited,
    /// Semi-active on-off scheme I (Rakheja), relative-displacement switching (3.25).
    OnOffI,
    /// Semi-active on-off scheme II (Margolis et al.), skyhook-type switching (3.27).
    OnOffII,
}

/// A chapter-3 damper at one instant: what the FMU publishes ([`DamperOutputs`], read
/// through `Deref`: `o.f`, `o.p_12`) and the intermediate quantities of its evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Chapter3Outputs {
    /// The published outputs; the relief-valve ones (`y_c`, `y_e`, `a_e`) are 0 in chapter 3.
    pub outputs: DamperOutputs,
    /// Pressure differential across the cylinder orifice `p_32` (Pa), (3.18).
    pub p_32: f64,
    /// The constant ratio `p_32 / p_12` of (3.28) (a parameter function; with `u_t > 0` the
    /// instantaneous ratio deviates from it at small velocities).
    pub p_32_over_p_12: f64,
    /// Gas volume `V_3 = V_0 + A_r z` (m^3), (3.20).
    pub V_3: f64,
    /// Factor applied to the fixed-orifice pressure drops: 1 ('on' / below the limit),
    /// `epsilon` (on-off 'off'), `(p_12)_0/|p_12|` (pressure limit active).
    pub damping_scale: f64,
}

impl std::ops::Deref for Chapter3Outputs {
    type Target = DamperOutputs;
    fn deref(&self) -> &DamperOutputs {
        &self.outputs
    }
}

/// Fixed-orifice pressure drops `(p_12, p_32)` for the relative velocity `zdot`:
/// (3.13)-(3.18) (flows `Q_12 = A_p zdot`, `Q_32 = A_r zdot`), regularized when `u_t > 0`.
pub(super) fn orifice_pressures(p: &DamperParams, zdot: f64) -> (f64, f64) {
    let (piston, cylinder) = p.orifices();
    (
        piston.pressure_drop(p.A_p * zdot),
        cylinder.pressure_drop(p.A_r * zdot),
    )
}

/// `(dp_12/dzdot, dp_32/dzdot)` of [`orifice_pressures`].
pub(super) fn orifice_pressure_slopes(p: &DamperParams, zdot: f64) -> (f64, f64) {
    let (piston, cylinder) = p.orifices();
    (
        p.A_p * piston.pressure_drop_slope(p.A_p * zdot),
        p.A_r * cylinder.pressure_drop_slope(p.A_r * zdot),
    )
}

/// The damping scale of each variant (see [`Chapter3Outputs::damping_scale`]).
///
/// On the switching boundaries (`z zdot = 0` for (3.25), `xdot zdot = 0` for (3.27)), which
/// the thesis leaves open, the damper is 'on' (full damping).
pub(super) fn damping_scale(
    model: DamperModel,
    p: &DamperParams,
    z: f64,
    zdot: f64,
    xdot: f64,
    p_12_raw: f64,
) -> f64 {
    match model {
        DamperModel::FixedOrifice => 1.0,
        DamperModel::OnOffI => {
            if z * zdot > 0.0 {
                p.epsilon
            } else {
                1.0
            }
        }
        DamperModel::OnOffII => {
            if xdot * zdot < 0.0 {
                p.epsilon
            } else {
                1.0
            }
        }
        DamperModel::PressureLimited => {
            let p_12_0 = p.p_12_0();
            if p_12_raw.abs() > p_12_0 {
                p_12_0 / p_12_raw.abs()
            } else {
                1.0
            }
        }
    }
}

/// Damper force and pressures of `model` at relative displacement `z`, relative velocity
/// `zdot` and (scheme II only; ignored otherwise) absolute velocity `xdot` of the upper mass.
///
/// * gas spring (3.19)-(3.21), (3.24): `f_a = (p_0 - p_3) A_r`, `p_3 = p_0 (V_0/(V_0 + A_r z))^gamma`;
/// * fixed orifice (3.17), (3.18), (3.23): `f_d = p_12 A_p + p_32 A_r = C |zdot| zdot`;
/// * on-off I (3.25) / II (3.27): `f_d` multiplied by `epsilon` in the 'off' state;
/// * pressure limited (3.31): `f_d = alpha p_12` while `|p_12| <= (p_12)_0`, else
///   `alpha (p_12)_0 sgn(p_12)` with `(p_12)_0` from (3.37) or `p_12_0_set`.
///
/// Readings: in the reduced states the thesis scales the whole damping force, i.e. both
/// `p_12` and `p_32` (this keeps `f_d = p_12 A_p + p_32 A_r` and (3.28)); we report the
/// pressures scaled alike. (A relief valve across the piston would physically leave
/// `p_32 = f(A_r zdot)` unchanged; the difference is `(1 - s) p_32 A_r`, about 0.4 % of `f_d`
/// for Table 3.1.) With `u_t > 0` the pressure drops follow the regularized orifice law.
pub fn damper_outputs(
    model: DamperModel,
    z: f64,
    zdot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<Chapter3Outputs> {
    p.validate()?;
    damper_outputs_validated(model, z, zdot, xdot, p, eq)
}

/// [`damper_outputs`] for parameters already accepted by [`DamperParams::validate`] (the
/// FMU checks them once at initialization; this is its per-step path). Inputs are checked.
pub fn damper_outputs_validated(
    model: DamperModel,
    z: f64,
    zdot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<Chapter3Outputs> {
    require_finite("z", z)?;
    require_finite("zdot", zdot)?;
    require_finite("xdot", xdot)?;
    let V_3 = eq.V_0 + gas_volume_change(p, z);
    let p_3 = gas_pressure(eq, p, gas_volume_change(p, z))
        .map_err(|e| PhysicsError(format!("z = {z} m: {e}")))?;
    let (p_12_raw, p_32_raw) = orifice_pressures(p, zdot);
    let s = damping_scale(model, p, z, zdot, xdot, p_12_raw);
    let (p_12, p_32) = (s * p_12_raw, s * p_32_raw);
    let f_d = p_12 * p.A_p + p_32 * p.A_r;
    let f_a = (eq.p_0 - p_3) * p.A_r;
    let p_2 = p_3 - p_32;
    let out = Chapter3Outputs {
        outputs: DamperOutputs {
            f: f_d + f_a,
            f_d,
            f_a,
            p_1: p_2 + p_12,
            p_2,
            p_3,
            p_12,
            y_c: 0.0,
            y_e: 0.0,
            a_e: 0.0,
        },
        p_32,
        p_32_over_p_12: p.p_32_over_p_12(),
        V_3,
        damping_scale: s,
    };
    for (name, v) in [
        ("f", out.f),
        ("p_1", out.p_1),
        ("p_2", out.p_2),
        ("p_12", out.p_12),
    ] {
        require_finite(name, v)
            .map_err(|e| PhysicsError(format!("z = {z}, zdot = {zdot}: {e}")))?;
    }
    Ok(out)
}

/// Fixed-orifice damper with gas spring, (3.22)-(3.24).
pub fn fixed_orifice(
    z: f64,
    zdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<Chapter3Outputs> {
    damper_outputs(DamperModel::FixedOrifice, z, zdot, 0.0, p, eq)
}

/// Ideal tunable pressure-limited damper with gas spring, (3.24), (3.29)-(3.31), (3.37).
pub fn pressure_limited(
    z: f64,
    zdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<Chapter3Outputs> {
    damper_outputs(DamperModel::PressureLimited, z, zdot, 0.0, p, eq)
}

/// Semi-active on-off scheme I with gas spring, (3.24), (3.25): 'off' when `z zdot > 0`.
pub fn on_off_scheme_1(
    z: f64,
    zdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<Chapter3Outputs> {
    damper_outputs(DamperModel::OnOffI, z, zdot, 0.0, p, eq)
}

/// Semi-active on-off scheme II with gas spring, (3.24), (3.27): 'off' when `xdot zdot < 0`.
pub fn on_off_scheme_2(
    z: f64,
    zdot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<Chapter3Outputs> {
    damper_outputs(DamperModel::OnOffII, z, zdot, xdot, p, eq)
}

/// Time derivative `df/dt` (N/s) of the total force for the motion `(z, zdot, zddot)`:
/// `df/dt = (df_d/dzdot) zddot + (df_a/dz) zdot`, with `df_a/dz = gamma p_3 A_r^2 / V_3`
/// (from (3.19)-(3.20), (3.24)) and `df_d/dzdot` the derivative of the current mode: `2 s C |zdot|`
/// for the thesis law (zero inside the pressure limit, where `f_d = alpha (p_12)_0 sgn`).
/// The jumps of the on-off force at switching instants (Dirac terms) are not included: this
/// is the derivative within the mode selected by `(z, zdot, xdot)`.
pub fn force_rate(
    model: DamperModel,
    z: f64,
    zdot: f64,
    zddot: f64,
    xdot: f64,
    p: &DamperParams,
    eq: &StaticEquilibrium,
) -> PResult<f64> {
    require_finite("zddot", zddot)?;
    let out = damper_outputs(model, z, zdot, xdot, p, eq)?;
    let df_a_dz = p.gamma * out.p_3 * p.A_r * p.A_r / out.V_3;
    let (p_12_raw, p_32_raw) = orifice_pressures(p, zdot);
    let (dp_12, dp_32) = orifice_pressure_slopes(p, zdot);
    let df_d_dzdot = if model == DamperModel::PressureLimited && out.damping_scale < 1.0 {
        // f_d = (p_12)_0 sgn(p_12) (A_p + A_r p_32/p_12); only the ratio can vary (u_t > 0).
        let ratio_slope = (dp_32 * p_12_raw - p_32_raw * dp_12) / (p_12_raw * p_12_raw);
        p.p_12_0() * p_12_raw.signum() * p.A_r * ratio_slope
    } else {
        out.damping_scale * (dp_12 * p.A_p + dp_32 * p.A_r)
    };
    let rate = df_d_dzdot * zddot + df_a_dz * zdot;
    require_finite("df/dt", rate)?;
    Ok(rate)
}

/// Damping parameter `beta = f_d / (2 sqrt(m k) |zdot|)`, (3.32). Error at `zdot = 0`.
pub fn damping_parameter(p: &DamperParams, f_d: f64, zdot: f64) -> PResult<f64> {
    require_finite("f_d", f_d)?;
    if !(zdot.is_finite() && zdot != 0.0) {
        return Err(PhysicsError(format!(
            "zdot = {zdot}: the damping parameter (3.32) needs a finite non-zero zdot"
        )));
    }
    Ok(f_d / (2.0 * (p.m * p.k).sqrt() * zdot.abs()))
}

/// `rho/(2 n^2 C_d1^2) (A_p/a_1)^2`, the factor of `|zdot| zdot` in `p_12`, (3.17).
pub(super) fn piston_pressure_coefficient(p: &DamperParams) -> f64 {
    p.rho / (2.0 * (p.n_f64() * p.C_d1).powi(2)) * (p.A_p / p.a_1).powi(2)
}

/// Closed form (3.33) of the fixed-orifice damping parameter (thesis law, `u_t` ignored).
pub fn damping_parameter_fixed(p: &DamperParams, zdot: f64) -> f64 {
    p.alpha() / (2.0 * (p.m * p.k).sqrt()) * piston_pressure_coefficient(p) * zdot.abs()
}

/// Closed form (3.34) of the ideal pressure-limited damping parameter (thesis law).
pub fn damping_parameter_limited(p: &DamperParams, zdot: f64) -> f64 {
    let p_12 = piston_pressure_coefficient(p) * zdot * zdot;
    if p_12 < p.p_12_0() {
        damping_parameter_fixed(p, zdot)
    } else {
        p.alpha() * p.p_12_0() / (2.0 * (p.m * p.k).sqrt() * zdot.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn zero_dynamic_force_at_equilibrium_in_all_variants() {
        let (p, eq) = setup();
        for model in ALL {
            let o = damper_outputs(model, 0.0, 0.0, 0.0, &p, &eq).unwrap();
            assert_eq!(
                (o.f, o.f_d, o.f_a, o.p_12, o.p_32),
                (0.0, 0.0, 0.0, 0.0, 0.0),
                "{model:?}"
            );
            assert_eq!(
                (o.p_1, o.p_2, o.p_3, o.V_3),
                (eq.p_0, eq.p_0, eq.p_0, eq.V_0),
                "{model:?}"
            );
        }
    }

    #[test]
    fn on_off_schemes_switch_as_3_25_and_3_27() {
        let (p, eq) = setup();
        let full = |zdot: f64| p.C() * zdot.abs() * zdot;
        for (z, zdot, on) in [
            (0.02, 0.3, false),
            (0.02, -0.3, true),
            (-0.02, -0.3, false),
            (-0.02, 0.3, true),
        ] {
            let o = on_off_scheme_1(z, zdot, &p, &eq).unwrap();
            let expected = if on {
                full(zdot)
            } else {
                p.epsilon * full(zdot)
            };
            assert!(
                rel(o.f_d, expected) < 1e-12,
                "scheme I z = {z}, zdot = {zdot}"
            );
        }
        for (xdot, zdot, on) in [
            (0.5, 0.3, true),
            (-0.5, 0.3, false),
            (0.5, -0.3, false),
            (-0.5, -0.3, true),
        ] {
            let o = on_off_scheme_2(0.01, zdot, xdot, &p, &eq).unwrap();
            let expected = if on {
                full(zdot)
            } else {
                p.epsilon * full(zdot)
            };
            assert!(
                rel(o.f_d, expected) < 1e-12,
                "scheme II xdot = {xdot}, zdot = {zdot}"
            );
        }
    }

    #[test]
    fn damping_parameters_3_33_3_34_and_tuning_rule_3_35_3_36() {
        let (p, eq) = setup();
        for zdot in [0.05, 0.2, 0.29, 0.3, 1.0, 3.0] {
            let fixed = fixed_orifice(0.0, zdot, &p, &eq).unwrap();
            let limited = pressure_limited(0.0, zdot, &p, &eq).unwrap();
            assert!(
                rel(
                    damping_parameter(&p, fixed.f_d, zdot).unwrap(),
                    damping_parameter_fixed(&p, zdot)
                ) < 1e-12
            );
            assert!(
                rel(
                    damping_parameter(&p, limited.f_d, zdot).unwrap(),
                    damping_parameter_limited(&p, zdot)
                ) < 1e-12
            );
        }
        // With nu = 1 (3.36), in the limited regime beta equals the resonant linear damping
        // ratio |x_1'| / (2 |z'|) of (3.35), |x_1'| = X_1 omega_n.
        let omega_n = (p.k / p.m).sqrt();
        for zdot in [0.5, 1.0, 2.0] {
            assert!(
                rel(
                    damping_parameter_limited(&p, zdot),
                    p.X_1 * omega_n / (2.0 * zdot)
                ) < 1e-12
            );
        }
        assert!(damping_parameter(&p, 1.0, 0.0).is_err());
    }

    #[test]
    fn force_rate_matches_finite_differences() {
        let (p, eq) = setup();
        let reg = DamperParams {
            u_t: 0.05,
            ..Default::default()
        };
        let (Z, omega, xdot) = (0.04f64, 9.0f64, 0.3);
        for params in [&p, &reg] {
            for model in ALL {
                for t in [0.05f64, 0.13, 0.3, 0.41] {
                    let (z, zdot, zddot) = (
                        Z * (omega * t).sin(),
                        Z * omega * (omega * t).cos(),
                        -Z * omega * omega * (omega * t).sin(),
                    );
                    let f_at = |t: f64| {
                        let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                        damper_outputs(model, z, zdot, xdot, params, &eq).unwrap().f
                    };
                    let h = 1e-6;
                    let numeric = (f_at(t + h) - f_at(t - h)) / (2.0 * h);
                    let rate = force_rate(model, z, zdot, zddot, xdot, params, &eq).unwrap();
                    assert!(
                        (rate - numeric).abs() < 1e-4 * rate.abs().max(1.0),
                        "{model:?} t = {t}: {rate} vs {numeric}"
                    );
                }
            }
        }
    }

    #[test]
    fn regularized_orifice_law_adds_the_laminar_term_to_the_damper_force() {
        // Regularized damper force (u_t from Re_t = 10, nu_k = 2e-5 m^2/s) vs the thesis law.
        let (p, eq) = setup();
        let reg = DamperParams {
            u_t: elements::laminar_transition_velocity(10.0, 2e-5, p.a_1).unwrap(),
            ..Default::default()
        };
        assert!((reg.u_t - 0.0482).abs() < 1e-3);
        let (thesis, regularized) = (
            fixed_orifice(0.0, 0.5, &p, &eq).unwrap().f_d,
            fixed_orifice(0.0, 0.5, &reg, &eq).unwrap().f_d,
        );
        // Exactly the laminar term (rho/2) u_t (A_p u_1 + A_r u_2) with the jet velocities u_i.
        let (u_1, u_2) = (
            p.A_p * 0.5 / (p.n_f64() * p.C_d1 * p.a_1),
            p.A_r * 0.5 / (p.C_d2 * p.a_2),
        );
        let laminar = 0.5 * p.rho * reg.u_t * (p.A_p * u_1 + p.A_r * u_2);
        assert!(rel(regularized - thesis, laminar) < 1e-9 && laminar / thesis < 2e-3);
        // ...and gives finite damping at small velocity where the thesis law gives none.
        let small = 1e-5;
        let c_small = fixed_orifice(0.0, small, &reg, &eq).unwrap().f_d / small;
        assert!(c_small > 1.0 && fixed_orifice(0.0, small, &p, &eq).unwrap().f_d / small < 0.1);
    }

    /// Section 3.7 (magnitude, not digits): at omega/omega_n = 3 the thesis reports
    /// acceleration ratios 0.31 (tunable, nu = 1), 0.711 (on-off I), 0.79 (on-off II).
    /// SDOF (3.1) under x_1 = X_1 sin(omega t), fixed-step RK4 (test only).
    #[test]
    fn sdof_acceleration_ratio_at_three_omega_n_has_the_thesis_magnitude() {
        let (p, eq) = setup();
        let omega = 3.0 * (p.k / p.m).sqrt();
        let ratio = |model: DamperModel| {
            let (steps, cycles) = (400usize, 30usize);
            let dt = 2.0 * PI / omega / steps as f64;
            let acc = |t: f64, x: f64, v: f64| {
                let (x_1, v_1) = (p.X_1 * (omega * t).sin(), p.X_1 * omega * (omega * t).cos());
                let f = damper_outputs(model, x - x_1, v - v_1, v, &p, &eq)
                    .unwrap()
                    .f;
                -(p.k * (x - x_1) + f) / p.m
            };
            let (mut x, mut v, mut peak) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..steps * cycles {
                let t = i as f64 * dt;
                let (k1x, k1v) = (v, acc(t, x, v));
                let (k2x, k2v) = (
                    v + 0.5 * dt * k1v,
                    acc(t + 0.5 * dt, x + 0.5 * dt * k1x, v + 0.5 * dt * k1v),
                );
                let (k3x, k3v) = (
                    v + 0.5 * dt * k2v,
                    acc(t + 0.5 * dt, x + 0.5 * dt * k2x, v + 0.5 * dt * k2v),
                );
                let (k4x, k4v) = (v + dt * k3v, acc(t + dt, x + dt * k3x, v + dt * k3v));
                x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
                if i >= steps * (cycles - 5) {
                    peak = peak.max(acc(t + dt, x, v).abs());
                }
            }
            peak / (p.X_1 * omega * omega)
        };
        let (fixed, tunable, scheme_2) = (
            ratio(DamperModel::FixedOrifice),
            ratio(DamperModel::PressureLimited),
            ratio(DamperModel::OnOffII),
        );
        assert!(
            (0.2..0.4).contains(&tunable),
            "tunable {tunable} (thesis 0.31)"
        );
        assert!(
            (0.7..0.85).contains(&scheme_2),
            "on-off II {scheme_2} (thesis 0.79)"
        );
        assert!(tunable < scheme_2 && scheme_2 < fixed, "fixed {fixed}");
    }
}
