//! Studies in pieces: `cosim study STUDY --shard K/N` runs the K-th of N contiguous parts
//! of a study's runs (in input order, baseline runs last) and writes their raw results as
//! JSON lines; `cosim study STUDY --merge FILES...` reads any set of shard files that
//! together cover every run once, and writes the same CSV and plots as running the whole
//! study on one machine (byte-identical: the numbers travel as Rust's shortest round-trip
//! text, which parses back to the same bits, and the ratio columns, the CSV and the plots
//! are made by the same code from the same values). `tools/dask_study.py` distributes the
//! shards over a Dask cluster with it.
//!
//! A shard file is one header line `{"runs", "shard"}` then one line per run
//! `{"index", "values", "numbers", "periods", "settled", "error"}`. The merge checks that
//! the shards come from the same study (run count, every run's grid values).

use std::ops::Range;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{RunResult, Study};
use crate::Error;

/// `K/N`: the K-th (1-based) of N parts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s}: expected K/N with 1 <= K <= N");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl Shard {
    /// The runs of this shard among `total`: contiguous, sizes differing by at most one.
    pub fn range(&self, total: usize) -> Range<usize> {
        (self.k - 1) * total / self.n..self.k * total / self.n
    }
}

#[derive(Serialize, Deserialize)]
struct Header {
    runs: usize,
    shard: String,
}

/// One run as a shard writes it. Numbers are text (`{:e}`: exact, and NaN or inf survive).
#[derive(Serialize, Deserialize)]
struct Row {
    index: usize,
    values: Vec<String>,
    numbers: Vec<String>,
    periods: Option<u32>,
    settled: Option<bool>,
    error: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ended: Option<crate::Ended>,
}

fn fail(m: impl Into<String>) -> Error {
    Error::new("study", "shard", m)
}

impl Study {
    /// Why this study cannot be sharded (shards carry the per-run numbers only).
    fn shardable(&self) -> Result<(), Error> {
        self.file.analysis.shardable().map_err(fail)
    }

    /// The number of runs (grid, then baseline) that shards split.
    pub fn run_count(&self) -> Result<usize, Error> {
        Ok(self.checked()?.len())
    }

    /// Run shard `shard` and write its header and rows to `w`. Returns the number of its
    /// runs that failed (their rows carry the messages).
    pub fn run_shard(
        &self,
        shard: Shard,
        threads: Option<usize>,
        quiet: bool,
        w: &mut impl std::io::Write,
    ) -> Result<usize, Error> {
        self.shardable()?;
        // Only this shard's runs are made: a shard of a large study plans a few runs, not
        // every run of the study.
        let plan = self.checked()?;
        let range = shard.range(plan.len());
        let runs = self.execute(&plan.specs(range.clone()), threads, quiet)?;
        write_line(
            w,
            &Header {
                runs: plan.len(),
                shard: shard.to_string(),
            },
        )?;
        for (index, r) in range.zip(&runs) {
            let row = Row {
                index,
                values: r.values.clone(),
                numbers: r.numbers.iter().map(|x| format!("{x:e}")).collect(),
                periods: r.periods,
                settled: r.settled,
                error: r.error.clone(),
                ended: r.ended.clone(),
            };
            write_line(w, &row)?;
        }
        w.flush().map_err(|e| fail(format!("write: {e}")))?;
        Ok(runs.iter().filter(|r| r.error.is_some()).count())
    }

    /// Read shard files that together hold every run of this study exactly once (a run
    /// found in two files must have the same result in both) and assemble the result.
    pub fn merge(&self, files: &[impl AsRef<Path>]) -> Result<super::StudyResult, Error> {
        self.shardable()?;
        let plan = self.checked()?;
        let mut runs: Vec<Option<RunResult>> = vec![None; plan.len()];
        for f in files {
            let f = f.as_ref();
            let at = |line: usize, m: String| fail(format!("{}:{line}: {m}", f.display()));
            let text = std::fs::read_to_string(f).map_err(|e| at(0, e.to_string()))?;
            let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
            let (_, head) = lines.next().ok_or_else(|| at(1, "empty file".into()))?;
            let head: Header = serde_json::from_str(head)
                .map_err(|e| at(1, format!("not a shard header: {e}")))?;
            if head.runs != plan.len() {
                return Err(at(
                    1,
                    format!(
                        "shard {} of a study with {} runs; this study has {}",
                        head.shard,
                        head.runs,
                        plan.len()
                    ),
                ));
            }
            for (i, l) in lines {
                let row: Row = serde_json::from_str(l).map_err(|e| at(i, e.to_string()))?;
                if row.index >= plan.len() {
                    return Err(at(i, format!("run {} out of range", row.index)));
                }
                let spec = plan.spec(row.index);
                if row.values != spec.values {
                    return Err(at(
                        i,
                        format!(
                            "run {} has values {:?}, the study {:?}: shards of another study?",
                            row.index, row.values, spec.values
                        ),
                    ));
                }
                let numbers = row
                    .numbers
                    .iter()
                    .map(|x| x.parse::<f64>())
                    .collect::<Result<Vec<f64>, _>>()
                    .map_err(|e| at(i, format!("run {}: {e}", row.index)))?;
                let r = RunResult {
                    values: row.values,
                    numbers,
                    periods: row.periods,
                    settled: row.settled,
                    error: row.error,
                    ended: row.ended,
                    histories: None,
                };
                match &runs[row.index] {
                    Some(old) if !same(old, &r) => {
                        return Err(at(
                            i,
                            format!("run {} differs from an earlier copy of it", row.index),
                        ));
                    }
                    _ => runs[row.index] = Some(r),
                }
            }
        }
        let missing: Vec<usize> = (0..plan.len()).filter(|&i| runs[i].is_none()).collect();
        if let Some(first) = missing.first() {
            return Err(fail(format!(
                "{} of {} runs are in no shard (the first is run {first})",
                missing.len(),
                plan.len()
            )));
        }
        let runs = runs.into_iter().map(|r| r.expect("checked")).collect();
        Ok(self.assemble(plan.grid_runs(), runs))
    }
}

/// Bitwise equality of two copies of a run (NaN equals NaN).
fn same(a: &RunResult, b: &RunResult) -> bool {
    a.values == b.values
        && a.periods == b.periods
        && a.settled == b.settled
        && a.error == b.error
        && a.ended == b.ended
        && a.numbers.len() == b.numbers.len()
        && a.numbers
            .iter()
            .zip(&b.numbers)
            .all(|(x, y)| x.to_bits() == y.to_bits())
}

fn write_line<T: Serialize>(w: &mut impl std::io::Write, v: &T) -> Result<(), Error> {
    serde_json::to_writer(&mut *w, v)
        .map_err(|e| e.to_string())
        .and_then(|()| w.write_all(b"\n").map_err(|e| e.to_string()))
        .map_err(|e| fail(format!("write: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_run_once() {
        for total in [0, 1, 7, 100, 10_400] {
            for n in [1, 2, 3, 16, 52] {
                let mut next = 0;
                for k in 1..=n {
                    let r = Shard { k, n }.range(total);
                    assert_eq!(r.start, next);
                    assert!(r.len() <= total / n + 1);
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
        assert_eq!("3/8".parse::<Shard>(), Ok(Shard { k: 3, n: 8 }));
        for bad in ["0/4", "5/4", "4", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn numbers_round_trip_exactly_as_text() {
        for x in [
            0.1 + 0.2,
            -1e-310,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            -0.0,
            2.0f64.sqrt(),
        ] {
            let back: f64 = format!("{x:e}").parse().unwrap();
            assert!(
                back.to_bits() == x.to_bits() || (x.is_nan() && back.is_nan()),
                "{x}"
            );
        }
    }
}
