//! PNG plots of the scaling study (plotters, DejaVu Sans registered so no
//! system font is needed).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;

use super::random_urdf::Shape;
use super::{FnRow, RobotRow};

const FUNCS: [&str; 8] = [
    "fk",
    "jacobian",
    "mass_matrix",
    "gravity",
    "inverse_dynamics",
    "forward_dynamics",
    "coriolis_matrix",
    "christoffel",
];

fn color(k: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    C[k % C.len()]
}

fn func<'a>(row: &'a RobotRow, name: &str) -> Option<&'a FnRow> {
    row.functions.iter().find(|f| f.name == name)
}

type Res = Result<(), Box<dyn std::error::Error>>;

/// Writes an RGB buffer as PNG (plotters is built without `image`).
fn write_png(path: &Path, rgb: &[u8], (w, h): (u32, u32)) -> Res {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut encoder = png::Encoder::new(file, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // As `image` encoded them: adaptive filtering, several times smaller.
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(())
}

fn series<DB: DrawingBackend, CT: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    points: Vec<(f64, f64)>,
    label: &str,
    c: RGBColor,
) -> Res
where
    DB::ErrorType: 'static,
{
    if points.is_empty() {
        return Ok(());
    }
    chart
        .draw_series(LineSeries::new(points.clone(), c.stroke_width(2)))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    chart.draw_series(points.into_iter().map(|p| Circle::new(p, 3, c.filled())))?;
    Ok(())
}

fn generation(rows: &[RobotRow], path: &Path) -> Res {
    let size = (900, 560);
    let mut rgb = vec![0u8; 900 * 560 * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Generation and rustc -O3 compile time vs joints",
                ("sans-serif", 22),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..34f64, (0.005f64..400f64).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("moving joints n")
            .y_desc("seconds")
            .label_style(("sans-serif", 14))
            .draw()?;
        let mut k = 0;
        for shape in [Shape::Chain, Shape::Tree] {
            let rs: Vec<&RobotRow> = rows.iter().filter(|r| r.shape == shape).collect();
            let s = shape.as_str();
            series(
                &mut chart,
                rs.iter().map(|r| (r.n as f64, r.gen_all_s)).collect(),
                &format!("{s}: generate all functions"),
                color(k),
            )?;
            series(
                &mut chart,
                rs.iter().map(|r| (r.n as f64, r.gen_compiled_s)).collect(),
                &format!("{s}: generate compiled set"),
                color(k + 1),
            )?;
            series(
                &mut chart,
                rs.iter().map(|r| (r.n as f64, r.compile_s)).collect(),
                &format!("{s}: rustc compiled set"),
                color(k + 2),
            )?;
            k += 3;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(("sans-serif", 13))
            .draw()?;
        root.present()?;
    }
    write_png(path, &rgb, size)
}

fn ops(rows: &[RobotRow], path: &Path) -> Res {
    let size = (1200, 520);
    let mut rgb = vec![0u8; 1200 * 520 * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, 2));
        for (panel, shape) in panels.iter().zip([Shape::Chain, Shape::Tree]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("Operations per generated function ({}s)", shape.as_str()),
                    ("sans-serif", 20),
                )
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(0f64..34f64, (10f64..1e6).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("moving joints n")
                .y_desc("add + mul + div + sqrt + sin_cos + neg")
                .label_style(("sans-serif", 13))
                .draw()?;
            for (k, f) in FUNCS.iter().enumerate() {
                let pts = rows
                    .iter()
                    .filter(|r| r.shape == shape)
                    .filter_map(|r| func(r, f).map(|x| (r.n as f64, x.ops as f64)))
                    .collect();
                series(&mut chart, pts, f, color(k))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .label_font(("sans-serif", 12))
                .draw()?;
        }
        root.present()?;
    }
    write_png(path, &rgb, size)
}

fn speedup(rows: &[RobotRow], path: &Path) -> Res {
    let size = (1200, 520);
    let mut rgb = vec![0u8; 1200 * 520 * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, 2));
        for (panel, shape) in panels.iter().zip([Shape::Chain, Shape::Tree]) {
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("Speed-up of generated over generic ({}s)", shape.as_str()),
                    ("sans-serif", 20),
                )
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(0f64..34f64, (0.3f64..3000f64).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("moving joints n")
                .y_desc("generic time / generated time")
                .label_style(("sans-serif", 13))
                .draw()?;
            chart.draw_series(LineSeries::new(
                vec![(0.0, 1.0), (34.0, 1.0)],
                BLACK.stroke_width(1),
            ))?;
            for (k, f) in FUNCS.iter().enumerate() {
                let pts = rows
                    .iter()
                    .filter(|r| r.shape == shape)
                    .filter_map(|r| {
                        func(r, f)
                            .and_then(|x| x.times)
                            .map(|(a, b)| (r.n as f64, b / a))
                    })
                    .collect();
                series(&mut chart, pts, f, color(k))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 12))
                .draw()?;
        }
        root.present()?;
    }
    write_png(path, &rgb, size)
}

/// Writes `scaling_generation.png`, `scaling_ops.png`, `scaling_speedup.png`.
pub fn plot_all(rows: &[RobotRow], dir: &Path) {
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "font")
        .unwrap();
    generation(rows, &dir.join("scaling_generation.png")).unwrap();
    ops(rows, &dir.join("scaling_ops.png")).unwrap();
    speedup(rows, &dir.join("scaling_speedup.png")).unwrap();
}
