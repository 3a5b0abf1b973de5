//! Reporting a `circle` run: the summary on stdout, circle.csv and the plots.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use plotters::style::RGBColor;
use symdyn::runtime::JointVector;
use symdyn::runtime::simulate::{Integrator, SimError};
use symdyn::runtime::trajectory::Circle;

use super::{
    CircleArgs, ControllerKind, Metrics, PathQuality, Plan, RobotInfo, Row, Run, ScalarArg, Task,
    Tracking,
};
use crate::cli::CliError;
use crate::cli::plot::{LinePlot, PALETTE, Series};

/// Writes the samples simulated before a failure, which explain it, and
/// returns the error to show.
pub(super) fn failed_run<const N: usize>(dir: &Path, rows: &[Row<N>], e: &SimError) -> CliError {
    let save = || -> Result<PathBuf, CliError> {
        std::fs::create_dir_all(dir)?;
        let csv = dir.join("circle.csv");
        write_csv(&csv, rows)?;
        Ok(csv)
    };
    match save() {
        Ok(csv) => format!(
            "closed-loop simulation failed: {e}\n(the {} samples before it are in {})",
            rows.len(),
            csv.display()
        )
        .into(),
        Err(write_error) => write_error,
    }
}

/// Writes circle.csv and, unless `--no-plots`, the plots; returns their paths.
pub(super) fn write_files<const N: usize>(
    a: &CircleArgs,
    circle: &Circle,
    rows: &[Row<N>],
    name: &str,
    metrics: &Metrics<N>,
) -> Result<Vec<PathBuf>, CliError> {
    std::fs::create_dir_all(&a.out)
        .map_err(|e| format!("cannot create {}: {e}", a.out.display()))?;
    let csv = a.out.join("circle.csv");
    write_csv(&csv, rows)?;
    let mut written = vec![csv];
    if !a.no_plots {
        written.extend(plots(&a.out, circle, rows, a, name, metrics.tracking.max)?);
    }
    Ok(written)
}

/// The summary printed on stdout.
pub(super) fn summary<const N: usize>(
    a: &CircleArgs,
    info: &RobotInfo<N>,
    task: &Task<N>,
    plan: &Plan<N>,
    run: &Run<N>,
    metrics: &Metrics<N>,
    written: &[PathBuf],
) -> String {
    let mut out = String::new();
    setup(
        &mut out,
        a,
        &format!("{} (tip {})", info.name, info.tip),
        task,
        run.rows.len(),
    );
    let _ = writeln!(out);
    path_table(&mut out, &metrics.path);
    let _ = writeln!(out);
    tracking_table(&mut out, &metrics.tracking);
    for (what, m) in [
        ("joint-limit margin, path", &metrics.path_margin),
        ("joint-limit margin, simulated", &metrics.sim_margin),
    ] {
        let _ = writeln!(
            out,
            "  {what:<48} {:>11.4} rad  ({} at t = {:.3} s)",
            m.margin, m.joint, m.t
        );
    }
    let _ = writeln!(out);
    torque_table(
        &mut out,
        &info.effort,
        &metrics.tracking,
        run.torque_limited,
    );
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "  time: IK {:.0} ms, simulation {:.0} ms",
        plan.time.as_secs_f64() * 1e3,
        run.time.as_secs_f64() * 1e3
    );
    for w in written {
        let _ = writeln!(out, "  wrote {}", w.display());
    }
    out
}

/// Robot, controller, gains, circle, timing and model mismatch.
fn setup<const N: usize>(
    out: &mut String,
    a: &CircleArgs,
    name: &str,
    task: &Task<N>,
    samples: usize,
) {
    let circle = &task.circle;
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
    let scalar = match a.controller_scalar {
        ScalarArg::F64 => "",
        ScalarArg::F32 => ", in f32 (the UR5e emitted in f32; plant in f64)",
    };
    let _ = writeln!(
        out,
        "symdyn circle: {} — {}{scalar}",
        name,
        a.controller.describe()
    );
    let _ = writeln!(
        out,
        "  gains: ω = {} rad/s, ζ = {}: {gains}",
        a.omega, a.zeta
    );
    let _ = writeln!(
        out,
        "  circle: centre ({:.3}, {:.3}, {:.3}) m, radius {} m, ZYZ ({}°, {}°, {}°) held, plane {} (u = {}, v = {})",
        circle.center[0],
        circle.center[1],
        circle.center[2],
        a.radius,
        a.zyz[0],
        a.zyz[1],
        a.zyz[2],
        task.plane,
        axis_name(&circle.u),
        axis_name(&circle.v)
    );
    if let Some((why, moved)) = &task.moved {
        let _ = writeln!(
            out,
            "  note: the requested circle (centre ({:.3}, {:.3}, {:.3}) m) cannot be drawn: {why}; \
             drawing the nearest one that can, its centre moved {moved:.3} m",
            a.center[0], a.center[1], a.center[2]
        );
    }
    let _ = writeln!(
        out,
        "  task: {}; null-space gain {} (joint-limit avoidance of a redundant arm)",
        super::task_arg::describe(&task.kind),
        a.null_space_gain
    );
    let _ = writeln!(
        out,
        "  timing: quintic s(t), one lap in {} s (+{} s settle), {} samples at {:.0} Hz; {} integrator",
        a.period,
        a.settle,
        samples,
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
}

/// Label, max and (optional) RMS, each value with its unit, in aligned columns.
fn metric_line(out: &mut String, label: &str, max: f64, rms: Option<f64>, unit: &str) {
    let cell = |v: f64| format!("{v:.3e} {unit}");
    let rms = rms.map(cell).unwrap_or_default();
    let text = format!("  {label:<48} {:>15} {:>15}", cell(max), rms);
    let _ = writeln!(out, "{}", text.trim_end());
}

/// The IK path table.
fn path_table(out: &mut String, q: &PathQuality) {
    let _ = writeln!(
        out,
        "  {:<48} {:>15} {:>15}",
        "IK path (Levenberg-Marquardt, warm-started)", "max", "RMS"
    );
    metric_line(
        out,
        "position deviation from the timed circle point",
        q.deviation_max,
        Some(q.deviation_rms),
        "m",
    );
    metric_line(
        out,
        "distance from the circle curve",
        q.curve_distance_max,
        None,
        "m",
    );
    metric_line(out, "orientation error", q.orientation_max, None, "rad");
    metric_line(
        out,
        "largest joint step between samples",
        q.joint_step_max,
        None,
        "rad",
    );
    let _ = writeln!(
        out,
        "  {:<48} first sample {}, then max {}, mean {:.2}",
        "IK iterations per sample",
        q.first_iterations,
        q.warm_iterations_max,
        q.warm_iterations_mean
    );
}

/// The closed-loop tracking table.
fn tracking_table<const N: usize>(out: &mut String, t: &Tracking<N>) {
    let _ = writeln!(out, "  {:<48} {:>15} {:>15}", "closed loop", "max", "RMS");
    metric_line(
        out,
        "tip tracking error |p − p_ref|",
        t.max,
        Some(t.rms),
        "m",
    );
    metric_line(
        out,
        "orientation tracking error",
        t.orientation_max,
        None,
        "rad",
    );
    metric_line(
        out,
        "joint tracking error |q − q_d|∞",
        t.joint_max,
        None,
        "rad",
    );
}

/// Peak torques, effort limits and saturated samples per joint.
fn torque_table<const N: usize>(
    out: &mut String,
    effort: &JointVector<N>,
    t: &Tracking<N>,
    torque_limited: bool,
) {
    let mut head = format!("  {:<22}", "joint");
    let mut pk = format!("  {:<22}", "peak |τ| / N·m");
    let mut lim = format!("  {:<22}", "effort limit / N·m");
    let mut st = format!("  {:<22}", "saturated samples");
    for i in 0..N {
        let _ = write!(head, " {:>9}", format!("j{}", i + 1));
        let _ = write!(pk, " {:>9.3}", t.peak_torque[i]);
        let _ = write!(
            lim,
            " {:>9}",
            if effort[i].is_finite() {
                format!("{:.0}", effort[i])
            } else {
                "-".into()
            }
        );
        let _ = write!(
            st,
            " {:>9}",
            if torque_limited {
                t.saturated[i].to_string()
            } else {
                "off".into()
            }
        );
    }
    let _ = writeln!(out, "{head}\n{pk}\n{lim}\n{st}");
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
