//! The study file (`docs/study-format.md`): everything but the analysis types' own fields
//! (those are in [`super::analysis`]).

use std::collections::BTreeMap;

use serde::Deserialize;

use super::analysis::Analysis;
use super::baseline::Baseline;
use crate::plot::Best;
use crate::system::Value;

/// Values of a parameter: a list, or `{"from", "to", "n", "log"}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Values {
    List(Vec<Value>),
    Range(RangeSpec),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    pub from: f64,
    pub to: f64,
    pub n: usize,
    /// Logarithmically spaced (both ends positive).
    #[serde(default)]
    pub log: bool,
}

impl Values {
    /// The values as text (what `--set` takes), validated.
    pub fn texts(&self, what: &str) -> Result<Vec<String>, String> {
        match self {
            Values::List(v) if v.is_empty() => Err(format!("{what}: empty list")),
            Values::List(v) => Ok(v.iter().map(Value::text).collect()),
            Values::Range(r) => {
                if r.n == 0 || !r.from.is_finite() || !r.to.is_finite() {
                    return Err(format!("{what}: need finite from/to and n >= 1"));
                }
                if r.log && !(r.from > 0.0 && r.to > 0.0) {
                    return Err(format!("{what}: a log range needs positive ends"));
                }
                Ok((0..r.n)
                    .map(|i| {
                        let s = if r.n == 1 {
                            0.0
                        } else {
                            i as f64 / (r.n - 1) as f64
                        };
                        let x = if r.log {
                            (r.from.ln() + s * (r.to.ln() - r.from.ln())).exp()
                        } else {
                            r.from + s * (r.to - r.from)
                        };
                        format!("{x}")
                    })
                    .collect())
            }
        }
    }

    /// The values as numbers.
    pub fn numbers(&self, what: &str) -> Result<Vec<f64>, String> {
        self.texts(what)?
            .iter()
            .map(|t| {
                t.parse::<f64>()
                    .map_err(|_| format!("{what}: \"{t}\" is not a number"))
            })
            .collect()
    }
}

/// One axis of the parameter grid.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// `instance.variable`.
    pub parameter: String,
    pub values: Values,
    /// Names for the values in plot legends (same length as the values).
    #[serde(default)]
    pub labels: Option<Vec<String>>,
    /// Further parameters set to the same value in every run of this axis (e.g. the bulk
    /// moduli of both chambers of a damper).
    #[serde(default)]
    pub also: Vec<String>,
}

/// What a plot draws.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    /// Lines of `y` over `x`, one per combination of the other grid values.
    #[default]
    Lines,
    /// A heat map of the result column `color` over two parameters (`x`, `y[0]`), one
    /// panel per value of `panels`, the best `y` per `x` marked ([`crate::plot::heatmap`]).
    Heatmap,
}

/// A PNG plot of the study's results.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    #[serde(default)]
    pub kind: PlotKind,
    /// PNG path, relative to the study file.
    pub file: String,
    pub title: String,
    /// Column on the x axis: a parameter column, `time` for time histories, or a history
    /// variable (a phase plot of the y histories against it, e.g. force-displacement loops).
    pub x: String,
    /// Columns (or, for histories, variables) on the y axis.
    pub y: Vec<String>,
    /// Time window of history plots (default: the whole run).
    #[serde(default)]
    pub from: Option<f64>,
    #[serde(default)]
    pub to: Option<f64>,
    /// The x values are multiplied by this (e.g. 1/f_n for omega/omega_n).
    #[serde(default = "one")]
    pub x_scale: f64,
    #[serde(default = "one")]
    pub y_scale: f64,
    #[serde(default)]
    pub x_label: Option<String>,
    #[serde(default)]
    pub y_label: Option<String>,
    #[serde(default)]
    pub log_x: bool,
    #[serde(default)]
    pub log_y: bool,
    /// Heat maps: the result column shown as colour.
    #[serde(default)]
    pub color: Option<String>,
    #[serde(default)]
    pub color_label: Option<String>,
    /// Heat maps: the colour scale `[lo, hi]` (default: the range of the values).
    #[serde(default)]
    pub color_range: Option<[f64; 2]>,
    /// Heat maps: the value the diverging colour scale is white at (default 1 for ratio
    /// columns; other columns get a sequential scale).
    #[serde(default)]
    pub center: Option<f64>,
    /// Heat maps: one panel per value of this parameter column (e.g. the road severity).
    #[serde(default)]
    pub panels: Option<String>,
    /// Heat maps: the panel values shown (default: all, at most 9).
    #[serde(default)]
    pub panel_values: Option<Vec<f64>>,
    /// Heat maps: panel captions are `<panel_label> = <value>` (default: the parameter).
    #[serde(default)]
    pub panel_label: Option<String>,
    /// Heat maps: mark, for each x, the y whose colour value is smallest or largest.
    #[serde(default)]
    pub best: Option<Best>,
}

pub(crate) fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// The system file, relative to the study file.
    pub system: String,
    #[serde(default)]
    pub title: Option<String>,
    /// `instance.variable` values for every run.
    #[serde(default)]
    pub set: BTreeMap<String, Value>,
    #[serde(default)]
    pub grid: Vec<Axis>,
    #[serde(default)]
    pub stop: Option<f64>,
    #[serde(default)]
    pub step: Option<f64>,
    /// One of the types of [`super::analysis::TYPES`], chosen by its `"type"`.
    pub analysis: Box<dyn Analysis>,
    /// A reference design for ratio columns (transient studies).
    #[serde(default)]
    pub baseline: Option<Baseline>,
    /// Results CSV, relative to the study file.
    pub csv: String,
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

impl StudyFile {
    /// The analysis as its type `A` (e.g. [`super::Frequency`]), to change its settings;
    /// `None` if the study has another type.
    pub fn analysis_mut<A: Analysis>(&mut self) -> Option<&mut A> {
        self.analysis.as_any_mut().downcast_mut::<A>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        let r = Values::Range(RangeSpec {
            from: 1.0,
            to: 100.0,
            n: 3,
            log: true,
        });
        let v = r.numbers("x").unwrap();
        assert!((v[1] - 10.0).abs() < 1e-12 && (v[2] - 100.0).abs() < 1e-9);
        let bad = Values::Range(RangeSpec {
            from: 0.0,
            to: 1.0,
            n: 3,
            log: true,
        });
        assert!(bad.numbers("x").unwrap_err().contains("positive"));
    }
}
