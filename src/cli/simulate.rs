//! `symdyn simulate`: the lecture's control claims as experiments.
//!
//! The arm starts 0.1 rad away from a pose and must hold it. Gravity-
//! compensated PD with the exact ĝ drives the error to zero; with an
//! imperfect ĝ (scaled, or an unmodelled payload on the plant) it settles at
//! `K e = g − ĝ`; PID's integral removes that error; computed torque is
//! shown for comparison. Prints a table of steady-state errors against the
//! predictions and writes a plot of the error over time.
//!
//! [`run_robot`]: check the arguments ([`Setup`]), run each of the
//! [`EXPERIMENTS`] ([`Trace`]), measure it against its prediction
//! ([`Outcome`]), and report ([`report`]).

use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use symdyn::generated::{Panda, Ur5e};
use symdyn::runtime::control::{
    JointTarget, ScaledGravity, WithPayload, computed_torque_steady_state_error,
    predicted_steady_state_error,
};
use symdyn::runtime::simulate::{SettlingCriteria, SimConfig, Simulator, State, settling};
use symdyn::runtime::{Dynamics, JointVector};

use super::CliError;
use super::args::{IntegratorArg, check_positive, create_out_dir, num, sample_count};
use super::controller::{self, ControllerGains, ControllerKind, Tuning};
use super::progress::Progress;
use super::robot::{RobotInfo, Selected, joint_vector, select};

mod report;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Bundled robot with generated dynamics: ur5e, panda or hobby5.
    #[arg(long, default_value = "ur5e", conflicts_with = "urdf")]
    robot: String,
    /// A URDF file instead (6 or 7 moving joints; generic dynamics).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Tip link, where the payload sits (default: the robot's single leaf; a
    /// bundled robot with another tip than its generated one runs on generic dynamics).
    #[arg(long)]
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
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    duration: f64,
    /// Natural frequency ω, rad/s (PD/PID: Kp_i = M_ii ω², Kd_i = 2ζ M_ii ω;
    /// CT: Kp = ω², Kd = 2ζω).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    omega: f64,
    /// Damping ratio ζ.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    zeta: f64,
    /// PID integral gain in units of M_ii ω³ (0: PID is PD).
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    ki: f64,
    /// The imperfect model's gravity factor (ĝ = α g).
    #[arg(long, default_value_t = 0.8, allow_negative_numbers = true)]
    gravity_scale: f64,
    /// The unmodelled payload at the tool origin, kg.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    payload: f64,
    /// Simulation step, s.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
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

/// The UR5e's default pose to hold: shoulder raised, elbow bent.
const UR5E_HOLD: [f64; 6] = [0.0, -1.0, 1.2, -0.5, 1.2, 0.0];
/// The Panda's default pose to hold: shoulder raised, elbow bent.
const PANDA_HOLD: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];

pub fn run(a: SimulateArgs) -> Result<(), CliError> {
    match select(&a.robot, a.urdf.as_deref(), a.tip.as_deref())? {
        Selected::Ur5e(i) => run_robot(&Ur5e, &i, Some(UR5E_HOLD), &a),
        Selected::Panda(i) => run_robot(&Panda, &i, Some(PANDA_HOLD), &a),
        Selected::Hobby5(i) => run_robot(&symdyn::generated::Hobby5, &i, None, &a),
        Selected::Generic6(r, i) => run_robot(r.as_ref(), &i, None, &a),
        Selected::Generic7(r, i) => run_robot(r.as_ref(), &i, None, &a),
    }
}

/// Set up, run and measure the experiments, report.
fn run_robot<const N: usize, R>(
    robot: &R,
    info: &RobotInfo<N>,
    default_hold: Option<[f64; N]>,
    a: &SimulateArgs,
) -> Result<(), CliError>
where
    R: Dynamics<N> + Clone,
{
    let setup = Setup::from_args(robot, info, default_hold, a)?;
    let outcomes = run_experiments(robot, &setup, a)?;
    let written = report::write_files(a, &info.name, &outcomes)?;
    // A closed stdout (`symdyn simulate | head`) is an error to return, not a panic.
    let text = report::summary(a, info, &setup, &outcomes, &written);
    std::io::stdout().write_all(text.as_bytes())?;
    let mut err = std::io::stderr().lock();
    for w in report::warnings(a, &outcomes) {
        let _ = writeln!(err, "warning: {w}");
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Arguments.

/// The checked arguments shared by every experiment.
struct Setup<const N: usize> {
    /// The pose to hold, `q_d`.
    hold: JointVector<N>,
    /// The initial pose: `hold` offset by ±`--offset`, alternating per joint.
    start: JointVector<N>,
    /// Gains of every law, tuned at `hold`.
    gains: ControllerGains<N>,
    config: SimConfig<N>,
    /// Samples per experiment.
    samples: usize,
}

impl<const N: usize> Setup<N> {
    fn from_args<R: Dynamics<N>>(
        robot: &R,
        info: &RobotInfo<N>,
        default_hold: Option<[f64; N]>,
        a: &SimulateArgs,
    ) -> Result<Self, CliError> {
        check_positive("duration", a.duration, false)?;
        check_positive("omega", a.omega, false)?;
        check_positive("zeta", a.zeta, false)?;
        check_positive("ki", a.ki, true)?;
        check_positive("payload", a.payload, true)?;
        check_positive("dt", a.dt, false)?;
        if !(a.gravity_scale.is_finite() && a.offset.is_finite()) {
            return Err("--gravity-scale and --offset must be finite".into());
        }
        // Before anything is allocated: at least one step, at most the limit.
        let samples = sample_count(
            a.duration,
            a.dt,
            &format!("--duration {} s", num(a.duration)),
            "--duration",
        )?;
        if samples < 2 {
            return Err(format!(
                "--duration {} s is less than one --dt {} s step",
                num(a.duration),
                num(a.dt)
            )
            .into());
        }
        create_out_dir(&a.out, "simulate.csv and the plot")?;
        let hold = match (&a.hold, default_hold) {
            (Some(v), _) => joint_vector::<N>(v, "--hold")?,
            (None, Some(h)) => JointVector::from(h),
            (None, None) => info.seed,
        };
        let start =
            hold + JointVector::<N>::from_fn(|i, _| if i % 2 == 0 { a.offset } else { -a.offset });
        let tuning = Tuning {
            omega: a.omega,
            zeta: a.zeta,
            ki: a.ki,
        };
        Ok(Self {
            hold,
            start,
            // The models' mass matrix is the robot's: only gravity is scaled.
            gains: ControllerGains::at_pose(robot, &hold, &info.effort, tuning),
            config: SimConfig {
                dt: a.dt,
                integrator: a.integrator.into(),
                torque_limit: (!a.no_torque_limits).then_some(info.effort),
                ..SimConfig::default()
            },
            samples,
        })
    }
}

// ---------------------------------------------------------------------------
// The experiments.

/// What the controller's model gets wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mismatch {
    /// Nothing.
    None,
    /// Gravity scaled by `--gravity-scale`.
    Scale,
    /// The plant carries `--payload` at the tool origin.
    Payload,
}

/// One controller against one model mismatch.
#[derive(Debug, Clone, Copy)]
struct Experiment {
    law: ControllerKind,
    mismatch: Mismatch,
}

const fn experiment(law: ControllerKind, mismatch: Mismatch) -> Experiment {
    Experiment { law, mismatch }
}

const EXPERIMENTS: [Experiment; 7] = [
    experiment(ControllerKind::Pd, Mismatch::None),
    experiment(ControllerKind::Pd, Mismatch::Scale),
    experiment(ControllerKind::Pd, Mismatch::Payload),
    experiment(ControllerKind::Pid, Mismatch::Scale),
    experiment(ControllerKind::Pid, Mismatch::Payload),
    experiment(ControllerKind::Ct, Mismatch::None),
    experiment(ControllerKind::Ct, Mismatch::Payload),
];

impl Experiment {
    /// E.g. "PD + ĝ, 0.5 kg payload".
    fn label(self, a: &SimulateArgs) -> String {
        let law = match self.law {
            ControllerKind::Pd => "PD + ĝ",
            ControllerKind::Pid => "PID + ĝ",
            ControllerKind::Ct => "computed torque",
        };
        let mismatch = match self.mismatch {
            Mismatch::None => "exact model".to_string(),
            Mismatch::Scale => format!("ĝ = {} g", a.gravity_scale),
            Mismatch::Payload => format!("{} kg payload", a.payload),
        };
        format!("{law}, {mismatch}")
    }

    /// The experiment's column in simulate.csv, e.g. `pd_payload`.
    fn key(self) -> &'static str {
        match (self.law, self.mismatch) {
            (ControllerKind::Pd, Mismatch::None) => "pd_exact",
            (ControllerKind::Pd, Mismatch::Scale) => "pd_scaled_gravity",
            (ControllerKind::Pd, Mismatch::Payload) => "pd_payload",
            (ControllerKind::Pid, Mismatch::None) => "pid_exact",
            (ControllerKind::Pid, Mismatch::Scale) => "pid_scaled_gravity",
            (ControllerKind::Pid, Mismatch::Payload) => "pid_payload",
            (ControllerKind::Ct, Mismatch::None) => "ct_exact",
            (ControllerKind::Ct, Mismatch::Scale) => "ct_scaled_gravity",
            (ControllerKind::Ct, Mismatch::Payload) => "ct_payload",
        }
    }
}

/// The simulated plant and the controller's model of it.
struct Rig<R> {
    plant: WithPayload<R>,
    model: ScaledGravity<R>,
}

impl<R: Clone> Rig<R> {
    fn new(robot: &R, mismatch: Mismatch, a: &SimulateArgs) -> Self {
        let payload = if mismatch == Mismatch::Payload {
            a.payload
        } else {
            0.0
        };
        let scale = if mismatch == Mismatch::Scale {
            a.gravity_scale
        } else {
            1.0
        };
        Self {
            plant: WithPayload::new(robot.clone(), payload),
            model: ScaledGravity::new(robot.clone(), scale),
        }
    }
}

/// Runs every experiment, with one progress bar over all of them.
fn run_experiments<const N: usize, R>(
    robot: &R,
    setup: &Setup<N>,
    a: &SimulateArgs,
) -> Result<Vec<Outcome<N>>, CliError>
where
    R: Dynamics<N> + Clone,
{
    let mut progress = Progress::new("simulating", setup.samples * EXPERIMENTS.len());
    let mut outcomes = Vec::with_capacity(EXPERIMENTS.len());
    for (n, experiment) in EXPERIMENTS.iter().enumerate() {
        let rig = Rig::new(robot, experiment.mismatch, a);
        let label = experiment.label(a);
        let predicted = predicted_error(experiment.law, &rig, setup);
        let trace = simulate(&rig, experiment.law, setup, &label, a.duration, |done| {
            progress.update(n * setup.samples + done)
        })?;
        outcomes.push(Outcome::measure(*experiment, a, predicted, trace, setup));
    }
    progress.finish();
    Ok(outcomes)
}

/// The steady-state error `q_d − q` that `law` is predicted to settle at.
fn predicted_error<const N: usize, R>(
    law: ControllerKind,
    rig: &Rig<R>,
    setup: &Setup<N>,
) -> JointVector<N>
where
    R: Dynamics<N>,
{
    let g_true = rig.plant.gravity(&setup.hold);
    let g_model = rig.model.gravity(&setup.hold);
    match law {
        ControllerKind::Pd => predicted_steady_state_error(&setup.gains.pd.kp, &g_true, &g_model),
        ControllerKind::Pid => JointVector::zeros(),
        // At rest M̂ Kp e + ĝ = g, so e = Kp⁻¹ M̂⁻¹ (g − ĝ).
        ControllerKind::Ct => computed_torque_steady_state_error(
            &rig.model.mass_matrix(&setup.hold),
            &setup.gains.ct.kp,
            &g_true,
            &g_model,
        )
        .unwrap_or_else(|| JointVector::repeat(f64::NAN)),
    }
}

/// One simulated experiment.
struct Trace<const N: usize> {
    /// The state at the end.
    end: State<N>,
    /// `(t, |q_d − q|∞)` every sample.
    history: Vec<(f64, f64)>,
    /// Samples with a torque limit active.
    saturated: usize,
}

/// Simulates `law` holding the pose on `rig` for `duration`; `progress` is
/// told the number of samples done.
fn simulate<const N: usize, R>(
    rig: &Rig<R>,
    law: ControllerKind,
    setup: &Setup<N>,
    label: &str,
    duration: f64,
    mut progress: impl FnMut(usize),
) -> Result<Trace<N>, CliError>
where
    R: Dynamics<N>,
{
    let hold = setup.hold;
    let mut controller = controller::build(law, &rig.model, JointTarget::hold(hold), &setup.gains);
    let sim = Simulator::new(&rig.plant, setup.config)?;
    let mut history = Vec::with_capacity(setup.samples);
    let mut saturated = 0usize;
    let end = sim
        .run(
            State::at_rest(setup.start),
            duration,
            controller.as_mut(),
            |s| {
                history.push((s.t, (hold - s.q).amax()));
                if s.tau != s.tau_command {
                    saturated += 1;
                }
                progress(history.len());
            },
        )
        .map_err(|e| format!("{label}: {e}"))?;
    Ok(Trace {
        end,
        history,
        saturated,
    })
}

// ---------------------------------------------------------------------------
// Measure.

/// An experiment's result against its prediction.
struct Outcome<const N: usize> {
    label: String,
    /// The experiment's simulate.csv column.
    key: &'static str,
    /// Final error `q_d − q`.
    e_final: JointVector<N>,
    predicted: JointVector<N>,
    /// Final `|q̇|∞`.
    qd_final: f64,
    /// Settling time, s; `None` when the run ended before the error settled.
    settle: Option<f64>,
    /// Largest `|q_d − q|∞` of the run.
    peak: f64,
    /// The error grew instead of decaying (to more than twice the larger of
    /// the initial offset and the predicted steady-state error), or it never
    /// settled while the torque limits cut most commands.
    unstable: bool,
    /// (t, |e|∞) every sample.
    history: Vec<(f64, f64)>,
    saturated: usize,
}

impl<const N: usize> Outcome<N> {
    fn measure(
        experiment: Experiment,
        a: &SimulateArgs,
        predicted: JointVector<N>,
        trace: Trace<N>,
        setup: &Setup<N>,
    ) -> Self {
        let e_final = setup.hold - trace.end.q;
        let ef = e_final.amax();
        let qd_final = trace.end.qd.amax();
        // Settled: within 1 % of the initial offset of its final value.
        let judged = settling(
            &trace.history,
            ef,
            qd_final,
            trace.saturated,
            &SettlingCriteria {
                band: 0.01 * a.offset.abs().max(1e-12),
                omega: a.omega,
                expected: a.offset.abs().max(predicted.amax()),
            },
        );
        Self {
            label: experiment.label(a),
            key: experiment.key(),
            e_final,
            predicted,
            qd_final,
            settle: judged.time,
            peak: judged.peak,
            unstable: judged.unstable,
            history: trace.history,
            saturated: trace.saturated,
        }
    }
}
