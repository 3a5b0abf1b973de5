//! `symdyn generate`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use symdyn::codegen::{Options, generate};

use super::{CliError, load_model_base};

#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// The URDF file.
    urdf: Option<PathBuf>,
    /// A bundled robot instead of a file: planar2r, ur5e, panda, awkward, hobby5, quadruped.
    #[arg(long, conflicts_with = "urdf")]
    robot: Option<String>,
    /// Floating base: load the URDF with a free-flyer at the root link. `q` starts with
    /// the base position and unit quaternion `[x y z, qx qy qz qw]` (world frame), `v`
    /// with the base's twist in the base frame, linear first; constants `NQ` and `NV`;
    /// every function but christoffel is emitted, centroidal_momentum_matrix too (and
    /// the derivatives with --derivatives; not with --parameters, which is refused).
    #[arg(long)]
    floating_base: bool,
    // The generator's options, from the option table of `symdyn_codegen::options`.
    #[command(flatten)]
    options: super::args::GenerateOptionArgs,
    /// Name recorded for the module (used in the header).
    #[arg(long)]
    name: Option<String>,
    /// Output file (default: stdout). Written atomically.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: GenerateArgs) -> Result<(), CliError> {
    let mut opts = Options::default();
    a.options.apply(&mut opts);
    // The model carries the base; the generator follows it.
    let base = if a.floating_base {
        symdyn::model::Base::Floating
    } else {
        symdyn::model::Base::Fixed
    };
    let mut model = load_model_base(a.robot.as_deref(), a.urdf.as_deref(), opts.strict, base)?;
    if let Some(name) = a.name {
        model.name = name;
    }
    // Errors name the options as this command's flags.
    let generated =
        generate(&model, &opts).map_err(|e| e.worded(super::args::flag_words).to_string())?;
    match a.output {
        None => std::io::stdout().write_all(generated.source.as_bytes())?,
        Some(path) => {
            // Temporary file and rename: a failed run never leaves half a module.
            let dir = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(std::path::Path::new("."));
            let tmp = dir.join(format!(
                ".{}.tmp",
                path.file_name()
                    .map(|f| f.to_string_lossy())
                    .unwrap_or_default()
            ));
            if !dir.is_dir() {
                return Err(format!(
                    "{}: cannot write: directory {} does not exist",
                    path.display(),
                    dir.display()
                )
                .into());
            }
            if path.is_dir() {
                return Err(format!(
                    "{}: cannot write: it is a directory; give a file name (-o DIR/robot.rs)",
                    path.display()
                )
                .into());
            }
            std::fs::write(&tmp, &generated.source).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                format!("{}: cannot write {}: {e}", path.display(), tmp.display())
            })?;
            std::fs::rename(&tmp, &path).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                format!("{}: cannot write: {e}", path.display())
            })?;
            let _ = writeln!(
                std::io::stderr(),
                "wrote {} ({} DoF, {} functions, {} lines)",
                path.display(),
                generated.dof,
                generated.functions.len(),
                generated.source.lines().count()
            );
        }
    }
    Ok(())
}
