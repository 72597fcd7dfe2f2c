//! Road roughness PSD (5.33), (5.34) with Table 5.3, its band variance, the frequency bands
//! of the random road, and the front-rear spectral matrix with the wheelbase delay (5.35)-(5.38).
#![allow(non_snake_case)]

use nalgebra::Complex;

use super::*;

/// One-sided spatial PSD of road roughness s(mu) (m^3/cycle) (5.33):
/// S_0 (mu/mu_0)^(-w_1) for mu <= mu_0 and S_0 (mu/mu_0)^(-w_2) above, mu_0 = 1/(2 pi).
///
/// Reading: the thesis does not say one- or two-sided; we take s as one-sided (variance =
/// integral of s over mu from 0 to infinity), as in Dodds and Robson (thesis ref. 119),
/// whose form this is, and consistent with psi = sqrt(2) in (5.29). Returns 0 for mu <= 0.
pub fn spatial_psd(S_0: f64, w_1: f64, w_2: f64, mu: f64) -> f64 {
    if mu <= 0.0 {
        return 0.0;
    }
    let w = if mu <= MU_0 { w_1 } else { w_2 };
    S_0 * (mu / MU_0).powf(-w)
}

/// One-sided temporal PSD s(f) = s(mu)/v with mu = f/v (m^2/Hz) (5.34).
pub fn temporal_psd(S_0: f64, w_1: f64, w_2: f64, v: f64, f: f64) -> f64 {
    spatial_psd(S_0, w_1, w_2, f / v) / v
}

/// Integral of x^(-w) from x_a to x_b (0 < x_a <= x_b); exp_m1 keeps w -> 1 (ln) exact.
pub(super) fn power_law_integral(w: f64, x_a: f64, x_b: f64) -> f64 {
    let p = 1.0 - w;
    let ln_ratio = (x_b / x_a).ln();
    if p == 0.0 {
        ln_ratio
    } else {
        x_a.powf(p) * (p * ln_ratio).exp_m1() / p
    }
}

/// Variance (m^2) of the road between temporal frequencies f_a < f_b (Hz): the integral of
/// (5.34) over [f_a, f_b], which equals the integral of s(mu) over [f_a/v, f_b/v], in
/// closed form for the two power laws of (5.33). This is the bracket of (5.29).
pub fn band_variance(S_0: f64, w_1: f64, w_2: f64, v: f64, f_a: f64, f_b: f64) -> f64 {
    // In x = mu/mu_0: integral = S_0 mu_0 * integral of x^(-w) dx, split at the knee x = 1.
    let (x_a, x_b) = (f_a / (v * MU_0), f_b / (v * MU_0));
    let mut integral = 0.0;
    if x_a < 1.0 {
        integral += power_law_integral(w_1, x_a, x_b.min(1.0));
    }
    if x_b > 1.0 {
        integral += power_law_integral(w_2, x_a.max(1.0), x_b);
    }
    S_0 * MU_0 * integral
}

/// The `n` bands `(f_a, f_b)` of equal logarithmic width covering `[f_min, f_max]` (Hz), the
/// last one ending exactly at `f_max`: the bands of the random road's sinusoids (5.29) (their
/// frequencies are the geometric centres `sqrt(f_a f_b)`). Requires `0 < f_min < f_max`.
pub fn log_bands(f_min: f64, f_max: f64, n: usize) -> Vec<(f64, f64)> {
    let ln_span = (f_max / f_min).ln();
    let edge = |k: usize| f_min * (ln_span * k as f64 / n as f64).exp();
    (0..n)
        .map(|k| (edge(k), if k + 1 == n { f_max } else { edge(k + 1) }))
        .collect()
}

/// Temporal displacement spectral matrix of the front and rear road inputs (5.38),
/// `s(f) [[1, e^(-i 2 pi f tau)], [e^(i 2 pi f tau), 1]]`, for the auto-spectrum `s` (m^2/Hz)
/// at `f` (Hz) and the delay `tau = l_fr / v` (s) of the rear input (5.35)-(5.37).
///
/// Convention (`docs/thesis-readings.md#wheelbase-delay`): with the rear road
/// `x_12(t) = x_11(t - tau)` and frequency responses `H` to `e^(i omega t)`, the response
/// spectrum is `conj(H) S H^T` (5.32); (5.40) written `H S H^H` needs the transpose of this
/// matrix.
pub fn road_spectral_matrix(s: f64, f: f64, tau: f64) -> [[Complex<f64>; 2]; 2] {
    let e = Complex::from_polar(s, -TAU * f * tau);
    [[Complex::new(s, 0.0), e], [e.conj(), Complex::new(s, 0.0)]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psd_follows_table_5_3() {
        // At mu_0 the PSD equals s(mu_0); one decade below (above) it falls by 10^2.1 (10^1.4).
        let p = RoadParams::default();
        assert_eq!(spatial_psd(p.S_0, p.w_1, p.w_2, MU_0), 252.8e-6);
        assert!(
            (spatial_psd(p.S_0, p.w_1, p.w_2, MU_0 / 10.0) / p.S_0 - 10f64.powf(2.1)).abs() < 1e-9
        );
        assert!(
            (spatial_psd(p.S_0, p.w_1, p.w_2, MU_0 * 10.0) / p.S_0 - 10f64.powf(-1.4)).abs()
                < 1e-12
        );
        assert!(
            (temporal_psd(p.S_0, p.w_1, p.w_2, 20.0, 20.0 * MU_0) - p.S_0 / 20.0).abs() < 1e-18
        );
    }
}
