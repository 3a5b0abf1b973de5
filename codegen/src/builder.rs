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

use symdyn_model::{Model, ModelError};

use crate::error::GenerateError;

use crate::generate::{Function, Generated, Options, generate, sanitize_ident};

/// Why a build step failed.
#[derive(Debug)]
pub enum BuildError {
    /// The URDF is invalid.
    Model(ModelError),
    /// The generator refused the robot or the options.
    Generate(GenerateError),
    /// Writing the output failed.
    Io(PathBuf, std::io::Error),
    /// No output directory: not run from a build script and none set.
    NoOutDir,
    /// A setting of the Builder is out of range: its method and the problem.
    InvalidSetting(&'static str, String),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Model(e) => write!(f, "{e}"),
            BuildError::Generate(e) => write!(f, "{e}"),
            BuildError::Io(p, e) => write!(f, "{}: cannot write: {e}", p.display()),
            BuildError::NoOutDir => {
                write!(f, "OUT_DIR is not set: call out_dir() or run from build.rs")
            }
            BuildError::InvalidSetting(method, problem) => {
                write!(f, "Builder::{method}: {problem}")
            }
        }
    }
}

impl std::error::Error for BuildError {}

impl From<ModelError> for BuildError {
    fn from(e: ModelError) -> Self {
        BuildError::Model(e)
    }
}

impl From<GenerateError> for BuildError {
    fn from(e: GenerateError) -> Self {
        BuildError::Generate(e)
    }
}

/// The command line's words in a generator or model message, and the
/// Builder methods that do the same: an error speaks the language of the
/// interface it came through.
const CLI_TO_BUILDER: &[(&str, &str)] = &[
    ("(--tip LINK)", "(Builder::tip(\"LINK\"))"),
    ("(--kinematics-only)", "(Builder::kinematics_only())"),
];

/// `problem` with the command line's options replaced by Builder methods.
fn builder_language(problem: &str) -> String {
    CLI_TO_BUILDER
        .iter()
        .fold(problem.to_string(), |p, (cli, builder)| {
            p.replace(cli, builder)
        })
}

/// Configures the generation of one robot module.
#[derive(Clone, Debug)]
pub struct Builder {
    urdf: PathBuf,
    module: Option<String>,
    out_dir: Option<PathBuf>,
    options: Options,
    rerun: bool,
}

impl Builder {
    /// Generation from the URDF file at `urdf`.
    pub fn new(urdf: impl AsRef<Path>) -> Self {
        Self {
            urdf: urdf.as_ref().to_path_buf(),
            module: None,
            out_dir: None,
            options: Options::default(),
            rerun: true,
        }
    }

    /// Module (file) name; default: the URDF file stem, sanitised.
    pub fn module_name(mut self, name: &str) -> Self {
        self.module = Some(name.to_string());
        self
    }

    /// Adds a tip link (call several times for several tips); default: the single leaf.
    pub fn tip(mut self, link: &str) -> Self {
        self.options.tips.push(link.to_string());
        self
    }

    /// Gravity in the base frame; default `[0, 0, -9.81]`.
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.options.gravity = g;
        self
    }

    /// Emit code for `#![no_std]` crates: `libm` for square roots and, with
    /// fast trig off, for sin/cos (which the crate then depends on); with the
    /// default fast trig the module's own `sincos` needs only `core`.
    pub fn no_std(mut self, yes: bool) -> Self {
        self.options.no_std = yes;
        self
    }

    /// Kinematics only (no M, Γ, C, g, ID, FD, energies).
    pub fn kinematics_only(mut self) -> Self {
        self.options.dynamics = false;
        self
    }

    /// How the Coriolis matrix is formed (default [`CoriolisForm::Auto`](crate::CoriolisForm::Auto):
    /// the form with fewest operations for this robot; name
    /// [`CoriolisForm::Christoffel`](crate::CoriolisForm::Christoffel),
    /// [`CoriolisForm::Momentum`](crate::CoriolisForm::Momentum) or
    /// [`CoriolisForm::Composite`](crate::CoriolisForm::Composite) to override).
    pub fn coriolis(mut self, form: crate::generate::CoriolisForm) -> Self {
        self.options.coriolis = form;
        self
    }

    /// Does not emit `function` (call several times to skip several), e.g.
    /// [`Function::Christoffel`] and [`Function::CoriolisMatrix`] for long chains,
    /// whose n³ size dominates generation and compile time.
    pub fn skip(mut self, function: Function) -> Self {
        if !self.options.skip.contains(&function) {
            self.options.skip.push(function);
        }
        self
    }

    /// Also emit the parametric family (regressor, base parameters,
    /// `*_with(params, ..)` variants); default false.
    pub fn parameters(mut self, yes: bool) -> Self {
        self.options.parameters = yes;
        self
    }

    /// Also emit the derivatives (`jacobian_dot`, `tip_bias_acceleration`,
    /// `*_derivatives` of g, ID and FD); default false.
    pub fn derivatives(mut self, yes: bool) -> Self {
        self.options.derivatives = yes;
        self
    }

    /// Generate for a floating base (a free-flyer at the root link; see
    /// [`Options::floating_base`]); default false.
    pub fn floating_base(mut self, yes: bool) -> Self {
        self.options.floating_base = yes;
        self
    }

    /// Refuse a URDF that loads only with warnings (a non-physical inertia,
    /// a `<mimic>` in a fixed joint); default false: warn and generate.
    pub fn strict(mut self, yes: bool) -> Self {
        self.options.strict = yes;
        self
    }

    /// Also emit a `batch` submodule: every function over `lanes`
    /// configurations at once, in structure-of-arrays form (2, 4 or 8; see
    /// [`crate::batch`]). Default: none.
    pub fn lanes(mut self, lanes: usize) -> Self {
        self.options.lanes = Some(lanes);
        self
    }

    /// Largest emitted function body before it is split into parts (of at
    /// most this many statements and at most 800).
    pub fn max_statements(mut self, n: usize) -> Self {
        self.options.max_statements = n;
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

    /// The base the URDF is loaded with.
    fn base(&self) -> symdyn_model::Base {
        if self.options.floating_base {
            symdyn_model::Base::Floating
        } else {
            symdyn_model::Base::Fixed
        }
    }

    /// The generation options as configured.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Generates without writing.
    ///
    /// # Errors
    /// The model's or the generator's, worded for the Builder (`.tip("LINK")`
    /// where the command line would say `--tip LINK`), or a setting out of
    /// range (`max_statements(0)`).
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
        if let Some(l) = self.options.lanes
            && !crate::batch::LANES.contains(&l)
        {
            return Err(BuildError::InvalidSetting(
                "lanes",
                format!("{l}: a batched module has 2, 4 or 8 lanes"),
            ));
        }
        if self.options.max_statements == 0 {
            return Err(BuildError::InvalidSetting(
                "max_statements",
                "must be at least 1 (it is the largest function body before splitting)".into(),
            ));
        }
        let model = Model::from_urdf_file_with_base(&self.urdf, self.base()).map_err(|mut e| {
            e.problem = builder_language(&e.problem);
            e
        })?;
        model.warnings().iter().for_each(warn);
        generate(&model, &self.options).map_err(|mut e| {
            e.problem = builder_language(&e.problem);
            BuildError::Generate(e)
        })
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
