//! Names are data, never code: links, joints, the robot and the file named
//! like Rust keywords, with quotes, `*/`, `//`, newlines, backticks, unicode,
//! direction overrides or `"); std::process::exit(1); //` give a module that
//! compiles without warnings (`rustc -D warnings`) and holds exactly the items
//! the generator means to emit; the names appear only as string-literal
//! values (checked to round-trip exactly) and escaped in comments.

mod common;

use std::collections::BTreeSet;
use std::process::Command;

use proc_macro2::{TokenStream, TokenTree};
use quote::ToTokens;
use symdyn::codegen::{Options, generate};
use symdyn::runtime::Model;

/// XML attribute text for any string: `&`, `<`, `>`, `"` and every
/// non-printable-ASCII character as a character reference.
fn attr(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c if (' '..='~').contains(&c) => out.push(c),
            c => out.push_str(&format!("&#{};", c as u32)),
        }
    }
    out
}

const EXIT: &str = "\"); std::process::exit(1); //";
const ROBOT: &str = "robot\"; pub fn evil() {} // */ \n#![no_std]";

/// (joint name, joint type, child link name); every child is a leaf and a tip.
fn branches() -> Vec<(&'static str, &'static str, &'static str)> {
    vec![
        (EXIT, "revolute", "Self"),
        ("*/ fn evil() {} /*", "continuous", "self"),
        ("line\nbreak\r\n}", "revolute", EXIT),
        ("ünïcödé 🤖 \u{202e}gnp.exe", "prismatic", "ünïcödé 关节 🤖"),
        (
            "// comment \\ back`tick` 'q'",
            "revolute",
            "#[doc = \"x\"] //! inner",
        ),
        ("tab\there r#fn", "revolute", "SELF"),
        ("crate", "revolute", "fn"),
        ("super::", "revolute", "FN"),
        ("fk_self_2", "revolute", "self_2"),
    ]
}

fn hostile_urdf() -> String {
    let inertial = "<inertial><origin xyz=\"0.1 0.02 0\"/><mass value=\"1\"/>\
        <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.02\"/></inertial>";
    let mut s = format!(
        "<robot name=\"{}\">\n<link name=\"base\"/>\n<link name=\"{}\">{inertial}</link>\n\
         <joint name=\"{}\" type=\"revolute\"><parent link=\"base\"/><child link=\"{}\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
        attr(ROBOT),
        attr("crate"),
        attr("fn"),
        attr("crate")
    );
    for (i, (joint, kind, link)) in branches().into_iter().enumerate() {
        let axis = ["1 0 0", "0 1 0", "0 0 1"][i % 3];
        s.push_str(&format!(
            "<link name=\"{}\">{inertial}</link>\n\
             <joint name=\"{}\" type=\"{kind}\"><parent link=\"{}\"/><child link=\"{}\"/>\
             <origin xyz=\"0.1 0 {}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            attr(link),
            attr(joint),
            attr("crate"),
            attr(link),
            0.01 * i as f64,
        ));
    }
    s.push_str("</robot>\n");
    s
}

const SOURCE: &str = "dir/evil\n*/ \"file`.urdf";

fn hostile_model() -> Model {
    Model::from_urdf_str(&hostile_urdf(), SOURCE).expect("hostile names are valid URDF")
}

fn hostile_module() -> (Model, String) {
    let model = hostile_model();
    let opts = Options {
        tips: branches().iter().map(|b| b.2.to_string()).collect(),
        ..Options::default()
    };
    let src = generate(&model, &opts).expect("generates").source;
    (model, src)
}

#[test]
fn names_round_trip_through_the_parser() {
    let model = hostile_model();
    assert_eq!(model.name, ROBOT);
    let mut joints: Vec<&str> = vec!["fn"];
    joints.extend(branches().iter().map(|b| b.0));
    let got: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(got, joints, "joint names survive XML escaping exactly");
    let mut tips: Vec<&str> = branches().iter().map(|b| b.2).collect();
    tips.sort_unstable();
    let mut got = model.tip_candidates();
    got.sort_unstable();
    assert_eq!(got, tips);
}

/// String-literal values of `pub const NAME: [&str; _] = [...]` or `&str`.
fn string_const(file: &syn::File, name: &str) -> Vec<String> {
    for item in &file.items {
        if let syn::Item::Const(c) = item
            && c.ident == name
        {
            let lits: Vec<String> = match &*c.expr {
                syn::Expr::Lit(l) => vec![lit_str(&l.lit)],
                syn::Expr::Array(a) => a
                    .elems
                    .iter()
                    .map(|e| match e {
                        syn::Expr::Lit(l) => lit_str(&l.lit),
                        other => panic!("{name}: not a literal: {}", other.to_token_stream()),
                    })
                    .collect(),
                other => panic!("{name}: unexpected {}", other.to_token_stream()),
            };
            return lits;
        }
    }
    panic!("no const {name}");
}

fn lit_str(l: &syn::Lit) -> String {
    match l {
        syn::Lit::Str(s) => s.value(),
        other => panic!("not a string literal: {}", other.to_token_stream()),
    }
}

/// Every identifier in a token stream, through groups.
fn idents(ts: TokenStream, out: &mut BTreeSet<String>) {
    for t in ts {
        match t {
            TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            TokenTree::Group(g) => idents(g.stream(), out),
            _ => {}
        }
    }
}

#[test]
fn hostile_names_give_exactly_the_intended_items() {
    let (model, src) = hostile_module();
    let file: syn::File = syn::parse_file(&src).expect("the module parses");
    assert!(file.shebang.is_none());
    assert!(file.attrs.is_empty(), "no inner attributes");

    // Tip function names: sanitised, and distinct even where the sanitised
    // forms collide ("Self", "self", "SELF" all become `self_`; "fn" and
    // "FN" become `fn_`; a tip literally named "self_2" must not clash with
    // the second `self` tip).
    let tip_idents = [
        "self_",
        "self_2",
        "std_process_exit_1",
        "n_c_d",
        "doc_x_inner",
        "self_3",
        "fn_",
        "fn_2",
        "self_2_2",
    ];
    let mut expected: BTreeSet<String> = [
        "ROBOT_NAME",
        "Scalar",
        "DOF",
        "JOINT_NAMES",
        "JOINT_TYPES",
        "Q_MIN",
        "Q_MAX",
        "VELOCITY_LIMIT",
        "EFFORT_LIMIT",
        "GRAVITY",
        "TIP_LINKS",
        "fk",
        "jacobian",
        "fk_jacobian",
        "mass_matrix",
        "christoffel",
        "coriolis_matrix",
        "gravity",
        "inverse_dynamics",
        "forward_dynamics",
        "kinetic_energy",
        "potential_energy",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for t in tip_idents {
        expected.insert(format!("fk_{t}"));
        expected.insert(format!("jacobian_{t}"));
        expected.insert(format!("fk_jacobian_{t}"));
    }
    // The module's own private trig helpers (fast_trig, the default): the
    // inline one, its kernel (shared with the batch's lanes), and the copy
    // the split functions call out of line.
    let private: BTreeSet<String> = ["sincos", "sincos_kernel", "sincos_outlined"]
        .map(String::from)
        .into();

    let mut items = BTreeSet::new();
    for item in &file.items {
        let (name, public) = match item {
            syn::Item::Const(c) => (
                c.ident.to_string(),
                matches!(c.vis, syn::Visibility::Public(_)),
            ),
            syn::Item::Fn(f) => (
                f.sig.ident.to_string(),
                matches!(f.vis, syn::Visibility::Public(_)),
            ),
            syn::Item::Type(t) => (
                t.ident.to_string(),
                matches!(t.vis, syn::Visibility::Public(_)),
            ),
            other => panic!("unexpected item: {}", other.to_token_stream()),
        };
        assert_eq!(public, !private.contains(&name), "{name}: visibility");
        assert!(items.insert(name.clone()), "{name} is defined twice");
    }
    expected.extend(private);
    assert_eq!(
        items, expected,
        "the module holds exactly the intended items"
    );

    // The names are there as data, exactly.
    assert_eq!(string_const(&file, "ROBOT_NAME"), vec![ROBOT.to_string()]);
    let joints: Vec<String> = model.joints.iter().map(|j| j.name.clone()).collect();
    assert_eq!(string_const(&file, "JOINT_NAMES"), joints);
    let tips: Vec<String> = branches().iter().map(|b| b.2.to_string()).collect();
    assert_eq!(string_const(&file, "TIP_LINKS"), tips);

    // No hostile word became code: the identifiers are the emitter's own.
    let mut ids = BTreeSet::new();
    idents(file.to_token_stream(), &mut ids);
    for bad in [
        "std", "process", "exit", "evil", "Self", "self", "crate", "super", "no_std", "r",
    ] {
        assert!(!ids.contains(bad), "identifier `{bad}` in the emitted code");
    }

    // Comments show names escaped: the header (the `//` lines before the
    // code) is printable ASCII only, and no comment holds a raw character
    // that only the hostile names have (the generator's own docs use `²`, `Γ`).
    let header: Vec<&str> = src.lines().take_while(|l| l.starts_with("//")).collect();
    assert!(header.len() > 5);
    for line in &header {
        assert!(
            line.chars().all(|c| (' '..='~').contains(&c)),
            "header line with a raw non-ASCII or control character: {line:?}"
        );
    }
    let raw: BTreeSet<char> = branches()
        .iter()
        .flat_map(|b| [b.0, b.2])
        .chain([ROBOT, SOURCE])
        .flat_map(str::chars)
        .filter(|c| !(' '..='~').contains(c))
        .collect();
    assert!(raw.contains(&'\u{202e}') && raw.contains(&'🤖') && raw.contains(&'\n'));
    for line in src.lines().filter(|l| l.trim_start().starts_with("//")) {
        assert!(
            !line.chars().any(|c| raw.contains(&c)),
            "comment with a raw character of a name: {line:?}"
        );
    }
    assert!(
        src.contains("\\u{1f916}"),
        "the robot emoji is shown escaped"
    );
    assert!(
        src.contains("std::process::exit(1)"),
        "the name is shown (escaped) somewhere"
    );
    for line in src.lines().filter(|l| l.contains("std::process::exit(1)")) {
        let t = line.trim_start();
        assert!(
            t.starts_with("//")
                || t.starts_with('"')
                || t.starts_with("pub const")
                || t.contains("\\\""),
            "only in comments or string literals: {line}"
        );
    }
}

#[test]
fn hostile_module_compiles_without_warnings() {
    let (_, src) = hostile_module();
    if let Err(e) = common::rustc_check("hostile.rs", &src) {
        panic!("rustc failed or warned:\n{e}");
    }
}

/// The same through the CLI, with hostile `--name` and `--tip` values.
#[test]
fn hostile_names_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("hostile.urdf");
    std::fs::write(&urdf, hostile_urdf()).unwrap();
    let out_rs = dir.path().join("out.rs");
    let out = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args([
            "generate",
            urdf.to_str().unwrap(),
            "--name",
            EXIT,
            "--tip",
            EXIT,
            "--tip",
            "Self",
        ])
        .arg("-o")
        .arg(&out_rs)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let src = std::fs::read_to_string(&out_rs).unwrap();
    let file: syn::File = syn::parse_file(&src).unwrap();
    assert_eq!(string_const(&file, "ROBOT_NAME"), vec![EXIT.to_string()]);
    assert_eq!(
        string_const(&file, "TIP_LINKS"),
        vec![EXIT.to_string(), "Self".to_string()]
    );
    let fns: BTreeSet<String> = file
        .items
        .iter()
        .filter_map(|i| match i {
            syn::Item::Fn(f) => Some(f.sig.ident.to_string()),
            _ => None,
        })
        .filter(|n| n.starts_with("fk"))
        .collect();
    let want: BTreeSet<String> = [
        "fk",
        "fk_std_process_exit_1",
        "fk_self_",
        "fk_jacobian",
        "fk_jacobian_std_process_exit_1",
        "fk_jacobian_self_",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    assert_eq!(fns, want);
}
