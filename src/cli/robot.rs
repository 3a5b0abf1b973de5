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
    /// The tip link (named by `--tip`, or the single leaf).
    pub tip: String,
    /// Effort limits from the URDF (`inf` where none is given).
    pub effort: JointVector<N>,
    /// Default IK seed.
    pub seed: JointVector<N>,
    /// The robot's model (for a plant with other inertial parameters).
    pub model: Model,
}

impl<const N: usize> RobotInfo<N> {
    /// The name and effort limits of `model`; the seed is `seed`, or the
    /// middle of each joint's range (0 where a limit is missing).
    fn from_model(model: &Model, tip: &str, seed: Option<[f64; N]>) -> Self {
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
            model: model.clone(),
            name: model.name.clone(),
            tip: tip.to_string(),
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
    /// The generated 5-joint hobby arm (and its gripper jaw), tip `tool`.
    Hobby5(RobotInfo<6>),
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

/// Picks the robot: a bundled one with generated dynamics, or a 6/7-DoF URDF
/// (or a bundled robot with another `--tip` than its generated one) with
/// generic dynamics. An unknown tip, or none on a robot with several leaves,
/// is an error naming the candidates, as in every command.
pub fn select(robot: &str, urdf: Option<&Path>, tip: Option<&str>) -> Result<Selected, CliError> {
    let (model, generated_tip) = match urdf {
        Some(path) => (Model::from_file(path)?, None),
        None => {
            let model = load_model(Some(robot), None)?;
            let generated = match robot {
                "ur5e" => Some(symdyn::generated::ur5e::TIP_LINKS[0]),
                "panda" => Some(symdyn::generated::panda::TIP_LINKS[0]),
                "hobby5" => Some(symdyn::generated::hobby5::TIP_LINKS[0]),
                _ => {
                    return Err(format!(
                        "robot \"{robot}\" has {} moving joints; this command needs a 6- or 7-DoF arm \
                         (bundled: ur5e, panda, hobby5; or --urdf FILE)",
                        model.dof()
                    )
                    .into());
                }
            };
            (model, generated)
        }
    };
    let n = model.dof();
    if n != 6 && n != 7 {
        return Err(format!(
            "{} has {n} moving joints; this command needs a 6- or 7-DoF arm",
            model.source
        )
        .into());
    }
    let tip = model.tip(tip.or(default_tip(urdf, robot)))?.link.clone();
    if generated_tip == Some(tip.as_str()) {
        return Ok(match robot {
            "ur5e" => Selected::Ur5e(RobotInfo::from_model(&model, &tip, Some(UR5E_IK_SEED))),
            "hobby5" => Selected::Hobby5(RobotInfo::from_model(&model, &tip, None)),
            _ => Selected::Panda(RobotInfo::from_model(&model, &tip, Some(PANDA_READY))),
        });
    }
    // A bundled robot keeps its seed with another tip.
    let bundled = urdf.is_none();
    Ok(if n == 6 {
        let i = RobotInfo::<6>::from_model(&model, &tip, bundled.then_some(UR5E_IK_SEED));
        Selected::Generic6(Box::new(GenericRobot::new(model, Some(&tip))?), i)
    } else {
        let i = RobotInfo::<7>::from_model(&model, &tip, bundled.then_some(PANDA_READY));
        Selected::Generic7(Box::new(GenericRobot::new(model, Some(&tip))?), i)
    })
}

/// The tip a bundled robot uses when `--tip` is not given and it has several
/// leaves (hobby5's `tool`: its other leaf is the gripper jaw); none for a
/// URDF file.
pub fn default_tip(urdf: Option<&Path>, robot: &str) -> Option<&'static str> {
    if urdf.is_some() {
        return None;
    }
    symdyn::generated::bundled(robot).and_then(|r| r.default_tip)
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
