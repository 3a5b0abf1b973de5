//! `view.html`: the same motion in 3-D, one self-contained page.
//!
//! The scene goes into the page as JSON; `view.html` (the template beside
//! this file) draws it on a `<canvas>` with its own orthographic projection:
//! no WebGL, no library, nothing fetched. Script errors are written into the
//! page (`<pre id="errors">`, the title), where a test can read them.

use std::path::Path;

use serde::Serialize;

use super::animation::floor_grid;
use super::scene::{Camera, OBLIQUE_AZIMUTH_DEG, OBLIQUE_ELEVATION_DEG, Scene};
use crate::cli::CliError;

/// The page template; `{{TITLE}}` and `{{DATA}}` are filled in once each.
const TEMPLATE: &str = include_str!("view.html");

/// Frames per second of motion the page holds (it plays them in real time).
pub const FPS: f64 = 50.0;
/// Most frames the page holds (a longer run is sampled more sparsely).
pub const MAX_FRAMES: usize = 1501;

/// How many frames the page holds of a run lasting `duration` seconds.
pub fn frame_count(duration: f64) -> usize {
    ((duration.max(0.0) * FPS).round() as usize + 1).clamp(2, MAX_FRAMES)
}

#[derive(Serialize)]
struct PageData<'a> {
    name: &'a str,
    controller: &'a str,
    /// Index pairs into each frame's points.
    segments: &'a [[usize; 2]],
    frames: Vec<PageFrame>,
    /// Tip path, flat `x, y, z, …`.
    trace: Vec<f64>,
    /// Ideal circle, flat, closed.
    ideal: Vec<f64>,
    /// Floor grid lines, each `[x0, y0, z0, x1, y1, z1]`.
    grid: Vec<[f64; 6]>,
    axis_length: f64,
    /// The first view, degrees.
    oblique: [f64; 2],
    /// Azimuth and elevation (degrees) looking along the circle's normal.
    along_normal: [f64; 2],
    radius: f64,
}

#[derive(Serialize)]
struct PageFrame {
    t: f64,
    /// Points, flat `x, y, z, …`.
    p: Vec<f64>,
    /// Tool axes, the columns one after another.
    r: [f64; 9],
    /// Points of the trace drawn by `t`.
    n: usize,
}

/// Rounds to 10 µm, enough for a picture and a quarter of the digits.
fn r5(v: f64) -> f64 {
    (v * 1e5).round() / 1e5
}

/// The page for `scene`, as text.
pub fn render(scene: &Scene, controller: &str) -> Result<String, CliError> {
    let flat = |pts: &mut dyn Iterator<Item = nalgebra::Vector3<f64>>| -> Vec<f64> {
        pts.flat_map(|p| [r5(p.x), r5(p.y), r5(p.z)]).collect()
    };
    let frames = scene
        .frames
        .iter()
        .map(|f| PageFrame {
            t: (f.t * 1e4).round() / 1e4,
            p: flat(&mut f.points.iter().copied()),
            r: std::array::from_fn(|i| (f.tool[(i % 3, i / 3)] * 1e4).round() / 1e4),
            n: f.trace_end,
        })
        .collect();
    let n = Camera::along_normal(&scene.circle).toward;
    let data = PageData {
        name: &scene.name,
        controller,
        segments: &scene.segments,
        frames,
        trace: flat(&mut scene.trace.iter().map(|&(_, p)| p)),
        ideal: flat(&mut scene.ideal.iter().copied()),
        grid: floor_grid(scene)
            .iter()
            .map(|[a, b]| [r5(a.x), r5(a.y), r5(a.z), r5(b.x), r5(b.y), r5(b.z)])
            .collect(),
        axis_length: r5(scene.axis_length),
        oblique: [OBLIQUE_AZIMUTH_DEG, OBLIQUE_ELEVATION_DEG],
        along_normal: [
            (n.y.atan2(n.x).to_degrees() * 100.0).round() / 100.0,
            (n.z.clamp(-1.0, 1.0).asin().to_degrees() * 100.0).round() / 100.0,
        ],
        radius: scene.circle.radius,
    };
    let json = serde_json::to_string(&data).map_err(|e| format!("view.html data: {e}"))?;
    fill(TEMPLATE, &html_escape(&scene.name), &script_safe(&json))
}

/// Writes the page for `scene` to `path`.
pub fn write(path: &Path, scene: &Scene, controller: &str) -> Result<(), CliError> {
    let page = render(scene, controller)?;
    std::fs::write(path, page).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// The template with its `{{TITLE}}` and then its `{{DATA}}` filled in, in
/// one pass (so that a marker inside a value is left alone).
fn fill(template: &str, title: &str, data: &str) -> Result<String, CliError> {
    let missing = || "view.html template lacks its {{TITLE}} or {{DATA}} marker".to_string();
    let (head, rest) = template.split_once("{{TITLE}}").ok_or_else(missing)?;
    let (middle, tail) = rest.split_once("{{DATA}}").ok_or_else(missing)?;
    Ok([head, title, middle, data, tail].concat())
}

/// Text for HTML element content.
fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON that cannot end its `<script>` element early: `<`, `>` and `&` can
/// only occur inside JSON strings, where `\u003c` etc. mean the same.
fn script_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_cannot_break_out_of_the_page() {
        let name = "</script><script>alert(1)</script>{{DATA}}";
        let page = fill(
            "<title>{{TITLE}}</title><script>{{DATA}}</script>",
            &html_escape(name),
            &script_safe(&serde_json::to_string(name).unwrap()),
        )
        .unwrap();
        assert_eq!(page.matches("<script>").count(), 1, "{page}");
        assert_eq!(page.matches("</script>").count(), 1, "{page}");
        assert!(
            page.contains("{{DATA}}"),
            "a marker in a value is left as text"
        );
        let json = &page[page.find("<script>").unwrap() + 8..page.rfind("</script>").unwrap()];
        let back: String = serde_json::from_str(json).unwrap();
        assert_eq!(back, name);
    }

    #[test]
    fn the_template_is_self_contained() {
        assert!(TEMPLATE.contains("{{TITLE}}") && TEMPLATE.contains("{{DATA}}"));
        for forbidden in [
            "http://",
            "https://",
            "src=",
            "href=",
            "@import",
            "fetch(",
            "XMLHttpRequest",
        ] {
            assert!(
                !TEMPLATE.contains(forbidden),
                "view.html contains {forbidden:?}"
            );
        }
    }

    #[test]
    fn page_frame_counts() {
        assert_eq!(frame_count(4.0), 201);
        assert_eq!(frame_count(0.0), 2);
        assert_eq!(frame_count(1e6), MAX_FRAMES);
    }
}
