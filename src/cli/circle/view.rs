//! A view of the motion: `circle.gif` (two views of the arm drawing the
//! circle) and `view.html` (the same motion in 3-D, rotatable, in one file).
//!
//! Both draw the links as segments between joint origins (the generic FK of
//! the robot's model at the simulated joint angles), the tool frame axes, and
//! the simulated tip path against the ideal circle.

use std::path::PathBuf;

use symdyn::runtime::Model;
use symdyn::runtime::trajectory::Circle;

use super::{CircleArgs, ControllerKind, Row};
use crate::cli::{CliError, load_model};

mod animation;
mod page;
mod scene;

use scene::{Arm, Scene};

/// Writes `circle.gif` and `view.html` into `--out`; returns their paths.
pub(super) fn write<const N: usize>(
    a: &CircleArgs,
    circle: &Circle,
    rows: &[Row<N>],
    name: &str,
) -> Result<Vec<PathBuf>, CliError> {
    // The model the rows were simulated with (loading it again takes a
    // millisecond; the bundled robots' generated code has no model).
    let model: Model = match &a.urdf {
        Some(path) => Model::from_file(path)?,
        None => load_model(Some(&a.robot), None)?,
    };
    let tip = model.tip(a.tip.as_deref())?;
    let arm = Arm::new::<N>(&model, tip)?;
    let controller = match a.controller {
        ControllerKind::Pd => "PD + gravity compensation",
        ControllerKind::Pid => "PID + gravity compensation",
        ControllerKind::Ct => "computed torque",
    };
    let duration = rows.last().map_or(0.0, |r| r.t) - rows.first().map_or(0.0, |r| r.t);

    let gif = a.out.join("circle.gif");
    let scene = Scene::new(&arm, circle, rows, name, animation::frame_count(duration))?;
    animation::write(&gif, &scene, controller)?;

    let html = a.out.join("view.html");
    let scene = Scene::new(&arm, circle, rows, name, page::frame_count(duration))?;
    page::write(&html, &scene, controller)?;
    Ok(vec![gif, html])
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;
    use symdyn::generated::Ur5e;
    use symdyn::runtime::trajectory::Plane;
    use symdyn::runtime::{JointVector, Kinematics};

    use super::scene::{Camera, Fit};
    use super::*;

    fn rows(qs: &[[f64; 6]]) -> Vec<Row<6>> {
        qs.iter()
            .enumerate()
            .map(|(k, q)| {
                let q = JointVector::from(*q);
                Row {
                    t: k as f64 * 0.5,
                    q,
                    qd: JointVector::zeros(),
                    tau: JointVector::zeros(),
                    p: Ur5e.fk(&q).translation,
                    p_ref: Vector3::zeros(),
                    orientation_error: 0.0,
                    joint_error: 0.0,
                    saturated: [false; 6],
                }
            })
            .collect()
    }

    fn circle() -> Circle {
        Circle::new(
            Vector3::new(0.4, 0.0, 0.4),
            0.1,
            symdyn::runtime::trajectory::tool_z_along_base_x(),
            Plane::NormalToTool,
            4.0,
        )
    }

    #[test]
    fn the_drawn_tool_frame_is_the_generated_fk() {
        let model = load_model(Some("ur5e"), None).unwrap();
        let tip = model.tip(None).unwrap();
        let arm = Arm::new::<6>(&model, tip).unwrap();
        let qs = [
            [0.0, -1.2, 1.5, -0.3, 1.6, 0.2],
            [0.3, -0.9, 1.1, 0.4, -0.7, 1.0],
            [-1.0, 0.5, -2.0, 2.5, 0.1, -3.0],
        ];
        let rows = rows(&qs);
        let scene = Scene::new(&arm, &circle(), &rows, "ur5e", 3).unwrap();
        assert_eq!(scene.frames.len(), 3);
        // Base, six joint origins and the tool frame; a chain: 7 segments.
        assert_eq!(scene.segments.len(), 7);
        for (f, q) in scene.frames.iter().zip(&qs) {
            let pose = Ur5e.fk(&JointVector::from(*q));
            assert_eq!(f.points.len(), 8);
            assert!((f.points[7] - pose.translation).norm() < 1e-12);
            assert!((f.tool - pose.rotation).norm() < 1e-12);
            assert_eq!(f.points[0], Vector3::zeros());
        }
        // Each frame has drawn the trace up to its own time.
        let ends: Vec<usize> = scene.frames.iter().map(|f| f.trace_end).collect();
        assert_eq!(ends, [1, 2, 3]);
    }

    #[test]
    fn a_model_of_another_size_is_refused() {
        let model = load_model(Some("panda"), None).unwrap();
        let tip = model.tip(None).unwrap();
        assert!(Arm::new::<6>(&model, tip).is_err());
        let model = load_model(Some("ur5e"), None).unwrap();
        let tip = model.tip(None).unwrap();
        let arm = Arm::new::<6>(&model, tip).unwrap();
        assert!(Scene::new::<6>(&arm, &circle(), &[], "ur5e", 3).is_err());
    }

    #[test]
    fn the_normal_view_shows_the_circle_as_a_circle() {
        let c = circle();
        let cam = Camera::along_normal(&c);
        // The default circle: normal +x, viewed with +y right and +z up.
        assert!((cam.toward - Vector3::x()).norm() < 1e-12);
        let phi = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / 64.0;
        let fit = Fit::new(
            &cam,
            (0..64).map(|k| c.point(phi(k))),
            (0.0, 0.0, 200.0, 100.0),
            0.0,
        );
        let (cx, cy) = fit.pixel((0.0, 0.4));
        assert!(
            (cx - 100.0).abs() < 1e-6 && (cy - 50.0).abs() < 1e-6,
            "{cx} {cy}"
        );
        for k in 0..64 {
            let (x, y, _) = cam.project(&c.point(phi(k)));
            let (u, v) = fit.pixel((x, y));
            let r = ((u - cx).powi(2) + (v - cy).powi(2)).sqrt();
            assert!((r - 50.0).abs() < 1e-6, "radius {r} px at point {k}");
        }
        // Upright: a circle whose v points down is turned over.
        let mut down = c;
        down.u = -Vector3::y();
        down.v = -Vector3::z();
        assert_eq!(Camera::along_normal(&down).up, Vector3::z());
        // The oblique camera is a right-handed screen basis.
        let o = Camera::oblique(0.3, 0.4);
        assert!((o.right.cross(&o.up) - o.toward).norm() < 1e-12);
    }
}
