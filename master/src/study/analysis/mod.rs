//! The analysis types of a study, one file each behind the [`Analysis`] trait, and the
//! registry ([`TYPES`]) that maps the study file's `"type"` to its parser.
//!
//! An analysis says what its runs record, which axis it sweeps (if any), how it checks its
//! settings against the system, how one run is simulated and reduced to the numbers of one
//! results row, and which series (time histories, spectra) it writes beside the CSV. The
//! study does everything else (the grid, the parallel runs, the baseline, the CSV, the
//! plots, the shards) the same way for every type.
//!
//! A new analysis type is a new file here with a `Deserialize` struct that implements
//! [`Analysis`], and one line in [`TYPES`] (`docs/study-format.md` documents its fields).

use std::any::Any;

use serde::Deserialize;
use serde::de::{DeserializeOwned, Deserializer, Error as _};

use crate::recorder::Folds;
pub(crate) use crate::study::invalid;
pub(crate) use crate::study::schema::one;
use crate::study::{RunResult, RunSpec, Study};
use crate::{Error, Recorder, RunOptions};

#[cfg(feature = "monolithic")]
pub mod equivalent_cycle;
pub mod frequency;
#[cfg(feature = "monolithic")]
pub mod linearized_psd;
pub mod psd;
pub mod shock;
pub mod transient;

/// Parses the fields of one analysis type (the study file's `analysis` object without its
/// `"type"`).
type Parse = fn(serde_json::Value) -> Result<Box<dyn Analysis>, String>;

/// Every analysis type: its `"type"` name and parser.
pub const TYPES: &[(&str, Parse)] = &[
    ("transient", parse::<transient::Transient>),
    ("shock", parse::<shock::Shock>),
    ("psd", parse::<psd::Psd>),
    ("frequency", parse::<frequency::Frequency>),
    #[cfg(feature = "monolithic")]
    ("linearized_psd", parse::<linearized_psd::LinearizedPsd>),
    #[cfg(feature = "monolithic")]
    (
        "equivalent_cycle",
        parse::<equivalent_cycle::EquivalentCycle>,
    ),
];

/// A parameter an analysis sweeps: the last (fastest) axis of the runs, after the grid.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub parameter: String,
    pub values: Vec<f64>,
}

/// Series every run keeps (in [`RunResult::histories`]), written side by side to
/// `<csv stem>_<suffix>.csv` with the first column `axis`.
pub struct SeriesFile<'a> {
    pub variables: &'a [String],
    pub suffix: &'static str,
    /// `time` or `frequency`: also the x of the plots that draw the series.
    pub axis: &'static str,
}

/// One analysis type of a study file.
pub trait Analysis: std::fmt::Debug + Send + Sync + Any {
    /// The result columns of one run (before any baseline ratios).
    fn columns(&self) -> Vec<String>;

    /// `instance.variable` names every run records (repeats are dropped by the study).
    fn recorded(&self) -> Vec<String>;

    /// Check the settings (the variables they name, with [`Study::check_variable`]) and
    /// return the swept parameter, if the analysis has one.
    fn check(&self, study: &Study) -> Result<Option<Sweep>, Error>;

    /// Simulate the run `spec` (with `opts` made from it, recording [`Analysis::recorded`])
    /// and fill `out.numbers` (NaN-initialized, one per column), and `out.histories` if the
    /// analysis has [`Analysis::series`]. The default is that of the time-domain analyses:
    /// simulate to the stop time and [`Analysis::reduce`] the recording.
    fn run(
        &self,
        study: &Study,
        opts: RunOptions,
        spec: &RunSpec,
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let _ = spec;
        let (rec, time) = study.run_recorded(&opts)?;
        out.ended.clone_from(&rec.ended);
        let step = opts.step.unwrap_or(study.system.file.experiment.step);
        self.reduce(Recording { rec, time, step }, out)
    }

    /// What the runs of the default [`Analysis::run`] reduce as they are recorded, and the
    /// columns they still store ([`crate::Recorder::fold`]); `None` stores every recorded
    /// column. [`Analysis::reduce`] then finds the folded values in the recorder.
    fn folds(&self) -> Option<Folds> {
        None
    }

    /// Reduce one run's recording into `out` as [`Analysis::run`] says: what an analysis
    /// that keeps the default `run` implements. An analysis with its own `run` never gets
    /// here; the default says so.
    fn reduce(&self, run: Recording, out: &mut RunResult) -> Result<(), Error> {
        let _ = (run, out);
        Err(Error::new(
            "study",
            "analysis",
            "this analysis type has its own run and reduces no recording",
        ))
    }

    /// The series written beside the CSV, if any.
    fn series(&self) -> Option<SeriesFile<'_>> {
        None
    }

    /// Why the study cannot be sharded (shards carry the per-run numbers only).
    fn shardable(&self) -> Result<(), String> {
        Ok(())
    }

    /// Whether a `baseline` (ratio columns) applies.
    fn takes_baseline(&self) -> bool {
        false
    }

    /// For changing a loaded study's settings (tests, benchmarks): see
    /// [`crate::study::StudyFile::analysis_mut`].
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

fn parse<A: Analysis + DeserializeOwned>(
    v: serde_json::Value,
) -> Result<Box<dyn Analysis>, String> {
    serde_path_to_error::deserialize::<_, A>(v)
        .map(|a| Box::new(a) as Box<dyn Analysis>)
        .map_err(|e| match e.path().to_string().as_str() {
            "." => e.inner().to_string(),
            p => format!("{p}: {}", e.inner()),
        })
}

impl<'de> Deserialize<'de> for Box<dyn Analysis> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut fields = serde_json::Map::deserialize(d)?;
        let ty = match fields.remove("type") {
            Some(serde_json::Value::String(s)) => s,
            Some(other) => return Err(D::Error::custom(format!("type: {other} is not a string"))),
            None => return Err(D::Error::missing_field("type")),
        };
        let (_, parse) = TYPES.iter().find(|(name, _)| *name == ty).ok_or_else(|| {
            let names: Vec<String> = TYPES.iter().map(|(n, _)| format!("`{n}`")).collect();
            D::Error::custom(format!(
                "unknown variant `{ty}`, expected one of {}",
                names.join(", ")
            ))
        })?;
        parse(serde_json::Value::Object(fields)).map_err(D::Error::custom)
    }
}

/// One run's recording, simulated to the stop time: what [`Analysis::reduce`] reduces.
pub struct Recording {
    pub rec: Recorder,
    /// The recorded time column (empty when a folding recorder stored no column).
    pub time: Vec<f64>,
    /// The base communication step of the run (s).
    pub step: f64,
}

/// The recorded column `name`.
fn column(rec: &Recorder, name: &str) -> Result<Vec<f64>, Error> {
    rec.column(name)
        .ok_or_else(|| Error::new("study", "reduce", format!("{name} was not recorded")))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_text(text: &str) -> Result<Box<dyn Analysis>, String> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize::<_, Box<dyn Analysis>>(de)
            .map_err(|e| format!("{}: {}", e.path(), e.inner()))
    }

    #[test]
    fn the_type_picks_the_parser_and_errors_name_the_field() {
        let mut a = parse_text(
            r#"{"parameter": "road.f", "type": "frequency", "frequencies": [1, 2],
                "ratios": [{"name": "T", "of": "a.x", "over": "b.x"}]}"#,
        )
        .unwrap();
        let f = a
            .as_any_mut()
            .downcast_mut::<frequency::Frequency>()
            .unwrap();
        assert_eq!((f.steps_per_period, f.settle.max_periods), (200, 512));
        assert_eq!(a.columns(), ["T"]);
        assert_eq!(a.recorded(), ["a.x", "b.x"]);
        let e = parse_text(r#"{"type": "linearized", "variables": []}"#).unwrap_err();
        assert!(
            e.contains("unknown variant `linearized`, expected one of `transient`"),
            "{e}"
        );
        let e = parse_text(
            r#"{"type": "transient", "reductions": [{"name": "p", "of": "a.x", "reduce": "top"}]}"#,
        )
        .unwrap_err();
        assert!(
            e.contains("reductions[0].reduce: unknown variant `top`"),
            "{e}"
        );
        let e = parse_text(r#"{"type": "psd", "variables": [], "from": 0, "segment": 1, "x": 1}"#)
            .unwrap_err();
        assert!(e.contains("unknown field `x`"), "{e}");
        assert!(
            parse_text(r#"{"variables": []}"#)
                .unwrap_err()
                .contains("`type`")
        );
    }
}
