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
        // The lecture circle is outside the Panda's reach within its limits:
        // with --exact that is the error (without, the nearest is drawn).
        (
            vec!["circle", "--robot", "panda", "--no-plots", "--exact"],
            "IK along the circle failed",
        ),
        // The 5-joint arm cannot reach it, nor any circle near it.
        (
            vec![
                "circle",
                "--robot",
                "hobby5",
                "--task",
                "axis",
                "--no-plots",
            ],
            "hobby5 cannot draw this circle: the point (0.400, 0.100, 0.400) m at t = 0.000 s is out of reach",
        ),
        (
            vec!["circle", "--robot", "hobby5", "--no-plots"],
            "the tip has 5 joints on its path, fewer than the 6 constraints",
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

/// Reads circle.csv: the rows as numbers.
fn csv_rows(dir: &std::path::Path) -> Vec<Vec<f64>> {
    let csv = std::fs::read_to_string(dir.join("circle.csv")).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

/// The redundant Panda: the lecture's circle is out of its reach within the
/// joint limits, so `circle` says why in one line and draws the nearest one
/// it can (null-space joint-limit avoidance on), tracked by computed torque
/// to the UR5e's tolerance (< 1 mm at every sample) with every joint inside
/// its limits by the reported margin.
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn panda_draws_the_nearest_circle_inside_its_limits() {
    let dir = tempfile::tempdir().unwrap();
    let out = symdyn()
        .args(["circle", "--robot", "panda", "--no-plots", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let note: Vec<&str> = stdout.lines().filter(|l| l.contains("note:")).collect();
    assert_eq!(note.len(), 1, "{stdout}");
    assert!(
        note[0].contains("the requested circle (centre (0.400, 0.000, 0.400) m) cannot be drawn")
            && note[0].contains("panda_joint5 at a limit")
            && note[0].contains("drawing the nearest one that can"),
        "{stdout}"
    );
    let margin = |label: &str| -> f64 {
        let line = stdout.lines().find(|l| l.contains(label)).unwrap();
        line[line.find(label).unwrap() + label.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let (path_margin, sim_margin) = (
        margin("joint-limit margin, path"),
        margin("joint-limit margin, simulated"),
    );
    assert!(path_margin >= 0.05 && sim_margin > 0.0, "{stdout}");
    let model = symdyn::runtime::Model::from_urdf_str(
        symdyn::generated::bundled_urdf("panda").unwrap().1,
        "panda.urdf",
    )
    .unwrap();
    let rows = csv_rows(dir.path());
    assert_eq!(rows.len(), 4001);
    let mut closest = f64::INFINITY;
    for r in &rows {
        let e =
            ((r[22] - r[25]).powi(2) + (r[23] - r[26]).powi(2) + (r[24] - r[27]).powi(2)).sqrt();
        assert!(e < 1e-3, "tracking error {e} at t = {}", r[0]);
        for (i, j) in model.joints.iter().enumerate() {
            closest = closest.min((r[1 + i] - j.lower).min(j.upper - r[1 + i]));
        }
    }
    // The CSV's q (printed to 6 significant digits or more) gives the margin.
    assert!(
        (closest - sim_margin).abs() < 1e-4,
        "{closest} vs {sim_margin}"
    );
}

/// The 5-joint arm draws a circle on a table holding its tool axis (down)
/// with `--task axis`, tracked to < 1 mm.
#[cfg_attr(
    debug_assertions,
    ignore = "release only: a 4 s closed-loop simulation"
)]
#[test]
fn hobby5_draws_with_the_tool_axis_held() {
    let dir = tempfile::tempdir().unwrap();
    let out = symdyn()
        .args([
            "circle",
            "--robot",
            "hobby5",
            "--task",
            "axis",
            "--zyz",
            "0",
            "180",
            "0",
            "--plane",
            "xy",
            "--center",
            "0.145",
            "0",
            "0.1",
            "--radius",
            "0.03",
            "--no-plots",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("task: position + tool z axis (5 constraints)"),
        "{stdout}"
    );
    assert!(!stdout.contains("note:"), "{stdout}");
    for r in csv_rows(dir.path()) {
        let e =
            ((r[19] - r[22]).powi(2) + (r[20] - r[23]).powi(2) + (r[21] - r[24]).powi(2)).sqrt();
        assert!(e < 1e-3, "tracking error {e} at t = {}", r[0]);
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

/// Tip tracking error `|p − p_ref|` of circle.csv's rows: max and RMS, m.
fn tracking(rows: &[Vec<f64>]) -> (f64, f64) {
    let e: Vec<f64> = rows
        .iter()
        .map(|r| {
            ((r[19] - r[22]).powi(2) + (r[20] - r[23]).powi(2) + (r[21] - r[24]).powi(2)).sqrt()
        })
        .collect();
    let max = e.iter().copied().fold(0.0, f64::max);
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    (max, rms)
}

/// `--controller-scalar f32`: computed torque and its model (the UR5e
/// emitted in f32) in single precision, the plant in f64. The torques
/// differ from the f64 run's (the f32 controller is the one running), and
/// the tracking error stays within twice the f64 run's, max and RMS: the
/// f32 rounding of the state (≈ 2⁻²⁴ · 3 rad ≈ 2e-7 rad at the controller's
/// input) is far below the f64 run's 9e-5 rad joint tracking error.
#[cfg_attr(
    debug_assertions,
    ignore = "release only: two 4 s closed-loop simulations"
)]
#[test]
fn circle_with_an_f32_controller_tracks_as_the_f64_one() {
    let run = |scalar: &str| {
        let dir = tempfile::tempdir().unwrap();
        let out = symdyn()
            .args([
                "circle",
                "--no-plots",
                "--controller-scalar",
                scalar,
                "--out",
            ])
            .arg(dir.path())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (stdout, csv_rows(dir.path()))
    };
    let (text64, rows64) = run("f64");
    let (text32, rows32) = run("f32");
    assert!(text32.contains("in f32"), "{text32}");
    assert!(!text64.contains("in f32"), "{text64}");
    assert_eq!(rows32.len(), rows64.len());
    let tau_differs = rows32
        .iter()
        .zip(&rows64)
        .any(|(a, b)| a[13..19] != b[13..19]);
    assert!(tau_differs, "the f32 run's torques are the f64 run's");
    let ((max64, rms64), (max32, rms32)) = (tracking(&rows64), tracking(&rows32));
    println!("f64: max {max64:e} m, RMS {rms64:e} m; f32: max {max32:e} m, RMS {rms32:e} m");
    assert!(max32 <= 2.0 * max64, "f32 max {max32:e} vs f64 {max64:e}");
    assert!(rms32 <= 2.0 * rms64, "f32 RMS {rms32:e} vs f64 {rms64:e}");
    // Only the UR5e has an f32 model.
    let out = symdyn()
        .args(["circle", "--robot", "panda", "--controller-scalar", "f32"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("emitted in f32"), "{stderr}");
}
