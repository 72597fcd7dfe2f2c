//! Helpers shared by the test modules of this folder.
#![allow(non_snake_case)]

use super::*;
use nalgebra::Matrix3;

pub(super) fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

pub(super) fn coil(R: f64, L: f64) -> ActuatorParams {
    ActuatorParams {
        control_mode: ControlMode::External,
        K_a: 40.0,
        R,
        L,
        K_e: 0.0,
        k_1: 0.0,
        k_2: 0.0,
        k_3: 0.0,
        k_4: 0.0,
        k_5: 0.0,
        k_6: 0.0,
        v_max: 0.0,
        i_max: 0.0,
    }
}

/// Steps `[0, h]` in `n` equal substeps with linearly interpolated inputs.
pub(super) fn advance_in_substeps(
    p: &ActuatorParams,
    i_0: f64,
    h: f64,
    n: usize,
    v: (f64, f64),
    zdot: (f64, f64),
) -> f64 {
    let mut state = ActuatorState { i_a: i_0 };
    let at = |pair: (f64, f64), j: usize| pair.0 + (pair.1 - pair.0) * (j as f64 / n as f64);
    for j in 0..n {
        state
            .advance_with_voltage(
                p,
                h / n as f64,
                at(v, j),
                at(v, j + 1),
                at(zdot, j),
                at(zdot, j + 1),
            )
            .unwrap();
    }
    state.i_a
}

/// Classical RK4 on L di/dt = drive(t) - R i.
pub(super) fn rk4(
    p: &ActuatorParams,
    i_0: f64,
    h: f64,
    n: usize,
    drive: impl Fn(f64) -> f64,
) -> f64 {
    let rate = |t: f64, i: f64| (drive(t) - p.R * i) / p.L;
    let dt = h / n as f64;
    let mut i = i_0;
    for j in 0..n {
        let t = j as f64 * dt;
        let k1 = rate(t, i);
        let k2 = rate(t + dt / 2.0, i + dt / 2.0 * k1);
        let k3 = rate(t + dt / 2.0, i + dt / 2.0 * k2);
        let k4 = rate(t + dt, i + dt * k3);
        i += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    i
}

/// Literal (2.20), with the thesis's `2 zeta (1 + zeta_z/zeta)` grouping.
pub(super) fn thesis_eq_2_20(zeta: f64, d: &NormalizedDesign, r: f64) -> f64 {
    let t = d.tau_prime;
    let num = ((1.0 + d.nu_z) - (2.0 * zeta * t + d.mu_z) * r * r).powi(2)
        + ((t + 2.0 * zeta * (1.0 + d.zeta_z / zeta)) * r).powi(2);
    let den = ((1.0 + d.nu_z + d.nu_x) - (2.0 * zeta * t + (1.0 + d.mu_z + d.mu_x)) * r * r)
        .powi(2)
        + ((t + 2.0 * zeta * (1.0 + d.zeta_x / zeta + d.zeta_z / zeta)) * r - t * r.powi(3))
            .powi(2);
    (num / den).sqrt()
}

/// Closed-loop state matrix of (2.11)-(2.15) with the base at rest (x = z), states
/// (z, xdot, i_a), built from the dimensional parameters, counter-emf included.
pub(super) fn closed_loop_matrix(p: &ActuatorParams, plant: &IsolatorPlant) -> Matrix3<f64> {
    let (m, k, c) = (plant.m, plant.k, plant.c);
    // xddot = (-k z - c xdot - K_a i)/m; v = (k1+k4) z + (k2+k5) xdot + (k3+k6) xddot.
    let xddot_row = [-k / m, -c / m, -p.K_a / m];
    let acc_gain = p.k_3 + p.k_6;
    let v_row = [
        p.k_1 + p.k_4 + acc_gain * xddot_row[0],
        p.k_2 + p.k_5 + acc_gain * xddot_row[1],
        acc_gain * xddot_row[2],
    ];
    Matrix3::new(
        0.0,
        1.0,
        0.0,
        xddot_row[0],
        xddot_row[1],
        xddot_row[2],
        v_row[0] / p.L,
        (v_row[1] + p.K_e) / p.L,
        (v_row[2] - p.R) / p.L,
    )
}
