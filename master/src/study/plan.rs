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

    /// Every run, in input order, validated (names and values) but not spelt out: [`Plan::spec`] makes any
    /// one of them, so a shard makes only its own.
    pub(super) fn checked(&self) -> Result<Plan, Error> {
        let f = &self.file;
        for name in f.set.keys() {
            self.check_variable(name, "set")?;
        }
        for v in self.recorded() {
            self.check_variable(&v, "recorded variable")?;
        }
        let mut axes: Vec<(String, Vec<String>)> = Vec::new();
        let mut tied: Vec<Vec<String>> = Vec::new();
        for (i, a) in f.grid.iter().enumerate() {
            self.check_variable(&a.parameter, "grid parameter")?;
            for p in &a.also {
                self.check_variable(p, "grid parameter (also)")?;
            }
            tied.push(a.also.clone());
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
        let sweep = f.analysis.check(self)?.map(|s| {
            let texts = s.values.iter().map(|x| x.to_string()).collect();
            axes.push((s.parameter, texts));
            s.values
        });
        let base: Vec<(String, String)> =
            f.set.iter().map(|(k, v)| (k.clone(), v.text())).collect();
        let baseline = match &f.baseline {
            None => None,
            Some(b) => {
                if !f.analysis.takes_baseline() {
                    return Err(invalid("baseline: ratio columns need a transient analysis"));
                }
                for name in b.set.keys() {
                    self.check_variable(name, "baseline set")?;
                }
                let kept = b.kept_axes(&f.grid).map_err(invalid)?;
                let extra = b.set.iter().map(|(k, v)| (k.clone(), v.text())).collect();
                Some((kept, extra))
            }
        };
        let all: Vec<usize> = (0..axes.len()).collect();
        let n_grid = runs_of(&axes, &all);
        let n_baseline = baseline
            .as_ref()
            .map_or(0, |(kept, _)| runs_of(&axes, kept));
        Ok(Plan {
            base,
            axes,
            tied,
            sweep,
            baseline,
            all,
            n_grid,
            n_baseline,
        })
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

/// A study's runs, in input order: the Cartesian product of the axes (the grid's, first
/// slowest, then the swept parameter, fastest), then the baseline runs (the product of the
/// axes the baseline keeps). Run `i` is made from its index (its digits in the mixed radix
/// of the axis lengths), not from a list of every run.
pub(super) struct Plan {
    /// The study's settings, which every run starts from.
    base: Vec<(String, String)>,
    /// `(parameter, values as text)` of each axis.
    axes: Vec<(String, Vec<String>)>,
    /// The parameters each grid axis also sets (`also`).
    tied: Vec<Vec<String>>,
    /// The values of the swept axis (the last), if the analysis sweeps one.
    sweep: Option<Vec<f64>>,
    /// The grid axes the baseline keeps and the settings it adds.
    baseline: Option<(Vec<usize>, Vec<(String, String)>)>,
    /// Every axis, in order: the axes of a grid run.
    all: Vec<usize>,
    n_grid: usize,
    n_baseline: usize,
}

/// The number of runs of the product of axes `which`.
fn runs_of(axes: &[(String, Vec<String>)], which: &[usize]) -> usize {
    which.iter().map(|&a| axes[a].1.len()).product()
}

impl Plan {
    /// The number of runs, grid then baseline.
    pub(super) fn len(&self) -> usize {
        self.n_grid + self.n_baseline
    }

    /// The runs `range`, in order.
    pub(super) fn specs(&self, range: std::ops::Range<usize>) -> Vec<RunSpec> {
        range.map(|i| self.spec(i)).collect()
    }

    /// Run `i` (`i < len()`).
    pub(super) fn spec(&self, i: usize) -> RunSpec {
        let (axes, extra, k, baseline) = match &self.baseline {
            Some((kept, extra)) if i >= self.n_grid => (kept, &extra[..], i - self.n_grid, true),
            _ => (&self.all, &[][..], i, false),
        };
        // The digit of each axis, the last fastest.
        let mut digits = vec![0; axes.len()];
        let mut rest = k;
        for (d, &a) in digits.iter_mut().zip(axes).rev() {
            let n = self.axes[a].1.len();
            (*d, rest) = (rest % n, rest / n);
        }
        let mut r = RunSpec {
            values: Vec::with_capacity(axes.len()),
            set: self.base.clone(),
            swept: None,
            baseline,
        };
        for (&a, &d) in axes.iter().zip(&digits) {
            let (p, vals) = &self.axes[a];
            let v = &vals[d];
            r.values.push(v.clone());
            r.set.push((p.clone(), v.clone()));
            for also in self.tied.get(a).into_iter().flatten() {
                r.set.push((also.clone(), v.clone()));
            }
        }
        r.set.extend(extra.iter().cloned());
        if let (false, Some(s)) = (baseline, &self.sweep) {
            // The swept value of each run: the last axis, fastest.
            r.swept = Some(s[k % s.len()]);
        }
        r
    }

    /// The number of grid runs (the baseline runs follow them).
    pub(super) fn grid_runs(&self) -> usize {
        self.n_grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    fn pair(k: &str, v: &str) -> (String, String) {
        (k.into(), v.into())
    }

    /// Runs made from their index are the nested loops over the axes (first slowest, the
    /// swept axis fastest, tied parameters after their axis), then the baseline's loops
    /// over the axes it keeps with its settings last.
    #[test]
    fn runs_from_their_index_are_the_nested_loops() {
        let plan = Plan {
            base: vec![pair("s.fixed", "1")],
            axes: vec![
                ("a.p".into(), texts(&["1", "2"])),
                ("b.q".into(), texts(&["x", "y", "z"])),
                ("c.f".into(), texts(&["0.5", "4"])),
            ],
            tied: vec![texts(&["a.p2"]), vec![]],
            sweep: Some(vec![0.5, 4.0]),
            baseline: Some((vec![1], vec![pair("s.model", "0")])),
            all: vec![0, 1, 2],
            n_grid: 12,
            n_baseline: 3,
        };
        let mut want = Vec::new();
        for a in ["1", "2"] {
            for b in ["x", "y", "z"] {
                for (c, f) in [("0.5", 0.5), ("4", 4.0)] {
                    want.push((
                        texts(&[a, b, c]),
                        vec![
                            pair("s.fixed", "1"),
                            pair("a.p", a),
                            pair("a.p2", a),
                            pair("b.q", b),
                            pair("c.f", c),
                        ],
                        Some(f),
                        false,
                    ));
                }
            }
        }
        for b in ["x", "y", "z"] {
            want.push((
                texts(&[b]),
                vec![pair("s.fixed", "1"), pair("b.q", b), pair("s.model", "0")],
                None,
                true,
            ));
        }
        assert_eq!(plan.len(), want.len());
        let got: Vec<_> = plan
            .specs(0..plan.len())
            .into_iter()
            .map(|r| (r.values, r.set, r.swept, r.baseline))
            .collect();
        assert_eq!(got, want);
        assert_eq!(plan.specs(5..7).len(), 2);
        assert_eq!(plan.spec(13).values, ["y"]);
    }

    #[test]
    fn an_empty_axis_has_no_runs_and_no_axes_one() {
        let mut plan = Plan {
            base: Vec::new(),
            axes: vec![("a.p".into(), Vec::new())],
            tied: vec![vec![]],
            sweep: None,
            baseline: None,
            all: vec![0],
            n_grid: 0,
            n_baseline: 0,
        };
        assert_eq!(runs_of(&plan.axes, &plan.all), 0);
        plan.axes.clear();
        plan.all.clear();
        assert_eq!(runs_of(&plan.axes, &plan.all), 1);
        plan.n_grid = 1;
        assert_eq!(plan.spec(0).values, Vec::<String>::new());
    }
}
