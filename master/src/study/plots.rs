//! A study's plots: the results (or the series of [`super::Analysis::series`]) picked by a
//! [`PlotSpec`] and handed to [`crate::plot`] as plain series and cells.

use std::path::Path;

use super::{PlotKind, PlotSpec, Study, StudyResult};
use crate::plot::{self, Heatmap, Lines, Panels, Series};

impl Study {
    /// Draw `spec` of `result` to the PNG `path`.
    pub(super) fn plot(
        &self,
        result: &StudyResult,
        spec: &PlotSpec,
        path: &Path,
    ) -> Result<(), String> {
        if spec.kind == PlotKind::Heatmap {
            return plot::heatmap(&heatmap(result, spec)?, path);
        }
        let lines = Lines {
            title: &spec.title,
            x_label: spec.x_label.clone().unwrap_or_else(|| spec.x.clone()),
            y_label: spec.y_label.clone().unwrap_or_else(|| spec.y.join(", ")),
            log_x: spec.log_x,
            log_y: spec.log_y,
            series: self.series(result, spec)?,
        };
        plot::lines(&lines, path)
    }

    /// The lines of `spec`: series over time, frequency or a series variable (phase plots),
    /// or result columns over a parameter column, one line per combination of the others.
    fn series(&self, result: &StudyResult, spec: &PlotSpec) -> Result<Vec<Series>, String> {
        let mut out = Vec::new();
        let (histories, axis) = match self.file.analysis.series() {
            Some(s) => (s.variables, s.axis),
            None => (&[][..], "time"),
        };
        let phase = histories.iter().position(|h| *h == spec.x);
        if spec.x == "time" || spec.x == "frequency" || phase.is_some() {
            if histories.is_empty() || (phase.is_none() && spec.x != axis) {
                return Err(format!(
                    "x = \"{}\" needs a transient study with histories (time, a history variable) or a psd study (frequency)",
                    spec.x
                ));
            }
            let (lo, hi) = (
                spec.from.unwrap_or(f64::NEG_INFINITY),
                spec.to.unwrap_or(f64::INFINITY),
            );
            for y in &spec.y {
                let j = histories
                    .iter()
                    .position(|h| h == y)
                    .ok_or_else(|| format!("{y} is not among the histories"))?;
                for r in &result.runs {
                    let Some((t, cols)) = &r.histories else {
                        continue;
                    };
                    let mut label = self.run_label(r);
                    if spec.y.len() > 1 {
                        label = format!("{y}, {label}");
                    }
                    let x = match phase {
                        Some(i) => &cols[i],
                        None => t,
                    };
                    out.push(Series {
                        label,
                        points: t
                            .iter()
                            .zip(x)
                            .zip(&cols[j])
                            .filter(|((t, _), _)| **t >= lo && **t <= hi)
                            .map(|((_, x), v)| (x * spec.x_scale, v * spec.y_scale))
                            .collect(),
                    });
                }
            }
            return Ok(out);
        }
        let xi = result
            .parameter_columns
            .iter()
            .position(|c| *c == spec.x)
            .ok_or_else(|| format!("x = \"{}\" is not a parameter column", spec.x))?;
        for y in &spec.y {
            let yj = result
                .number_columns
                .iter()
                .position(|c| c == y)
                .ok_or_else(|| format!("y = \"{y}\" is not a result column"))?;
            // One series per combination of the other parameters, in input order.
            let mut keys: Vec<Vec<String>> = Vec::new();
            for r in &result.runs {
                let mut k = r.values.clone();
                k.remove(xi);
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
            for k in keys {
                let mut label_run = None;
                let mut points = Vec::new();
                for r in &result.runs {
                    let mut rk = r.values.clone();
                    rk.remove(xi);
                    if rk != k {
                        continue;
                    }
                    label_run.get_or_insert(r);
                    let x: f64 = r.values[xi]
                        .parse()
                        .map_err(|_| format!("{}: \"{}\" is not a number", spec.x, r.values[xi]))?;
                    let v = r.numbers[yj];
                    if v.is_finite() {
                        points.push((x * spec.x_scale, v * spec.y_scale));
                    }
                }
                let mut label = label_run.map(|r| self.run_label(r)).unwrap_or_default();
                // The x axis's own grid entry is not part of the series label.
                if let Some(a) = self.file.grid.iter().find(|a| a.parameter == spec.x) {
                    let cut = format!("{}=", a.parameter);
                    label = label
                        .split(", ")
                        .filter(|p| !p.starts_with(&cut))
                        .collect::<Vec<_>>()
                        .join(", ");
                }
                if spec.y.len() > 1 || label.is_empty() {
                    label = if label.is_empty() {
                        y.clone()
                    } else {
                        format!("{y}, {label}")
                    };
                }
                out.push(Series { label, points });
            }
        }
        Ok(out)
    }
}

/// The parameter column `col` of every run, as numbers.
fn numbers(result: &StudyResult, col: usize) -> Result<Vec<f64>, String> {
    result
        .runs
        .iter()
        .map(|r| {
            r.values[col].parse::<f64>().map_err(|_| {
                format!(
                    "{}: \"{}\" is not a number",
                    result.parameter_columns[col], r.values[col]
                )
            })
        })
        .collect()
}

/// The heat map `spec` of `result`: one cell per run.
fn heatmap<'a>(result: &StudyResult, spec: &'a PlotSpec) -> Result<Heatmap<'a>, String> {
    let param = |name: &str, what: &str| {
        result
            .parameter_columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| format!("{what} = \"{name}\" is not a parameter column"))
    };
    let [y_name] = spec.y.as_slice() else {
        return Err("a heat map needs exactly one y parameter".into());
    };
    let (xi, yi) = (param(&spec.x, "x")?, param(y_name, "y")?);
    let color = spec
        .color
        .as_deref()
        .ok_or("a heat map needs \"color\": the result column shown")?;
    let cj = result
        .number_columns
        .iter()
        .position(|c| c == color)
        .ok_or_else(|| format!("color = \"{color}\" is not a result column"))?;
    let pi = spec
        .panels
        .as_deref()
        .map(|p| param(p, "panels"))
        .transpose()?;
    // Any other grid axis must have a single value: a cell is one run.
    for (c, name) in result.parameter_columns.iter().enumerate() {
        if c != xi && c != yi && Some(c) != pi {
            let mut v: Vec<&String> = result.runs.iter().map(|r| &r.values[c]).collect();
            v.sort();
            v.dedup();
            if v.len() > 1 {
                return Err(format!(
                    "{name} has {} values: a heat map shows x, y and panels only",
                    v.len()
                ));
            }
        }
    }
    let panels = match (pi, &spec.panels) {
        (Some(p), Some(name)) => Some(Panels {
            name,
            caption: spec.panel_label.as_deref().unwrap_or(name),
            values: numbers(result, p)?,
            shown: spec.panel_values.clone(),
        }),
        _ if spec.panel_values.is_some() => return Err("panel_values needs panels".into()),
        _ => None,
    };
    Ok(Heatmap {
        title: &spec.title,
        x_label: spec.x_label.clone().unwrap_or_else(|| spec.x.clone()),
        y_label: spec.y_label.clone().unwrap_or_else(|| y_name.to_owned()),
        color_label: spec.color_label.clone().unwrap_or_else(|| color.to_owned()),
        x_scale: spec.x_scale,
        x: numbers(result, xi)?,
        y: numbers(result, yi)?,
        z: result.runs.iter().map(|r| r.numbers[cj]).collect(),
        panels,
        color_range: spec.color_range,
        center: spec
            .center
            .or_else(|| color.ends_with("_ratio").then_some(1.0)),
        best: spec.best,
    })
}
