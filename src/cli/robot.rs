//! Robot selection for `circle` and `simulate`: a bundled robot with
//! generated dynamics or a 6/7-DoF URDF with generic dynamics, plus what a
//! command needs to know about it beyond its traits.

use std::f64::consts::PI;
use std::path::Path;

use symdyn::runtime::{GenericRobot, JointVector, Model};

use super::{CliError, load_model};

/// What a command needs to know about the robot beyond its traits.
#[derive(Debug, Clone)]
pub struct RobotInfo<const N: usize> {
    /// Display name.
    pub name: String,
    /// Effort limits from the URDF (`inf` where none is given).
    pub effort: JointVector<N>,
    /// Default IK seed.
    pub seed: JointVector<N>,
}

impl<const N: usize> RobotInfo<N> {
    /// The name and effort limits of `model`; the seed is `seed`, or the
    /// middle of each joint's range (0 where a limit is missing).
    fn from_model(model: &Model, seed: Option<[f64; N]>) -> Self {
        let effort = JointVector::from_fn(|i, _| {
            let e = model.joints[i].effort_limit;
            if e.is_finite() && e > 0.0 {
                e
            } else {
                f64::INFINITY
            }
        });
        let seed = seed.map(JointVector::from).unwrap_or_else(|| {
            JointVector::from_fn(|i, _| {
                let (lo, hi) = (model.joints[i].lower, model.joints[i].upper);
                if lo.is_finite() && hi.is_finite() {
                    0.5 * (lo + hi)
                } else {
                    0.0
                }
            })
        });
        Self {
            name: model.name.clone(),
            effort,
            seed,
        }
    }
}

/// A robot with dynamics, by DoF.
pub enum Selected {
    /// The generated UR5e.
    Ur5e(RobotInfo<6>),
    /// The generated Panda.
    Panda(RobotInfo<7>),
    /// A 6-DoF URDF with generic dynamics.
    Generic6(Box<GenericRobot<6>>, RobotInfo<6>),
    /// A 7-DoF URDF with generic dynamics.
    Generic7(Box<GenericRobot<7>>, RobotInfo<7>),
}

/// The UR5e's default IK seed `[0, π/6, −2π/3, 0, −π/2, 0]` (REP-103 base),
/// the lecture's IK example seed.
pub const UR5E_IK_SEED: [f64; 6] = [0.0, PI / 6.0, -2.0 * PI / 3.0, 0.0, -PI / 2.0, 0.0];
/// Franka's "ready" pose.
pub const PANDA_READY: [f64; 7] = [
    0.0,
    -PI / 4.0,
    0.0,
    -3.0 * PI / 4.0,
    0.0,
    PI / 2.0,
    PI / 4.0,
];

/// Picks the robot: a bundled one with generated dynamics, or a 6/7-DoF URDF.
pub fn select(robot: &str, urdf: Option<&Path>, tip: Option<&str>) -> Result<Selected, CliError> {
    if let Some(path) = urdf {
        let model = Model::from_urdf_file(path)?;
        return match model.dof() {
            6 => {
                let i = RobotInfo::<6>::from_model(&model, None);
                Ok(Selected::Generic6(
                    Box::new(GenericRobot::new(model, tip)?),
                    i,
                ))
            }
            7 => {
                let i = RobotInfo::<7>::from_model(&model, None);
                Ok(Selected::Generic7(
                    Box::new(GenericRobot::new(model, tip)?),
                    i,
                ))
            }
            n => Err(format!(
                "{} has {n} moving joints; this command needs a 6- or 7-DoF arm",
                path.display()
            )
            .into()),
        };
    }
    let model = load_model(Some(robot), None)?;
    match robot {
        "ur5e" => Ok(Selected::Ur5e(RobotInfo::from_model(
            &model,
            Some(UR5E_IK_SEED),
        ))),
        "panda" => Ok(Selected::Panda(RobotInfo::from_model(
            &model,
            Some(PANDA_READY),
        ))),
        other => Err(format!(
            "robot \"{other}\" has {} moving joints; this command needs a 6- or 7-DoF arm \
             (bundled: ur5e, panda; or --urdf FILE)",
            model.dof()
        )
        .into()),
    }
}

/// Parses a per-joint vector given on the command line.
pub fn joint_vector<const N: usize>(
    values: &[f64],
    what: &str,
) -> Result<JointVector<N>, CliError> {
    if values.len() != N {
        return Err(format!(
            "{what} needs {N} values (one per joint), got {}",
            values.len()
        )
        .into());
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(format!("{what} contains a non-finite value {v}").into());
    }
    Ok(JointVector::from_column_slice(values))
}
