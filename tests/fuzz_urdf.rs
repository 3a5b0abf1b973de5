//! Property test ("fuzzing" on the stable toolchain, with `proptest` under
//! `cargo test`): random edits of the bundled URDFs (`generated/robots/*.urdf`)
//! never make the parser or the generator panic. Each mutated document is
//! either refused with a `ModelError` (one line, naming the file) or turned
//! into a module that `syn` parses; the first few accepted mutants that differ
//! from the original are compiled with `rustc -D warnings` too.
//!
//! Edits: numbers (NaN, ±inf, an overflowing literal, negative, huge, tiny, 0,
//! random, garbage), names (a duplicate of another name, hostile text, empty),
//! structure (delete or duplicate a line or an element, swap a joint's parent
//! and child, change a joint's type, truncate the file).
//!
//! Case count: 512 by default. One mutant costs ~30 ms on average in release
//! (many are refused early; a 7-DoF arm with dynamics takes 0.1-0.2 s to
//! generate), and the three rustc checks a few seconds: about 20 s in all in
//! release on the 2-core CI machine, a third of the 60 s budget (1000 cases
//! took 31-46 s). Override with `PROPTEST_CASES=N`; the seed is fixed so CI
//! is reproducible, and
//! `SYMDYN_FUZZ_SEED=N` explores other mutants.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Mutex;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use symdyn::codegen::{Options, generate};
use symdyn::runtime::Model;

const DEFAULT_CASES: u32 = 512;
/// Accepted mutants compiled with rustc (each takes a few seconds).
const COMPILED: usize = 3;

fn robots() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    assert!(v.len() >= 3, "bundled robots found in {}", dir.display());
    v
}

const HOSTILE: &[&str] = &[
    "fn",
    "Self",
    "crate",
    "\"); std::process::exit(1); //",
    "*/ fn evil() {} /*",
    "a&#10;b",
    "&quot;&apos;`",
    "ünïcödé 🤖",
    "&#x202e;txt",
    "",
    " ",
    "&amp;lt;",
];

const NUMBERS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "infinity",
    "1e999",
    "-1e999",
    "1e300",
    "-1e300",
    "1e-300",
    "0",
    "-0",
    "-1",
    "-0.5",
    "1e30",
    "abc",
    "",
    "1 2",
    "0x10",
    "1e",
    "+",
    "NaN NaN NaN",
];

#[derive(Clone, Debug)]
enum Edit {
    /// Replace the `which`-th number in the text.
    Number {
        which: usize,
        value: NumberValue,
    },
    /// Replace the `which`-th `name="…"`/`link="…"` value.
    Name {
        which: usize,
        value: NameValue,
    },
    DeleteLine(usize),
    DuplicateLine(usize),
    /// Delete the `which`-th `<link`/`<joint` element.
    DeleteElement(usize),
    DuplicateElement(usize),
    SwapParentChild(usize),
    JointType {
        which: usize,
        to: usize,
    },
    Truncate(usize),
}

#[derive(Clone, Debug)]
enum NumberValue {
    Fixed(usize),
    Random(f64),
    Negated,
}

#[derive(Clone, Debug)]
enum NameValue {
    /// The value of another name attribute: duplicates, or a reference moved.
    CopyOf(usize),
    Hostile(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let idx = any::<prop::sample::Index>();
    prop_oneof![
        4 => (idx.clone(), prop_oneof![
            (0..NUMBERS.len()).prop_map(NumberValue::Fixed),
            (-1e6f64..1e6).prop_map(NumberValue::Random),
            Just(NumberValue::Negated),
        ])
            .prop_map(|(i, value)| Edit::Number { which: i.index(usize::MAX), value }),
        3 => (idx.clone(), prop_oneof![
            any::<usize>().prop_map(NameValue::CopyOf),
            (0..HOSTILE.len()).prop_map(NameValue::Hostile),
        ])
            .prop_map(|(i, value)| Edit::Name { which: i.index(usize::MAX), value }),
        1 => idx.clone().prop_map(|i| Edit::DeleteLine(i.index(usize::MAX))),
        1 => idx.clone().prop_map(|i| Edit::DuplicateLine(i.index(usize::MAX))),
        1 => idx.clone().prop_map(|i| Edit::DeleteElement(i.index(usize::MAX))),
        1 => idx.clone().prop_map(|i| Edit::DuplicateElement(i.index(usize::MAX))),
        1 => idx.clone().prop_map(|i| Edit::SwapParentChild(i.index(usize::MAX))),
        1 => (idx.clone(), 0..JOINT_TYPES.len())
            .prop_map(|(i, to)| Edit::JointType { which: i.index(usize::MAX), to }),
        1 => idx.prop_map(|i| Edit::Truncate(i.index(usize::MAX))),
    ]
}

const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
    "hinge",
];

/// Byte ranges of the numbers in attribute values.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut in_attr = false;
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'"' {
            in_attr = !in_attr;
            i += 1;
            continue;
        }
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        if in_attr && starts && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_') {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                i += 1;
            }
            spans.push((s, i));
            continue;
        }
        i += 1;
    }
    spans
}

/// Byte ranges of the values of `name="…"` and `link="…"`.
fn name_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    for key in [" name=\"", " link=\""] {
        let mut from = 0;
        while let Some(p) = text[from..].find(key) {
            let s = from + p + key.len();
            let Some(len) = text[s..].find('"') else {
                break;
            };
            spans.push((s, s + len));
            from = s + len;
        }
    }
    spans.sort_unstable();
    spans
}

/// Byte ranges of whole `<link …>…</link>` / `<joint …>…</joint>` elements.
fn element_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    for tag in ["link", "joint"] {
        let open = format!("<{tag} ");
        let close = format!("</{tag}>");
        let mut from = 0;
        while let Some(p) = text[from..].find(&open) {
            let s = from + p;
            let Some(gt) = text[s..].find('>') else { break };
            let e = if text.as_bytes()[s + gt - 1] == b'/' {
                s + gt + 1
            } else if let Some(c) = text[s..].find(&close) {
                s + c + close.len()
            } else {
                break;
            };
            spans.push((s, e));
            from = e;
        }
    }
    spans.sort_unstable();
    spans
}

fn splice(text: &str, (s, e): (usize, usize), with: &str) -> String {
    format!("{}{with}{}", &text[..s], &text[e..])
}

fn apply(text: &str, edit: &Edit) -> String {
    match edit {
        Edit::Number { which, value } => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let span = spans[which % spans.len()];
            let old = &text[span.0..span.1];
            let new = match value {
                NumberValue::Fixed(k) => NUMBERS[*k].to_string(),
                NumberValue::Random(x) => format!("{x}"),
                NumberValue::Negated => match old.strip_prefix('-') {
                    Some(pos) => pos.to_string(),
                    None => format!("-{old}"),
                },
            };
            splice(text, span, &new)
        }
        Edit::Name { which, value } => {
            let spans = name_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let span = spans[which % spans.len()];
            let new = match value {
                NameValue::CopyOf(k) => {
                    let other = spans[k % spans.len()];
                    text[other.0..other.1].to_string()
                }
                NameValue::Hostile(k) => HOSTILE[*k].to_string(),
            };
            splice(text, span, &new)
        }
        Edit::DeleteLine(k) | Edit::DuplicateLine(k) => {
            let mut lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return text.to_string();
            }
            let i = k % lines.len();
            if matches!(edit, Edit::DeleteLine(_)) {
                lines.remove(i);
            } else {
                lines.insert(i, lines[i]);
            }
            lines.join("\n")
        }
        Edit::DeleteElement(k) | Edit::DuplicateElement(k) => {
            let spans = element_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let span = spans[k % spans.len()];
            if matches!(edit, Edit::DeleteElement(_)) {
                splice(text, span, "")
            } else {
                let el = &text[span.0..span.1];
                splice(text, span, &format!("{el}\n{el}"))
            }
        }
        Edit::SwapParentChild(k) => {
            let joints: Vec<(usize, usize)> = element_spans(text)
                .into_iter()
                .filter(|&(s, _)| text[s..].starts_with("<joint "))
                .collect();
            if joints.is_empty() {
                return text.to_string();
            }
            let span = joints[k % joints.len()];
            let el = &text[span.0..span.1];
            let swapped = el
                .replace("<parent ", "<\u{0}TMP ")
                .replace("<child ", "<parent ")
                .replace("<\u{0}TMP ", "<child ");
            splice(text, span, &swapped)
        }
        Edit::JointType { which, to } => {
            let key = " type=\"";
            let spans: Vec<(usize, usize)> = text
                .match_indices(key)
                .filter_map(|(p, _)| {
                    let s = p + key.len();
                    text[s..].find('"').map(|l| (s, s + l))
                })
                .collect();
            if spans.is_empty() {
                return text.to_string();
            }
            splice(text, spans[which % spans.len()], JOINT_TYPES[*to])
        }
        Edit::Truncate(k) => {
            let mut cut = k % (text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
    }
}

/// What one mutant did.
enum Outcome {
    Refused,
    Generated(String),
}

/// Parses and generates; refusals must be clear, successes must parse.
fn run(text: &str) -> Result<Outcome, String> {
    const FILE: &str = "fuzz.urdf";
    let model = match Model::from_urdf_str(text, FILE) {
        Ok(m) => m,
        Err(e) => {
            check_error(&(&e).into(), FILE)?;
            return Ok(Outcome::Refused);
        }
    };
    // All candidate tips, so multi-leaf robots generate too.
    let opts = Options {
        tips: model
            .tip_candidates()
            .iter()
            .map(|t| t.to_string())
            .collect(),
        ..Options::default()
    };
    match generate(&model, &opts) {
        Err(e) => {
            check_error(&e.into(), FILE)?;
            Ok(Outcome::Refused)
        }
        Ok(g) => {
            syn::parse_file(&g.source).map_err(|e| format!("emitted code does not parse: {e}"))?;
            let file = syn::parse_file(&g.source).unwrap();
            let mut ids = Vec::new();
            idents(quote::ToTokens::to_token_stream(&file), &mut ids);
            if let Some(bad) = ids.iter().find(|i| matches!(i.as_str(), "inf" | "NaN")) {
                return Err(format!("emitted code uses `{bad}` as a value"));
            }
            Ok(Outcome::Generated(g.source))
        }
    }
}

fn idents(ts: proc_macro2::TokenStream, out: &mut Vec<String>) {
    for t in ts {
        match t {
            proc_macro2::TokenTree::Ident(i) => out.push(i.to_string()),
            proc_macro2::TokenTree::Group(g) => idents(g.stream(), out),
            _ => {}
        }
    }
}

/// A model or generator error, as the user sees it.
struct Shown {
    file: String,
    element: String,
    problem: String,
    shown: String,
}

impl From<&symdyn::runtime::ModelError> for Shown {
    fn from(e: &symdyn::runtime::ModelError) -> Self {
        let (file, element, problem) = (e.file.clone(), e.element.clone(), e.problem.clone());
        Shown {
            file,
            element,
            problem,
            shown: e.to_string(),
        }
    }
}

impl From<symdyn::codegen::GenerateError> for Shown {
    fn from(e: symdyn::codegen::GenerateError) -> Self {
        let shown = e.to_string();
        Shown {
            file: e.file,
            element: e.element,
            problem: e.problem,
            shown,
        }
    }
}

fn check_error(e: &Shown, file: &str) -> Result<(), String> {
    let shown = &e.shown;
    if e.file != file || !shown.starts_with(&format!("{file}: ")) {
        return Err(format!("error does not name the file: {shown}"));
    }
    if e.element.is_empty() || e.problem.is_empty() {
        return Err(format!("error without element or problem: {shown}"));
    }
    if shown.lines().count() != 1 {
        return Err(format!("error on several lines: {shown:?}"));
    }
    Ok(())
}

#[test]
fn mutated_urdfs_never_panic() {
    let robots = robots();
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let seed: u64 = std::env::var("SYMDYN_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
    );
    let accepted = Mutex::new(Vec::<(String, String)>::new());
    let refused = Mutex::new(0usize);
    let strategy = (0..robots.len(), prop::collection::vec(edit(), 1..4));
    let result = runner.run(&strategy, |(r, edits)| {
        let (name, original) = &robots[r];
        let mut text = original.clone();
        for e in &edits {
            text = apply(&text, e);
        }
        let outcome = catch_unwind(AssertUnwindSafe(|| run(&text)));
        match outcome {
            Err(panic) => {
                let msg = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                Err(TestCaseError::fail(format!(
                    "{name} with {edits:?} panicked: {msg}\n--- mutant ---\n{text}"
                )))
            }
            Ok(Err(problem)) => Err(TestCaseError::fail(format!(
                "{name} with {edits:?}: {problem}\n--- mutant ---\n{text}"
            ))),
            Ok(Ok(Outcome::Refused)) => {
                *refused.lock().unwrap() += 1;
                Ok(())
            }
            Ok(Ok(Outcome::Generated(src))) => {
                if text != *original {
                    let mut acc = accepted.lock().unwrap();
                    acc.push((format!("{name} with {edits:?}"), src));
                }
                Ok(())
            }
        }
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let accepted = accepted.into_inner().unwrap();
    let refused = refused.into_inner().unwrap();
    eprintln!(
        "{cases} mutants: {refused} refused, {} accepted",
        accepted.len()
    );
    // Both sides are exercised: the edits are neither all fatal nor all harmless.
    assert!(
        refused > 0 && !accepted.is_empty(),
        "{refused} refused, {} accepted",
        accepted.len()
    );
    for (what, src) in accepted.iter().take(COMPILED) {
        if let Err(e) = common::rustc_check("mutant.rs", src) {
            panic!("accepted mutant does not compile ({what}):\n{e}");
        }
    }
}

/// The mutation helpers do what they say (so the property test is not vacuous).
#[test]
fn mutations_change_the_text() {
    let (_, text) = &robots()[0];
    assert!(number_spans(text).len() > 10);
    assert!(name_spans(text).len() > 4);
    assert!(element_spans(text).len() > 3);
    let e = Edit::Number {
        which: 0,
        value: NumberValue::Fixed(0),
    };
    assert!(apply(text, &e).contains("\"NaN"));
    let e = Edit::SwapParentChild(0);
    assert_ne!(&apply(text, &e), text);
    let e = Edit::DuplicateElement(0);
    assert!(apply(text, &e).len() > text.len());
}
