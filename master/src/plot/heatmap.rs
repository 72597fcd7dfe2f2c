//! Heat maps (`"kind": "heatmap"`): a result column as colour over two parameters, e.g.
//! a ratio to the baseline over speed (x) and tuning factor (y), one panel per value of a
//! third (the road severity), on one shared colour scale with a colour bar, and for each x
//! the y with the best value marked and joined (the best tuning per speed).
//!
//! Colours: ratio columns (and any plot with `center`) use a diverging blue-white-red scale,
//! white at the centre (1: as good as the baseline), blue below (better, for quantities to
//! minimize), red above; other columns a sequential (viridis-like) scale. Failed runs are
//! grey cells. Cells are centred on the grid values and meet half-way between them.

use std::path::Path;

use plotters::prelude::*;
use serde::Deserialize;

/// Which colour value is best in a heat map.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Best {
    Min,
    Max,
}

/// The panels of a heat map: one per distinct value of a parameter.
pub struct Panels<'a> {
    /// The parameter (for messages).
    pub name: &'a str,
    /// Panel captions are `<caption> = <value>`.
    pub caption: &'a str,
    /// The panel value of each cell.
    pub values: Vec<f64>,
    /// The panel values shown (default: all, at most 9).
    pub shown: Option<Vec<f64>>,
}

/// A heat map: cell `k` is at (`x[k]`, `y[k]`) with colour value `z[k]` (NaN: failed, grey).
pub struct Heatmap<'a> {
    pub title: &'a str,
    pub x_label: String,
    pub y_label: String,
    pub color_label: String,
    /// The x values are drawn multiplied by this.
    pub x_scale: f64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub panels: Option<Panels<'a>>,
    /// The colour scale `[lo, hi]` (default: the range of the values).
    pub color_range: Option<[f64; 2]>,
    /// The value a diverging colour scale is white at (none: a sequential scale).
    pub center: Option<f64>,
    /// Mark, for each x, the y whose colour value is smallest or largest.
    pub best: Option<Best>,
}

/// The cells of one panel: `z[iy][ix]` over the sorted distinct `xs` and `ys`.
struct Panel {
    value: f64,
    z: Vec<Vec<f64>>,
}

fn distinct(v: &[f64]) -> Vec<f64> {
    let mut d = v.to_vec();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

/// Cell edges around sorted centres: half-way between neighbours, half a spacing outside.
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = vec![c[0] - 0.5 * (c[1] - c[0])];
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[c.len() - 1] + 0.5 * (c[c.len() - 1] - c[c.len() - 2]));
    e
}

fn lerp(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (t.floor() as usize).min(stops.len() - 2);
    let f = t - i as f64;
    let (a, b) = (stops[i], stops[i + 1]);
    let mix = |x: u8, y: u8| (x as f64 + f * (y as f64 - x as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// ColorBrewer RdBu (reversed: blue low) and a viridis approximation, as stops.
const DIVERGING: [(u8, u8, u8); 5] = [
    (33, 102, 172),
    (146, 197, 222),
    (247, 247, 247),
    (244, 165, 130),
    (178, 24, 43),
];
const SEQUENTIAL: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];
const FAILED: RGBColor = RGBColor(190, 190, 190);

/// The colour scale: value -> colour.
struct Scale {
    lo: f64,
    hi: f64,
    center: Option<f64>,
}

impl Scale {
    fn color(&self, v: f64) -> RGBColor {
        if !v.is_finite() {
            return FAILED;
        }
        match self.center {
            // Symmetric about the centre: equal distances above and below it get equally
            // strong colours, so a 2 % improvement is never drawn as dark as a 2x loss.
            Some(c) => {
                let span = (c - self.lo).max(self.hi - c).max(f64::MIN_POSITIVE);
                lerp(&DIVERGING, 0.5 + 0.5 * (v - c) / span)
            }
            None => lerp(
                &SEQUENTIAL,
                (v - self.lo) / (self.hi - self.lo).max(f64::MIN_POSITIVE),
            ),
        }
    }
}

/// Draw the heat map `spec` to the PNG `path`.
pub fn plot(spec: &Heatmap, path: &Path) -> Result<(), String> {
    let (x, y) = (&spec.x, &spec.y);
    let (xs, ys) = (distinct(&x), distinct(&y));
    let pv = match &spec.panels {
        Some(p) => p.values.clone(),
        None => vec![0.0; x.len()],
    };
    let all_panels = distinct(&pv);
    let name = spec.panels.as_ref().map_or("", |p| p.name);
    let shown: Vec<f64> = match spec.panels.as_ref().and_then(|p| p.shown.as_ref()) {
        Some(want) => want
            .iter()
            .map(|w| {
                all_panels
                    .iter()
                    .copied()
                    .find(|v| (v - w).abs() <= 1e-9 * (1.0 + w.abs()))
                    .ok_or_else(|| {
                        format!(
                            "panel_values: {w} is not a value of {name} ({})",
                            all_panels
                                .iter()
                                .map(|v| v.to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    })
            })
            .collect::<Result<_, _>>()?,
        None if all_panels.len() > 9 => {
            return Err(format!(
                "{name} has {} values: choose at most 9 with panel_values",
                all_panels.len()
            ));
        }
        None => all_panels.clone(),
    };
    let at = |v: f64, of: &[f64]| of.iter().position(|&u| u == v).expect("a grid value");
    let mut panels: Vec<Panel> = shown
        .iter()
        .map(|&value| Panel {
            value,
            z: vec![vec![f64::NAN; xs.len()]; ys.len()],
        })
        .collect();
    for (k, &z) in spec.z.iter().enumerate() {
        if let Some(p) = panels.iter_mut().find(|p| p.value == pv[k]) {
            p.z[at(y[k], &ys)][at(x[k], &xs)] = z;
        }
    }
    let finite = panels
        .iter()
        .flat_map(|p| p.z.iter().flatten())
        .copied()
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    if !lo.is_finite() {
        return Err("nothing to plot (every run failed?)".into());
    }
    if let Some([a, b]) = spec.color_range {
        (lo, hi) = (a, b);
    }
    let center = spec.center;
    if let Some(c) = center {
        lo = lo.min(c);
        hi = hi.max(c);
    }
    if hi <= lo {
        hi = lo + 1.0;
    }
    let scale = Scale { lo, hi, center };
    draw(spec, &panels, &xs, &ys, &scale, path)
}

fn draw(
    spec: &Heatmap,
    panels: &[Panel],
    xs: &[f64],
    ys: &[f64],
    scale: &Scale,
    path: &Path,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let cols = (panels.len() as f64).sqrt().ceil() as usize;
    let rows = panels.len().div_ceil(cols);
    let (pw, ph) = (560u32, 400u32);
    let (w, h) = (cols as u32 * pw + 150, rows as u32 * ph + 60);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let best_note = match spec.best {
        Some(Best::Min) => "   (o: lowest per speed)",
        Some(Best::Max) => "   (o: highest per speed)",
        None => "",
    };
    let root = root
        .titled(&format!("{}{best_note}", spec.title), ("sans-serif", 24))
        .map_err(e)?;
    let (maps, bar) = root.split_horizontally(cols as u32 * pw);
    let (xe, ye) = (edges(xs), edges(ys));
    let x_range = xe[0] * spec.x_scale..xe[xe.len() - 1] * spec.x_scale;
    let y_range = ye[0]..ye[ye.len() - 1];
    let areas = maps.split_evenly((rows, cols));
    for (p, area) in panels.iter().zip(&areas) {
        let mut b = ChartBuilder::on(area);
        b.margin(10).x_label_area_size(40).y_label_area_size(56);
        if let Some(panels) = &spec.panels {
            let caption = format!("{} = {}", panels.caption, super::tick(p.value));
            b.caption(caption, ("sans-serif", 18));
        }
        let mut chart = b
            .build_cartesian_2d(x_range.clone(), y_range.clone())
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&|v: &f64| super::tick(*v))
            .y_label_formatter(&|v: &f64| super::tick(*v))
            .x_desc(&spec.x_label)
            .y_desc(&spec.y_label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(e)?;
        let (xe, ye) = (&xe, &ye);
        let cells = (0..ys.len()).flat_map(|iy| {
            (0..xs.len()).map(move |ix| {
                Rectangle::new(
                    [
                        (xe[ix] * spec.x_scale, ye[iy]),
                        (xe[ix + 1] * spec.x_scale, ye[iy + 1]),
                    ],
                    scale.color(p.z[iy][ix]).filled(),
                )
            })
        });
        chart.draw_series(cells).map_err(e)?;
        if let Some(best) = spec.best {
            let pts: Vec<(f64, f64)> = (0..xs.len())
                .filter_map(|ix| {
                    let col = (0..ys.len()).filter(|&iy| p.z[iy][ix].is_finite());
                    // No mark where every y gives the same value (e.g. a limit never reached).
                    let (lo, hi) = col
                        .clone()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), iy| {
                            (l.min(p.z[iy][ix]), h.max(p.z[iy][ix]))
                        });
                    if !(hi - lo > 1e-9 * lo.abs().max(hi.abs())) {
                        return None;
                    }
                    let pick = match best {
                        Best::Min => col.min_by(|&a, &b| p.z[a][ix].total_cmp(&p.z[b][ix])),
                        Best::Max => col.max_by(|&a, &b| p.z[a][ix].total_cmp(&p.z[b][ix])),
                    };
                    pick.map(|iy| (xs[ix] * spec.x_scale, ys[iy]))
                })
                .collect();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), BLACK.stroke_width(2)))
                .map_err(e)?;
            chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, 5, WHITE.filled())))
                .map_err(e)?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|&q| Circle::new(q, 5, BLACK.stroke_width(2))),
                )
                .map_err(e)?;
        }
    }
    // The colour bar, shared by the panels.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(40)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, scale.lo..scale.hi)
        .map_err(e)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(10)
        .y_label_formatter(&|v: &f64| super::tick(*v))
        .y_desc(&spec.color_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(e)?;
    let n = 200;
    let dz = (scale.hi - scale.lo) / n as f64;
    cb.draw_series((0..n).map(|i| {
        let z = scale.lo + (i as f64 + 0.5) * dz;
        Rectangle::new(
            [
                (0.0, scale.lo + i as f64 * dz),
                (1.0, scale.lo + (i + 1) as f64 * dz),
            ],
            scale.color(z).filled(),
        )
    }))
    .map_err(e)?;
    root.present().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_edges_lie_half_way() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[3.0]), vec![2.5, 3.5]);
    }

    #[test]
    fn diverging_scale_is_white_at_the_centre() {
        let s = Scale {
            lo: 0.2,
            hi: 1.5,
            center: Some(1.0),
        };
        assert_eq!(s.color(1.0), RGBColor(247, 247, 247));
        assert_eq!(s.color(0.2), RGBColor(33, 102, 172));
        // Symmetric: 1.5 is as far from the centre as 0.5, half-way to the darkest red.
        assert_eq!(s.color(1.8), RGBColor(178, 24, 43));
        assert_eq!(s.color(1.4), RGBColor(244, 165, 130));
        assert_eq!(s.color(0.6), RGBColor(146, 197, 222));
        assert_eq!(s.color(f64::NAN), FAILED);
    }
}
