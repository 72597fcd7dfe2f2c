//! Ratios to a reference design: a transient study's `baseline` (e.g. the fixed-orifice
//! damper) is run once for every combination of the grid axes it does not ignore, and each
//! reduction of a grid run is divided by the same reduction of its baseline run (same
//! speed and road, whatever the tuning factor). The ratio columns `<reduction>_ratio`
//! follow the reductions in the results CSV; the baseline runs themselves go to
//! `<csv stem>_baseline.csv`.

use std::collections::{BTreeMap, HashMap};

use serde::Deserialize;

use super::{Axis, RunResult};
use crate::system::Value;

/// The reference design of a study's ratio columns.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    /// Name of the reference in plots and messages (e.g. "fixed orifice").
    #[serde(default)]
    pub label: Option<String>,
    /// `instance.variable` values of the reference, set after the study's `set` and the
    /// grid values (so they override both).
    pub set: BTreeMap<String, Value>,
    /// Grid parameters the reference does not depend on (e.g. the tunable damper's nu):
    /// its runs take one value of every other axis.
    #[serde(default)]
    pub without: Vec<String>,
}

impl Baseline {
    /// Indices of the grid axes the baseline runs vary, or the first `without` entry that
    /// names no grid axis.
    pub fn kept_axes(&self, grid: &[Axis]) -> Result<Vec<usize>, String> {
        if let Some(w) = self
            .without
            .iter()
            .find(|w| !grid.iter().any(|a| &a.parameter == *w))
        {
            return Err(format!("baseline.without: \"{w}\" is not a grid parameter"));
        }
        Ok((0..grid.len())
            .filter(|&i| !self.without.contains(&grid[i].parameter))
            .collect())
    }
}

/// The ratio column of reduction `name`.
pub fn ratio_column(name: &str) -> String {
    format!("{name}_ratio")
}

/// Append to every grid run the ratios of its numbers to those of its baseline run (the
/// one with the same values on the `kept` axes; NaN where either run failed).
pub fn append_ratios(grid: &mut [RunResult], baseline: &[RunResult], kept: &[usize]) {
    let index: HashMap<&[String], &RunResult> =
        baseline.iter().map(|b| (b.values.as_slice(), b)).collect();
    for r in grid {
        let key: Vec<String> = kept.iter().map(|&i| r.values[i].clone()).collect();
        let base = index.get(key.as_slice());
        let n = r.numbers.len();
        for k in 0..n {
            let b = base.map_or(f64::NAN, |b| b.numbers[k]);
            r.numbers.push(r.numbers[k] / b);
        }
    }
}
