//! `--task` and `--mask` of `ik` and `circle`: what of the target pose the
//! tip must meet ([`symdyn::runtime::ik::Task`]).

use clap::ValueEnum;
use nalgebra::Vector3;
use symdyn::runtime::ik::Task;

use super::CliError;

/// The named tasks.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskKind {
    /// Position and orientation (6 constraints).
    Pose,
    /// Position only (3).
    Position,
    /// Position and the direction of the tool z axis, free about it (5).
    Axis,
}

/// The pose-error components, in `--mask` order.
const COMPONENTS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The task from `--task` or `--mask` (at most one is given; clap checks).
///
/// `--mask` is either a comma-separated subset of `x,y,z,rx,ry,rz` (the
/// components to meet, each weighted 1, the others 0) or six comma-separated
/// non-negative weights in that order.
pub fn parse(kind: Option<TaskKind>, mask: Option<&str>) -> Result<Task, CliError> {
    let Some(mask) = mask else {
        return Ok(match kind.unwrap_or(TaskKind::Pose) {
            TaskKind::Pose => Task::Pose,
            TaskKind::Position => Task::Position,
            TaskKind::Axis => Task::PositionAxis(Vector3::z()),
        });
    };
    let items: Vec<&str> = mask
        .split([',', ' '])
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    let bad = |why: String| -> CliError {
        format!(
            "--mask \"{mask}\": {why}; give components to meet (a subset of x,y,z,rx,ry,rz, \
             e.g. x,y,z,rx,ry) or six weights (e.g. 1,1,1,0.5,0.5,0)"
        )
        .into()
    };
    let mut w = [0.0f64; 6];
    if items.iter().all(|s| s.parse::<f64>().is_ok()) {
        if items.len() != 6 {
            return Err(bad(format!("{} weights, not 6", items.len())));
        }
        for (wi, s) in w.iter_mut().zip(&items) {
            let v: f64 = s.parse().expect("checked");
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(format!("weight {s} is not finite and non-negative")));
            }
            *wi = v;
        }
    } else {
        for s in &items {
            let i = COMPONENTS
                .iter()
                .position(|c| c.eq_ignore_ascii_case(s))
                .ok_or_else(|| bad(format!("unknown component \"{s}\"")))?;
            if w[i] != 0.0 {
                return Err(bad(format!("component {s} given twice")));
            }
            w[i] = 1.0;
        }
    }
    if w.iter().all(|&x| x == 0.0) {
        return Err(bad("no component has a positive weight".into()));
    }
    Ok(Task::Weighted(w))
}

/// The task in words, for the reports.
pub fn describe(task: &Task) -> String {
    match task {
        Task::Pose => "full pose (6 constraints)".into(),
        Task::Position => "position only (3 constraints)".into(),
        Task::PositionAxis(_) => "position + tool z axis (5 constraints)".into(),
        Task::Weighted(w) => {
            let parts: Vec<String> = COMPONENTS
                .iter()
                .zip(w)
                .filter(|(_, w)| **w != 0.0)
                .map(|(c, w)| {
                    if *w == 1.0 {
                        c.to_string()
                    } else {
                        format!("{c}·{w}")
                    }
                })
                .collect();
            format!(
                "mask {} ({} constraints)",
                parts.join(","),
                task.constraints()
            )
        }
    }
}

/// The hint when a full pose is asked of a tip with fewer than 6 joints on
/// its path, or `None`.
pub fn too_few_joints_hint(task: &Task, path_joints: usize) -> Option<String> {
    (task.is_full_pose() && path_joints < 6).then(|| {
        format!(
            "this tip has {path_joints} joints on its path, so a full 6-D pose is generally \
             unreachable; use --task axis (position + tool z axis), --task position, or \
             --mask x,y,z,... to meet fewer components"
        )
    })
}
