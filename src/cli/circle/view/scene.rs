//! What the pictures show: the arm at sampled times, the tool frame, the
//! traced tip path and the ideal circle, and the two ways of looking at them.

use nalgebra::{Matrix3, Vector3};
use symdyn::runtime::kinematics::body_poses;
use symdyn::runtime::model::{LinkFrame, Model};
use symdyn::runtime::trajectory::Circle;

use super::super::Row;
use crate::cli::CliError;

/// The arm as drawn: which points the link segments join.
pub struct Arm<'m> {
    model: &'m Model,
    tip: &'m LinkFrame,
    /// Index pairs into [`Frame::points`]: point 0 is the base origin, point
    /// `i + 1` joint `i`'s origin, the last point the tool frame origin.
    segments: Vec<[usize; 2]>,
}

impl<'m> Arm<'m> {
    /// The segments of `model`, from each joint's parent origin (or the base
    /// origin) to its own origin, and from the tip's body to the tool frame.
    pub fn new<const N: usize>(model: &'m Model, tip: &'m LinkFrame) -> Result<Self, CliError> {
        if model.dof() != N {
            return Err(format!(
                "{} has {} moving joints, but the run has {N}",
                model.source,
                model.dof()
            )
            .into());
        }
        let origin = |body: Option<usize>| body.map_or(0, |b| b + 1);
        let mut segments: Vec<[usize; 2]> = model
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| [origin(j.parent), i + 1])
            .collect();
        segments.push([origin(tip.body), N + 1]);
        Ok(Self {
            model,
            tip,
            segments,
        })
    }

    /// The drawn points and the tool orientation at `q`.
    fn pose<const N: usize>(
        &self,
        q: &symdyn::runtime::JointVector<N>,
    ) -> (Vec<Vector3<f64>>, Matrix3<f64>) {
        let poses = body_poses(self.model, q);
        let mut points = Vec::with_capacity(N + 2);
        points.push(Vector3::zeros());
        points.extend(poses.iter().map(|p| p.translation));
        let tool = match self.tip.body {
            Some(b) => poses[b].compose(&self.tip.offset),
            None => self.tip.offset,
        };
        points.push(tool.translation);
        (points, tool.rotation)
    }
}

/// The arm at one time.
pub struct Frame {
    /// Simulated time, s.
    pub t: f64,
    /// Base origin, joint origins, tool frame origin (see [`Arm`]).
    pub points: Vec<Vector3<f64>>,
    /// Tool frame axes (columns) in the base frame.
    pub tool: Matrix3<f64>,
    /// How many points of [`Scene::trace`] have been drawn by `t`.
    pub trace_end: usize,
}

/// Everything the GIF and the page draw.
pub struct Scene {
    /// Robot name, for captions.
    pub name: String,
    /// Index pairs into each frame's points.
    pub segments: Vec<[usize; 2]>,
    /// The arm at evenly spaced times from the first to the last sample.
    pub frames: Vec<Frame>,
    /// The simulated tip path: `(t, position)`, thinned to at most
    /// [`TRACE_POINTS`] points.
    pub trace: Vec<(f64, Vector3<f64>)>,
    /// The ideal circle, closed (first point repeated at the end).
    pub ideal: Vec<Vector3<f64>>,
    /// The circle.
    pub circle: Circle,
    /// Length of the drawn tool axes, m.
    pub axis_length: f64,
}

/// Most points kept of the tip path.
pub const TRACE_POINTS: usize = 1000;
/// Points on the ideal circle.
const IDEAL_POINTS: usize = 120;

impl Scene {
    /// `frames` evenly spaced views of the arm over the run in `rows` (at
    /// least two; the rows must not be empty).
    pub fn new<const N: usize>(
        arm: &Arm<'_>,
        circle: &Circle,
        rows: &[Row<N>],
        name: &str,
        frames: usize,
    ) -> Result<Self, CliError> {
        let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
            return Err("no simulated samples to draw".into());
        };
        let frames = frames.max(2);
        let (t0, t1) = (first.t, last.t);
        let stride = rows.len().div_ceil(TRACE_POINTS).max(1);
        let mut trace: Vec<(f64, Vector3<f64>)> =
            rows.iter().step_by(stride).map(|r| (r.t, r.p)).collect();
        if trace.last().map(|&(t, _)| t) != Some(t1) {
            trace.push((t1, last.p));
        }
        let frames: Vec<Frame> = (0..frames)
            .map(|k| {
                let t = t0 + (t1 - t0) * k as f64 / (frames - 1) as f64;
                // The last sample at or before `t` (the first if none is).
                let i = rows.partition_point(|r| r.t <= t).saturating_sub(1);
                let row = &rows[i];
                let (points, tool) = arm.pose(&row.q);
                Frame {
                    t: row.t,
                    points,
                    tool,
                    trace_end: trace.partition_point(|&(tt, _)| tt <= row.t),
                }
            })
            .collect();
        let ideal = (0..=IDEAL_POINTS)
            .map(|k| circle.point(2.0 * std::f64::consts::PI * k as f64 / IDEAL_POINTS as f64))
            .collect();
        // A tenth of the largest extent of the arm over the run.
        let (lo, hi) = frames.iter().flat_map(|f| f.points.iter()).fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        );
        let extent = (hi - lo).max();
        let axis_length = if extent.is_finite() && extent > 0.0 {
            0.1 * extent
        } else {
            circle.radius
        };
        let scene = Self {
            name: name.to_string(),
            segments: arm.segments.clone(),
            frames,
            trace,
            ideal,
            circle: *circle,
            axis_length,
        };
        if !scene.is_finite() {
            return Err("the simulated motion has non-finite positions; nothing to draw".into());
        }
        Ok(scene)
    }

    /// Every drawn coordinate is finite.
    fn is_finite(&self) -> bool {
        let finite = |p: &Vector3<f64>| p.iter().all(|v| v.is_finite());
        self.frames
            .iter()
            .all(|f| f.points.iter().all(finite) && f.tool.iter().all(|v| v.is_finite()))
            && self.trace.iter().all(|(_, p)| finite(p))
            && self.ideal.iter().all(finite)
    }

    /// Time of the last frame, s.
    pub fn duration(&self) -> f64 {
        self.frames.last().map_or(0.0, |f| f.t)
    }

    /// Every point that any frame draws (for fitting a view).
    pub fn all_points(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        let tool_axes = self.frames.iter().flat_map(move |f| {
            let o = f.points[f.points.len() - 1];
            (0..3).map(move |c| o + f.tool.column(c) * self.axis_length)
        });
        self.frames
            .iter()
            .flat_map(|f| f.points.iter().copied())
            .chain(tool_axes)
            .chain(self.trace.iter().map(|&(_, p)| p))
            .chain(self.ideal.iter().copied())
    }
}

/// An orthographic camera: screen axes `right`, `up` and `toward` the viewer.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    pub right: Vector3<f64>,
    pub up: Vector3<f64>,
    pub toward: Vector3<f64>,
}

impl Camera {
    /// Looking at the base origin from azimuth `az` (about base z, from +x)
    /// and elevation `el` (rad), base z up on the screen.
    pub fn oblique(az: f64, el: f64) -> Self {
        let (sa, ca) = az.sin_cos();
        let (se, ce) = el.sin_cos();
        Self {
            right: Vector3::new(-sa, ca, 0.0),
            up: Vector3::new(-se * ca, -se * sa, ce),
            toward: Vector3::new(ce * ca, ce * sa, se),
        }
    }

    /// Looking along the circle's normal: `u` to the right and `v` up (both
    /// negated when `v` points down, so that the picture is upright as far
    /// as the plane allows).
    pub fn along_normal(circle: &Circle) -> Self {
        let (u, v) = if circle.v.z < -1e-9 {
            (-circle.u, -circle.v)
        } else {
            (circle.u, circle.v)
        };
        Self {
            right: u,
            up: v,
            toward: u.cross(&v),
        }
    }

    /// Screen coordinates `(x, y)` (y up) and depth (larger is nearer).
    pub fn project(&self, p: &Vector3<f64>) -> (f64, f64, f64) {
        (p.dot(&self.right), p.dot(&self.up), p.dot(&self.toward))
    }
}

/// The oblique view used by the GIF and as the page's first view.
pub const OBLIQUE_AZIMUTH_DEG: f64 = -55.0;
pub const OBLIQUE_ELEVATION_DEG: f64 = 20.0;

/// Maps projected coordinates into a pixel rectangle, same scale on both axes.
#[derive(Debug, Clone, Copy)]
pub struct Fit {
    scale: f64,
    /// Projected point drawn at the rectangle's centre.
    center: (f64, f64),
    /// Rectangle centre, pixels.
    pixel_center: (f64, f64),
}

impl Fit {
    /// Fits every point of `points` seen by `camera` into the `w × h` pixel
    /// rectangle at `(x0, y0)`, leaving `margin` pixels free on each side.
    pub fn new(
        camera: &Camera,
        points: impl Iterator<Item = Vector3<f64>>,
        (x0, y0, w, h): (f64, f64, f64, f64),
        margin: f64,
    ) -> Self {
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in points {
            let (x, y, _) = camera.project(&p);
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let span = (hi.0 - lo.0).max(hi.1 - lo.1);
        let (cx, cy) = if span.is_finite() {
            (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1))
        } else {
            (0.0, 0.0)
        };
        let (sx, sy) = (hi.0 - lo.0, hi.1 - lo.1);
        let (aw, ah) = ((w - 2.0 * margin).max(1.0), (h - 2.0 * margin).max(1.0));
        let scale = match (sx > 0.0 && sx.is_finite(), sy > 0.0 && sy.is_finite()) {
            (true, true) => (aw / sx).min(ah / sy),
            (true, false) => aw / sx,
            (false, true) => ah / sy,
            (false, false) => 1.0,
        };
        Self {
            scale,
            center: (cx, cy),
            pixel_center: (x0 + 0.5 * w, y0 + 0.5 * h),
        }
    }

    /// Pixel position of a projected point (pixel y down).
    pub fn pixel(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.pixel_center.0 + (x - self.center.0) * self.scale,
            self.pixel_center.1 - (y - self.center.1) * self.scale,
        )
    }
}
