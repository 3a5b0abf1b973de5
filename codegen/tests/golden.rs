//! Golden test: the emitted module of every bundled robot, under every option
//! of the option table that changes a fixed-base module ([`Options::EXAMPLES`]),
//! plus the floating-base modules of the quadruped (with and without
//! derivatives) and of the humanoid.
//!
//! Two small modules, planar2r's and the UR5e's with the default options,
//! are kept whole in `golden/planar2r.rs.txt` and `golden/ur5e.rs.txt` (not
//! `.rs`, so that nothing compiles or formats them) and compared line by
//! line, so that a change shows as a diff; the others are hashed (SHA-256)
//! into `golden/modules.sha256`.
//!
//! A refactor of the generator must leave the emitted code byte-identical.
//! An intentional change of output regenerates the files with
//!
//! ```text
//! SYMDYN_BLESS=1 cargo test -p symdyn-codegen --release --test golden
//! ```
//!
//! and explains the difference in its commit.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};
use symdyn_codegen::{Options, Setting, generate};
use symdyn_model::{Base, Model};

const ROBOTS: &[(&str, &[&str])] = &[
    ("planar2r", &[]),
    ("ur5e", &[]),
    ("panda", &[]),
    ("awkward", &["tip_left", "tip_right"]),
    ("hobby5", &["tool"]),
];

/// Modules kept whole: `(robot, variant)`, in `golden/ROBOT.rs.txt`.
const FIXTURES: &[(&str, &str)] = &[("planar2r", "default"), ("ur5e", "default")];

/// Options that have no example in the table, and where this test covers
/// them instead (or why it need not).
const COVERED_OTHERWISE: &[(Setting, &str)] = &[
    (Setting::Tips, "the `last_tip` variant"),
    (Setting::Strict, "refuses or generates the same module"),
    (Setting::MaxDof, "changes no module it lets through"),
];

/// Robots also generated on a floating base (all leaves as tips), with or
/// without derivatives.
const FLOATING: &[(&str, &[(&str, bool)])] = &[
    (
        "quadruped",
        &[("floating", false), ("floating_derivatives", true)],
    ),
    ("humanoid", &[("floating", false)]),
];

/// The defaults, each example of the option table, a pair that only
/// matters together (no_std with libm's trig), and the robot's last tip.
fn variants(tips: &[&str]) -> Vec<(&'static str, Options)> {
    let base = Options {
        tips: tips.iter().map(|t| t.to_string()).collect(),
        ..Options::default()
    };
    let with = |f: &dyn Fn(&mut Options)| {
        let mut o = base.clone();
        f(&mut o);
        o
    };
    let mut v = vec![("default", base.clone())];
    for (_, label, set) in Options::EXAMPLES {
        v.push((label, with(set)));
    }
    v.push((
        "no_std_libm_trig",
        with(&|o| {
            o.no_std = true;
            o.fast_trig = false;
        }),
    ));
    v.push(("last_tip", {
        let mut o = base.clone();
        if let Some(t) = tips.last() {
            o.tips = vec![t.to_string()];
        }
        o
    }));
    v
}

fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/robots")
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Every golden module but the fixtures, as `robot/variant` and its source,
/// in a fixed order.
fn hashed_modules() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (robot, tips) in ROBOTS {
        let model = Model::from_urdf_file(robots_dir().join(format!("{robot}.urdf"))).unwrap();
        for (label, opts) in variants(tips) {
            if FIXTURES.contains(&(robot, label)) {
                continue;
            }
            let source = generate(&model, &opts).unwrap().source;
            out.push((format!("{robot}/{label}"), source));
        }
    }
    for (robot, variants) in FLOATING {
        let path = robots_dir().join(format!("{robot}.urdf"));
        let model = Model::from_urdf_file_with_base(path, Base::Floating).unwrap();
        for &(label, derivatives) in *variants {
            let opts = Options {
                tips: vec!["all".into()],
                derivatives,
                ..Options::default()
            };
            let source = generate(&model, &opts).unwrap().source;
            out.push((format!("{robot}/{label}"), source));
        }
    }
    out
}

fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn bless() -> bool {
    std::env::var_os("SYMDYN_BLESS").is_some()
}

/// Where `now` first departs from `golden`: a few lines of context, then a
/// line diff (`-` golden, `+` now, with line numbers) of the next lines,
/// aligned by their longest common subsequence.
fn line_diff(golden: &str, now: &str) -> String {
    const CONTEXT: usize = 3;
    const WINDOW: usize = 80;
    const SHOWN: usize = 40;
    let a: Vec<&str> = golden.lines().collect();
    let b: Vec<&str> = now.lines().collect();
    let start = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = format!(
        "golden {} lines, now {} lines; first difference at line {}\n",
        a.len(),
        b.len(),
        start + 1
    );
    for (i, line) in a
        .iter()
        .enumerate()
        .take(start)
        .skip(start.saturating_sub(CONTEXT))
    {
        writeln!(out, "{:>6}  {line}", i + 1).unwrap();
    }
    let wa = &a[start..a.len().min(start + WINDOW)];
    let wb = &b[start..b.len().min(start + WINDOW)];
    // lcs[i][j]: longest common subsequence of wa[i..] and wb[j..].
    let mut lcs = vec![vec![0usize; wb.len() + 1]; wa.len() + 1];
    for i in (0..wa.len()).rev() {
        for j in (0..wb.len()).rev() {
            lcs[i][j] = if wa[i] == wb[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    // The edit script, `-` before `+` where both would do.
    let (mut i, mut j) = (0, 0);
    let mut ops: Vec<(char, usize, &str)> = Vec::new();
    while i < wa.len() || j < wb.len() {
        if i < wa.len() && j < wb.len() && wa[i] == wb[j] {
            ops.push((' ', start + i + 1, wa[i]));
            i += 1;
            j += 1;
        } else if i < wa.len() && (j == wb.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            ops.push(('-', start + i + 1, wa[i]));
            i += 1;
        } else {
            ops.push(('+', start + j + 1, wb[j]));
            j += 1;
        }
    }
    // Up to the last change among the first SHOWN lines, and a little after.
    let last = ops
        .iter()
        .take(SHOWN)
        .rposition(|op| op.0 != ' ')
        .unwrap_or(0);
    let end = ops.len().min(last + 1 + CONTEXT);
    for (sign, n, line) in &ops[..end] {
        writeln!(out, "{n:>6} {sign}{line}").unwrap();
    }
    if end < ops.len() || wa.len() < a.len() - start || wb.len() < b.len() - start {
        writeln!(out, "       ...").unwrap();
    }
    if golden.ends_with('\n') != now.ends_with('\n') {
        writeln!(out, "(one ends with a newline, the other does not)").unwrap();
    }
    out
}

#[test]
fn every_option_is_covered() {
    for &s in Setting::ALL {
        let examples = Options::EXAMPLES.iter().filter(|e| e.0 == s).count();
        let otherwise = COVERED_OTHERWISE.iter().any(|c| c.0 == s);
        assert!(
            (examples > 0) != otherwise,
            "{s:?}: give it a `golden` example in the option table, or list it in COVERED_OTHERWISE"
        );
    }
}

#[test]
fn small_modules_are_identical_to_the_fixtures() {
    let mut failures = String::new();
    for &(robot, label) in FIXTURES {
        let (_, tips) = ROBOTS.iter().find(|r| r.0 == robot).unwrap();
        let (_, opts) = variants(tips).into_iter().find(|v| v.0 == label).unwrap();
        let model = Model::from_urdf_file(robots_dir().join(format!("{robot}.urdf"))).unwrap();
        let now = generate(&model, &opts).unwrap().source;
        let path = golden_dir().join(format!("{robot}.rs.txt"));
        if bless() {
            std::fs::write(&path, &now).unwrap();
            continue;
        }
        let golden = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (bless to create it)", path.display()));
        if golden != now {
            writeln!(
                failures,
                "{robot}/{label} differs from tests/golden/{robot}.rs.txt:\n{}",
                line_diff(&golden, &now)
            )
            .unwrap();
        }
    }
    assert!(
        failures.is_empty(),
        "{failures}\nAn intentional change: SYMDYN_BLESS=1 cargo test -p symdyn-codegen --release --test golden"
    );
}

#[test]
fn emitted_modules_are_byte_identical_to_the_golden_hashes() {
    let path = golden_dir().join("modules.sha256");
    let now: Vec<(String, String)> = hashed_modules()
        .into_iter()
        .map(|(name, source)| (name, sha256(&source)))
        .collect();
    if bless() {
        let text: String = now.iter().map(|(n, h)| format!("{h}  {n}\n")).collect();
        std::fs::write(&path, text).unwrap();
        return;
    }
    let golden: BTreeMap<String, String> = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let (hash, name) = l.split_once("  ")?;
            Some((name.to_string(), hash.to_string()))
        })
        .collect();
    let changed: Vec<&str> = now
        .iter()
        .filter(|(n, h)| golden.get(n).is_some_and(|g| g != h))
        .map(|(n, _)| n.as_str())
        .collect();
    let new: Vec<&str> = now
        .iter()
        .filter(|(n, _)| !golden.contains_key(n))
        .map(|(n, _)| n.as_str())
        .collect();
    let gone: Vec<&str> = golden
        .keys()
        .filter(|g| !now.iter().any(|(n, _)| n == *g))
        .map(String::as_str)
        .collect();
    assert!(
        changed.is_empty() && new.is_empty() && gone.is_empty(),
        "emitted modules differ from the golden hashes: {changed:?}; not in the golden file: {new:?}; \
         no longer generated: {gone:?}"
    );
}
