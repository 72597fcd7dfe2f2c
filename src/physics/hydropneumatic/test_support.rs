//! Helpers shared by the test modules of the strut files.
#![allow(non_snake_case)]
#![allow(clippy::needless_range_loop)]

use super::*;

use nalgebra::DVector;

pub(super) fn struts(model: SuspensionModel) -> HydroStruts {
    HydroStruts::new(HydroParams::default(), model).expect("default parameters are valid")
}

pub(super) const ALL: [SuspensionModel; 5] = [
    SuspensionModel::Independent,
    SuspensionModel::Interconnected,
    SuspensionModel::TunableIdeal,
    SuspensionModel::TunableHigherOrder,
    SuspensionModel::InterconnectedCompliant,
];

/// Deterministic pseudo-random numbers in [-1, 1) (keeps the build free of extra crates).
pub(super) struct Lcg(pub(super) u64);
impl Lcg {
    pub(super) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

pub(super) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Quasi-static force of a deflection (flows settled): outputs at the quasi-static state.
pub(super) fn static_force(st: &HydroStruts, z_l: f64, z_r: f64) -> [f64; 2] {
    let y = st.quasi_static_state(z_l, z_r).unwrap();
    let o = st
        .outputs(
            &y,
            &StrutInputs {
                z_l,
                z_r,
                ..Default::default()
            },
        )
        .unwrap();
    [o.f_l, o.f_r]
}

/// Absolute gas pressure and volume at equilibrium of side `s`.
pub(super) fn gas_static(st: &HydroStruts, s: usize) -> (f64, f64) {
    let p = [st.statics.p_0l, st.statics.p_0r][s] + st.params.p_at;
    (p, [st.statics.V_0l, st.statics.V_0r][s])
}

/// TEST-ONLY fixed-step backward Euler with Newton on the analytic Jacobian, to get
/// trajectories of the stiff variants; the product integrates with `physics::stiff`.
pub(super) fn backward_euler(
    st: &HydroStruts,
    mut y: Vec<f64>,
    dt: f64,
    steps: usize,
    input: impl Fn(f64) -> StrutInputs,
) -> (Vec<f64>, StrutInputs) {
    let n = y.len();
    let tol: Vec<f64> = st.nominal_magnitudes().iter().map(|m| 1e-6 * m).collect();
    let mut u = input(0.0);
    for k in 0..steps {
        let t = (k + 1) as f64 * dt;
        u = input(t);
        let y_old = y.clone();
        for _ in 0..40 {
            let f = st.rhs(t, &y, &u).unwrap();
            let J = st.jacobian(t, &y, &u).unwrap();
            let r = DVector::from_fn(n, |i, _| y[i] - y_old[i] - dt * f[i]);
            let delta = (DMatrix::identity(n, n) - J * dt).lu().solve(&r).unwrap();
            for i in 0..n {
                y[i] -= delta[i];
            }
            if (0..n).all(|i| delta[i].abs() < 1e-3 * tol[i]) {
                break;
            }
        }
    }
    (y, u)
}

/// The antisymmetric roll input of the liquid-balance tests: z_l = -z_r = 0.02 sin(2 pi 2 t).
pub(super) fn roll_input(t: f64) -> StrutInputs {
    let (w, big_z) = (2.0 * std::f64::consts::PI * 2.0, 0.02);
    StrutInputs {
        z_l: big_z * (w * t).sin(),
        z_r: -big_z * (w * t).sin(),
        zdot_l: big_z * w * (w * t).cos(),
        zdot_r: -big_z * w * (w * t).cos(),
    }
}

pub(super) fn roll_ramp(t: f64) -> StrutInputs {
    // smooth ramp to a constant roll deflection of 0.02 m in 0.5 s (valves open on the way)
    let (d, T) = (0.02, 0.5);
    let (s, sdot) = if t < T {
        (
            0.5 * (1.0 - (std::f64::consts::PI * t / T).cos()),
            0.5 * std::f64::consts::PI / T * (std::f64::consts::PI * t / T).sin(),
        )
    } else {
        (1.0, 0.0)
    };
    StrutInputs {
        z_l: -d * s,
        z_r: d * s,
        zdot_l: -d * sdot,
        zdot_r: d * sdot,
    }
}
