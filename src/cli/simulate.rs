//! `symdyn simulate`: the lecture's control claims as experiments.
//!
//! The arm starts 0.1 rad away from a pose and must hold it. Gravity-
//! compensated PD with the exact ĝ drives the error to zero; with an
//! imperfect ĝ (scaled, or an unmodelled payload on the plant) it settles at
//! `K e = g − ĝ`; PID's integral removes that error; computed torque is
//! shown for comparison. Prints a table of steady-state errors against the
//! predictions and writes a plot of the error over time.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use symdyn::generated::{Panda, Ur5e};
use symdyn::runtime::control::{
    JointTarget, ScaledGravity, WithPayload, predicted_steady_state_error,
};
use symdyn::runtime::simulate::{SimConfig, Simulator, State};
use symdyn::runtime::{Dynamics, JointVector};

use super::CliError;
use super::args::{IntegratorArg, check_positive};
use super::controller::{self, ControllerGains, ControllerKind, Tuning};
use super::plot::{LinePlot, PALETTE, Series};
use super::progress::Progress;
use super::robot::{RobotInfo, Selected, joint_vector, select};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Bundled robot with generated dynamics: ur5e or panda.
    #[arg(long, default_value = "ur5e", conflicts_with = "urdf")]
    robot: String,
    /// A URDF file instead (6 or 7 moving joints; generic dynamics).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Tip link of the URDF (default: its single leaf).
    #[arg(long, requires = "urdf")]
    tip: Option<String>,
    /// The pose to hold, one value per joint (rad). Default: shoulder raised,
    /// elbow bent (UR5e [0, −1, 1.2, −0.5, 1.2, 0]; Panda
    /// [0, −0.3, 0, −2, 0, 1.8, 0.8]; mid-range otherwise).
    #[arg(long, num_args = 1.., allow_negative_numbers = true)]
    hold: Option<Vec<f64>>,
    /// Initial offset from the held pose, rad, with alternating signs per joint.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    offset: f64,
    /// Simulated time per experiment, s.
    #[arg(long, default_value_t = 10.0)]
    duration: f64,
    /// Natural frequency ω, rad/s (PD/PID: Kp_i = M_ii ω², Kd_i = 2ζ M_ii ω;
    /// CT: Kp = ω², Kd = 2ζω).
    #[arg(long, default_value_t = 30.0)]
    omega: f64,
    /// Damping ratio ζ.
    #[arg(long, default_value_t = 1.0)]
    zeta: f64,
    /// PID integral gain in units of M_ii ω³.
    #[arg(long, default_value_t = 0.25)]
    ki: f64,
    /// The imperfect model's gravity factor (ĝ = α g).
    #[arg(long, default_value_t = 0.8)]
    gravity_scale: f64,
    /// The unmodelled payload at the tool origin, kg.
    #[arg(long, default_value_t = 0.5)]
    payload: f64,
    /// Simulation step, s.
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    integrator: IntegratorArg,
    /// Do not clamp torques to the URDF effort limits.
    #[arg(long)]
    no_torque_limits: bool,
    /// Output directory for simulate.csv and the plot.
    #[arg(long, default_value = "out/simulate")]
    out: PathBuf,
    /// Write the CSV only.
    #[arg(long)]
    no_plots: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mismatch {
    None,
    Scale,
    Payload,
}

const EXPERIMENTS: [(ControllerKind, Mismatch); 7] = [
    (ControllerKind::Pd, Mismatch::None),
    (ControllerKind::Pd, Mismatch::Scale),
    (ControllerKind::Pd, Mismatch::Payload),
    (ControllerKind::Pid, Mismatch::Scale),
    (ControllerKind::Pid, Mismatch::Payload),
    (ControllerKind::Ct, Mismatch::None),
    (ControllerKind::Ct, Mismatch::Payload),
];

struct Outcome<const N: usize> {
    label: String,
    e_final: JointVector<N>,
    predicted: JointVector<N>,
    qd_final: f64,
    settle: f64,
    /// (t, |e|∞) every sample.
    history: Vec<(f64, f64)>,
    saturated: usize,
}

pub fn run(a: SimulateArgs) -> Result<(), CliError> {
    match select(&a.robot, a.urdf.as_deref(), a.tip.as_deref())? {
        Selected::Ur5e(i) => run_robot(&Ur5e, &i, Some([0.0, -1.0, 1.2, -0.5, 1.2, 0.0]), &a),
        Selected::Panda(i) => {
            run_robot(&Panda, &i, Some([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]), &a)
        }
        Selected::Generic6(r, i) => run_robot(r.as_ref(), &i, None, &a),
        Selected::Generic7(r, i) => run_robot(r.as_ref(), &i, None, &a),
    }
}

fn run_robot<const N: usize, R>(
    robot: &R,
    info: &RobotInfo<N>,
    default_hold: Option<[f64; N]>,
    a: &SimulateArgs,
) -> Result<(), CliError>
where
    R: Dynamics<N> + Clone,
{
    check_positive("duration", a.duration, false)?;
    check_positive("omega", a.omega, false)?;
    check_positive("zeta", a.zeta, false)?;
    check_positive("ki", a.ki, false)?;
    check_positive("payload", a.payload, true)?;
    check_positive("dt", a.dt, false)?;
    if !(a.gravity_scale.is_finite() && a.offset.is_finite()) {
        return Err("--gravity-scale and --offset must be finite".into());
    }
    let hold = match (&a.hold, default_hold) {
        (Some(v), _) => joint_vector::<N>(v, "--hold")?,
        (None, Some(h)) => JointVector::from(h),
        (None, None) => info.seed,
    };
    let start =
        hold + JointVector::<N>::from_fn(|i, _| if i % 2 == 0 { a.offset } else { -a.offset });
    let target = JointTarget::hold(hold);
    let tuning = Tuning {
        omega: a.omega,
        zeta: a.zeta,
        ki: a.ki,
    };
    // The model's mass matrix is the robot's: only gravity is scaled.
    let gains = ControllerGains::at_pose(robot, &hold, &info.effort, tuning);
    let limits = (!a.no_torque_limits).then_some(info.effort);
    let config = SimConfig {
        dt: a.dt,
        integrator: a.integrator.into(),
        torque_limit: limits,
        ..SimConfig::default()
    };

    let mut outcomes: Vec<Outcome<N>> = Vec::new();
    let steps_each = (a.duration / a.dt).round() as usize + 1;
    let mut progress = Progress::new("simulating", steps_each * EXPERIMENTS.len());
    for (n, &(law, mismatch)) in EXPERIMENTS.iter().enumerate() {
        let plant = WithPayload::new(
            robot.clone(),
            if mismatch == Mismatch::Payload {
                a.payload
            } else {
                0.0
            },
        );
        let model = ScaledGravity::new(
            robot.clone(),
            if mismatch == Mismatch::Scale {
                a.gravity_scale
            } else {
                1.0
            },
        );
        let g_true = plant.gravity(&hold);
        let g_model = model.gravity(&hold);
        let mut controller = controller::build(law, &model, target, &gains);
        let predicted = match law {
            ControllerKind::Pd => predicted_steady_state_error(&gains.pd.kp, &g_true, &g_model),
            ControllerKind::Pid => JointVector::zeros(),
            // At rest M̂ Kp e + ĝ = g, so e = Kp⁻¹ M̂⁻¹ (g − ĝ).
            ControllerKind::Ct => model
                .mass_matrix(&hold)
                .cholesky()
                .map(|c| c.solve(&(g_true - g_model)).component_div(&gains.ct.kp))
                .unwrap_or_else(|| JointVector::repeat(f64::NAN)),
        };
        let law_name = match law {
            ControllerKind::Pd => "PD + ĝ",
            ControllerKind::Pid => "PID + ĝ",
            ControllerKind::Ct => "computed torque",
        };
        let mismatch_name = match mismatch {
            Mismatch::None => "exact model".to_string(),
            Mismatch::Scale => format!("ĝ = {} g", a.gravity_scale),
            Mismatch::Payload => format!("{} kg payload", a.payload),
        };
        let sim = Simulator::new(&plant, config)?;
        let mut history = Vec::with_capacity(steps_each);
        let mut saturated = 0usize;
        let end = sim
            .run(
                State::at_rest(start),
                a.duration,
                controller.as_mut(),
                |s| {
                    history.push((s.t, (hold - s.q).amax()));
                    if s.tau != s.tau_command {
                        saturated += 1;
                    }
                    progress.update(n * steps_each + history.len());
                },
            )
            .map_err(|e| format!("{law_name}, {mismatch_name}: {e}"))?;
        let e_final = hold - end.q;
        let ef = e_final.amax();
        // Settling time: the last time |e|∞ was more than 1 % of the initial
        // offset away from its final value.
        let band = 0.01 * a.offset.abs().max(1e-12);
        let settle = history
            .iter()
            .rev()
            .find(|(_, e)| (e - ef).abs() > band)
            .map_or(0.0, |(t, _)| *t);
        outcomes.push(Outcome {
            label: format!("{law_name}, {mismatch_name}"),
            e_final,
            predicted,
            qd_final: end.qd.amax(),
            settle,
            history,
            saturated,
        });
    }
    progress.finish();

    std::fs::create_dir_all(&a.out)
        .map_err(|e| format!("cannot create {}: {e}", a.out.display()))?;
    let csv = a.out.join("simulate.csv");
    let mut s = String::from("t");
    for i in 0..outcomes.len() {
        let _ = write!(s, ",e{}", i + 1);
    }
    s.push('\n');
    for k in 0..outcomes[0].history.len() {
        let _ = write!(s, "{}", outcomes[0].history[k].0);
        for o in &outcomes {
            let _ = write!(s, ",{}", o.history.get(k).map_or(f64::NAN, |h| h.1));
        }
        s.push('\n');
    }
    std::fs::write(&csv, s).map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    let mut written = vec![csv];
    if !a.no_plots {
        let mut plot = LinePlot::new(
            format!(
                "{}: holding a pose from a {} rad offset",
                info.name, a.offset
            ),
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
        written.extend(plot.write(&a.out.join("errors"))?);
    }

    let mut out = String::new();
    let _ = writeln!(
        out,
        "symdyn simulate: {} holds q_d = {:.3?} rad from an offset of ±{} rad, {} s per run",
        info.name,
        hold.as_slice(),
        a.offset,
        a.duration
    );
    let _ = writeln!(
        out,
        "  gains: ω = {} rad/s, ζ = {}; PD/PID Kp_i = M_ii(q_d) ω² (Kp = {:.4?} N·m/rad), \
         PID Ki_i = {} M_ii ω³ with |Ki ∫e| ≤ ½ effort; CT Kp = ω², Kd = 2ζω",
        a.omega,
        a.zeta,
        gains.pd.kp.as_slice(),
        a.ki
    );
    let _ = writeln!(
        out,
        "  {} integrator at {:.0} Hz, torque limits {}",
        symdyn::runtime::simulate::Integrator::from(a.integrator).as_str(),
        1.0 / a.dt,
        if limits.is_some() {
            "on (URDF effort)"
        } else {
            "off"
        }
    );
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "  {:<34} {:>12} {:>14} {:>10} {:>10} {:>10} {:>10}",
        "experiment", "|e_ss|∞/rad", "predicted/rad", "deviation", "settle/s", "|q̇|∞", "saturated"
    );
    for o in &outcomes {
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
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "  predicted: PD K⁻¹(g − ĝ)(q_d), first order in e; PID 0; CT Kp⁻¹ M̂⁻¹(g − ĝ)(q_d).\n  \
         deviation: |e_ss − predicted|∞ / |predicted|∞ (O(e): the prediction is linearised at q_d)."
    );
    let _ = writeln!(out, "  per-joint steady-state errors (rad):");
    for o in &outcomes {
        let mut line = format!("    {:<32}", o.label);
        for v in o.e_final.iter() {
            let _ = write!(line, " {v:>10.2e}");
        }
        let _ = writeln!(out, "{line}");
    }
    for w in &written {
        let _ = writeln!(out, "  wrote {}", w.display());
    }
    print!("{out}");
    Ok(())
}
