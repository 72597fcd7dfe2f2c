//! Chapter-6 strut laws: gauge gas pressure, ideal pressure limiting, laminar pipes (6.42)-(6.44),
//! the strut force and the tuning rule. The laws shared with other chapters are in
//! [`crate::physics::elements`].
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;

/// Gauge gas pressure and its derivative `d p_3 / d V_23` for the swept volume `V_23`,
/// (6.70), (6.71), (6.119), (6.120) on absolute pressure; `V_3 = V_0 - V_23` (6.67).
/// (6.124) is read with the same form and sign as (6.123)
/// (`docs/thesis-readings.md#interconnected-areas`).
pub fn gas_pressure(
    p_0: f64,
    V_0: f64,
    V_23: f64,
    p_at: f64,
    gamma: f64,
    side: char,
) -> PResult<(f64, f64)> {
    let V_3 = V_0 - V_23;
    if !V_3.is_finite() || V_3 <= 0.0 {
        return Err(PhysicsError(format!(
            "V_3{side} = {V_3} m^3: gas volume collapsed (V_0{side} = {V_0} m^3, V_23{side} = {V_23} m^3)"
        )));
    }
    let (p_abs, dp_dV_3) = polytropic_pressure_at_change(p_0 + p_at, V_0, -V_23, gamma);
    Ok((p_abs - p_at, -dp_dV_3))
}

/// Ideal pressure limiting of the orifice drop, the analogue of (3.31) for the valves
/// between chambers II and III (§6.5): `p_23` is held at `p_23_0 sgn(p_23)` once exceeded.
pub fn pressure_limited_drop(p_23: f64, p_23_0: f64) -> f64 {
    p_23.clamp(-p_23_0, p_23_0)
}

/// Laminar conductance of one connecting pipe, m^3/(s Pa): `pi D^4 / (128 mu L)` (6.42).
pub fn pipe_conductance(D: f64, mu: f64, L: f64) -> f64 {
    std::f64::consts::PI * D.powi(4) / (128.0 * mu * L)
}

/// Pipe Reynolds number (6.44): `R = 4 rho |Q| / (pi mu D)`.
pub fn pipe_reynolds(Q: f64, rho: f64, mu: f64, D: f64) -> f64 {
    4.0 * rho * Q.abs() / (std::f64::consts::PI * mu * D)
}

/// Dynamic strut force, positive in tension, from the pressures acting on the piston:
/// `-[(p_2 - p_20) A_c - (p_1 - p_10)(A_c - A_r)]`, i.e. minus (6.25), (6.78), (6.79)
/// (with (6.79)'s last area read as `A_cr - A_rr`, `docs/thesis-readings.md#interconnected-areas`) and (6.125), (6.126) with the
/// static push removed. For the independent strut chamber I is vented: `p_1 = p_10 = 0`.
pub fn strut_tension_force(p_2: f64, p_20: f64, p_1: f64, p_10: f64, A_c: f64, A_r: f64) -> f64 {
    -((p_2 - p_20) * A_c - (p_1 - p_10) * (A_c - A_r))
}

/// Limiting pressure of the strut-to-accumulator valves from the tuning rule (derived here
/// in the spirit of (3.35)-(3.37); the thesis states no rule for chapter 6):
///
/// `p_23_0 = nu k X_1 / alpha = nu gamma (p_0 + p_at) alpha X_1 / V_0`.
///
/// Derivation. For an SDOF isolator of stiffness `k` the linear damping force at resonance is
/// `2 beta_eq sqrt(m k) |zdot| = sqrt(m k) omega_n X_1 = k X_1` by (3.35); limiting the
/// damping force `alpha p_12` to this value gives (3.36), and the tuning factor (3.37). For
/// one interconnected strut in bounce (`z_l = z_r`, the ride mode the valves are meant to
/// tune), (6.59) gives `Q_23 = -A_r zdot` and (6.82) gives the orifice force
/// `p_23 A_c - p_23 (A_c - A_r) = alpha p_23` with `alpha = A_r`; linearizing (6.70), (6.72)
/// with `V_23 = -A_r z` gives the gas stiffness `k = gamma (p_0 + p_at) A_r^2 / V_0`. So the
/// limit is `nu` times the gas-pressure change caused by a strut deflection `X_1`.
/// For an independent strut the same rule holds with `alpha = A_c`.
pub fn tuned_limiting_pressure(
    nu: f64,
    gamma: f64,
    p_0: f64,
    p_at: f64,
    V_0: f64,
    alpha: f64,
    X_1: f64,
) -> f64 {
    nu * gamma * (p_0 + p_at) * alpha * X_1 / V_0
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn tuning_rule_limits_the_drop_to_nu_times_the_gas_pressure_change_of_x_1() {
        let st = struts(SuspensionModel::TunableHigherOrder);
        let (p_abs, V_0) = gas_static(&st, 0);
        let dp_gas = st.params.gamma * p_abs * st.params.A_rl * st.params.X_1 / V_0;
        assert!(
            rel(st.p_23_0[0], dp_gas) < 1e-12 && (st.p_23_0[0] - 1.006e5).abs() < 1e3,
            "{}",
            st.p_23_0[0]
        );
        assert!(rel(st.Y_0[0], st.p_23_0[0] * 5.5e-4 / 3000.0) < 1e-12); // (4.15)
        let set = HydroParams {
            p_23_0_set: 2e5,
            nu: 0.7,
            ..HydroParams::default()
        };
        assert_eq!(
            HydroStruts::new(set, SuspensionModel::TunableIdeal)
                .unwrap()
                .p_23_0,
            [2e5, 2e5]
        );
        let half = HydroParams {
            nu: 0.5,
            ..HydroParams::default()
        };
        let p_half = HydroStruts::new(half, SuspensionModel::TunableIdeal)
            .unwrap()
            .p_23_0[1];
        assert!(rel(p_half, 0.5 * st.p_23_0[1]) < 1e-12);
    }
}
