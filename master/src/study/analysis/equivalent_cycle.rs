//! `"type": "equivalent_cycle"`: one damper of the system under the harmonic travel
//! `z = Z sin(omega t)` of (5.15), its nonlinear forces over one cycle against those of its
//! equivalent linear elements (5.14), the local coefficients of the harmonic linearization
//! (section 5.4.2; Figs. 5.11, 5.12).
//!
//! The damper is a `TunableDamper` component of the system file, read as the
//! [`linearized_psd`](super::linearized_psd) analysis reads it (FMU defaults, the system's
//! `parameters`, the run's `set`), fixed orifice or ideal pressure-limited. Nothing is
//! simulated: the nonlinear forces are the damper physics
//! ([`DamperSite::nonlinear_forces`], the functions the FMU evaluates), the equivalent
//! damping `c_eq` is (5.17) or the corrected (5.22), the equivalent stiffness `k_eq` of the
//! gas spring is (5.28) ([`DamperSite::coefficients`]).
//!
//! Result columns: `c_eq` (N s/m), `k_eq` (N/m), the processed energies of the equivalent
//! elements `E_d = pi omega Z^2 c_eq` and `E_k = 2 k_eq Z^2` (J, (5.25)), and those of the
//! nonlinear forces over the sampled cycle, `E_d cycle` (the trapezoidal integral of
//! `f_d zdot`, (5.16)) and `E_k cycle` (the sum over the four quarters of
//! `|integral f_a zdot dt|`, (5.26)): by energy similarity the pairs agree, to the
//! quadrature error. The cycle goes to
//! `<csv stem>_histories.csv` (axis `time`): `z`, `zdot`, `f_d`, `f_d_eq = c_eq zdot`,
//! `f_a`, `f_a_eq = k_eq z`.

use std::any::Any;
use std::f64::consts::TAU;

use serde::Deserialize;
use suspension::physics::linearization::DamperSite;

use super::linearized_psd::Damper;
use super::{Analysis, SeriesFile, Sweep, invalid};
use crate::study::{RunResult, RunSpec, Study};
use crate::{Error, RunOptions};

/// The series of every run, in column order.
const SERIES: [&str; 6] = ["z", "zdot", "f_d", "f_d_eq", "f_a", "f_a_eq"];

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquivalentCycle {
    /// The `TunableDamper` instance.
    pub damper: String,
    /// Travel amplitude `Z` (m) of (5.15).
    pub amplitude: f64,
    /// Frequency `omega / 2 pi` (Hz).
    pub frequency: f64,
    /// Samples of the cycle (the trapezoidal checks converge as 1/samples^2).
    #[serde(default = "default_samples")]
    pub samples: usize,
    #[serde(skip, default = "series_names")]
    series: Vec<String>,
}

fn default_samples() -> usize {
    2000
}

fn series_names() -> Vec<String> {
    SERIES.iter().map(|s| s.to_string()).collect()
}

impl Analysis for EquivalentCycle {
    fn columns(&self) -> Vec<String> {
        ["c_eq", "k_eq", "E_d", "E_d cycle", "E_k", "E_k cycle"]
            .map(String::from)
            .to_vec()
    }

    fn recorded(&self) -> Vec<String> {
        Vec::new()
    }

    fn check(&self, study: &Study) -> Result<Option<Sweep>, Error> {
        if !(self.amplitude > 0.0 && self.amplitude.is_finite()) {
            return Err(invalid("analysis.amplitude: must be positive"));
        }
        if !(self.frequency > 0.0 && self.frequency.is_finite()) {
            return Err(invalid("analysis.frequency: must be positive"));
        }
        if self.samples < 8 {
            return Err(invalid("analysis.samples: at least 8"));
        }
        let Some(c) = study.system.file.index(&self.damper) else {
            return Err(invalid(format!(
                "analysis.damper: no component \"{}\"",
                self.damper
            )));
        };
        let id = &study.system.fmus[c].info.model_identifier;
        if id != "TunableDamper" {
            return Err(invalid(format!(
                "analysis.damper: {} is a {id}, not a TunableDamper",
                self.damper
            )));
        }
        Ok(None)
    }

    fn run(
        &self,
        study: &Study,
        _: RunOptions,
        spec: &RunSpec,
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let c =
            study.system.file.index(&self.damper).ok_or_else(|| {
                invalid(format!("analysis.damper: no component \"{}\"", self.damper))
            })?;
        let d = Damper::from_study(study, c, &spec.set)?;
        let fail = |e: suspension::physics::error::PhysicsError| {
            Error::new(&d.name, "equivalent_cycle", e.0)
        };
        let site: &DamperSite = &d.site;
        let (z_amp, omega) = (self.amplitude, TAU * self.frequency);
        let k = site.coefficients(z_amp, omega).map_err(fail)?;
        let (c_eq, k_eq) = (k.c_eq, k.k_eq);
        let e_d = std::f64::consts::PI * omega * z_amp * z_amp * c_eq;
        let e_k = 2.0 * k_eq * z_amp * z_amp;
        let n = self.samples;
        let period = 1.0 / self.frequency;
        let mut cols = vec![Vec::with_capacity(n + 1); SERIES.len()];
        let mut time = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let t = period * i as f64 / n as f64;
            let (z, zdot) = (z_amp * (omega * t).sin(), z_amp * omega * (omega * t).cos());
            let (f_d, f_a) = site.nonlinear_forces(z, zdot).map_err(fail)?;
            for (col, v) in cols
                .iter_mut()
                .zip([z, zdot, f_d, c_eq * zdot, f_a, k_eq * z])
            {
                col.push(v);
            }
            time.push(t);
        }
        // (5.16): the trapezoidal integral of f_d zdot; (5.26): |integral f_a zdot| summed over
        // the four quarters, whose ends (n a multiple of 4 puts them on samples) the
        // same-orientation intervals are.
        let trapezoid = |f: &dyn Fn(usize) -> f64, a: usize, b: usize| -> f64 {
            (a..b).map(|i| 0.5 * (f(i) + f(i + 1))).sum::<f64>() * period / n as f64
        };
        let power_d = |i: usize| cols[2][i] * cols[1][i];
        let power_a = |i: usize| cols[4][i] * cols[1][i];
        let e_d_cycle = trapezoid(&power_d, 0, n);
        let e_k_cycle = if n % 4 == 0 {
            (0..4)
                .map(|q| trapezoid(&power_a, q * n / 4, (q + 1) * n / 4).abs())
                .sum()
        } else {
            f64::NAN
        };
        out.numbers
            .copy_from_slice(&[c_eq, k_eq, e_d, e_d_cycle, e_k, e_k_cycle]);
        out.histories = Some((time, cols));
        Ok(())
    }

    fn series(&self) -> Option<SeriesFile<'_>> {
        Some(SeriesFile {
            variables: &self.series,
            suffix: "histories",
            axis: "time",
        })
    }

    fn shardable(&self) -> Result<(), String> {
        Err(
            "an equivalent_cycle study writes its cycles, which shards do not carry: run it whole"
                .into(),
        )
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}
