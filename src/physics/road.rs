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

/// Reference spatial frequency mu_0 = 1 / (2 pi) cycles/m of the road PSD (5.33).
pub const MU_0: f64 = 1.0 / (2.0 * PI);

/// Largest accepted number of random-road sinusoids (a guard against absurd memory use).
pub const N_FREQ_MAX: u32 = 100_000;

/// Which profile the road produces. The integer codes are those of the FMU parameter `road`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RoadKind {
    /// 1: x_r = 0.
    Flat = 1,
    /// 2: X_1 sin(phase), fixed frequency or logarithmic sweep.
    Harmonic = 2,
    /// 3: rounded step (3.38).
    RoundedStep = 3,
    /// 4: half-round bump of radius r (5.10), (5.11).
    HalfRoundBump = 4,
    /// 5: random road, sum of sinusoids (5.29), (5.30) with the PSD (5.33), (5.34).
    Random = 5,
    /// 6: the FMU passes its inputs through; [`RoadProfile::eval`] returns zeros.
    External = 6,
}

impl RoadKind {
    /// The kind with FMU code `code` (1..=6), or an error naming `road`.
    pub fn from_code(code: i64) -> PResult<Self> {
        Ok(match code {
            1 => RoadKind::Flat,
            2 => RoadKind::Harmonic,
            3 => RoadKind::RoundedStep,
            4 => RoadKind::HalfRoundBump,
            5 => RoadKind::Random,
            6 => RoadKind::External,
            _ => {
                return Err(PhysicsError(format!(
                    "road = {code}: must be 1 (flat), 2 (harmonic), 3 (rounded step), \
                     4 (half-round bump), 5 (random) or 6 (external)"
                )));
            }
        })
    }

    /// The FMU code of this kind (1..=6).
    pub fn code(self) -> i64 {
        self as i64
    }
}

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
/// - `delay` = 0 s (front wheel; a rear wheel uses [`wheelbase_delay`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RoadParams {
    /// Selected profile.
    pub road: RoadKind,
    /// Harmonic amplitude X_1 (m).
    pub X_1: f64,
    /// Harmonic frequency, or sweep start frequency (Hz).
    pub f_exc: f64,
    /// Sweep end frequency (Hz); the sweep is active when `f_end > 0` and `t_sweep > 0`.
    pub f_end: f64,
    /// Duration of the logarithmic sweep from `f_exc` to `f_end` (s).
    pub t_sweep: f64,
    /// Rounded-step height X_max (m), (3.38).
    pub X_max: f64,
    /// Shock severity parameter eta (-), (3.38).
    pub eta: f64,
    /// Angular natural frequency omega_n scaling the rounded step (rad/s), (3.38).
    pub omega_n: f64,
    /// Bump radius r (m), (5.11).
    pub r: f64,
    /// Initial position u_0 of the contact point relative to the bump centre (m), (5.10).
    pub u_0: f64,
    /// Forward speed v (m/s), (5.10), (5.34), (5.36).
    pub v: f64,
    /// Radius of the concave tangent fillet at the bump edges (m); see [`half_round_bump`].
    pub r_f: f64,
    /// Roughness coefficient s(mu_0) (m^3/cycle), (5.33), Table 5.3.
    pub S_0: f64,
    /// Waviness exponent for mu <= mu_0 (-), (5.33).
    pub w_1: f64,
    /// Waviness exponent for mu > mu_0 (-), (5.33).
    pub w_2: f64,
    /// Lowest temporal frequency of the synthesized random road (Hz).
    pub f_min: f64,
    /// Highest temporal frequency of the synthesized random road (Hz).
    pub f_max: f64,
    /// Number of sinusoids N of (5.30).
    pub n_freq: u32,
    /// Seed of the random phases (ChaCha8).
    pub seed: u64,
    /// Time delay (s): the profile is evaluated at t - delay, (5.36).
    pub delay: f64,
}

impl Default for RoadParams {
    fn default() -> Self {
        RoadParams {
            road: RoadKind::Flat,
            X_1: 0.0186,
            f_exc: 1.0,
            f_end: 0.0,
            t_sweep: 0.0,
            X_max: 0.025,
            eta: 10.0,
            omega_n: (4000.0_f64 / 65.0).sqrt(),
            r: 0.1016,
            u_0: -0.2524,
            v: 20.0,
            r_f: 0.01,
            S_0: 252.8e-6,
            w_1: 2.1,
            w_2: 1.4,
            f_min: 0.5,
            f_max: 25.0,
            n_freq: 200,
            seed: 1,
            delay: 0.0,
        }
    }
}

impl RoadParams {
    /// Checks every field is finite, amplitudes are non-negative, and the fields the selected
    /// `road` uses are consistent (e.g. v > 0 for the bump and the random road).
    pub fn validate(&self) -> PResult<()> {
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
                if self.n_freq < 1 || self.n_freq > N_FREQ_MAX {
                    return Err(PhysicsError(format!(
                        "n_freq = {}: must be between 1 and {N_FREQ_MAX}",
                        self.n_freq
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

/// Rear-wheel time delay tau = l_fr / v (5.36), l_fr the wheelbase (m), v the speed (m/s).
pub fn wheelbase_delay(l_fr: f64, v: f64) -> PResult<f64> {
    require_non_negative("l_fr", l_fr)?;
    require_positive("v", v)?;
    Ok(l_fr / v)
}

/// Rounded step (3.38) with its derivatives (3.39), (3.40); zero for t < 0.
///
/// x_1 = X_max [1 - e^(-eta omega_n t) (1 + eta omega_n t)],
/// xdot_1 = X_max omega_n eta e^(-eta omega_n t) (eta omega_n t),
/// xddot_1 = X_max omega_n^2 eta^2 e^(-eta omega_n t) (1 - eta omega_n t).
/// (3.39) and (3.40) as printed are the exact derivatives of (3.38). The acceleration
/// jumps from 0 to X_max (eta omega_n)^2 at t = 0, as in the thesis. Peak velocity
/// X_max eta omega_n / e at t = 1/(eta omega_n).
pub fn rounded_step(X_max: f64, eta: f64, omega_n: f64, t: f64) -> RoadPoint {
    if t < 0.0 {
        return RoadPoint::default();
    }
    let a = eta * omega_n;
    let at = a * t;
    let decay = (-at).exp();
    RoadPoint {
        x_r: X_max * (1.0 - decay * (1.0 + at)),
        xdot_r: X_max * a * decay * at,
        xddot_r: X_max * a * a * decay * (1.0 - at),
    }
}

/// Phase phi (rad), angular frequency dphi/dt (rad/s) and d^2 phi/dt^2 of the harmonic input.
///
/// Fixed frequency: phi = 2 pi f_exc t. Logarithmic sweep (f_end > 0, t_sweep = T > 0):
/// f(t) = f_exc k^(t/T), k = f_end/f_exc, for 0 <= t <= T; f_exc before, f_end after. The
/// phase is the integral of 2 pi f, phi = 2 pi f_exc T (k^(t/T) - 1)/ln k (written with
/// expm1 so that k -> 1 is exact), so the profile is smooth; only d^2 phi/dt^2 jumps at 0, T.
pub fn harmonic_phase(f_exc: f64, f_end: f64, t_sweep: f64, t: f64) -> (f64, f64, f64) {
    let sweep = f_end > 0.0 && t_sweep > 0.0 && f_exc > 0.0 && f_end != f_exc;
    if !sweep || t <= 0.0 {
        return (TAU * f_exc * t, TAU * f_exc, 0.0);
    }
    let ln_k = (f_end / f_exc).ln();
    let sweep_phase = |s: f64| TAU * f_exc * t_sweep * (ln_k * s).exp_m1() / ln_k;
    if t <= t_sweep {
        let f = f_exc * (ln_k * t / t_sweep).exp();
        (sweep_phase(t / t_sweep), TAU * f, TAU * f * ln_k / t_sweep)
    } else {
        (
            sweep_phase(1.0) + TAU * f_end * (t - t_sweep),
            TAU * f_end,
            0.0,
        )
    }
}

/// Harmonic input x = X_1 sin(phi(t)) with phi of [`harmonic_phase`] (fixed frequency as in
/// sections 3.7, 5.3.1 and (6.3)'s right-tire input of 6.7.2, or a sweep); defined for all t.
pub fn harmonic(X_1: f64, f_exc: f64, f_end: f64, t_sweep: f64, t: f64) -> RoadPoint {
    let (phi, omega, omega_dot) = harmonic_phase(f_exc, f_end, t_sweep, t);
    let (s, c) = phi.sin_cos();
    RoadPoint {
        x_r: X_1 * s,
        xdot_r: X_1 * omega * c,
        xddot_r: X_1 * (omega_dot * c - omega * omega * s),
    }
}

/// Half-round bump (5.11) met at u(t) = u_0 + v t (5.10), with filleted edges.
///
/// The thesis profile sqrt(r^2 - u^2) has an infinite slope at u = +-r, so a point contact
/// would get an infinite velocity. Deviation: each edge is rounded by a concave circle of
/// radius r_f tangent to the ground and to the bump (what a rolling tire's envelope does,
/// with r_f much smaller than a tire radius). Its centre is at (|u| = u_c, x = r_f) with
/// u_c = sqrt(r^2 + 2 r r_f); it touches the bump at |u| = u_t = r u_c / (r + r_f) and the
/// ground at |u| = u_c. The profile equals (5.11) exactly for |u| <= u_t and |u| >= u_c;
/// in between x = r_f - sqrt(r_f^2 - (|u| - u_c)^2), which adds material in the corner
/// (height r r_f/(r + r_f) at u_t, r_f - sqrt(r_f^2 - (u_c - r)^2) at |u| = r). Slope and
/// velocity are continuous with maximum |dx/du| = u_c / r_f (11.1 for the defaults, i.e.
/// 111 m/s at v = 10 m/s: harmless for the thesis's undamped quarter-car tire, but a tire
/// damper c_t sees it; a larger r_f, of the order of the tire's envelope, softens it).
/// The acceleration jumps at u_t and u_c (curvature -1/r to +1/r_f to 0).
/// Requires r > 0, r_f > 0 (checked by [`RoadParams::validate`]).
pub fn half_round_bump(r: f64, r_f: f64, u_0: f64, v: f64, t: f64) -> RoadPoint {
    let u = u_0 + v * t;
    let abs_u = u.abs();
    let u_c = (r * r + 2.0 * r * r_f).sqrt();
    let u_t = r * u_c / (r + r_f);
    // (height, dx/du, d2x/du2) as functions of the contact coordinate u.
    let (x, dx_du, d2x_du2) = if abs_u >= u_c {
        (0.0, 0.0, 0.0)
    } else if abs_u <= u_t {
        // On the circle of (5.11): height >= r r_f/(r + r_f) > 0, so no division by zero.
        let h = (r * r - u * u).sqrt();
        (h, -u / h, -r * r / (h * h * h))
    } else {
        // On the fillet: w in [u_t - u_c, 0), root >= r_f^2/(r + r_f) > 0.
        let w = abs_u - u_c;
        let root = (r_f * r_f - w * w).sqrt();
        (
            r_f - root,
            u.signum() * w / root,
            r_f * r_f / (root * root * root),
        )
    };
    RoadPoint {
        x_r: x,
        xdot_r: dx_du * v,
        xddot_r: d2x_du2 * v * v,
    }
}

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
fn power_law_integral(w: f64, x_a: f64, x_b: f64) -> f64 {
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
            let n = params.n_freq as usize;
            let ln_span = (params.f_max / params.f_min).ln();
            let edge = |k: usize| params.f_min * (ln_span * k as f64 / n as f64).exp();
            let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
            for k in 0..n {
                let (f_a, f_b) = (
                    edge(k),
                    if k + 1 == n {
                        params.f_max
                    } else {
                        edge(k + 1)
                    },
                );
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

/// (sin 2 pi c, cos 2 pi c) for a phase c in cycles, to about 1 ulp.
///
/// Why not `f64::sin_cos`: the random road needs 200 of these per eval in well under 2 us,
/// and this branch-free form lets the compiler vectorize the loop. Reducing in cycles is
/// exact (c - round(c) has no rounding error), so no Cody-Waite pi splitting is needed;
/// the reduced angle |x| <= pi/4 goes through the fdlibm minimax kernels (__kernel_sin,
/// __kernel_cos). Rounding uses the 1.5 * 2^52 trick (round-to-nearest, no libm call);
/// phases with |c| >= 2^50 cycles (t > 1e13 s at 25 Hz) are treated as 0 so the result stays
/// finite. Tested against the standard library below.
#[inline(always)]
fn sin_cos_turns(c: f64) -> (f64, f64) {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    const S: [f64; 6] = [
        -1.666_666_666_666_663_2e-1,
        8.333_333_333_322_49e-3,
        -1.984_126_982_985_795e-4,
        2.755_731_370_707_006_8e-6,
        -2.505_076_025_340_686_3e-8,
        1.589_690_995_211_55e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_66e-2,
        -1.388_888_888_887_411e-3,
        2.480_158_728_947_673e-5,
        -2.755_731_435_139_066_3e-7,
        2.087_572_321_298_175e-9,
        -1.135_964_755_778_819_5e-11,
    ];
    let c = if c.abs() < 1.125_899_906_842_624e15 {
        c
    } else {
        0.0
    };
    let r = c - ((c + ROUND) - ROUND); // in [-1/2, 1/2], exact
    let quadrant = (4.0 * r + ROUND) - ROUND; // one of -2, -1, 0, 1, 2
    let x = TAU * (r - 0.25 * quadrant); // |x| <= pi/4
    let z = x * x;
    let sin = x + x * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos = 1.0 - 0.5 * z
        + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    // Quadrant q: odd q swaps sin and cos with sign q; even q multiplies both by 1 - q^2/2 (+-1).
    let q2 = quadrant * quadrant;
    let even_sign = 1.0 - 0.5 * q2;
    if q2 == 1.0 {
        (quadrant * cos, -quadrant * sin)
    } else {
        (even_sign * sin, even_sign * cos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustfft::{FftPlanner, num_complex::Complex};

    fn random_params() -> RoadParams {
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
    fn check_derivatives(profile: &RoadProfile, times: &[f64], h: f64, rel_tol: f64) {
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

    #[test]
    fn fast_sin_cos_matches_std() {
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let c = (i as f64) * 0.001_234_567 - 37.0 + (i as f64).sqrt() * 1e3;
            let (s, co) = sin_cos_turns(c);
            let (s_ref, c_ref) = (TAU * (c - c.round())).sin_cos();
            worst = worst.max((s - s_ref).abs()).max((co - c_ref).abs());
        }
        assert!(worst < 5e-16, "worst error {worst}");
        // Exact quadrant points.
        assert_eq!(sin_cos_turns(0.25), (1.0, sin_cos_turns(0.25).1));
        assert!(sin_cos_turns(0.25).1.abs() < 1e-16 && (sin_cos_turns(0.5).1 + 1.0).abs() < 1e-16);
    }

    #[test]
    fn rounded_step_matches_closed_forms() {
        let p = RoadParams {
            road: RoadKind::RoundedStep,
            ..Default::default()
        };
        let road = RoadProfile::new(&p).unwrap();
        let a = p.eta * p.omega_n;
        assert_eq!(road.eval(-1.0), RoadPoint::default());
        assert_eq!(road.eval(0.0).x_r, 0.0);
        assert!((road.eval(50.0 / a).x_r - p.X_max).abs() < 1e-12);
        // Peak velocity X_max a / e at t = 1/a; acceleration X_max a^2 at t = 0+,
        // minimum -X_max a^2 / e^2 at t = 2/a (from differentiating (3.39)).
        let (mut v_max, mut t_vmax, mut a_min) = (0.0_f64, 0.0, 0.0_f64);
        for i in 0..=100_000 {
            let t = i as f64 * 1e-4 / a;
            let q = road.eval(t);
            if q.xdot_r > v_max {
                (v_max, t_vmax) = (q.xdot_r, t);
            }
            a_min = a_min.min(q.xddot_r);
        }
        assert!((v_max - p.X_max * a / std::f64::consts::E).abs() < 1e-9 * v_max);
        assert!((t_vmax * a - 1.0).abs() < 2e-4);
        assert!((road.eval(0.0).xddot_r - p.X_max * a * a).abs() < 1e-9);
        assert!((a_min + p.X_max * a * a * (-2.0_f64).exp()).abs() < 1e-6 * p.X_max * a * a);
        let times: Vec<f64> = (1..40).map(|i| i as f64 * 0.1 / a).collect();
        check_derivatives(&road, &times, 1e-6 / a, 1e-6);
    }

    #[test]
    fn harmonic_fixed_and_sweep() {
        let p = RoadParams {
            road: RoadKind::Harmonic,
            f_exc: 1.5,
            X_1: 0.02,
            ..Default::default()
        };
        let road = RoadProfile::new(&p).unwrap();
        let t = 0.37;
        assert!((road.eval(t).x_r - 0.02 * (TAU * 1.5 * t).sin()).abs() < 1e-15);
        check_derivatives(&road, &[0.1, 0.5, 2.3], 1e-5, 1e-6);

        // Sweep 0.5 -> 8 Hz over 20 s: f(t) = f0 (f1/f0)^(t/T) from d phi/dt (finite diff).
        let (f0, f1, tt) = (0.5, 8.0, 20.0);
        let p = RoadParams {
            f_exc: f0,
            f_end: f1,
            t_sweep: tt,
            ..p
        };
        let road = RoadProfile::new(&p).unwrap();
        for &t in &[0.5, 5.0, 10.0, 19.5, 25.0] {
            let h = 1e-5;
            let f_fd = (harmonic_phase(f0, f1, tt, t + h).0 - harmonic_phase(f0, f1, tt, t - h).0)
                / (2.0 * h)
                / TAU;
            let f_expected = if t <= tt {
                f0 * (f1 / f0).powf(t / tt)
            } else {
                f1
            };
            assert!(
                (f_fd - f_expected).abs() < 1e-6 * f_expected,
                "t={t}: {f_fd} vs {f_expected}"
            );
        }
        check_derivatives(&road, &[0.5, 7.0, 15.0, 25.0], 1e-6, 1e-5);
        // Smooth at the sweep end: displacement and velocity continuous across t = T.
        // (Changes over the 2 ns gap are bounded by the derivatives: no jump on top.)
        let (before, after) = (road.eval(tt - 1e-9), road.eval(tt + 1e-9));
        let max_acc = before.xddot_r.abs().max(after.xddot_r.abs());
        assert!((before.x_r - after.x_r).abs() <= 2.1e-9 * before.xdot_r.abs() + 1e-15);
        assert!((before.xdot_r - after.xdot_r).abs() <= 2.1e-9 * max_acc + 1e-15);
        // Cycles in the sweep = integral of f = f0 T (k - 1)/ln k = 108.2; count zero crossings.
        let expected_cycles = f0 * tt * (f1 / f0 - 1.0) / (f1 / f0).ln();
        let (n, mut crossings) = (400_000, 0);
        let mut prev = road.eval(1e-9).x_r;
        for i in 1..=n {
            let x = road.eval(tt * i as f64 / n as f64).x_r;
            if (x > 0.0) != (prev > 0.0) {
                crossings += 1;
            }
            prev = x;
        }
        assert!(
            (crossings as f64 / 2.0 - expected_cycles).abs() <= 1.0,
            "{crossings} vs {expected_cycles}"
        );
    }

    #[test]
    fn bump_geometry_and_derivatives() {
        let p = RoadParams {
            road: RoadKind::HalfRoundBump,
            v: 10.0,
            ..Default::default()
        };
        let road = RoadProfile::new(&p).unwrap();
        let (r, r_f, v, u_0) = (p.r, p.r_f, p.v, p.u_0);
        let t_of = |u: f64| (u - u_0) / v;
        assert!((road.eval(t_of(0.0)).x_r - r).abs() < 1e-15); // crest
        let u_c = (r * r + 2.0 * r * r_f).sqrt();
        let u_t = r * u_c / (r + r_f);
        for u in [-0.3, -u_c - 1e-9, u_c + 1e-9, 0.2, 5.0] {
            assert_eq!(road.eval(t_of(u)), RoadPoint::default(), "u={u}");
        }
        for u in [-0.99 * u_t, -0.5 * r, 0.03, 0.9 * u_t] {
            let q = road.eval(t_of(u));
            assert!(
                (q.x_r - (r * r - u * u).sqrt()).abs() < 1e-12,
                "circle at u={u}"
            );
            // Point on the circle x^2 + u^2 = r^2, slope -u/x: velocity = v * slope.
            assert!((q.xdot_r - v * (-u / q.x_r)).abs() < 1e-9);
        }
        // Everything finite at the thesis edge u = +-r, and in the fillet.
        for i in 0..=2000 {
            let u = -u_c + 2.0 * u_c * i as f64 / 2000.0;
            let q = road.eval(t_of(u));
            assert!(q.x_r.is_finite() && q.xdot_r.is_finite() && q.xddot_r.is_finite());
            assert!(q.xdot_r.abs() <= v * u_c / r_f * (1.0 + 1e-12));
        }
        // Continuity of height and slope at the tangent points; fillet touches the ground.
        for u in [u_t, -u_t, u_c] {
            let (a, b) = (road.eval(t_of(u) - 1e-12), road.eval(t_of(u) + 1e-12));
            assert!(
                (a.x_r - b.x_r).abs() < 1e-9 && (a.xdot_r - b.xdot_r).abs() < 1e-3 * v,
                "u={u}"
            );
        }
        assert!((road.eval(t_of(u_t)).x_r - r * r_f / (r + r_f)).abs() < 1e-12);
        // Derivatives away from the curvature jumps at u_t and u_c.
        let times: Vec<f64> = [
            -0.1,
            -0.5 * u_t,
            0.0,
            0.09,
            0.5 * (u_t + u_c),
            -0.5 * (u_t + u_c),
        ]
        .iter()
        .map(|&u| t_of(u))
        .collect();
        check_derivatives(&road, &times, 1e-8, 1e-4);
    }

    #[test]
    fn delay_shifts_profile() {
        let tau = wheelbase_delay(1.01 + 1.803, 20.0).unwrap(); // Table 5.2 wheelbase, Table 5.3 speed
        assert!((tau - 0.14065).abs() < 1e-12);
        for base in [
            random_params(),
            RoadParams {
                road: RoadKind::HalfRoundBump,
                ..Default::default()
            },
        ] {
            let front = RoadProfile::new(&base).unwrap();
            let rear = RoadProfile::new(&RoadParams { delay: tau, ..base }).unwrap();
            for t in [0.0, 0.013, 0.2, 3.7] {
                let (r, f) = (rear.eval(t + tau), front.eval(t));
                for (a, b) in [(r.x_r, f.x_r), (r.xdot_r, f.xdot_r), (r.xddot_r, f.xddot_r)] {
                    assert!(
                        (a - b).abs() <= 1e-12 * b.abs().max(1e-3),
                        "t={t}: {a} vs {b}"
                    );
                }
                if f.x_r != 0.0 {
                    assert_ne!(
                        rear.eval(t).x_r,
                        f.x_r,
                        "t={t}: the delay must change the profile"
                    );
                }
            }
        }
    }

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

    /// Independent truth: composite Simpson of the temporal PSD on a log grid.
    fn psd_integral(p: &RoadParams, f_a: f64, f_b: f64) -> f64 {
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

    fn sample(road: &RoadProfile, fs: f64, duration: f64) -> Vec<f64> {
        let n = (fs * duration) as usize;
        (0..n).map(|i| road.eval(i as f64 / fs).x_r).collect()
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
        assert!(
            RoadKind::from_code(7)
                .unwrap_err()
                .0
                .starts_with("road = 7")
        );
        for code in 1..=6 {
            let kind = RoadKind::from_code(code).unwrap();
            assert_eq!(kind.code(), code);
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
