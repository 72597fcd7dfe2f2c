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
    let cos_th_0 = (1.0 - F_0 / peak_force).sqrt(); // cos(asin(sqrt(F_0/c_2)/(Z omega)))
    Ok(4.0
        * (c_2 * Z.powi(3) * omega * omega * (2.0 / 3.0 - cos_th_0 + cos_th_0.powi(3) / 3.0)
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

/// Equivalent linear stiffness `k_eq = E_k / (2 Z^2)` (N/m) of the gas spring, (5.25), (5.28).
pub fn gas_spring_equivalent_stiffness(
    eq: &StaticEquilibrium,
    p: &DamperParams,
    Z: f64,
) -> PResult<f64> {
    require_positive("Z (displacement amplitude)", Z)?;
    Ok(gas_spring_processed_energy(eq, p, Z)? / (2.0 * Z * Z))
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
}
