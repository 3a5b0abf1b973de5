//! Reporting `simulate`: the table on stdout, simulate.csv and the plot.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use symdyn::runtime::simulate::Integrator;

use super::{Outcome, RobotInfo, Setup, SimulateArgs};
use crate::cli::CliError;
use crate::cli::plot::{LinePlot, PALETTE, Series};

/// Writes simulate.csv and, unless `--no-plots`, the plot; returns their paths.
pub(super) fn write_files<const N: usize>(
    a: &SimulateArgs,
    name: &str,
    outcomes: &[Outcome<N>],
) -> Result<Vec<PathBuf>, CliError> {
    std::fs::create_dir_all(&a.out)
        .map_err(|e| format!("cannot create {}: {e}", a.out.display()))?;
    let csv = a.out.join("simulate.csv");
    write_csv(&csv, outcomes)?;
    let mut written = vec![csv];
    if !a.no_plots {
        written.extend(plot(&a.out, a, name, outcomes)?);
    }
    Ok(written)
}

/// `t` and every experiment's `|q_d − q|∞`, one row per sample.
fn write_csv<const N: usize>(path: &Path, outcomes: &[Outcome<N>]) -> Result<(), CliError> {
    let mut s = String::from("t");
    for i in 0..outcomes.len() {
        let _ = write!(s, ",e{}", i + 1);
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
    for (i, o) in outcomes.iter().enumerate() {
        // 10 ms resolution is plenty for the plot, and keeps the SVG small.
        let stride = ((0.01 / a.dt).round() as usize).max(1);
        let pts = o
            .history
            .iter()
            .step_by(stride)
            .map(|&(t, e)| (t, e.max(1e-16)))
            .collect();
        plot.series.push(Series::new(
            o.label.clone(),
            pts,
            PALETTE[i % PALETTE.len()],
        ));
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
    header(&mut out, a, &info.name, setup);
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
        "  {:<34} {:>12} {:>14} {:>10} {:>10} {:>10} {:>10}",
        "experiment", "|e_ss|∞/rad", "predicted/rad", "deviation", "settle/s", "|q̇|∞", "saturated"
    );
    for o in outcomes {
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
            "  {:<34} {:>12.4e} {:>14} {:>10} {:>10.2} {:>10.1e} {:>10}",
            o.label, ef, pred, dev, o.settle, o.qd_final, o.saturated
        );
    }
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
