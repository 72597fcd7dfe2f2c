//! Studies: many runs of one [`System`], each reduced to the numbers the thesis plots.
//!
//! A study file (JSON, `docs/study-format.md`) names a system file, fixed settings, an
//! optional grid of parameters (Cartesian product, first axis slowest) and one analysis,
//! one of the types in [`analysis`] (one file each behind the [`Analysis`] trait):
//! [`transient`](analysis::transient), [`shock`](analysis::shock),
//! [`psd`](analysis::psd), [`frequency`](analysis::frequency), and (from the physics of the
//! `suspension` crate, nothing simulated) [`linearized_psd`](analysis::linearized_psd),
//! [`equivalent_cycle`](analysis::equivalent_cycle).
//!
//! - [`schema`]: the study file; [`plan`]: its runs, checked against the system;
//! - this file: running them; [`output`]: the CSV files and (through [`plots`], on
//!   [`crate::plot`]) the PNG plots.
//!
//! Runs are independent: each starts from FMU instances in the state after
//! `fmi2Instantiate` (instantiated once per thread and reused through `fmi2Reset`, see
//! [`crate::InstancePool`]; the model descriptions are read once per study), they execute
//! in parallel on a rayon pool, and the results come back in input order, so the CSV does
//! not depend on the number of threads. A failed run is reported (component, time,
//! message) in the CSV's `error` column and on stderr; the other runs go on and the study
//! exits non-zero.
//!
//! A run records only what its analysis reads: a transient or shock run reduces its
//! variables as the rows are recorded ([`Analysis::folds`], [`crate::Recorder::fold`]) and
//! stores only the columns still needed whole (settling times, histories), with the same
//! results to the bit as reducing stored columns.
//!
//! A transient study may have a `baseline` ([`baseline`]): a reference design run for each
//! combination of the axes it depends on, giving ratio columns. [`shard`] runs a part of a
//! study's runs and merges parts into the whole study's outputs (for Dask, or any other
//! way of spreading the parts over machines).

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::{Error, InstancePool, Recorder, RunOptions, System};

pub mod analysis;
pub mod baseline;
pub mod output;
pub mod plan;
mod plots;
pub mod schema;
pub mod shard;

pub use analysis::frequency::{Amplitude, Frequency, FrequencyUnit, Ratio, Settle, measure};
pub use analysis::psd::Psd;
pub use analysis::shock::Shock;
pub use analysis::transient::{Reduce, Reduction, Transient, reduce, work};
pub use analysis::{Analysis, SeriesFile, Sweep};
pub use baseline::Baseline;
pub use plan::RunSpec;
pub use schema::{Axis, PlotKind, PlotSpec, RangeSpec, StudyFile, Values};
pub use shard::Shard;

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
    /// Set when a component ended the run before the stop time by asking to terminate
    /// (the results CSV then has `end_time` and `ended_by` columns).
    pub ended: Option<crate::Ended>,
    /// The series of [`Analysis::series`]: the axis (time or frequency), then one column
    /// per variable.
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

pub(crate) fn invalid(m: impl std::fmt::Display) -> Error {
    Error::new("study", "validate", m.to_string())
}

impl Study {
    /// Read and check a study file and the system it names (nothing is instantiated).
    pub fn load(path: impl AsRef<Path>) -> Result<Study, Error> {
        Study::load_with(path, None)
    }

    /// [`Study::load`], the system with the FMUs of version `fmi` ([`System::load_with`]).
    pub fn load_with(
        path: impl AsRef<Path>,
        fmi: Option<crate::FmiVersion>,
    ) -> Result<Study, Error> {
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
        let system = System::load_with(base.join(&file.system), fmi)?;
        let study = Study {
            file,
            base,
            system,
            reuse_instances: true,
            pool: InstancePool::default(),
        };
        study.checked()?;
        Ok(study)
    }

    /// Run every simulation on `threads` threads (rayon's default when `None`), with a
    /// progress bar on a terminal unless `quiet`.
    pub fn run(&self, threads: Option<usize>, quiet: bool) -> Result<StudyResult, Error> {
        let plan = self.checked()?;
        let runs = self.execute(&plan.specs(0..plan.len()), threads, quiet)?;
        Ok(self.assemble(plan.grid_runs(), runs))
    }

    /// The results of every run of the study, in order: `n_grid` grid runs, then the
    /// baseline runs, each with the ratio columns of its baseline.
    fn assemble(&self, n_grid: usize, mut runs: Vec<RunResult>) -> StudyResult {
        let base_runs = runs.split_off(n_grid);
        let baseline = self.file.baseline.as_ref().map(|b| {
            let kept = b.kept_axes(&self.file.grid).expect("checked by plan");
            baseline::append_ratios(&mut runs, &base_runs, &kept);
            Box::new(StudyResult {
                parameter_columns: kept
                    .iter()
                    .map(|&i| self.file.grid[i].parameter.clone())
                    .collect(),
                number_columns: self.file.analysis.columns(),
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
        let (record, n_numbers) = (self.recorded(), self.file.analysis.columns().len());
        let fold = self.file.analysis.folds().map(std::sync::Arc::new);
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::with_draw_target(
                Some(specs.len() as u64),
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
            specs
                .par_iter()
                .with_max_len(1)
                .map(|spec| {
                    let r = self.one(spec, &record, &fold, n_numbers);
                    bar.inc(1);
                    r
                })
                .collect()
        });
        bar.finish_and_clear();
        Ok(runs)
    }

    /// One run; `record` (the variables every run records), `fold` (what it reduces as it
    /// records, [`Analysis::folds`]) and `n_numbers` (the number of result columns) are the
    /// same for all runs and computed once by [`Study::execute`].
    fn one(
        &self,
        spec: &RunSpec,
        record: &[String],
        fold: &Option<std::sync::Arc<crate::recorder::Folds>>,
        n_numbers: usize,
    ) -> RunResult {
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
            fold: fold.clone(),
            ..RunOptions::default()
        };
        if let Err(e) = self.file.analysis.run(self, opts, spec, &mut out) {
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

    /// One run of the system as `opts` says, on the study's instance pool (unless
    /// [`Study::reuse_instances`] is off): its recorder.
    pub fn run_system(&self, opts: &RunOptions) -> Result<Recorder, Error> {
        let pool = self.reuse_instances.then_some(&self.pool);
        let (rec, res) = self.system.run_pooled(opts, pool);
        res?;
        Ok(rec.expect("a successful run has a recorder"))
    }

    /// [`Study::run_system`] and the recorded time column (empty when a folding recorder,
    /// [`RunOptions::fold`], stores no column: every reduction was computed on the fly).
    pub fn run_recorded(&self, opts: &RunOptions) -> Result<(Recorder, Vec<f64>), Error> {
        let rec = self.run_system(opts)?;
        let time = rec.column("time").unwrap_or_default();
        Ok((rec, time))
    }
}
