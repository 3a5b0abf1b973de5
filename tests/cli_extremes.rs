//! Every numeric option of every command, driven with extreme values (zero,
//! tiny, huge, negative, NaN, infinite), one at a time and in random
//! combinations: no run may panic, abort or take longer than the bound.
//! Each run either succeeds or exits 1 with an `error:` line.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;

/// The extreme values.
const EXTREMES: [&str; 8] = ["0", "1e-300", "1e-9", "1e300", "-1", "NaN", "inf", "-inf"];

/// Far above any run here (the slowest valid ones take well under a second
/// in release), and far below a hang.
const TIME_BOUND: Duration = Duration::from_secs(60);

/// Runs symdyn with `args` in `dir`, output to files (no pipe to fill), and
/// checks the outcome; returns the exit code.
fn check(args: &[String], dir: &Path) -> i32 {
    let (out, err) = (dir.join("stdout"), dir.join("stderr"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out).unwrap())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if started.elapsed() > TIME_BOUND {
            let _ = child.kill();
            let _ = child.wait();
            panic!("symdyn {args:?} ran longer than {TIME_BOUND:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stderr = std::fs::read_to_string(&err).unwrap_or_default();
    let code = status.code();
    assert!(
        matches!(code, Some(0) | Some(1)),
        "symdyn {args:?}: exit {status} (a panic is 101, an abort a signal)\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "symdyn {args:?}:\n{stderr}");
    if code == Some(1) {
        assert!(
            stderr.contains("error:"),
            "symdyn {args:?}: no error line\n{stderr}"
        );
    }
    code.unwrap()
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Options with the number of values each takes.
type Options = Vec<(&'static str, usize)>;

/// `(command and short base arguments, its numeric options)`.
fn commands() -> Vec<(Vec<String>, Options)> {
    vec![
        (
            strings(&["circle", "--no-plots", "--period", "0.5", "--out", "out"]),
            vec![
                ("--period", 1),
                ("--radius", 1),
                ("--dt", 1),
                ("--omega", 1),
                ("--zeta", 1),
                ("--payload", 1),
                ("--gravity-scale", 1),
                ("--settle", 1),
                ("--center", 3),
                ("--zyz", 3),
                ("--seed", 6),
            ],
        ),
        (
            strings(&[
                "simulate",
                "--no-plots",
                "--duration",
                "0.2",
                "--out",
                "out",
            ]),
            vec![
                ("--duration", 1),
                ("--offset", 1),
                ("--omega", 1),
                ("--zeta", 1),
                ("--ki", 1),
                ("--gravity-scale", 1),
                ("--payload", 1),
                ("--dt", 1),
                ("--hold", 6),
            ],
        ),
        (
            strings(&[
                "ik",
                "--robot",
                "ur5e",
                "--target",
                "0.4 0 0.4 0 90 0",
                "--solver",
                "dls",
            ]),
            vec![
                ("--kappa", 1),
                ("--lambda", 1),
                ("--pos-tol", 1),
                ("--rot-tol", 1),
                ("--max-iterations", 1),
                ("--target", 6),
                ("--q0", 6),
            ],
        ),
        (
            strings(&["generate", "--robot", "planar2r", "-o", "out.rs"]),
            vec![("--max-statements", 1), ("--gravity", 3)],
        ),
    ]
}

/// `args` with `option` (and its `n` values) set to `v`: replaced where the
/// base arguments already give it (an option given twice is a usage error,
/// which would stop every run before the option's own checks).
fn set(args: &mut Vec<String>, option: &str, n: usize, v: &str) {
    let count = if option == "--target" || option == "--q0" {
        1
    } else {
        n
    };
    if let Some(i) = args.iter().position(|a| a == option) {
        args.drain(i..=i + count);
    }
    args.extend(option_args(option, n, v));
}

/// `option` given `n` times the value `v` (the IK strings as one argument).
fn option_args(option: &str, n: usize, v: &str) -> Vec<String> {
    let mut args = vec![option.to_string()];
    if option == "--target" || option == "--q0" {
        args.push(vec![v; n].join(" "));
    } else {
        args.extend(std::iter::repeat_n(v.to_string(), n));
    }
    args
}

#[cfg_attr(debug_assertions, ignore = "release only: a few hundred short runs")]
#[test]
fn every_numeric_option_with_every_extreme_value() {
    let mut runs = Vec::new();
    for (base, options) in commands() {
        for (option, n) in options {
            for v in EXTREMES {
                let mut args = base.clone();
                set(&mut args, option, n, v);
                runs.push(args);
            }
        }
    }
    // Two workers: the runs are independent.
    let chunks: Vec<Vec<Vec<String>>> = runs
        .chunks(runs.len().div_ceil(2))
        .map(<[_]>::to_vec)
        .collect();
    let counts: Vec<(usize, usize)> = std::thread::scope(|s| {
        let handles: Vec<_> = chunks
            .iter()
            .map(|chunk| {
                s.spawn(move || {
                    let dir = tempfile::tempdir().unwrap();
                    let mut ok = (0, 0);
                    for args in chunk {
                        match check(args, dir.path()) {
                            0 => ok.0 += 1,
                            _ => ok.1 += 1,
                        }
                    }
                    ok
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let (succeeded, refused) = counts.iter().fold((0, 0), |a, c| (a.0 + c.0, a.1 + c.1));
    eprintln!(
        "{} runs: {succeeded} succeeded, {refused} refused",
        runs.len()
    );
    assert_eq!(succeeded + refused, runs.len());
    // Both outcomes occur: the sweep reaches the commands' work, not only
    // their argument checks.
    assert!(
        succeeded > 20 && refused > 100,
        "{succeeded} succeeded, {refused} refused"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    /// Several options extreme at once.
    #[cfg_attr(debug_assertions, ignore = "release only")]
    #[test]
    fn extreme_combinations(
        cmd in 0usize..4,
        picks in proptest::collection::vec((0usize..11, 0usize..EXTREMES.len()), 1..4),
    ) {
        let (base, options) = commands().swap_remove(cmd);
        let mut args = base;
        for (o, v) in picks {
            let (option, n) = options[o % options.len()];
            set(&mut args, option, n, EXTREMES[v]);
        }
        let dir = tempfile::tempdir().unwrap();
        check(&args, dir.path());
    }
}
