//! The generation options, declared once.
//!
//! [`option_table!`](crate::option_table) lists every option with its type,
//! default and documentation, the [`Builder`](crate::Builder) method that sets
//! it, the example value the golden test generates with, and the flag of the
//! `symdyn` command line (for `generate`, and for `info` where it counts
//! what `generate` would emit). From that one list come [`Options`] and its
//! `Default`, [`Setting`] (the options named as data, so that an error can
//! point at an option and each interface word it itself), the Builder's
//! setters and [`Options::EXAMPLES`]; the command line expands the same
//! table into its flags. A new option is one more entry (and the code that
//! reads it).
//!
//! The checks of the options that have a range ([`Options::check`],
//! [`parse_max_statements`], [`parse_lanes`]) are here too, so that the
//! generator, the Builder and the command line refuse the same values with
//! the same words.

use symdyn_model::Model;

use crate::error::{GenerateError, GenerateErrorKind};
use crate::functions::Function;

/// Calls the macro `$callback!` with the table of generation options.
///
/// Each entry reads
///
/// ```text
/// /// Documentation of the `Options` field.
/// field: Type {
///     default EXPR;
///     setting Variant "how the Options interface names it";
///     builder { "how the Builder names it" /// doc  fn method(arg: T) set|push|push_unique EXPR; }
///     golden { "label" |o| o.field = EXAMPLE }
///     cli { "how the command line names it"
///           #[arg(..)] flag_field: CliType => |o, v| o.field = FROM(v);
///           generate { /// help of `symdyn generate` }
///           info { /// help of `symdyn info` } }
/// }
/// ```
///
/// `builder`, `golden`, `cli` and `info` are optional: an option without
/// `builder` is set through [`Options`] only, one without `golden` does not
/// change a fixed-base module by itself (or the golden test covers it
/// otherwise), one without `cli` is library-only, one without `info` is not
/// a flag of `symdyn info`. The `cli` clause is clap attribute syntax, read
/// only where the command line expands the table: this crate does not
/// depend on clap, and names the command line's own types (`CoriolisArg`)
/// unqualified, to be resolved there.
#[macro_export]
macro_rules! option_table {
    ($callback:ident) => {
        $callback! {
            /// Tip links; `"all"` stands for every leaf; empty means the model's single leaf.
            tips: Vec<String> {
                default Vec::new();
                setting Tips "Options::tips";
                builder {
                    "Builder::tip(\"LINK\")"
                    /// Adds a tip link (call several times for several tips); default: the single leaf.
                    fn tip(link: &str) push link.to_string();
                }
                // Per robot: the golden test generates for its last tip.
                cli {
                    "--tip LINK"
                    #[arg(long = "tip", value_name = "LINK", value_delimiter = ',')]
                    tips: Vec<String> => |o, v| o.tips = v;
                    generate {
                        /// Tip (end-effector) link; repeat or comma-separate for several, `all`
                        /// for every leaf. Default: the single leaf.
                    }
                    info {
                        /// Tip link(s) for the kinematics counts; repeat or comma-separate, `all`
                        /// for every leaf. Default: every leaf.
                    }
                }
            }

            /// Also emit the parametric family: `regressor`, `base_regressor`,
            /// `inverse_dynamics_with`, `mass_matrix_with`, `gravity_with`,
            /// `forward_dynamics_with`, and the constants `BODIES`, `PARAMS`,
            /// `BASE_PARAM_COUNT`, `BASE_PARAMS`, `BASE_MAP`. Off by default: they
            /// add compile time that a controller with fixed parameters does not need.
            parameters: bool {
                default false;
                setting Parameters "Options::parameters";
                builder {
                    "Builder::parameters(true)"
                    /// Also emit the parametric family (regressor, base parameters,
                    /// `*_with(params, ..)` variants); default false.
                    fn parameters(yes: bool) set yes;
                }
                golden { "parameters" |o| o.parameters = true }
                cli {
                    "--parameters"
                    #[arg(long)]
                    parameters: bool => |o, v| o.parameters = v;
                    generate {
                        /// Also emit the parametric family: regressor, base regressor and
                        /// parameters, and `*_with(params, ..)` variants of ID, M, g and FD.
                    }
                    info {
                        /// Also count the parametric family (`generate --parameters`): the
                        /// regressors and the `*_with(params, ..)` variants.
                    }
                }
            }

            /// Also emit derivatives: `jacobian_dot`, `tip_bias_acceleration` (per
            /// tip), `gravity_derivatives`, `inverse_dynamics_derivatives`,
            /// `forward_dynamics_derivatives`. Off by default. On a floating base the
            /// derivatives with respect to `q` are taken in the tangent space (NV
            /// columns, column `j` = `d/dε f(integrate(q, ε e_j))`, Pinocchio's
            /// convention) and `jacobian_dot` is `d/dt J` along `q̇ = q · v`.
            derivatives: bool {
                default false;
                setting Derivatives "Options::derivatives";
                builder {
                    "Builder::derivatives(true)"
                    /// Also emit the derivatives (`jacobian_dot`, `tip_bias_acceleration`,
                    /// `*_derivatives` of g, ID and FD); default false.
                    fn derivatives(yes: bool) set yes;
                }
                golden { "derivatives" |o| o.derivatives = true }
                cli {
                    "--derivatives"
                    #[arg(long)]
                    derivatives: bool => |o, v| o.derivatives = v;
                    generate {
                        /// Also emit derivatives: jacobian_dot, tip_bias_acceleration and the
                        /// derivatives of gravity, inverse and forward dynamics. With
                        /// --floating-base, derivatives with respect to q are NV × NV, in the
                        /// tangent space of `integrate` (column j: d/dε f(integrate(q, ε e_j))).
                    }
                    info {
                        /// Also count the derivatives (`generate --derivatives`): jacobian_dot,
                        /// tip_bias_acceleration and the derivatives of g, ID and FD, with the
                        /// formulation each took.
                    }
                }
            }

            /// Refuse a model that loaded with warnings ([`Model::warnings`](symdyn_model::Model::warnings): a
            /// non-physical inertia, a `<mimic>` in a fixed joint) instead of
            /// generating from the values as given.
            strict: bool {
                default false;
                setting Strict "Options::strict";
                builder {
                    "Builder::strict(true)"
                    /// Refuse a URDF that loads only with warnings (a non-physical inertia,
                    /// a `<mimic>` in a fixed joint); default false: warn and generate.
                    fn strict(yes: bool) set yes;
                }
                // It refuses or generates the same module: nothing to compare.
                cli {
                    "--strict"
                    #[arg(long)]
                    strict: bool => |o, v| o.strict = v;
                    generate {
                        /// Refuse a URDF that loads only with warnings (non-physical inertias,
                        /// a mimic in a fixed joint) instead of generating from it as given.
                    }
                    info {
                        /// Refuse a URDF that loads only with warnings.
                    }
                }
            }

            /// Gravity in the base frame, m/s².
            gravity: [f64; 3] {
                default [0.0, 0.0, -9.81];
                setting Gravity "Options::gravity";
                builder {
                    "Builder::gravity([X, Y, Z])"
                    /// Gravity in the base frame; default `[0, 0, -9.81]`.
                    fn gravity(g: [f64; 3]) set g;
                }
                golden { "gravity" |o| o.gravity = [0.5, -9.81, 1.25] }
                cli {
                    "--gravity X Y Z"
                    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"], allow_negative_numbers = true)]
                    gravity: Option<Vec<f64>> => |o, v| {
                        if let Some(g) = v {
                            o.gravity = [g[0], g[1], g[2]];
                        }
                    };
                    generate {
                        /// Gravity in the base frame, m/s².
                    }
                }
            }

            /// Emit code that compiles under `#![no_std]`: `libm` for the square
            /// roots and, with [`Options::fast_trig`] off, for sin/cos (with it on,
            /// the default, the module carries its own `sincos` and needs only `core`
            /// unless a function takes a square root).
            no_std: bool {
                default false;
                setting NoStd "Options::no_std";
                builder {
                    "Builder::no_std(true)"
                    /// Emit code for `#![no_std]` crates: `libm` for square roots and, with
                    /// fast trig off, for sin/cos (which the crate then depends on); with the
                    /// default fast trig the module's own `sincos` needs only `core`.
                    fn no_std(yes: bool) set yes;
                }
                golden { "no_std" |o| o.no_std = true }
                cli {
                    "--no-std"
                    #[arg(long)]
                    no_std: bool => |o, v| o.no_std = v;
                    generate {
                        /// Emit code for #![no_std] crates (libm for square roots, and for sin/cos
                        /// only with the library's fast trig off; by default the module carries its own sincos).
                    }
                }
            }

            /// The float type of the module: every argument, result, constant and
            /// operation in `f64` (the default) or `f32`, for FPUs without double
            /// precision. An `f32` module carries a single-precision `sincos` and
            /// uses `libm`'s `f32` functions (`sqrtf`) under `no_std`.
            scalar: $crate::ScalarType {
                default $crate::ScalarType::F64;
                setting Scalar "Options::scalar";
                builder {
                    "Builder::scalar(ScalarType::F32)"
                    /// The module's float type: [`ScalarType::F64`](crate::ScalarType::F64) (default) or
                    /// [`ScalarType::F32`](crate::ScalarType::F32), every operation in single precision.
                    fn scalar(scalar: $crate::ScalarType) set scalar;
                }
                golden { "f32" |o| o.scalar = $crate::ScalarType::F32 }
                cli {
                    "--scalar f32"
                    #[arg(long, value_name = "TYPE", default_value = "f64", value_parser = $crate::options::parse_scalar)]
                    scalar: $crate::ScalarType => |o, v| o.scalar = v;
                    generate {
                        /// Float type of the module: f64 (default) or f32 (every argument, result,
                        /// constant and operation in single precision, for FPUs without f64).
                    }
                }
            }

            /// Emit dynamics (M, Γ, C, g, ID, FD, energies), not only kinematics.
            dynamics: bool {
                default true;
                setting Dynamics "Options::dynamics = false";
                builder {
                    "Builder::kinematics_only()"
                    /// Kinematics only (no M, Γ, C, g, ID, FD, energies).
                    fn kinematics_only() set false;
                }
                golden { "kinematics_only" |o| o.dynamics = false }
                cli {
                    "--kinematics-only"
                    #[arg(long)]
                    kinematics_only: bool => |o, v| o.dynamics = !v;
                    generate {
                        /// Kinematics only: no dynamics functions.
                    }
                }
            }

            /// Functions not to emit (and not to build). Christoffel symbols and the
            /// Coriolis matrix grow with n³ and dominate generation and compile time
            /// of long chains: skip them where they are not used.
            skip: Vec<$crate::Function> {
                default Vec::new();
                setting Skip "Options::skip";
                builder {
                    "Builder::skip(FUNCTION)"
                    /// Does not emit `function` (call several times to skip several), e.g.
                    /// [`Function::Christoffel`](crate::Function::Christoffel) and
                    /// [`Function::CoriolisMatrix`](crate::Function::CoriolisMatrix) for long chains,
                    /// whose n³ size dominates generation and compile time.
                    fn skip(function: $crate::Function) push_unique function;
                }
                golden {
                    "skip"
                    |o| o.skip = vec![$crate::Function::Christoffel, $crate::Function::CoriolisMatrix]
                }
                cli {
                    "--skip FUNCTION"
                    #[arg(long, value_delimiter = ',', value_name = "FUNCTION", value_parser = $crate::options::parse_function)]
                    skip: Vec<$crate::Function> => |o, v| o.skip = v;
                    generate {
                        /// Functions not to emit, comma-separated (e.g. `christoffel,coriolis_matrix`).
                    }
                    info {
                        /// Functions not to generate, comma-separated (e.g. `christoffel,coriolis_matrix`).
                    }
                }
            }

            /// How the Coriolis matrix is formed (the same matrix either way).
            coriolis: $crate::CoriolisForm {
                default $crate::CoriolisForm::Auto;
                setting Coriolis "Options::coriolis";
                builder {
                    "Builder::coriolis(FORM)"
                    /// How the Coriolis matrix is formed (default [`CoriolisForm::Auto`](crate::CoriolisForm::Auto):
                    /// the form with fewest operations for this robot; name
                    /// [`CoriolisForm::Christoffel`](crate::CoriolisForm::Christoffel),
                    /// [`CoriolisForm::Momentum`](crate::CoriolisForm::Momentum) or
                    /// [`CoriolisForm::Composite`](crate::CoriolisForm::Composite) to override).
                    fn coriolis(form: $crate::CoriolisForm) set form;
                }
                golden { "coriolis_momentum" |o| o.coriolis = $crate::CoriolisForm::Momentum }
                cli {
                    "--coriolis FORM"
                    #[arg(long, value_enum, default_value_t = CoriolisArg::Auto)]
                    coriolis: CoriolisArg => |o, v| o.coriolis = v.into();
                    generate {
                        /// How to form the Coriolis matrix: from the Christoffel symbols (O(n³)
                        /// expressions), from the momentum M q̇ (O(n²)) or from the subtrees'
                        /// composite inertias (O(n·d)); by default whichever takes fewest
                        /// operations for this robot. A floating base takes composite, or by
                        /// default the cheaper of composite and body by body; christoffel and
                        /// momentum, which assume q̇ = v, are refused there.
                    }
                    info {
                        /// How to form the Coriolis matrix: from the Christoffel symbols (O(n³)
                        /// expressions), from the momentum M q̇ (O(n²)) or from the subtrees'
                        /// composite inertias (O(n·d)); by default whichever takes fewest
                        /// operations for this robot. A floating base takes composite, or by
                        /// default the cheaper of composite and body by body; christoffel and
                        /// momentum, which assume q̇ = v, are refused there.
                    }
                }
            }

            /// Split emitted functions above this many statements (at least 1), into parts of at
            /// most this many and at most [`PART_STATEMENTS`](crate::emit::PART_STATEMENTS) (800).
            max_statements: usize {
                default $crate::emit::EmitOptions::default().max_statements;
                setting MaxStatements "Options::max_statements";
                builder {
                    "Builder::max_statements(N)"
                    /// Largest emitted function body before it is split into parts (of at
                    /// most this many statements and at most 800; at least 1).
                    fn max_statements(n: usize) set n;
                }
                golden { "max_statements_64" |o| o.max_statements = 64 }
                cli {
                    "--max-statements N"
                    #[arg(long, default_value_t = $crate::Options::default().max_statements,
                          value_parser = $crate::options::parse_max_statements)]
                    max_statements: usize => |o, v| o.max_statements = v;
                    generate {
                        /// Split emitted functions above this many statements (at least 1), into parts of at most this many and at most 800.
                    }
                }
            }

            /// Also emit a `batch` submodule with every function over this many
            /// configurations at once, in structure-of-arrays form (2, 4 or 8; see
            /// [`crate::batch`]). `None` (the default) emits none.
            lanes: Option<usize> {
                default None;
                setting Lanes "Options::lanes";
                builder {
                    "Builder::lanes(L)"
                    /// Also emit a `batch` submodule: every function over `lanes`
                    /// configurations at once, in structure-of-arrays form (2, 4 or 8; see
                    /// [`crate::batch`]). Default: none.
                    fn lanes(lanes: usize) set Some(lanes);
                }
                golden { "lanes_4" |o| o.lanes = Some(4) }
                cli {
                    "--lanes L"
                    #[arg(long, value_name = "L", value_parser = $crate::options::parse_lanes)]
                    lanes: Option<usize> => |o, v| o.lanes = v;
                    generate {
                        /// Also emit a `batch` submodule with every function over L
                        /// configurations at once, structure of arrays (L = 2, 4 or 8).
                    }
                }
            }

            /// Armature (reflected rotor inertia, `J_rotor · gear_ratio²`; kg·m², or kg
            /// for a prismatic joint) per joint, `(joint, value)`, applied to the model
            /// in order before it is lowered ([`Options::apply_armature`]): it adds to
            /// `M`'s diagonal entry of each of the joint's degrees of freedom, and so
            /// to inverse and forward dynamics and the kinetic energy
            /// ([`Joint::armature`](symdyn_model::Joint::armature)). The name `*`
            /// stands for every joint with coordinates of its own (not the
            /// free-flyer, not mimic joints). Empty (the default): the model's own.
            armature: Vec<(String, f64)> {
                default Vec::new();
                setting Armature "Options::armature";
                builder {
                    "Builder::armature(\"JOINT\", VALUE)"
                    /// Sets `joint`'s armature (reflected rotor inertia, kg·m² or kg for a
                    /// prismatic joint; `"*"` for every joint with coordinates of its own);
                    /// call several times for several joints, later calls win.
                    fn armature(joint: &str, value: f64) push (joint.to_string(), value);
                }
                golden { "armature" |o| o.armature = vec![("*".to_string(), 0.05)] }
                cli {
                    "--armature JOINT=VALUE"
                    #[arg(long = "armature", value_name = "JOINT=VALUE", value_parser = $crate::options::parse_armature)]
                    armature: Vec<(String, f64)> => |o, v| o.armature = v;
                    generate {
                        /// Armature of a joint (reflected rotor inertia J_rotor · gear², kg·m², kg
                        /// for a prismatic joint), added to the mass matrix's diagonal; repeat for
                        /// several joints; `*=VALUE` for every joint with coordinates of its own.
                    }
                }
            }

            /// Use the module's own branch-free `sincos` rather than `f64::sin_cos`.
            fast_trig: bool {
                default true;
                setting FastTrig "Options::fast_trig";
                golden { "libm_trig" |o| o.fast_trig = false }
            }

            /// Refuse robots with more moving joints than this.
            max_dof: usize {
                default $crate::generate::DEFAULT_MAX_DOF;
                setting MaxDof "Options::max_dof";
                // The limit changes no module that it lets through.
            }
        }
    };
}

/// `$opts.$field` changed as a Builder setter's action says: `set` assigns,
/// `push` appends, `push_unique` appends what is not there yet.
macro_rules! builder_action {
    ($place:expr, set, $value:expr) => {
        $place = $value
    };
    ($place:expr, push, $value:expr) => {
        $place.push($value)
    };
    ($place:expr, push_unique, $value:expr) => {{
        let value = $value;
        if !$place.contains(&value) {
            $place.push(value);
        }
    }};
}

/// The library's side of the table: [`Options`], [`Setting`], the Builder's
/// setters and [`Options::EXAMPLES`].
macro_rules! define_options {
    ($(
        $(#[doc = $doc:literal])*
        $field:ident: $ty:ty {
            default $default:expr;
            setting $setting:ident $words:literal;
            $(builder $builder:tt)?
            $(golden $golden:tt)?
            $(cli $cli:tt)?
        }
    )*) => {
        /// What to generate and how. Every field is an entry of
        /// [`option_table!`](crate::option_table), which also gives its default,
        /// its [`Builder`](crate::Builder) method and its command-line flag.
        ///
        /// The base is the model's, not an option: a model loaded with a
        /// floating base ([`Model::is_floating`](symdyn_model::Model::is_floating))
        /// gets a floating-base module. Where the generator loads the URDF
        /// itself, [`Builder::floating_base`](crate::Builder::floating_base)
        /// (and the command line's `--floating-base`) chooses how.
        #[derive(Clone, Debug)]
        pub struct Options {
            $(
                $(#[doc = $doc])*
                pub $field: $ty,
            )*
        }

        impl Default for Options {
            fn default() -> Self {
                Self {
                    $($field: $default,)*
                }
            }
        }

        /// A field of [`Options`], named as data: an error that an option
        /// resolves or that an option caused says which, and each interface
        /// shows it in its own words ([`option_words`](Self::option_words),
        /// [`builder_words`](Self::builder_words), the command line's flags).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[non_exhaustive]
        pub enum Setting {
            $(
                #[doc = concat!("[`Options::", stringify!($field), "`].")]
                $setting,
            )*
        }

        impl Setting {
            /// Every option, in the table's order.
            pub const ALL: &'static [Setting] = &[$(Setting::$setting),*];

            /// The field's identifier: `max_statements`.
            pub fn field(self) -> &'static str {
                match self {
                    $(Setting::$setting => stringify!($field),)*
                }
            }

            /// How [`Options`] is told to change it: `Options::tips`,
            /// `Options::dynamics = false`.
            pub fn option_words(self) -> &'static str {
                match self {
                    $(Setting::$setting => $words,)*
                }
            }

            /// The [`Builder`](crate::Builder) method that sets it
            /// (`kinematics_only` for [`Setting::Dynamics`]); `None` for an
            /// option the Builder does not offer.
            pub fn builder_method(self) -> Option<&'static str> {
                match self {
                    $(Setting::$setting => define_options!(@method $($builder)?),)*
                }
            }

            /// How the Builder is told to change it: `Builder::tip("LINK")`,
            /// `Builder::kinematics_only()`; an option the Builder does not
            /// offer is named as [`option_words`](Self::option_words) names it.
            pub fn builder_words(self) -> &'static str {
                match self {
                    $(Setting::$setting => define_options!(@builder_words $words $($builder)?),)*
                }
            }
        }

        impl Options {
            /// One value of each option that changes a fixed-base module by
            /// itself: the option, a label, and the change from the default.
            /// The golden test generates every robot with each, one at a time.
            pub const EXAMPLES: &'static [(Setting, &'static str, fn(&mut Options))] = &[
                $($(define_options!(@golden $setting $golden),)?)*
            ];
        }

        /// The setters, one per option that the Builder offers.
        impl crate::builder::Builder {
            $($(define_options!(@setter $field $builder);)?)*
        }
    };
    (@method) => {
        None
    };
    (@method { $words:literal $(#[doc = $d:literal])* fn $method:ident $($rest:tt)* }) => {
        Some(stringify!($method))
    };
    (@builder_words $options:literal) => {
        $options
    };
    (@builder_words $options:literal { $words:literal $($rest:tt)* }) => {
        $words
    };
    (@golden $setting:ident { $label:literal $example:expr }) => {
        (Setting::$setting, $label, $example)
    };
    (@setter $field:ident {
        $words:literal
        $(#[doc = $d:literal])*
        fn $method:ident($($arg:ident: $arg_ty:ty),*) $action:ident $value:expr;
    }) => {
        $(#[doc = $d])*
        pub fn $method(mut self, $($arg: $arg_ty),*) -> Self {
            builder_action!(self.options.$field, $action, $value);
            self
        }
    };
}

option_table!(define_options);

/// An option out of its range: which one, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutOfRange {
    /// The option.
    pub setting: Setting,
    /// What is wrong with its value, for people.
    pub problem: String,
}

impl Options {
    /// Checks the options that have a range: [`Options::max_statements`] at
    /// least 1, [`Options::lanes`] 2, 4 or 8. The generator, the Builder and
    /// the command line refuse with these words.
    ///
    /// # Errors
    /// The first option out of range.
    pub fn check(&self) -> Result<(), OutOfRange> {
        check_max_statements(self.max_statements).map_err(|problem| OutOfRange {
            setting: Setting::MaxStatements,
            problem,
        })?;
        if let Some(l) = self.lanes {
            check_lanes(l).map_err(|problem| OutOfRange {
                setting: Setting::Lanes,
                problem,
            })?;
        }
        for (joint, value) in &self.armature {
            check_armature(joint, *value).map_err(|problem| OutOfRange {
                setting: Setting::Armature,
                problem,
            })?;
        }
        Ok(())
    }

    /// Sets [`Options::armature`] on `model`, entry by entry in order (`*`:
    /// every joint with coordinates of its own), as [`generate`](crate::generate)
    /// does before lowering; [`lower`](crate::lower) takes the model as it is
    /// and refuses one that this would change.
    ///
    /// # Errors
    /// A value out of range ([`Options::check`]), or a name that is no moving
    /// joint of the model (the message names the nearest) or is the free-flyer.
    pub fn apply_armature(&self, model: &mut Model) -> Result<(), GenerateError> {
        for (joint, value) in &self.armature {
            check_armature(joint, *value).map_err(|problem| {
                GenerateError::new(
                    &model.source,
                    format!("joint \"{}\"", joint.escape_debug()),
                    GenerateErrorKind::InvalidOption,
                    format!("Options::armature: {problem}"),
                )
            })?;
            if joint == ALL_JOINTS {
                let names: Vec<String> = model
                    .independent_joints()
                    .filter(|j| j.kind != symdyn_model::JointKind::FreeFlyer)
                    .map(|j| j.name.clone())
                    .collect();
                for name in names {
                    model.set_armature(&name, *value)?;
                }
            } else {
                model.set_armature(joint, *value)?;
            }
        }
        Ok(())
    }
}

/// The name in [`Options::armature`] that stands for every joint with
/// coordinates of its own.
pub const ALL_JOINTS: &str = "*";

fn check_armature(joint: &str, value: f64) -> Result<(), String> {
    if joint.is_empty() {
        return Err("the joint name is empty".into());
    }
    if !value.is_finite() || value < 0.0 {
        return Err(format!(
            "armature {value} of joint \"{}\": it must be finite and ≥ 0",
            joint.escape_debug()
        ));
    }
    Ok(())
}

/// One entry of [`Options::armature`] from text, `JOINT=VALUE` (a command
/// line's `--armature`), checked as [`Options::check`] does.
///
/// # Errors
/// No `=`, an empty name, a value that is not a number, negative or not finite.
pub fn parse_armature(s: &str) -> Result<(String, f64), String> {
    let Some((joint, value)) = s.rsplit_once('=') else {
        return Err(format!(
            "\"{}\" is not JOINT=VALUE (e.g. elbow=0.05, or *=0.05 for every joint)",
            s.escape_debug()
        ));
    };
    let joint = joint.trim();
    let value: f64 = value.trim().parse().map_err(|e| {
        format!(
            "the armature \"{}\" of joint \"{}\" is not a number: {e}",
            value.trim().escape_debug(),
            joint.escape_debug()
        )
    })?;
    check_armature(joint, value)?;
    Ok((joint.to_string(), value))
}

fn check_max_statements(n: usize) -> Result<usize, String> {
    if n == 0 {
        Err("must be at least 1 (it is the largest function body before splitting)".into())
    } else {
        Ok(n)
    }
}

fn check_lanes(l: usize) -> Result<usize, String> {
    if crate::batch::LANES.contains(&l) {
        Ok(l)
    } else {
        Err(format!(
            "{l} lanes: a batched module has 2, 4 or 8 lanes (8 fill an AVX-512 register, 4 an AVX2 one)"
        ))
    }
}

/// [`Options::max_statements`] from text (a command line's), checked as
/// [`Options::check`] does.
///
/// # Errors
/// Not a number, or 0.
pub fn parse_max_statements(s: &str) -> Result<usize, String> {
    let n = s.trim().parse::<usize>().map_err(|e| e.to_string())?;
    check_max_statements(n)
}

/// One value of [`Options::lanes`] from text, checked as [`Options::check`] does.
///
/// # Errors
/// Not a number, or not 2, 4 or 8.
pub fn parse_lanes(s: &str) -> Result<usize, String> {
    let l = s.trim().parse::<usize>().map_err(|e| e.to_string())?;
    check_lanes(l)
}

/// [`Options::scalar`] from text: `f64` or `f32`.
///
/// # Errors
/// Any other name.
pub fn parse_scalar(s: &str) -> Result<crate::ScalarType, String> {
    s.parse()
}

/// A [`Function`] by name, trimmed, so that a list written
/// `"christoffel, coriolis_matrix"` splits as well as without the space.
///
/// # Errors
/// An unknown name (the message suggests the nearest).
pub fn parse_function(s: &str) -> Result<Function, String> {
    s.trim().parse()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_option_has_one_setting_and_its_words() {
        assert_eq!(Setting::ALL.len(), 15);
        for &s in Setting::ALL {
            assert!(s.option_words().starts_with("Options::"), "{s:?}");
            assert!(s.option_words()[9..].starts_with(s.field()), "{s:?}");
            match s.builder_method() {
                Some(m) => assert!(s.builder_words().starts_with(&format!("Builder::{m}("))),
                None => assert_eq!(s.builder_words(), s.option_words()),
            }
        }
        assert_eq!(Setting::Dynamics.builder_method(), Some("kinematics_only"));
        assert_eq!(Setting::MaxDof.builder_method(), None);
    }

    #[test]
    fn examples_change_their_option() {
        let default = format!("{:?}", Options::default());
        let mut labels = Vec::new();
        for (_, label, set) in Options::EXAMPLES {
            let mut o = Options::default();
            set(&mut o);
            assert_ne!(format!("{o:?}"), default, "{label}");
            labels.push(*label);
        }
        let n = labels.len();
        labels.sort_unstable();
        labels.dedup();
        assert_eq!(labels.len(), n, "labels are unique");
    }

    #[test]
    fn ranges() {
        assert!(Options::default().check().is_ok());
        let zero = Options {
            max_statements: 0,
            ..Options::default()
        };
        assert_eq!(zero.check().unwrap_err().setting, Setting::MaxStatements);
        let three = Options {
            lanes: Some(3),
            ..Options::default()
        };
        let e = three.check().unwrap_err();
        assert_eq!(e.setting, Setting::Lanes);
        assert!(e.problem.contains("2, 4 or 8"), "{}", e.problem);
        assert_eq!(parse_lanes(" 4 "), Ok(4));
        assert!(parse_max_statements("0").is_err());
        assert_eq!(parse_function(" fk"), Ok(Function::Fk));
    }
}
