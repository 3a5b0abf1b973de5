//! `symdyn info`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use symdyn::codegen::{Options, generate};

use super::{CliError, load_model_base};

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The URDF file.
    urdf: Option<PathBuf>,
    /// A bundled robot instead of a file: planar2r, ur5e, panda, awkward, hobby5, quadruped.
    #[arg(long, conflicts_with = "urdf")]
    robot: Option<String>,
    /// Load the URDF with a floating base (a free-flyer at the root link) and count the
    /// functions `generate --floating-base` emits for it.
    #[arg(long)]
    floating_base: bool,
    // The generator's options, from the option table of `symdyn_codegen::options`.
    #[command(flatten)]
    options: super::args::InfoOptionArgs,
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
    let mut opts = Options::default();
    a.options.apply(&mut opts);
    // Without --tip, every leaf: `info` describes the robot, it needs no choice.
    if opts.tips.is_empty() {
        opts.tips = vec!["all".to_string()];
    }
    let base = if a.floating_base {
        symdyn::model::Base::Floating
    } else {
        symdyn::model::Base::Fixed
    };
    let model = load_model_base(a.robot.as_deref(), a.urdf.as_deref(), opts.strict, base)?;
    let started = std::time::Instant::now();
    // Generated before anything is printed: a refused option prints nothing.
    // Errors name the options as this command's flags.
    // A joint the generator does not emit (a ball joint) leaves a model the
    // generic runtime runs: `info` still describes it, and says why there
    // are no counts.
    let generated = match generate(&model, &opts) {
        Ok(g) => Ok(g),
        Err(e)
            if e.kind == symdyn::codegen::GenerateErrorKind::Unsupported
                && e.element.starts_with("joint ") =>
        {
            Err(format!("{} {}", e.element, e.problem))
        }
        Err(e) => return Err(e.worded(super::args::flag_words).to_string().into()),
    };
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
    let generated = match generated {
        Ok(g) => g,
        Err(why) => {
            writeln!(o, "generated functions: none: {why}")?;
            return Ok(());
        }
    };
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
        for choice in &f.formulations {
            writeln!(o, "{}: {choice}", f.name)?;
        }
    }
    if let Some(c) = generated.coriolis {
        writeln!(
            o,
            "coriolis_matrix: {} form, chosen by operation count (christoffel {}, momentum {}, composite {})",
            c.form.name(),
            c.christoffel_ops,
            c.momentum_ops,
            c.composite_ops
        )?;
    }
    Ok(())
}
