//! Reporting `simulate`: the table on stdout, simulate.csv and the plot.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use symdyn::runtime::simulate::Integrator;

use super::{Outcome, RobotInfo, Setup, SimulateArgs};
use crate::cli::CliError;
use crate::cli::plot::{LinePlot, PALETTE, Series, SeriesLabelPosition};

/// Writes simulate.csv and, unless `--no-plots`, the plot; returns their paths.
pub(super) fn write_files<const N: usize>(
    a: &SimulateArgs,
    name: &str,
    outcomes: &[Outcome<N>],
) -> Result<Vec<PathBuf>, CliError> {
    let csv = a.out.join("simulate.csv");
    write_csv(&csv, outcomes)?;
    let mut written = vec![csv];
    if !a.no_plots {
        written.extend(plot(&a.out, a, name, outcomes)?);
    }
    Ok(written)
}

/// `t` and every experiment's `|q_d − q|∞` (rad) in a column named after
/// it (`pd_exact`, `pd_scaled_gravity`, ...), one row per sample.
fn write_csv<const N: usize>(path: &Path, outcomes: &[Outcome<N>]) -> Result<(), CliError> {
    let mut s = String::from("t");
    for o in outcomes {
        let _ = write!(s, ",{}", o.key);
    }
    s.push('\n');
    for k in 0..outcomes[0].history.len() {
        let _ = write!(s, "{}", outcomes[0].history[k].0);
        for o in outcomes {
            let _ = write!(s, ",{}", o.history.get(k).map_or(f64::NAN, |h| h.1));
        }
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// The error of every experiment over time, log scale.
fn plot<const N: usize>(
    dir: &Path,
    a: &SimulateArgs,
    name: &str,
    outcomes: &[Outcome<N>],
) -> Result<[PathBuf; 2], CliError> {
    let mut plot = LinePlot::new(
        format!("{name}: holding a pose from a {} rad offset", a.offset),
        "t [s]",
        "|q_d − q|∞ [rad]",
    );
    plot.log_y = true;
    // Errors decay from the offset to a steady state near the top or to
    // rounding noise at the bottom: the legend goes in the empty middle
    // right. Below nine decades under the peak is numerically zero (an exact
    // model's error falls to 1e-16), so the axis stops there.
    plot.legend_room = false;
    plot.legend_position = SeriesLabelPosition::MiddleRight;
    let peak = outcomes.iter().map(|o| o.peak).fold(0.0, f64::max);
    plot.y_floor = Some((peak * 1e-9).max(1e-300));
    for (i, o) in outcomes.iter().enumerate() {
        // 10 ms resolution is plenty for the plot, and keeps the SVG small.
        let stride = ((0.01 / a.dt).round() as usize).max(1);
        let pts = o.history.iter().step_by(stride).copied().collect();
        // Curves that coincide (the exact models at the floor, PD and CT
        // with the payload) stay visible: the controller sets the line, PD
        // wide and solid, PID dashed, computed torque thin and dotted on top.
        let series = Series::new(o.label.clone(), pts, PALETTE[i % PALETTE.len()]);
        plot.series.push(match o.key.split('_').next() {
            Some("pid") => series.width(3).dash(10, 6),
            Some("ct") => series.width(2).dash(3, 3),
            _ => series.width(5),
        });
    }
    plot.write(&dir.join("errors"))
}

/// The summary printed on stdout.
pub(super) fn summary<const N: usize>(
    a: &SimulateArgs,
    info: &RobotInfo<N>,
    setup: &Setup<N>,
    outcomes: &[Outcome<N>],
    written: &[PathBuf],
) -> String {
    let mut out = String::new();
    header(
        &mut out,
        a,
        &format!("{} (tip {})", info.name, info.tip),
        setup,
    );
    let _ = writeln!(out);
    outcome_table(&mut out, outcomes);
    let _ = writeln!(out);
    per_joint_errors(&mut out, outcomes);
    for w in written {
        let _ = writeln!(out, "  wrote {}", w.display());
    }
    out
}

/// Robot, pose, gains, integrator and limits.
fn header<const N: usize>(out: &mut String, a: &SimulateArgs, name: &str, setup: &Setup<N>) {
    let _ = writeln!(
        out,
        "symdyn simulate: {} holds q_d = {:.3?} rad from an offset of ±{} rad, {} s per run",
        name,
        setup.hold.as_slice(),
        a.offset,
        a.duration
    );
    let _ = writeln!(
        out,
        "  gains: ω = {} rad/s, ζ = {}; PD/PID Kp_i = M_ii(q_d) ω² (Kp = {:.4?} N·m/rad), \
         PID Ki_i = {} M_ii ω³ with |Ki ∫e| ≤ ½ effort; CT Kp = ω², Kd = 2ζω",
        a.omega,
        a.zeta,
        setup.gains.pd.kp.as_slice(),
        a.ki
    );
    let _ = writeln!(
        out,
        "  {} integrator at {:.0} Hz, torque limits {}",
        Integrator::from(a.integrator).as_str(),
        1.0 / a.dt,
        if setup.config.torque_limit.is_some() {
            "on (URDF effort)"
        } else {
            "off"
        }
    );
}

/// Steady-state error against the prediction, settling time, final speed
/// and saturation, one experiment a line.
fn outcome_table<const N: usize>(out: &mut String, outcomes: &[Outcome<N>]) {
    let _ = writeln!(
        out,
        "  {:<34} {:>12} {:>14} {:>10} {:>11} {:>10} {:>10}",
        "experiment", "|e_ss|∞/rad", "predicted/rad", "deviation", "settle/s", "|q̇|∞", "saturated"
    );
    for o in outcomes {
        let settle = match (o.unstable, o.settle) {
            (true, _) => "unstable".to_string(),
            (false, Some(t)) => format!("{t:.2}"),
            (false, None) => "not settled".to_string(),
        };
        let ef = o.e_final.amax();
        let pf = o.predicted.amax();
        let (pred, dev) = if pf > 0.0 {
            (
                format!("{pf:.4e}"),
                format!("{:.2} %", 100.0 * (o.e_final - o.predicted).amax() / pf),
            )
        } else {
            ("0".to_string(), "-".to_string())
        };
        let _ = writeln!(
            out,
            "  {:<34} {:>12.4e} {:>14} {:>10} {:>11} {:>10.1e} {:>10}",
            o.label, ef, pred, dev, settle, o.qd_final, o.saturated
        );
    }
}

/// One line per experiment whose result means nothing: it went unstable,
/// or it had not settled when the run ended.
pub(super) fn warnings<const N: usize>(a: &SimulateArgs, outcomes: &[Outcome<N>]) -> Vec<String> {
    let mut out = Vec::new();
    for o in outcomes {
        let samples = o.history.len().max(1);
        if o.unstable {
            let remedy = if Integrator::from(a.integrator) == Integrator::SemiImplicitEuler {
                "use --integrator rk4, a smaller --dt or a lower --omega"
            } else {
                "use a smaller --dt or a lower --omega"
            };
            out.push(format!(
                "{}: unstable: |q_d − q|∞ reached {:.3e} rad from the {} rad offset and ends at \
                 {:.3e} rad; the torque limits cut the command in {:.0} % of the samples. The \
                 gains (ω = {} rad/s) are too stiff for the {} integrator at --dt {} s: {remedy}",
                o.label,
                o.peak,
                a.offset,
                o.e_final.amax(),
                100.0 * o.saturated as f64 / samples as f64,
                a.omega,
                Integrator::from(a.integrator).as_str(),
                a.dt
            ));
        } else if o.settle.is_none() {
            out.push(format!(
                "{}: not settled after {} s (|q̇|∞ = {:.2e} rad/s at the end): its final error \
                 is not the steady state; lengthen --duration",
                o.label, a.duration, o.qd_final
            ));
        }
    }
    out
}

/// What the predictions are, then the final error of every joint.
fn per_joint_errors<const N: usize>(out: &mut String, outcomes: &[Outcome<N>]) {
    let _ = writeln!(
        out,
        "  predicted: PD K⁻¹(g − ĝ)(q_d), first order in e; PID 0; CT Kp⁻¹ M̂⁻¹(g − ĝ)(q_d).\n  \
         deviation: |e_ss − predicted|∞ / |predicted|∞ (O(e): the prediction is linearised at q_d)."
    );
    let _ = writeln!(out, "  per-joint steady-state errors (rad):");
    for o in outcomes {
        let mut line = format!("    {:<32}", o.label);
        for v in o.e_final.iter() {
            let _ = write!(line, " {v:>10.2e}");
        }
        let _ = writeln!(out, "{line}");
    }
}
