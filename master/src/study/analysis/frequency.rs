//! `"type": "frequency"`: steady-state amplitude ratios over excitation frequencies, as
//! the thesis defines transmissibility for its nonlinear systems (section 3.7, 5.3.1): the
//! ratio of the steady-state response amplitude, "the maximum value of the response after
//! the response reaches the steady state", to the excitation amplitude. Each frequency
//! uses a step that divides the period into a whole number of steps (at least
//! `steps_per_period`, never longer than the system's step). Steady state is reached when,
//! between the last two periods, no amplitude changes by more than `tolerance`
//! (relative); the run is repeated with twice the periods until it is, up to
//! `max_periods` (a run that does not settle is flagged `settled = false`, not hidden), or
//! the number of settling periods is given. The frequencies are the last (fastest) axis of
//! the runs.
//!
//! A run stores only the rows it measures: the last two periods (the last one when the
//! settling periods are given), `2 n + 1` rows of a period of `n` steps, in a ring of rows
//! ([`Frequency::folds`], [`crate::Recorder::fold`]), and only the ratios' columns. The
//! measurement reads the same rows as from a run that stored every row (the last rows
//! recorded, also of a run a component ended early), so the results are the same bits.

use std::any::Any;

use serde::Deserialize;

use super::{Analysis, Sweep, column, invalid, one};
use crate::recorder::Folds;
use crate::study::{RunResult, RunSpec, Study, Values};
use crate::{Error, RunOptions};

/// Steady-state amplitude measure of a frequency sweep.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Amplitude {
    /// max |v| over the last period: the thesis's definition for nonlinear systems.
    #[default]
    Peak,
    /// (max - min) / 2 over the last period.
    HalfPeakToPeak,
    /// Amplitude of the first harmonic over the last period (Fourier coefficients by
    /// the trapezoidal rule, exact for a sampled sinusoid over a whole period).
    Fundamental,
}

/// `name = scale * amplitude(of) / amplitude(over)`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ratio {
    pub name: String,
    pub of: String,
    pub over: String,
    /// Factor for equivalent excitations, e.g. the roll plane's (6.137), (6.138).
    #[serde(default = "one")]
    pub scale: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// Settling periods before the measured one; automatic when absent.
    #[serde(default)]
    pub periods: Option<u32>,
    #[serde(default = "min_periods")]
    pub min_periods: u32,
    #[serde(default = "max_periods")]
    pub max_periods: u32,
    /// Largest relative change of any amplitude between the last two periods.
    #[serde(default = "settle_tol")]
    pub tolerance: f64,
}

impl Default for Settle {
    fn default() -> Settle {
        Settle {
            periods: None,
            min_periods: min_periods(),
            max_periods: max_periods(),
            tolerance: settle_tol(),
        }
    }
}

fn min_periods() -> u32 {
    8
}
fn max_periods() -> u32 {
    512
}
fn settle_tol() -> f64 {
    1e-3
}
fn steps_per_period() -> u32 {
    200
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq)]
pub enum FrequencyUnit {
    #[default]
    #[serde(rename = "Hz")]
    Hz,
    #[serde(rename = "rad/s")]
    RadPerSecond,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frequency {
    /// The excitation frequency parameter, e.g. `road.f_exc`.
    pub parameter: String,
    pub frequencies: Values,
    #[serde(default)]
    pub unit: FrequencyUnit,
    pub ratios: Vec<Ratio>,
    #[serde(default)]
    pub amplitude: Amplitude,
    #[serde(default)]
    pub settle: Settle,
    #[serde(default = "steps_per_period")]
    pub steps_per_period: u32,
}

impl Analysis for Frequency {
    fn columns(&self) -> Vec<String> {
        self.ratios.iter().map(|r| r.name.clone()).collect()
    }

    fn recorded(&self) -> Vec<String> {
        self.ratios
            .iter()
            .flat_map(|r| [r.of.clone(), r.over.clone()])
            .collect()
    }

    fn check(&self, study: &Study) -> Result<Option<Sweep>, Error> {
        study.check_variable(&self.parameter, "frequency parameter")?;
        let v = self
            .frequencies
            .numbers("analysis.frequencies")
            .map_err(invalid)?;
        if let Some(x) = v.iter().find(|x| !(**x > 0.0)) {
            return Err(invalid(format!(
                "analysis.frequencies: {x} is not positive"
            )));
        }
        if self.steps_per_period < 4 {
            return Err(invalid("analysis.steps_per_period: at least 4"));
        }
        let settle = &self.settle;
        if settle.min_periods < 2 || settle.max_periods < settle.min_periods {
            return Err(invalid(
                "analysis.settle: need 2 <= min_periods <= max_periods",
            ));
        }
        if !(settle.tolerance > 0.0) {
            return Err(invalid("analysis.settle.tolerance: must be positive"));
        }
        Ok(Some(Sweep {
            parameter: self.parameter.clone(),
            values: v,
        }))
    }

    fn run(
        &self,
        study: &Study,
        mut opts: RunOptions,
        spec: &RunSpec,
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let x = spec.swept.expect("frequency runs have one");
        let f_hz = match self.unit {
            FrequencyUnit::Hz => x,
            FrequencyUnit::RadPerSecond => x / std::f64::consts::TAU,
        };
        let (settle, ratios) = (&self.settle, &self.ratios);
        let period = 1.0 / f_hz;
        let h_max = opts.step.unwrap_or(study.system.file.experiment.step);
        let n_per = (self.steps_per_period as f64).max((period / h_max).ceil()) as usize;
        let h = period / n_per as f64;
        opts.step = Some(h);
        opts.fold = Some(std::sync::Arc::new(self.folds(n_per)));
        let t0 = study.system.file.experiment.start;
        let mut periods = settle.periods.unwrap_or(settle.min_periods).max(1);
        loop {
            // `periods` settling periods, then the measured one.
            opts.stop = Some(t0 + (periods + 1) as f64 * period);
            let rec = study.run_system(&opts)?;
            out.ended.clone_from(&rec.ended);
            // Each recorded column is copied out of the recorder once, then measured over
            // the last period (back = 0) and the one before (back = 1).
            let amp = |v: &[f64], name: &str, back: usize| -> Result<f64, Error> {
                if v.len() < (back + 1) * n_per + 1 {
                    return Err(Error::new(
                        "study",
                        "reduce",
                        format!("{name}: too few samples"),
                    ));
                }
                let end = v.len() - 1 - back * n_per;
                Ok(measure(&v[end - n_per..=end], self.amplitude))
            };
            let mut change = 0.0f64;
            for (k, r) in ratios.iter().enumerate() {
                let (of, over) = (column(&rec, &r.of)?, column(&rec, &r.over)?);
                let (a, b) = (amp(&of, &r.of, 0)?, amp(&over, &r.over, 0)?);
                out.numbers[k] = r.scale * a / b;
                if settle.periods.is_none() {
                    let (a1, b1) = (amp(&of, &r.of, 1)?, amp(&over, &r.over, 1)?);
                    let prev = a1 / b1;
                    change = change.max((a / b - prev).abs() / (a / b).abs().max(1e-300));
                }
            }
            out.periods = Some(periods);
            if settle.periods.is_some() {
                out.settled = None;
                return Ok(());
            }
            if change <= settle.tolerance {
                out.settled = Some(true);
                return Ok(());
            }
            if periods >= settle.max_periods {
                out.settled = Some(false);
                return Ok(());
            }
            periods = (periods * 2).min(settle.max_periods);
        }
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Frequency {
    /// What a run with `n_per` steps per period stores: the ratios' columns over the rows
    /// [`Analysis::run`] measures, the last period (`n_per + 1` rows, its first and last
    /// sample one period apart) and, when the settling is automatic, the period before it
    /// (sharing its last row with the first of the last period).
    pub fn folds(&self, n_per: usize) -> Folds {
        let periods = if self.settle.periods.is_some() { 1 } else { 2 };
        Folds {
            reductions: Vec::new(),
            keep: self.recorded(),
            last: Some(periods * n_per + 1),
        }
    }
}

/// Amplitude of one period of samples `v` (first and last sample one period apart).
pub fn measure(v: &[f64], how: Amplitude) -> f64 {
    match how {
        Amplitude::Peak => v.iter().fold(0.0f64, |m, x| m.max(x.abs())),
        Amplitude::HalfPeakToPeak => {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            0.5 * (hi - lo)
        }
        Amplitude::Fundamental => {
            // Periodic trapezoid rule over the n intervals = sum over the first n samples.
            let n = v.len() - 1;
            let (mut a, mut b) = (0.0, 0.0);
            for (i, x) in v[..n].iter().enumerate() {
                let th = std::f64::consts::TAU * i as f64 / n as f64;
                a += x * th.cos();
                b += x * th.sin();
            }
            2.0 / n as f64 * a.hypot(b)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fundamental_amplitude_of_a_sampled_sine_is_exact() {
        let n = 37;
        let v: Vec<f64> = (0..=n)
            .map(|i| 0.3 + 2.5 * (std::f64::consts::TAU * i as f64 / n as f64 + 0.4).sin())
            .collect();
        assert!((measure(&v, Amplitude::Fundamental) - 2.5).abs() < 1e-12);
        assert!(measure(&v, Amplitude::Peak) <= 2.8 + 1e-12);
        assert!(measure(&v, Amplitude::HalfPeakToPeak) <= 2.5 + 1e-12);
        assert!(measure(&v, Amplitude::HalfPeakToPeak) > 2.5 * (1.0 - 0.01));
    }
}
