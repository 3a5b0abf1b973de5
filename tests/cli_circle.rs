//! The `circle` and `simulate` commands end to end: exit status, the table,
//! circle.csv's exact header and shape, and the plot files.

use std::process::Command;

fn symdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
}

#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn circle_writes_table_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = symdyn()
        .args(["circle", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for needle in [
        "IK path",
        "tip tracking error",
        "peak |τ|",
        "orientation error",
        "IK iterations",
    ] {
        assert!(stdout.contains(needle), "missing {needle:?} in\n{stdout}");
    }
    let csv = std::fs::read_to_string(dir.path().join("circle.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,tau1,tau2,tau3,tau4,tau5,tau6,x,y,z,x_ref,y_ref,z_ref"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4001, "one row per 1 ms sample over the 4 s lap");
    assert!(rows.iter().all(|r| r.len() == 25));
    // Tracking below 1 mm at every sample, with the default controller.
    for r in &rows {
        let e =
            ((r[19] - r[22]).powi(2) + (r[20] - r[23]).powi(2) + (r[21] - r[24]).powi(2)).sqrt();
        assert!(e < 1e-3, "tracking error {e} at t = {}", r[0]);
        assert!(
            (r[22] - 0.4).abs() < 1e-12,
            "the default circle lies in x = 0.4"
        );
    }
    for stem in ["path", "tracking_error", "torques"] {
        for ext in ["png", "svg"] {
            let p = dir.path().join(format!("{stem}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 10_000, "{} missing or empty", p.display());
        }
    }
    let png = std::fs::read(dir.path().join("path.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn circle_errors_are_clear_and_non_zero() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (vec!["circle", "--robot", "planar2r"], "6- or 7-DoF"),
        (vec!["circle", "--robot", "nosuch"], "unknown robot"),
        (vec!["circle", "--seed", "1", "2"], "needs 6 values"),
        (vec!["circle", "--period", "0"], "--period must be"),
        // The lecture circle is outside the Panda's reach within its limits.
        (
            vec!["circle", "--robot", "panda", "--no-plots"],
            "IK along the circle failed",
        ),
    ] {
        let out = symdyn()
            .args(&args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("error: ") && stderr.contains(needle),
            "{args:?}: {stderr}"
        );
    }
}

#[cfg_attr(debug_assertions, ignore = "release only: seven 10 s simulations")]
#[test]
fn simulate_prints_the_steady_state_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = symdyn()
        .args(["simulate", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // One table row per experiment: label, |e_ss|, predicted, deviation, ...
    let row = |label: &str| -> Vec<String> {
        let line = stdout
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no row {label:?} in\n{stdout}"));
        line[line.find(label).unwrap() + label.len()..]
            .split_whitespace()
            .map(str::to_string)
            .collect()
    };
    let e = |label: &str| row(label)[0].parse::<f64>().unwrap();
    assert!(e("PD + ĝ, exact model") < 1e-6);
    assert!(e("PD + ĝ, ĝ = 0.8 g") > 1e-3);
    assert!(e("PD + ĝ, 0.5 kg payload") > 1e-3);
    assert!(e("PID + ĝ, ĝ = 0.8 g") < 1e-5);
    assert!(e("PID + ĝ, 0.5 kg payload") < 1e-5);
    // PD's error matches K⁻¹Δg within a few per cent.
    let dev: f64 = row("PD + ĝ, ĝ = 0.8 g")[2].parse().unwrap();
    assert!(dev < 5.0, "{dev} %");
    // Every experiment settled in 10 s, and none is flagged.
    for label in [
        "PD + ĝ, exact model",
        "PD + ĝ, ĝ = 0.8 g",
        "PD + ĝ, 0.5 kg payload",
        "PID + ĝ, ĝ = 0.8 g",
        "PID + ĝ, 0.5 kg payload",
        "computed torque, exact model",
        "computed torque, 0.5 kg payload",
    ] {
        // The last three columns: settle/s, |q̇|∞, saturated.
        let r = row(label);
        let settle: f64 = r[r.len() - 3]
            .parse()
            .unwrap_or_else(|_| panic!("{label}: settle {r:?}"));
        assert!(settle > 0.0 && settle < 5.0, "{label}: settle {settle} s");
    }
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    for ext in ["png", "svg"] {
        assert!(dir.path().join(format!("errors.{ext}")).exists());
    }
    // simulate.csv: one column per experiment, named after it.
    let csv = std::fs::read_to_string(dir.path().join("simulate.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "t,pd_exact,pd_scaled_gravity,pd_payload,pid_scaled_gravity,pid_payload,ct_exact,ct_payload"
    );
    assert_eq!(csv.lines().count(), 1 + 10_001);
    // errors.svg: the log axis ends near the data (the largest error is
    // the 0.1 rad offset's overshoot, below 1 rad), not decades above it.
    let svg = std::fs::read_to_string(dir.path().join("errors.svg")).unwrap();
    let exponents: Vec<i32> = svg
        .split("</text>")
        .filter_map(|t| t.rsplit('>').next())
        .filter_map(|t| t.trim().strip_prefix("1e"))
        .filter_map(|e| e.parse().ok())
        .collect();
    assert!(exponents.len() >= 5, "{exponents:?}");
    assert!(exponents.iter().all(|&e| e <= 0), "y ticks {exponents:?}");
    // Coinciding curves stay visible: PD, PID and CT drawn in three widths.
    for w in ["5", "3", "2"] {
        assert!(
            svg.contains(&format!("stroke-width=\"{w}\"")),
            "no width {w}"
        );
    }
}
