//! Studies: many runs of one [`System`], each reduced to the numbers the thesis plots.
//!
//! A study file (JSON, `docs/study-format.md`) names a system file, fixed settings, an
//! optional grid of parameters (Cartesian product, first axis slowest) and one analysis:
//!
//! - **`transient`**: each run to the stop time, reduced by [`Reduction`]s (peak, max,
//!   min, RMS, mean, final value, peak-to-peak, settling time), optionally divided by the
//!   same reduction of another variable; the chosen time histories of every run are also
//!   written side by side.
//! - **`shock`**: the shock ratios of the thesis over the severity parameter eta (3.38):
//!   SDR = |x|max/|x_1|max (3.45), SVR = |xdot|max/|xdot_1|max (3.46),
//!   SAR = |xddot|max/|xddot_1|max (3.47), RDR = |z|max/|x_1|max (3.48).
//! - **`frequency`**: steady-state amplitude ratios over excitation frequencies, as the
//!   thesis defines transmissibility for its nonlinear systems (section 3.7, 5.3.1): the
//!   ratio of the steady-state response amplitude, "the maximum value of the response
//!   after the response reaches the steady state", to the excitation amplitude. Each
//!   frequency uses a step that divides the period into a whole number of steps (at least
//!   `steps_per_period`, never longer than the system's step). Steady state is reached
//!   when, between the last two periods, no amplitude changes by more than `tolerance`
//!   (relative); the run is repeated with twice the periods until it is, up to
//!   `max_periods` (a run that does not settle is flagged `settled = false`, not hidden),
//!   or the number of settling periods is given.
//!
//! Runs are independent: each starts from FMU instances in the state after
//! `fmi2Instantiate` (instantiated once per thread and reused through `fmi2Reset`, see
//! [`crate::InstancePool`]; the model descriptions are read once per study), they execute
//! in parallel on a rayon pool, and the results come back in input order, so the CSV does
//! not depend on the number of threads. A failed run is reported (component, time,
//! message) in the CSV's `error` column and on stderr; the other runs go on and the study
//! exits non-zero.
//!
//! A transient study may have a `baseline` ([`baseline`]): a reference design run for each
//! combination of the axes it depends on, giving ratio columns. [`shard`] runs a part of a
//! study's runs and merges parts into the whole study's outputs (for Dask, or any other
//! way of spreading the parts over machines).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Deserialize;

use crate::system::Value;
use crate::{Error, InstancePool, Recorder, RunOptions, System};

pub mod baseline;
pub mod shard;

pub use baseline::Baseline;
pub use shard::Shard;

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

fn default_band() -> f64 {
    0.05
}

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
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Analysis {
    Transient {
        #[serde(default)]
        reductions: Vec<Reduction>,
        /// Variables whose time histories (every run) go to `<csv stem>_histories.csv`.
        #[serde(default)]
        histories: Vec<String>,
    },
    Shock {
        /// The severity parameter, e.g. `road.eta`.
        parameter: String,
        values: Values,
        /// Response x, xdot, xddot, z and excitation x_1, xdot_1, xddot_1 variables.
        x: String,
        xdot: String,
        xddot: String,
        z: String,
        x_1: String,
        xdot_1: String,
        xddot_1: String,
    },
    /// Power spectral densities (Welch) of stationary responses, e.g. to a random road.
    Psd {
        /// Variables whose PSDs are estimated (every run); written to `<csv stem>_psd.csv`.
        variables: Vec<String>,
        /// Start of the analysed record (s): the transient before it is discarded.
        from: f64,
        /// Welch segment length (s): the frequency resolution is 1 / segment.
        segment: f64,
        /// Frequency bands `[lo, hi]` (Hz) whose RMS values are the CSV columns
        /// `<variable> rms <lo>-<hi> Hz`.
        #[serde(default)]
        bands: Vec<[f64; 2]>,
    },
    Frequency {
        /// The excitation frequency parameter, e.g. `road.f_exc`.
        parameter: String,
        frequencies: Values,
        #[serde(default)]
        unit: FrequencyUnit,
        ratios: Vec<Ratio>,
        #[serde(default)]
        amplitude: Amplitude,
        #[serde(default)]
        settle: Settle,
        #[serde(default = "steps_per_period")]
        steps_per_period: u32,
    },
}

/// What a plot draws.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    /// Lines of `y` over `x`, one per combination of the other grid values.
    #[default]
    Lines,
    /// A heat map of the result column `color` over two parameters (`x`, `y[0]`), one
    /// panel per value of `panels`, the best `y` per `x` marked ([`crate::plot`]).
    Heatmap,
}

/// Which colour value is best in a heat map.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Best {
    Min,
    Max,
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

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Deserialize)]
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
    pub analysis: Analysis,
    /// A reference design for ratio columns (transient studies).
    #[serde(default)]
    pub baseline: Option<Baseline>,
    /// Results CSV, relative to the study file.
    pub csv: String,
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

/// One run of a study: its settings and, for a frequency sweep, the frequency in Hz.
#[derive(Debug, Clone)]
struct RunSpec {
    /// Grid values (text), one per axis, then the swept value (a baseline run: the values
    /// of the axes it keeps).
    values: Vec<String>,
    set: Vec<(String, String)>,
    f_hz: Option<f64>,
    /// A run of the study's baseline (they follow the grid runs).
    baseline: bool,
}

/// The outcome of one run.
#[derive(Debug, Clone, Default)]
pub struct RunResult {
    /// Grid values and swept value, as text.
    pub values: Vec<String>,
    /// Reductions in column order; NaN when the run failed.
    pub numbers: Vec<f64>,
    /// Frequency sweeps: settling periods used, and whether the amplitudes settled.
    pub periods: Option<u32>,
    pub settled: Option<bool>,
    pub error: Option<String>,
    /// Time histories for `transient` (time column first).
    pub histories: Option<(Vec<f64>, Vec<Vec<f64>>)>,
}

/// A loaded study.
pub struct Study {
    pub file: StudyFile,
    pub base: PathBuf,
    pub system: System,
    /// Run on instances reused through `fmi2Reset` (default), or instantiate every run's
    /// FMUs afresh (the reference of the bit-identity test).
    pub reuse_instances: bool,
    pool: InstancePool,
}

/// The results of a study, in input order.
pub struct StudyResult {
    /// Column names: parameters, then reductions (then their ratios to the baseline).
    pub parameter_columns: Vec<String>,
    pub number_columns: Vec<String>,
    pub runs: Vec<RunResult>,
    /// The baseline runs (the kept grid axes, the reductions), if the study has one.
    pub baseline: Option<Box<StudyResult>>,
}

impl StudyResult {
    /// The reduction `column` of every run.
    pub fn column(&self, column: &str) -> Option<Vec<f64>> {
        let j = self.number_columns.iter().position(|c| c == column)?;
        Some(self.runs.iter().map(|r| r.numbers[j]).collect())
    }

    pub fn failures(&self) -> usize {
        self.runs.iter().filter(|r| r.error.is_some()).count()
    }

    /// CSV: parameter columns, reductions, then `periods,settled` for frequency sweeps
    /// and `error` (empty when the run succeeded).
    pub fn write_csv(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        let freq = self.runs.iter().any(|r| r.periods.is_some());
        let mut head: Vec<String> = self.parameter_columns.clone();
        head.extend(self.number_columns.iter().cloned());
        if freq {
            head.push("periods".into());
            head.push("settled".into());
        }
        head.push("error".into());
        writeln!(w, "{}", head.join(","))?;
        for r in &self.runs {
            let mut cells: Vec<String> = r.values.iter().map(|v| csv_text(v)).collect();
            cells.extend(r.numbers.iter().map(|x| {
                if x.is_finite() {
                    format!("{x:e}")
                } else {
                    String::new()
                }
            }));
            if freq {
                cells.push(r.periods.map(|p| p.to_string()).unwrap_or_default());
                cells.push(r.settled.map(|s| s.to_string()).unwrap_or_default());
            }
            cells.push(csv_text(r.error.as_deref().unwrap_or("")));
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    }

    /// The time histories (or spectra) of every run side by side: `axis` (`time` or
    /// `frequency`), then `<variable> @ <run>`. Runs with a different grid than the first
    /// are padded with empty cells.
    pub fn write_histories(
        &self,
        variables: &[String],
        axis: &str,
        w: &mut impl std::io::Write,
    ) -> std::io::Result<()> {
        let Some(time) = self
            .runs
            .iter()
            .find_map(|r| r.histories.as_ref().map(|h| &h.0))
        else {
            return Ok(());
        };
        let mut head = vec![axis.to_owned()];
        for r in &self.runs {
            for v in variables {
                head.push(csv_text(&format!("{v} @ {}", self.label(r))));
            }
        }
        writeln!(w, "{}", head.join(","))?;
        for (i, t) in time.iter().enumerate() {
            let mut row = vec![format!("{t:e}")];
            for r in &self.runs {
                for j in 0..variables.len() {
                    let x = r
                        .histories
                        .as_ref()
                        .filter(|h| h.0.len() == time.len())
                        .map(|h| h.1[j][i]);
                    row.push(x.map(|x| format!("{x:e}")).unwrap_or_default());
                }
            }
            writeln!(w, "{}", row.join(","))?;
        }
        Ok(())
    }

    /// `param=value, ...` of a run (grid values only).
    pub fn label(&self, r: &RunResult) -> String {
        self.parameter_columns
            .iter()
            .zip(&r.values)
            .map(|(c, v)| format!("{c}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `a/b/../c` -> `a/c`, lexically (for the paths the study prints).
fn tidy(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_owned()
    }
}

fn invalid(m: impl std::fmt::Display) -> Error {
    Error::new("study", "validate", m.to_string())
}

impl Study {
    /// Read and check a study file and the system it names (nothing is instantiated).
    pub fn load(path: impl AsRef<Path>) -> Result<Study, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new(path.display().to_string(), "read", e.to_string()))?;
        let de = &mut serde_json::Deserializer::from_str(&text);
        let file: StudyFile = serde_path_to_error::deserialize(de).map_err(|e| {
            Error::new(
                path.display().to_string(),
                "parse",
                format!("at {}: {}", e.path(), e.inner()),
            )
        })?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let system = System::load(base.join(&file.system))?;
        let study = Study {
            file,
            base,
            system,
            reuse_instances: true,
            pool: InstancePool::default(),
        };
        study.plan()?;
        Ok(study)
    }

    fn check_variable(&self, name: &str, what: &str) -> Result<(), Error> {
        let (inst, var) = crate::system::split_name(name)
            .ok_or_else(|| invalid(format!("{what} \"{name}\": expected instance.variable")))?;
        let c =
            self.system.file.index(inst).ok_or_else(|| {
                invalid(format!("{what} \"{name}\": unknown component \"{inst}\""))
            })?;
        if self.system.fmus[c].info.variable(var).is_none() {
            return Err(invalid(format!(
                "{what} \"{name}\": {inst} has no variable \"{var}\""
            )));
        }
        Ok(())
    }

    /// Column names of the results: the reductions, then their ratios to the baseline.
    fn result_columns(&self) -> Vec<String> {
        let mut c = self.number_columns();
        if self.file.baseline.is_some() {
            let ratios: Vec<String> = c.iter().map(|n| baseline::ratio_column(n)).collect();
            c.extend(ratios);
        }
        c
    }

    /// Column names of the reductions (what each run computes).
    fn number_columns(&self) -> Vec<String> {
        match &self.file.analysis {
            Analysis::Transient { reductions, .. } => {
                reductions.iter().map(|r| r.name.clone()).collect()
            }
            Analysis::Shock { .. } => ["SDR", "SVR", "SAR", "RDR"].map(String::from).to_vec(),
            Analysis::Frequency { ratios, .. } => ratios.iter().map(|r| r.name.clone()).collect(),
            Analysis::Psd {
                variables, bands, ..
            } => variables
                .iter()
                .flat_map(|v| {
                    bands
                        .iter()
                        .map(move |b| format!("{v} rms {}-{} Hz", b[0], b[1]))
                })
                .collect(),
        }
    }

    /// Variables the runs must record.
    fn recorded(&self) -> Vec<String> {
        let mut v: Vec<String> = match &self.file.analysis {
            Analysis::Transient {
                reductions,
                histories,
            } => reductions
                .iter()
                .flat_map(|r| {
                    std::iter::once(r.of.clone())
                        .chain(r.over.clone())
                        .chain(r.against.clone())
                })
                .chain(histories.iter().cloned())
                .collect(),
            Analysis::Shock {
                x,
                xdot,
                xddot,
                z,
                x_1,
                xdot_1,
                xddot_1,
                ..
            } => vec![x, xdot, xddot, z, x_1, xdot_1, xddot_1]
                .into_iter()
                .cloned()
                .collect(),
            Analysis::Frequency { ratios, .. } => ratios
                .iter()
                .flat_map(|r| [r.of.clone(), r.over.clone()])
                .collect(),
            Analysis::Psd { variables, .. } => variables.clone(),
        };
        let mut seen = std::collections::HashSet::new();
        v.retain(|x| seen.insert(x.clone()));
        v
    }

    fn parameter_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = self.file.grid.iter().map(|a| a.parameter.clone()).collect();
        match &self.file.analysis {
            Analysis::Shock { parameter, .. } => c.push(parameter.clone()),
            Analysis::Frequency { parameter, .. } => c.push(parameter.clone()),
            Analysis::Transient { .. } | Analysis::Psd { .. } => {}
        }
        c
    }

    /// Every run, in input order; validates names and values.
    fn plan(&self) -> Result<Vec<RunSpec>, Error> {
        let f = &self.file;
        for name in f.set.keys() {
            self.check_variable(name, "set")?;
        }
        for v in self.recorded() {
            self.check_variable(&v, "recorded variable")?;
        }
        let mut axes: Vec<(String, Vec<String>)> = Vec::new();
        let mut tied: Vec<&[String]> = Vec::new();
        for (i, a) in f.grid.iter().enumerate() {
            self.check_variable(&a.parameter, "grid parameter")?;
            for p in &a.also {
                self.check_variable(p, "grid parameter (also)")?;
            }
            tied.push(&a.also);
            let v = a.values.texts(&format!("grid[{i}]")).map_err(invalid)?;
            if let Some(l) = &a.labels
                && l.len() != v.len()
            {
                return Err(invalid(format!(
                    "grid[{i}]: {} labels for {} values",
                    l.len(),
                    v.len()
                )));
            }
            axes.push((a.parameter.clone(), v));
        }
        let mut freq = false;
        match &f.analysis {
            Analysis::Shock {
                parameter, values, ..
            } => {
                self.check_variable(parameter, "shock parameter")?;
                let v = values.numbers("analysis.values").map_err(invalid)?;
                axes.push((parameter.clone(), v.iter().map(|x| x.to_string()).collect()));
            }
            Analysis::Frequency {
                parameter,
                frequencies,
                settle,
                steps_per_period,
                ..
            } => {
                self.check_variable(parameter, "frequency parameter")?;
                let v = frequencies
                    .numbers("analysis.frequencies")
                    .map_err(invalid)?;
                if let Some(x) = v.iter().find(|x| !(**x > 0.0)) {
                    return Err(invalid(format!(
                        "analysis.frequencies: {x} is not positive"
                    )));
                }
                if *steps_per_period < 4 {
                    return Err(invalid("analysis.steps_per_period: at least 4"));
                }
                if settle.min_periods < 2 || settle.max_periods < settle.min_periods {
                    return Err(invalid(
                        "analysis.settle: need 2 <= min_periods <= max_periods",
                    ));
                }
                if !(settle.tolerance > 0.0) {
                    return Err(invalid("analysis.settle.tolerance: must be positive"));
                }
                axes.push((parameter.clone(), v.iter().map(|x| x.to_string()).collect()));
                freq = true;
            }
            Analysis::Psd {
                from,
                segment,
                bands,
                ..
            } => {
                if !(*from >= 0.0 && *segment > 0.0) {
                    return Err(invalid("analysis: need from >= 0 and segment > 0"));
                }
                if let Some(b) = bands.iter().find(|b| !(b[0] >= 0.0 && b[1] > b[0])) {
                    return Err(invalid(format!(
                        "analysis.bands: {b:?} is not 0 <= lo < hi"
                    )));
                }
            }
            Analysis::Transient { reductions, .. } => {
                for r in reductions {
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
            }
        }
        let unit = match &f.analysis {
            Analysis::Frequency { unit, .. } => *unit,
            _ => FrequencyUnit::Hz,
        };
        let base: Vec<(String, String)> =
            f.set.iter().map(|(k, v)| (k.clone(), v.text())).collect();
        let mut runs = product(base.clone(), &axes, &tied, freq, unit);
        if let Some(b) = &f.baseline {
            if !matches!(f.analysis, Analysis::Transient { .. }) {
                return Err(invalid("baseline: ratio columns need a transient analysis"));
            }
            for name in b.set.keys() {
                self.check_variable(name, "baseline set")?;
            }
            let kept = b.kept_axes(&f.grid).map_err(invalid)?;
            let axes: Vec<_> = kept.iter().map(|&i| axes[i].clone()).collect();
            let tied: Vec<&[String]> = kept.iter().map(|&i| tied[i]).collect();
            let extra: Vec<(String, String)> =
                b.set.iter().map(|(k, v)| (k.clone(), v.text())).collect();
            runs.extend(
                product(base, &axes, &tied, false, unit)
                    .into_iter()
                    .map(|mut r| {
                        r.set.extend(extra.iter().cloned());
                        r.baseline = true;
                        r
                    }),
            );
        }
        Ok(runs)
    }

    /// Run every simulation on `threads` threads (rayon's default when `None`), with a
    /// progress bar on a terminal unless `quiet`.
    pub fn run(&self, threads: Option<usize>, quiet: bool) -> Result<StudyResult, Error> {
        let plan = self.plan()?;
        let runs = self.execute(&plan, threads, quiet)?;
        Ok(self.assemble(&plan, runs))
    }

    /// The results of `plan`'s runs (all of them, or a shard's): grid runs, then baseline
    /// runs, each with the ratio columns of its baseline.
    fn assemble(&self, plan: &[RunSpec], mut runs: Vec<RunResult>) -> StudyResult {
        let n_grid = plan.iter().take_while(|r| !r.baseline).count();
        let base_runs = runs.split_off(n_grid);
        let baseline = self.file.baseline.as_ref().map(|b| {
            let kept = b.kept_axes(&self.file.grid).expect("checked by plan");
            baseline::append_ratios(&mut runs, &base_runs, &kept);
            Box::new(StudyResult {
                parameter_columns: kept
                    .iter()
                    .map(|&i| self.file.grid[i].parameter.clone())
                    .collect(),
                number_columns: self.number_columns(),
                runs: base_runs,
                baseline: None,
            })
        });
        StudyResult {
            parameter_columns: self.parameter_columns(),
            number_columns: self.result_columns(),
            runs,
            baseline,
        }
    }

    /// Run `specs` on `threads` threads (rayon's default when `None`), with a progress bar
    /// on a terminal unless `quiet`; the raw results (reductions only), in input order.
    fn execute(
        &self,
        specs: &[RunSpec],
        threads: Option<usize>,
        quiet: bool,
    ) -> Result<Vec<RunResult>, Error> {
        let (record, number_columns) = (self.recorded(), self.number_columns());
        let plan = specs;
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::with_draw_target(
                Some(plan.len() as u64),
                ProgressDrawTarget::stderr(),
            );
            if let Ok(style) =
                ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} runs, eta {eta}")
            {
                b.set_style(style.progress_chars("=> "));
            }
            b.set_message(self.file.title.clone().unwrap_or_else(|| "study".into()));
            b
        };
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(n) = threads {
            pool = pool.num_threads(n.max(1));
        }
        let pool = pool
            .build()
            .map_err(|e| Error::new("study", "threads", e.to_string()))?;
        // One run per work item (`with_max_len(1)`): run costs differ tenfold (a sweep's low
        // frequencies need more steps), and rayon's default chunks would leave one thread
        // with the expensive end of the list.
        let runs: Vec<RunResult> = pool.install(|| {
            plan.par_iter()
                .with_max_len(1)
                .map(|spec| {
                    let r = self.one(spec, &record, number_columns.len());
                    bar.inc(1);
                    r
                })
                .collect()
        });
        bar.finish_and_clear();
        Ok(runs)
    }

    /// One run; `record` (the variables every run records) and `n_numbers` (the number of
    /// result columns) are the same for all runs and computed once by [`Study::run`].
    fn one(&self, spec: &RunSpec, record: &[String], n_numbers: usize) -> RunResult {
        let mut out = RunResult {
            values: spec.values.clone(),
            numbers: vec![f64::NAN; n_numbers],
            ..RunResult::default()
        };
        let opts = RunOptions {
            set: spec.set.clone(),
            stop: self.file.stop,
            step: self.file.step,
            record: Some(record.to_vec()),
            decimation: Some(1),
            ..RunOptions::default()
        };
        let result = match &self.file.analysis {
            Analysis::Transient {
                reductions,
                histories,
            } => self.transient(&opts, reductions, histories, &mut out),
            Analysis::Psd {
                variables,
                from,
                segment,
                bands,
            } => self.psd(&opts, variables, *from, *segment, bands, &mut out),
            Analysis::Shock {
                x,
                xdot,
                xddot,
                z,
                x_1,
                xdot_1,
                xddot_1,
                ..
            } => {
                let pairs = [(x, x_1), (xdot, xdot_1), (xddot, xddot_1), (z, x_1)];
                let reductions: Vec<Reduction> = pairs
                    .iter()
                    .zip(["SDR", "SVR", "SAR", "RDR"])
                    .map(|((of, over), name)| Reduction {
                        name: name.into(),
                        of: (*of).clone(),
                        reduce: Reduce::Peak,
                        over: Some((*over).clone()),
                        against: None,
                        from: None,
                        to: None,
                        band: default_band(),
                        scale: 1.0,
                    })
                    .collect();
                self.transient(&opts, &reductions, &[], &mut out)
            }
            Analysis::Frequency {
                ratios,
                amplitude,
                settle,
                steps_per_period,
                ..
            } => self.frequency(
                opts,
                spec.f_hz.expect("frequency runs have one"),
                ratios,
                *amplitude,
                settle,
                *steps_per_period,
                &mut out,
            ),
        };
        if let Err(e) = result {
            let mut m = format!("{}: {}", e.component, e.function);
            if let Some(t) = e.time {
                m.push_str(&format!(" at t = {t}"));
            }
            if !e.message.is_empty() {
                m.push_str(&format!(": {}", e.message));
            }
            // The FMU's own reason: its last error messages.
            let reasons: Vec<&String> = e
                .log
                .iter()
                .filter(|l| l.starts_with("[ERROR]") || l.starts_with("[WARN]"))
                .collect();
            for line in reasons.iter().rev().take(2).rev() {
                m.push_str(&format!(" | {line}"));
            }
            out.numbers.iter_mut().for_each(|x| *x = f64::NAN);
            out.error = Some(m);
        }
        out
    }

    /// One run of the system to its stop time: the recorder and its time column.
    fn run_recorded(&self, opts: &RunOptions) -> Result<(Recorder, Vec<f64>), Error> {
        let pool = self.reuse_instances.then_some(&self.pool);
        let (rec, res) = self.system.run_pooled(opts, pool);
        res?;
        let rec = rec.expect("a successful run has a recorder");
        let time = column(&rec, "time")?;
        Ok((rec, time))
    }

    fn psd(
        &self,
        opts: &RunOptions,
        variables: &[String],
        from: f64,
        segment: f64,
        bands: &[[f64; 2]],
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let (rec, time) = self.run_recorded(opts)?;
        let first = time.iter().position(|&t| t >= from).unwrap_or(time.len());
        let h = opts.step.unwrap_or(self.system.file.experiment.step);
        let n = (segment / h).round() as usize;
        let fail = |m: String| Error::new("study", "psd", m);
        let mut freq = Vec::new();
        let mut cols = Vec::new();
        for (j, v) in variables.iter().enumerate() {
            let x = column(&rec, v)?;
            let (f, p) = crate::spectrum::welch(&x[first..], 1.0 / h, n).ok_or_else(|| {
                fail(format!(
                    "{v}: {} samples after t = {from} s, fewer than one segment of {n} (segment = {segment} s, step = {h} s)",
                    x.len() - first
                ))
            })?;
            for (k, b) in bands.iter().enumerate() {
                out.numbers[j * bands.len() + k] = crate::spectrum::band_rms(&f, &p, b[0], b[1]);
            }
            freq = f;
            cols.push(p);
        }
        out.histories = Some((freq, cols));
        Ok(())
    }

    fn transient(
        &self,
        opts: &RunOptions,
        reductions: &[Reduction],
        histories: &[String],
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let (rec, time) = self.run_recorded(opts)?;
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

    #[allow(clippy::too_many_arguments)]
    fn frequency(
        &self,
        mut opts: RunOptions,
        f_hz: f64,
        ratios: &[Ratio],
        amplitude: Amplitude,
        settle: &Settle,
        steps_per_period: u32,
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let period = 1.0 / f_hz;
        let h_max = opts.step.unwrap_or(self.system.file.experiment.step);
        let n_per = (steps_per_period as f64).max((period / h_max).ceil()) as usize;
        let h = period / n_per as f64;
        opts.step = Some(h);
        let t0 = self.system.file.experiment.start;
        let mut periods = settle.periods.unwrap_or(settle.min_periods).max(1);
        loop {
            // `periods` settling periods, then the measured one.
            opts.stop = Some(t0 + (periods + 1) as f64 * period);
            let pool = self.reuse_instances.then_some(&self.pool);
            let (rec, res) = self.system.run_pooled(&opts, pool);
            res?;
            let rec = rec.expect("a successful run has a recorder");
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
                Ok(measure(&v[end - n_per..=end], amplitude))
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

    /// Write the CSV(s) and plots the study file asks for; returns the files written.
    pub fn write(&self, result: &StudyResult) -> Result<Vec<PathBuf>, Error> {
        let io = |p: &Path, e: std::io::Error| {
            Error::new("study", "write", format!("{}: {e}", p.display()))
        };
        let mut written = Vec::new();
        let csv = tidy(&self.base.join(&self.file.csv));
        if let Some(d) = csv.parent() {
            std::fs::create_dir_all(d).map_err(|e| io(d, e))?;
        }
        let mut w = std::io::BufWriter::new(std::fs::File::create(&csv).map_err(|e| io(&csv, e))?);
        result.write_csv(&mut w).map_err(|e| io(&csv, e))?;
        drop(w);
        written.push(csv.clone());
        if let Some(b) = &result.baseline {
            let p = csv.with_file_name(format!(
                "{}_baseline.csv",
                csv.file_stem().and_then(|s| s.to_str()).unwrap_or("study")
            ));
            let mut w = std::io::BufWriter::new(std::fs::File::create(&p).map_err(|e| io(&p, e))?);
            b.write_csv(&mut w).map_err(|e| io(&p, e))?;
            drop(w);
            written.push(p);
        }
        let series = match &self.file.analysis {
            Analysis::Transient { histories, .. } => Some((histories, "histories", "time")),
            Analysis::Psd { variables, .. } => Some((variables, "psd", "frequency")),
            _ => None,
        };
        if let Some((variables, suffix, axis)) = series
            && !variables.is_empty()
        {
            let p = csv.with_file_name(format!(
                "{}_{suffix}.csv",
                csv.file_stem().and_then(|s| s.to_str()).unwrap_or("study")
            ));
            let mut w = std::io::BufWriter::new(std::fs::File::create(&p).map_err(|e| io(&p, e))?);
            result
                .write_histories(variables, axis, &mut w)
                .map_err(|e| io(&p, e))?;
            written.push(p);
        }
        for spec in &self.file.plots {
            let p = tidy(&self.base.join(&spec.file));
            if let Some(d) = p.parent() {
                std::fs::create_dir_all(d).map_err(|e| io(d, e))?;
            }
            crate::plot::plot(self, result, spec, &p)
                .map_err(|m| Error::new("study", "plot", format!("{}: {m}", p.display())))?;
            written.push(p);
        }
        Ok(written)
    }

    /// Legend label of a run: the grid labels (or `param=value`) of its grid values.
    pub fn run_label(&self, r: &RunResult) -> String {
        let parts: Vec<String> = self
            .file
            .grid
            .iter()
            .zip(&r.values)
            .enumerate()
            .map(|(i, (a, v))| {
                let texts = a.values.texts("").unwrap_or_default();
                match (&a.labels, texts.iter().position(|t| t == v)) {
                    (Some(l), Some(k)) => l[k].clone(),
                    _ => format!("{}={v}", self.file.grid[i].parameter),
                }
            })
            .collect();
        parts.join(", ")
    }
}

/// The Cartesian product of `axes` (first slowest), each run starting from the settings
/// `base`; with `freq`, the last axis is the excitation frequency in `unit`.
fn product(
    base: Vec<(String, String)>,
    axes: &[(String, Vec<String>)],
    tied: &[&[String]],
    freq: bool,
    unit: FrequencyUnit,
) -> Vec<RunSpec> {
    let mut runs = vec![RunSpec {
        values: Vec::new(),
        set: base,
        f_hz: None,
        baseline: false,
    }];
    for (ai, (p, vals)) in axes.iter().enumerate() {
        let last = ai + 1 == axes.len();
        let also: &[String] = tied.get(ai).copied().unwrap_or_default();
        runs = runs
            .into_iter()
            .flat_map(|r| {
                vals.iter().map(move |v| {
                    let mut r = r.clone();
                    r.values.push(v.clone());
                    r.set.push((p.clone(), v.clone()));
                    for a in also {
                        r.set.push((a.clone(), v.clone()));
                    }
                    if freq && last {
                        let x: f64 = v.parse().expect("checked");
                        r.f_hz = Some(match unit {
                            FrequencyUnit::Hz => x,
                            FrequencyUnit::RadPerSecond => x / std::f64::consts::TAU,
                        });
                    }
                    r
                })
            })
            .collect();
    }
    runs
}

fn column(rec: &Recorder, name: &str) -> Result<Vec<f64>, Error> {
    rec.column(name)
        .ok_or_else(|| Error::new("study", "reduce", format!("{name} was not recorded")))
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
