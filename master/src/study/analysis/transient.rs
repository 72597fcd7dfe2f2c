//! `"type": "transient"`: each run to the stop time, reduced by [`Reduction`]s (peak, max,
//! min, RMS, mean, final value, peak-to-peak, settling time, loop work), optionally divided
//! by the same reduction of another variable; the chosen time histories of every run are
//! also written side by side (`<csv stem>_histories.csv`). The only analysis a `baseline`
//! (ratio columns) applies to.

use std::any::Any;

use serde::Deserialize;

use super::{Analysis, Recording, SeriesFile, column, invalid, one};
use crate::Error;
pub use crate::recorder::Reduce;
use crate::recorder::{FoldSpec, Folds, Running};
use crate::study::{RunResult, Study};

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

    fn folds(&self) -> Option<Folds> {
        Some(folds(&self.reductions, &self.histories))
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

/// What a run reduces as it is recorded for `reductions` and `histories`
/// ([`crate::Recorder::fold`]): each reduction that can be ([`Reduce::on_the_fly`]) of its
/// variable then of its `over`, in order; the variables of the others and the histories
/// (and the time, if any) are stored.
pub(super) fn folds(reductions: &[Reduction], histories: &[String]) -> Folds {
    let mut f = Folds::default();
    for r in reductions {
        let names = std::iter::once(&r.of).chain(&r.over);
        if r.reduce.on_the_fly() {
            f.reductions.extend(names.map(|of| FoldSpec {
                of: of.clone(),
                against: r.against.clone(),
                reduce: r.reduce,
                from: r.from,
                to: r.to,
            }));
        } else {
            f.keep.extend(names.chain(&r.against).cloned());
        }
    }
    f.keep.extend(histories.iter().cloned());
    if !f.keep.is_empty() {
        f.keep.push("time".into());
    }
    f
}

/// Reduce the recorded columns as `reductions` say (into `out.numbers`, in order); keep
/// the `histories`. A recorder that folded ([`folds`]) gives the reductions it computed;
/// the others are computed here from the stored columns, with the same code.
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
    let mut next_fold = 0;
    for (k, r) in reductions.iter().enumerate() {
        let folding = r.reduce.on_the_fly() && rec.folded(0).is_some();
        let x = if folding { None } else { against(r)? };
        let mut of = |name: &str| -> Result<f64, Error> {
            if folding {
                next_fold += 1;
                let v = rec.folded(next_fold - 1).expect("one fold per variable");
                return v.map_err(|name| {
                    Error::new("study", "reduce", format!("{name} was not recorded"))
                });
            }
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

/// `acc` fed the samples `v` (and `x`) at times `t` in `r`'s time window: the [`Running`]
/// reduction a folding recorder computes as the rows come.
fn fold_samples(mut acc: Running, t: &[f64], v: &[f64], x: &[f64], r: &Reduction) -> f64 {
    for i in window(t, r) {
        acc.push(t[i], v[i], x[i]);
    }
    acc.value()
}

/// `integral of v dx` by the trapezoidal rule over the samples in `r`'s time window (NaN
/// for fewer than two).
pub fn work(t: &[f64], v: &[f64], x: &[f64], r: &Reduction) -> f64 {
    Running::new(Reduce::Work, r.from, r.to).map_or(f64::NAN, |acc| fold_samples(acc, t, v, x, r))
}

/// Reduce the samples `v` at times `t` as `r` says, over its time window.
pub fn reduce(t: &[f64], v: &[f64], r: &Reduction) -> f64 {
    match (r.reduce, Running::new(r.reduce, r.from, r.to)) {
        // Needs the displacement samples: see `work`.
        (Reduce::Work, _) => f64::NAN,
        (_, Some(acc)) => fold_samples(acc, t, v, v, r),
        (_, None) => {
            let w = window(t, r);
            if w.is_empty() {
                return f64::NAN;
            }
            let (t, v) = (&t[w.clone()], &v[w]);
            let last = v[v.len() - 1];
            // The last time |v - final| exceeded the band.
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

    /// The reductions, computed one sample at a time ([`Running`]), are bit for bit the
    /// left folds over the stored window written out here (`Iterator::fold`, the
    /// trapezoidal sums from the first sample, `Iterator::sum` of the loop's terms).
    #[test]
    fn reductions_are_the_left_folds_over_the_window() {
        let t: Vec<f64> = (0..=997).map(|i| i as f64 * 1.3e-3).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|x| (37.0 * x).sin() * (1.0 + x) - 0.3)
            .collect();
        let x: Vec<f64> = t.iter().map(|x| (11.0 * x).cos()).collect();
        for (from, to) in [(None, None), (Some(0.2), Some(0.9)), (Some(0.5), None)] {
            let mut r = red(Reduce::Peak);
            (r.from, r.to) = (from, to);
            let w = window(&t, &r);
            let (tw, vw, xw) = (&t[w.clone()], &v[w.clone()], &x[w]);
            let max = vw.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = vw.iter().copied().fold(f64::INFINITY, f64::min);
            let trapezoid = |g: &dyn Fn(f64) -> f64| {
                let mut s = 0.0;
                for i in 1..vw.len() {
                    s += 0.5 * (g(vw[i - 1]) + g(vw[i])) * (tw[i] - tw[i - 1]);
                }
                s / (tw[tw.len() - 1] - tw[0])
            };
            let want = [
                (
                    Reduce::Peak,
                    vw.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
                ),
                (Reduce::Max, max),
                (Reduce::Min, min),
                (Reduce::PeakToPeak, max - min),
                (Reduce::Final, vw[vw.len() - 1]),
                (Reduce::Mean, trapezoid(&|x| x)),
                (Reduce::Rms, trapezoid(&|x| x * x).sqrt()),
            ];
            for (kind, want) in want {
                r.reduce = kind;
                assert_eq!(reduce(&t, &v, &r).to_bits(), want.to_bits(), "{kind:?}");
            }
            let loop_area: f64 = (1..vw.len())
                .map(|i| 0.5 * (vw[i - 1] + vw[i]) * (xw[i] - xw[i - 1]))
                .sum();
            assert_eq!(work(&t, &v, &x, &r).to_bits(), loop_area.to_bits());
        }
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
