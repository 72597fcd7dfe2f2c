//! Power spectral densities by Welch's method, for the random-road studies of chapter 5
//! (Figs. 5.15-5.22). The FFT is `rustfft`'s; the averaging is written here (a dozen lines,
//! no crate of the field offers it over plain slices).

use rustfft::{FftPlanner, num_complex::Complex};

/// One-sided PSD of `x` sampled at `fs` Hz by Welch's method: Hann-windowed segments of
/// `n` samples with 50 % overlap, each with its mean removed, averaged periodograms
/// scaled so that the PSD integrates to the variance (units of x^2 / Hz). Returns the
/// frequencies `k fs / n`, `k = 0..=n/2`, and the PSD; `None` if `x` is shorter than `n`
/// or `n < 8`.
pub fn welch(x: &[f64], fs: f64, n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    if n < 8 || x.len() < n || !(fs > 0.0) {
        return None;
    }
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos())
        .collect();
    let u: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
    let half = n / 2;
    let mut psd = vec![0.0; half + 1];
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    let step = n / 2;
    let mut segments = 0usize;
    let mut start = 0;
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for ((b, &v), &w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (k, p) in psd.iter_mut().enumerate() {
            *p += buf[k].norm_sqr();
        }
        segments += 1;
        start += step;
    }
    let scale = 1.0 / (fs * u * segments as f64);
    for (k, p) in psd.iter_mut().enumerate() {
        // one-sided: double every bin but DC and (for even n) Nyquist
        let twice = k != 0 && !(n % 2 == 0 && k == half);
        *p *= if twice { 2.0 * scale } else { scale };
    }
    let f = (0..=half).map(|k| k as f64 * fs / n as f64).collect();
    Some((f, psd))
}

/// `sqrt(integral of psd df)` over `[lo, hi]` (trapezoidal over the bins inside).
pub fn band_rms(f: &[f64], psd: &[f64], lo: f64, hi: f64) -> f64 {
    let mut s = 0.0;
    for k in 1..f.len() {
        if f[k - 1] >= lo && f[k] <= hi {
            s += 0.5 * (psd[k - 1] + psd[k]) * (f[k] - f[k - 1]);
        }
    }
    s.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Two sinusoids: the PSD peaks at their frequencies, and each peak's band integrates
    /// to its variance A^2 / 2 (Parseval).
    #[test]
    fn sinusoids_integrate_to_their_variance() {
        let (fs, n) = (200.0, 1024);
        let x: Vec<f64> = (0..20_000)
            .map(|i| {
                let t = i as f64 / fs;
                0.3 * (TAU * 5.0 * t).sin() + 0.1 * (TAU * 31.0 * t + 1.0).sin() + 2.0
            })
            .collect();
        let (f, p) = welch(&x, fs, n).unwrap();
        assert_eq!(f.len(), n / 2 + 1);
        assert!((f[1] - fs / n as f64).abs() < 1e-12);
        for (f0, a) in [(5.0, 0.3), (31.0, 0.1)] {
            let rms = band_rms(&f, &p, f0 - 1.0, f0 + 1.0);
            assert!(
                (rms / (a / 2f64.sqrt()) - 1.0).abs() < 0.01,
                "{f0} Hz: {rms}"
            );
        }
        // the mean (2.0) is removed; nothing between the lines
        assert!(band_rms(&f, &p, 10.0, 25.0) < 1e-3);
        assert!(welch(&x[..100], fs, n).is_none());
    }
}
