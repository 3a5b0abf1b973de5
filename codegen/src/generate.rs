//! Model → Rust module source: which functions, their names, the header.

use std::collections::HashSet;

use nalgebra::Vector3;
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use symdyn_model::{Model, ModelError, ModelErrorKind};

use crate::emit::{Dim, EmitOptions, FnSpec, FnStats, emit_function, f64_lit};
use crate::kinematics::{ARG_Q, ARG_QD, ARG_QDD, ARG_TAU, SymModel};
use crate::{christoffel, crba, energy, forward_dynamics, rnea};

/// The generator's version, written into every header.
pub const GENERATOR_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Largest robot the generator accepts by default; Christoffel symbols grow
/// with n³ and compile time with the square of function size. Measured on a
/// serial chain (release build, 2-core VM): 32 joints take 7 s and 1.3 GB and
/// emit 0.4 M lines; 64 joints take 74 s and 10.5 GB and emit 4.2 M lines.
pub const DEFAULT_MAX_DOF: usize = 64;

/// Hard limit whatever [`Options::max_dof`] says: joint indices are stored in 16 bits.
pub const HARD_MAX_DOF: usize = u16::MAX as usize;

/// What to generate and how.
#[derive(Clone, Debug)]
pub struct Options {
    /// Tip links; empty means the model's single leaf.
    pub tips: Vec<String>,
    /// Gravity in the base frame, m/s².
    pub gravity: [f64; 3],
    /// Emit `libm` calls so the module compiles under `#![no_std]`.
    pub no_std: bool,
    /// Split emitted functions above this many statements.
    pub max_statements: usize,
    /// Refuse robots with more moving joints than this.
    pub max_dof: usize,
    /// Emit dynamics (M, Γ, C, g, ID, FD, energies), not only kinematics.
    pub dynamics: bool,
    /// Use the module's own branch-free `sincos` rather than `f64::sin_cos`.
    pub fast_trig: bool,
    /// Functions not to emit (and not to build). Christoffel symbols and the
    /// Coriolis matrix grow with n³ and dominate generation and compile time
    /// of long chains: skip them where they are not used.
    pub skip: Vec<Function>,
    /// How the Coriolis matrix is formed (the same matrix either way).
    pub coriolis: CoriolisForm,
}

/// How `coriolis_matrix` is built; both give the Christoffel-consistent `C`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CoriolisForm {
    /// `C_ij = Σ_k Γ_ijk q̇_k` from the Christoffel symbols: O(n³) expressions,
    /// shared with `christoffel` when both are emitted. The default.
    #[default]
    Christoffel,
    /// `C = ½(Ṁ + ∂p/∂q − (∂p/∂q)ᵀ)` with the momentum `p = M q̇`: O(n²)
    /// expressions, for long chains.
    Momentum,
}

/// A generated function, by its emitted name (for [`Options::skip`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    /// `fk` (and `fk_<tip>`).
    Fk,
    /// `jacobian` (and `jacobian_<tip>`).
    Jacobian,
    /// `fk_jacobian` (and `fk_jacobian_<tip>`).
    FkJacobian,
    /// `mass_matrix`.
    MassMatrix,
    /// `christoffel`.
    Christoffel,
    /// `coriolis_matrix`.
    CoriolisMatrix,
    /// `gravity`.
    Gravity,
    /// `inverse_dynamics`.
    InverseDynamics,
    /// `forward_dynamics`.
    ForwardDynamics,
    /// `kinetic_energy`.
    KineticEnergy,
    /// `potential_energy`.
    PotentialEnergy,
}

impl Function {
    /// Every function, in emission order.
    pub const ALL: [Function; 11] = [
        Function::Fk,
        Function::Jacobian,
        Function::FkJacobian,
        Function::MassMatrix,
        Function::Christoffel,
        Function::CoriolisMatrix,
        Function::Gravity,
        Function::InverseDynamics,
        Function::ForwardDynamics,
        Function::KineticEnergy,
        Function::PotentialEnergy,
    ];

    /// The emitted name (`mass_matrix`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Function::Fk => "fk",
            Function::Jacobian => "jacobian",
            Function::FkJacobian => "fk_jacobian",
            Function::MassMatrix => "mass_matrix",
            Function::Christoffel => "christoffel",
            Function::CoriolisMatrix => "coriolis_matrix",
            Function::Gravity => "gravity",
            Function::InverseDynamics => "inverse_dynamics",
            Function::ForwardDynamics => "forward_dynamics",
            Function::KineticEnergy => "kinetic_energy",
            Function::PotentialEnergy => "potential_energy",
        }
    }
}

impl std::fmt::Display for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Function {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Function::ALL
            .iter()
            .copied()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
                format!(
                    "unknown function \"{s}\"; functions are: {}",
                    names.join(", ")
                )
            })
    }
}

impl Default for Options {
    fn default() -> Self {
        Self {
            tips: Vec::new(),
            gravity: [0.0, 0.0, -9.81],
            no_std: false,
            max_statements: EmitOptions::default().max_statements,
            max_dof: DEFAULT_MAX_DOF,
            dynamics: true,
            fast_trig: true,
            skip: Vec::new(),
            coriolis: CoriolisForm::default(),
        }
    }
}

/// A generated module: its source and per-function statistics.
#[derive(Clone, Debug)]
pub struct Generated {
    /// Formatted Rust source of the module.
    pub source: String,
    /// Statistics of every emitted public function, in emission order.
    pub functions: Vec<FnStats>,
    /// Degrees of freedom.
    pub dof: usize,
}

const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "union", "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final",
    "macro", "override", "priv", "try", "typeof", "unsized", "virtual", "yield",
];

/// A Rust identifier made from arbitrary text: lowercase ASCII letters,
/// digits and `_`; anything else becomes `_`; never a keyword, never empty,
/// never starting with a digit.
pub fn sanitize_ident(name: &str) -> String {
    let mut s = String::with_capacity(name.len());
    for ch in name.chars() {
        let c = if ch.is_ascii_alphanumeric() {
            ch.to_ascii_lowercase()
        } else {
            '_'
        };
        if c == '_' && s.ends_with('_') {
            continue;
        }
        s.push(c);
    }
    let s = s.trim_matches('_').to_string();
    let mut s = if s.is_empty() { "link".to_string() } else { s };
    if s.as_bytes()[0].is_ascii_digit() {
        s.insert_str(0, "l_");
    }
    if KEYWORDS.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

/// Text safe inside a `//` or `///` comment: printable ASCII only (control
/// characters, quotes and everything non-ASCII escaped as `\u{..}`), and no
/// backtick, so a name cannot close the code span it is shown in.
fn comment_safe(s: &str) -> String {
    s.escape_default().to_string().replace('`', "\\u{60}")
}

/// Refuses to emit a function that uses a non-finite constant: `format!` would
/// print it as `inf` or `NaN`, an identifier, and the module would not compile.
fn check_constants(model: &Model, sm: &SymModel, spec: &FnSpec) -> Result<(), ModelError> {
    let live = sm.g.live(&spec.outputs);
    let bad = live.iter().enumerate().any(|(i, &l)| {
        l && sm
            .g
            .value(crate::expr::Id::from_index(i))
            .is_some_and(|x| !x.is_finite())
    });
    if !bad {
        return Ok(());
    }
    if spec.name == "forward_dynamics" {
        return Err(ModelError::new(
            &model.source,
            "robot",
            ModelErrorKind::SingularMassMatrix,
            format!(
                "the mass matrix is singular: {}, so forward dynamics cannot be generated; give the links <inertial> elements or generate kinematics only (--kinematics-only)",
                massless_phrase(model)
            ),
        ));
    }
    Err(ModelError::new(
        &model.source,
        "robot",
        ModelErrorKind::NonFinite,
        format!(
            "function `{}` would contain a constant that overflows a 64-bit float (inf or NaN): the numbers in the URDF are too large",
            spec.name
        ),
    ))
}

/// Joints whose subtree has no mass and no inertia: `M[k][k]` is zero for every `q`.
fn massless_flags(model: &Model) -> Vec<bool> {
    let n = model.dof();
    let mut heavy = vec![false; n];
    for k in (0..n).rev() {
        let i = &model.joints[k].inertia;
        if i.mass > 0.0 || i.inertia.iter().any(|&x| x != 0.0) {
            heavy[k] = true;
        }
        if heavy[k]
            && let Some(p) = model.joints[k].parent
        {
            heavy[p] = true;
        }
    }
    heavy.iter().map(|h| !h).collect()
}

fn massless_phrase(model: &Model) -> String {
    let names: Vec<String> = massless_flags(model)
        .iter()
        .zip(&model.joints)
        .filter(|(m, _)| **m)
        .map(|(_, j)| format!("\"{}\"", j.name.escape_debug()))
        .collect();
    match names.len() {
        0 => "a joint moves no mass and no inertia about its axis".to_string(),
        1 => format!(
            "joint {} moves no mass and no inertia about its axis",
            names[0]
        ),
        k if k <= 8 => format!(
            "joints {} move no mass and no inertia about their axes",
            names.join(", ")
        ),
        k => format!(
            "joints {} and {} more move no mass and no inertia about their axes",
            names[..8].join(", "),
            k - 8
        ),
    }
}

/// A model lowered to expressions: the graph and every function's outputs,
/// before emission. [`Lowered::eval`] interprets a function numerically, which
/// lets tests check the expressions on robots that are never compiled.
pub struct Lowered<'m> {
    /// The graph with all expressions.
    pub sm: SymModel<'m>,
    /// The functions to emit, in order.
    pub specs: Vec<FnSpec>,
    /// The tip frames, first is the default.
    pub tips: Vec<symdyn_model::LinkFrame>,
}

impl Lowered<'_> {
    /// Evaluates function `name` with argument arrays `args` (in the order of
    /// its signature); outputs flattened row-major. `None` for an unknown name.
    pub fn eval(&self, name: &str, args: &[&[f64]]) -> Option<Vec<f64>> {
        let spec = self.specs.iter().find(|s| s.name == name)?;
        Some(self.sm.g.eval(&spec.outputs, |input| {
            let pos = spec
                .args
                .iter()
                .position(|&a| a == input.arg)
                .expect("input of a declared argument");
            args[pos][input.index as usize]
        }))
    }
}

/// Lowers `model` into expressions for every function `opts` asks for.
pub fn lower<'m>(model: &'m Model, opts: &Options) -> Result<Lowered<'m>, ModelError> {
    let n = model.dof();
    if n == 0 {
        return Err(ModelError::new(
            &model.source,
            "robot",
            ModelErrorKind::NoMovingJoints,
            "has no moving joints: there is nothing to generate",
        ));
    }
    let max_dof = opts.max_dof.min(HARD_MAX_DOF);
    if n > max_dof {
        return Err(ModelError::new(
            &model.source,
            "robot",
            ModelErrorKind::TooLarge,
            format!(
                "has {n} moving joints, more than the generator's limit of {max_dof}: generated code grows with the cube of the joint count (the library's Options::max_dof raises the limit, up to {HARD_MAX_DOF})"
            ),
        ));
    }
    if !opts.gravity.iter().all(|x| x.is_finite()) {
        return Err(ModelError::new(
            &model.source,
            "option gravity",
            ModelErrorKind::NonFinite,
            format!(
                "[{}, {}, {}] is not finite; give three finite numbers in m/s²",
                opts.gravity[0], opts.gravity[1], opts.gravity[2]
            ),
        ));
    }
    let tips: Vec<_> = if opts.tips.is_empty() {
        vec![model.tip(None)?.clone()]
    } else {
        let mut seen = HashSet::new();
        let mut v = Vec::new();
        for t in &opts.tips {
            if seen.insert(t.as_str()) {
                v.push(model.tip(Some(t))?.clone());
            }
        }
        v
    };
    let gravity = Vector3::from(opts.gravity);
    let mut sm = SymModel::new(model);
    let mut specs: Vec<FnSpec> = Vec::new();

    // Kinematics, per tip.
    let mut used = HashSet::new();
    let tip_idents: Vec<String> = tips
        .iter()
        .map(|t| {
            let base = sanitize_ident(&t.link);
            // `self_` + `_2` would be `self__2`, which rustc's non_snake_case
            // lint rejects; number the stem instead: `self_2`.
            let stem = base.trim_end_matches('_');
            let mut name = base.clone();
            let mut k = 2;
            while !used.insert(name.clone()) {
                name = format!("{stem}_{k}");
                k += 1;
            }
            name
        })
        .collect();
    let want = |f: Function| !opts.skip.contains(&f);
    for (t, tip) in tips.iter().enumerate() {
        let fk = sm.fk(tip);
        let jac = sm.jacobian(tip);
        let tip_doc = format!("`{}`", comment_safe(&tip.link));
        let mut jac_rows = Vec::with_capacity(6 * n);
        for r in 0..6 {
            for col in &jac {
                jac_rows.push(col[r]);
            }
        }
        let mut names = Vec::new();
        if t == 0 {
            names.push((String::new(), true));
        }
        if tips.len() > 1 {
            names.push((format!("_{}", tip_idents[t]), false));
        }
        for (suffix, _first) in names {
            if want(Function::Fk) {
                specs.push(FnSpec {
                    name: format!("fk{suffix}"),
                    doc: vec![
                        format!(" Base → {tip_doc} pose: 4×4 homogeneous matrix, row-major."),
                        String::new(),
                    ],
                    args: vec![ARG_Q],
                    shape: vec![vec![Dim::Lit(4), Dim::Lit(4)]],
                    outputs: fk.iter().flatten().copied().collect(),
                });
            }
            if want(Function::Jacobian) {
                specs.push(FnSpec {
                    name: format!("jacobian{suffix}"),
                    doc: vec![
                        format!(" Geometric Jacobian of {tip_doc}: rows `vx vy vz wx wy wz` (velocity of the"),
                        " tip origin and angular velocity, both in base axes), one column per joint.".into(),
                        String::new(),
                    ],
                    args: vec![ARG_Q],
                    shape: vec![vec![Dim::Lit(6), Dim::Dof]],
                    outputs: jac_rows.clone(),
                });
            }
            if want(Function::FkJacobian) {
                specs.push(FnSpec {
                    name: format!("fk_jacobian{suffix}"),
                    doc: vec![
                        format!(" [`fk{suffix}`] and [`jacobian{suffix}`] of {tip_doc} together, sharing their"),
                        " common subexpressions (what a Jacobian IK step needs).".into(),
                        String::new(),
                    ],
                    args: vec![ARG_Q],
                    shape: vec![vec![Dim::Lit(4), Dim::Lit(4)], vec![Dim::Lit(6), Dim::Dof]],
                    outputs: fk.iter().flatten().copied().chain(jac_rows.iter().copied()).collect(),
                });
            }
        }
    }

    if opts.dynamics {
        let zeros = vec![sm.g.zero(); n];
        let need_gamma = want(Function::Christoffel)
            || (want(Function::CoriolisMatrix) && opts.coriolis == CoriolisForm::Christoffel);
        let need_m = need_gamma || want(Function::MassMatrix) || want(Function::ForwardDynamics);
        let m = if need_m {
            crba::mass_matrix(&mut sm)
        } else {
            Vec::new()
        };
        if want(Function::MassMatrix) {
            specs.push(FnSpec {
                name: "mass_matrix".into(),
                doc: vec![
                    " Joint-space mass matrix `M(q)` (symmetric positive definite).".into(),
                    String::new(),
                ],
                args: vec![ARG_Q],
                shape: vec![vec![Dim::Dof, Dim::Dof]],
                outputs: m.iter().flatten().copied().collect(),
            });
        }
        let gamma = if need_gamma {
            christoffel::christoffel(&mut sm, &m)
        } else {
            Vec::new()
        };
        if want(Function::Christoffel) {
            specs.push(FnSpec {
                name: "christoffel".into(),
                doc: vec![
                    " Christoffel symbols of the first kind,".into(),
                    " `Γ[i][j][k] = ½(∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i)`.".into(),
                    String::new(),
                ],
                args: vec![ARG_Q],
                shape: vec![vec![Dim::Dof, Dim::Dof, Dim::Dof]],
                outputs: gamma.clone(),
            });
        }
        if want(Function::CoriolisMatrix) {
            let c = match opts.coriolis {
                CoriolisForm::Christoffel => christoffel::coriolis_matrix(&mut sm, &gamma),
                CoriolisForm::Momentum => christoffel::coriolis_matrix_from_momentum(&mut sm, &m),
            };
            specs.push(FnSpec {
                name: "coriolis_matrix".into(),
                doc: vec![
                    " Coriolis matrix `C[i][j] = Σ_k Γ[i][j][k]·qd[k]`, so `τ = M q̈ + C q̇ + g` and"
                        .into(),
                    " `Ṁ − 2C` is skew-symmetric.".into(),
                    String::new(),
                ],
                args: vec![ARG_Q, ARG_QD],
                shape: vec![vec![Dim::Dof, Dim::Dof]],
                outputs: c,
            });
        }
        if want(Function::Gravity) {
            let grav = rnea::rnea(&mut sm, &zeros, &zeros, &gravity);
            specs.push(FnSpec {
                name: "gravity".into(),
                doc: vec![" Gravity torques `g(q) = ∂U/∂q`.".into(), String::new()],
                args: vec![ARG_Q],
                shape: vec![vec![Dim::Dof]],
                outputs: grav,
            });
        }
        let qd = sm.qd.clone();
        let qdd = sm.qdd.clone();
        if want(Function::InverseDynamics) {
            let id = rnea::rnea(&mut sm, &qd, &qdd, &gravity);
            specs.push(FnSpec {
                name: "inverse_dynamics".into(),
                doc: vec![
                    " Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`, as an unrolled recursive"
                        .into(),
                    " Newton-Euler pass.".into(),
                    String::new(),
                ],
                args: vec![ARG_Q, ARG_QD, ARG_QDD],
                shape: vec![vec![Dim::Dof]],
                outputs: id,
            });
        }
        if want(Function::ForwardDynamics) {
            let bias = rnea::rnea(&mut sm, &qd, &zeros, &gravity);
            let tau = sm.tau.clone();
            let rhs: Vec<_> = tau
                .iter()
                .zip(&bias)
                .map(|(&t, &b)| sm.g.sub(t, b))
                .collect();
            let fd = forward_dynamics::solve_mass_matrix(&mut sm, &m, &rhs);
            specs.push(FnSpec {
                name: "forward_dynamics".into(),
                doc: vec![
                    " Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`: unrolled `Lᵀ D L` factorisation of the"
                        .into(),
                    " generated `M`, no matrix inverse.".into(),
                    String::new(),
                ],
                args: vec![ARG_Q, ARG_QD, ARG_TAU],
                shape: vec![vec![Dim::Dof]],
                outputs: fd,
            });
        }
        if want(Function::KineticEnergy) {
            let ke = energy::kinetic_energy(&mut sm);
            specs.push(FnSpec {
                name: "kinetic_energy".into(),
                doc: vec![" Kinetic energy `½ q̇ᵀ M q̇`.".into(), String::new()],
                args: vec![ARG_Q, ARG_QD],
                shape: vec![vec![]],
                outputs: vec![ke],
            });
        }
        if want(Function::PotentialEnergy) {
            let pe = energy::potential_energy(&mut sm, &gravity);
            specs.push(FnSpec {
                name: "potential_energy".into(),
                doc: vec![
                    " Potential energy `U(q)` in the gravity field, zero at the base origin."
                        .into(),
                    String::new(),
                ],
                args: vec![ARG_Q],
                shape: vec![vec![]],
                outputs: vec![pe],
            });
        }
    }

    Ok(Lowered { sm, specs, tips })
}

/// Generates the module for `model`.
pub fn generate(model: &Model, opts: &Options) -> Result<Generated, ModelError> {
    let Lowered { sm, specs, tips } = lower(model, opts)?;
    let n = model.dof();
    let emit_opts = EmitOptions {
        no_std: opts.no_std,
        max_statements: opts.max_statements,
        fast_trig: opts.fast_trig,
    };
    for spec in &specs {
        check_constants(model, &sm, spec)?;
    }
    let mut items = Vec::new();
    let mut stats = Vec::new();
    for mut spec in specs {
        let ops = sm.g.op_count(&spec.outputs);
        spec.doc.push(format!(
            " Operation count: {} add, {} mul, {} div, {} sqrt, {} sin_cos, {} neg.",
            ops.add, ops.mul, ops.div, ops.sqrt, ops.trig, ops.neg
        ));
        let (fn_items, s) = emit_function(&sm.g, &spec, n, &emit_opts);
        items.extend(fn_items);
        stats.push(s);
    }

    let constants = constants(
        model,
        &tips.iter().map(|t| t.link.as_str()).collect::<Vec<_>>(),
        &opts.gravity,
    );
    let sincos: TokenStream = if opts.fast_trig {
        crate::emit::sincos_source()
            .parse()
            .expect("sincos.rs is valid Rust")
    } else {
        TokenStream::new()
    };
    let file = quote! {
        #constants
        #sincos
    };
    let source = format_module(
        file,
        items,
        &header(
            model,
            opts,
            &tips.iter().map(|t| t.link.clone()).collect::<Vec<_>>(),
        ),
    )?;
    Ok(Generated {
        source,
        functions: stats,
        dof: n,
    })
}

fn f64_array(values: impl Iterator<Item = f64>) -> TokenStream {
    let items: Vec<TokenStream> = values
        .map(|v| {
            if v == f64::INFINITY {
                quote!(f64::INFINITY)
            } else if v == f64::NEG_INFINITY {
                quote!(f64::NEG_INFINITY)
            } else {
                f64_lit(v)
            }
        })
        .collect();
    quote!([#(#items),*])
}

fn constants(model: &Model, tips: &[&str], gravity: &[f64; 3]) -> TokenStream {
    let n = Literal::usize_unsuffixed(model.dof());
    let names: Vec<Literal> = model
        .joints
        .iter()
        .map(|j| Literal::string(&j.name))
        .collect();
    let kinds: Vec<Literal> = model
        .joints
        .iter()
        .map(|j| Literal::string(j.kind.as_str()))
        .collect();
    let q_min = f64_array(model.joints.iter().map(|j| j.lower));
    let q_max = f64_array(model.joints.iter().map(|j| j.upper));
    let vel = f64_array(model.joints.iter().map(|j| j.velocity_limit));
    let eff = f64_array(model.joints.iter().map(|j| j.effort_limit));
    let grav = f64_array(gravity.iter().copied());
    let robot = Literal::string(&model.name);
    let tip_lits: Vec<Literal> = tips.iter().map(|t| Literal::string(t)).collect();
    let ntips = Literal::usize_unsuffixed(tips.len());
    let lints = quote!(#[allow(clippy::all, clippy::pedantic, clippy::nursery)]);
    quote! {
        /// The URDF robot name.
        pub const ROBOT_NAME: &str = #robot;
        /// Degrees of freedom: the number of moving joints.
        pub const DOF: usize = #n;
        /// Joint names in model order (depth-first from the root, URDF child order).
        pub const JOINT_NAMES: [&str; DOF] = [#(#names),*];
        /// Joint types (`revolute`, `continuous`, `prismatic`).
        pub const JOINT_TYPES: [&str; DOF] = [#(#kinds),*];
        /// Lower position limits; `-INFINITY` where unbounded.
        #lints
        pub const Q_MIN: [f64; DOF] = #q_min;
        /// Upper position limits; `INFINITY` where unbounded.
        #lints
        pub const Q_MAX: [f64; DOF] = #q_max;
        /// Velocity limits from the URDF; `INFINITY` where not given.
        #lints
        pub const VELOCITY_LIMIT: [f64; DOF] = #vel;
        /// Effort limits from the URDF; `INFINITY` where not given.
        #lints
        pub const EFFORT_LIMIT: [f64; DOF] = #eff;
        /// Gravity the dynamics were generated for, base frame, m/s².
        #lints
        pub const GRAVITY: [f64; 3] = #grav;
        /// Tip links: `fk`/`jacobian` are for the first.
        pub const TIP_LINKS: [&str; #ntips] = [#(#tip_lits),*];
    }
}

fn header(model: &Model, opts: &Options, tips: &[String]) -> String {
    let file = std::path::Path::new(&model.source)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| model.source.clone());
    let mut h = String::new();
    h.push_str(&format!(
        "// Generated by symdyn-codegen {GENERATOR_VERSION}. Do not edit: regenerate instead.\n"
    ));
    h.push_str(&format!(
        "// URDF: {} (robot \"{}\")\n",
        comment_safe(&file),
        comment_safe(&model.name)
    ));
    h.push_str(&format!(
        "// Options: tips [{}], gravity [{}, {}, {}], no_std {}, dynamics {}, fast_trig {}, max_statements {}\n",
        tips.iter()
            .map(|t| comment_safe(t))
            .collect::<Vec<_>>()
            .join(", "),
        opts.gravity[0],
        opts.gravity[1],
        opts.gravity[2],
        opts.no_std,
        opts.dynamics,
        opts.fast_trig,
        opts.max_statements
    ));
    if opts.coriolis != CoriolisForm::Christoffel {
        h.push_str(&format!("// Coriolis matrix: {:?} form\n", opts.coriolis));
    }
    if !opts.skip.is_empty() {
        let skipped: Vec<&str> = opts.skip.iter().map(|f| f.name()).collect();
        h.push_str(&format!("// Skipped functions: {}\n", skipped.join(", ")));
    }
    h.push_str(&format!("// Joints ({}):\n", model.dof()));
    for (i, j) in model.joints.iter().enumerate() {
        h.push_str(&format!(
            "//   q[{i}] {} ({})\n",
            comment_safe(&j.name),
            j.kind.as_str()
        ));
    }
    h.push_str("// Conventions: SI units, radians; poses base -> tip, row-major; Jacobian rows vx vy vz wx wy wz.\n\n");
    h
}

/// The module: the (small) constants parsed from tokens, then the function
/// items, built as syntax trees by [`emit_function`], formatted by prettyplease.
fn format_module(
    tokens: TokenStream,
    functions: Vec<syn::Item>,
    header: &str,
) -> Result<String, ModelError> {
    let mut file: syn::File = syn::parse2(tokens).map_err(|e| {
        ModelError::new(
            "<generator>",
            "emitted module",
            ModelErrorKind::Parse,
            format!("internal error: {e}"),
        )
    })?;
    file.items.extend(functions);
    Ok(format!("{header}{}", prettyplease::unparse(&file)))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = r#"<robot name="two">
      <link name="base"/>
      <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
      <link name="b"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
      <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
    </robot>"#;

    #[test]
    fn function_names_round_trip() {
        for f in Function::ALL {
            assert_eq!(f.name().parse::<Function>(), Ok(f));
        }
        assert!(
            "christofel"
                .parse::<Function>()
                .unwrap_err()
                .contains("christoffel")
        );
    }

    #[test]
    fn skipped_functions_are_not_emitted_and_the_rest_is_unchanged() {
        let model = Model::from_urdf_str(TWO, "two.urdf").unwrap();
        let all = generate(&model, &Options::default()).unwrap();
        let names: Vec<&str> = all.functions.iter().map(|f| f.name.as_str()).collect();
        let every: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(names, every);
        let skip = vec![
            Function::Christoffel,
            Function::CoriolisMatrix,
            Function::Fk,
        ];
        let some = generate(
            &model,
            &Options {
                skip: skip.clone(),
                ..Options::default()
            },
        )
        .unwrap();
        for f in Function::ALL {
            let emitted = some.source.contains(&format!("pub fn {}(", f.name()));
            assert_eq!(emitted, !skip.contains(&f), "{f}");
        }
        assert!(
            some.source
                .contains("// Skipped functions: christoffel, coriolis_matrix, fk")
        );
        // What remains is the same code as in the full module.
        for s in &some.functions {
            let full = all.functions.iter().find(|f| f.name == s.name).unwrap();
            assert_eq!(s.ops, full.ops, "{}", s.name);
            assert_eq!(s.statements, full.statements, "{}", s.name);
        }
    }
}
