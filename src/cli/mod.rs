//! Command-line interface: one module per subcommand.

use clap::{Parser, Subcommand};
use symdyn::runtime::Model;

mod args;
mod circle;
mod controller;
mod drop;
mod eval;
mod generate;
mod identify;
mod ik;
mod ilqr;
mod info;
mod plot;
mod precision;
mod progress;
mod robot;
mod simulate;
mod task;

/// Robot kinematics and dynamics generated from URDF.
#[derive(Parser, Debug)]
#[command(name = "symdyn", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generate a standalone Rust module for a URDF (stdout unless -o).
    Generate(generate::GenerateArgs),
    /// Evaluate a generated function over a CSV of states, batched in SIMD lanes and in parallel.
    Eval(eval::EvalArgs),
    /// Print a robot's joints and the operation counts of its generated functions.
    Info(info::InfoArgs),
    /// Inverse kinematics: one target, or a CSV batch solved in parallel.
    Ik(ik::IkArgs),
    /// Draw the lecture's circle: IK path, closed-loop simulation, table, CSV and plots.
    Circle(circle::CircleArgs),
    /// Hold a pose under PD/PID/computed torque with exact and imperfect gravity models.
    Simulate(simulate::SimulateArgs),
    /// Identify the base inertial parameters: a simulated experiment, or --data CSV.
    Identify(identify::IdentifyArgs),
    /// Optimise a torque-limited point-to-point move by iLQR on the exact step derivatives.
    Ilqr(ilqr::IlqrArgs),
    /// Drop the floating-base quadruped: free fall, momentum and energy against physics.
    Drop(drop::DropArgs),
    /// How accurate f32 modules are: each function in f32 against f64 on random states.
    Precision(precision::PrecisionArgs),
}

/// `--coriolis`: how the Coriolis matrix is formed.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum CoriolisArg {
    /// Whichever of the three takes fewer operations for this robot (the default).
    Auto,
    /// `C_ij = Σ_k Γ_ijk q̇_k`.
    Christoffel,
    /// `C = ½(Ṁ + ∂p/∂q − (∂p/∂q)ᵀ)`, `p = M q̇`.
    Momentum,
    /// `C_ik = S_iᵀ (I^c Ṡ_k + B^c S_k)` from the subtrees' inertias and Coriolis terms.
    Composite,
}

impl From<CoriolisArg> for symdyn::codegen::CoriolisForm {
    fn from(a: CoriolisArg) -> Self {
        match a {
            CoriolisArg::Auto => Self::Auto,
            CoriolisArg::Christoffel => Self::Christoffel,
            CoriolisArg::Momentum => Self::Momentum,
            CoriolisArg::Composite => Self::Composite,
        }
    }
}

/// An error for the user: printed as `error: …`, exit status 1.
pub type CliError = Box<dyn std::error::Error>;

/// Loads the bundled robot `name` or the robot file at `path` (URDF or MJCF,
/// told apart by the root element), printing what the
/// loader tolerated as `warning: FILE: ELEMENT: PROBLEM` lines on stderr.
pub fn load_model(robot: Option<&str>, path: Option<&std::path::Path>) -> Result<Model, CliError> {
    load_model_strict(robot, path, false)
}

/// [`load_model`]; with `strict`, warnings are not printed, because the
/// generator refuses the first of them as an error.
pub fn load_model_strict(
    robot: Option<&str>,
    path: Option<&std::path::Path>,
    strict: bool,
) -> Result<Model, CliError> {
    load_model_base(robot, path, strict, symdyn::model::Base::Fixed)
}

/// [`load_model_strict`] with the given base (a free-flyer at the root link
/// for [`Base::Floating`](symdyn::model::Base::Floating)).
pub fn load_model_base(
    robot: Option<&str>,
    path: Option<&std::path::Path>,
    strict: bool,
    base: symdyn::model::Base,
) -> Result<Model, CliError> {
    let model = read_model(robot, path, base)?;
    if !strict {
        for w in model.warnings() {
            eprintln!("warning: {w}");
        }
    }
    Ok(model)
}

fn read_model(
    robot: Option<&str>,
    path: Option<&std::path::Path>,
    base: symdyn::model::Base,
) -> Result<Model, CliError> {
    match (robot, path) {
        (Some(name), None) => {
            let robot = symdyn::generated::bundled(name).ok_or_else(|| {
                format!(
                    "unknown robot \"{name}\"; bundled robots are: {}",
                    bundled_names()
                )
            })?;
            Ok(Model::from_urdf_str_with_base(
                robot.urdf, robot.file, base,
            )?)
        }
        (None, Some(p)) => Ok(Model::from_file_with_base(p, base)?),
        (None, None) => Err("name a robot: --robot NAME or a robot file (URDF or MJCF)".into()),
        (Some(_), Some(_)) => Err("give either --robot or a robot file, not both".into()),
    }
}

/// The bundled robots' names, comma-separated, for help texts and errors.
pub fn bundled_names() -> String {
    let names: Vec<&str> = symdyn::generated::BUNDLED.iter().map(|r| r.name).collect();
    names.join(", ")
}

/// Runs the parsed command line. A model's error that an option resolves
/// (several leaves and no tip) names it as this command line's flag.
pub fn run(cli: Cli) -> Result<(), CliError> {
    run_command(cli).map_err(|e| match e.downcast_ref::<symdyn::model::ModelError>() {
        Some(m) if !m.candidates.is_empty() => symdyn::codegen::GenerateError::from(m.clone())
            .worded(args::flag_words)
            .to_string()
            .into(),
        _ => e,
    })
}

fn run_command(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Generate(a) => generate::run(a),
        Command::Drop(a) => drop::run(a),
        Command::Info(a) => info::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Ik(a) => ik::run(a),
        Command::Circle(a) => circle::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Ilqr(a) => ilqr::run(a),
        Command::Precision(a) => precision::run(a),
    }
}
