//! `symdyn ilqr`: a torque-limited point-to-point move found by the runtime's
//! iLQR over the exact step Jacobians of the simulator (`linearize`), on the
//! generated dynamics and their generated derivatives. Prints the cost per
//! iteration and writes ilqr.csv, cost.csv and plots of the cost, the joint
//! path and the torques against their limits.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use symdyn::generated::{Panda, Ur5e};
use symdyn::runtime::ilqr::{Ilqr, IlqrProblem, IlqrReport};
use symdyn::runtime::linearize::DynamicsDerivatives;
use symdyn::runtime::simulate::{SimConfig, Simulator, State};
use symdyn::runtime::{GenericRobot, JointVector, Kinematics};

use super::CliError;
use super::args::{IntegratorArg, check_positive, create_out_dir, num, sample_count};
use super::plot::{LinePlot, PALETTE, Series};
use super::robot::{RobotInfo, Selected, joint_vector, select};

#[derive(Args, Debug)]
pub struct IlqrArgs {
    /// Bundled robot: ur5e or panda (generated dynamics and derivatives), or
    /// hobby5 (generic dynamics).
    #[arg(long, default_value = "ur5e", conflicts_with = "urdf")]
    robot: String,
    /// A URDF file instead (6 or 7 moving joints; generic dynamics and
    /// derivatives).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Start configuration, at rest, one value per joint (rad). Default: the
    /// robot's IK seed (UR5e [0, π/6, −2π/3, 0, −π/2, 0]).
    #[arg(long, num_args = 1.., allow_negative_numbers = true)]
    start: Option<Vec<f64>>,
    /// Goal configuration, reached at rest (rad). Default: the start with
    /// every joint moved by +0.8 rad (clamped into the joint limits).
    #[arg(long, num_args = 1.., allow_negative_numbers = true)]
    goal: Option<Vec<f64>>,
    /// Duration of the move, s.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    duration: f64,
    /// Step of the simulation the iLQR optimises, s.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    dt: f64,
    /// Integrator of that simulation.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    integrator: IntegratorArg,
    /// Torque limits as a fraction of the URDF effort limits.
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    torque_scale: f64,
    /// Maximum number of iterations.
    #[arg(long, default_value_t = 100)]
    iterations: usize,
    /// Output directory for ilqr.csv and the plots.
    #[arg(long, default_value = "out/ilqr")]
    out: PathBuf,
    /// Write the CSV only.
    #[arg(long)]
    no_plots: bool,
}

pub fn run(a: IlqrArgs) -> Result<(), CliError> {
    match select(&a.robot, a.urdf.as_deref(), None)? {
        Selected::Ur5e(i) => run_robot(&Ur5e, &i, &a),
        Selected::Panda(i) => run_robot(&Panda, &i, &a),
        // Generated without derivatives (a test robot): its generic dynamics.
        Selected::Hobby5(i) => {
            let generic = GenericRobot::<6>::new(i.model.clone(), Some(&i.tip))?;
            run_robot(&generic, &i, &a)
        }
        Selected::Generic6(r, i) => run_robot(r.as_ref(), &i, &a),
        Selected::Generic7(r, i) => run_robot(r.as_ref(), &i, &a),
    }
}

/// `IlqrArgs` checked against the robot.
struct Setup<const N: usize> {
    start: JointVector<N>,
    goal: JointVector<N>,
    limit: JointVector<N>,
    steps: usize,
}

fn setup<const N: usize, R: DynamicsDerivatives<N> + Kinematics<N>>(
    robot: &R,
    info: &RobotInfo<N>,
    a: &IlqrArgs,
) -> Result<Setup<N>, CliError> {
    check_positive("duration", a.duration, false)?;
    check_positive("dt", a.dt, false)?;
    check_positive("torque-scale", a.torque_scale, false)?;
    if a.iterations == 0 {
        return Err("--iterations must be at least 1".into());
    }
    let samples = sample_count(a.duration, a.dt, "--duration", "--duration")?;
    let steps = samples - 1;
    if steps < 2 {
        return Err(format!(
            "--duration {} s at --dt {} s is {steps} step(s); the move needs at least 2",
            num(a.duration),
            num(a.dt)
        )
        .into());
    }
    let (lo, hi) = (robot.q_min(), robot.q_max());
    let start = match &a.start {
        Some(v) => joint_vector::<N>(v, "--start")?,
        None => info.seed,
    };
    let goal = match &a.goal {
        Some(v) => joint_vector::<N>(v, "--goal")?,
        None => JointVector::from_fn(|i, _| (start[i] + 0.8).clamp(lo[i], hi[i])),
    };
    let names = robot.joint_names();
    for (what, q) in [("--start", &start), ("--goal", &goal)] {
        if let Some(j) = (0..N).find(|&j| q[j] < lo[j] || q[j] > hi[j]) {
            return Err(format!(
                "{what}: joint {} ({}) at {} rad is outside its limits [{}, {}]",
                j + 1,
                names[j],
                num(q[j]),
                num(lo[j]),
                num(hi[j])
            )
            .into());
        }
    }
    if info.effort.iter().any(|e| !e.is_finite()) {
        return Err(format!(
            "{}: some joints have no effort limit in the URDF, so --torque-scale has nothing to scale",
            info.name
        )
        .into());
    }
    let limit = info.effort * a.torque_scale;
    // The goal must be holdable: its gravity torque within the limits.
    let hold = robot.gravity(&goal);
    if let Some(j) = (0..N).find(|&j| hold[j].abs() > limit[j]) {
        return Err(format!(
            "--goal needs {:.3} N·m at joint {} ({}) to be held against gravity, above its limit {:.3} N·m \
             (--torque-scale {} of the effort limit {}): raise --torque-scale or choose another goal",
            hold[j].abs(),
            j + 1,
            names[j],
            limit[j],
            num(a.torque_scale),
            num(info.effort[j])
        )
        .into());
    }
    Ok(Setup {
        start,
        goal,
        limit,
        steps,
    })
}

fn run_robot<const N: usize, R: DynamicsDerivatives<N> + Kinematics<N>>(
    robot: &R,
    info: &RobotInfo<N>,
    a: &IlqrArgs,
) -> Result<(), CliError> {
    let s = setup(robot, info, a)?;
    create_out_dir(&a.out, "ilqr.csv and the plots")?;
    let config = SimConfig {
        dt: a.dt,
        integrator: a.integrator.into(),
        ..SimConfig::default()
    };
    let sim = Simulator::new(robot, config)?;
    let problem =
        IlqrProblem::point_to_point(robot, State::at_rest(s.start), s.goal, s.steps, s.limit);
    let clock = Instant::now();
    let (report, states, torques) = match N {
        6 => solve::<R, N, 12>(&sim, problem, a.iterations),
        7 => solve::<R, N, 14>(&sim, problem, a.iterations),
        _ => unreachable!("select returns 6- and 7-DoF robots only"),
    };
    let seconds = clock.elapsed().as_secs_f64();
    let mut written = vec![
        write_csv(&a.out, a.dt, &states, &torques)?,
        write_costs(&a.out, &report)?,
    ];
    if !a.no_plots {
        written.extend(plots(
            &a.out, &info.name, a.dt, &report, &states, &torques, &s.limit,
        )?);
    }
    let text = summary(info, a, &s, &report, &states, &torques, seconds, &written);
    std::io::stdout().write_all(text.as_bytes())?;
    Ok(())
}

type Solution<const N: usize> = (IlqrReport, Vec<State<N>>, Vec<JointVector<N>>);

fn solve<R: DynamicsDerivatives<N>, const N: usize, const NX: usize>(
    sim: &Simulator<R, N>,
    problem: IlqrProblem<N>,
    iterations: usize,
) -> Solution<N> {
    let mut ilqr = Ilqr::<R, N, NX>::new(sim, problem);
    let report = ilqr.solve(iterations);
    (report, ilqr.states().to_vec(), ilqr.torques().to_vec())
}

/// `t,q1..qN,qd1..qdN,tau1..tauN`, one row per step (the torque applied from
/// `t` on; the last row, at the end of the move, repeats the last torque).
fn write_csv<const N: usize>(
    dir: &Path,
    dt: f64,
    states: &[State<N>],
    torques: &[JointVector<N>],
) -> Result<PathBuf, CliError> {
    let path = dir.join("ilqr.csv");
    let mut s = String::from("t");
    for prefix in ["q", "qd", "tau"] {
        for j in 1..=N {
            let _ = write!(s, ",{prefix}{j}");
        }
    }
    s.push('\n');
    for (k, x) in states.iter().enumerate() {
        let u = torques[k.min(torques.len() - 1)];
        let _ = write!(s, "{}", k as f64 * dt);
        for v in x.q.iter().chain(x.qd.iter()).chain(u.iter()) {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
    std::fs::write(&path, s).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

/// `iteration,cost`: the initial rollout's cost, then each iteration's.
fn write_costs(dir: &Path, report: &IlqrReport) -> Result<PathBuf, CliError> {
    let path = dir.join("cost.csv");
    let mut s = String::from("iteration,cost\n");
    for (k, c) in report.costs.iter().enumerate() {
        let _ = writeln!(s, "{k},{c}");
    }
    std::fs::write(&path, s).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

fn plots<const N: usize>(
    dir: &Path,
    name: &str,
    dt: f64,
    report: &IlqrReport,
    states: &[State<N>],
    torques: &[JointVector<N>],
    limit: &JointVector<N>,
) -> Result<Vec<PathBuf>, CliError> {
    let mut out = Vec::new();
    let mut cost = LinePlot::new(
        format!("{name}: iLQR cost per iteration"),
        "iteration",
        "cost",
    );
    cost.log_y = true;
    let pts = report
        .costs
        .iter()
        .enumerate()
        .map(|(k, c)| (k as f64, *c))
        .collect();
    cost.series
        .push(Series::new("cost", pts, PALETTE[0]).width(3));
    out.extend(cost.write(&dir.join("cost"))?);

    let mut path = LinePlot::new(format!("{name}: joint positions"), "t [s]", "q [rad]");
    for j in 0..N {
        let pts = states
            .iter()
            .enumerate()
            .map(|(k, x)| (k as f64 * dt, x.q[j]))
            .collect();
        path.series
            .push(Series::new(format!("q{}", j + 1), pts, PALETTE[j % PALETTE.len()]).width(2));
    }
    out.extend(path.write(&dir.join("trajectory"))?);

    let mut tau = LinePlot::new(
        format!("{name}: torques and their limits (dashed)"),
        "t [s]",
        "τ [N·m]",
    );
    let t_end = torques.len() as f64 * dt;
    for j in 0..N {
        let color = PALETTE[j % PALETTE.len()];
        // Zero-order hold: each torque from t_k to t_k+1.
        let pts = torques
            .iter()
            .enumerate()
            .flat_map(|(k, u)| [(k as f64 * dt, u[j]), ((k + 1) as f64 * dt, u[j])])
            .collect();
        tau.series
            .push(Series::new(format!("τ{}", j + 1), pts, color).width(2));
        let peak = torques.iter().fold(0.0f64, |m, u| m.max(u[j].abs()));
        // Draw a joint's limits only where they bind, or the chart is all lines.
        if peak >= limit[j] * (1.0 - 1e-9) {
            for sign in [1.0, -1.0] {
                let l = sign * limit[j];
                let label = if sign > 0.0 {
                    format!("±limit {}", j + 1)
                } else {
                    String::new()
                };
                tau.series
                    .push(Series::new(label, vec![(0.0, l), (t_end, l)], color).dashed());
            }
        }
    }
    out.extend(tau.write(&dir.join("torques"))?);
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn summary<const N: usize>(
    info: &RobotInfo<N>,
    a: &IlqrArgs,
    s: &Setup<N>,
    report: &IlqrReport,
    states: &[State<N>],
    torques: &[JointVector<N>],
    seconds: f64,
    written: &[PathBuf],
) -> String {
    let mut t = String::new();
    let c = &report.costs;
    let _ = writeln!(
        t,
        "{}: iLQR point-to-point move in {} s ({} steps of {} s, {}), torque limits {} × effort",
        info.name,
        num(a.duration),
        s.steps,
        num(a.dt),
        a.integrator_name(),
        num(a.torque_scale)
    );
    let _ = writeln!(
        t,
        "  {} iterations in {:.3} s ({}), cost {:.6e} → {:.6e}",
        c.len() - 1,
        seconds,
        if report.converged {
            "converged"
        } else {
            "iteration limit reached"
        },
        c[0],
        c[c.len() - 1]
    );
    let mut line = String::from("  cost per iteration:");
    for (k, x) in c.iter().enumerate() {
        if k == 12 && c.len() > 14 {
            let _ = write!(line, " … ({} more)", c.len() - 13);
        } else if k < 12 || k + 1 == c.len() {
            let _ = write!(line, " {x:.4e}");
        }
    }
    let _ = writeln!(t, "{line}");
    let end = states[states.len() - 1];
    let _ = writeln!(
        t,
        "  at the end: |q − goal|∞ = {:.3e} rad, |q̇|∞ = {:.3e} rad/s",
        (end.q - s.goal).amax(),
        end.qd.amax()
    );
    let _ = write!(t, "  joint                 ");
    for j in 1..=N {
        let _ = write!(t, "{:>9}", format!("j{j}"));
    }
    let _ = write!(t, "\n  peak |τ| / N·m        ");
    for j in 0..N {
        let peak = torques.iter().fold(0.0f64, |m, u| m.max(u[j].abs()));
        let _ = write!(t, "{peak:>9.3}");
    }
    let _ = write!(t, "\n  limit / N·m           ");
    for j in 0..N {
        let _ = write!(t, "{:>9.3}", s.limit[j]);
    }
    let _ = writeln!(t);
    let _ = writeln!(t, "wrote:");
    for w in written {
        let _ = writeln!(t, "  {}", w.display());
    }
    t
}

impl IlqrArgs {
    fn integrator_name(&self) -> &'static str {
        symdyn::runtime::simulate::Integrator::from(self.integrator).as_str()
    }
}
