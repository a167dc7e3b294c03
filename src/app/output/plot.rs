//! PNG line charts (plotters, bitmap backend), written atomically. The text is drawn with a
//! subset of DejaVu Sans compiled into the library (`assets/fonts`, Bitstream Vera licence), so
//! plots need no system fonts.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{temporary_path, OutputError};

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans-subset.ttf");
static REGISTER: Once = Once::new();

pub(super) fn register_font() {
    REGISTER.call_once(|| {
        // the font is compiled in and known to parse (tested); a failure only loses the text
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Moves the finished PNG `tmp` to `path` (the atomic write's last step).
pub(super) fn publish(tmp: &Path, path: &Path) -> Result<(), OutputError> {
    std::fs::rename(tmp, path).map_err(|source| OutputError::Io {
        file: path.display().to_string(),
        source,
    })
}

/// Draws a `size` (width, height px) PNG into `path`, atomically: `draw` on a white canvas,
/// encoded into a temporary file beside `path` that then replaces it.
pub(super) fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<(), OutputError> {
    register_font();
    let fail = plot_failure(path);
    let tmp = temporary_path(path);
    {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        draw(&root).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    publish(&tmp, path)
}

/// One line of a chart.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Points (x, y).
    pub points: &'a [(f64, f64)],
}

/// The colours of successive series.
const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 150, 80),
    RGBColor(230, 140, 0),
    RGBColor(120, 60, 160),
    RGBColor(60, 60, 60),
    RGBColor(0, 170, 200),
    RGBColor(200, 0, 130),
];

/// The error of drawing into `path`, from the plotting library's message.
pub(super) fn plot_failure(path: &Path) -> impl Fn(String) -> OutputError + Copy + '_ {
    move |message| OutputError::Plot {
        file: path.display().to_string(),
        message,
    }
}

/// Draws a line chart of `series` into the PNG file `path` (1200 × 600 px).
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<(), OutputError> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().filter(finite).copied())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = all.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if all.is_empty() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0).max(1e-9 * y1.abs().max(1.0));
    let (y0, y1) = (y0 - pad, y1 + pad);
    render(path, (1200, 600), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 26))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, s) in series.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().filter(finite).copied(),
                    c.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// Draws `series` as lines through markers at their points into the PNG file `path`
/// (1000 × 600 px; legend outside the data, below the chart): a result against a parameter.
pub fn marked_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<(), OutputError> {
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().filter(finite).copied())
        .collect();
    let span = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        // at least 2 % of the value's size, so that noise does not look like a trend
        let min_span = 0.02 * lo.abs().max(hi.abs()).max(1e-12);
        let pad = 0.5 * (min_span - (hi - lo)).max(0.0) + 0.06 * (hi - lo).max(min_span);
        (lo - pad, hi + pad)
    };
    let (x0, x1) = span(&mut all.iter().map(|p| p.0));
    let (y0, y1) = span(&mut all.iter().map(|p| p.1));
    render(
        path,
        (1000, 600 + 24 * series.len().min(8) as u32),
        |root| {
            let (plot, legend) = root.split_vertically(600);
            let mut chart = ChartBuilder::on(&plot)
                .caption(title, ("sans-serif", 22))
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(90)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .label_style(("sans-serif", 16))
                .axis_desc_style(("sans-serif", 18))
                .draw()
                .map_err(|e| e.to_string())?;
            for (i, s) in series.iter().enumerate() {
                let c = COLOURS[i % COLOURS.len()];
                let pts: Vec<(f64, f64)> = s.points.iter().filter(finite).copied().collect();
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled())))
                    .map_err(|e| e.to_string())?;
            }
            for (i, s) in series.iter().take(8).enumerate() {
                let c = COLOURS[i % COLOURS.len()];
                let y = 8 + 24 * i as i32;
                legend
                    .draw(&PathElement::new(
                        vec![(100, y + 8), (130, y + 8)],
                        c.stroke_width(3),
                    ))
                    .map_err(|e| e.to_string())?;
                legend
                    .draw(&Text::new(
                        s.label.to_string(),
                        (140, y),
                        ("sans-serif", 16),
                    ))
                    .map_err(|e| e.to_string())?;
            }
            Ok(())
        },
    )
}

/// Draws the positive points of `series` on log–log axes into the PNG file `path`
/// (1000 × 700 px), with markers at the points.
pub fn log_log_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<(), OutputError> {
    let ok = |p: &&(f64, f64)| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite();
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().filter(ok).copied())
        .collect();
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
        if lo.is_finite() && hi > lo {
            (lo / 1.5, hi * 1.5)
        } else if lo.is_finite() {
            (lo / 10.0, lo * 10.0)
        } else {
            (1e-3, 1.0)
        }
    };
    let (x0, x1) = range(&mut all.iter().map(|p| p.0));
    let (y0, y1) = range(&mut all.iter().map(|p| p.1));
    render(path, (1000, 700), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, s) in series.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            let pts: Vec<(f64, f64)> = s.points.iter().filter(ok).copied().collect();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// Draws the pressure of a solved patch as a colour map into the PNG file `path`: lateral
/// position across, rolling direction up, both in mm from the patch's contact point and to
/// the same scale (for aspect ratios between 0.4 and 2); white where there is no contact,
/// then blue to red up to the largest pressure.
pub fn pressure_map(
    path: &Path,
    title: &str,
    s: &crate::contact::normal::half_space::PressureSolution,
) -> Result<(), OutputError> {
    let g = &s.grid;
    let pmax = s.p_max_pa.max(1e-9);
    let cells = (0..g.nx).flat_map(|ix| (0..g.ny).map(move |iy| (ix, iy)));
    let coloured = cells.filter_map(|(ix, iy)| {
        let p = s.pressure_pa[ix * g.ny + iy];
        (p > 0.0).then(|| grid_cell(g, ix, iy, p / pmax))
    });
    grid_map(
        path,
        title,
        g,
        "lateral, along the contact's tangent [mm]",
        (pmax * 1e-6, "pressure [MPa]"),
        |chart| {
            chart.draw_series(coloured).map_err(|e| e.to_string())?;
            Ok(())
        },
    )
}

/// The chart of a patch's map: lateral \[mm\] across, the rolling direction \[mm\] up.
pub(super) type GridChart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A map over a patch's grid into `path`: the axes at equal scales (the plotting area's aspect
/// the grid's, lateral across, x up, within 400 … 1400 px across for a 700 px high area),
/// `draw` on them, and the colour scale 0 … `scale.0` labelled `scale.1` beside.
pub(super) fn grid_map(
    path: &Path,
    title: &str,
    g: &crate::contact::normal::half_space::GapGrid,
    x_desc: &str,
    scale: (f64, &str),
    draw: impl FnOnce(&mut GridChart<'_, '_>) -> Result<(), String>,
) -> Result<(), OutputError> {
    let (x0, y0) = (g.x0 - 0.5 * g.dx, g.y0 - 0.5 * g.dy);
    let (x1, y1) = (x0 + g.nx as f64 * g.dx, y0 + g.ny as f64 * g.dy);
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.4, 2.0);
    let plot_w = (700.0 * aspect) as u32 + 115;
    let (w, h) = (plot_w.max(580) + 140, 700 + 125);
    render(path, (w, h), |root| {
        let area = root
            .titled(title, ("sans-serif", 18))
            .map_err(|e| e.to_string())?;
        let (left, right) = area.split_horizontally(plot_w);
        let mut chart = ChartBuilder::on(&left)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(y0 * 1e3..y1 * 1e3, x0 * 1e3..x1 * 1e3)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_desc)
            .y_desc("rolling direction [mm]")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        draw(&mut chart)?;
        let (bar, _) = right.split_horizontally(140);
        labelled_scale(&bar, scale.0, scale.1)
    })
}

/// Element (ix, iy) of `g` filled with the colour of `fraction` (0 … 1) of the scale.
pub(super) fn grid_cell(
    g: &crate::contact::normal::half_space::GapGrid,
    ix: usize,
    iy: usize,
    fraction: f64,
) -> Rectangle<(f64, f64)> {
    let (x, y) = g.centre(ix, iy);
    let c = HSLColor(0.66 * (1.0 - fraction.clamp(0.0, 1.0)), 0.9, 0.5);
    Rectangle::new(
        [
            ((y - 0.5 * g.dy) * 1e3, (x - 0.5 * g.dx) * 1e3),
            ((y + 0.5 * g.dy) * 1e3, (x + 0.5 * g.dx) * 1e3),
        ],
        c.filled(),
    )
}

/// A colour scale 0 … `top` (blue to red) labelled `label`, into `bar`.
pub(super) fn labelled_scale(
    bar: &DrawingArea<BitMapBackend<'_>, Shift>,
    top: f64,
    label: &str,
) -> Result<(), String> {
    let mut scale = ChartBuilder::on(bar)
        .margin_top(15)
        .margin_bottom(65)
        .margin_left(10)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, 0.0..top)
        .map_err(|e| e.to_string())?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(|e| e.to_string())?;
    let steps = 100;
    scale
        .draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            let c = HSLColor(0.66 * (1.0 - b), 0.9, 0.5);
            Rectangle::new([(0.0, a * top), (1.0, b * top)], c.filled())
        }))
        .map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compiled_in_font_parses() {
        assert!(ab_glyph::FontRef::try_from_slice(FONT).is_ok());
    }
}
