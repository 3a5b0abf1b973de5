//! `symdyn info`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use symdyn::codegen::{Function, Options, generate};

use super::{CliError, CoriolisArg, load_model_base};

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The URDF file.
    urdf: Option<PathBuf>,
    /// A bundled robot instead of a file: planar2r, ur5e, panda, awkward, hobby5, quadruped.
    #[arg(long, conflicts_with = "urdf")]
    robot: Option<String>,
    /// Tip link(s) for the kinematics counts; repeat or comma-separate, `all`
    /// for every leaf. Default: every leaf.
    #[arg(long = "tip", value_name = "LINK", value_delimiter = ',')]
    tips: Vec<String>,
    /// Refuse a URDF that loads only with warnings.
    #[arg(long)]
    strict: bool,
    /// Functions not to generate, comma-separated (e.g. `christoffel,coriolis_matrix`).
    #[arg(long, value_delimiter = ',', value_name = "FUNCTION", value_parser = super::args::parse_function)]
    skip: Vec<Function>,
    /// How to form the Coriolis matrix on a fixed base: from the Christoffel
    /// symbols (O(n³) expressions), from the momentum M q̇ (O(n²)) or from the
    /// subtrees' composite inertias (O(n·d)); by default whichever takes
    /// fewest operations for this robot. (A floating base takes the cheaper of
    /// the composite and the body-by-body form.)
    #[arg(long, value_enum, default_value_t = CoriolisArg::Auto)]
    coriolis: CoriolisArg,
    /// Count the functions of a floating base (a free-flyer at the root
    /// link), as `generate --floating-base` emits them.
    #[arg(long)]
    floating_base: bool,
    /// Also count the derivatives (`generate --derivatives`): jacobian_dot,
    /// tip_bias_acceleration and the derivatives of g, ID and FD, with the
    /// formulation each took.
    #[arg(long)]
    derivatives: bool,
    /// Also count the parametric family (`generate --parameters`): the
    /// regressors and the `*_with(params, ..)` variants.
    #[arg(long)]
    parameters: bool,
}

fn limit(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else if x > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

pub fn run(a: InfoArgs) -> Result<(), CliError> {
    let base = if a.floating_base {
        symdyn::model::Base::Floating
    } else {
        symdyn::model::Base::Fixed
    };
    let model = load_model_base(a.robot.as_deref(), a.urdf.as_deref(), a.strict, base)?;
    // Without --tip, every leaf: `info` describes the robot, it needs no choice.
    let tips = if a.tips.is_empty() {
        vec!["all".to_string()]
    } else {
        a.tips
    };
    let opts = Options {
        tips,
        skip: a.skip,
        coriolis: a.coriolis.into(),
        strict: a.strict,
        floating_base: a.floating_base,
        derivatives: a.derivatives,
        parameters: a.parameters,
        ..Options::default()
    };
    let started = std::time::Instant::now();
    // Generated before anything is printed: a refused option prints nothing.
    let generated = generate(&model, &opts)?;
    let elapsed = started.elapsed();
    // Write errors (a closed pipe: `symdyn info | head`) are returned, not panics.
    let stdout = std::io::stdout();
    let mut o = stdout.lock();
    writeln!(o, "robot      {} ({})", model.name, model.source)?;
    writeln!(o, "root link  {}", model.root_link)?;
    if model.is_floating() {
        writeln!(
            o,
            "DoF        {} (free-flyer + {} joint coordinates; nq {}, nv {})",
            model.nv(),
            model.nv() - 6,
            model.nq(),
            model.nv()
        )?;
    } else {
        writeln!(o, "DoF        {}", model.dof())?;
    }
    writeln!(o, "leaves     {}", model.tip_candidates().join(", "))?;
    let total: f64 = model.joints.iter().map(|j| j.inertia.mass).sum();
    writeln!(o, "moving mass {total:.4} kg")?;
    writeln!(o)?;
    writeln!(
        o,
        "{:>3}  {:<24} {:<10} {:>26}  {:>9} {:>9}  {:>9}",
        "#", "joint", "type", "axis", "lower", "upper", "mass/kg"
    )?;
    for j in &model.joints {
        let axis = format!("[{:.3}, {:.3}, {:.3}]", j.axis[0], j.axis[1], j.axis[2]);
        let index = match &j.mimic {
            Some(_) => "-".to_string(),
            None => j.idx_v.to_string(),
        };
        writeln!(
            o,
            "{:>3}  {:<24} {:<10} {:>26}  {:>9} {:>9}  {:>9.4}",
            index,
            j.name,
            j.kind.as_str(),
            axis,
            limit(j.lower),
            limit(j.upper),
            j.inertia.mass
        )?;
    }
    for j in model.mimic_joints() {
        if let Some(m) = &j.mimic {
            writeln!(
                o,
                "     {} mimics {}: q = {} * q_{} + {}",
                j.name,
                model.joints[m.joint].name,
                m.multiplier,
                model.joints[m.joint].name,
                m.offset
            )?;
        }
    }
    writeln!(o)?;
    writeln!(o, "tips       {}", generated.tips.join(", "))?;
    writeln!(
        o,
        "generated functions (operation counts after sharing; generated in {:.2} s, {} lines):",
        elapsed.as_secs_f64(),
        generated.source.lines().count()
    )?;
    let w = generated
        .functions
        .iter()
        .map(|f| f.name.len())
        .max()
        .unwrap_or(0)
        .max(24);
    writeln!(
        o,
        "{:<w$} {:>7} {:>7} {:>5} {:>5} {:>8} {:>5} {:>8} {:>6}",
        "function", "add", "mul", "div", "sqrt", "sin_cos", "neg", "total", "parts"
    )?;
    for f in &generated.functions {
        writeln!(
            o,
            "{:<w$} {:>7} {:>7} {:>5} {:>5} {:>8} {:>5} {:>8} {:>6}",
            f.name,
            f.ops.add,
            f.ops.mul,
            f.ops.div,
            f.ops.sqrt,
            f.ops.trig,
            f.ops.neg,
            f.ops.total(),
            f.parts
        )?;
    }
    // Where the generator built two formulations and kept the cheaper.
    for f in &generated.functions {
        for line in &f.formulations {
            writeln!(o, "{}: {line}", f.name)?;
        }
    }
    if let Some(c) = generated.coriolis {
        writeln!(
            o,
            "coriolis_matrix: {} form, chosen by operation count (christoffel {}, momentum {}, composite {})",
            match c.form {
                symdyn::codegen::CoriolisForm::Momentum => "momentum",
                symdyn::codegen::CoriolisForm::Composite => "composite",
                _ => "christoffel",
            },
            c.christoffel_ops,
            c.momentum_ops,
            c.composite_ops
        )?;
    }
    Ok(())
}
