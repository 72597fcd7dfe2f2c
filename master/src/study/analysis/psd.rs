//! `"type": "psd"`: power spectral densities (Welch, [`crate::spectrum`]) of stationary
//! responses, e.g. to a random road (Figs. 5.15-5.22): the spectra of every run go to
//! `<csv stem>_psd.csv`, and the RMS values in chosen frequency bands are the result
//! columns `<variable> rms <lo>-<hi> Hz`.

use std::any::Any;

use serde::Deserialize;

use super::{Analysis, Recording, SeriesFile, Sweep, column, invalid};
use crate::Error;
use crate::study::{RunResult, Study};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Psd {
    /// Variables whose PSDs are estimated (every run); written to `<csv stem>_psd.csv`.
    pub variables: Vec<String>,
    /// Start of the analysed record (s): the transient before it is discarded.
    pub from: f64,
    /// Welch segment length (s): the frequency resolution is 1 / segment.
    pub segment: f64,
    /// Frequency bands `[lo, hi]` (Hz) whose RMS values are the CSV columns
    /// `<variable> rms <lo>-<hi> Hz`.
    #[serde(default)]
    pub bands: Vec<[f64; 2]>,
}

impl Analysis for Psd {
    fn columns(&self) -> Vec<String> {
        self.variables
            .iter()
            .flat_map(|v| {
                self.bands
                    .iter()
                    .map(move |b| format!("{v} rms {}-{} Hz", b[0], b[1]))
            })
            .collect()
    }

    fn recorded(&self) -> Vec<String> {
        self.variables.clone()
    }

    fn check(&self, _: &Study) -> Result<Option<Sweep>, Error> {
        if !(self.from >= 0.0 && self.segment > 0.0) {
            return Err(invalid("analysis: need from >= 0 and segment > 0"));
        }
        if let Some(b) = self.bands.iter().find(|b| !(b[0] >= 0.0 && b[1] > b[0])) {
            return Err(invalid(format!(
                "analysis.bands: {b:?} is not 0 <= lo < hi"
            )));
        }
        Ok(None)
    }

    fn reduce(&self, run: Recording, out: &mut RunResult) -> Result<(), Error> {
        let (rec, time, h) = (&run.rec, &run.time, run.step);
        let (from, segment, bands) = (self.from, self.segment, &self.bands);
        let first = time.iter().position(|&t| t >= from).unwrap_or(time.len());
        let n = (segment / h).round() as usize;
        let fail = |m: String| Error::new("study", "psd", m);
        let mut freq = Vec::new();
        let mut cols = Vec::new();
        for (j, v) in self.variables.iter().enumerate() {
            let x = column(rec, v)?;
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

    fn series(&self) -> Option<SeriesFile<'_>> {
        Some(SeriesFile {
            variables: &self.variables,
            suffix: "psd",
            axis: "frequency",
        })
    }

    fn shardable(&self) -> Result<(), String> {
        Err("a psd study writes spectra, which shards do not carry: run it whole".into())
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}
