//! Model → Rust module source: which functions, their names, the header.

use std::collections::HashSet;

use nalgebra::Vector3;
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use symdyn_model::Model;

use crate::emit::{EmitOptions, FnSpec, FnStats, emit_function};
use crate::error::{GenerateError, GenerateErrorKind};
use crate::float::ScalarType;
pub use crate::functions::Function;
use crate::functions::{BaseParams, FUNCTIONS, FunctionDef, Lowering, Scope};
use crate::kinematics::SymModel;

/// The generator's version, written into every header.
pub const GENERATOR_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Largest robot the generator accepts by default: Christoffel symbols grow
/// with n³ and compile time with the square of function size (BENCHMARKS.md,
/// scaling study, has the measured generation and compile times).
pub const DEFAULT_MAX_DOF: usize = 64;

/// Hard limit whatever [`Options::max_dof`] says: joint indices are stored in 16 bits.
pub const HARD_MAX_DOF: usize = u16::MAX as usize;

// Declared, with the Builder's and the command line's view of each option,
// in the option table of `crate::options`.
pub use crate::options::Options;

/// How `coriolis_matrix` is built; every form gives the same,
/// Christoffel-consistent `C`. On a floating base (the model's),
/// [`Auto`](Self::Auto) takes the cheaper of the composite form and the
/// body-by-body factorisation of [`crate::floating_coriolis`], by operation
/// count, and [`Composite`](Self::Composite) the composite form; the
/// Christoffel and momentum forms assume `q̇ = v`, which the base's
/// quaternion breaks, and are refused there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CoriolisForm {
    /// Whichever of [`Christoffel`](Self::Christoffel),
    /// [`Momentum`](Self::Momentum) and [`Composite`](Self::Composite) takes
    /// fewer operations for this robot (the operation count of the emitted
    /// `coriolis_matrix`, after sharing; ties go to the earlier in that
    /// order). The default. Every candidate is built in a copy of the graph,
    /// so the module is exactly the one the chosen form gives when named.
    #[default]
    Auto,
    /// `C_ij = Σ_k Γ_ijk q̇_k` from the Christoffel symbols: O(n³) expressions,
    /// shared with `christoffel` when both are emitted.
    Christoffel,
    /// `C = ½(Ṁ + ∂p/∂q − (∂p/∂q)ᵀ)` with the momentum `p = M q̇`: O(n²)
    /// expressions.
    Momentum,
    /// `C_ik = S_iᵀ (I^c Ṡ_k + B^c S_k)` from each subtree's inertia `I^c`
    /// and Coriolis term `B^c` in one frame ([`crate::coriolis_composite`]):
    /// O(n·d) expressions for n joints at depth d, the cheapest on trees.
    Composite,
}

impl CoriolisForm {
    /// The form's name as the command line spells it: `auto`, `christoffel`,
    /// `momentum`, `composite`.
    pub fn name(self) -> &'static str {
        match self {
            CoriolisForm::Auto => "auto",
            CoriolisForm::Christoffel => "christoffel",
            CoriolisForm::Momentum => "momentum",
            CoriolisForm::Composite => "composite",
        }
    }
}

/// The outcome of [`CoriolisForm::Auto`]: the form taken and what each
/// candidate costs (total operations of `coriolis_matrix`, as
/// [`OpCount::total`](crate::expr::OpCount::total)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoriolisChoice {
    /// [`CoriolisForm::Christoffel`], [`CoriolisForm::Momentum`] or
    /// [`CoriolisForm::Composite`].
    pub form: CoriolisForm,
    /// Operations of the Christoffel form.
    pub christoffel_ops: usize,
    /// Operations of the momentum form.
    pub momentum_ops: usize,
    /// Operations of the composite form.
    pub composite_ops: usize,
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
    /// The tip links the kinematics were generated for, first is the default.
    pub tips: Vec<String>,
    /// How [`CoriolisForm::Auto`] decided (None when the form was named or
    /// `coriolis_matrix` not emitted).
    pub coriolis: Option<CoriolisChoice>,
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
/// In an `f32` module a constant beyond 3.4e38 would be such an infinity.
fn check_constants(
    model: &Model,
    sm: &SymModel,
    spec: &FnSpec,
    scalar: ScalarType,
) -> Result<(), GenerateError> {
    let live = sm.g.live(&spec.outputs);
    let bad = live.iter().enumerate().find_map(|(i, &l)| {
        let x = sm.g.value(crate::expr::Id::from_index(i))?;
        (l && !scalar.is_finite(x)).then_some(x)
    });
    let Some(x) = bad else {
        return Ok(());
    };
    let problem = if x.is_finite() {
        format!(
            "function `{}` would contain the constant {x:e}, beyond the range of a 32-bit float (3.4e38): the numbers in the URDF are too large for an f32 module",
            spec.name
        )
    } else {
        format!(
            "function `{}` would contain a constant that overflows a 64-bit float (inf or NaN): the numbers in the URDF are too large",
            spec.name
        )
    };
    Err(GenerateError::new(
        &model.source,
        "robot",
        GenerateErrorKind::NonFinite,
        problem,
    ))
}

/// Joints whose subtree has no mass and no inertia: `M[k][k]` is zero for every `q`.
fn massless_flags(model: &Model) -> Vec<bool> {
    let n = model.bodies();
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

/// The joints that move no mass, for the singular-mass-matrix message.
pub(crate) fn massless_phrase(model: &Model) -> String {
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
    /// The base parameters, when a function needed them.
    pub base_params: Option<BaseParams>,
    /// How [`CoriolisForm::Auto`] decided, when it was asked to.
    pub coriolis: Option<CoriolisChoice>,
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
                .position(|a| a.id() == input.arg)
                .expect("input of a declared argument");
            args[pos][input.index as usize]
        }))
    }
}

impl Lowered<'_> {
    /// Function `name` as a [`Tape`](crate::tape::Tape): its operations as the
    /// module emits them (with the generator's default `fast_trig` unless
    /// `fast_trig` says otherwise), to evaluate in `f64` or `f32`. `None` for
    /// an unknown name.
    pub fn tape(&self, name: &str, fast_trig: bool) -> Option<crate::tape::Tape> {
        let spec = self.specs.iter().find(|s| s.name == name)?;
        let args: Vec<u8> = spec.args.iter().map(|a| a.id()).collect();
        Some(crate::tape::Tape::new(
            &self.sm.g,
            &spec.outputs,
            &args,
            fast_trig,
        ))
    }
}

/// [`lower`] takes the model as it is: [`Options::armature`] must already be
/// applied ([`Options::apply_armature`], as [`generate`] does), or it would be
/// silently ignored.
fn check_armature_applied(model: &Model, opts: &Options) -> Result<(), GenerateError> {
    if opts.armature.is_empty() {
        return Ok(());
    }
    let mut applied = model.clone();
    opts.apply_armature(&mut applied)?;
    if applied
        .joints
        .iter()
        .zip(&model.joints)
        .any(|(a, m)| a.armature != m.armature)
    {
        return Err(GenerateError::new(
            &model.source,
            "robot",
            GenerateErrorKind::InvalidOption,
            "Options::armature would change this model's armature, and `lower` takes the model as it is: apply it first with Options::apply_armature (`generate` does)",
        ));
    }
    Ok(())
}

/// Refuses what the generator cannot serve: no moving joints, more than
/// [`Options::max_dof`], non-finite gravity.
fn check_request(model: &Model, opts: &Options) -> Result<(), GenerateError> {
    if opts.strict
        && let Some(w) = model.warnings().first()
    {
        let mut e = GenerateError::from(symdyn_model::ModelError::from(w.clone()));
        e.problem = format!(
            "{} (refused: strict)",
            e.problem.trim_end_matches("; used as given")
        );
        return Err(e);
    }
    if model.is_floating() && opts.parameters {
        return Err(GenerateError::new(
            &model.source,
            "option parameters",
            GenerateErrorKind::Unsupported,
            "the parametric family is generated for a fixed base only, and the model has a floating base (the derivatives do work with a floating base)",
        ));
    }
    if model.is_floating()
        && let form @ (CoriolisForm::Christoffel | CoriolisForm::Momentum) = opts.coriolis
    {
        return Err(GenerateError::new(
            &model.source,
            "option coriolis",
            GenerateErrorKind::Unsupported,
            format!(
                "the model has a floating base, and the {} form assumes q̇ = v, which the base's quaternion breaks: name the composite form or leave the choice automatic",
                form.name()
            ),
        )
        .with_remedy(crate::options::Setting::Coriolis, ""));
    }
    // The emitted signatures take one coordinate per velocity (DOF), with the
    // free-flyer's quaternion as their one exception; ball and planar joints
    // (unit quaternion, unit complex number) need the nq/nv split everywhere.
    if let Some(j) = model.joints.iter().find(|j| {
        matches!(
            j.kind,
            symdyn_model::JointKind::Spherical | symdyn_model::JointKind::Planar
        )
    }) {
        return Err(GenerateError::new(
            &model.source,
            format!("joint \"{}\"", j.name),
            GenerateErrorKind::Unsupported,
            format!(
                "is a {} joint (nq {}, nv {}), which the generator does not emit yet; the generic runtime (symdyn_runtime::floating) runs this model",
                j.kind.as_str(),
                j.kind.nq(),
                j.kind.nv()
            ),
        ));
    }
    let n = model.dof();
    if n == 0 {
        return Err(GenerateError::new(
            &model.source,
            "robot",
            GenerateErrorKind::NoMovingJoints,
            "has no moving joints: there is nothing to generate",
        ));
    }
    let max_dof = opts.max_dof.min(HARD_MAX_DOF);
    if n > max_dof {
        return Err(GenerateError::new(
            &model.source,
            "robot",
            GenerateErrorKind::TooLarge,
            format!(
                "has {n} moving joints, more than the generator's limit of {max_dof}: generated code grows with the cube of the joint count (the library's Options::max_dof raises the limit, up to {HARD_MAX_DOF})"
            ),
        ));
    }
    if let Err(e) = opts.check() {
        return Err(GenerateError::new(
            &model.source,
            format!("option {}", e.setting.field()),
            GenerateErrorKind::InvalidOption,
            e.problem,
        ));
    }
    if !opts.gravity.iter().all(|x| x.is_finite()) {
        return Err(GenerateError::new(
            &model.source,
            "option gravity",
            GenerateErrorKind::NonFinite,
            format!(
                "[{}, {}, {}] is not finite; give three finite numbers in m/s²",
                opts.gravity[0], opts.gravity[1], opts.gravity[2]
            ),
        ));
    }
    Ok(())
}

/// The tip frames `opts` names (`all` for every leaf; duplicates dropped),
/// or the single leaf.
fn tips(model: &Model, opts: &Options) -> Result<Vec<symdyn_model::LinkFrame>, GenerateError> {
    if opts.tips.is_empty() {
        return Ok(vec![single_tip(model)?]);
    }
    let mut names: Vec<&str> = Vec::new();
    for t in &opts.tips {
        if t == "all" && model.link("all").is_err() {
            names.extend(model.tip_candidates());
        } else {
            names.push(t);
        }
    }
    let mut seen = HashSet::new();
    let mut v = Vec::new();
    for t in names {
        if seen.insert(t) {
            v.push(model.tip(Some(t))?.clone());
        }
    }
    if v.is_empty() {
        return Ok(vec![single_tip(model)?]);
    }
    Ok(v)
}

/// The model's single leaf. With several, the error lists them and names the
/// option that chooses as data (see `From<ModelError>` for [`GenerateError`]).
fn single_tip(model: &Model) -> Result<symdyn_model::LinkFrame, GenerateError> {
    Ok(model.tip(None)?.clone())
}

/// Function-name suffixes of the tips: `[a-z0-9_]`, unique.
fn tip_idents(tips: &[symdyn_model::LinkFrame]) -> Vec<String> {
    let mut used = HashSet::new();
    tips.iter()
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
        .collect()
}

/// Lowers `model` into expressions for every function `opts` asks for.
pub fn lower<'m>(model: &'m Model, opts: &Options) -> Result<Lowered<'m>, GenerateError> {
    lower_with(model, opts, &[])
}

/// [`lower`], with `extra` functions of the caller's own after the table's.
pub fn lower_with<'m>(
    model: &'m Model,
    opts: &Options,
    extra: &[FunctionDef],
) -> Result<Lowered<'m>, GenerateError> {
    check_request(model, opts)?;
    check_armature_applied(model, opts)?;
    let tips = tips(model, opts)?;
    let idents = tip_idents(&tips);
    let table = Function::ALL
        .iter()
        .filter(|f| !opts.skip.contains(f))
        .map(|f| f.def());
    let defs: Vec<&FunctionDef> = table
        .chain(extra)
        .filter(|d| d.needs.met(model, opts))
        .collect();
    debug_assert_eq!(FUNCTIONS.len(), Function::ALL.len());

    let mut lowering = Lowering::new(
        SymModel::new(model),
        Vector3::from(opts.gravity),
        opts.coriolis,
        tips,
    );
    let mut specs = Vec::new();
    // Per-tip functions first, tip by tip: the first tip's under the plain
    // names, and with several tips every tip's under `name_<tip>` too.
    for t in 0..lowering.tips.len() {
        let tip_doc = format!("`{}`", comment_safe(&lowering.tips[t].link));
        let mut suffixes = Vec::new();
        if t == 0 {
            suffixes.push(String::new());
        }
        if lowering.tips.len() > 1 {
            suffixes.push(format!("_{}", idents[t]));
        }
        for suffix in &suffixes {
            for def in defs.iter().filter(|d| d.scope == Scope::Tip) {
                specs.push(spec(&mut lowering, def, t, suffix, &tip_doc)?);
            }
        }
    }
    for def in defs.iter().filter(|d| d.scope == Scope::Robot) {
        specs.push(spec(&mut lowering, def, 0, "", "")?);
    }
    if opts.parameters && opts.dynamics {
        lowering.base_params();
    }
    let base_params = lowering.computed_base_params().cloned();
    let coriolis = lowering.coriolis_choice();
    Ok(Lowered {
        sm: lowering.sm,
        specs,
        tips: lowering.tips,
        base_params,
        coriolis,
    })
}

/// Builds one table entry into a function to emit.
fn spec(
    lowering: &mut Lowering,
    def: &FunctionDef,
    tip: usize,
    suffix: &str,
    tip_doc: &str,
) -> Result<FnSpec, GenerateError> {
    let mut doc: Vec<String> = def
        .doc
        .iter()
        .map(|line| line.replace("{suffix}", suffix).replace("{tip}", tip_doc))
        .collect();
    let outputs = (def.build)(lowering, tip)?;
    let formulations = lowering.take_formulations();
    let notes = lowering.take_notes();
    // The choices first, then the builders' notes (the order the builders
    // record them in: a note closes a function's docs).
    if !formulations.is_empty() || !notes.is_empty() {
        doc.push(String::new());
        doc.extend(formulations.iter().map(|c| format!(" Formulation: {c}")));
        doc.extend(notes);
    }
    doc.push(String::new());
    Ok(FnSpec {
        name: format!("{}{suffix}", def.name),
        doc,
        args: def.args.to_vec(),
        shape: def.shape.iter().map(|s| s.to_vec()).collect(),
        outputs,
        formulations,
    })
}

/// Generates the module for `model`.
pub fn generate(model: &Model, opts: &Options) -> Result<Generated, GenerateError> {
    generate_with(model, opts, &[])
}

/// [`generate`], with `extra` functions of the caller's own after the table's
/// (see [`FunctionDef`]).
pub fn generate_with(
    model: &Model,
    opts: &Options,
    extra: &[FunctionDef],
) -> Result<Generated, GenerateError> {
    // The armature option changes the model before it is lowered.
    let with_armature;
    let model = if opts.armature.is_empty() {
        model
    } else {
        let mut m = model.clone();
        opts.apply_armature(&mut m)?;
        with_armature = m;
        &with_armature
    };
    let Lowered {
        sm,
        specs,
        tips,
        base_params,
        coriolis,
    } = lower_with(model, opts, extra)?;
    let mut sizes = sm.sizes();
    sizes.base_params = base_params.as_ref().map_or(0, |b| b.columns.len());
    let emit_opts = EmitOptions {
        no_std: opts.no_std,
        scalar: opts.scalar,
        max_statements: opts.max_statements,
        fast_trig: opts.fast_trig,
    };
    for spec in &specs {
        check_constants(model, &sm, spec, opts.scalar)?;
    }
    let mut items = Vec::new();
    let mut stats = Vec::new();
    let mut batched = Vec::new();
    for mut spec in specs {
        let ops = sm.g.op_count(&spec.outputs);
        spec.doc.push(format!(
            " Operation count: {} add, {} mul, {} div, {} sqrt, {} sin_cos, {} neg.",
            ops.add, ops.mul, ops.div, ops.sqrt, ops.trig, ops.neg
        ));
        let (fn_items, s) = emit_function(&sm.g, &spec, &sizes, &emit_opts);
        items.extend(fn_items);
        stats.push(s);
        if let Some(lanes) = opts.lanes {
            spec.doc = vec![
                format!(
                    " [`super::{}`] of `LANES` configurations: lane `k` of the result is the",
                    spec.name
                ),
                " scalar function of lane `k` of the arguments, bit for bit.".to_string(),
            ];
            let (fn_items, _) =
                crate::emit::emit_batched_function(&sm.g, &spec, &sizes, &emit_opts, lanes);
            batched.extend(fn_items);
        }
    }
    if let Some(lanes) = opts.lanes {
        let module = crate::batch::BatchModule {
            lanes,
            scalar: opts.scalar,
            no_std: opts.no_std,
            fast_trig: opts.fast_trig,
            sqrt: stats.iter().any(|s| s.ops.sqrt > 0),
        };
        items.push(module.item(batched));
    }

    let mut constants = constants(
        model,
        &tips.iter().map(|t| t.link.as_str()).collect::<Vec<_>>(),
        &opts.gravity,
        opts.scalar,
    );
    if let Some(base) = &base_params {
        constants.extend(parameter_constants(model, base, opts.scalar));
    }
    let sincos: TokenStream = if opts.fast_trig {
        opts.scalar
            .sincos_source()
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
            coriolis,
        ),
    )?;
    Ok(Generated {
        source,
        functions: stats,
        dof: model.dof(),
        tips: tips.iter().map(|t| t.link.clone()).collect(),
        coriolis,
    })
}

/// An array literal of `scalar` values; infinities (and, in an `f32` array,
/// values beyond its range, which round to them) as `INFINITY`.
fn float_array(scalar: ScalarType, values: impl Iterator<Item = f64>) -> TokenStream {
    let float = scalar.ident();
    let items: Vec<TokenStream> = values
        .map(|v| scalar.round(v))
        .map(|v| {
            if v == f64::INFINITY {
                quote!(#float::INFINITY)
            } else if v == f64::NEG_INFINITY {
                quote!(#float::NEG_INFINITY)
            } else {
                scalar.literal(v)
            }
        })
        .collect();
    quote!([#(#items),*])
}

/// The module's constants: its sizes (`DOF` on a fixed base; `NQ`, `NV` and
/// `JOINTS` on a floating one, with `TOTAL_MASS`), the joints' names and
/// limits (the URDF's moving joints, the free-flyer not counted), gravity,
/// the tips and the mimic table.
fn constants(model: &Model, tips: &[&str], gravity: &[f64; 3], scalar: ScalarType) -> TokenStream {
    let floating = model.is_floating();
    let float = scalar.ident();
    let f64_array = |values: &mut dyn Iterator<Item = f64>| float_array(scalar, values);
    let joints: Vec<&symdyn_model::Joint> = model
        .independent_joints()
        .filter(|j| j.kind != symdyn_model::JointKind::FreeFlyer)
        .collect();
    let lints = quote!(#[allow(clippy::all, clippy::pedantic, clippy::nursery)]);
    // The length of the joint arrays, what the limits are of, the frame of
    // gravity, and what comes only with a floating base.
    let (sizes, len, of, frame, mass) = if floating {
        let nq = Literal::usize_unsuffixed(model.nq());
        let nv = Literal::usize_unsuffixed(model.nv());
        let nj = Literal::usize_unsuffixed(joints.len());
        let mass = scalar.literal(model.total_mass());
        let sizes = quote! {
            /// Length of the configuration `q`: `[x y z, qx qy qz qw]` of the base (world
            /// frame, unit quaternion), then one coordinate per joint.
            pub const NQ: usize = #nq;
            /// Length of velocities, accelerations and generalised forces: the base's
            /// spatial velocity in the base frame `[vx vy vz, wx wy wz]`, then the joints'.
            pub const NV: usize = #nv;
            /// Joints with a coordinate of their own (the base not counted): `q[7 + k]`, `v[6 + k]`.
            pub const JOINTS: usize = #nj;
        };
        let mass = quote! {
            /// Total mass, kg.
            #lints
            pub const TOTAL_MASS: #float = #mass;
        };
        (sizes, quote!(JOINTS), " of the joints", "world", mass)
    } else {
        let n = Literal::usize_unsuffixed(model.dof());
        let sizes = quote! {
            /// Degrees of freedom: the number of moving joints.
            pub const DOF: usize = #n;
        };
        (sizes, quote!(DOF), "", "base", TokenStream::new())
    };
    let names: Vec<Literal> = joints.iter().map(|j| Literal::string(&j.name)).collect();
    let kinds: Vec<Literal> = joints
        .iter()
        .map(|j| Literal::string(j.kind.as_str()))
        .collect();
    let q_min = f64_array(&mut joints.iter().map(|j| j.lower));
    let q_max = f64_array(&mut joints.iter().map(|j| j.upper));
    let vel = f64_array(&mut joints.iter().map(|j| j.velocity_limit));
    let eff = f64_array(&mut joints.iter().map(|j| j.effort_limit));
    let q_min_doc = format!(" Lower position limits{of}; `-INFINITY` where unbounded.");
    let q_max_doc = format!(" Upper position limits{of}; `INFINITY` where unbounded.");
    let gravity_doc = format!(" Gravity the dynamics were generated for, {frame} frame, m/s².");
    let mimic = mimic_table(model, scalar);
    let grav = f64_array(&mut gravity.iter().copied());
    let scalar_doc = format!(
        " The float type of every argument, result and constant of this module (`{scalar}`)."
    );
    let robot = Literal::string(&model.name);
    let tip_lits: Vec<Literal> = tips.iter().map(|t| Literal::string(t)).collect();
    let ntips = Literal::usize_unsuffixed(tips.len());
    quote! {
        /// The URDF robot name.
        pub const ROBOT_NAME: &str = #robot;
        #[doc = #scalar_doc]
        pub type Scalar = #float;
        #sizes
        /// Joint names in model order (depth-first from the root, URDF child order).
        pub const JOINT_NAMES: [&str; #len] = [#(#names),*];
        /// Joint types (`revolute`, `continuous`, `prismatic`).
        pub const JOINT_TYPES: [&str; #len] = [#(#kinds),*];
        #[doc = #q_min_doc]
        #lints
        pub const Q_MIN: [#float; #len] = #q_min;
        #[doc = #q_max_doc]
        #lints
        pub const Q_MAX: [#float; #len] = #q_max;
        /// Velocity limits from the URDF; `INFINITY` where not given.
        #lints
        pub const VELOCITY_LIMIT: [#float; #len] = #vel;
        /// Effort limits from the URDF; `INFINITY` where not given.
        #lints
        pub const EFFORT_LIMIT: [#float; #len] = #eff;
        #mass
        #[doc = #gravity_doc]
        #lints
        pub const GRAVITY: [#float; 3] = #grav;
        /// Tip links: `fk`/`jacobian` are for the first.
        pub const TIP_LINKS: [&str; #ntips] = [#(#tip_lits),*];
        #mimic
    }
}

/// The constants of the parametric family.
fn parameter_constants(model: &Model, base: &BaseParams, scalar: ScalarType) -> TokenStream {
    let float = scalar.ident();
    let bodies = Literal::usize_unsuffixed(model.bodies());
    let params = float_array(scalar, crate::params::model_params(model).into_iter());
    let count = Literal::usize_unsuffixed(base.columns.len());
    let names: Vec<Literal> = base.names.iter().map(|n| Literal::string(n)).collect();
    let rows: Vec<TokenStream> = base
        .map
        .iter()
        .map(|row| float_array(scalar, row.iter().copied()))
        .collect();
    let threshold = crate::emit::f64_lit(crate::params::BASE_PARAM_THRESHOLD);
    let lints = quote!(#[allow(clippy::all, clippy::pedantic, clippy::nursery)]);
    quote! {
        /// Moving bodies (fixed joints merged): one per joint, mimic joints included.
        pub const BODIES: usize = #bodies;
        /// The URDF's inertial parameters, 10 per body in model order:
        /// `[m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`, the inertia about
        /// the body frame's origin in body axes. `regressor(..) · PARAMS` is
        /// `inverse_dynamics(..)`.
        #lints
        pub const PARAMS: [#float; 10 * BODIES] = #params;
        /// Number of base parameters: the identifiable combinations of `PARAMS`
        /// (numerical rank of the stacked regressor, pivots above
        #[doc = concat!(" ", stringify!(#threshold), " of the largest).")]
        pub const BASE_PARAM_COUNT: usize = #count;
        /// Each base parameter as a combination of standard ones (`m_2` is body 2's mass).
        pub const BASE_PARAMS: [&str; BASE_PARAM_COUNT] = [#(#names),*];
        /// `β = BASE_MAP · π`: the base parameters of parameters `π`.
        #lints
        pub const BASE_MAP: [[#float; 10 * BODIES]; BASE_PARAM_COUNT] = [#(#rows),*];
    }
}

/// `MIMIC`, for models with mimic joints: which joints follow which.
fn mimic_table(model: &Model, scalar: ScalarType) -> TokenStream {
    let float = scalar.ident();
    let rows: Vec<TokenStream> = model
        .mimic_joints()
        .filter_map(|j| {
            let m = j.mimic.as_ref()?;
            let name = Literal::string(&j.name);
            let source = Literal::string(&model.joints[m.joint].name);
            let (a, b) = (scalar.literal(m.multiplier), scalar.literal(m.offset));
            Some(quote!((#name, #source, #a, #b)))
        })
        .collect();
    if rows.is_empty() {
        return TokenStream::new();
    }
    let n = Literal::usize_unsuffixed(rows.len());
    quote! {
        /// Mimic joints, which have no coordinate of their own:
        /// `(joint, source joint, multiplier, offset)` with
        /// `q_joint = multiplier · q_source + offset`. The dynamics are those of
        /// the independent joints (`M_r = Sᵀ M S`, `τ_r = Sᵀ τ`): a mimic joint's
        /// torque reaches its source's entry of `τ` times the multiplier.
        #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
        pub const MIMIC: [(&str, &str, #float, #float); #n] = [#(#rows),*];
    }
}

fn header(
    model: &Model,
    opts: &Options,
    tips: &[String],
    coriolis: Option<CoriolisChoice>,
) -> String {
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
        "// Options: tips [{}], gravity [{}, {}, {}], scalar {}, no_std {}, dynamics {}, fast_trig {}, max_statements {}\n",
        tips.iter()
            .map(|t| comment_safe(t))
            .collect::<Vec<_>>()
            .join(", "),
        opts.gravity[0],
        opts.gravity[1],
        opts.gravity[2],
        opts.scalar,
        opts.no_std,
        opts.dynamics,
        opts.fast_trig,
        opts.max_statements
    ));
    if let Some(l) = opts.lanes {
        h.push_str(&format!(
            "// Batched: module `batch`, {l} lanes (structure of arrays)\n"
        ));
    }
    // Nothing for the Christoffel form, named or chosen: the module is then
    // byte for byte the one from before the automatic choice existed.
    match (opts.coriolis, coriolis) {
        (CoriolisForm::Momentum | CoriolisForm::Composite, _) => {
            h.push_str(&format!("// Coriolis matrix: {:?} form\n", opts.coriolis))
        }
        (CoriolisForm::Auto, Some(c)) if c.form != CoriolisForm::Christoffel => {
            h.push_str(&format!(
                "// Coriolis matrix: {:?} form (chosen by operation count: christoffel {}, momentum {}, composite {})\n",
                c.form, c.christoffel_ops, c.momentum_ops, c.composite_ops
            ))
        }
        _ => {}
    }
    if model.is_floating() {
        h.push_str("// Floating base: q = [x y z, qx qy qz qw, joints] (NQ), v = [base twist in the base frame, linear first; joints] (NV)\n");
    }
    if !opts.skip.is_empty() {
        let skipped: Vec<&str> = opts.skip.iter().map(|f| f.name()).collect();
        h.push_str(&format!("// Skipped functions: {}\n", skipped.join(", ")));
    }
    h.push_str(&format!("// Joints ({}):\n", model.dof()));
    for j in &model.joints {
        match &j.mimic {
            None if j.kind == symdyn_model::JointKind::FreeFlyer => h.push_str(&format!(
                "//   q[{}..{}] {} (free-flyer), v[{}..{}]\n",
                j.idx_q,
                j.idx_q + 7,
                comment_safe(&j.name),
                j.idx_v,
                j.idx_v + 6
            )),
            None => h.push_str(&format!(
                "//   q[{}] {} ({}){}\n",
                j.idx_q,
                comment_safe(&j.name),
                j.kind.as_str(),
                armature_words(j.armature)
            )),
            Some(m) => h.push_str(&format!(
                "//   mimic {} ({}) = {} * q[{}] + {}{}\n",
                comment_safe(&j.name),
                j.kind.as_str(),
                m.multiplier,
                m.idx_q,
                m.offset,
                armature_words(j.armature)
            )),
        }
    }
    h.push_str("// Conventions: SI units, radians; poses base -> tip, row-major; Jacobian rows vx vy vz wx wy wz.\n\n");
    h
}

/// `, armature A` for a joint's header line, nothing without armature.
fn armature_words(a: f64) -> String {
    if a == 0.0 {
        String::new()
    } else {
        format!(", armature {a}")
    }
}

/// The module: the (small) constants parsed from tokens, then the function
/// items, built as syntax trees by [`emit_function`], formatted by prettyplease.
fn format_module(
    tokens: TokenStream,
    functions: Vec<syn::Item>,
    header: &str,
) -> Result<String, GenerateError> {
    let mut file: syn::File = syn::parse2(tokens).map_err(|e| {
        GenerateError::new(
            "<generator>",
            "emitted module",
            GenerateErrorKind::Internal,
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
        for &f in Function::ALL {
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
    fn the_model_decides_the_base() {
        // A massless base would let the base and the first joint turn
        // against each other at no cost: give it an inertia.
        let urdf = TWO.replace(
            r#"<link name="base"/>"#,
            r#"<link name="base"><inertial><mass value="2"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial></link>"#,
        );
        let model = Model::from_urdf_str_with_base(&urdf, "two.urdf", symdyn_model::Base::Floating)
            .unwrap();
        let opts = Options::default();
        let floating = generate(&model, &opts).unwrap();
        let names: Vec<&str> = floating.functions.iter().map(|f| f.name.as_str()).collect();
        let expected: Vec<&str> = Function::ALL
            .iter()
            .filter(|f| f.def().needs.met(&model, &opts))
            .map(|f| f.name())
            .collect();
        assert_eq!(names, expected);
        assert!(names.contains(&"centroidal_momentum_matrix") && !names.contains(&"christoffel"));
        assert!(floating.source.contains("pub const NQ: usize = 9;"));
        assert!(floating.source.contains("// Floating base: q = "));
        // Auto compares the two floating forms; composite is taken as named.
        let coriolis = |g: &Generated| {
            g.functions
                .iter()
                .find(|f| f.name == "coriolis_matrix")
                .unwrap()
                .formulations
                .len()
        };
        assert_eq!(coriolis(&floating), 1);
        let composite = Options {
            coriolis: CoriolisForm::Composite,
            ..Options::default()
        };
        assert_eq!(coriolis(&generate(&model, &composite).unwrap()), 0);
        for form in [CoriolisForm::Christoffel, CoriolisForm::Momentum] {
            let named = Options {
                coriolis: form,
                ..Options::default()
            };
            let e = generate(&model, &named).unwrap_err();
            assert_eq!(e.kind, GenerateErrorKind::Unsupported);
            assert_eq!(
                e.remedy.as_ref().map(|r| r.setting),
                Some(crate::Setting::Coriolis)
            );
            let text = e.to_string();
            assert!(
                text.contains(form.name()) && text.contains("floating base"),
                "{text}"
            );
        }
        let parameters = Options {
            parameters: true,
            ..Options::default()
        };
        let e = generate(&model, &parameters).unwrap_err();
        assert_eq!(e.kind, GenerateErrorKind::Unsupported);
    }

    #[test]
    fn formulation_choices_are_data_and_the_docs_are_written_from_them() {
        let model = Model::from_urdf_str(TWO, "two.urdf").unwrap();
        let opts = Options {
            derivatives: true,
            ..Options::default()
        };
        let generated = generate(&model, &opts).unwrap();
        let fd = generated
            .functions
            .iter()
            .find(|f| f.name == "forward_dynamics_derivatives")
            .unwrap();
        assert_eq!(fd.formulations.len(), 1);
        let c = &fd.formulations[0];
        assert!(c.chosen_ops <= c.other_ops && c.chosen_ops == fd.ops.total());
        assert!(
            generated
                .source
                .contains(&format!("/// Formulation: {c}\n")),
            "{c}"
        );
        for f in &generated.functions {
            if !f.name.ends_with("_derivatives") {
                assert!(f.formulations.is_empty(), "{}", f.name);
            }
        }
    }

    #[test]
    fn skipped_functions_are_not_emitted_and_the_rest_is_unchanged() {
        let model = Model::from_urdf_str(TWO, "two.urdf").unwrap();
        let all = generate(&model, &Options::default()).unwrap();
        let names: Vec<&str> = all.functions.iter().map(|f| f.name.as_str()).collect();
        let every: Vec<&str> = Function::ALL
            .iter()
            .filter(|f| f.def().needs.met(&model, &Options::default()))
            .map(|f| f.name())
            .collect();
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
        for &f in Function::ALL
            .iter()
            .filter(|f| f.def().needs.met(&model, &Options::default()))
        {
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
