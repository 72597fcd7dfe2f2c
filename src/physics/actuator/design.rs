//! Design and stability of the hybrid active isolator of chapter 2: the SDOF plant, the
//! normalized design (2.17)-(2.21), transmissibility (2.16), (2.20), static ratio (2.29) and
//! the Routh-Hurwitz limits (2.22).
#![allow(non_snake_case)]

use super::*;

/// The passive SDOF host of (2.1)-(2.2): mass, spring and viscous damper.
/// Default: `m = 65 kg`, `k = 4000 N/m` (Table 3.1) and `c` giving `zeta = 0.1`
/// (section 2.6), `c = 2 zeta sqrt(m k)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IsolatorPlant {
    /// Mass `m` (kg).
    pub m: f64,
    /// Spring stiffness `k` (N/m).
    pub k: f64,
    /// Viscous damping `c` (N s/m).
    pub c: f64,
}

impl Default for IsolatorPlant {
    fn default() -> Self {
        let (m, k) = (65.0, 4000.0);
        IsolatorPlant {
            m,
            k,
            c: 2.0 * 0.1 * (m * k).sqrt(),
        }
    }
}

impl IsolatorPlant {
    /// Builds the plant from a damping ratio: `c = 2 zeta sqrt(m k)` (2.21).
    pub fn from_zeta(m: f64, k: f64, zeta: f64) -> PResult<Self> {
        let plant = IsolatorPlant {
            m,
            k,
            c: 2.0 * zeta * (m * k).sqrt(),
        };
        require_non_negative("zeta", zeta)?;
        plant.validate()?;
        Ok(plant)
    }

    pub fn validate(&self) -> PResult<()> {
        require_positive("m", self.m)?;
        require_positive("k", self.k)?;
        require_non_negative("c", self.c)
    }

    /// Undamped natural frequency `w_n = sqrt(k/m)` (rad/s), (2.21).
    pub fn omega_n(&self) -> f64 {
        (self.k / self.m).sqrt()
    }

    /// Passive damping ratio `zeta = c / (2 sqrt(m k))`, (2.21).
    pub fn zeta(&self) -> f64 {
        self.c / (2.0 * (self.m * self.k).sqrt())
    }
}

/// The normalized actuator design of (2.21): `tau' = tau w_n`, `nu_x = G_1/k`,
/// `zeta_x = G_2/(2 sqrt(m k))`, `mu_x = G_3/m`, `nu_z = G_4/k`, `zeta_z = G_5/(2 sqrt(m k))`,
/// `mu_z = G_6/m`, with `G_i = K_a k_i / R` (2.17). Together with the passive `zeta` it fixes
/// the closed-loop transmissibility (2.20).
/// Default: section 2.6.5 design, `tau' = 0.3`, `nu_x = 0.5`, `zeta_x = 1`, `nu_z = -0.5`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NormalizedDesign {
    pub tau_prime: f64,
    pub nu_x: f64,
    pub zeta_x: f64,
    pub mu_x: f64,
    pub nu_z: f64,
    pub zeta_z: f64,
    pub mu_z: f64,
}

impl Default for NormalizedDesign {
    fn default() -> Self {
        NormalizedDesign {
            tau_prime: 0.3,
            nu_x: 0.5,
            zeta_x: 1.0,
            mu_x: 0.0,
            nu_z: -0.5,
            zeta_z: 0.0,
            mu_z: 0.0,
        }
    }
}

impl NormalizedDesign {
    pub fn validate(&self) -> PResult<()> {
        require_non_negative("tau'", self.tau_prime)?;
        for (name, value) in [
            ("nu_x", self.nu_x),
            ("zeta_x", self.zeta_x),
            ("mu_x", self.mu_x),
            ("nu_z", self.nu_z),
            ("zeta_z", self.zeta_z),
            ("mu_z", self.mu_z),
        ] {
            require_finite(name, value)?;
        }
        Ok(())
    }

    /// Realises the design with a chosen `K_a` and `R`: `L = R tau'/w_n` (2.18, 2.21) and
    /// `k_i = R G_i / K_a` (2.17). Result: general-law mode, `K_e = 0`, no limits.
    pub fn to_params(&self, plant: &IsolatorPlant, K_a: f64, R: f64) -> PResult<ActuatorParams> {
        self.validate()?;
        plant.validate()?;
        require_positive("K_a", K_a)?;
        require_positive("R", R)?;
        let params = self.params_unchecked(plant, K_a, R);
        params.validate()?; // catches overflow of extreme gains
        Ok(params)
    }

    pub(super) fn params_unchecked(
        &self,
        plant: &IsolatorPlant,
        K_a: f64,
        R: f64,
    ) -> ActuatorParams {
        let two_sqrt_mk = 2.0 * (plant.m * plant.k).sqrt();
        let volts_per_newton = R / K_a;
        ActuatorParams {
            control_mode: ControlMode::GeneralLaw,
            K_a,
            R,
            L: R * self.tau_prime / plant.omega_n(),
            K_e: 0.0,
            k_1: self.nu_x * plant.k * volts_per_newton,
            k_2: self.zeta_x * two_sqrt_mk * volts_per_newton,
            k_3: self.mu_x * plant.m * volts_per_newton,
            k_4: self.nu_z * plant.k * volts_per_newton,
            k_5: self.zeta_z * two_sqrt_mk * volts_per_newton,
            k_6: self.mu_z * plant.m * volts_per_newton,
            v_max: 0.0,
            i_max: 0.0,
        }
    }

    /// Inverse of [`NormalizedDesign::to_params`], (2.17), (2.18), (2.21). The counter-emf
    /// is folded into the relative-velocity gain (`G_5 = K_a (k_5 + K_e)/R`, see module doc);
    /// in [`ControlMode::External`] the law gains are taken as zero (only the emf remains).
    /// Limits are ignored (linear analysis).
    pub fn from_params(p: &ActuatorParams, plant: &IsolatorPlant) -> PResult<Self> {
        p.validate()?;
        plant.validate()?;
        let newtons_per_volt = p.K_a / p.R;
        let gain = |k_i: f64| match p.control_mode {
            ControlMode::GeneralLaw => newtons_per_volt * k_i,
            ControlMode::External => 0.0,
        };
        let two_sqrt_mk = 2.0 * (plant.m * plant.k).sqrt();
        let design = NormalizedDesign {
            tau_prime: p.tau() * plant.omega_n(),
            nu_x: gain(p.k_1) / plant.k,
            zeta_x: gain(p.k_2) / two_sqrt_mk,
            mu_x: gain(p.k_3) / plant.m,
            nu_z: gain(p.k_4) / plant.k,
            zeta_z: (gain(p.k_5) + newtons_per_volt * p.K_e) / two_sqrt_mk,
            mu_z: gain(p.k_6) / plant.m,
        };
        design.validate()?;
        Ok(design)
    }

    /// Numerator `[n_0, n_1, n_2]` and denominator `[a_0, a_1, a_2, a_3]` of (2.16) divided
    /// by `k`, in powers of the normalized Laplace variable `s / w_n`.
    fn polynomials(&self, zeta: f64) -> ([f64; 3], [f64; 4]) {
        let t = self.tau_prime;
        let numerator = [
            1.0 + self.nu_z,
            2.0 * zeta + t + 2.0 * self.zeta_z,
            self.mu_z + 2.0 * zeta * t,
        ];
        let denominator = [
            1.0 + self.nu_x + self.nu_z,
            t + 2.0 * zeta + 2.0 * self.zeta_x + 2.0 * self.zeta_z,
            1.0 + self.mu_x + self.mu_z + 2.0 * zeta * t,
            t,
        ];
        (numerator, denominator)
    }

    fn check_zeta(&self, zeta: f64) -> PResult<()> {
        self.validate()?;
        require_non_negative("zeta", zeta)
    }

    /// Routh-Hurwitz stability of the closed loop (2.22) for passive damping ratio `zeta`:
    /// `nu_x + nu_z > -1`, `2 zeta_x + 2 zeta_z > -(tau' + 2 zeta)`,
    /// `mu_x + mu_z > -(1 + 2 zeta tau')` and
    /// `(1 + mu_x + mu_z + 2 zeta tau')(tau' + 2 zeta + 2 zeta_x + 2 zeta_z) > tau'(1 + nu_x + nu_z)`.
    /// (The thesis writes `2 zeta (1 + zeta_x/zeta + zeta_z/zeta)`; the expanded form is used so
    /// that `zeta = 0` is allowed.) At `tau' = 0` these reduce to positive coefficients of the
    /// second-order (2.19); the all-negative second-order case, formally stable, is rejected
    /// because any inductance makes it unstable. Err lists every failing condition.
    pub fn routh_hurwitz(&self, zeta: f64) -> PResult<()> {
        self.check_zeta(zeta)?;
        let ([..], [a_0, a_1, a_2, a_3]) = self.polynomials(zeta);
        let mut failures = Vec::new();
        if a_0 <= 0.0 {
            failures.push(format!(
                "nu_x + nu_z = {} must be > -1",
                self.nu_x + self.nu_z
            ));
        }
        if a_1 <= 0.0 {
            failures.push(format!(
                "2 zeta_x + 2 zeta_z = {} must be > -(tau' + 2 zeta) = {}",
                2.0 * (self.zeta_x + self.zeta_z),
                -(self.tau_prime + 2.0 * zeta)
            ));
        }
        if a_2 <= 0.0 {
            failures.push(format!(
                "mu_x + mu_z = {} must be > -(1 + 2 zeta tau') = {}",
                self.mu_x + self.mu_z,
                -(1.0 + 2.0 * zeta * self.tau_prime)
            ));
        }
        if a_2 * a_1 <= a_3 * a_0 {
            failures.push(format!(
                "(1 + mu_x + mu_z + 2 zeta tau')(tau' + 2 zeta + 2 zeta_x + 2 zeta_z) = {} must exceed tau'(1 + nu_x + nu_z) = {}",
                a_2 * a_1,
                a_3 * a_0
            ));
        }
        if failures.is_empty() {
            Ok(())
        } else {
            Err(PhysicsError(format!(
                "closed loop unstable by the Routh-Hurwitz conditions (2.22) (zeta = {zeta}, tau' = {}): {}",
                self.tau_prime,
                failures.join("; ")
            )))
        }
    }

    /// Complex frequency response `X/X_1` of (2.16) at `r = w / w_n`, normalized as (2.20).
    /// Err at an undamped pole on the imaginary axis (division by zero).
    pub fn frequency_response(&self, zeta: f64, r: f64) -> PResult<Complex<f64>> {
        self.check_zeta(zeta)?;
        require_non_negative("w/w_n", r)?;
        let ([n_0, n_1, n_2], [a_0, a_1, a_2, a_3]) = self.polynomials(zeta);
        let p = Complex::new(0.0, r);
        let numerator = (p * n_2 + n_1) * p + n_0;
        let denominator = ((p * a_3 + a_2) * p + a_1) * p + a_0;
        if denominator.norm_sqr() == 0.0 {
            return Err(PhysicsError(format!(
                "w/w_n = {r}: closed-loop pole on the imaginary axis, transmissibility (2.20) is infinite"
            )));
        }
        Ok(numerator / denominator)
    }

    /// Transmissibility `T_r = |X/X_1|` (2.20) at `r = w / w_n`; (2.24), (2.26), (2.28), (2.31),
    /// (2.33) are special cases (gains set to zero).
    pub fn transmissibility(&self, zeta: f64, r: f64) -> PResult<f64> {
        Ok(self.frequency_response(zeta, r)?.norm())
    }

    /// Static ratio `lim_{w->0} T_r`: `|1 + nu_z| / |1 + nu_x + nu_z|`, or, when both vanish
    /// (`nu_z = -1`, `nu_x = 0`), the ratio of the next coefficients, which is (2.29) for
    /// `zeta_z = 0`. Err when the limit is infinite.
    pub fn static_ratio(&self, zeta: f64) -> PResult<f64> {
        self.check_zeta(zeta)?;
        let (numerator, denominator) = self.polynomials(zeta);
        for order in 0..3 {
            let (n, a) = (numerator[order], denominator[order]);
            if a != 0.0 {
                return Ok((n / a).abs());
            }
            if n != 0.0 {
                break;
            }
        }
        Err(PhysicsError(format!(
            "nu_x + nu_z = {}: static transmissibility is infinite (closed loop has a pole at s = 0)",
            self.nu_x + self.nu_z
        )))
    }
}

/// Static ratio at the stability threshold `nu_z = -1` (with `nu_x = 0`, velocity and
/// acceleration feedback), (2.29): `T_r(0) = (2 zeta + tau') / (2 (zeta + zeta_x) + tau')`.
pub fn static_ratio_at_stability_threshold(zeta: f64, zeta_x: f64, tau_prime: f64) -> PResult<f64> {
    require_non_negative("zeta", zeta)?;
    require_finite("zeta_x", zeta_x)?;
    require_non_negative("tau'", tau_prime)?;
    let denominator = 2.0 * (zeta + zeta_x) + tau_prime;
    if denominator == 0.0 {
        return Err(PhysicsError(format!(
            "zeta_x = {zeta_x}: 2 (zeta + zeta_x) + tau' = 0, static ratio (2.29) undefined"
        )));
    }
    Ok((2.0 * zeta + tau_prime) / denominator)
}

/// Routh-Hurwitz check (2.22) of the actuator closing the loop around `plant`
/// (counter-emf included as relative-velocity feedback); for an initialization warning.
pub fn closed_loop_stability(p: &ActuatorParams, plant: &IsolatorPlant) -> PResult<()> {
    NormalizedDesign::from_params(p, plant)?.routh_hurwitz(plant.zeta())
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    /// `design` realised on `plant` with `K_a`, `R` and mapped back: the same seven numbers.
    fn assert_round_trip(
        design: &NormalizedDesign,
        plant: &IsolatorPlant,
        K_a: f64,
        R: f64,
    ) -> ActuatorParams {
        let p = design.to_params(plant, K_a, R).unwrap();
        let back = NormalizedDesign::from_params(&p, plant).unwrap();
        for (a, b) in [
            (back.tau_prime, design.tau_prime),
            (back.nu_x, design.nu_x),
            (back.zeta_x, design.zeta_x),
            (back.mu_x, design.mu_x),
            (back.nu_z, design.nu_z),
            (back.zeta_z, design.zeta_z),
            (back.mu_z, design.mu_z),
        ] {
            assert!(rel_diff(a, b) < 1e-14, "{a} vs {b} ({design:?})");
        }
        p
    }

    #[test]
    fn normalized_design_round_trips() {
        let plant = IsolatorPlant::from_zeta(65.0, 4000.0, 0.3).unwrap();
        let design = NormalizedDesign {
            tau_prime: 0.3,
            nu_x: 0.5,
            zeta_x: 0.7,
            mu_x: 1.0,
            nu_z: -0.5,
            zeta_z: 0.2,
            mu_z: -0.3,
        };
        let p = assert_round_trip(&design, &plant, 80.0, 3.0);
        assert!(rel_diff(p.tau() * plant.omega_n(), 0.3) < 1e-14);
        assert!(rel_diff(p.K_a * p.k_1 / p.R, 0.5 * 4000.0) < 1e-14); // G_1 = nu_x k
        // The design of the EmActuator's initialization test, on the default plant.
        let stable = NormalizedDesign {
            mu_x: 0.2,
            zeta_z: 0.1,
            mu_z: -0.1,
            ..Default::default()
        };
        assert_round_trip(&stable, &IsolatorPlant::default(), 100.0, 1.0);
        // Counter-emf enters as relative velocity feedback.
        let with_emf = ActuatorParams {
            K_e: 5.0,
            ..p.clone()
        };
        let folded = NormalizedDesign::from_params(&with_emf, &plant).unwrap();
        let equivalent = ActuatorParams {
            k_5: p.k_5 + 5.0,
            ..p.clone()
        };
        assert!(
            rel_diff(
                folded.zeta_z,
                NormalizedDesign::from_params(&equivalent, &plant)
                    .unwrap()
                    .zeta_z
            ) < 1e-14
        );
        assert!((IsolatorPlant::default().zeta() - 0.1).abs() < 1e-15);
    }

    #[test]
    fn transmissibility_matches_eq_2_20_and_dimensional_eq_2_16() {
        let plant = IsolatorPlant::from_zeta(65.0, 4000.0, 0.1).unwrap();
        let design = NormalizedDesign {
            mu_x: 0.8,
            zeta_z: 0.15,
            mu_z: 0.2,
            ..Default::default()
        };
        let p = design.to_params(&plant, 100.0, 1.0).unwrap();
        // (2.16) in dimensional form, G_i = K_a k_i / R (2.17), tau = L/R (2.18).
        let g = |k_i: f64| p.K_a * k_i / p.R;
        let (tau, m, k, c) = (p.tau(), plant.m, plant.k, plant.c);
        for r in [0.0, 0.1, 0.7, 1.0, 1.3, 3.0, 10.0] {
            let s = Complex::new(0.0, r * plant.omega_n());
            let num = s * s * (g(p.k_6) + tau * c) + s * (g(p.k_5) + c + tau * k) + (g(p.k_4) + k);
            let den = s * s * s * (tau * m)
                + s * s * (g(p.k_3) + g(p.k_6) + tau * c + m)
                + s * (g(p.k_2) + g(p.k_5) + tau * k + c)
                + (k + g(p.k_1) + g(p.k_4));
            let tr = design.transmissibility(0.1, r).unwrap();
            assert!(rel_diff(tr, (num / den).norm()) < 1e-12, "r={r}");
            assert!(
                rel_diff(tr, thesis_eq_2_20(0.1, &design, r)) < 1e-12,
                "r={r}"
            );
        }
    }

    #[test]
    fn static_ratio_matches_eq_2_29_and_thesis_numbers() {
        // Section 2.6.3: zeta = 0.1, zeta_x = 0.7, mu_x = 1, nu_z = -1.
        let threshold = |tau_prime| NormalizedDesign {
            tau_prime,
            nu_x: 0.0,
            zeta_x: 0.7,
            mu_x: 1.0,
            nu_z: -1.0,
            zeta_z: 0.0,
            mu_z: 0.0,
        };
        let ideal = threshold(0.0).static_ratio(0.1).unwrap();
        let electro = threshold(0.3).static_ratio(0.1).unwrap();
        assert!((ideal - 0.125).abs() < 1e-15); // thesis: 0.125
        assert!((electro - 0.5 / 1.9).abs() < 1e-15 && (electro - 0.26).abs() < 0.005); // thesis: 0.26
        assert_eq!(
            electro,
            static_ratio_at_stability_threshold(0.1, 0.7, 0.3).unwrap()
        );
        // The w -> 0 limit of (2.20) is the static ratio.
        for d in [threshold(0.3), NormalizedDesign::default()] {
            let tr = d.transmissibility(0.1, 1e-7).unwrap();
            assert!(rel_diff(tr, d.static_ratio(0.1).unwrap()) < 1e-9);
        }
        // Section 2.6.4: absolute position feedback nu_x = 1 makes the static amplitude 0.5.
        let skyhook = NormalizedDesign {
            nu_x: 1.0,
            nu_z: 0.0,
            zeta_x: 0.7,
            ..Default::default()
        };
        assert!((skyhook.static_ratio(0.1).unwrap() - 0.5).abs() < 1e-15);
        // (2.33): nu_z = -1 with nu_x > 0 gives zero static transmissibility.
        assert_eq!(
            NormalizedDesign {
                nu_z: -1.0,
                ..Default::default()
            }
            .static_ratio(0.1)
            .unwrap(),
            0.0
        );
        // nu_x + nu_z = -1 with nu_z != -1: pole at s = 0.
        assert!(
            NormalizedDesign {
                nu_x: -0.5,
                nu_z: -0.5,
                ..Default::default()
            }
            .static_ratio(0.1)
            .is_err()
        );
    }

    #[test]
    fn routh_hurwitz_agrees_with_eigenvalues() {
        let plant = IsolatorPlant::default();
        let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
        let mut uniform = |lo: f64, hi: f64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        };
        let mut designs = vec![
            NormalizedDesign::default(), // stable
            NormalizedDesign {
                nu_x: 0.0,
                zeta_x: 0.7,
                mu_x: 1.0,
                nu_z: -1.2,
                ..Default::default()
            }, // nu < -1
            NormalizedDesign {
                nu_x: 8.0,
                zeta_x: 0.7,
                mu_x: 1.0,
                nu_z: 0.0,
                ..Default::default()
            }, // Fig. 2.15, stable
            NormalizedDesign {
                nu_x: 20.0,
                zeta_x: 0.1,
                nu_z: 0.0,
                ..Default::default()
            }, // 4th condition
        ];
        for _ in 0..300 {
            designs.push(NormalizedDesign {
                tau_prime: uniform(0.01, 1.0),
                nu_x: uniform(-2.0, 10.0),
                zeta_x: uniform(-1.0, 2.0),
                mu_x: uniform(-1.5, 2.0),
                nu_z: uniform(-2.0, 2.0),
                zeta_z: uniform(-0.5, 1.0),
                mu_z: uniform(-0.5, 1.0),
            });
        }
        let (mut stable, mut unstable) = (0, 0);
        for (n, design) in designs.iter().enumerate() {
            let mut p = design.to_params(&plant, 100.0, 1.0).unwrap();
            // Move part of zeta_z into a counter-emf: same closed loop.
            p.K_e = 0.3 * p.k_5.abs();
            p.k_5 -= p.K_e;
            let max_real = closed_loop_matrix(&p, &plant)
                .complex_eigenvalues()
                .iter()
                .map(|l| l.re)
                .fold(f64::NEG_INFINITY, f64::max);
            if max_real.abs() < 1e-6 {
                continue; // too close to the boundary to compare
            }
            let verdict = closed_loop_stability(&p, &plant);
            assert_eq!(
                verdict.is_ok(),
                max_real < 0.0,
                "design {n}: {design:?}, max Re = {max_real}, {verdict:?}"
            );
            if max_real < 0.0 {
                stable += 1
            } else {
                unstable += 1
            }
        }
        assert!(
            designs[0..4]
                .iter()
                .map(|d| d.routh_hurwitz(0.1).is_ok())
                .eq([true, false, true, false])
        );
        assert!(
            stable > 30 && unstable > 30,
            "stable {stable}, unstable {unstable}"
        );
        let err = designs[1].routh_hurwitz(0.1).unwrap_err().0;
        assert!(err.contains("nu_x + nu_z = -1.2 must be > -1"), "{err}");
    }

    #[test]
    fn time_domain_harmonic_response_matches_transmissibility() {
        // Plant + actuator (default design, no acceleration feedback so no algebraic loop),
        // base x_1 = X_1 sin(w t). Mechanics: RK4 with the current linear over the step
        // (predicted from the last step's slope), then the exact current step.
        let plant = IsolatorPlant::default();
        let design = NormalizedDesign::default();
        let p = design
            .to_params(&plant, DEFAULT_FORCE_CONSTANT, DEFAULT_RESISTANCE)
            .unwrap();
        let (m, k, c) = (plant.m, plant.k, plant.c);
        for r in [0.5, 1.0, 2.0] {
            let w = r * plant.omega_n();
            let h = 2e-4;
            let base = |t: f64| ((t * w).sin(), w * (t * w).cos());
            let accel = |t: f64, x: f64, xd: f64, i: f64| {
                let (x1, x1d) = base(t);
                (-k * (x - x1) - c * (xd - x1d) - p.force(i)) / m
            };
            let signals = |t: f64, x: f64, xd: f64, i: f64| {
                let (x1, x1d) = base(t);
                ControlSignals {
                    x,
                    xdot: xd,
                    xddot: accel(t, x, xd, i),
                    z: x - x1,
                    zdot: xd - x1d,
                    ..Default::default()
                }
            };
            let (mut t, mut x, mut xd) = (0.0, 0.0, 0.0);
            let mut state = ActuatorState::default();
            let mut slope = 0.0;
            let settle = 30.0 * 2.0 * std::f64::consts::PI / plant.omega_n().min(w);
            let mut peak: f64 = 0.0;
            while t < settle + 2.0 * 2.0 * std::f64::consts::PI / w {
                let i0 = state.i_a;
                let i_at = |tau: f64| i0 + slope * (tau - t);
                let f = |tau: f64, x: f64, xd: f64| (xd, accel(tau, x, xd, i_at(tau)));
                let (a1, b1) = f(t, x, xd);
                let (a2, b2) = f(t + h / 2.0, x + h / 2.0 * a1, xd + h / 2.0 * b1);
                let (a3, b3) = f(t + h / 2.0, x + h / 2.0 * a2, xd + h / 2.0 * b2);
                let (a4, b4) = f(t + h, x + h * a3, xd + h * b3);
                let start = signals(t, x, xd, i0);
                x += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
                xd += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
                let end = signals(t + h, x, xd, i_at(t + h));
                state.advance(&p, h, &start, &end).unwrap();
                slope = (state.i_a - i0) / h;
                t += h;
                if t > settle {
                    peak = peak.max(x.abs());
                }
            }
            let expected = design.transmissibility(plant.zeta(), r).unwrap();
            assert!(
                rel_diff(peak, expected) < 1e-4,
                "r={r}: simulated {peak} vs (2.20) {expected}"
            );
        }
    }
}
