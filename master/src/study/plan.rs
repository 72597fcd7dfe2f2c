//! Planning a study: every run, in input order (the grid's Cartesian product, first axis
//! slowest, the analysis's swept axis fastest; then the baseline runs), with the names and
//! values checked against the system.

use super::{Study, baseline, invalid};
use crate::Error;

/// One run of a study.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Grid values (text), one per axis, then the swept value (a baseline run: the values
    /// of the axes it keeps).
    pub values: Vec<String>,
    /// `("inst.var", value text)` of this run, in the order they are set.
    pub set: Vec<(String, String)>,
    /// The value of the analysis's swept parameter ([`super::analysis::Sweep`]), if any.
    pub swept: Option<f64>,
    /// A run of the study's baseline (they follow the grid runs).
    pub baseline: bool,
}

impl Study {
    /// An error unless `name` is `instance.variable` of the system (`what` says where it
    /// came from).
    pub fn check_variable(&self, name: &str, what: &str) -> Result<(), Error> {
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

    /// Variables the runs must record, each once.
    pub(super) fn recorded(&self) -> Vec<String> {
        let mut v = self.file.analysis.recorded();
        let mut seen = std::collections::HashSet::new();
        v.retain(|x| seen.insert(x.clone()));
        v
    }

    /// Every run, in input order; validates names and values.
    pub(super) fn plan(&self) -> Result<Vec<RunSpec>, Error> {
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
        let sweep = f.analysis.check(self)?;
        if let Some(s) = &sweep {
            axes.push((
                s.parameter.clone(),
                s.values.iter().map(|x| x.to_string()).collect(),
            ));
        }
        let base: Vec<(String, String)> =
            f.set.iter().map(|(k, v)| (k.clone(), v.text())).collect();
        let mut runs = product(base.clone(), &axes, &tied);
        if let Some(s) = &sweep {
            // The swept value of each run: the last axis, fastest.
            for (k, r) in runs.iter_mut().enumerate() {
                r.swept = Some(s.values[k % s.values.len()]);
            }
        }
        if let Some(b) = &f.baseline {
            if !f.analysis.takes_baseline() {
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
            runs.extend(product(base, &axes, &tied).into_iter().map(|mut r| {
                r.set.extend(extra.iter().cloned());
                r.baseline = true;
                r
            }));
        }
        Ok(runs)
    }

    /// The parameter columns of the results: the grid axes, then the swept parameter.
    pub(super) fn parameter_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = self.file.grid.iter().map(|a| a.parameter.clone()).collect();
        if let Ok(Some(s)) = self.file.analysis.check(self) {
            c.push(s.parameter);
        }
        c
    }

    /// Column names of the results: the analysis's, then their ratios to the baseline.
    pub(super) fn result_columns(&self) -> Vec<String> {
        let mut c = self.file.analysis.columns();
        if self.file.baseline.is_some() {
            let ratios: Vec<String> = c.iter().map(|n| baseline::ratio_column(n)).collect();
            c.extend(ratios);
        }
        c
    }
}

/// The Cartesian product of `axes` (first slowest), each run starting from the settings
/// `base`; the parameters `tied[i]` take the value of axis `i` too.
fn product(
    base: Vec<(String, String)>,
    axes: &[(String, Vec<String>)],
    tied: &[&[String]],
) -> Vec<RunSpec> {
    let mut runs = vec![RunSpec {
        values: Vec::new(),
        set: base,
        swept: None,
        baseline: false,
    }];
    for (ai, (p, vals)) in axes.iter().enumerate() {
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
                    r
                })
            })
            .collect();
    }
    runs
}
