//! `symdyn circle`: the lecture's practice task 3 end to end.
//!
//! IK plans the circle (warm-started Levenberg-Marquardt at every 1 ms
//! sample, `q̇ = J⁺ẋ`, `q̈ = J⁺(ẍ − J̇q̇)` for feed-forward), the generated
//! dynamics simulate the arm, the chosen controller tracks the joint path,
//! and the run is summarised in a table, a CSV file and plots.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, ValueEnum};
use nalgebra::Vector3;
use plotters::style::RGBColor;
use symdyn::generated::{Panda, Ur5e};
use symdyn::runtime::control::{Reference, ScaledGravity, WithPayload};
use symdyn::runtime::simulate::{Integrator, SimConfig, Simulator, State};
use symdyn::runtime::trajectory::{
    CartesianPath, Circle, PathOptions, Plane, pose_error, solve_path,
};
use symdyn::runtime::{Dynamics, JointVector, so3};

use super::CliError;
use super::args::{IntegratorArg, check_positive};
use super::controller::{self, ControllerGains, ControllerKind, Tuning};
use super::plot::{LinePlot, PALETTE, Series};
use super::progress::Progress;
use super::robot::{RobotInfo, Selected, joint_vector, select};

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

#[derive(Args, Debug)]
pub struct CircleArgs {
    /// Bundled robot with generated dynamics: ur5e or panda.
    #[arg(long, default_value = "ur5e", conflicts_with = "urdf")]
    robot: String,
    /// A URDF file instead (6 or 7 moving joints; generic dynamics, slower).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Tip link of the URDF (default: its single leaf).
    #[arg(long, requires = "urdf")]
    tip: Option<String>,
    /// Controller.
    #[arg(long, value_enum, default_value_t = ControllerKind::Ct)]
    controller: ControllerKind,
    /// Duration of the lap, s.
    #[arg(long, default_value_t = 4.0)]
    period: f64,
    /// Drawing plane.
    #[arg(long, value_enum, default_value_t = PlaneArg::Tool)]
    plane: PlaneArg,
    /// Circle centre in the base frame, m.
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true,
          default_values_t = [0.4, 0.0, 0.4])]
    center: Vec<f64>,
    /// Circle radius, m.
    #[arg(long, default_value_t = 0.1)]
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
    #[arg(long, default_value_t = 20.0)]
    omega: f64,
    /// Controller damping ratio ζ.
    #[arg(long, default_value_t = 1.0)]
    zeta: f64,
    /// Unmodelled payload on the plant's tool frame origin, kg (model mismatch).
    #[arg(long, default_value_t = 0.0)]
    payload: f64,
    /// The controller's gravity model is this factor times the true gravity.
    #[arg(long, default_value_t = 1.0)]
    gravity_scale: f64,
    /// Simulation and sample step, s.
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    integrator: IntegratorArg,
    /// Do not clamp torques to the URDF effort limits.
    #[arg(long)]
    no_torque_limits: bool,
    /// Keep simulating this long after the lap ends, s (holding the end point).
    #[arg(long, default_value_t = 0.0)]
    settle: f64,
    /// Output directory for circle.csv and the plots.
    #[arg(long, default_value = "out/circle")]
    out: PathBuf,
    /// Write the CSV only.
    #[arg(long)]
    no_plots: bool,
}

/// One row of circle.csv.
struct Row<const N: usize> {
    t: f64,
    q: JointVector<N>,
    qd: JointVector<N>,
    tau: JointVector<N>,
    p: Vector3<f64>,
    p_ref: Vector3<f64>,
    orientation_error: f64,
    joint_error: f64,
    saturated: [bool; N],
}

pub fn run(a: CircleArgs) -> Result<(), CliError> {
    match select(&a.robot, a.urdf.as_deref(), a.tip.as_deref())? {
        Selected::Ur5e(i) => run_robot(&Ur5e, &i, &a),
        Selected::Panda(i) => run_robot(&Panda, &i, &a),
        Selected::Generic6(r, i) => run_robot(r.as_ref(), &i, &a),
        Selected::Generic7(r, i) => run_robot(r.as_ref(), &i, &a),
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

fn axis_name(v: &Vector3<f64>) -> String {
    for (name, axis) in [
        ("x", Vector3::x()),
        ("y", Vector3::y()),
        ("z", Vector3::z()),
    ] {
        if (v - axis).norm() < 1e-12 {
            return format!("+{name}");
        }
        if (v + axis).norm() < 1e-12 {
            return format!("-{name}");
        }
    }
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

fn run_robot<const N: usize, R>(
    robot: &R,
    info: &RobotInfo<N>,
    a: &CircleArgs,
) -> Result<(), CliError>
where
    R: Dynamics<N> + Clone,
{
    check_positive("period", a.period, false)?;
    check_positive("radius", a.radius, false)?;
    check_positive("dt", a.dt, false)?;
    check_positive("omega", a.omega, false)?;
    check_positive("zeta", a.zeta, false)?;
    check_positive("payload", a.payload, true)?;
    check_positive("settle", a.settle, true)?;
    if !a.gravity_scale.is_finite() {
        return Err("--gravity-scale must be finite".into());
    }
    if a.center.iter().chain(a.zyz.iter()).any(|v| !v.is_finite()) {
        return Err("--center and --zyz must be finite".into());
    }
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

    // --- IK along the path.
    let started = Instant::now();
    let opts = PathOptions {
        dt: a.dt,
        ..PathOptions::default()
    };
    let path = solve_path(robot, &circle, &seed, &opts).map_err(|e| {
        format!(
            "IK along the circle failed for {}: {e}\n\
             hint: the path must stay reachable, inside the joint limits and away from \
             singularities; try another --center/--radius/--zyz/--plane or --seed",
            info.name
        )
    })?;
    let ik_time = started.elapsed();
    let (mut dev_max, mut dev_sq, mut geo_max, mut ori_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (k, q) in path.q.iter().enumerate() {
        let target = circle.sample(path.time(k));
        let pose = robot.fk(q);
        let (_, ep, eo) = pose_error(&pose, &target.pose());
        dev_max = dev_max.max(ep);
        dev_sq += ep * ep;
        geo_max = geo_max.max(circle.distance(&pose.translation));
        ori_max = ori_max.max(eo);
    }
    let dev_rms = (dev_sq / path.len() as f64).sqrt();
    let warm = &path.iterations[1..];
    let warm_max = warm.iter().copied().max().unwrap_or(0);
    let warm_mean = warm.iter().sum::<usize>() as f64 / warm.len().max(1) as f64;

    // --- Plant, model, controller.
    let plant = WithPayload::new(robot.clone(), a.payload);
    let model = ScaledGravity::new(robot.clone(), a.gravity_scale);
    let q0 = path.q[0];
    let tuning = Tuning {
        omega: a.omega,
        zeta: a.zeta,
        ki: 0.25,
    };
    let gains = ControllerGains::at_pose(&model, &q0, &info.effort, tuning);
    let mut controller = controller::build(a.controller, &model, &path, &gains);
    let limits = (!a.no_torque_limits).then_some(info.effort);
    let config = SimConfig {
        dt: a.dt,
        integrator: a.integrator.into(),
        torque_limit: limits,
        ..SimConfig::default()
    };
    let sim = Simulator::new(&plant, config)?;
    let duration = a.period + a.settle;
    let steps = sim.steps(duration);
    let mut rows: Vec<Row<N>> = Vec::with_capacity(steps + 1);
    let mut progress = Progress::new("simulating", steps + 1);
    let started = Instant::now();
    let result = sim.run(State::at_rest(q0), duration, controller.as_mut(), |s| {
        let pose = robot.fk(&s.q);
        let target = circle.sample(s.t.min(a.period));
        let (_, _, eo) = pose_error(&pose, &target.pose());
        let r = path.at(s.t);
        let saturated = std::array::from_fn(|i| s.tau[i] != s.tau_command[i]);
        rows.push(Row {
            t: s.t,
            q: s.q,
            qd: s.qd,
            tau: s.tau,
            p: pose.translation,
            p_ref: target.position,
            orientation_error: eo,
            joint_error: (r.q - s.q).amax(),
            saturated,
        });
        progress.update(rows.len());
    });
    progress.finish();
    let sim_time = started.elapsed();
    if let Err(e) = result {
        // Keep what was simulated: it is what explains the failure.
        std::fs::create_dir_all(&a.out)?;
        let csv = a.out.join("circle.csv");
        write_csv(&csv, &rows)?;
        return Err(format!(
            "closed-loop simulation failed: {e}\n(the {} samples before it are in {})",
            rows.len(),
            csv.display()
        )
        .into());
    }

    // --- Metrics.
    let errs: Vec<f64> = rows.iter().map(|r| (r.p - r.p_ref).norm()).collect();
    let track_max = errs.iter().copied().fold(0.0, f64::max);
    let track_rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    let ori_track = rows.iter().map(|r| r.orientation_error).fold(0.0, f64::max);
    let joint_track = rows.iter().map(|r| r.joint_error).fold(0.0, f64::max);
    let peak: JointVector<N> = rows.iter().fold(JointVector::zeros(), |m, r| {
        m.zip_map(&r.tau, |a, b| a.max(b.abs()))
    });
    let sat: [usize; N] = std::array::from_fn(|i| rows.iter().filter(|r| r.saturated[i]).count());

    // --- Output.
    std::fs::create_dir_all(&a.out)
        .map_err(|e| format!("cannot create {}: {e}", a.out.display()))?;
    let csv = a.out.join("circle.csv");
    write_csv(&csv, &rows)?;
    let mut written = vec![csv];
    if !a.no_plots {
        written.extend(plots(&a.out, &circle, &rows, a, &info.name, track_max)?);
    }

    let gains = match a.controller {
        ControllerKind::Ct => format!(
            "Kp = ω² = {:.0} 1/s², Kd = 2ζω = {:.0} 1/s",
            a.omega * a.omega,
            2.0 * a.zeta * a.omega
        ),
        ControllerKind::Pd => "Kp_i = M_ii(q0) ω², Kd_i = 2ζ M_ii(q0) ω".into(),
        ControllerKind::Pid => {
            "Kp_i = M_ii ω², Kd_i = 2ζ M_ii ω, Ki_i = 0.25 M_ii ω³, |Ki ∫e| ≤ ½ effort".into()
        }
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "symdyn circle: {} — {}",
        info.name,
        a.controller.describe()
    );
    let _ = writeln!(
        out,
        "  gains: ω = {} rad/s, ζ = {}: {gains}",
        a.omega, a.zeta
    );
    let _ = writeln!(
        out,
        "  circle: centre ({:.3}, {:.3}, {:.3}) m, radius {} m, ZYZ ({}°, {}°, {}°) held, plane {plane_desc} (u = {}, v = {})",
        a.center[0],
        a.center[1],
        a.center[2],
        a.radius,
        a.zyz[0],
        a.zyz[1],
        a.zyz[2],
        axis_name(&circle.u),
        axis_name(&circle.v)
    );
    let _ = writeln!(
        out,
        "  timing: quintic s(t), one lap in {} s (+{} s settle), {} samples at {:.0} Hz; {} integrator",
        a.period,
        a.settle,
        rows.len(),
        1.0 / a.dt,
        Integrator::from(a.integrator).as_str()
    );
    if a.payload > 0.0 || a.gravity_scale != 1.0 {
        let _ = writeln!(
            out,
            "  model mismatch: plant carries {} kg at the tool origin; controller gravity × {}",
            a.payload, a.gravity_scale
        );
    }
    // Label, max and (optional) RMS, each value with its unit, in aligned columns.
    let line = |out: &mut String, label: &str, max: f64, rms: Option<f64>, unit: &str| {
        let cell = |v: f64| format!("{v:.3e} {unit}");
        let rms = rms.map(cell).unwrap_or_default();
        let text = format!("  {label:<48} {:>15} {:>15}", cell(max), rms);
        let _ = writeln!(out, "{}", text.trim_end());
    };
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "  {:<48} {:>15} {:>15}",
        "IK path (Levenberg-Marquardt, warm-started)", "max", "RMS"
    );
    line(
        &mut out,
        "position deviation from the timed circle point",
        dev_max,
        Some(dev_rms),
        "m",
    );
    line(
        &mut out,
        "distance from the circle curve",
        geo_max,
        None,
        "m",
    );
    line(&mut out, "orientation error", ori_max, None, "rad");
    line(
        &mut out,
        "largest joint step between samples",
        path.max_joint_step(),
        None,
        "rad",
    );
    let _ = writeln!(
        out,
        "  {:<48} first sample {}, then max {warm_max}, mean {warm_mean:.2}",
        "IK iterations per sample", path.iterations[0]
    );
    let _ = writeln!(out);
    let _ = writeln!(out, "  {:<48} {:>15} {:>15}", "closed loop", "max", "RMS");
    line(
        &mut out,
        "tip tracking error |p − p_ref|",
        track_max,
        Some(track_rms),
        "m",
    );
    line(
        &mut out,
        "orientation tracking error",
        ori_track,
        None,
        "rad",
    );
    line(
        &mut out,
        "joint tracking error |q − q_d|∞",
        joint_track,
        None,
        "rad",
    );
    let _ = writeln!(out);
    let mut head = format!("  {:<22}", "joint");
    let mut pk = format!("  {:<22}", "peak |τ| / N·m");
    let mut lim = format!("  {:<22}", "effort limit / N·m");
    let mut st = format!("  {:<22}", "saturated samples");
    for i in 0..N {
        let _ = write!(head, " {:>9}", format!("j{}", i + 1));
        let _ = write!(pk, " {:>9.3}", peak[i]);
        let _ = write!(
            lim,
            " {:>9}",
            if info.effort[i].is_finite() {
                format!("{:.0}", info.effort[i])
            } else {
                "-".into()
            }
        );
        let _ = write!(
            st,
            " {:>9}",
            if limits.is_some() {
                sat[i].to_string()
            } else {
                "off".into()
            }
        );
    }
    let _ = writeln!(out, "{head}\n{pk}\n{lim}\n{st}");
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "  time: IK {:.0} ms, simulation {:.0} ms",
        ik_time.as_secs_f64() * 1e3,
        sim_time.as_secs_f64() * 1e3
    );
    for w in &written {
        let _ = writeln!(out, "  wrote {}", w.display());
    }
    print!("{out}");
    Ok(())
}

fn write_csv<const N: usize>(path: &Path, rows: &[Row<N>]) -> Result<(), CliError> {
    let mut s = String::with_capacity(rows.len() * (N * 3 + 7) * 22 + 256);
    s.push('t');
    for prefix in ["q", "qd", "tau"] {
        for i in 1..=N {
            let _ = write!(s, ",{prefix}{i}");
        }
    }
    s.push_str(",x,y,z,x_ref,y_ref,z_ref\n");
    for r in rows {
        // `{}` prints the shortest text that reads back as the same f64.
        let _ = write!(s, "{}", r.t);
        for v in r.q.iter().chain(r.qd.iter()).chain(r.tau.iter()) {
            let _ = write!(s, ",{v}");
        }
        for v in r.p.iter().chain(r.p_ref.iter()) {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// Chooses a unit for a length scale: (factor, name).
fn length_unit(max: f64) -> (f64, &'static str) {
    if max >= 1e-3 {
        (1e3, "mm")
    } else if max >= 1e-6 {
        (1e6, "µm")
    } else {
        (1e9, "nm")
    }
}

fn plots<const N: usize>(
    dir: &Path,
    circle: &Circle,
    rows: &[Row<N>],
    a: &CircleArgs,
    name: &str,
    track_max: f64,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    let ctl = match a.controller {
        ControllerKind::Pd => "PD + ĝ",
        ControllerKind::Pid => "PID",
        ControllerKind::Ct => "computed torque",
    };

    // 1. The tip path against the ideal circle, in the drawing plane (mm).
    // The deviation is far too small to see at true scale, so it is also
    // drawn magnified about the ideal point.
    let ideal: Vec<(f64, f64)> = (0..=720)
        .map(|k| {
            let (u, v) = circle.plane_coordinates(&circle.point(2.0 * PI * k as f64 / 720.0));
            (u * 1e3, v * 1e3)
        })
        .collect();
    let actual: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            let (u, v) = circle.plane_coordinates(&r.p);
            (u * 1e3, v * 1e3)
        })
        .collect();
    let gain = if track_max > 0.0 {
        // Show the largest deviation as up to 15 % of the radius, rounded down
        // to 1, 2 or 5 times a power of ten.
        let g = 0.15 * circle.radius / track_max;
        let decade = 10f64.powf(g.log10().floor());
        let step = [5.0, 2.0, 1.0]
            .into_iter()
            .find(|m| m * decade <= g)
            .unwrap_or(1.0);
        (step * decade).max(1.0)
    } else {
        1.0
    };
    let magnified: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            let p = r.p_ref + (r.p - r.p_ref) * gain;
            let (u, v) = circle.plane_coordinates(&p);
            (u * 1e3, v * 1e3)
        })
        .collect();
    let mut plot = LinePlot::new(
        format!(
            "{name}: tip path vs ideal circle ({ctl}, max error {:.2e} m)",
            track_max
        ),
        format!("u = {} from the centre [mm]", axis_name(&circle.u)),
        format!("v = {} from the centre [mm]", axis_name(&circle.v)),
    );
    plot.equal_aspect = true;
    plot.size = (820, 820);
    plot.series
        .push(Series::new("ideal circle", ideal, RGBColor(0, 0, 0)).width(5));
    plot.series
        .push(Series::new("tip path (true scale)", actual, PALETTE[0]).width(2));
    if gain > 1.0 {
        plot.series.push(
            Series::new(format!("tip deviation × {gain}"), magnified, PALETTE[3])
                .dashed()
                .width(2),
        );
    }
    written.extend(plot.write(&dir.join("path"))?);

    // 2. Tracking error over time.
    let emax = rows
        .iter()
        .map(|r| (r.p - r.p_ref).norm())
        .fold(0.0, f64::max);
    let (f, unit) = length_unit(emax);
    let mut plot = LinePlot::new(
        format!("{name}: tip tracking error ({ctl}, {} s lap)", a.period),
        "t [s]",
        format!("|p − p_ref| [{unit}]"),
    );
    plot.series.push(Series::new(
        "tip position error",
        rows.iter()
            .map(|r| (r.t, (r.p - r.p_ref).norm() * f))
            .collect(),
        PALETTE[0],
    ));
    written.extend(plot.write(&dir.join("tracking_error"))?);

    // 3. Joint torques over time.
    let mut plot = LinePlot::new(format!("{name}: joint torques ({ctl})"), "t [s]", "τ [N·m]");
    for i in 0..N {
        plot.series.push(Series::new(
            format!("τ{}", i + 1),
            rows.iter().map(|r| (r.t, r.tau[i])).collect(),
            PALETTE[i % PALETTE.len()],
        ));
    }
    written.extend(plot.write(&dir.join("torques"))?);
    Ok(written)
}
