//! The UR5e and the Panda with every optional function (`--parameters`,
//! `--derivatives`), for `benches/extras.rs` and `benches/pinocchio.rs`; with
//! 8-lane batch modules, plus a UR5e whose 4-lane batch is expressed with the
//! `wide` crate instead of plain arrays (the measurement behind that choice),
//! for `benches/batch.rs`; the bundled humanoid (every leaf a tip) and a
//! random 32-joint chain (the scaling study's, `support/random_urdf.rs`, seed
//! 7; written to OUT_DIR so that Pinocchio loads the same file), for
//! `benches/pinocchio.rs`; the quadruped and the humanoid on a floating
//! base, for `benches/floating.rs`.

#[path = "support/random_urdf.rs"]
#[allow(dead_code)]
mod random_urdf;

use symdyn_codegen::{Builder, Function};

fn fail(e: impl std::fmt::Display) -> ! {
    eprintln!("error: {e}");
    std::process::exit(1);
}

fn main() {
    for name in ["ur5e", "panda"] {
        let result = Builder::new(format!("../generated/robots/{name}.urdf"))
            .module_name(&format!("{name}_extras"))
            .parameters(true)
            .derivatives(true)
            .generate();
        if let Err(e) = result {
            fail(e);
        }
        // The batch bench times FK, J, M, g, ID, FD: Γ and C (n³) only cost compile time.
        let result = Builder::new(format!("../generated/robots/{name}.urdf"))
            .module_name(&format!("{name}_l8"))
            .lanes(8)
            .skip(Function::Christoffel)
            .skip(Function::CoriolisMatrix)
            .generate();
        if let Err(e) = result {
            fail(e);
        }
    }
    let ur5e = Builder::new("../generated/robots/ur5e.urdf")
        .lanes(4)
        .skip(Function::Christoffel)
        .skip(Function::CoriolisMatrix)
        .generate_source()
        .unwrap_or_else(|e| fail(e));
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let wide = with_wide_lanes(&ur5e.source);
    let path = out.join("ur5e_wide.rs");
    if std::fs::read_to_string(&path).ok().as_deref() != Some(wide.as_str()) {
        std::fs::write(&path, wide).unwrap_or_else(|e| fail(e));
    }
    if let Err(e) = Builder::new("../generated/robots/humanoid.urdf")
        .module_name("humanoid")
        .tip("all")
        .generate()
    {
        fail(e);
    }
    let chain = random_urdf::random_robot(random_urdf::Shape::Chain, 32, 7);
    let chain_path = out.join("chain32.urdf");
    // Written only when changed: the Builder below prints rerun-if-changed
    // for it, and a file rewritten on every run made every `cargo bench`
    // re-run this script and recompile the benches.
    write_if_changed(&chain_path, &chain.urdf);
    write_if_changed(&out.join("chain32.tip"), &chain.tip);
    // The Christoffel symbols (32³ outputs) are not compared: Pinocchio has none.
    if let Err(e) = Builder::new(&chain_path)
        .module_name("chain32")
        .tip(&chain.tip)
        .skip(Function::Christoffel)
        .generate()
    {
        fail(e);
    }
    // The quadruped and the humanoid on a floating base, for benches/floating.rs
    // (the quadruped's module is also the bundled one; the humanoid's is
    // generated here only, to keep its compile time out of the test suite).
    let floating: [(&str, &[&str]); 2] = [
        ("quadruped", &["FR_foot", "FL_foot", "RR_foot", "RL_foot"]),
        (
            "humanoid",
            &["left_ankle_pitch_link", "right_ankle_pitch_link"],
        ),
    ];
    for (name, feet) in floating {
        // The quadruped with the derivatives, as the bundled module; the
        // humanoid without (41 s more CPU to compile, BENCHMARKS.md).
        let mut builder = symdyn_codegen::Builder::new(format!("../generated/robots/{name}.urdf"))
            .module_name(&format!("{name}_floating"))
            .floating_base(true)
            .derivatives(name == "quadruped");
        for foot in feet {
            builder = builder.tip(foot);
        }
        if let Err(e) = builder.generate() {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=support/random_urdf.rs");
}

fn write_if_changed(path: &std::path::Path, text: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).unwrap_or_else(|e| fail(e));
    }
}

/// Replaces the identifier `from` by `to` (whole words only).
fn rename(text: &str, from: &str, to: &str) -> String {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(from) {
        let before = rest[..i].chars().next_back().is_some_and(word);
        let after = rest[i + from.len()..].chars().next().is_some_and(word);
        out.push_str(&rest[..i]);
        out.push_str(if before || after { from } else { to });
        rest = &rest[i + from.len()..];
    }
    out.push_str(rest);
    out
}

/// The 4-lane batch module with its lane type over `wide::f64x4` instead of
/// `[f64; 4]`: the plain-array lane type becomes `A` (its `sincos` kept, on
/// arrays), `V` wraps an `f64x4`, inputs `V(q[i])` become `V(W::from(q[i]))`
/// and outputs `t.0` become `t.0.to_array()`. The statements are untouched.
fn with_wide_lanes(source: &str) -> String {
    let start = source.find("pub mod batch {").expect("a batch module");
    let (scalar, batch) = source.split_at(start);
    let t0 = batch.find("    /// One `f64` per lane").expect("lane type");
    let t1 = batch.find("    /// [`super::").expect("functions");
    let template = rename(&batch[t0..t1], "V", "A").replace("fn sincos(", "fn sincos_a(");
    let wide = r#"
    type W = wide::f64x4;
    #[derive(Clone, Copy)]
    struct V(W);
    impl core::ops::Add for V { type Output = V; #[inline(always)] fn add(self, b: V) -> V { V(self.0 + b.0) } }
    impl core::ops::Sub for V { type Output = V; #[inline(always)] fn sub(self, b: V) -> V { V(self.0 - b.0) } }
    impl core::ops::Mul for V { type Output = V; #[inline(always)] fn mul(self, b: V) -> V { V(self.0 * b.0) } }
    impl core::ops::Div for V { type Output = V; #[inline(always)] fn div(self, b: V) -> V { V(self.0 / b.0) } }
    impl core::ops::Add<f64> for V { type Output = V; #[inline(always)] fn add(self, b: f64) -> V { V(self.0 + W::splat(b)) } }
    impl core::ops::Sub<f64> for V { type Output = V; #[inline(always)] fn sub(self, b: f64) -> V { V(self.0 - W::splat(b)) } }
    impl core::ops::Mul<f64> for V { type Output = V; #[inline(always)] fn mul(self, b: f64) -> V { V(self.0 * W::splat(b)) } }
    impl core::ops::Div<f64> for V { type Output = V; #[inline(always)] fn div(self, b: f64) -> V { V(self.0 / W::splat(b)) } }
    impl core::ops::Add<V> for f64 { type Output = V; #[inline(always)] fn add(self, b: V) -> V { V(W::splat(self) + b.0) } }
    impl core::ops::Sub<V> for f64 { type Output = V; #[inline(always)] fn sub(self, b: V) -> V { V(W::splat(self) - b.0) } }
    impl core::ops::Mul<V> for f64 { type Output = V; #[inline(always)] fn mul(self, b: V) -> V { V(W::splat(self) * b.0) } }
    impl core::ops::Div<V> for f64 { type Output = V; #[inline(always)] fn div(self, b: V) -> V { V(W::splat(self) / b.0) } }
    impl core::ops::Neg for V { type Output = V; #[inline(always)] fn neg(self) -> V { V(-self.0) } }
    #[inline(always)]
    fn sincos(x: V) -> (V, V) {
        let (s, c) = sincos_a(A(x.0.to_array()));
        (V(W::from(s.0)), V(W::from(c.0))) 
    }
"#;
    let functions = &batch[t1..];
    // Inputs and lane constants: `V(x)` → `V(W::from(x))`.
    let mut f = String::with_capacity(functions.len() * 2);
    let mut rest = functions;
    while let Some(i) = rest.find("V(") {
        let before = rest[..i].chars().next_back();
        f.push_str(&rest[..i + 2]);
        rest = &rest[i + 2..];
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        // The matching parenthesis.
        let mut depth = 1;
        let end = rest
            .char_indices()
            .find(|&(_, c)| {
                depth += match c {
                    '(' => 1,
                    ')' => -1,
                    _ => 0,
                };
                depth == 0
            })
            .expect("balanced")
            .0;
        f.push_str("W::from(");
        f.push_str(&rest[..end]);
        f.push(')');
        rest = &rest[end..];
    }
    f.push_str(rest);
    // Outputs: `t3.0` before `,`, `]` or `}` (after an identifier, `]` or `)`) → `t3.0.to_array()`.
    let mut g = String::with_capacity(f.len() * 2);
    let mut last = 0;
    for (i, _) in f.match_indices(".0") {
        let next = f[i + 2..].trim_start().chars().next();
        let prev = f[..i].chars().next_back();
        let ident_start = f[..i]
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |k| k + 1);
        let is_ident = f[ident_start..i]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
        if matches!(next, Some(',' | ']' | '}')) && (matches!(prev, Some(']' | ')')) || is_ident) {
            g.push_str(&f[last..i]);
            g.push_str(".0.to_array()");
            last = i + 2;
        }
    }
    g.push_str(&f[last..]);
    format!("{scalar}{}{template}{wide}{g}", &batch[..t0])
}
