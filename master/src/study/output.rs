//! What a study writes: the results CSV, the baseline CSV, the series CSV of the analysis
//! (time histories or spectra) and the PNG plots.

use std::path::{Path, PathBuf};

use super::{RunResult, Study, StudyResult};
use crate::Error;
use crate::csv_out::{CsvWriter, one_line};

impl StudyResult {
    /// CSV: parameter columns, reductions, then `periods,settled` for frequency sweeps,
    /// `end_time,ended_by` when a component ended some run before the stop time (empty for
    /// the runs that reached it), and `error` (empty when the run succeeded).
    pub fn write_csv(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        let freq = self.runs.iter().any(|r| r.periods.is_some());
        let ended = self.runs.iter().any(|r| r.ended.is_some());
        let mut head: Vec<String> = self.parameter_columns.clone();
        head.extend(self.number_columns.iter().cloned());
        if freq {
            head.push("periods".into());
            head.push("settled".into());
        }
        if ended {
            head.push("end_time".into());
            head.push("ended_by".into());
        }
        head.push("error".into());
        let mut out = CsvWriter::new(w);
        out.row(&head)?;
        for r in &self.runs {
            for v in &r.values {
                out.text(&one_line(v))?;
            }
            for x in &r.numbers {
                if x.is_finite() {
                    out.cell(format_args!("{x:e}"))?;
                } else {
                    out.text("")?;
                }
            }
            if freq {
                out.text(&r.periods.map(|p| p.to_string()).unwrap_or_default())?;
                out.text(&r.settled.map(|s| s.to_string()).unwrap_or_default())?;
            }
            if ended {
                match &r.ended {
                    Some(e) => {
                        out.cell(format_args!("{:e}", e.time))?;
                        out.text(&one_line(&e.component))?;
                    }
                    None => {
                        out.text("")?;
                        out.text("")?;
                    }
                }
            }
            out.text(&one_line(r.error.as_deref().unwrap_or("")))?;
            out.end_row()?;
        }
        out.flush()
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
        let mut out = CsvWriter::new(w);
        out.text(axis)?;
        for r in &self.runs {
            for v in variables {
                out.text(&one_line(&format!("{v} @ {}", self.label(r))))?;
            }
        }
        out.end_row()?;
        for (i, t) in time.iter().enumerate() {
            out.cell(format_args!("{t:e}"))?;
            for r in &self.runs {
                for j in 0..variables.len() {
                    let x = r
                        .histories
                        .as_ref()
                        .filter(|h| h.0.len() == time.len())
                        .map(|h| h.1[j][i]);
                    match x {
                        Some(x) => out.cell(format_args!("{x:e}"))?,
                        None => out.text("")?,
                    }
                }
            }
            out.end_row()?;
        }
        out.flush()
    }
}

impl Study {
    /// Write the CSV(s) and plots the study file asks for; returns the files written.
    pub fn write(&self, result: &StudyResult) -> Result<Vec<PathBuf>, Error> {
        let io = |p: &Path, e: std::io::Error| {
            Error::new("study", "write", format!("{}: {e}", p.display()))
        };
        let create = |p: &Path| {
            std::fs::File::create(p)
                .map(std::io::BufWriter::new)
                .map_err(|e| io(p, e))
        };
        let mut written = Vec::new();
        let csv = tidy(&self.base.join(&self.file.csv));
        if let Some(d) = csv.parent() {
            std::fs::create_dir_all(d).map_err(|e| io(d, e))?;
        }
        let beside = |suffix: &str| {
            csv.with_file_name(format!(
                "{}_{suffix}.csv",
                csv.file_stem().and_then(|s| s.to_str()).unwrap_or("study")
            ))
        };
        let mut w = create(&csv)?;
        result.write_csv(&mut w).map_err(|e| io(&csv, e))?;
        drop(w);
        written.push(csv.clone());
        if let Some(b) = &result.baseline {
            let p = beside("baseline");
            let mut w = create(&p)?;
            b.write_csv(&mut w).map_err(|e| io(&p, e))?;
            drop(w);
            written.push(p);
        }
        if let Some(s) = self.file.analysis.series()
            && !s.variables.is_empty()
        {
            let p = beside(s.suffix);
            let mut w = create(&p)?;
            result
                .write_histories(s.variables, s.axis, &mut w)
                .map_err(|e| io(&p, e))?;
            written.push(p);
        }
        for spec in &self.file.plots {
            let p = tidy(&self.base.join(&spec.file));
            if let Some(d) = p.parent() {
                std::fs::create_dir_all(d).map_err(|e| io(d, e))?;
            }
            self.plot(result, spec, &p)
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
