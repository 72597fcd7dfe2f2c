//! Road (base) displacement profiles of the thesis: harmonic input (ch. 3, 5.3.1, 6.7.2),
//! the rounded step (3.38)-(3.40), the half-round bump (5.10)-(5.11) and the random road
//! (5.29), (5.30), (5.33)-(5.38).
//!
//! Conventions (binding for the product): displacements are measured from static
//! equilibrium, vertical up positive, SI units. Every profile returns the displacement and
//! its exact analytic first and second time derivatives ([`RoadPoint`]); the profile is
//! evaluated at `t - delay` (the rear-wheel delay tau = l_fr / v of (5.36)).
//!
//! Use: `let road = RoadProfile::new(&params)?; let p = road.eval(t);`. The prepared
//! [`RoadProfile`] is a pure function of its [`RoadParams`] (the random phases come from a
//! seeded ChaCha8 generator), so rebuilding it from the same parameters gives the same bits.
#![allow(non_snake_case)]

use std::f64::consts::{PI, TAU};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};

mod psd;
mod shapes;
#[cfg(test)]
mod test_support;
mod trig;

pub use psd::*;
pub use shapes::*;
use trig::*;

/// Reference spatial frequency mu_0 = 1 / (2 pi) cycles/m of the road PSD (5.33).
pub const MU_0: f64 = 1.0 / (2.0 * PI);

/// Largest accepted number of random-road sinusoids (a guard against absurd memory use).
pub const N_FREQ_MAX: u32 = 100_000;

crate::param_enum! {
    /// Which profile the road produces (the FMU parameter `road`, items numbered from 1).
    pub enum RoadKind: "RoadKind", "Road input under the tire" {
        /// x_r = 0.
        Flat = "flat", "No excitation";
        /// X_1 sin(phase), fixed frequency or logarithmic sweep.
        Harmonic = "harmonic", "X_1 sin(2 pi f t), optional logarithmic sweep to f_end over t_sweep";
        /// Rounded step (3.38).
        RoundedStep = "rounded_step", "Rounded step (3.38)";
        /// Half-round bump of radius r (5.10), (5.11).
        HalfRoundBump = "half_round_bump", "Half-round bump (5.10, 5.11) with filleted edges";
        /// Random road, sum of sinusoids (5.29), (5.30) with the PSD (5.33), (5.34).
        Random = "random", "Random road from the PSD (5.33, 5.34), sum of sinusoids (5.29, 5.30)";
        /// The FMU passes its inputs through; [`RoadProfile::eval`] returns zeros.
        External = "external", "Road taken from the inputs x_r_in, xdot_r_in";
    }
}

crate::params! {
    /// Parameters of all road profiles; only those of the selected `road` are used.
    ///
    /// Defaults (thesis values where the thesis gives one):
    /// - `road` = Flat (no excitation until a kind is chosen).
    /// - `X_1` = 0.0186 m, the harmonic amplitude of section 5.3.1; `f_exc` = 1 Hz (the thesis
    ///   sweeps frequency and gives no single value; 1 Hz is near the 1.08 Hz sprung-mass
    ///   resonance of 5.3.1); no sweep (`f_end` = 0, `t_sweep` = 0).
    /// - `X_max` = 0.025 m (X_1r of section 6.7.1), `eta` = 10 (sections 3.8, 4, 6.7.1),
    ///   `omega_n` = sqrt(k/m) = sqrt(4000/65) = 7.845 rad/s (Table 3.1).
    /// - `r` = 0.1016 m, `u_0` = -0.2524 m (section 5.3.2); `v` = 20 m/s (Table 5.3; section
    ///   5.3.2 uses 10 and 5 m/s for the bump); `r_f` = 0.01 m (fillet, not in the thesis).
    /// - `S_0` = 252.8e-6 m^3/cycle, `w_1` = 2.1, `w_2` = 1.4 (Table 5.3); `f_min` = 0.5 Hz,
    ///   `f_max` = 25 Hz, `n_freq` = 200, `seed` = 1 (not in the thesis: the band covers the
    ///   1-10 Hz range the thesis discusses and the 9.5 Hz unsprung resonance of 5.5.2).
    ///   `n_freq` and `seed` are i32 (the FMI Integer); [`RoadParams::validate`] checks
    ///   `n_freq`, the seed's bits are used as given.
    /// - `delay` = 0 s (front wheel; a rear wheel uses [`wheelbase_delay`]).
    pub struct RoadParams {
        road: RoadKind = RoadKind::Flat, "", "Road input under the tire";
        X_1: f64 = 0.0186, "m", "Harmonic amplitude (section 5.3.1)", min = 0.0;
        f_exc: f64 = 1.0, "Hz", "Harmonic frequency, or start frequency of the sweep", min = 0.0;
        f_end: f64 = 0.0, "Hz", "End frequency of a logarithmic sweep (0: no sweep)", min = 0.0;
        t_sweep: f64 = 0.0, "s", "Duration of the logarithmic sweep (0: no sweep)", min = 0.0;
        X_max: f64 = 0.025, "m", "Rounded step height (3.38)", min = 0.0;
        eta: f64 = 10.0, "", "Shock severity parameter of the rounded step (3.38)", min = crate::params::POSITIVE;
        omega_n: f64 = table_3_1_omega_n(), "rad/s", "Natural frequency scaling the rounded step (3.38); default sqrt(k/m) of Table 3.1", min = crate::params::POSITIVE;
        r: f64 = 0.1016, "m", "Half-round bump radius (5.11)", min = crate::params::POSITIVE;
        u_0: f64 = -0.2524, "m", "Initial position of the contact point relative to the bump centre (5.10)";
        v: f64 = 20.0, "m/s", "Vehicle speed (5.10, 5.34, 5.36)", min = crate::params::POSITIVE;
        r_f: f64 = 0.01, "m", "Radius of the tangent fillet rounding the bump edges (not in the thesis: keeps the slope finite)", min = crate::params::POSITIVE;
        S_0: f64 = 252.8e-6, "m3/cycle", "Road roughness coefficient s(mu_0) (5.33, Table 5.3)", min = 0.0;
        w_1: f64 = 2.1, "", "Waviness exponent below mu_0 (5.33, Table 5.3)";
        w_2: f64 = 1.4, "", "Waviness exponent above mu_0 (5.33, Table 5.3)";
        f_min: f64 = 0.5, "Hz", "Lowest temporal frequency of the random road", min = crate::params::POSITIVE;
        f_max: f64 = 25.0, "Hz", "Highest temporal frequency of the random road";
        n_freq: i32 = 200, "", "Number of sinusoids of the random road (5.30)", min = 1, max = N_FREQ_MAX;
        seed: i32 = 1, "", "Seed of the random phases";
        delay: f64 = 0.0, "s", "The profile is evaluated at t - delay (rear wheel following the front, 5.36)";
    }
}

/// sqrt(k/m) of the single-degree-of-freedom isolator of Table 3.1 (its defaults are those of
/// [`SdofParams`](crate::physics::bodies::SdofParams)): the rounded step's default omega_n.
fn table_3_1_omega_n() -> f64 {
    let p = crate::physics::bodies::SdofParams::default();
    (p.k / p.m).sqrt()
}

impl RoadParams {
    /// Checks every field is finite, amplitudes are non-negative, and the fields the selected
    /// `road` uses are consistent (e.g. v > 0 for the bump and the random road).
    pub fn validate(&self) -> PResult<()> {
        // Checked whatever the road kind (the FMU's n_freq must always be meaningful).
        if !(1..=N_FREQ_MAX as i32).contains(&self.n_freq) {
            return Err(PhysicsError(format!(
                "n_freq = {}: must be between 1 and {N_FREQ_MAX}",
                self.n_freq
            )));
        }
        for (name, value) in [
            ("u_0", self.u_0),
            ("v", self.v),
            ("w_1", self.w_1),
            ("w_2", self.w_2),
            ("delay", self.delay),
            ("eta", self.eta),
            ("omega_n", self.omega_n),
            ("r", self.r),
            ("r_f", self.r_f),
            ("f_min", self.f_min),
            ("f_max", self.f_max),
        ] {
            require_finite(name, value)?;
        }
        for (name, value) in [
            ("X_1", self.X_1),
            ("f_exc", self.f_exc),
            ("f_end", self.f_end),
            ("t_sweep", self.t_sweep),
            ("X_max", self.X_max),
            ("S_0", self.S_0),
        ] {
            require_non_negative(name, value)?;
        }
        match self.road {
            RoadKind::Flat | RoadKind::External => {}
            RoadKind::Harmonic => {
                if self.sweep_active() {
                    require_positive("f_exc", self.f_exc).map_err(|e| {
                        PhysicsError(format!("{e} (a logarithmic sweep starts at f_exc)"))
                    })?;
                }
            }
            RoadKind::RoundedStep => {
                require_positive("eta", self.eta)?;
                require_positive("omega_n", self.omega_n)?;
            }
            RoadKind::HalfRoundBump => {
                require_positive("r", self.r)?;
                require_positive("r_f", self.r_f).map_err(|e| {
                    PhysicsError(format!("{e} (the bump edge fillet keeps the slope finite)"))
                })?;
                require_positive("v", self.v)?;
            }
            RoadKind::Random => {
                require_positive("v", self.v)?;
                require_positive("f_min", self.f_min)?;
                if self.f_min >= self.f_max {
                    return Err(PhysicsError(format!(
                        "f_min = {} Hz, f_max = {} Hz: f_min must be below f_max",
                        self.f_min, self.f_max
                    )));
                }
            }
        }
        Ok(())
    }

    /// True when the harmonic input is a logarithmic sweep (f_end > 0 and t_sweep > 0).
    pub fn sweep_active(&self) -> bool {
        self.f_end > 0.0 && self.t_sweep > 0.0
    }
}

/// Road displacement x_r (m), velocity xdot_r (m/s) and acceleration xddot_r (m/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RoadPoint {
    pub x_r: f64,
    pub xdot_r: f64,
    pub xddot_r: f64,
}

/// Sinusoids of the random road in structure-of-arrays form (for a tight eval loop).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
struct SineSeries {
    /// Temporal frequencies f_j (Hz).
    f: Vec<f64>,
    /// Phases as fractions of a cycle, uniform in [0, 1).
    phase_cycles: Vec<f64>,
    /// Amplitudes X_1(omega_j) of (5.29) (m).
    amplitude: Vec<f64>,
    /// X_1 omega_j (m/s) and X_1 omega_j^2 (m/s^2), precomputed for the derivatives.
    amplitude_omega: Vec<f64>,
    amplitude_omega2: Vec<f64>,
}

/// A road profile ready to evaluate; holds the random road's sinusoids.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoadProfile {
    params: RoadParams,
    sines: SineSeries,
}

impl RoadProfile {
    /// Validates `params` and, for the random road, discretizes the PSD (5.29).
    ///
    /// Random road: [f_min, f_max] is cut into n_freq bands of equal logarithmic width
    /// (so every octave holds the same number of sinusoids, and the low frequencies where
    /// the PSD is steep are well resolved). Sinusoid j sits at the band's geometric centre
    /// f_j with amplitude X_j = sqrt(2 * integral of s(f) over the band), i.e. (5.29) with
    /// psi = sqrt(2) for the one-sided PSD, so sum X_j^2/2 equals the PSD integral over
    /// [f_min, f_max] exactly. Deviation from (5.30): the thesis sign pattern (-1)^j is
    /// replaced by independent phases uniform in [0, 2 pi) (ChaCha8Rng from `seed`), which
    /// makes the synthesized road stationary rather than coherent at t = 0.
    pub fn new(params: &RoadParams) -> PResult<Self> {
        params.validate()?;
        let mut sines = SineSeries::default();
        if params.road == RoadKind::Random {
            // The seed's 32 bits as given (a negative FMI Integer is a valid seed).
            let mut rng = ChaCha8Rng::seed_from_u64(params.seed as u32 as u64);
            for (f_a, f_b) in log_bands(params.f_min, params.f_max, params.n_freq as usize) {
                let variance =
                    band_variance(params.S_0, params.w_1, params.w_2, params.v, f_a, f_b);
                let amplitude = (2.0 * variance).sqrt();
                let f = (f_a * f_b).sqrt();
                let omega = TAU * f;
                // 53 random bits -> uniform in [0, 1).
                let phase = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                sines.f.push(f);
                sines.phase_cycles.push(phase);
                sines.amplitude.push(amplitude);
                sines.amplitude_omega.push(amplitude * omega);
                sines.amplitude_omega2.push(amplitude * omega * omega);
            }
        }
        Ok(RoadProfile {
            params: params.clone(),
            sines,
        })
    }

    /// The parameters this profile was built from.
    pub fn params(&self) -> &RoadParams {
        &self.params
    }

    /// Frequencies (Hz), amplitudes (m) and phases (rad) of the random road's sinusoids
    /// (empty for the other kinds).
    pub fn sinusoids(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let s = &self.sines;
        (0..s.f.len()).map(move |j| (s.f[j], s.amplitude[j], TAU * s.phase_cycles[j]))
    }

    /// Displacement, velocity and acceleration of the road at time t (evaluated at t - delay).
    /// External road: zeros (the FMU takes the road from its inputs).
    pub fn eval(&self, t: f64) -> RoadPoint {
        let p = &self.params;
        let t = t - p.delay;
        match p.road {
            RoadKind::Flat | RoadKind::External => RoadPoint::default(),
            RoadKind::Harmonic => harmonic(p.X_1, p.f_exc, p.f_end, p.t_sweep, t),
            RoadKind::RoundedStep => rounded_step(p.X_max, p.eta, p.omega_n, t),
            RoadKind::HalfRoundBump => half_round_bump(p.r, p.r_f, p.u_0, p.v, t),
            RoadKind::Random => self.random_road(t),
        }
    }

    /// Sum of sinusoids (5.30) with random phases: x = sum X_j sin(2 pi (f_j t + phase_j)).
    /// Works in blocks: a map loop (sin, cos of each term, which the compiler vectorizes)
    /// then a sum into LANES interleaved partial sums (floating-point addition is not
    /// reassociated by the compiler); the summation order is fixed, so results are
    /// deterministic.
    fn random_road(&self, t: f64) -> RoadPoint {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked at run time just above).
            return unsafe { self.random_road_avx2(t) };
        }
        self.random_road_portable(t)
    }

    /// The same code compiled for 4-wide AVX2 vectors. No FMA is enabled, so every
    /// operation rounds as in the portable version: results are bit-identical.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn random_road_avx2(&self, t: f64) -> RoadPoint {
        self.random_road_portable(t)
    }

    #[inline(always)]
    fn random_road_portable(&self, t: f64) -> RoadPoint {
        const BLOCK: usize = 64;
        const LANES: usize = 4;
        let s = &self.sines;
        let (mut x, mut xdot, mut xddot) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let (mut sin_buf, mut cos_buf) = ([0.0; BLOCK], [0.0; BLOCK]);
        for start in (0..s.f.len()).step_by(BLOCK) {
            let end = (start + BLOCK).min(s.f.len());
            let m = end - start;
            let (f, ph) = (&s.f[start..end], &s.phase_cycles[start..end]);
            for j in 0..m {
                (sin_buf[j], cos_buf[j]) = sin_cos_turns(f[j] * t + ph[j]);
            }
            let (a, aw, aw2) = (
                &s.amplitude[start..end],
                &s.amplitude_omega[start..end],
                &s.amplitude_omega2[start..end],
            );
            for j in 0..m {
                let lane = j % LANES;
                x[lane] += a[j] * sin_buf[j];
                xdot[lane] += aw[j] * cos_buf[j];
                xddot[lane] -= aw2[j] * sin_buf[j];
            }
        }
        let sum = |v: [f64; LANES]| (v[0] + v[1]) + (v[2] + v[3]);
        RoadPoint {
            x_r: sum(x),
            xdot_r: sum(xdot),
            xddot_r: sum(xddot),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::*;
    use super::*;
    use crate::params::ParamEnum;
    use rustfft::{FftPlanner, num_complex::Complex};

    #[test]
    fn random_road_reproducible_and_seeded() {
        let p = random_params();
        let a = RoadProfile::new(&p).unwrap();
        let b = RoadProfile::new(&p).unwrap();
        let c = RoadProfile::new(&RoadParams {
            seed: 2,
            ..p.clone()
        })
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(a.eval(12.3), b.eval(12.3));
        assert!((a.eval(12.3).x_r - c.eval(12.3).x_r).abs() > 1e-6);
        for (_, _, phase) in a.sinusoids() {
            assert!((0.0..TAU).contains(&phase));
        }
        // Serialization round trip is bit exact (the FMU may store the profile).
        let bytes = postcard::to_stdvec(&a).unwrap();
        let back: RoadProfile = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(back, a);
        check_derivatives(&a, &[0.0, 1.234, 100.5], 1e-6, 1e-5);
        // The dispatched (possibly AVX2) and portable paths agree to the bit.
        for t in [0.0, 0.77, 1e4 + 0.3] {
            assert_eq!(a.eval(t), a.random_road_portable(t));
        }
        // Against a plain textbook sum with std sin/cos.
        let t = 345.678;
        let plain: f64 = a
            .sinusoids()
            .map(|(f, amp, ph)| amp * (TAU * f * t + ph).sin())
            .sum();
        assert!(
            (a.eval(t).x_r - plain).abs() < 1e-12,
            "{} vs {plain}",
            a.eval(t).x_r
        );
    }

    #[test]
    fn random_road_variance_equals_psd_integral() {
        let p = random_params();
        let road = RoadProfile::new(&p).unwrap();
        let truth = psd_integral(&p, p.f_min, p.f_max);
        // Closed-form bands (5.29) reproduce the quadrature, including across the knee
        // f = v mu_0 = 3.18 Hz.
        let sum_half_sq: f64 = road.sinusoids().map(|(_, a, _)| a * a / 2.0).sum();
        assert!(
            (sum_half_sq - truth).abs() < 1e-8 * truth,
            "{sum_half_sq} vs {truth}"
        );
        // Time-averaged variance over 2000 s.
        let x = sample(&road, 32.0, 2000.0);
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64;
        assert!(
            (var / truth - 1.0).abs() < 0.03,
            "variance {var} vs {truth}"
        );
        // w = 1 closed form (log) against quadrature.
        let q = RoadParams {
            w_1: 1.0,
            w_2: 1.0 + 1e-13,
            ..p.clone()
        };
        let b = band_variance(q.S_0, q.w_1, q.w_2, q.v, 0.7, 6.0);
        assert!((b / psd_integral(&q, 0.7, 6.0) - 1.0).abs() < 1e-8);
    }

    #[test]
    fn random_road_welch_psd_matches_in_octaves() {
        let p = random_params();
        let road = RoadProfile::new(&p).unwrap();
        let fs = 32.0;
        let x = sample(&road, fs, 2000.0);
        // Welch: Hann windows of 4096 samples (df = 1/128 Hz), 50 % overlap, one-sided.
        let nseg = 4096;
        let window: Vec<f64> = (0..nseg)
            .map(|i| 0.5 - 0.5 * (TAU * i as f64 / nseg as f64).cos())
            .collect();
        let w_energy: f64 = window.iter().map(|w| w * w).sum();
        let fft = FftPlanner::<f64>::new().plan_fft_forward(nseg);
        let mut psd = vec![0.0; nseg / 2 + 1];
        let mut segments = 0;
        let mut start = 0;
        while start + nseg <= x.len() {
            let mut buf: Vec<Complex<f64>> = (0..nseg)
                .map(|i| Complex::new(x[start + i] * window[i], 0.0))
                .collect();
            fft.process(&mut buf);
            for (k, value) in psd.iter_mut().enumerate() {
                *value += 2.0 * buf[k].norm_sqr() / (fs * w_energy);
            }
            segments += 1;
            start += nseg / 2;
        }
        let df = fs / nseg as f64;
        let mut f_lo = p.f_min;
        while f_lo * 2.0 <= p.f_max * (1.0 + 1e-12) {
            let f_hi = f_lo * 2.0;
            let estimate: f64 = (0..psd.len())
                .filter(|&k| (k as f64 * df) >= f_lo && (k as f64 * df) < f_hi)
                .map(|k| psd[k] / segments as f64 * df)
                .sum();
            let truth = psd_integral(&p, f_lo, f_hi);
            assert!(
                (estimate / truth - 1.0).abs() < 0.2,
                "octave {f_lo}-{f_hi} Hz: {estimate} vs {truth}"
            );
            f_lo = f_hi;
        }
    }

    #[test]
    fn validation_names_the_variable() {
        let bad = |p: RoadParams, name: &str| {
            let e = RoadProfile::new(&p).unwrap_err().0;
            assert!(e.starts_with(name), "expected '{name}' in: {e}");
        };
        let d = RoadParams::default();
        bad(
            RoadParams {
                road: RoadKind::HalfRoundBump,
                v: 0.0,
                ..d.clone()
            },
            "v = 0",
        );
        bad(
            RoadParams {
                road: RoadKind::Random,
                v: -3.0,
                ..d.clone()
            },
            "v = -3",
        );
        bad(
            RoadParams {
                road: RoadKind::Random,
                f_min: 30.0,
                ..d.clone()
            },
            "f_min = 30",
        );
        bad(
            RoadParams {
                road: RoadKind::Random,
                n_freq: 0,
                ..d.clone()
            },
            "n_freq = 0",
        );
        bad(
            RoadParams {
                road: RoadKind::HalfRoundBump,
                r: 0.0,
                ..d.clone()
            },
            "r = 0",
        );
        bad(
            RoadParams {
                road: RoadKind::HalfRoundBump,
                r_f: 0.0,
                ..d.clone()
            },
            "r_f = 0",
        );
        bad(
            RoadParams {
                road: RoadKind::RoundedStep,
                omega_n: -1.0,
                ..d.clone()
            },
            "omega_n = -1",
        );
        bad(
            RoadParams {
                X_1: -0.1,
                ..d.clone()
            },
            "X_1 = -0.1",
        );
        bad(
            RoadParams {
                X_max: -1.0,
                ..d.clone()
            },
            "X_max = -1",
        );
        bad(
            RoadParams {
                delay: f64::NAN,
                ..d.clone()
            },
            "delay = NaN",
        );
        bad(
            RoadParams {
                S_0: f64::INFINITY,
                ..d.clone()
            },
            "S_0 = inf",
        );
        bad(
            RoadParams {
                road: RoadKind::Harmonic,
                f_exc: 0.0,
                f_end: 5.0,
                t_sweep: 10.0,
                ..d.clone()
            },
            "f_exc = 0",
        );
        bad(
            RoadParams {
                n_freq: -3,
                ..d.clone()
            },
            "n_freq = -3: must be between 1 and 100000",
        );
        assert_eq!(RoadKind::from_index(7), None);
        assert_eq!(RoadKind::from_index(0), None);
        for code in 1..=6 {
            let kind = RoadKind::from_index(code).unwrap();
            assert_eq!(kind.index(), code);
            let profile = RoadProfile::new(&RoadParams {
                road: kind,
                ..d.clone()
            })
            .unwrap();
            let q = profile.eval(0.3);
            assert!(q.x_r.is_finite() && q.xdot_r.is_finite() && q.xddot_r.is_finite());
        }
        assert_eq!(
            RoadProfile::new(&RoadParams {
                road: RoadKind::External,
                ..d
            })
            .unwrap()
            .eval(1.0),
            RoadPoint::default()
        );
    }
}
