//! PNG plots with `plotters` (bitmap backend, text through `ab_glyph`): [`lines`] of
//! labelled series and [`heatmap`]s of cells. Plain data in, a file out: what to draw from a
//! study's results is decided in `study::plots`.
//!
//! `ab_glyph` needs a TrueType font: the first found of `$COSIM_FONT`, DejaVu Sans and
//! Liberation Sans (Debian's `fonts-dejavu-core`, `fonts-liberation`). Without one, a plot
//! fails with a message that says so; the CSV is written regardless.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;

mod heatmap;

pub use heatmap::{Best, Heatmap, Panels};

const COLORS: [RGBColor; 8] = [
    RGBColor(0, 0, 0),
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
];

fn font() -> Result<(), String> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let path = crate::font_path::find_font().ok_or_else(|| {
            "no TrueType font for the plot labels: install fonts-dejavu-core or set COSIM_FONT"
                .to_owned()
        })?;
        let bytes = std::fs::read(&path).map_err(|e| format!("{path}: {e}"))?;
        // plotters keeps registered fonts for the life of the process.
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| format!("{path}: not a usable TrueType font"))
    })
    .clone()
}

/// A tick label with at most 3 significant digits and no trailing zeros.
fn tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{v:.2e}");
    }
    let decimals = (2 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// One line of a plot.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A line plot: axes and series (drawn with markers when they have at most 60 points).
pub struct Lines<'a> {
    pub title: &'a str,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// Draw the heat map `map` to the PNG `path`.
pub fn heatmap(map: &Heatmap, path: &Path) -> Result<(), String> {
    font()?;
    heatmap::plot(map, path)
}

/// Draw `plot` to the PNG `path`.
pub fn lines(plot: &Lines, path: &Path) -> Result<(), String> {
    font()?;
    let (spec, series) = (plot, &plot.series);
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        if (spec.log_x && x <= 0.0) || (spec.log_y && y <= 0.0) {
            continue;
        }
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return Err("nothing to plot (every run failed?)".into());
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    if spec.log_y {
        y0 /= 1.2;
        y1 *= 1.2;
    } else {
        let pad = 0.05 * (y1 - y0);
        y0 -= pad;
        y1 += pad;
    }
    let root = BitMapBackend::new(path, (960, 640)).into_drawing_area();
    match (spec.log_x, spec.log_y) {
        (false, false) => draw(&root, spec, &series, x0..x1, y0..y1),
        (true, false) => draw(&root, spec, &series, (x0..x1).log_scale(), y0..y1),
        (false, true) => draw(&root, spec, &series, x0..x1, (y0..y1).log_scale()),
        (true, true) => draw(
            &root,
            spec,
            &series,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
        ),
    }?;
    root.present().map_err(|e| e.to_string())
}

fn draw<X, Y>(
    root: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    spec: &Lines,
    series: &[Series],
    x: X,
    y: Y,
) -> Result<(), String>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(root)
        .caption(spec.title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&|v: &f64| tick(*v))
        .y_label_formatter(&|v: &f64| tick(*v))
        .x_desc(&spec.x_label)
        .y_desc(&spec.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    for (i, s) in series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let style = ShapeStyle::from(color).stroke_width(2);
        let pts = s
            .points
            .iter()
            .copied()
            .filter(|&(x, y)| (!spec.log_x || x > 0.0) && (!spec.log_y || y > 0.0));
        chart
            .draw_series(LineSeries::new(pts.clone(), style))
            .map_err(e)?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
        if s.points.len() <= 60 {
            chart
                .draw_series(pts.map(|p| Circle::new(p, 3, color.filled())))
                .map_err(e)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn tick_labels() {
        assert_eq!(super::tick(0.6000000001), "0.6");
        assert_eq!(super::tick(10.0), "10");
        assert_eq!(super::tick(0.0125), "0.0125");
        assert_eq!(super::tick(-2.5), "-2.5");
        assert_eq!(super::tick(1.5e-6), "1.50e-6");
    }
}
