//! `"type": "transient"`: each run to the stop time, reduced by [`Reduction`]s (peak, max,
//! min, RMS, mean, final value, peak-to-peak, settling time, loop work), optionally divided
//! by the same reduction of another variable; the chosen time histories of every run are
//! also written side by side (`<csv stem>_histories.csv`). The only analysis a `baseline`
//! (ratio columns) applies to.

use std::any::Any;

use serde::Deserialize;

use super::{Analysis, Recording, SeriesFile, column, invalid, one};
use crate::Error;
use crate::study::{RunResult, Study};

/// How a recorded variable is reduced to one number.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Reduce {
    /// max |v|
    Peak,
    Max,
    Min,
    Rms,
    Mean,
    /// The last recorded value.
    Final,
    PeakToPeak,
    /// The last time |v - final| exceeded `band` times its largest value.
    SettlingTime,
    /// `integral of v d(against)` over the window (trapezoidal rule): over a whole cycle of
    /// a force against its displacement, the area of the force-displacement loop, i.e. the
    /// energy the element dissipates per cycle (positive for a tension force resisting
    /// extension).
    Work,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reduction {
    /// Column name in the CSV.
    pub name: String,
    /// `instance.variable`.
    pub of: String,
    pub reduce: Reduce,
    /// Divide by the same reduction of this variable.
    #[serde(default)]
    pub over: Option<String>,
    /// The displacement variable of `reduce = work`.
    #[serde(default)]
    pub against: Option<String>,
    /// Window start and end time (default: the whole run).
    #[serde(default)]
    pub from: Option<f64>,
    #[serde(default)]
    pub to: Option<f64>,
    /// Settling band, a fraction of the largest deviation from the final value.
    #[serde(default = "default_band")]
    pub band: f64,
    /// Factor applied to the result (not to settling times), e.g. 1/X_ie for the response
    /// ratios of (6.137), (6.138).
    #[serde(default = "one")]
    pub scale: f64,
}

pub(super) fn default_band() -> f64 {
    0.05
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transient {
    #[serde(default)]
    pub reductions: Vec<Reduction>,
    /// Variables whose time histories (every run) go to `<csv stem>_histories.csv`.
    #[serde(default)]
    pub histories: Vec<String>,
}

impl Analysis for Transient {
    fn columns(&self) -> Vec<String> {
        self.reductions.iter().map(|r| r.name.clone()).collect()
    }

    fn recorded(&self) -> Vec<String> {
        self.reductions
            .iter()
            .flat_map(|r| {
                std::iter::once(r.of.clone())
                    .chain(r.over.clone())
                    .chain(r.against.clone())
            })
            .chain(self.histories.iter().cloned())
            .collect()
    }

    fn check(&self, _: &Study) -> Result<Option<super::Sweep>, Error> {
        for r in &self.reductions {
            if !(r.band > 0.0 && r.band < 1.0) {
                return Err(invalid(format!("reduction {}: band in (0, 1)", r.name)));
            }
            if (r.reduce == Reduce::Work) != r.against.is_some() {
                return Err(invalid(format!(
                    "reduction {}: \"against\" is needed by, and only by, reduce = \"work\"",
                    r.name
                )));
            }
        }
        Ok(None)
    }

    fn reduce(&self, run: Recording, out: &mut RunResult) -> Result<(), Error> {
        reduce_recording(run, &self.reductions, &self.histories, out)
    }

    fn series(&self) -> Option<SeriesFile<'_>> {
        Some(SeriesFile {
            variables: &self.histories,
            suffix: "histories",
            axis: "time",
        })
    }

    fn shardable(&self) -> Result<(), String> {
        if self.histories.is_empty() {
            Ok(())
        } else {
            Err("this study writes time histories, which shards do not carry: drop \"histories\" or run it whole".into())
        }
    }

    fn takes_baseline(&self) -> bool {
        true
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// Reduce the recorded columns as `reductions` say (into `out.numbers`, in order); keep
/// the `histories`.
pub(super) fn reduce_recording(
    run: Recording,
    reductions: &[Reduction],
    histories: &[String],
    out: &mut RunResult,
) -> Result<(), Error> {
    let Recording { rec, time, .. } = run;
    let against = |r: &Reduction| match &r.against {
        Some(x) => column(&rec, x).map(Some),
        None => Ok(None),
    };
    for (k, r) in reductions.iter().enumerate() {
        let x = against(r)?;
        let of = |name: &str| -> Result<f64, Error> {
            let v = column(&rec, name)?;
            Ok(match &x {
                Some(x) => work(&time, &v, x, r),
                None => reduce(&time, &v, r),
            })
        };
        let a = of(&r.of)?;
        let scale = if r.reduce == Reduce::SettlingTime {
            1.0
        } else {
            r.scale
        };
        out.numbers[k] = scale
            * match &r.over {
                Some(o) => a / of(o)?,
                None => a,
            };
    }
    if !histories.is_empty() {
        let cols = histories
            .iter()
            .map(|h| column(&rec, h))
            .collect::<Result<Vec<_>, _>>()?;
        out.histories = Some((time, cols));
    }
    Ok(())
}

/// The samples in `r`'s time window `[from, to]`, as an index range (times ascending, as
/// recorded): slices instead of an index list, so a reduction allocates nothing.
fn window(t: &[f64], r: &Reduction) -> std::ops::Range<usize> {
    let lo = r.from.unwrap_or(f64::NEG_INFINITY);
    let hi = r.to.unwrap_or(f64::INFINITY);
    let start = t.partition_point(|&x| x < lo);
    start..t.partition_point(|&x| x <= hi).max(start)
}

/// `integral of v dx` by the trapezoidal rule over the samples in `r`'s time window.
pub fn work(t: &[f64], v: &[f64], x: &[f64], r: &Reduction) -> f64 {
    let w = window(t, r);
    if w.len() < 2 {
        return f64::NAN;
    }
    let (v, x) = (&v[w.clone()], &x[w]);
    (1..v.len())
        .map(|i| 0.5 * (v[i - 1] + v[i]) * (x[i] - x[i - 1]))
        .sum()
}

/// Reduce the samples `v` at times `t` as `r` says, over its time window.
pub fn reduce(t: &[f64], v: &[f64], r: &Reduction) -> f64 {
    let w = window(t, r);
    if w.is_empty() {
        return f64::NAN;
    }
    let (t, v) = (&t[w.clone()], &v[w]);
    let last = v[v.len() - 1];
    match r.reduce {
        Reduce::Peak => v.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
        Reduce::Max => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Reduce::Min => v.iter().copied().fold(f64::INFINITY, f64::min),
        Reduce::Mean | Reduce::Rms => {
            // Trapezoidal time average (a single sample is its own average).
            let rms = r.reduce == Reduce::Rms;
            if v.len() == 1 {
                return if rms { last.abs() } else { last };
            }
            let g = |x: f64| if rms { x * x } else { x };
            let mut s = 0.0;
            for i in 1..v.len() {
                s += 0.5 * (g(v[i - 1]) + g(v[i])) * (t[i] - t[i - 1]);
            }
            let m = s / (t[t.len() - 1] - t[0]);
            if rms { m.sqrt() } else { m }
        }
        Reduce::Final => last,
        Reduce::PeakToPeak => {
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        }
        // Needs the displacement samples: see `work`.
        Reduce::Work => f64::NAN,
        Reduce::SettlingTime => {
            let dev = v.iter().fold(0.0, |m: f64, x| m.max((x - last).abs()));
            let band = r.band * dev;
            match v.iter().rposition(|x| (x - last).abs() > band) {
                Some(i) => t[i] - t[0],
                None => 0.0,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn red(reduce: Reduce) -> Reduction {
        Reduction {
            name: "r".into(),
            of: "a.b".into(),
            reduce,
            over: None,
            against: None,
            from: None,
            to: None,
            band: 0.05,
            scale: 1.0,
        }
    }

    /// Over one period, a viscous force `c zdot` against `z = sin t` encloses `pi c` (the
    /// energy dissipated per cycle, c omega pi Z^2); a spring force `k z` encloses nothing.
    #[test]
    fn work_is_the_loop_area() {
        let n = 2000;
        let t: Vec<f64> = (0..=n)
            .map(|i| i as f64 * 2.0 * std::f64::consts::PI / n as f64)
            .collect();
        let z: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let viscous: Vec<f64> = t.iter().map(|t| 3.0 * t.cos()).collect();
        let spring: Vec<f64> = z.iter().map(|z| 5.0 * z).collect();
        let r = red(Reduce::Work);
        let w = work(&t, &viscous, &z, &r);
        assert!((w / (3.0 * std::f64::consts::PI) - 1.0).abs() < 1e-5, "{w}");
        assert!(work(&t, &spring, &z, &r).abs() < 1e-12);
        assert!(reduce(&t, &viscous, &r).is_nan());
    }

    #[test]
    fn reductions_of_a_ramp() {
        let t: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
        let v: Vec<f64> = t.iter().map(|x| 2.0 * x - 0.5).collect();
        assert_eq!(reduce(&t, &v, &red(Reduce::Max)), 1.5);
        assert_eq!(reduce(&t, &v, &red(Reduce::Min)), -0.5);
        assert_eq!(reduce(&t, &v, &red(Reduce::Peak)), 1.5);
        assert_eq!(reduce(&t, &v, &red(Reduce::Final)), 1.5);
        assert!((reduce(&t, &v, &red(Reduce::Mean)) - 0.5).abs() < 1e-12);
        // RMS of 2t - 0.5 on [0, 1]: sqrt(4/3 - 1 + 1/4) = sqrt(7/12); trapezoid error h^2/6.
        assert!((reduce(&t, &v, &red(Reduce::Rms)) - (7.0f64 / 12.0).sqrt()).abs() < 1e-4);
        assert!((reduce(&t, &v, &red(Reduce::PeakToPeak)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn settling_time_of_a_decaying_exponential() {
        // e^{-t}: |v - v_final| < 5 % of its largest value after t = ln 20 (v_final ~ 0).
        let t: Vec<f64> = (0..=20000).map(|i| i as f64 * 1e-3).collect();
        let v: Vec<f64> = t.iter().map(|x| (-x).exp()).collect();
        let ts = reduce(&t, &v, &red(Reduce::SettlingTime));
        assert!((ts - 20f64.ln()).abs() < 2e-3, "{ts}");
    }
}
