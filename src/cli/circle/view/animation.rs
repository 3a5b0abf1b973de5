//! `circle.gif`: the arm drawing the circle, seen obliquely and along the
//! circle's normal side by side.
//!
//! Frames are drawn with plotters into an RGB buffer, mapped to a fixed
//! palette of [`PALETTE`] colours (the drawing uses only these, and
//! anti-aliased text falls on the nearest of its greys), and encoded with the
//! `gif` crate. Each frame after the first stores only the rectangle that
//! changed, with unchanged pixels transparent, which keeps the file small.

use std::collections::HashMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use gif::{DisposalMethod, Encoder, Frame as GifFrame, Repeat};
use nalgebra::Vector3;
use plotters::prelude::*;

use super::scene::{Camera, Fit, OBLIQUE_AZIMUTH_DEG, OBLIQUE_ELEVATION_DEG, Scene};
use crate::cli::CliError;
use crate::cli::plot::register_fonts;

/// Picture size, pixels.
pub const WIDTH: u32 = 880;
pub const HEIGHT: u32 = 470;
/// Height of the caption strip above the two views.
const HEAD: u32 = 46;
/// Frames per second of the GIF (a delay of 8 centiseconds).
const DELAY_CS: u16 = 8;
/// Playback of the motion lasts at most this long; a longer run plays faster.
pub const MAX_PLAYBACK_S: f64 = 8.0;
/// The last frame is held this long before the loop starts again.
const HOLD_CS: u16 = 150;

const WHITE_: RGBColor = RGBColor(255, 255, 255);
const TEXT: RGBColor = RGBColor(20, 20, 20);
const LINK: RGBColor = RGBColor(60, 72, 88);
const GRID: RGBColor = RGBColor(226, 226, 226);
const BASE: RGBColor = RGBColor(150, 150, 150);
const TOOL_X: RGBColor = RGBColor(214, 39, 40);
const TOOL_Y: RGBColor = RGBColor(44, 160, 44);
const TOOL_Z: RGBColor = RGBColor(31, 119, 180);
const IDEAL: RGBColor = RGBColor(255, 170, 60);
const TRACE: RGBColor = RGBColor(148, 60, 189);

/// The GIF's global palette; index [`TRANSPARENT`] marks unchanged pixels.
const PALETTE: [RGBColor; 16] = [
    WHITE_,
    TEXT,
    LINK,
    GRID,
    BASE,
    TOOL_X,
    TOOL_Y,
    TOOL_Z,
    IDEAL,
    TRACE,
    RGBColor(70, 70, 70),
    RGBColor(110, 110, 110),
    RGBColor(190, 190, 190),
    RGBColor(255, 215, 160),
    RGBColor(205, 170, 225),
    RGBColor(255, 0, 255),
];
const TRANSPARENT: u8 = 15;

/// How many frames the GIF shows of a run lasting `duration` seconds.
pub fn frame_count(duration: f64) -> usize {
    let playback = duration.clamp(0.0, MAX_PLAYBACK_S);
    (playback * 100.0 / f64::from(DELAY_CS)).round() as usize + 1
}

/// Writes the animation of `scene` (whose frames are the GIF's frames) to `path`.
pub fn write(path: &Path, scene: &Scene, controller: &str) -> Result<(), CliError> {
    register_fonts()?;
    let file = File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let palette: Vec<u8> = PALETTE.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
    let gif_err = |e: gif::EncodingError| format!("writing {}: {e}", path.display());
    let mut encoder = Encoder::new(BufWriter::new(file), WIDTH as u16, HEIGHT as u16, &palette)
        .map_err(gif_err)?;
    encoder.set_repeat(Repeat::Infinite).map_err(gif_err)?;

    let views = Views::new(scene);
    let mut rgb = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    let mut quantizer = Quantizer::default();
    let mut previous: Option<Vec<u8>> = None;
    let last = scene.frames.len().saturating_sub(1);
    for k in 0..scene.frames.len() {
        draw_frame(&mut rgb, scene, &views, k, controller)
            .map_err(|e| format!("drawing {}: {e}", path.display()))?;
        let indices = quantizer.indices(&rgb);
        let mut frame = changed_part(previous.as_deref(), &indices);
        frame.delay = if k == last { HOLD_CS } else { DELAY_CS };
        encoder.write_frame(&frame).map_err(gif_err)?;
        previous = Some(indices);
    }
    encoder
        .into_inner()
        .map_err(gif_err)?
        .into_inner()
        .map_err(|e| format!("writing {}: {e}", path.display()))?;
    Ok(())
}

/// A pixel rectangle: left, top, right, bottom (inclusive).
type PixelRect = (i32, i32, i32, i32);

/// The two views, each with its camera, fitted pixel rectangle and title.
struct Views {
    panels: [(Camera, Fit, PixelRect, String); 2],
}

impl Views {
    fn new(scene: &Scene) -> Self {
        let w = f64::from(WIDTH) / 2.0;
        let h = f64::from(HEIGHT - HEAD);
        let oblique = Camera::oblique(
            OBLIQUE_AZIMUTH_DEG.to_radians(),
            OBLIQUE_ELEVATION_DEG.to_radians(),
        );
        let normal = Camera::along_normal(&scene.circle);
        let rect = |i: usize| (w * i as f64, f64::from(HEAD), w, h);
        // Fit everything drawn, the floor grid too where it is drawn.
        let grid: Vec<Vector3<f64>> = floor_grid(scene).into_iter().flatten().collect();
        let fit = |c: &Camera, i: usize| {
            let floor = if shows_floor(c) { &grid[..] } else { &[] };
            Fit::new(
                c,
                scene.all_points().chain(floor.iter().copied()),
                rect(i),
                30.0,
            )
        };
        let pixel_rect = |i: usize| {
            let (x, y, w, h) = rect(i);
            (x as i32, y as i32, (x + w) as i32 - 1, (y + h) as i32 - 1)
        };
        let n = normal.toward;
        Self {
            panels: [
                (
                    oblique,
                    fit(&oblique, 0),
                    pixel_rect(0),
                    "oblique".to_string(),
                ),
                (
                    normal,
                    fit(&normal, 1),
                    pixel_rect(1),
                    format!("along the circle's normal ({})", direction_name(&n)),
                ),
            ],
        }
    }
}

/// `+x`, `-z`, or the components, for a unit vector.
fn direction_name(n: &Vector3<f64>) -> String {
    for (name, i) in [("x", 0), ("y", 1), ("z", 2)] {
        if (n[i].abs() - 1.0).abs() < 1e-9 {
            // The viewer sits on the +n side, looking towards −n.
            return format!("looking along {}{name}", if n[i] > 0.0 { "-" } else { "+" });
        }
    }
    format!("looking along ({:.2}, {:.2}, {:.2})", -n.x, -n.y, -n.z)
}

type DrawResult = Result<(), String>;

fn draw_frame(
    rgb: &mut [u8],
    scene: &Scene,
    views: &Views,
    k: usize,
    controller: &str,
) -> DrawResult {
    let root = BitMapBackend::with_buffer(rgb, (WIDTH, HEIGHT)).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    root.fill(&WHITE_).map_err(err)?;
    let frame = &scene.frames[k];
    let font = |size: u32, color: RGBColor| ("sans-serif", size).into_font().color(&color);
    let speed = scene.duration() / MAX_PLAYBACK_S;
    let caption = if speed > 1.0 {
        format!(
            "{}: {controller}, t = {:.2} s (played {speed:.1}× fast)",
            scene.name, frame.t
        )
    } else {
        format!("{}: {controller}, t = {:.2} s", scene.name, frame.t)
    };
    root.draw(&Text::new(caption, (12, 12), font(19, TEXT)))
        .map_err(err)?;
    // Legend, right-aligned in the caption strip.
    let legend: [(&str, RGBColor); 6] = [
        ("links", LINK),
        ("tool x", TOOL_X),
        ("y", TOOL_Y),
        ("z", TOOL_Z),
        ("tip path", TRACE),
        ("ideal circle", IDEAL),
    ];
    let mut x = WIDTH as i32 - 390;
    for (label, color) in legend {
        root.draw(&PathElement::new(
            vec![(x, 22), (x + 18, 22)],
            color.stroke_width(4),
        ))
        .map_err(err)?;
        root.draw(&Text::new(label, (x + 22, 14), font(14, TEXT)))
            .map_err(err)?;
        x += 26 + 8 * label.len() as i32;
    }
    for (camera, fit, rect, title) in &views.panels {
        let (x0, y0, x1, y1) = *rect;
        root.draw(&Rectangle::new(
            [(x0 + 4, y0), (x1 - 4, y1 - 4)],
            GRID.stroke_width(1),
        ))
        .map_err(err)?;
        root.draw(&Text::new(
            title.as_str(),
            (x0 + 12, y0 + 8),
            font(15, BASE),
        ))
        .map_err(err)?;
        draw_view(&root, scene, frame, camera, fit).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn draw_view<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    scene: &Scene,
    frame: &super::scene::Frame,
    camera: &Camera,
    fit: &Fit,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let px = |p: &Vector3<f64>| {
        let (x, y, _) = camera.project(p);
        let (u, v) = fit.pixel((x, y));
        (u.round() as i32, v.round() as i32)
    };
    if shows_floor(camera) {
        for line in floor_grid(scene) {
            root.draw(&PathElement::new(
                line.iter().map(&px).collect::<Vec<_>>(),
                GRID.stroke_width(1),
            ))?;
        }
    }
    root.draw(&PathElement::new(
        scene.ideal.iter().map(&px).collect::<Vec<_>>(),
        IDEAL.stroke_width(4),
    ))?;
    root.draw(&PathElement::new(
        scene.trace[..frame.trace_end]
            .iter()
            .map(|(_, p)| px(p))
            .collect::<Vec<_>>(),
        TRACE.stroke_width(2),
    ))?;
    root.draw(&Circle::new(px(&frame.points[0]), 7, BASE.filled()))?;
    // Far segments first.
    let mut order: Vec<usize> = (0..scene.segments.len()).collect();
    let depth = |s: usize| {
        let [a, b] = scene.segments[s];
        camera.project(&frame.points[a]).2 + camera.project(&frame.points[b]).2
    };
    order.sort_by(|&a, &b| depth(a).total_cmp(&depth(b)));
    for s in order {
        let [a, b] = scene.segments[s];
        root.draw(&PathElement::new(
            vec![px(&frame.points[a]), px(&frame.points[b])],
            LINK.stroke_width(6),
        ))?;
    }
    for p in &frame.points[1..frame.points.len() - 1] {
        root.draw(&Circle::new(px(p), 4, TEXT.filled()))?;
    }
    let o = frame.points[frame.points.len() - 1];
    for (c, color) in [TOOL_X, TOOL_Y, TOOL_Z].into_iter().enumerate() {
        let end = o + frame.tool.column(c) * scene.axis_length;
        root.draw(&PathElement::new(
            vec![px(&o), px(&end)],
            color.stroke_width(3),
        ))?;
    }
    Ok(())
}

/// Whether a view draws the floor (z = 0) grid: unless it looks along it.
fn shows_floor(camera: &Camera) -> bool {
    camera.toward.z.abs() > 0.05
}

/// Lines of a square grid on the floor under the arm, 0.1 m apart (coarser
/// for a large robot), as polylines of two points.
pub fn floor_grid(scene: &Scene) -> Vec<[Vector3<f64>; 2]> {
    let (lo, hi) = scene.all_points().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), p| {
            (
                (lo.0.min(p.x), lo.1.min(p.y)),
                (hi.0.max(p.x), hi.1.max(p.y)),
            )
        },
    );
    let extent = (hi.0 - lo.0).max(hi.1 - lo.1);
    if !extent.is_finite() || extent <= 0.0 {
        return Vec::new();
    }
    let step = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0]
        .into_iter()
        .find(|s| extent / s <= 16.0)
        .unwrap_or(extent / 16.0);
    let (x0, x1) = ((lo.0 / step).floor() * step, (hi.0 / step).ceil() * step);
    let (y0, y1) = ((lo.1 / step).floor() * step, (hi.1 / step).ceil() * step);
    let mut lines = Vec::new();
    let nx = ((x1 - x0) / step).round() as usize;
    let ny = ((y1 - y0) / step).round() as usize;
    for i in 0..=nx {
        let x = x0 + step * i as f64;
        lines.push([Vector3::new(x, y0, 0.0), Vector3::new(x, y1, 0.0)]);
    }
    for j in 0..=ny {
        let y = y0 + step * j as f64;
        lines.push([Vector3::new(x0, y, 0.0), Vector3::new(x1, y, 0.0)]);
    }
    lines
}

/// Maps RGB pixels to the nearest palette entry (cached per colour).
#[derive(Default)]
struct Quantizer {
    cache: HashMap<[u8; 3], u8>,
}

impl Quantizer {
    fn indices(&mut self, rgb: &[u8]) -> Vec<u8> {
        rgb.chunks_exact(3)
            .map(|c| {
                let key = [c[0], c[1], c[2]];
                if key == [255, 255, 255] {
                    return 0;
                }
                *self.cache.entry(key).or_insert_with(|| nearest(key))
            })
            .collect()
    }
}

/// The palette entry closest to `c` (squared RGB distance), never the transparent one.
fn nearest(c: [u8; 3]) -> u8 {
    let d = |p: &RGBColor| {
        let (dr, dg, db) = (
            i32::from(c[0]) - i32::from(p.0),
            i32::from(c[1]) - i32::from(p.1),
            i32::from(c[2]) - i32::from(p.2),
        );
        dr * dr + dg * dg + db * db
    };
    PALETTE[..TRANSPARENT as usize]
        .iter()
        .enumerate()
        .min_by_key(|(_, p)| d(p))
        .map_or(0, |(i, _)| i as u8)
}

/// The frame to store: all of `current` for the first frame, else the
/// rectangle where it differs from `previous`, unchanged pixels transparent
/// (one transparent pixel when nothing changed).
fn changed_part(previous: Option<&[u8]>, current: &[u8]) -> GifFrame<'static> {
    let (w, h) = (WIDTH as usize, HEIGHT as usize);
    let mut frame = GifFrame {
        dispose: DisposalMethod::Keep,
        ..GifFrame::default()
    };
    let Some(prev) = previous else {
        frame.width = WIDTH as u16;
        frame.height = HEIGHT as u16;
        frame.buffer = current.to_vec().into();
        return frame;
    };
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        let row = y * w;
        for x in 0..w {
            if prev[row + x] != current[row + x] {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    frame.transparent = Some(TRANSPARENT);
    if x0 > x1 {
        frame.width = 1;
        frame.height = 1;
        frame.buffer = vec![TRANSPARENT].into();
        return frame;
    }
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            buffer.push(if prev[i] == current[i] {
                TRANSPARENT
            } else {
                current[i]
            });
        }
    }
    frame.left = x0 as u16;
    frame.top = y0 as u16;
    frame.width = (x1 - x0 + 1) as u16;
    frame.height = (y1 - y0 + 1) as u16;
    frame.buffer = buffer.into();
    frame
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_count_caps_the_playback() {
        // 12.5 frames per second, both ends included.
        assert_eq!(frame_count(4.0), 51);
        assert_eq!(frame_count(0.0), 1);
        assert_eq!(frame_count(100.0), frame_count(MAX_PLAYBACK_S));
        let total_cs = (frame_count(100.0) - 1) as f64 * f64::from(DELAY_CS) + f64::from(HOLD_CS);
        assert!(total_cs <= 1000.0, "{total_cs} cs");
    }

    #[test]
    fn quantizer_keeps_palette_colours_and_never_picks_transparent() {
        let mut q = Quantizer::default();
        let rgb: Vec<u8> = PALETTE[..TRANSPARENT as usize]
            .iter()
            .flat_map(|c| [c.0, c.1, c.2])
            .chain([255, 0, 255, 250, 5, 250])
            .collect();
        let idx = q.indices(&rgb);
        let n = TRANSPARENT as usize;
        assert_eq!(idx[..n], (0..n as u8).collect::<Vec<_>>()[..]);
        assert!(idx[n..].iter().all(|&i| i != TRANSPARENT));
    }

    #[test]
    fn changed_part_covers_exactly_the_differences() {
        let n = (WIDTH * HEIGHT) as usize;
        let a = vec![0u8; n];
        let mut b = a.clone();
        let at = |x: usize, y: usize| y * WIDTH as usize + x;
        b[at(10, 20)] = 3;
        b[at(30, 25)] = 4;
        let f = changed_part(Some(&a), &b);
        assert_eq!((f.left, f.top, f.width, f.height), (10, 20, 21, 6));
        assert_eq!(f.buffer[0], 3);
        assert_eq!(f.buffer[f.buffer.len() - 1], 4);
        assert_eq!(f.buffer.iter().filter(|&&i| i != TRANSPARENT).count(), 2);
        let same = changed_part(Some(&a), &a);
        assert_eq!(
            (same.width, same.height, same.buffer[0]),
            (1, 1, TRANSPARENT)
        );
        let first = changed_part(None, &b);
        assert_eq!(first.buffer.len(), n);
    }
}
