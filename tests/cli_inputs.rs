//! What a new user types, command by command: degenerate and huge values,
//! pasted quaternions and lists, negative numbers, files, tips, exit codes.
//! Each failure must be one clear `error:` line naming the option or file,
//! with exit status 1, before any work is done.

use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn run(args: &[&str]) -> (Output, Duration) {
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .unwrap();
    (out, started.elapsed())
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `args`, expects exit status 1 with an `error:` naming `needles`.
fn fails_with(args: &[&str], needles: &[&str]) -> String {
    let (out, _) = run(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {n:?} missing in {err}");
    }
    err
}

#[test]
fn huge_durations_are_refused_before_any_allocation() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, option) in [
        (vec!["circle", "--period", "1e9"], "--period 1e9 s"),
        (vec!["circle", "--settle", "1e12"], "--settle 1e12 s"),
        (vec!["circle", "--period", "1e30"], "--period 1e30 s"),
        (vec!["circle", "--dt", "1e-12"], "--dt 1e-12 s"),
        (vec!["simulate", "--duration", "1e9"], "--duration 1e9 s"),
        (vec!["simulate", "--duration", "1e30"], "--duration 1e30 s"),
    ] {
        let mut args = args.clone();
        args.extend(["--no-plots", "--out", out]);
        let started = Instant::now();
        fails_with(&args, &[option, "samples; the limit is 1000000"]);
        assert!(started.elapsed() < Duration::from_secs(10), "{args:?}");
    }
}

#[test]
fn degenerate_values_are_refused_naming_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    fails_with(
        &["circle", "--period", "0.0005", "--out", out],
        &["--period 0.0005 s", "lap of 2 samples", "draws no circle"],
    );
    fails_with(
        &["simulate", "--duration", "0.0001", "--out", out],
        &["--duration 0.0001 s is less than one --dt"],
    );
    fails_with(
        &["generate", "--robot", "planar2r", "--max-statements", "0"],
        &["--max-statements", "must be at least 1"],
    );
    let target = ["ik", "--robot", "ur5e", "--target", "0.4 0 0.4 0 90 0"];
    for (extra, needle) in [
        (
            ["--pos-tol", "0"],
            "--pos-tol must be finite and positive, got 0",
        ),
        (
            ["--rot-tol", "0"],
            "--rot-tol must be finite and positive, got 0",
        ),
        (["--max-iterations", "0"], "--max-iterations"),
        (["--kappa", "0"], "--kappa must be in (0, 2]"),
        (["--lambda", "0"], "--lambda must be finite and positive"),
    ] {
        let mut args = target.to_vec();
        args.extend(extra);
        fails_with(&args, &[needle]);
    }
}

#[test]
fn negative_numbers_reach_the_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // Not clap's "unexpected argument '-1'": the option's own rule.
    fails_with(
        &["circle", "--payload", "-1", "--out", out],
        &["--payload must be finite and non-negative, got -1"],
    );
    fails_with(
        &["simulate", "--dt", "-0.001", "--out", out],
        &["--dt must be finite and positive, got -0.001"],
    );
    fails_with(
        &[
            "ik",
            "--robot",
            "ur5e",
            "--target",
            "0.4 0 0.4 0 90 0",
            "--kappa",
            "-1",
        ],
        &["--kappa must be in (0, 2]", "got -1"],
    );
    // And where negative is valid, it runs: a gravity model of the wrong sign.
    let (o, _) = run(&[
        "simulate",
        "--gravity-scale",
        "-1",
        "--duration",
        "0.5",
        "--no-plots",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("ĝ = -1 g"), "{}", stdout(&o));
}

#[test]
fn pid_with_zero_integral_gain_is_pd() {
    let dir = tempfile::tempdir().unwrap();
    let (o, _) = run(&[
        "simulate",
        "--ki",
        "0",
        "--duration",
        "2",
        "--no-plots",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    // With Ki = 0 the PID keeps PD's steady-state error under ĝ = 0.8 g.
    let e = |label: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap();
        line[line.find(label).unwrap() + label.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let (pd, pid) = (e("PD + ĝ, ĝ = 0.8 g"), e("PID + ĝ, ĝ = 0.8 g"));
    assert!(
        pd > 1e-3 && (pid - pd).abs() < 1e-6 * pd,
        "PD {pd}, PID {pid}"
    );
}

#[test]
fn skip_lists_may_have_spaces() {
    let (o, _) = run(&[
        "generate",
        "--robot",
        "planar2r",
        "--skip",
        "christoffel, coriolis_matrix",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let src = stdout(&o);
    assert!(src.contains("pub fn mass_matrix("));
    assert!(!src.contains("pub fn christoffel(") && !src.contains("pub fn coriolis_matrix("));
}

#[test]
fn output_paths_are_named_in_errors() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "x,y,z,qw,qx,qy,qz\n0.4,0,0.4,1,0,0,0\n").unwrap();
    let input = input.to_str().unwrap();
    fails_with(
        &[
            "ik",
            "--robot",
            "ur5e",
            "--targets",
            input,
            "--out",
            "/nonexistent/o.csv",
        ],
        &["--out /nonexistent/o.csv: cannot write: directory /nonexistent does not exist"],
    );
    let d = dir.path().to_str().unwrap();
    fails_with(
        &["ik", "--robot", "ur5e", "--targets", input, "--out", d],
        &["it is a directory"],
    );
    // An --out DIR that is a file says so (not "File exists").
    let file = dir.path().join("a_file");
    std::fs::write(&file, "").unwrap();
    let file = file.to_str().unwrap();
    for cmd in ["circle", "simulate"] {
        let err = fails_with(&[cmd, "--out", file], &["is a file, not a directory"]);
        assert!(!err.contains("File exists"), "{err}");
    }
}

#[test]
fn pasted_quaternions_are_normalised_within_1e_3() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    // tf tools print 4 digits: norms 0.99999 and 1.0001.
    std::fs::write(
        &input,
        "x,y,z,qw,qx,qy,qz\n0.4,0,0.4,0.7071,0,0.7071,0\n0.4,0.1,0.4,0.7072,0,0.7071,0\n",
    )
    .unwrap();
    let (i, o) = (input.to_str().unwrap(), output.to_str().unwrap());
    let (out, _) = run(&["ik", "--robot", "ur5e", "--targets", i, "--out", o]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    assert_eq!(
        err.matches("warning:").count(),
        1,
        "one summary warning: {err}"
    );
    assert!(
        err.contains("2 of 2 quaternions") && err.contains("normalised"),
        "{err}"
    );
    assert!(err.contains("2 converged, 0 did not"), "{err}");
    // Beyond 1e-3 the row is refused, naming the line and the tolerance.
    std::fs::write(&input, "x,y,z,qw,qx,qy,qz\n0.4,0,0.4,0.7,0,0.7,0\n").unwrap();
    fails_with(
        &["ik", "--robot", "ur5e", "--targets", i, "--out", o],
        &["line 2", "norm 0.98", "more than 1e-3 from 1"],
    );
}

#[test]
fn long_failure_lists_are_summarised() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    let mut text = String::from("x,y,z,qw,qx,qy,qz\n");
    for k in 0..25 {
        text.push_str(&format!("{},5,5,1,0,0,0\n", 5 + k));
    }
    std::fs::write(&input, text).unwrap();
    let (i, o) = (input.to_str().unwrap(), output.to_str().unwrap());
    let (out, _) = run(&["ik", "--robot", "ur5e", "--targets", i, "--out", o]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    let summary = err.lines().find(|l| l.contains("did not")).unwrap();
    assert!(
        summary
            .contains("0 converged, 25 did not (lines 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 and 15 more;"),
        "{summary}"
    );
    assert!(summary.contains(o), "names the output file: {summary}");
    let csv = std::fs::read_to_string(&output).unwrap();
    assert_eq!(csv.lines().filter(|l| l.starts_with("false,")).count(), 25);
}

#[test]
fn tips_are_named_or_unambiguous_in_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // Several leaves and no --tip: an error listing them, as generate does.
    for args in [
        vec!["ik", "--robot", "awkward", "--target", "0.1 0 0.3 0 0 0"],
        vec!["generate", "--robot", "awkward"],
    ] {
        fails_with(
            &args,
            &["name the tip (--tip LINK), one of: tip_left, tip_right"],
        );
    }
    // An unknown tip is always an error.
    for args in [
        vec![
            "ik",
            "--robot",
            "ur5e",
            "--tip",
            "nosuch",
            "--target",
            "0.4 0 0.4 0 90 0",
        ],
        vec!["circle", "--tip", "nosuch", "--out", out],
        vec!["simulate", "--tip", "nosuch", "--out", out],
    ] {
        fails_with(&args, &["link \"nosuch\": no such link"]);
    }
    // The tip used is printed.
    let (o, _) = run(&["ik", "--robot", "ur5e", "--target", "0.4 0 0.4 0 90 0"]);
    assert!(
        stdout(&o).contains("tip link           tool0"),
        "{}",
        stdout(&o)
    );
    let (o, _) = run(&[
        "ik",
        "--robot",
        "awkward",
        "--tip",
        "tip_right",
        "--target",
        "0 0 0 0 0 0",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["tip"], "tip_right");
    // Another tip on a bundled robot is honoured (generic dynamics).
    let (o, _) = run(&[
        "simulate",
        "--tip",
        "wrist_3_link",
        "--duration",
        "0.5",
        "--no-plots",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("ur5e (tip wrist_3_link)"),
        "{}",
        stdout(&o)
    );
}

/// `ik --help` names every bundled robot (its text is built from the list);
/// `generate` and `info` name at least every compiled one.
#[test]
fn help_lists_the_bundled_robots() {
    for cmd in ["generate", "info", "ik"] {
        let (o, _) = run(&[cmd, "--help"]);
        assert_eq!(o.status.code(), Some(0));
        let help = stdout(&o);
        for robot in symdyn::generated::BUNDLED {
            if cmd == "ik" || robot.compiled {
                let name = robot.name;
                assert!(help.contains(name), "{cmd} --help lacks {name}:\n{help}");
            }
        }
    }
}

/// Every bundled robot loads by name (on a floating base where it has
/// one), and a name that is not bundled is refused with the list.
#[test]
fn every_bundled_robot_loads_by_name() {
    for robot in symdyn::generated::BUNDLED {
        let mut args = vec!["info", "--robot", robot.name];
        if robot.floating {
            args.push("--floating-base");
        }
        let (o, _) = run(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let out = stdout(&o);
        let first = out.lines().next().unwrap_or("");
        assert!(
            first.contains(robot.name) && first.contains(robot.file),
            "{args:?}: {out}"
        );
    }
    let names: Vec<&str> = symdyn::generated::BUNDLED.iter().map(|r| r.name).collect();
    fails_with(
        &["info", "--robot", "nosuch"],
        &["unknown robot \"nosuch\"", &names.join(", ")],
    );
}

/// Every failure exits 1, usage errors found by clap included; help and
/// version exit 0.
#[test]
fn exit_codes() {
    for args in [
        vec!["ik", "--nosuch"],
        vec!["circle", "--period", "abc"],
        vec!["nosuch"],
        vec![],
    ] {
        let (o, _) = run(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).starts_with("error: ") || args.is_empty(),
            "{args:?}"
        );
    }
    for args in [vec!["--help"], vec!["--version"], vec!["circle", "--help"]] {
        assert_eq!(run(&args).0.status.code(), Some(0), "{args:?}");
    }
}

#[test]
fn circle_hints_name_the_option_that_broke_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, now) in [
        (
            vec!["circle", "--period", "0.05"],
            "lengthen --period (now 0.05 s)",
        ),
        (vec!["circle", "--dt", "0.1"], "shorten --dt (now 0.1 s)"),
    ] {
        let mut args = args.clone();
        args.extend(["--no-plots", "--out", out]);
        let err = fails_with(&args, &["IK along the circle failed", "joint path jumps"]);
        let hint = err.lines().find(|l| l.starts_with("hint: ")).unwrap();
        assert!(hint.contains(now), "{hint}");
        assert!(hint.contains("--period") && hint.contains("--dt"), "{hint}");
    }
    // Out of reach: the hint is about the circle's place, not its timing.
    let err = fails_with(
        &[
            "circle",
            "--center",
            "2",
            "0",
            "0.4",
            "--no-plots",
            "--out",
            out,
        ],
        &["IK along the circle failed"],
    );
    let hint = err.lines().find(|l| l.starts_with("hint: ")).unwrap();
    assert!(
        hint.contains("--center") && !hint.contains("--period"),
        "{hint}"
    );
}

#[test]
fn simulate_says_when_a_run_has_not_settled_or_is_unstable() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // 10 ms: every error is still near the 0.1 rad offset, the arm moving.
    let (o, _) = run(&["simulate", "--duration", "0.01", "--no-plots", "--out", out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    assert_eq!(table.matches(" not settled ").count(), 7, "{table}");
    assert_eq!(
        stderr(&o).matches("not settled after 0.01 s").count(),
        7,
        "{}",
        stderr(&o)
    );
    // Semi-implicit Euler at 100 Hz cannot hold PD's stiff wrist gains.
    let (o, _) = run(&[
        "simulate",
        "--integrator",
        "euler",
        "--dt",
        "0.01",
        "--no-plots",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let pd = text
        .lines()
        .find(|l| l.contains("PD + ĝ, exact model"))
        .unwrap();
    assert!(pd.contains("unstable"), "{pd}");
    let err = stderr(&o);
    let warning = err
        .lines()
        .find(|l| l.contains("PD + ĝ, exact model"))
        .unwrap();
    assert!(
        warning.starts_with("warning: ")
            && warning.contains("unstable")
            && warning.contains("--integrator rk4"),
        "{warning}"
    );
    // Computed torque is exact there and settles: no warning for it.
    let ct = text
        .lines()
        .find(|l| l.contains("computed torque, exact model"))
        .unwrap();
    assert!(
        !ct.contains("unstable") && !ct.contains("not settled"),
        "{ct}"
    );
    assert!(!err.contains("computed torque, exact model"), "{err}");
}

#[test]
fn floating_base_takes_the_derivatives_but_not_the_parameters() {
    let (o, _) = run(&[
        "generate",
        "--robot",
        "quadruped",
        "--floating-base",
        "--derivatives",
        "--tip",
        "FR_foot",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let src = stdout(&o);
    assert!(src.contains(
        "pub fn inverse_dynamics_derivatives(\n    q: &[f64; NQ],\n    qd: &[f64; NV],\n    qdd: &[f64; NV],\n) -> ([[f64; NV]; NV], [[f64; NV]; NV])"
    ));
    assert!(src.contains("pub fn gravity_derivatives(q: &[f64; NQ]) -> [[f64; NV]; NV]"));
    assert!(src.contains("pub fn jacobian_dot(q: &[f64; NQ], qd: &[f64; NV]) -> [[f64; NV]; 6]"));
    assert!(src.contains("tangent space"));
    fails_with(
        &[
            "generate",
            "--robot",
            "quadruped",
            "--floating-base",
            "--parameters",
        ],
        &["parameters", "derivatives do work"],
    );
}

/// `info --floating-base` counts what `generate --floating-base` emits: the
/// free-flyer's coordinates and the centroidal momentum matrix, which a
/// fixed base does not get.
#[test]
fn info_counts_the_floating_base_functions() {
    let (o, _) = run(&["info", "--robot", "quadruped", "--floating-base"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("nq 19, nv 18"), "{out}");
    let row = |out: &str, f: &str| out.lines().any(|l| l.split_whitespace().next() == Some(f));
    assert!(row(&out, "centroidal_momentum_matrix"), "{out}");
    assert!(row(&out, "inverse_dynamics"), "{out}");
    let (o, _) = run(&["info", "--robot", "quadruped"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let fixed = stdout(&o);
    assert!(!row(&fixed, "centroidal_momentum_matrix"), "{fixed}");
    assert!(!fixed.contains("nq 19"), "{fixed}");
}

/// `info --derivatives` and `--parameters` count what `generate` emits with
/// them, and a line per function where two formulations were built names the
/// one taken with its count, which is that function's row; a combination
/// `generate` refuses prints nothing and fails.
#[test]
fn info_counts_the_derivatives_and_names_their_formulations() {
    let total = |out: &str, f: &str| -> Option<usize> {
        out.lines().find_map(|l| {
            let cols: Vec<&str> = l.split_whitespace().collect();
            (cols.first() == Some(&f) && cols.len() == 9).then(|| cols[7].parse().unwrap())
        })
    };
    let (o, _) = run(&["info", "--robot", "panda", "--derivatives"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    for f in ["jacobian_dot", "tip_bias_acceleration"] {
        assert!(total(&out, f).is_some(), "no row {f} in\n{out}");
    }
    for f in [
        "gravity_derivatives",
        "inverse_dynamics_derivatives",
        "forward_dynamics_derivatives",
    ] {
        let row = total(&out, f).unwrap_or_else(|| panic!("no row {f} in\n{out}"));
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{f}: ")))
            .unwrap_or_else(|| panic!("no formulation line for {f} in\n{out}"));
        let (head, other) = line
            .split_once(" operations against ")
            .unwrap_or_else(|| panic!("{line}"));
        let chosen: usize = head.rsplit(' ').next().unwrap().parse().unwrap();
        let other: usize = other.split(' ').next().unwrap().parse().unwrap();
        assert_eq!(chosen, row, "{line}");
        assert!(chosen <= other, "the cheaper one is taken: {line}");
    }
    let (o, _) = run(&["info", "--robot", "panda"]);
    let plain = stdout(&o);
    assert!(
        total(&plain, "inverse_dynamics_derivatives").is_none(),
        "{plain}"
    );
    assert!(
        !plain.contains("Formulation") && !plain.contains("_derivatives: "),
        "{plain}"
    );
    let (o, _) = run(&["info", "--robot", "ur5e", "--parameters"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    for f in ["regressor", "base_regressor", "inverse_dynamics_with"] {
        assert!(total(&out, f).is_some(), "no row {f} in\n{out}");
    }
    let (o, _) = run(&[
        "info",
        "--robot",
        "quadruped",
        "--floating-base",
        "--parameters",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    assert!(stderr(&o).contains("parameters"), "{}", stderr(&o));
}

/// `--coriolis`: `info` prints the three forms' operation counts and the
/// cheapest, which `generate` takes by default (the awkward tree: the
/// composite form) and records in the module's header; a named form is
/// taken as named.
#[test]
fn coriolis_forms_are_counted_chosen_and_named() {
    let (out, _) = run(&["info", "--robot", "awkward"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let info = stdout(&out);
    let line = info
        .lines()
        .find(|l| l.starts_with("coriolis_matrix: "))
        .unwrap_or_else(|| panic!("no choice line in\n{info}"));
    // The number after "FORM " (the form's name also starts the line).
    let count = |form: &str| -> usize {
        let key = format!("{form} ");
        line.match_indices(&key)
            .find_map(|(at, _)| {
                let digits: String = line[at + key.len()..]
                    .chars()
                    .take_while(char::is_ascii_digit)
                    .collect();
                digits.parse().ok()
            })
            .unwrap_or_else(|| panic!("no count for {form} in {line}"))
    };
    let (c, m, s) = (count("christoffel"), count("momentum"), count("composite"));
    assert!(s < c && s < m, "{line}");
    assert!(
        line.starts_with("coriolis_matrix: composite form"),
        "{line}"
    );
    // The header's Coriolis line of the awkward tree's module, all tips.
    let header = |extra: &[&str]| {
        let args = [&["generate", "--robot", "awkward", "--tip", "all"], extra].concat();
        let (out, _) = run(&args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
        stdout(&out)
            .lines()
            .take_while(|l| l.starts_with("//"))
            .filter(|l| l.starts_with("// Coriolis matrix"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let auto = header(&[]);
    assert!(
        auto.contains("Composite form (chosen by operation count")
            && auto.contains(&format!("composite {s}")),
        "{auto}"
    );
    assert_eq!(
        header(&["--coriolis", "composite"]),
        "// Coriolis matrix: Composite form"
    );
    // The Christoffel form, named or chosen, adds no header line.
    assert_eq!(header(&["--coriolis", "christoffel"]), "");
}

#[test]
fn scalar_types_are_f64_or_f32() {
    let (out, _) = run(&["generate", "--robot", "planar2r", "--scalar", "f32"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let src = stdout(&out);
    assert!(
        src.contains("pub fn fk(q: &[f32; DOF]) -> [[f32; 4]; 4]"),
        "{src}"
    );
    assert!(
        src.contains("scalar f32, no_std false"),
        "the header names the type"
    );
    assert!(!src.contains("f64"));
    fails_with(
        &["generate", "--robot", "planar2r", "--scalar", "f16"],
        &["--scalar", "f16", "f32"],
    );
}

#[test]
fn info_describes_a_model_with_ball_joints_and_says_why_nothing_is_generated() {
    let xml = format!(
        "{}/tests/data/mjcf/agility_cassie/cassie.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    let (out, _) = run(&["info", &xml]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("spherical"),
        "the joint table lists the ball joints: {text}"
    );
    assert!(
        text.contains("generated functions: none: joint \"")
            && text.contains("symdyn_runtime::floating"),
        "{text}"
    );
}
