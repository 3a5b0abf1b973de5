//! `symdyn ik`: one target from the command line, or a CSV batch in parallel.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rayon::prelude::*;
use serde::Serialize;
use symdyn::generated::{
    Awkward, Hobby5, Panda, Planar2r, Ur5e, awkward, hobby5, panda, planar2r, ur5e,
};
use symdyn::runtime::ik::{
    IkSolution, IkSolver, JointLimits, LevenbergMarquardt, NewtonRaphson, OrientationError,
    PseudoInverse, Solver, Task, Tolerances,
};
use symdyn::runtime::{GenericRobot, JointVector, Kinematics, RigidTransform, so3};

use super::args::{check_out_file, check_positive, write_csv_atomically};
use super::task::{self, TaskKind};
use super::{CliError, load_model};

/// Orientation error of the Newton-Raphson solvers.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum Method {
    /// Position + so(3) error (matrix logarithm) with the geometric Jacobian.
    So3,
    /// Position + ZYZ Euler-angle error with the analytic Jacobian.
    Zyz,
}

/// Which solver.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum SolverKind {
    /// Levenberg-Marquardt with adaptive damping, joint limits and restarts (default).
    Lm,
    /// The lecture's Newton-Raphson `q ← q + κ J⁺ e` with the Moore-Penrose pseudo-inverse.
    Nr,
    /// Newton-Raphson with the damped-least-squares pseudo-inverse (`--lambda`).
    Dls,
}

#[derive(Args, Debug)]
#[command(
    after_help = "ZYZ Euler angles on the command line are in DEGREES; joint values (--q0, CSV seeds, \
                        output) are in radians (metres for prismatic joints)."
)]
pub struct IkArgs {
    // The help names every bundled robot, from the list.
    #[arg(
        long,
        conflicts_with = "urdf",
        required_unless_present = "urdf",
        help = format!("A bundled robot: {}", super::bundled_names())
    )]
    robot: Option<String>,
    /// A URDF file (any robot up to 16 DoF).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Tip link; default: the robot's single leaf (a robot with several, such
    /// as awkward, needs it; hobby5 defaults to its tool). A bundled robot with another tip than its
    /// generated one is solved on generic kinematics.
    #[arg(long)]
    tip: Option<String>,
    /// Target pose "x y z φ θ ψ": position in metres, ZYZ Euler angles in degrees.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "targets",
        required_unless_present = "targets"
    )]
    target: Option<String>,
    /// Batch input CSV: header x,y,z,qw,qx,qy,qz, optionally one seed column per joint named after the joint.
    #[arg(long, requires = "out")]
    targets: Option<PathBuf>,
    /// Batch output CSV: converged,iterations,pos_err,rot_err, then one column per joint.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed configuration "q1 q2 …" (radians); default: zero, moved inside the limits.
    #[arg(long, allow_hyphen_values = true)]
    q0: Option<String>,
    /// Orientation error (Newton-Raphson solvers; LM uses so3).
    #[arg(long, value_enum, default_value_t = Method::So3)]
    method: Method,
    /// Solver.
    #[arg(long, value_enum, default_value_t = SolverKind::Lm)]
    solver: SolverKind,
    /// Newton-Raphson step size κ, in (0, 2] (the lecture uses 0.1).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    kappa: f64,
    /// Damping λ of --solver dls, positive.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    lambda: f64,
    /// Position tolerance, m, positive.
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    pos_tol: f64,
    /// Orientation tolerance, rad, positive.
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    rot_tol: f64,
    /// Iteration limit, 1 to 1000000 (per attempt for LM).
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1_000_000))]
    max_iterations: Option<usize>,
    /// What of the target to meet: pose (default), position, or axis
    /// (position + the tool z axis; free about it). --solver lm only.
    #[arg(long, value_enum, conflicts_with = "mask")]
    task: Option<TaskKind>,
    /// Pose-error components to meet, a subset of x,y,z,rx,ry,rz (base axes),
    /// or six weights "wx,wy,wz,wrx,wry,wrz". --solver lm only.
    #[arg(long)]
    mask: Option<String>,
    /// Print the single-target result as JSON.
    #[arg(long)]
    json: bool,
}

impl IkArgs {
    /// Checks the solver settings, naming the option at fault.
    fn check(&self) -> Result<(), CliError> {
        if !(self.kappa > 0.0 && self.kappa <= 2.0) {
            return Err(format!(
                "--kappa must be in (0, 2] (the step q ← q + κ J⁺ e diverges beyond 2), got {}",
                self.kappa
            )
            .into());
        }
        check_positive("lambda", self.lambda, false)?;
        // A zero tolerance can only be met in exact arithmetic: the solver
        // would always run to its iteration limit and report failure.
        check_positive("pos-tol", self.pos_tol, false)?;
        check_positive("rot-tol", self.rot_tol, false)?;
        if let Some(out) = &self.out {
            check_out_file(out, "--out")?;
        }
        if self.task()? != Task::Pose && !matches!(self.solver, SolverKind::Lm) {
            return Err(
                "--task and --mask need --solver lm (the Newton-Raphson solvers \
                        meet the full pose)"
                    .into(),
            );
        }
        Ok(())
    }

    fn task(&self) -> Result<Task, CliError> {
        task::parse(self.task, self.mask.as_deref())
    }

    fn solver(&self) -> Solver {
        let tolerances = Tolerances {
            position: self.pos_tol,
            orientation: self.rot_tol,
        };
        match self.solver {
            SolverKind::Lm => {
                let mut lm = LevenbergMarquardt {
                    tolerances,
                    // Checked in `check`.
                    task: self.task().unwrap_or_default(),
                    ..LevenbergMarquardt::default()
                };
                if let Some(n) = self.max_iterations {
                    lm.max_iterations = n;
                }
                lm.into()
            }
            SolverKind::Nr | SolverKind::Dls => {
                let mut nr = NewtonRaphson {
                    orientation: match self.method {
                        Method::So3 => OrientationError::So3,
                        Method::Zyz => OrientationError::Zyz,
                    },
                    kappa: self.kappa,
                    tolerances,
                    joint_limits: JointLimits::Clamp,
                    ..NewtonRaphson::default()
                };
                if matches!(self.solver, SolverKind::Dls) {
                    nr.pseudo_inverse = PseudoInverse::DampedLeastSquares {
                        lambda: self.lambda,
                    };
                }
                // Small steps need more iterations: κ = 0.1 takes ~140 on the lecture example.
                nr.max_iterations =
                    self.max_iterations
                        .unwrap_or(if self.kappa < 0.5 { 5000 } else { 500 });
                nr.into()
            }
        }
    }
}

fn numbers(text: &str, what: &str) -> Result<Vec<f64>, CliError> {
    text.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let v: f64 = s
                .parse()
                .map_err(|_| format!("{what}: \"{s}\" is not a number"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("{what}: {s} is not finite").into())
            }
        })
        .collect()
}

/// Zero, moved inside the limits where zero is outside them.
fn default_seed<const N: usize>(robot: &impl Kinematics<N>) -> JointVector<N> {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    JointVector::from_fn(|i, _| {
        if lo[i] > 0.0 || hi[i] < 0.0 {
            0.5 * (lo[i] + hi[i])
        } else {
            0.0
        }
    })
}

#[derive(Serialize)]
struct Report<'a> {
    tip: &'a str,
    task: String,
    path_joints: usize,
    converged: bool,
    iterations: usize,
    restarts: usize,
    position_error: f64,
    orientation_error: f64,
    singular_iterations: usize,
    seed_clamped: bool,
    joints: Vec<(&'a str, f64)>,
    pose: [[f64; 4]; 4],
}

fn single<const N: usize, R: Kinematics<N>>(
    robot: &R,
    tip: &str,
    a: &IkArgs,
    target_text: &str,
) -> Result<(), CliError> {
    let t = numbers(target_text, "--target")?;
    if t.len() != 6 {
        return Err(format!(
            "--target needs 6 numbers \"x y z φ θ ψ\" (ZYZ in degrees), got {}",
            t.len()
        )
        .into());
    }
    let target = RigidTransform {
        rotation: so3::zyz_to_matrix(t[3].to_radians(), t[4].to_radians(), t[5].to_radians()),
        translation: Vector3::new(t[0], t[1], t[2]),
    };
    let seed = match &a.q0 {
        Some(text) => {
            let q = numbers(text, "--q0")?;
            if q.len() != N {
                return Err(format!("--q0 needs {N} joint values, got {}", q.len()).into());
            }
            JointVector::from_column_slice(&q)
        }
        None => default_seed(robot),
    };
    let started = std::time::Instant::now();
    let sol = a.solver().solve(robot, &target, &seed)?;
    let elapsed = started.elapsed();
    let names = robot.joint_names();
    let task = a.task()?;
    let report = Report {
        tip,
        task: task::describe(&task),
        path_joints: sol.path_joints,
        converged: sol.converged,
        iterations: sol.iterations,
        restarts: sol.restarts,
        position_error: sol.position_error,
        orientation_error: sol.orientation_error,
        singular_iterations: sol.singular_iterations,
        seed_clamped: sol.seed_clamped,
        joints: names.iter().copied().zip(sol.q.iter().copied()).collect(),
        pose: robot.fk(&sol.q).to_homogeneous(),
    };
    // Written in one piece; a closed stdout is an error to return, not a panic.
    let mut text = String::new();
    if a.json {
        text = serde_json::to_string_pretty(&report)? + "\n";
    } else {
        use std::fmt::Write as _;
        let _ = writeln!(
            text,
            "{} after {} iterations ({} restarts) in {:.1} µs",
            if sol.converged {
                "converged"
            } else {
                "NOT converged"
            },
            sol.iterations,
            sol.restarts,
            elapsed.as_secs_f64() * 1e6
        );
        let _ = writeln!(
            text,
            "tip link           {tip} ({} joints on its path)",
            sol.path_joints
        );
        let _ = writeln!(text, "task               {}", report.task);
        let _ = writeln!(text, "position error     {:.3e} m", sol.position_error);
        let label = match task {
            Task::PositionAxis(_) => "tool-axis error   ",
            _ => "orientation error ",
        };
        let _ = writeln!(text, "{label} {:.3e} rad", sol.orientation_error);
        if sol.singular_iterations > 0 {
            let _ = writeln!(
                text,
                "ZYZ singular steps {} (switched to the so(3) error there)",
                sol.singular_iterations
            );
        }
        if sol.seed_clamped {
            let _ = writeln!(
                text,
                "note: the seed was outside the joint limits and was moved inside"
            );
        }
        for (name, v) in &report.joints {
            let _ = writeln!(text, "  {name:<28} {v:>12.6}");
        }
    }
    std::io::stdout().write_all(text.as_bytes())?;
    if sol.converged {
        Ok(())
    } else if let Some(hint) = task::too_few_joints_hint(&task, sol.path_joints) {
        Err(format!("IK did not converge: {hint}").into())
    } else {
        Err("IK did not converge".into())
    }
}

/// One parsed CSV row: its line number, target and seed.
struct Row<const N: usize> {
    line: u64,
    target: RigidTransform,
    seed: JointVector<N>,
}

fn read_rows<const N: usize, R: Kinematics<N>>(
    robot: &R,
    path: &Path,
) -> Result<Vec<Row<N>>, CliError> {
    let file = path.display();
    let (mut reader, header) = super::args::read_csv_header(path)?;
    let cols: Vec<&str> = header.iter().collect();
    let pose_cols = ["x", "y", "z", "qw", "qx", "qy", "qz"];
    if cols.len() < 7 || cols[..7] != pose_cols {
        return Err(format!(
            "{file}: line 1: header must start with x,y,z,qw,qx,qy,qz, found {}",
            cols.join(",")
        )
        .into());
    }
    let names = robot.joint_names();
    let seed_cols = &cols[7..];
    if !seed_cols.is_empty() && seed_cols != names.as_slice() {
        return Err(format!(
            "{file}: line 1: seed columns must be the joints in order ({}), found {}",
            names.join(","),
            seed_cols.join(",")
        )
        .into());
    }
    let default = default_seed(robot);
    let mut rows = Vec::new();
    let mut normalised = Normalised::default();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line()).unwrap_or(0);
            format!("{file}: line {line}: {e}")
        })?;
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        let mut v = Vec::with_capacity(record.len());
        for (field, col) in record.iter().zip(&cols) {
            let x: f64 = field.parse().map_err(|_| {
                format!("{file}: line {line}: column {col}: \"{field}\" is not a number")
            })?;
            if !x.is_finite() {
                return Err(
                    format!("{file}: line {line}: column {col}: {field} is not finite").into(),
                );
            }
            v.push(x);
        }
        let quat = Quaternion::new(v[3], v[4], v[5], v[6]);
        let off = (quat.norm() - 1.0).abs();
        if off.is_nan() || off > QUATERNION_NORM_TOLERANCE {
            return Err(format!(
                "{file}: line {line}: quaternion (qw,qx,qy,qz) has norm {}, more than \
                 {QUATERNION_NORM_TOLERANCE:e} from 1; write a unit quaternion",
                quat.norm()
            )
            .into());
        }
        if off > 0.0 {
            normalised.count += 1;
            if off > normalised.worst.0 {
                normalised.worst = (off, line);
            }
        }
        let rotation = UnitQuaternion::from_quaternion(quat)
            .to_rotation_matrix()
            .into_inner();
        let seed = if seed_cols.is_empty() {
            default
        } else {
            JointVector::from_column_slice(&v[7..])
        };
        rows.push(Row {
            line,
            target: RigidTransform {
                rotation,
                translation: Vector3::new(v[0], v[1], v[2]),
            },
            seed,
        });
    }
    if normalised.count > 0 {
        let _ = writeln!(
            std::io::stderr(),
            "warning: {file}: {} of {} quaternions were not of unit norm (within {:e}; \
             largest deviation {:.2e}, line {}) and were normalised",
            normalised.count,
            rows.len(),
            QUATERNION_NORM_TOLERANCE,
            normalised.worst.0,
            normalised.worst.1
        );
    }
    Ok(rows)
}

/// How far from 1 a batch quaternion's norm may be: it is then normalised
/// (tf tools print 4 digits: `0.7071,0,0.7071,0` has norm 0.99999); beyond,
/// the row is refused.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

/// The quaternions of a batch that were normalised.
#[derive(Default)]
struct Normalised {
    count: usize,
    /// The largest `|‖q‖ − 1|` and its line.
    worst: (f64, u64),
}

/// How many failed lines a batch lists before it summarises.
const LISTED_FAILURES: usize = 10;

fn batch<const N: usize, R: Kinematics<N> + Sync>(
    robot: &R,
    a: &IkArgs,
    input: &Path,
    out: &Path,
) -> Result<(), CliError> {
    let rows = read_rows(robot, input)?;
    let solver = a.solver();
    let started = std::time::Instant::now();
    let results: Vec<Result<IkSolution<N>, String>> = rows
        .par_iter()
        .map(|r| {
            solver
                .solve(robot, &r.target, &r.seed)
                .map_err(|e| format!("{}: line {}: {e}", input.display(), r.line))
        })
        .collect();
    let elapsed = started.elapsed();
    write_csv_atomically(out, |w| {
        let mut header = vec!["converged", "iterations", "pos_err", "rot_err"];
        header.extend(robot.joint_names());
        w.write_record(&header)?;
        for res in &results {
            let sol = res.as_ref().map_err(|e| e.clone())?;
            let mut rec = vec![
                sol.converged.to_string(),
                sol.iterations.to_string(),
                format!("{:e}", sol.position_error),
                format!("{:e}", sol.orientation_error),
            ];
            rec.extend(sol.q.iter().map(|v| v.to_string()));
            w.write_record(&rec)?;
        }
        Ok(())
    })?;
    let failed: Vec<u64> = rows
        .iter()
        .zip(&results)
        .filter(|(_, r)| matches!(r, Ok(s) if !s.converged))
        .map(|(row, _)| row.line)
        .collect();
    let mut err = std::io::stderr().lock();
    let listed: Vec<String> = failed
        .iter()
        .take(LISTED_FAILURES)
        .map(|l| l.to_string())
        .collect();
    let lines = match failed.len() {
        0 => String::new(),
        n if n <= LISTED_FAILURES => format!(" (lines {})", listed.join(", ")),
        n => format!(
            " (lines {} and {} more; the converged column of {} marks every one)",
            listed.join(", "),
            n - LISTED_FAILURES,
            out.display()
        ),
    };
    writeln!(
        err,
        "{} targets in {:.3} s: {} converged, {} did not{lines}",
        rows.len(),
        elapsed.as_secs_f64(),
        rows.len() - failed.len(),
        failed.len(),
    )?;
    writeln!(err, "wrote {}", out.display())?;
    let path_joints = results
        .iter()
        .find_map(|r| r.as_ref().ok().map(|s| s.path_joints));
    let hint = path_joints
        .filter(|_| !failed.is_empty())
        .and_then(|n| a.task().ok().and_then(|t| task::too_few_joints_hint(&t, n)));
    if let Some(hint) = hint {
        writeln!(err, "hint: {hint}")?;
    }
    Ok(())
}

fn with_robot<const N: usize, R: Kinematics<N> + Sync>(
    robot: &R,
    tip: &str,
    a: &IkArgs,
) -> Result<(), CliError> {
    match (&a.target, &a.targets, &a.out) {
        (Some(t), None, _) => single(robot, tip, a, t),
        (None, Some(input), Some(out)) => batch(robot, a, input, out),
        _ => Err("give --target \"x y z φ θ ψ\", or --targets IN.csv --out OUT.csv".into()),
    }
}

pub fn run(a: IkArgs) -> Result<(), CliError> {
    a.check()?;
    let model = load_model(a.robot.as_deref(), a.urdf.as_deref())?;
    // The tip: named, or the single leaf; several leaves and none named is an
    // error listing them, as in every command.
    let default_tip = a
        .robot
        .as_deref()
        .and_then(|r| super::robot::default_tip(a.urdf.as_deref(), r));
    let tip = model.tip(a.tip.as_deref().or(default_tip))?.link.clone();
    // A bundled robot with its generated tip runs on its generated code.
    let generated = |tips: &[&str]| tips.first() == Some(&tip.as_str());
    match a.robot.as_deref() {
        Some("ur5e") if generated(&ur5e::TIP_LINKS) => return with_robot(&Ur5e, &tip, &a),
        Some("panda") if generated(&panda::TIP_LINKS) => return with_robot(&Panda, &tip, &a),
        Some("planar2r") if generated(&planar2r::TIP_LINKS) => {
            return with_robot(&Planar2r, &tip, &a);
        }
        Some("awkward") if generated(&awkward::TIP_LINKS) => {
            return with_robot(&Awkward, &tip, &a);
        }
        Some("hobby5") if generated(&hobby5::TIP_LINKS) => return with_robot(&Hobby5, &tip, &a),
        _ => {}
    }
    macro_rules! generic {
        ($($n:literal)*) => {
            match model.dof() {
                $($n => with_robot(&GenericRobot::<$n>::new(model, Some(&tip))?, &tip, &a),)*
                n => Err(format!("{}: robot has {n} DoF; symdyn ik handles 1 to 16", model.source).into()),
            }
        };
    }
    generic!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
}
