//! Road roughness PSD (5.33), (5.34) with Table 5.3, and its band variance.
#![allow(non_snake_case)]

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
