//! Helpers shared by the test modules of this folder.
#![allow(non_snake_case)]

use super::*;

pub(super) fn random_params() -> RoadParams {
    // A smaller band than the default keeps the long-run tests fast in a debug build.
    RoadParams {
        road: RoadKind::Random,
        f_min: 0.5,
        f_max: 8.0,
        n_freq: 100,
        ..Default::default()
    }
}

/// Central differences of x and xdot against the analytic xdot and xddot.
pub(super) fn check_derivatives(profile: &RoadProfile, times: &[f64], h: f64, rel_tol: f64) {
    for &t in times {
        let (p, lo, hi) = (profile.eval(t), profile.eval(t - h), profile.eval(t + h));
        let xdot_fd = (hi.x_r - lo.x_r) / (2.0 * h);
        let xddot_fd = (hi.xdot_r - lo.xdot_r) / (2.0 * h);
        let scale_v = p.xdot_r.abs().max(1e-6);
        let scale_a = p.xddot_r.abs().max(1e-3);
        assert!(
            (xdot_fd - p.xdot_r).abs() <= rel_tol * scale_v,
            "t={t}: xdot {} vs fd {xdot_fd}",
            p.xdot_r
        );
        assert!(
            (xddot_fd - p.xddot_r).abs() <= rel_tol * scale_a,
            "t={t}: xddot {} vs fd {xddot_fd}",
            p.xddot_r
        );
    }
}

/// Independent truth: composite Simpson of the temporal PSD on a log grid.
pub(super) fn psd_integral(p: &RoadParams, f_a: f64, f_b: f64) -> f64 {
    let n = 20_000; // even
    let (la, lb) = (f_a.ln(), f_b.ln());
    let h = (lb - la) / n as f64;
    let g = |i: usize| {
        let f = (la + h * i as f64).exp();
        temporal_psd(p.S_0, p.w_1, p.w_2, p.v, f) * f // d f = f d(ln f)
    };
    let mut sum = g(0) + g(n);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i);
    }
    sum * h / 3.0
}

pub(super) fn sample(road: &RoadProfile, fs: f64, duration: f64) -> Vec<f64> {
    let n = (fs * duration) as usize;
    (0..n).map(|i| road.eval(i as f64 / fs).x_r).collect()
}
