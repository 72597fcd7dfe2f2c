//! Energy analysis of section 5.4.2: dissipated energy per cycle and equivalent damping
//! (5.16)-(5.22), gas-spring processed energy and equivalent stiffness (5.26)-(5.28).
#![allow(non_snake_case)]

use super::*;

pub(super) fn require_amplitude_and_frequency(Z: f64, omega: f64) -> PResult<()> {
    require_non_negative("Z (displacement amplitude)", Z)?;
    require_positive("omega", omega)
}

/// Energy (J) dissipated per cycle by the fixed-orifice damper under `z = Z sin(omega t)`,
/// (5.16): `E_d = (8/3) C omega^2 Z^3` (thesis law, `u_t` ignored), equivalent to
/// `c_eq = 8 c_2 omega Z / (3 pi)` (5.17) with `c_2 = C` ((5.18) equals (3.26)).
pub fn fixed_orifice_energy_per_cycle(p: &DamperParams, Z: f64, omega: f64) -> PResult<f64> {
    p.validate()?;
    require_amplitude_and_frequency(Z, omega)?;
    Ok(8.0 / 3.0 * p.C() * omega * omega * Z.powi(3))
}

/// Energy (J) dissipated per cycle by the ideal pressure-limited damper under
/// `z = Z sin(omega t)`, (5.20)-(5.21) with `F_0 = alpha (p_12)_0`:
/// `E_d = 4 [c_2 Z^3 omega^2 (2/3 - cos th_0 + cos^3 th_0 / 3) + F_0 Z cos th_0]`,
/// `th_0 = omega t_0 = asin(sqrt(F_0/c_2) / (Z omega))`; `(8/3) C omega^2 Z^3` if the limit is
/// never reached (`c_2 Z^2 omega^2 <= F_0`). (5.20)-(5.21) measure `t` from a zero of the
/// velocity (`zdot = Z omega sin(omega t)`); the energy does not depend on that phase.
pub fn pressure_limited_energy_per_cycle(p: &DamperParams, Z: f64, omega: f64) -> PResult<f64> {
    p.validate()?;
    require_amplitude_and_frequency(Z, omega)?;
    let (c_2, F_0) = (p.C(), p.alpha() * p.p_12_0());
    let peak_force = c_2 * (Z * omega).powi(2);
    if peak_force <= F_0 {
        return fixed_orifice_energy_per_cycle(p, Z, omega);
    }
    let sin2_th_0 = F_0 / peak_force;
    let cos_th_0 = (1.0 - sin2_th_0).sqrt(); // cos(asin(sqrt(F_0/c_2)/(Z omega)))
    // 2/3 - cos + cos^3/3 = (1 - cos)^2 (2 + cos) / 3 with 1 - cos = sin^2 / (1 + cos):
    // free of the cancellation that costs ~1e-16 peak_force/F_0 far above the limit.
    let one_minus_cos = sin2_th_0 / (1.0 + cos_th_0);
    Ok(4.0
        * (c_2 * Z.powi(3) * omega * omega * one_minus_cos.powi(2) * (2.0 + cos_th_0) / 3.0
            + F_0 * Z * cos_th_0))
}

/// Equivalent viscous damping `c_eq = E_d / (pi omega Z^2)` (N s/m) of an energy `E_d`
/// dissipated per cycle at amplitude `Z`, the energy-similarity rule behind (5.17), (5.22).
///
/// Found wrong in the thesis: the prefactor of the second branch of (5.22) is printed
/// `4/(pi omega Z)`; the dimensions (N s/m) and continuity with the first branch at the onset
/// of limiting require `4/(pi omega Z^2)`, which this function implies.
pub fn equivalent_damping(E_d: f64, Z: f64, omega: f64) -> PResult<f64> {
    require_finite("E_d", E_d)?;
    require_positive("Z (displacement amplitude)", Z)?;
    require_positive("omega", omega)?;
    Ok(E_d / (std::f64::consts::PI * omega * Z * Z))
}

/// Energy (J) processed per cycle by the gas spring under `z = Z sin(omega t)`, (5.26)-(5.27):
/// `E_k = -2 p_0 V_0 [h(1 + r) + h(1 - r)]`, `r = A_r Z / V_0`, `h(x) = (x^(1-gamma) - 1)/(1-gamma)`
/// (`= ln x` for `gamma = 1`), which is the thesis's two-case formula written in one
/// cancellation-free form. Independent of `omega`. Error if `Z >= V_0 / A_r` (gas collapse).
pub fn gas_spring_processed_energy(
    eq: &StaticEquilibrium,
    p: &DamperParams,
    Z: f64,
) -> PResult<f64> {
    p.validate()?;
    require_non_negative("Z (displacement amplitude)", Z)?;
    require_positive("V_0", eq.V_0)?;
    require_positive("p_0", eq.p_0)?;
    let r = p.A_r * Z / eq.V_0;
    if r >= 1.0 {
        return Err(PhysicsError(format!(
            "Z = {Z} m: A_r Z / V_0 = {r} >= 1, the gas volume collapses at z = -Z"
        )));
    }
    let s = 1.0 - p.gamma;
    let h = |x: f64| {
        if s == 0.0 {
            x.ln()
        } else {
            (s * x.ln()).exp_m1() / s
        }
    };
    Ok(-2.0 * eq.p_0 * eq.V_0 * (h(1.0 + r) + h(1.0 - r)))
}

/// Equivalent linear stiffness `k_eq = E_k / (2 Z^2)` (N/m) of the gas spring, (5.25), (5.28),
/// for `Z >= 0`. For `r = A_r Z / V_0 < 0.01` the closed form (5.28) loses digits (its bracket
/// is `O(r^2)` from terms of size `r`); there its Taylor series is summed instead,
/// `k_eq = (p_0 A_r^2 / V_0) sum_k b_k r^(2k-2)`, `b_1 = gamma`,
/// `b_(k+1) = b_k (s - 2k)(s - 2k - 1) / ((2k + 1)(2k + 2))`, `s = 1 - gamma`, whose `Z = 0`
/// value is the linearized gas stiffness `gamma p_0 A_r^2 / V_0`.
pub fn gas_spring_equivalent_stiffness(
    eq: &StaticEquilibrium,
    p: &DamperParams,
    Z: f64,
) -> PResult<f64> {
    require_non_negative("Z (displacement amplitude)", Z)?;
    let r = p.A_r * Z / eq.V_0;
    if r < 0.01 {
        p.validate()?;
        require_positive("V_0", eq.V_0)?;
        require_positive("p_0", eq.p_0)?;
        let s = 1.0 - p.gamma;
        let (mut b, mut r2k, mut sum) = (p.gamma, 1.0, 0.0);
        for k in 1..=12 {
            let term = b * r2k;
            sum += term;
            if term.abs() <= 1e-18 * sum.abs() {
                break;
            }
            let k = k as f64;
            b *= (s - 2.0 * k) * (s - 2.0 * k - 1.0) / ((2.0 * k + 1.0) * (2.0 * k + 2.0));
            r2k *= r * r;
        }
        return Ok(eq.p_0 * p.A_r * p.A_r / eq.V_0 * sum);
    }
    Ok(gas_spring_processed_energy(eq, p, Z)? / (2.0 * Z * Z))
}

/// Local equivalent damping (N s/m) of the fixed-orifice damper (5.17),
/// `c_eq = 8 c_2 omega Z / (3 pi)` with `c_2 = C` ((5.18), (5.19) equal (3.26)), for
/// `z = Z sin(omega t)`, `Z >= 0`, `omega > 0`.
pub fn fixed_orifice_equivalent_damping(p: &DamperParams, Z: f64, omega: f64) -> PResult<f64> {
    p.validate()?;
    require_amplitude_and_frequency(Z, omega)?;
    Ok(8.0 * p.C() * omega * Z / (3.0 * std::f64::consts::PI))
}

/// Local equivalent damping (N s/m) of the ideal pressure-limited damper (5.20)-(5.22) with
/// the corrected prefactor ([`equivalent_damping`]): equal to (5.17) while the peak force
/// `c_2 (Z omega)^2` stays below `F_0 = alpha (p_12)_0`, tending to the friction damper's
/// `4 F_0 / (pi omega Z)` far above it. `Z >= 0` (0 at `Z = 0`), `omega > 0`.
pub fn pressure_limited_equivalent_damping(p: &DamperParams, Z: f64, omega: f64) -> PResult<f64> {
    let E_d = pressure_limited_energy_per_cycle(p, Z, omega)?;
    if Z == 0.0 {
        return Ok(0.0);
    }
    equivalent_damping(E_d, Z, omega)
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn dissipated_energy_matches_5_16_to_5_22() {
        let (p, eq) = setup();
        let Z = 0.06;
        let limit_omega = (p.alpha() * p.p_12_0() / p.C()).sqrt() / Z; // onset of limiting
        for omega in [0.5 * limit_omega, 1.5 * limit_omega, 6.0 * limit_omega] {
            let period = 2.0 * PI / omega;
            for (model, closed) in [
                (
                    DamperModel::FixedOrifice,
                    fixed_orifice_energy_per_cycle(&p, Z, omega).unwrap(),
                ),
                (
                    DamperModel::PressureLimited,
                    pressure_limited_energy_per_cycle(&p, Z, omega).unwrap(),
                ),
            ] {
                let numeric = trapezoid(period, 40_000, |t| {
                    let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                    damper_outputs(model, z, zdot, 0.0, &p, &eq).unwrap().f_d * zdot
                });
                assert!(
                    rel(numeric, closed) < 1e-6,
                    "{model:?} omega = {omega}: {numeric} vs {closed}"
                );
            }
        }
        // (5.17), and continuity of the corrected (5.22) with it at the onset of limiting.
        let omega = 10.0;
        let c_eq = equivalent_damping(
            fixed_orifice_energy_per_cycle(&p, Z, omega).unwrap(),
            Z,
            omega,
        )
        .unwrap();
        assert!(rel(c_eq, 8.0 * p.C() * omega * Z / (3.0 * PI)) < 1e-14);
        let at_onset =
            pressure_limited_energy_per_cycle(&p, Z, limit_omega * (1.0 + 1e-9)).unwrap();
        assert!(
            rel(
                at_onset,
                fixed_orifice_energy_per_cycle(&p, Z, limit_omega).unwrap()
            ) < 1e-6
        );
        // Well above the limit the damper acts like a friction damper: E -> 4 F_0 Z.
        let far = pressure_limited_energy_per_cycle(&p, Z, 1e3 * limit_omega).unwrap();
        assert!(rel(far, 4.0 * p.alpha() * p.p_12_0() * Z) < 1e-5);
    }

    #[test]
    fn gas_spring_processed_energy_matches_5_26_to_5_28() {
        for gamma in [1.4, 1.0, 1.0 + 1e-9] {
            let p = DamperParams {
                gamma,
                ..Default::default()
            };
            let eq = static_equilibrium(&p).unwrap();
            for Z in [0.05, 1.5] {
                let omega = 7.0;
                // The four same-orientation intervals of (5.26) are the quarters of the cycle.
                let numeric = trapezoid(2.0 * PI / omega, 40_000, |t| {
                    let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                    (fixed_orifice(z, 0.0, &p, &eq).unwrap().f_a * zdot).abs()
                });
                let closed = gas_spring_processed_energy(&eq, &p, Z).unwrap();
                assert!(
                    rel(numeric, closed) < 1e-6,
                    "gamma = {gamma}, Z = {Z}: {numeric} vs {closed}"
                );
            }
            // Small amplitude: k_eq tends to the linearized gas stiffness gamma p_0 A_r^2 / V_0.
            let k_lin = gamma * eq.p_0 * p.A_r * p.A_r / eq.V_0;
            assert!(
                rel(
                    gas_spring_equivalent_stiffness(&eq, &p, 1e-4).unwrap(),
                    k_lin
                ) < 1e-6
            );
        }
        let (p, eq) = setup();
        assert!(gas_spring_processed_energy(&eq, &p, 1.01 * eq.V_0 / p.A_r).is_err());
    }

    /// Processed energy (5.12) of a force law under `z = Z sin(omega t)`: the absolute
    /// energies of the same-orientation intervals, here the four quarters of the cycle (the
    /// gas spring, (5.26)) or the whole cycle (an orifice always dissipates, (5.16)); each
    /// quarter by Gauss-Legendre on 64 panels (the kink of the pressure limit is resolved by
    /// splitting at its instants).
    fn processed_energy(Z: f64, omega: f64, breaks: &[f64], f: impl Fn(f64, f64) -> f64) -> f64 {
        const GL: [(f64, f64); 5] = [
            (0.0, 0.5688888888888889),
            (-0.5384693101056831, 0.47862867049936647),
            (0.5384693101056831, 0.47862867049936647),
            (-0.906179845938664, 0.23692688505618908),
            (0.906179845938664, 0.23692688505618908),
        ];
        let quarter = PI / (2.0 * omega);
        let mut total = 0.0;
        for q in 0..4 {
            let (a, b) = (q as f64 * quarter, (q + 1) as f64 * quarter);
            let mut cuts = vec![a, b];
            cuts.extend(
                breaks
                    .iter()
                    .map(|t| t.rem_euclid(4.0 * quarter))
                    .filter(|t| *t > a && *t < b),
            );
            cuts.sort_by(f64::total_cmp);
            let mut e = 0.0;
            for w in cuts.windows(2) {
                let n = 64;
                let h = (w[1] - w[0]) / n as f64;
                for i in 0..n {
                    let mid = w[0] + (i as f64 + 0.5) * h;
                    for (x, wt) in GL {
                        let t = mid + 0.5 * h * x;
                        let (z, zdot) = (Z * (omega * t).sin(), Z * omega * (omega * t).cos());
                        e += 0.5 * h * wt * f(z, zdot) * zdot;
                    }
                }
            }
            total += e.abs();
        }
        total
    }

    /// (5.17), (5.22) against the processed energy of `damper_outputs`' `f_d`, and (5.28)
    /// against that of its `f_a`, to 1e-6 (Table 5.2 damper, the Table 3.1 one).
    #[test]
    fn equivalent_coefficients_match_quadrature_of_the_processed_energy() {
        let table_5_2 = DamperParams {
            m: 935.8,
            k: 39920.0,
            A_p: 2.51e-3,
            A_r: 3.14e-4,
            a_1: 3.14e-5,
            a_2: 3.14e-5,
            n: 2,
            p_a: 14e5,
            V_a: 1.9e-4,
            X_1: 0.0186,
            ..Default::default()
        };
        for p in [DamperParams::default(), table_5_2] {
            let eq = static_equilibrium(&p).unwrap();
            let F_0 = p.alpha() * p.p_12_0();
            for Z in [1e-4, 3e-3, 0.02, 0.1] {
                for omega in [2.0, 15.0, 60.0, 150.0] {
                    let (p, eq) = (&p, &eq);
                    let force = |model| {
                        move |z: f64, zdot: f64| {
                            damper_outputs(model, z, zdot, 0.0, p, eq).unwrap().f_d
                        }
                    };
                    let c_quad = |E: f64| E / (PI * omega * Z * Z);
                    let fixed = processed_energy(Z, omega, &[], force(DamperModel::FixedOrifice));
                    let c = fixed_orifice_equivalent_damping(p, Z, omega).unwrap();
                    assert!(rel(c, c_quad(fixed)) < 1e-6, "(5.17) Z={Z} w={omega}");
                    // The instants where |f_d| reaches F_0 ((5.20) from a velocity zero).
                    let v_0 = (F_0 / p.C()).sqrt();
                    let mut breaks = vec![];
                    if Z * omega > v_0 {
                        let th = (v_0 / (Z * omega)).acos();
                        for k in 0..4 {
                            let base = k as f64 * PI / 2.0;
                            breaks.extend([(base + th) / omega, (base + PI / 2.0 - th) / omega]);
                        }
                    }
                    let limited =
                        processed_energy(Z, omega, &breaks, force(DamperModel::PressureLimited));
                    let c = pressure_limited_equivalent_damping(p, Z, omega).unwrap();
                    assert!(rel(c, c_quad(limited)) < 1e-6, "(5.22) Z={Z} w={omega}");
                }
                let gas = processed_energy(Z, 7.0, &[], |z, _| {
                    damper_outputs(DamperModel::FixedOrifice, z, 0.0, 0.0, &p, &eq)
                        .unwrap()
                        .f_a
                });
                let k = gas_spring_equivalent_stiffness(&eq, &p, Z).unwrap();
                assert!(rel(k, gas / (2.0 * Z * Z)) < 1e-6, "(5.28) Z={Z}: {k}");
            }
        }
    }

    /// The limits of (5.22): below the limit exactly (5.17); far above it the friction damper
    /// `E = 4 F_0 Z`, `c_eq = 4 F_0 / (pi omega Z)`; the series and closed form of (5.28)
    /// agree where they meet; `k_eq(0)` is the linear gas stiffness.
    #[test]
    fn limits_of_5_22_and_5_28() {
        let (p, eq) = setup();
        let F_0 = p.alpha() * p.p_12_0();
        let Z = 0.03;
        let omega_limit = (F_0 / p.C()).sqrt() / Z;
        for f in [1e-3, 0.5, 0.999_999] {
            let omega = f * omega_limit;
            let (limited, fixed) = (
                pressure_limited_equivalent_damping(&p, Z, omega).unwrap(),
                fixed_orifice_equivalent_damping(&p, Z, omega).unwrap(),
            );
            assert!(rel(limited, fixed) < 1e-15, "{limited} vs {fixed}");
        }
        for f in [1e3, 1e5] {
            let omega = f * omega_limit;
            let c = pressure_limited_equivalent_damping(&p, Z, omega).unwrap();
            let friction = 4.0 * F_0 / (PI * omega * Z);
            assert!(
                rel(c, friction) < 1.0 / (f * f),
                "f = {f}: {c} vs {friction}"
            );
            assert!(c < fixed_orifice_equivalent_damping(&p, Z, omega).unwrap());
        }
        // Continuity at the onset and monotone decrease of c_eq above it (fixed Z).
        let below =
            pressure_limited_equivalent_damping(&p, Z, omega_limit * (1.0 - 1e-12)).unwrap();
        let above =
            pressure_limited_equivalent_damping(&p, Z, omega_limit * (1.0 + 1e-12)).unwrap();
        assert!(rel(above, below) < 1e-9);
        assert_eq!(
            pressure_limited_equivalent_damping(&p, 0.0, 10.0).unwrap(),
            0.0
        );
        let Z_switch = 0.01 * eq.V_0 / p.A_r;
        let series = gas_spring_equivalent_stiffness(&eq, &p, Z_switch * (1.0 - 1e-12)).unwrap();
        let closed = gas_spring_equivalent_stiffness(&eq, &p, Z_switch * (1.0 + 1e-12)).unwrap();
        assert!(rel(series, closed) < 1e-12, "{series} vs {closed}");
        let k_lin = p.gamma * eq.p_0 * p.A_r * p.A_r / eq.V_0;
        assert_eq!(
            gas_spring_equivalent_stiffness(&eq, &p, 0.0).unwrap(),
            k_lin
        );
    }
}
