//! Emission: expression graph → Rust tokens (`quote!`), one function at a time.
//!
//! Each live node becomes a named temporary (`t17`), `sin`/`cos` of joint `i`
//! become `s{i}`/`c{i}` from one `sin_cos` call, negations fold into
//! subtractions, constants are inlined as literals. Functions whose body
//! would exceed [`EmitOptions::max_statements`] are split into
//! `#[inline(never)]` parts that pass live values through a stack array,
//! because rustc's compile time grows with the square of a function's size.

use std::collections::HashMap;

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{Angle, Graph, Id, Node, OpCount};
use crate::float::ScalarType;
use crate::functions::FormulationChoice;
use crate::signature::{Arg, Dim, Sizes};

/// A function to emit.
pub struct FnSpec {
    /// Rust name (already sanitised).
    pub name: String,
    /// Doc comment lines.
    pub doc: Vec<String>,
    /// Argument arrays, in order.
    pub args: Vec<Arg>,
    /// Return shape: one array shape (empty for a single number), or several
    /// for a tuple of arrays; `outputs` holds them one after the other.
    pub shape: Vec<Vec<Dim>>,
    /// Outputs, flattened row-major.
    pub outputs: Vec<Id>,
    /// Where two formulations of the outputs were built, which was kept
    /// (the `Formulation:` lines of `doc` are written from these).
    pub formulations: Vec<FormulationChoice>,
}

/// Statements per part of a split function. What limits a large unrolled
/// function called in a loop is the L1 instruction cache: once its code
/// outgrows the cache it streams from L2 at about half speed. Parts of 800
/// statements compile to less code than parts of 1500 (LLVM spills less in a
/// smaller function): the floating-base humanoid's inverse dynamics shrank
/// from 70 to 65 KB and ran in 0.95 µs instead of 1.65 µs; below 800 the
/// traffic through the scratch array starts to cost.
pub const PART_STATEMENTS: usize = 800;

/// Unsplit functions that take the sine and cosine of more angles than this
/// call the module's `sincos` out of line (`sincos_outlined`), as split
/// functions always do: inlined, each copy is about 470 bytes, 5.6 KiB of
/// the floating quadruped's 18 KiB mass matrix, which then no longer fits a
/// µop cache. Out of line, on the AMD EPYC host of BENCHMARKS.md, the
/// quadruped's M took 305 ns instead of 365 ns, A_G 452 instead of 748 ns,
/// ∂g 451 instead of 835 ns (medians of `scripts/pinocchio.sh floating`
/// runs). Up to 8 angles (the arms, the awkward tree) the copies stay inline.
pub const OUTLINED_SINCOS_ABOVE: usize = 8;

/// Emission options.
#[derive(Clone, Copy, Debug)]
pub struct EmitOptions {
    /// Use `libm` instead of the float type's methods (for `#![no_std]`).
    pub no_std: bool,
    /// The float type of arguments, results, temporaries and literals.
    pub scalar: ScalarType,
    /// Split functions with more statements than this, into parts of at
    /// most this many and at most [`PART_STATEMENTS`].
    pub max_statements: usize,
    /// Call the module's own branch-free `sincos` (see [`crate::sincos`]) instead of
    /// `sin_cos`/`libm`: inlinable, 1.2–1.8× faster in a latency-bound loop,
    /// within 2 ulp for |q| < 1.6e6 rad (`f64`) or 8192 rad (`f32`).
    pub fast_trig: bool,
}

impl Default for EmitOptions {
    fn default() -> Self {
        Self {
            no_std: false,
            scalar: ScalarType::F64,
            // rustc/LLVM crash (SIGSEGV in DWARF scope construction) on functions
            // of ~3000 `let`s with debuginfo on; 1500 leaves a margin.
            max_statements: 1500,
            fast_trig: true,
        }
    }
}

/// Statistics of one emitted function.
#[derive(Clone, Debug)]
pub struct FnStats {
    /// Function name.
    pub name: String,
    /// Operation counts.
    pub ops: OpCount,
    /// `let` statements emitted.
    pub statements: usize,
    /// Number of `#[inline(never)]` parts (1 when not split).
    pub parts: usize,
    /// The formulations chosen by operation count where the generator built
    /// two, in the order they were made.
    pub formulations: Vec<FormulationChoice>,
}

/// An `f64` literal that round-trips exactly (shortest representation,
/// exponent form for very small or large magnitudes).
pub fn f64_lit(x: f64) -> TokenStream {
    ScalarType::F64.literal(x)
}

/// The source of the module's private `sincos` ([`crate::sincos::SOURCE`]),
/// emitted once when [`EmitOptions::fast_trig`] is on.
pub fn sincos_source() -> &'static str {
    crate::sincos::SOURCE
}

/// Where a value lives while a function is emitted.
#[derive(Clone)]
enum Place {
    Temp(Ident),
    Slot(usize),
}

// The bulk of a function — its `let` statements and its result — is built
// as a `syn` syntax tree directly: building tokens and parsing them back was
// most of the generation time of large modules (syn's parser alone was half).
mod ast {
    use proc_macro2::{Ident, Span};
    use syn::{BinOp, Expr, Member, Pat, Stmt, UnOp, punctuated::Punctuated};

    pub fn path(ident: Ident) -> Expr {
        Expr::Path(syn::ExprPath {
            attrs: vec![],
            qself: None,
            path: ident.into(),
        })
    }
    /// A non-negative float literal that reads back as `x` rounded to `scalar`.
    pub fn float(x: f64, scalar: crate::float::ScalarType) -> Expr {
        debug_assert!(x.is_finite() && x >= 0.0);
        Expr::Lit(syn::ExprLit {
            attrs: vec![],
            lit: syn::Lit::Float(syn::LitFloat::new(
                &scalar.literal_text(x),
                Span::call_site(),
            )),
        })
    }
    pub fn int(k: usize) -> Expr {
        Expr::Lit(syn::ExprLit {
            attrs: vec![],
            lit: syn::Lit::Int(syn::LitInt::new(&k.to_string(), Span::call_site())),
        })
    }
    pub fn index(base: Expr, k: usize) -> Expr {
        Expr::Index(syn::ExprIndex {
            attrs: vec![],
            expr: Box::new(base),
            bracket_token: Default::default(),
            index: Box::new(int(k)),
        })
    }
    pub fn field(base: Expr, k: u32) -> Expr {
        Expr::Field(syn::ExprField {
            attrs: vec![],
            base: Box::new(base),
            dot_token: Default::default(),
            member: Member::Unnamed(syn::Index {
                index: k,
                span: Span::call_site(),
            }),
        })
    }
    pub fn neg(e: Expr) -> Expr {
        Expr::Unary(syn::ExprUnary {
            attrs: vec![],
            op: UnOp::Neg(Default::default()),
            expr: Box::new(e),
        })
    }
    /// `f(arg)`.
    pub fn call(f: Ident, arg: Expr) -> Expr {
        Expr::Call(syn::ExprCall {
            attrs: vec![],
            func: Box::new(path(f)),
            paren_token: Default::default(),
            args: core::iter::once(arg).collect(),
        })
    }
    pub fn paren(e: Expr) -> Expr {
        Expr::Paren(syn::ExprParen {
            attrs: vec![],
            paren_token: Default::default(),
            expr: Box::new(e),
        })
    }
    pub fn binary(l: Expr, op: BinOp, r: Expr) -> Expr {
        Expr::Binary(syn::ExprBinary {
            attrs: vec![],
            left: Box::new(l),
            op,
            right: Box::new(r),
        })
    }
    pub fn let_(ident: Ident, e: Expr) -> Stmt {
        Stmt::Local(syn::Local {
            attrs: vec![],
            let_token: Default::default(),
            modifiers: Default::default(),
            pat: Pat::Ident(syn::PatIdent {
                attrs: vec![],
                by_ref: None,
                mutability: None,
                ident,
                subpat: None,
            }),
            init: Some(syn::LocalInit {
                eq_token: Default::default(),
                expr: Box::new(e),
                diverge: None,
            }),
            semi_token: Default::default(),
        })
    }
    pub fn assign(l: Expr, r: Expr) -> Stmt {
        Stmt::Expr(
            Expr::Assign(syn::ExprAssign {
                attrs: vec![],
                left: Box::new(l),
                eq_token: Default::default(),
                right: Box::new(r),
            }),
            Some(Default::default()),
        )
    }
    pub fn array(elems: Vec<Expr>) -> Expr {
        Expr::Array(syn::ExprArray {
            attrs: vec![],
            bracket_token: Default::default(),
            elems: elems
                .into_iter()
                .collect::<Punctuated<Expr, syn::Token![,]>>(),
        })
    }
    pub fn tuple(elems: Vec<Expr>) -> Expr {
        Expr::Tuple(syn::ExprTuple {
            attrs: vec![],
            paren_token: Default::default(),
            elems: elems
                .into_iter()
                .collect::<Punctuated<Expr, syn::Token![,]>>(),
        })
    }
}

struct Ctx<'g> {
    g: &'g Graph,
    /// Lanes of a batched function (see [`crate::batch`]): inputs are rows of
    /// lanes, wrapped in the lane type `V`.
    lanes: Option<usize>,
    places: HashMap<Id, Place>,
    no_std: bool,
    scalar: ScalarType,
    split: bool,
    /// Trig slot of each angle: `k` for `q[k]` itself, `nq + j` for the
    /// `j`-th scaled angle (a mimic joint's).
    slots: TrigSlots,
}

/// The angles whose sine and cosine a function needs, each with a slot.
struct TrigSlots {
    nq: usize,
    scaled: Vec<Angle>,
}

impl TrigSlots {
    fn slot(&self, a: Angle) -> usize {
        if a.is_plain() {
            a.input.index as usize
        } else {
            self.nq + self.scaled.binary_search(&a).expect("collected")
        }
    }
    fn len(&self) -> usize {
        self.nq + self.scaled.len()
    }
    /// The angle of slot `k` as emitted: `q[k]`, or `q[i] * scale`
    /// (`V(q[k])` in a batched function).
    fn angle_tokens(&self, k: usize, batched: bool, scalar: ScalarType) -> TokenStream {
        let input = |i: usize| {
            let il = Literal::usize_unsuffixed(i);
            if batched {
                quote!(V(q[#il]))
            } else {
                quote!(q[#il])
            }
        };
        if k < self.nq {
            input(k)
        } else {
            let a = self.scaled[k - self.nq];
            let q = input(a.input.index as usize);
            let scale = scalar.literal(a.scale());
            quote!((#q * #scale))
        }
    }
    /// The names of slot `k`'s locals: `s3`/`c3`, or `sm0`/`cm0` for scaled angles.
    fn names(&self, k: usize) -> (Ident, Ident) {
        if k < self.nq {
            (format_ident!("s{}", k), format_ident!("c{}", k))
        } else {
            let j = k - self.nq;
            (format_ident!("sm{}", j), format_ident!("cm{}", j))
        }
    }
}

impl Ctx<'_> {
    /// An operand: a temporary, an input, a literal, or `-` one of those.
    fn operand(&self, id: Id, chunk_local: &HashMap<Id, Ident>) -> syn::Expr {
        match self.g.node(id) {
            Node::Const(b) => {
                let x = f64::from_bits(b);
                if x < 0.0 {
                    ast::paren(ast::neg(ast::float(-x, self.scalar)))
                } else {
                    ast::float(x, self.scalar)
                }
            }
            Node::Input(i) => {
                let x = ast::index(ast::path(Arg::from_id(i.arg).ident()), i.index as usize);
                if self.lanes.is_some() {
                    ast::call(format_ident!("V"), x)
                } else {
                    x
                }
            }
            Node::Sin(i) | Node::Cos(i) => self.trig(self.g.node(id), i),
            Node::Neg(x) => ast::neg(self.operand(x, chunk_local)),
            _ => {
                if let Some(t) = chunk_local.get(&id) {
                    return ast::path(t.clone());
                }
                match &self.places[&id] {
                    Place::Temp(t) => ast::path(t.clone()),
                    Place::Slot(k) => ast::index(ast::path(format_ident!("w")), *k),
                }
            }
        }
    }

    /// An element of the result: the operand, or in a batched function its
    /// lanes (`t3.0`, `[0.5; LANES]` for a constant).
    fn output(&self, id: Id, chunk_local: &HashMap<Id, Ident>) -> syn::Expr {
        if self.lanes.is_none() {
            return self.operand(id, chunk_local);
        }
        match self.g.node(id) {
            Node::Const(b) => {
                let x = self.scalar.literal(f64::from_bits(b));
                syn::parse_quote!([#x; LANES])
            }
            Node::Input(i) => ast::index(ast::path(Arg::from_id(i.arg).ident()), i.index as usize),
            Node::Neg(_) => ast::field(ast::paren(self.operand(id, chunk_local)), 0),
            _ => ast::field(self.operand(id, chunk_local), 0),
        }
    }

    fn trig(&self, node: Node, a: Angle) -> syn::Expr {
        let k = self.slots.slot(a);
        let is_sin = matches!(node, Node::Sin(_));
        if self.split {
            ast::field(
                ast::index(ast::path(format_ident!("sc")), k),
                if is_sin { 0 } else { 1 },
            )
        } else {
            let (s, c) = self.slots.names(k);
            ast::path(if is_sin { s } else { c })
        }
    }

    /// Right-hand side of the statement defining `id`.
    fn rhs(&self, id: Id, local: &HashMap<Id, Ident>) -> syn::Expr {
        use syn::BinOp;
        match self.g.node(id) {
            Node::Add(a, b) => {
                // a + (−y) is a − y; a + (−c) is a − c.
                let neg_part = |x: Id| match self.g.node(x) {
                    Node::Neg(y) => Some(self.operand(y, local)),
                    Node::Const(bits) if f64::from_bits(bits) < 0.0 => {
                        Some(ast::float(-f64::from_bits(bits), self.scalar))
                    }
                    _ => None,
                };
                let sub = BinOp::Sub(Default::default());
                if let Some(y) = neg_part(b) {
                    ast::binary(self.operand(a, local), sub, y)
                } else if let Some(y) = neg_part(a) {
                    ast::binary(self.operand(b, local), sub, y)
                } else {
                    ast::binary(
                        self.operand(a, local),
                        BinOp::Add(Default::default()),
                        self.operand(b, local),
                    )
                }
            }
            Node::Mul(a, b) => {
                // Constant factor last reads like the formulas: `c0 * 0.425`.
                let mul = BinOp::Mul(Default::default());
                if self.g.value(a).is_some() {
                    ast::binary(self.operand(b, local), mul, self.operand(a, local))
                } else {
                    ast::binary(self.operand(a, local), mul, self.operand(b, local))
                }
            }
            Node::Div(a, b) => ast::binary(
                self.operand(a, local),
                BinOp::Div(Default::default()),
                self.operand(b, local),
            ),
            Node::Sqrt(a) => {
                let x = self.operand(a, local);
                if self.no_std {
                    let sqrt = self.scalar.libm("sqrt");
                    syn::parse_quote!(#sqrt(#x))
                } else {
                    syn::parse_quote!(#x.sqrt())
                }
            }
            n => unreachable!("{n:?} is not a statement"),
        }
    }
}

fn needs_statement(node: Node) -> bool {
    matches!(
        node,
        Node::Add(..) | Node::Mul(..) | Node::Div(..) | Node::Sqrt(..)
    )
}

fn operands(node: Node) -> Vec<Id> {
    match node {
        Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
        Node::Neg(a) | Node::Sqrt(a) => vec![a],
        _ => vec![],
    }
}

/// Emits `spec` as a `pub fn` (plus parts when split); returns tokens and stats.
pub fn emit_function(
    g: &Graph,
    spec: &FnSpec,
    sizes: &Sizes,
    opts: &EmitOptions,
) -> (Vec<syn::Item>, FnStats) {
    emit(g, spec, sizes, opts, None)
}

/// Emits `spec` in structure-of-arrays form over `lanes` lanes, for a
/// module's `batch` submodule ([`crate::batch`]): every number of an argument
/// or result becomes a row of lanes (`[f64; LANES]`), every temporary the lane type `V`, and
/// the statements are the scalar function's, so lane `k` of the result is
/// the scalar result of lane `k`'s inputs, bit for bit.
pub fn emit_batched_function(
    g: &Graph,
    spec: &FnSpec,
    sizes: &Sizes,
    opts: &EmitOptions,
    lanes: usize,
) -> (Vec<syn::Item>, FnStats) {
    // `V` has `sqrt`, `sin_cos`, `sin`, `cos` methods that call `libm` in a
    // no_std module: the statements use method syntax either way.
    let opts = EmitOptions {
        no_std: false,
        ..*opts
    };
    emit(g, spec, sizes, &opts, Some(lanes))
}

fn emit(
    g: &Graph,
    spec: &FnSpec,
    sizes: &Sizes,
    opts: &EmitOptions,
    lanes: Option<usize>,
) -> (Vec<syn::Item>, FnStats) {
    let batched = lanes.is_some();
    // How `Nq`/`Nv` are spelled (`sizes` is shadowed by the shapes below).
    let dims = *sizes;
    let scalar = opts.scalar;
    let float = scalar.ident();
    // Element type of argument and result arrays.
    let elem = if batched {
        quote!([#float; LANES])
    } else {
        quote!(#float)
    };
    let live = g.live(&spec.outputs);
    let ops = g.op_count(&spec.outputs);
    let stmts: Vec<Id> = (0..g.len())
        .filter(|&i| live[i])
        .map(Id::from_index)
        .filter(|&id| needs_statement(g.node(id)))
        .collect();

    // Which inputs and trig values are used.
    let mut used_args = [false; Arg::ALL.len()];
    // Scaled angles (of mimic joints) get trig slots after the coordinates'.
    let nq = sizes.nq;
    let mut scaled: Vec<Angle> = (0..g.len())
        .filter(|&i| live[i])
        .filter_map(|i| match g.node(Id::from_index(i)) {
            Node::Sin(a) | Node::Cos(a) if !a.is_plain() => Some(a),
            _ => None,
        })
        .collect();
    scaled.sort();
    scaled.dedup();
    let slots = TrigSlots { nq, scaled };
    // [sin used, cos used] per trig slot.
    let mut trig_used = vec![[false; 2]; slots.len()];
    for i in 0..g.len() {
        if !live[i] {
            continue;
        }
        match g.node(Id::from_index(i)) {
            Node::Input(x) => used_args[x.arg as usize] = true,
            Node::Sin(a) => {
                used_args[a.input.arg as usize] = true;
                trig_used[slots.slot(a)][0] = true;
            }
            Node::Cos(a) => {
                used_args[a.input.arg as usize] = true;
                trig_used[slots.slot(a)][1] = true;
            }
            _ => {}
        }
    }
    let n_slots_trig = slots.len();

    let name = format_ident!("{}", spec.name);
    let doc: Vec<TokenStream> = spec.doc.iter().map(|d| quote!(#[doc = #d])).collect();
    let arg_decls: Vec<TokenStream> = spec
        .args
        .iter()
        .map(|&a| {
            let n = if used_args[a.id() as usize] {
                a.ident()
            } else {
                format_ident!("_{}", a.name())
            };
            let len = a.len().tokens_in(&dims);
            quote!(#n: &[#elem; #len])
        })
        .collect();
    let array_ty = |shape: &[Dim]| {
        shape.iter().rev().fold(elem.clone(), |inner, d| {
            let d = d.tokens_in(&dims);
            quote!([#inner; #d])
        })
    };
    let ret_ty = match spec.shape.as_slice() {
        [one] => array_ty(one),
        many => {
            let tys: Vec<TokenStream> = many.iter().map(|s| array_ty(s)).collect();
            quote!((#(#tys),*))
        }
    };
    let sizes: Vec<Vec<usize>> = spec
        .shape
        .iter()
        .map(|s| s.iter().map(|d| d.size(sizes)).collect())
        .collect();
    let lints = quote!(#[allow(clippy::all, clippy::pedantic, clippy::nursery, unused_parens)]);

    let split = stmts.len() > opts.max_statements;
    let mut ctx = Ctx {
        g,
        lanes,
        places: HashMap::new(),
        no_std: opts.no_std,
        scalar,
        split,
        slots,
    };
    let sin_cos = |q: TokenStream| {
        if opts.fast_trig {
            quote!(sincos(#q))
        } else if opts.no_std {
            let sincos = scalar.libm("sincos");
            quote!(#sincos(#q))
        } else {
            quote!(#q.sin_cos())
        }
    };

    if !split {
        // The module's `sincos`, inline, or out of line where the function
        // takes many angles (see `OUTLINED_SINCOS_ABOVE`).
        let angles = trig_used.iter().filter(|u| u[0] || u[1]).count();
        let fast = if !batched && angles > OUTLINED_SINCOS_ABOVE {
            format_ident!("sincos_outlined")
        } else {
            format_ident!("sincos")
        };
        let mut body = Vec::new();
        for (k, used) in trig_used.iter().enumerate() {
            let (s, c) = ctx.slots.names(k);
            let x = ctx.slots.angle_tokens(k, batched, scalar);
            let (sin, cos) = (scalar.libm("sin"), scalar.libm("cos"));
            body.push(match (used, opts.no_std) {
                _ if opts.fast_trig && used == &[true, true] => {
                    quote!(let (#s, #c) = #fast(#x);)
                }
                _ if opts.fast_trig && used[0] => quote!(let #s = #fast(#x).0;),
                _ if opts.fast_trig && used[1] => quote!(let #c = #fast(#x).1;),
                ([true, true], _) => {
                    let call = sin_cos(x);
                    quote!(let (#s, #c) = #call;)
                }
                ([true, false], false) => quote!(let #s = #x.sin();),
                ([true, false], true) => quote!(let #s = #sin(#x);),
                ([false, true], false) => quote!(let #c = #x.cos();),
                ([false, true], true) => quote!(let #c = #cos(#x);),
                ([false, false], _) => continue,
            });
        }
        let empty = HashMap::new();
        let mut item: syn::ItemFn = syn::parse_quote! {
            #(#doc)*
            #lints
            #[inline]
            pub fn #name(#(#arg_decls),*) -> #ret_ty {
                #(#body)*
            }
        };
        item.block.stmts.reserve(stmts.len() + 1);
        for (n, &id) in stmts.iter().enumerate() {
            let t = format_ident!("t{}", n);
            item.block
                .stmts
                .push(ast::let_(t.clone(), ctx.rhs(id, &empty)));
            ctx.places.insert(id, Place::Temp(t));
        }
        let result = nest_all(&sizes, &spec.outputs, &|id| ctx.output(id, &empty));
        item.block.stmts.push(syn::Stmt::Expr(result, None));
        let stats = FnStats {
            name: spec.name.clone(),
            ops,
            statements: stmts.len(),
            parts: 1,
            formulations: spec.formulations.clone(),
        };
        return (vec![syn::Item::Fn(item)], stats);
    }

    // Split: chunk k defines stmts[k*L..(k+1)*L]; values read outside their
    // chunk, and outputs, live in slots of the scratch array `w`.
    let limit = opts.max_statements.clamp(1, PART_STATEMENTS);
    let chunk_of: HashMap<Id, usize> = stmts
        .iter()
        .enumerate()
        .map(|(n, &id)| (id, n / limit))
        .collect();
    let mut slot_of: HashMap<Id, usize> = HashMap::new();
    let need_slot = |id: Id, slot_of: &mut HashMap<Id, usize>| {
        let next = slot_of.len();
        slot_of.entry(id).or_insert(next);
    };
    let resolve = |mut id: Id| {
        while let Node::Neg(x) = g.node(id) {
            id = x;
        }
        id
    };
    for &id in &stmts {
        for op in operands(g.node(id)) {
            let op = resolve(op);
            if chunk_of.get(&op).is_some_and(|&c| c != chunk_of[&id]) {
                need_slot(op, &mut slot_of);
            }
        }
    }
    for &o in &spec.outputs {
        let o = resolve(o);
        if chunk_of.contains_key(&o) {
            need_slot(o, &mut slot_of);
        }
    }
    let n_slots = slot_of.len().max(1);
    let n_chunks = stmts.len().div_ceil(limit);
    for (&id, &s) in &slot_of {
        ctx.places.insert(id, Place::Slot(s));
    }
    let all_args: Vec<TokenStream> = spec
        .args
        .iter()
        .map(|&a| {
            let n = a.ident();
            let len = a.len().tokens_in(&dims);
            quote!(#n: &[#elem; #len])
        })
        .collect();
    let call_args: Vec<Ident> = spec.args.iter().map(|&a| a.ident()).collect();
    let nq_len = match n_slots_trig - nq {
        0 => Dim::Nq.tokens_in(&dims),
        extra => {
            let nq = Dim::Nq.tokens_in(&dims);
            let extra = Literal::usize_unsuffixed(extra);
            quote!(#nq + #extra)
        }
    };
    let n_slots_l = Literal::usize_unsuffixed(n_slots);
    // Types of the trig slots and the scratch array, and the values of unused slots.
    let (lane_ty, zero, one) = if batched {
        (quote!(V), quote!(V([0.0; LANES])), quote!(V([1.0; LANES])))
    } else {
        let zero: TokenStream = format!("0.0{float}").parse().expect("a literal");
        (quote!(#float), zero, quote!(1.0))
    };
    let sc_ty = if batched {
        quote!((V, V))
    } else {
        quote!((#float, #float))
    };
    let mut parts = Vec::new();
    let mut calls = Vec::new();
    for c in 0..n_chunks {
        let part = format_ident!("{}_part{}", spec.name, c);
        let mut local: HashMap<Id, Ident> = HashMap::new();
        let mut item: syn::ItemFn = syn::parse_quote! {
            #[allow(unused_variables, clippy::all, clippy::pedantic, clippy::nursery, unused_parens)]
            #[inline(never)]
            fn #part(#(#all_args,)* sc: &[#sc_ty; #nq_len], w: &mut [#lane_ty; #n_slots_l]) {}
        };
        for (n, &id) in stmts.iter().enumerate().skip(c * limit).take(limit) {
            let t = format_ident!("t{}", n);
            item.block
                .stmts
                .push(ast::let_(t.clone(), ctx.rhs(id, &local)));
            if let Some(&s) = slot_of.get(&id) {
                let slot = ast::index(ast::path(format_ident!("w")), s);
                item.block
                    .stmts
                    .push(ast::assign(slot, ast::path(t.clone())));
            }
            local.insert(id, t);
        }
        parts.push(syn::Item::Fn(item));
        calls.push(quote!(#part(#(#call_args,)* &sc, &mut w);));
    }
    let sc_items: Vec<TokenStream> = (0..n_slots_trig)
        .map(|k| {
            if trig_used[k] != [false, false] {
                let x = ctx.slots.angle_tokens(k, batched, scalar);
                if opts.fast_trig && !batched {
                    // See `sincos_outlined`: a split function is large.
                    quote!(sincos_outlined(#x))
                } else {
                    sin_cos(x)
                }
            } else {
                if batched {
                    quote!((#zero, #one))
                } else {
                    quote!((0.0, 1.0))
                }
            }
        })
        .collect();
    let empty = HashMap::new();
    let result = nest_all(&sizes, &spec.outputs, &|id| ctx.output(id, &empty));
    let mut outer: syn::ItemFn = syn::parse_quote! {
        #(#doc)*
        #lints
        #[allow(unused_variables)]
        pub fn #name(#(#all_args),*) -> #ret_ty {
            let sc: [#sc_ty; #nq_len] = [#(#sc_items),*];
            let mut w = [#zero; #n_slots_l];
            #(#calls)*
        }
    };
    outer.block.stmts.push(syn::Stmt::Expr(result, None));
    parts.push(syn::Item::Fn(outer));
    let stats = FnStats {
        name: spec.name.clone(),
        ops,
        statements: stmts.len(),
        parts: n_chunks,
        formulations: spec.formulations.clone(),
    };
    (parts, stats)
}

/// The return value: one nested array, or a tuple of them.
fn nest_all(shapes: &[Vec<usize>], outputs: &[Id], render: &dyn Fn(Id) -> syn::Expr) -> syn::Expr {
    let mut parts = Vec::with_capacity(shapes.len());
    let mut start = 0;
    for sizes in shapes {
        let len: usize = sizes.iter().product();
        parts.push(nest(sizes, &outputs[start..start + len], render));
        start += len;
    }
    if parts.len() == 1 {
        parts.pop().expect("one part")
    } else {
        ast::tuple(parts)
    }
}

/// Nested array literal of `outputs` (row-major) with the given sizes.
fn nest(sizes: &[usize], outputs: &[Id], render: &dyn Fn(Id) -> syn::Expr) -> syn::Expr {
    match sizes {
        [] => render(outputs[0]),
        [n, rest @ ..] => {
            let stride: usize = rest.iter().product();
            ast::array(
                (0..*n)
                    .map(|i| nest(rest, &outputs[i * stride..(i + 1) * stride], render))
                    .collect(),
            )
        }
    }
}
