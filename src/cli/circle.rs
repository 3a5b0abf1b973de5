//! `symdyn circle`: the lecture's practice task 3 end to end.
//!
//! IK plans the circle (warm-started Levenberg-Marquardt at every 1 ms
//! sample, `q̇ = J⁺ẋ` plus null-space joint-limit avoidance on a redundant
//! arm, and its exact derivative for feed-forward; a circle that cannot be
//! drawn is replaced by the nearest that can, with the reason), the generated
//! dynamics simulate the arm, the chosen controller tracks the joint path,
//! and the run is summarised in a table, a CSV file and plots.
//!
//! [`run_robot`] reads top to bottom: check the arguments ([`Task`]), plan
//! the joint path by IK ([`Plan`]), simulate the closed loop ([`Run`]),
//! measure both ([`Metrics`]), and report ([`report`]).

use std::f64::consts::PI;
use std::io::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use nalgebra::{Matrix3, Vector3};
use symdyn::generated::{Hobby5, Panda, Ur5e, Ur5eF32};
use symdyn::runtime::control::{Reference, ScaledGravity};
use symdyn::runtime::identify::model_with_payload_at;
use symdyn::runtime::ik;
use symdyn::runtime::reach::{self, Adjusted, NotPlanned, Search, Undrawable, limit_margin};
use symdyn::runtime::simulate::{Sample, SimConfig, SimError, Simulator, State};
use symdyn::runtime::trajectory::{
    CartesianPath, Circle, JointPath, PathError, PathOptions, Plane,
};
use symdyn::runtime::{Dynamics, GenericRobot, JointVector, Kinematics, so3};

use super::CliError;
use super::args::{IntegratorArg, check_positive, create_out_dir, num, sample_count};
use super::controller::{self, ControllerGains, ControllerKind, NoF32, Tuning};
use super::progress::Progress;
use super::robot::{RobotInfo, Selected, joint_vector, select};
use super::task::{self as task_arg, TaskKind};

mod report;
mod view;

/// The drawing plane.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlaneArg {
    /// Normal to the held tool axis (for ZYZ (0°, 90°, 0°): x = const, the y-z plane).
    Tool,
    /// The base y-z plane.
    Yz,
    /// The base z-x plane.
    Zx,
    /// The base x-y plane (horizontal).
    Xy,
}

/// The controller's scalar.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarArg {
    /// Double precision, the controller on the generated UR5e.
    F64,
    /// Single precision: the controller and its model (the UR5e emitted in
    /// f32) in f32, the plant in f64.
    F32,
}

#[derive(Args, Debug)]
pub struct CircleArgs {
    /// Bundled robot with generated dynamics: ur5e, panda or hobby5.
    #[arg(long, default_value = "ur5e", conflicts_with = "urdf")]
    robot: String,
    /// A URDF file instead (6 or 7 moving joints; generic dynamics, slower).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Tip link (default: the robot's single leaf; a bundled robot with another
    /// tip than its generated one runs on generic dynamics).
    #[arg(long)]
    tip: Option<String>,
    /// Controller.
    #[arg(long, value_enum, default_value_t = ControllerKind::Ct)]
    controller: ControllerKind,
    /// The controller's scalar: f64, or f32 (the controller and its model,
    /// the UR5e emitted in f32, run in single precision; the state is
    /// rounded to f32 at its input and the torque widened at its output;
    /// the plant stays f64). f32 needs the bundled ur5e.
    #[arg(long, value_enum, default_value_t = ScalarArg::F64)]
    controller_scalar: ScalarArg,
    /// Duration of the lap, s.
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    period: f64,
    /// Drawing plane.
    #[arg(long, value_enum, default_value_t = PlaneArg::Tool)]
    plane: PlaneArg,
    /// Circle centre in the base frame, m.
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true,
          default_values_t = [0.4, 0.0, 0.4])]
    center: Vec<f64>,
    /// Circle radius, m.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    radius: f64,
    /// Held tool orientation, ZYZ Euler angles in degrees.
    #[arg(long, num_args = 3, value_names = ["PHI", "THETA", "PSI"], allow_negative_numbers = true,
          default_values_t = [0.0, 90.0, 0.0])]
    zyz: Vec<f64>,
    /// IK seed for the first circle point, one value per joint (rad).
    /// Default: the lecture's q⁽⁰⁾ = [0, π/6, −2π/3, 0, −π/2, 0] on the UR5e,
    /// the "ready" pose on the Panda, mid-range otherwise.
    #[arg(long, num_args = 1.., allow_negative_numbers = true)]
    seed: Option<Vec<f64>>,
    /// Controller natural frequency ω, rad/s (Kp = ω², Kd = 2ζω for ct;
    /// scaled by the diagonal of M(q) for pd and pid).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    omega: f64,
    /// Controller damping ratio ζ.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    zeta: f64,
    /// Unmodelled payload on the plant's tool frame origin, kg (model mismatch).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    payload: f64,
    /// The controller's gravity model is this factor times the true gravity.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    gravity_scale: f64,
    /// Simulation and sample step, s.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    dt: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    integrator: IntegratorArg,
    /// Do not clamp torques to the URDF effort limits.
    #[arg(long)]
    no_torque_limits: bool,
    /// Keep simulating this long after the lap ends, s (holding the end point).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    settle: f64,
    /// Output directory for circle.csv and the plots.
    #[arg(long, default_value = "out/circle")]
    out: PathBuf,
    /// Write the CSV only.
    #[arg(long)]
    no_plots: bool,
    /// What of the circle's pose the tip follows: pose (default), position,
    /// or axis (position + the tool z axis, free about it).
    #[arg(long, value_enum, conflicts_with = "mask")]
    task: Option<TaskKind>,
    /// Pose-error components to follow, a subset of x,y,z,rx,ry,rz (base
    /// axes), or six weights.
    #[arg(long)]
    mask: Option<String>,
    /// Joint-limit avoidance gain k of a redundant arm's null-space motion
    /// (q̇ = J⁺ẋ + (I − J⁺J) q̇₀, q̇₀ = −k ṡ ∇H); 0 for the minimum-norm path.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    null_space_gain: f64,
    /// Fail when the circle cannot be drawn, instead of drawing the nearest
    /// one that can.
    #[arg(long)]
    exact: bool,
}

pub fn run(a: CircleArgs) -> Result<(), CliError> {
    let selected = select(&a.robot, a.urdf.as_deref(), a.tip.as_deref())?;
    let f32_model = matches!(selected, Selected::Ur5e(_));
    if a.controller_scalar == ScalarArg::F32 && !f32_model {
        return Err(
            "--controller-scalar f32 needs a model emitted in f32; the bundled ur5e \
                    (with its generated tip) has one, other robots run the controller in f64"
                .into(),
        );
    }
    let none = None::<&NoF32>;
    match selected {
        Selected::Ur5e(i) => run_robot(&Ur5e, Some(&Ur5eF32), &i, &a),
        Selected::Panda(i) => run_robot(&Panda, none, &i, &a),
        Selected::Hobby5(i) => run_robot(&Hobby5, none, &i, &a),
        Selected::Generic6(r, i) => run_robot(r.as_ref(), none, &i, &a),
        Selected::Generic7(r, i) => run_robot(r.as_ref(), none, &i, &a),
    }
}

/// Plan, simulate, measure, report. `model32` is the robot in `f32`, for
/// `--controller-scalar f32`.
fn run_robot<const N: usize, R, M32>(
    robot: &R,
    model32: Option<&M32>,
    info: &RobotInfo<N>,
    a: &CircleArgs,
) -> Result<(), CliError>
where
    R: Dynamics<N> + Clone + Sync,
    M32: Dynamics<N, f32> + Clone,
{
    let mut task = Task::from_args(a, info)?;
    let plan = plan(robot, &mut task, a, &info.name)?;
    let model32 = model32.filter(|_| a.controller_scalar == ScalarArg::F32);
    let run = simulate(robot, model32, info, a, &task, &plan.path)?;
    if let Some(e) = &run.failure {
        return Err(report::failed_run(&a.out, &run.rows, e));
    }
    let metrics = Metrics::measure(robot, &task, &plan.path, &run.rows);
    let mut written = report::write_files(a, &task.circle, &run.rows, &info.name, &metrics)?;
    if !a.no_plots {
        written.extend(view::write(a, &task.circle, &run.rows, &info.name)?);
    }
    // A closed stdout (`symdyn circle | head`) is an error to return, not a panic.
    let text = report::summary(a, info, &task, &plan, &run, &metrics, &written);
    std::io::stdout().write_all(text.as_bytes())?;
    Ok(())
}

// ---------------------------------------------------------------------------
// Arguments.

/// The fewest `--dt` steps per lap: fewer draw a polygon, not a circle.
const MIN_LAP_SAMPLES: usize = 20;

/// The checked drawing task.
struct Task<const N: usize> {
    /// The timed circle to draw.
    circle: Circle,
    /// The drawing plane, in words.
    plane: &'static str,
    /// IK seed for the first circle point.
    seed: JointVector<N>,
    /// What of the pose the tip follows.
    kind: ik::Task,
    /// When the requested circle could not be drawn: why, and how far the
    /// drawn one is from it (m).
    moved: Option<(String, f64)>,
}

impl<const N: usize> Task<N> {
    /// Checks the numeric arguments and builds the circle.
    fn from_args(a: &CircleArgs, info: &RobotInfo<N>) -> Result<Self, CliError> {
        check_positive("period", a.period, false)?;
        check_positive("radius", a.radius, false)?;
        check_positive("dt", a.dt, false)?;
        check_positive("omega", a.omega, false)?;
        check_positive("zeta", a.zeta, false)?;
        check_positive("payload", a.payload, true)?;
        check_positive("settle", a.settle, true)?;
        check_positive("null-space-gain", a.null_space_gain, true)?;
        let kind = task_arg::parse(a.task, a.mask.as_deref())?;
        if !a.gravity_scale.is_finite() {
            return Err("--gravity-scale must be finite".into());
        }
        if a.center.iter().chain(a.zyz.iter()).any(|v| !v.is_finite()) {
            return Err("--center and --zyz must be finite".into());
        }
        // Sample counts before anything is allocated: a lap that draws a
        // circle, and no more samples than the limit.
        let (period, settle) = (num(a.period), num(a.settle));
        let lap = sample_count(a.period, a.dt, &format!("--period {period} s"), "--period")?;
        if lap < MIN_LAP_SAMPLES + 1 {
            return Err(format!(
                "--period {period} s at --dt {} s is a lap of {lap} samples, which draws no \
                 circle; a lap needs at least {MIN_LAP_SAMPLES} steps (--period ≥ \
                 {MIN_LAP_SAMPLES} × --dt)",
                num(a.dt)
            )
            .into());
        }
        sample_count(
            a.period + a.settle,
            a.dt,
            &format!("--period {period} s + --settle {settle} s"),
            "--period or --settle",
        )?;
        create_out_dir(&a.out, "circle.csv and the plots")?;
        let seed = match &a.seed {
            Some(v) => joint_vector::<N>(v, "--seed")?,
            None => info.seed,
        };
        let (plane, plane_desc) = plane_of(a.plane);
        let d2r = PI / 180.0;
        let rotation = so3::zyz_to_matrix(a.zyz[0] * d2r, a.zyz[1] * d2r, a.zyz[2] * d2r);
        let circle = Circle::new(
            Vector3::new(a.center[0], a.center[1], a.center[2]),
            a.radius,
            rotation,
            plane,
            a.period,
        );
        Ok(Self {
            circle,
            plane: plane_desc,
            seed,
            kind,
            moved: None,
        })
    }
}

fn plane_of(p: PlaneArg) -> (Plane, &'static str) {
    match p {
        PlaneArg::Tool => (Plane::NormalToTool, "normal to the tool axis"),
        PlaneArg::Yz => (Plane::Yz, "base y-z"),
        PlaneArg::Zx => (Plane::Zx, "base z-x"),
        PlaneArg::Xy => (Plane::Xy, "base x-y"),
    }
}

// ---------------------------------------------------------------------------
// Plan: the joint path by IK.

/// The joint path along the circle.
struct Plan<const N: usize> {
    path: JointPath<N>,
    /// Wall-clock time of the IK.
    time: Duration,
}

/// Solves IK at every `dt` sample of the circle. A circle that cannot be
/// drawn (IK fails along it, or it passes within the search's margin of a
/// joint limit) is replaced by the nearest one that can, unless `--exact`
/// ([`reach::plan_circle`]); this words what it did.
fn plan<const N: usize, R>(
    robot: &R,
    task: &mut Task<N>,
    a: &CircleArgs,
    name: &str,
) -> Result<Plan<N>, CliError>
where
    R: Kinematics<N> + Sync + ?Sized,
{
    let started = Instant::now();
    let opts = PathOptions {
        dt: a.dt,
        task: task.kind,
        null_space_gain: a.null_space_gain,
        ..PathOptions::default()
    };
    let search = Search::default();
    let names = robot.joint_names();
    let planned = reach::plan_circle(
        robot,
        &task.circle,
        &task.seed,
        &opts,
        (!a.exact).then_some(&search),
    );
    let nothing_near = format!(
        "no circle with the same radius, plane and orientation and its centre within \
         {} m of it can be drawn (keeping {} rad from every joint limit)",
        search.max_offset, search.min_margin
    );
    match planned {
        Ok(planned) => {
            match &planned.adjusted {
                None => {}
                Some(Adjusted::Moved { why, offset }) => {
                    task.moved = Some((undrawable(why, &names, &search), *offset));
                }
                // Drawable, only close to a limit, and nothing nearby is better.
                Some(Adjusted::KeptNearLimit { why }) => eprintln!(
                    "warning: {name}: the circle {}, and {nothing_near}; drawing it",
                    undrawable(why, &names, &search)
                ),
            }
            task.circle = planned.circle;
            Ok(Plan {
                path: planned.path,
                time: started.elapsed(),
            })
        }
        Err(NotPlanned { error, why: None }) => Err(format!(
            "IK along the circle failed for {name}: {error}\nhint: {}",
            path_hint(&error, a, &opts)
        )
        .into()),
        Err(NotPlanned {
            error,
            why: Some(why),
        }) => Err(format!(
            "IK along the circle failed for {name}: {error}; {name} cannot draw this circle: \
             {}, and {nothing_near}\nhint: {}",
            undrawable(&why, &names, &search),
            path_hint(&error, a, &opts)
        )
        .into()),
    }
}

/// Why the circle cannot be drawn, in one clause (after "the circle" or
/// "cannot draw this circle:").
fn undrawable(why: &Undrawable, names: &[&str], search: &Search) -> String {
    let at = |t: f64, p: &Vector3<f64>| {
        format!(
            "the point ({:.3}, {:.3}, {:.3}) m at t = {t:.3} s",
            p.x, p.y, p.z
        )
    };
    match why {
        Undrawable::NearLimit { margin, joint, t } => format!(
            "its path passes {margin:.3} rad from the limit of {} at t = {t:.3} s, within \
             the {} rad a drawable circle keeps",
            names[*joint], search.min_margin
        ),
        Undrawable::BranchJump { t, joint, step } => format!(
            "its IK path jumps between IK branches at t = {t:.3} s ({} moves {step:.3} rad \
             in one sample): no continuous path within the joint limits follows it",
            names[*joint]
        ),
        Undrawable::Singular { t } => {
            format!("its path meets a singularity of the arm at t = {t:.3} s")
        }
        Undrawable::OtherBranch { t, point } => format!(
            "no continuous IK path within the joint limits reaches {} (a solution there \
             exists only on another IK branch)",
            at(*t, point)
        ),
        Undrawable::OutOfReach {
            t,
            point,
            attempts,
            position_error,
            orientation_error,
            at_limit,
        } => {
            let limits = if at_limit.is_empty() {
                String::new()
            } else {
                let pinned: Vec<&str> = at_limit.iter().map(|&i| names[i]).collect();
                format!(", with {} at a limit", pinned.join(", "))
            };
            format!(
                "{} is out of reach within the joint limits (the best of {attempts} IK attempts \
                 stays {position_error:.1e} m and {orientation_error:.1e} rad away{limits})",
                at(*t, point)
            )
        }
        Undrawable::Ik(e) => e.to_string(),
        Undrawable::Path(e) => e.to_string(),
    }
}

/// What to change when the path fails, naming the options that cause it.
fn path_hint(e: &PathError, a: &CircleArgs, opts: &PathOptions) -> String {
    const PLACE: &str = "--center/--radius/--zyz/--plane";
    match e {
        PathError::Discontinuous { step, .. } => format!(
            "the joints move {step:.4} rad in one --dt sample ({:.0} rad/s), more than the \
             {} rad a sample may move: the circle is too fast for the step; lengthen --period \
             (now {} s) or shorten --dt (now {} s). If it jumps at low speed, the path meets a \
             singularity: move it ({PLACE})",
            step / a.dt,
            opts.max_joint_step,
            a.period,
            a.dt
        ),
        PathError::NotConverged { t, .. } if *t == 0.0 => format!(
            "the circle's first point is not reachable from the seed within the joint limits; \
             try another {PLACE}, or another --seed"
        ),
        PathError::NotConverged { .. } => format!(
            "the path leaves the reachable workspace or the joint limits part-way; try another \
             {PLACE}, or --seed for another IK branch"
        ),
        PathError::Singular { .. } => {
            format!("the path passes through a singularity of the arm; move it ({PLACE})")
        }
        _ => format!(
            "the path must stay reachable, inside the joint limits and away from \
             singularities; try another {PLACE} or --seed"
        ),
    }
}

// ---------------------------------------------------------------------------
// Simulate: the closed loop tracking the joint path.

/// One simulated sample, as written to circle.csv.
struct Row<const N: usize> {
    t: f64,
    q: JointVector<N>,
    qd: JointVector<N>,
    tau: JointVector<N>,
    /// Tip position.
    p: Vector3<f64>,
    /// The circle point at `t` (the end point during the settling time).
    p_ref: Vector3<f64>,
    orientation_error: f64,
    /// `|q_d − q|∞`.
    joint_error: f64,
    /// Per joint: the torque limit cut the command.
    saturated: [bool; N],
}

impl<const N: usize> Row<N> {
    /// The row for sample `s` of the lap along `circle`/`path`.
    fn record<R>(
        robot: &R,
        circle: &Circle,
        kind: ik::Task,
        path: &JointPath<N>,
        s: &Sample<N>,
    ) -> Self
    where
        R: Kinematics<N> + ?Sized,
    {
        let pose = robot.fk(&s.q);
        let target = circle.sample(s.t.min(circle.period));
        let (_, eo) = kind.errors(&pose, &target.pose());
        Self {
            t: s.t,
            q: s.q,
            qd: s.qd,
            tau: s.tau,
            p: pose.translation,
            p_ref: target.position,
            orientation_error: eo,
            joint_error: (path.at(s.t).q - s.q).amax(),
            saturated: std::array::from_fn(|i| s.tau[i] != s.tau_command[i]),
        }
    }
}

/// The simulated lap (and settling time).
struct Run<const N: usize> {
    /// Every sample, up to a failure if there was one.
    rows: Vec<Row<N>>,
    /// Wall-clock time of the simulation.
    time: Duration,
    /// Whether torques were clamped to the effort limits.
    torque_limited: bool,
    /// Why the simulation stopped early.
    failure: Option<SimError>,
}

/// The PID integral gain of `circle`, in units of `M_ii ω³`.
const PID_KI: f64 = 0.25;

/// Simulates the plant (with the payload) under the chosen controller (with
/// the scaled gravity model) from rest at the first path point; with
/// `model32`, the controller runs in `f32` on it (gains tuned in `f64` on
/// the `f64` model and rounded).
fn simulate<const N: usize, R, M32>(
    robot: &R,
    model32: Option<&M32>,
    info: &RobotInfo<N>,
    a: &CircleArgs,
    task: &Task<N>,
    path: &JointPath<N>,
) -> Result<Run<N>, CliError>
where
    R: Dynamics<N> + Clone,
    M32: Dynamics<N, f32> + Clone,
{
    let circle = &task.circle;
    // The payload enters the plant through its inertial parameters (the
    // parametric path: `identify::with_payload_at` on the tip link), so the
    // plant is the generic runtime over the modified model.
    let with_payload = if a.payload != 0.0 {
        let heavier = model_with_payload_at(
            &info.model,
            &info.tip,
            a.payload,
            Vector3::zeros(),
            Matrix3::zeros(),
        )?;
        Some(GenericRobot::<N>::new(heavier, Some(&info.tip))?)
    } else {
        None
    };
    let plant: &dyn Dynamics<N> = match &with_payload {
        Some(p) => p,
        None => robot,
    };
    let model = ScaledGravity::new(robot.clone(), a.gravity_scale);
    let q0 = path.q[0];
    let tuning = Tuning {
        omega: a.omega,
        zeta: a.zeta,
        ki: PID_KI,
    };
    let gains = ControllerGains::at_pose(&model, &q0, &info.effort, tuning);
    let model32 = model32.map(|m| ScaledGravity::new(m.clone(), a.gravity_scale));
    let mut controller = match &model32 {
        None => controller::build(a.controller, &model, path, &gains),
        Some(m) => controller::build_f32(a.controller, m, path, &gains),
    };
    let limits = (!a.no_torque_limits).then_some(info.effort);
    let config = SimConfig {
        dt: a.dt,
        integrator: a.integrator.into(),
        torque_limit: limits,
        ..SimConfig::default()
    };
    let sim = Simulator::new(plant, config)?;
    let duration = a.period + a.settle;
    let steps = sim.steps(duration);
    let mut rows: Vec<Row<N>> = Vec::with_capacity(steps + 1);
    let mut progress = Progress::new("simulating", steps + 1);
    let started = Instant::now();
    let result = sim.run(State::at_rest(q0), duration, controller.as_mut(), |s| {
        rows.push(Row::record(robot, circle, task.kind, path, s));
        progress.update(rows.len());
    });
    progress.finish();
    Ok(Run {
        rows,
        time: started.elapsed(),
        torque_limited: limits.is_some(),
        failure: result.err(),
    })
}

// ---------------------------------------------------------------------------
// Measure: how well the path and the closed loop follow the circle.

/// Accuracy of the IK path against the circle.
struct PathQuality {
    /// Position deviation from the timed circle point: max and RMS, m.
    deviation_max: f64,
    deviation_rms: f64,
    /// Largest distance from the circle curve, m.
    curve_distance_max: f64,
    /// Largest orientation error, rad.
    orientation_max: f64,
    /// Largest joint step between samples, rad.
    joint_step_max: f64,
    /// IK iterations at the first sample (cold start).
    first_iterations: usize,
    /// IK iterations at the warm-started samples: max and mean.
    warm_iterations_max: usize,
    warm_iterations_mean: f64,
}

impl PathQuality {
    fn measure<const N: usize, R>(
        robot: &R,
        circle: &Circle,
        kind: ik::Task,
        path: &JointPath<N>,
    ) -> Self
    where
        R: Kinematics<N> + ?Sized,
    {
        let (mut dev_max, mut dev_sq, mut geo_max, mut ori_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (k, q) in path.q.iter().enumerate() {
            let target = circle.sample(path.time(k));
            let pose = robot.fk(q);
            let (ep, eo) = kind.errors(&pose, &target.pose());
            dev_max = dev_max.max(ep);
            dev_sq += ep * ep;
            geo_max = geo_max.max(circle.distance(&pose.translation));
            ori_max = ori_max.max(eo);
        }
        let warm = &path.iterations[1..];
        Self {
            deviation_max: dev_max,
            deviation_rms: (dev_sq / path.len() as f64).sqrt(),
            curve_distance_max: geo_max,
            orientation_max: ori_max,
            joint_step_max: path.max_joint_step(),
            first_iterations: path.iterations[0],
            warm_iterations_max: warm.iter().copied().max().unwrap_or(0),
            warm_iterations_mean: warm.iter().sum::<usize>() as f64 / warm.len().max(1) as f64,
        }
    }
}

/// Closed-loop tracking over the simulated samples.
struct Tracking<const N: usize> {
    /// Tip position error `|p − p_ref|`: max and RMS, m.
    max: f64,
    rms: f64,
    /// Largest orientation error, rad.
    orientation_max: f64,
    /// Largest joint error `|q − q_d|∞`, rad.
    joint_max: f64,
    /// Peak `|τ|` per joint, N·m.
    peak_torque: JointVector<N>,
    /// Samples with the torque limit active, per joint.
    saturated: [usize; N],
}

impl<const N: usize> Tracking<N> {
    fn measure(rows: &[Row<N>]) -> Self {
        let errs: Vec<f64> = rows.iter().map(|r| (r.p - r.p_ref).norm()).collect();
        Self {
            max: errs.iter().copied().fold(0.0, f64::max),
            rms: (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt(),
            orientation_max: rows.iter().map(|r| r.orientation_error).fold(0.0, f64::max),
            joint_max: rows.iter().map(|r| r.joint_error).fold(0.0, f64::max),
            peak_torque: rows.iter().fold(JointVector::zeros(), |m, r| {
                m.zip_map(&r.tau, |a, b| a.max(b.abs()))
            }),
            saturated: std::array::from_fn(|i| rows.iter().filter(|r| r.saturated[i]).count()),
        }
    }
}

/// The closest approach to a joint limit: margin (rad or m), joint name, time.
struct Margin {
    margin: f64,
    joint: String,
    t: f64,
}

/// The measurements the report shows.
struct Metrics<const N: usize> {
    path: PathQuality,
    tracking: Tracking<N>,
    /// Of the planned path and of the simulated motion.
    path_margin: Margin,
    sim_margin: Margin,
}

impl<const N: usize> Metrics<N> {
    fn measure<R>(robot: &R, task: &Task<N>, path: &JointPath<N>, rows: &[Row<N>]) -> Self
    where
        R: Kinematics<N> + ?Sized,
    {
        let (lower, upper) = (robot.q_min(), robot.q_max());
        let names = robot.joint_names();
        let on_path = limit_margin(&path.q, &lower, &upper);
        let path_margin = Margin {
            margin: on_path.margin,
            joint: names[on_path.joint].to_string(),
            t: path.time(on_path.sample),
        };
        let simulated = limit_margin(rows.iter().map(|r| &r.q), &lower, &upper);
        Self {
            path: PathQuality::measure(robot, &task.circle, task.kind, path),
            tracking: Tracking::measure(rows),
            path_margin,
            sim_margin: Margin {
                margin: simulated.margin,
                joint: names[simulated.joint].to_string(),
                t: rows.get(simulated.sample).map_or(0.0, |r| r.t),
            },
        }
    }
}
