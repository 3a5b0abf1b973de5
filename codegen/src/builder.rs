//! [`Builder`]: generate robot modules from `build.rs`, the way `prost-build`
//! and `bindgen` do: configure, write into `OUT_DIR`, `include!` the result.
//!
//! ```no_run
//! // build.rs, inside `fn main()`:
//! symdyn_codegen::Builder::new("robots/arm.urdf")
//!     .module_name("arm")
//!     .tip("tool0")
//!     .generate()
//!     .unwrap_or_else(|e| panic!("{e}"));
//! // src/lib.rs
//! // pub mod arm { include!(concat!(env!("OUT_DIR"), "/arm.rs")); }
//! ```

use std::fmt;
use std::path::{Path, PathBuf};

use symdyn_model::{Base, Model};

use crate::error::GenerateError;
use crate::generate::{Generated, Options, generate, sanitize_ident};
use crate::options::Setting;

/// Why a build step failed.
#[derive(Debug)]
pub enum BuildError {
    /// The URDF is invalid (kind [`GenerateErrorKind::Model`](crate::GenerateErrorKind::Model)),
    /// or the generator refused the robot or the options.
    Generate(GenerateError),
    /// Writing the output failed.
    Io(PathBuf, std::io::Error),
    /// No output directory: not run from a build script and none set.
    NoOutDir,
    /// A setting of the Builder is out of range: which, and the problem.
    InvalidSetting(Setting, String),
}

impl fmt::Display for BuildError {
    /// Options are named as Builder methods: `Builder::tip("LINK")`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Generate(e) => write!(f, "{}", e.worded(Setting::builder_words)),
            BuildError::Io(p, e) => write!(f, "{}: cannot write: {e}", p.display()),
            BuildError::NoOutDir => {
                write!(f, "OUT_DIR is not set: call out_dir() or run from build.rs")
            }
            BuildError::InvalidSetting(setting, problem) => {
                let method = setting.builder_method().unwrap_or(setting.field());
                write!(f, "Builder::{method}: {problem}")
            }
        }
    }
}

impl std::error::Error for BuildError {}

impl From<GenerateError> for BuildError {
    fn from(e: GenerateError) -> Self {
        BuildError::Generate(e)
    }
}

/// Configures the generation of one robot module.
#[derive(Clone, Debug)]
pub struct Builder {
    urdf: PathBuf,
    module: Option<String>,
    out_dir: Option<PathBuf>,
    /// Set by the setters that `crate::options` generates from the option
    /// table, one per option (`tip`, `kinematics_only`, `lanes`, ...).
    pub(crate) options: Options,
    base: Base,
    rerun: bool,
}

impl Builder {
    /// Generation from the robot file at `urdf`: URDF, or MJCF (recognised by
    /// its `<mujoco>` root, whose free joint makes the base floating).
    pub fn new(urdf: impl AsRef<Path>) -> Self {
        Self {
            urdf: urdf.as_ref().to_path_buf(),
            module: None,
            out_dir: None,
            options: Options::default(),
            base: Base::Fixed,
            rerun: true,
        }
    }

    /// Module (file) name; default: the URDF file stem, sanitised.
    pub fn module_name(mut self, name: &str) -> Self {
        self.module = Some(name.to_string());
        self
    }

    /// Output directory; default `$OUT_DIR`.
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Whether to print `cargo:rerun-if-changed` for the URDF (default true).
    pub fn emit_rerun_if_changed(mut self, yes: bool) -> Self {
        self.rerun = yes;
        self
    }

    /// Loads the URDF with a floating base, a free-flyer at the root link
    /// ([`Base::Floating`]), and so generates a floating-base module: `q` is
    /// `[x y z, qx qy qz qw, joints…]` (length `NQ`), `v` the base's spatial
    /// velocity in the base frame, linear first, then the joints' (length
    /// `NV`); poses, Jacobians and gravity are in the world frame. The
    /// functions are those whose [`Needs`](crate::Needs) a floating base
    /// meets: all but `christoffel` and the parametric family, which
    /// [`parameters`](Self::parameters) asks for in vain (it is refused).
    /// Default false.
    pub fn floating_base(mut self, yes: bool) -> Self {
        self.base = if yes { Base::Floating } else { Base::Fixed };
        self
    }

    /// The generation options as configured.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Generates without writing.
    ///
    /// # Errors
    /// The model's or the generator's, naming options as Builder methods
    /// (`Builder::tip("LINK")` where the command line says `--tip LINK`), or
    /// a setting out of range (`max_statements(0)`).
    pub fn generate_source(&self) -> Result<Generated, BuildError> {
        self.build(|_| {})
    }

    /// The one path from settings to module: checks the settings, loads the
    /// URDF (passing its warnings to `warn`) and generates. Both
    /// [`generate_source`](Self::generate_source) and
    /// [`generate`](Self::generate) go through it, so a build script gets the
    /// same checks and wording as a caller that only wants the source.
    fn build(
        &self,
        warn: impl FnMut(&symdyn_model::ModelWarning),
    ) -> Result<Generated, BuildError> {
        self.options
            .check()
            .map_err(|e| BuildError::InvalidSetting(e.setting, e.problem))?;
        let model =
            Model::from_file_with_base(&self.urdf, self.base).map_err(GenerateError::from)?;
        model.warnings().iter().for_each(warn);
        Ok(generate(&model, &self.options)?)
    }

    /// Generates and writes `<out_dir>/<module>.rs`; returns its path. The
    /// URDF's warnings reach the user through cargo (`cargo:warning=`).
    ///
    /// # Errors
    /// Those of [`generate_source`](Self::generate_source), no output
    /// directory, or the file not written.
    pub fn generate(&self) -> Result<PathBuf, BuildError> {
        if self.rerun {
            println!("cargo:rerun-if-changed={}", self.urdf.display());
        }
        let out_dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(BuildError::NoOutDir)?,
        };
        let module = match &self.module {
            Some(m) => sanitize_ident(m),
            None => sanitize_ident(
                &self
                    .urdf
                    .file_stem()
                    .map(|s| s.to_string_lossy())
                    .unwrap_or_default(),
            ),
        };
        let generated = self.build(|w| println!("cargo:warning={w}"))?;
        let path = out_dir.join(format!("{module}.rs"));
        // Write only on change so dependants are not rebuilt needlessly.
        if std::fs::read_to_string(&path).ok().as_deref() != Some(generated.source.as_str()) {
            std::fs::write(&path, &generated.source)
                .map_err(|e| BuildError::Io(path.clone(), e))?;
        }
        Ok(path)
    }
}
