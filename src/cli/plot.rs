//! Line plots for `circle` and `simulate`, written as PNG and SVG (plotters;
//! PNG encoded by [`write_png`]).
//!
//! plotters is built without system-font support (`ab_glyph`), so a TrueType
//! font must be registered before any text is drawn, or drawing fails with
//! `FontUnavailable`: [`register_fonts`] registers DejaVu Sans from the
//! `dejavu` crate under the family name `sans-serif`, once per process.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub use plotters::chart::SeriesLabelPosition;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::CliError;

/// The tab10 palette (matplotlib's default), so curves are easy to tell apart.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub color: RGBColor,
    /// Dashed instead of solid: (dash, gap) lengths in pixels.
    pub dash: Option<(u32, u32)>,
    /// Line width, pixels.
    pub width: u32,
}

impl Series {
    /// A solid curve of width 2.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            dash: None,
            width: 2,
        }
    }

    /// Makes the curve dashed.
    pub fn dashed(self) -> Self {
        self.dash(8, 5)
    }

    /// Makes the curve dashed with `dash` pixels drawn, `gap` left out.
    pub fn dash(mut self, dash: u32, gap: u32) -> Self {
        self.dash = Some((dash, gap));
        self
    }

    /// Sets the line width.
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
}

/// A 2-D line chart.
#[derive(Debug, Clone)]
pub struct LinePlot {
    /// Caption above the chart.
    pub title: String,
    /// x-axis description.
    pub x_label: String,
    /// y-axis description.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Logarithmic y axis (values ≤ 0 are raised to the smallest positive one).
    pub log_y: bool,
    /// Values below this are drawn at it, and the y axis starts there at the
    /// lowest (for a log axis over data that falls to rounding noise).
    pub y_floor: Option<f64>,
    /// Head room above the data for the legend (default true); off when the
    /// curves leave the upper right free anyway (errors decaying over time).
    pub legend_room: bool,
    /// Where the legend goes (default upper right).
    pub legend_position: SeriesLabelPosition,
    /// Same scale on both axes (for drawing a path in a plane).
    pub equal_aspect: bool,
    /// Canvas size, pixels.
    pub size: (u32, u32),
}

impl LinePlot {
    /// An empty linear chart of 1000 × 600 pixels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_y: false,
            y_floor: None,
            legend_room: true,
            legend_position: SeriesLabelPosition::UpperRight,
            equal_aspect: false,
            size: (1000, 600),
        }
    }

    /// Writes `<stem>.png` and `<stem>.svg`; returns both paths.
    pub fn write(&self, stem: &Path) -> Result<[PathBuf; 2], CliError> {
        register_fonts()?;
        let png = stem.with_extension("png");
        let svg = stem.with_extension("svg");
        {
            let (w, h) = self.size;
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, self.size).into_drawing_area();
                self.draw(&root)
                    .map_err(|e| format!("drawing {}: {e}", png.display()))?;
                root.present()
                    .map_err(|e| format!("drawing {}: {e}", png.display()))?;
            }
            write_png(&png, &rgb, self.size)?;
        }
        {
            let root = SVGBackend::new(&svg, self.size).into_drawing_area();
            self.draw(&root)
                .map_err(|e| format!("drawing {}: {e}", svg.display()))?;
            root.present()
                .map_err(|e| format!("writing {}: {e}", svg.display()))?;
        }
        Ok([png, svg])
    }

    /// Data ranges, padded by 5 % (and made equal for `equal_aspect`).
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let pts = self.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let floor = self.y_floor.unwrap_or(f64::NEG_INFINITY);
        for &(x, y) in pts {
            let y = y.max(floor);
            if x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0) {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        // No data (x0 = +∞ > x1 = −∞) or a single value: an arbitrary unit range.
        if x0 >= x1 {
            (x0, x1) = if x0.is_finite() {
                (x0 - 1.0, x0 + 1.0)
            } else {
                (0.0, 1.0)
            };
        }
        if y0 >= y1 {
            (y0, y1) = if y0.is_finite() {
                if self.log_y {
                    (y0 / 10.0, y0 * 10.0)
                } else {
                    (y0 - 1.0, y0 + 1.0)
                }
            } else {
                (1e-16, 1.0)
            };
        }
        // Head room above the data for the legend (upper right), so it hides
        // no curve: a line per series, ~5 % of the height each.
        let head = if self.legend_room {
            0.08 + 0.055 * self.series.len() as f64
        } else {
            0.05
        };
        if self.log_y {
            let (l0, l1) = (y0.log10(), y1.log10());
            let span = l1 - l0;
            return (
                (x0, x1),
                (10f64.powf(l0 - 0.03 * span), 10f64.powf(l1 + head * span)),
            );
        }
        if self.equal_aspect {
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            let half = 0.5 * (x1 - x0).max(y1 - y0) * 1.08;
            return ((cx - half, cx + half), (cy - half, cy + half));
        }
        let (px, py) = (0.02 * (x1 - x0), 0.05 * (y1 - y0));
        ((x0 - px, x1 + px), (y0 - py, y1 + head * (y1 - y0)))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&self.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(80);
        macro_rules! finish {
            ($chart:ident, $fmt:ident) => {{
                $chart
                    .configure_mesh()
                    .y_label_formatter(&$fmt)
                    .x_label_formatter(&|v: &f64| trim_number(*v))
                    .x_desc(self.x_label.as_str())
                    .y_desc(self.y_label.as_str())
                    .label_style(("sans-serif", 15))
                    .axis_desc_style(("sans-serif", 17))
                    .light_line_style(RGBColor(238, 238, 238))
                    .max_light_lines(4)
                    .draw()
                    .map_err(err)?;
                for s in &self.series {
                    let style = s.color.stroke_width(s.width);
                    let floor = if self.log_y { y0 } else { f64::NEG_INFINITY }
                        .max(self.y_floor.unwrap_or(f64::NEG_INFINITY));
                    let pts: Vec<(f64, f64)> =
                        s.points.iter().map(|&(x, y)| (x, y.max(floor))).collect();
                    let color = s.color;
                    let legend = move |(x, y): (i32, i32)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
                    };
                    // A series without a label has no legend entry.
                    if let Some((dash, gap)) = s.dash {
                        let drawn = $chart
                            .draw_series(DashedLineSeries::new(pts, dash, gap, style))
                            .map_err(err)?;
                        if !s.label.is_empty() {
                            drawn.label(s.label.as_str()).legend(legend);
                        }
                    } else {
                        let drawn = $chart
                            .draw_series(LineSeries::new(pts, style))
                            .map_err(err)?;
                        if !s.label.is_empty() {
                            drawn.label(s.label.as_str()).legend(legend);
                        }
                    }
                }
                if self.series.iter().any(|s| !s.label.is_empty()) {
                    $chart
                        .configure_series_labels()
                        .position(self.legend_position.clone())
                        .label_font(("sans-serif", 15))
                        .background_style(WHITE.mix(0.85))
                        .border_style(RGBColor(160, 160, 160))
                        .draw()
                        .map_err(err)?;
                }
            }};
        }
        if self.log_y {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?;
            // The default labels of a log axis print 0.09999999999999998.
            let fmt = |v: &f64| format!("{v:.0e}");
            finish!(chart, fmt);
        } else {
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
            let fmt = |v: &f64| trim_number(*v);
            finish!(chart, fmt);
        }
        Ok(())
    }
}

/// Writes an 8-bit RGB buffer of `size` pixels as a PNG file (with the
/// `png` crate: plotters is built without `image`, whose JPEG and BMP
/// support the plots do not need).
pub fn write_png(path: &Path, rgb: &[u8], (w, h): (u32, u32)) -> Result<(), CliError> {
    let fail = |e: &dyn std::fmt::Display| format!("writing {}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // As `image` encoded them: adaptive filtering, several times smaller.
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
    writer.write_image_data(rgb).map_err(|e| fail(&e))?;
    writer.finish().map_err(|e| fail(&e))?;
    Ok(())
}

/// A tick label without float noise: `0.30000000000000004` → `0.3`.
fn trim_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// Registers DejaVu Sans as `sans-serif` (once; later calls return the first result).
pub fn register_fonts() -> Result<(), CliError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            let bytes = match style {
                FontStyle::Bold => dejavu::sans::bold(),
                _ => dejavu::sans::regular(),
            };
            plotters::style::register_font("sans-serif", style, bytes)
                .map_err(|_| "the bundled DejaVu Sans font could not be loaded".to_string())?;
        }
        Ok(())
    })
    .clone()
    .map_err(Into::into)
}
