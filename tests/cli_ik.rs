//! `symdyn ik` end to end: the lecture example with both orientation errors,
//! batch CSV in and out, and malformed input.

mod common;

use std::process::Command;

use symdyn::generated::{Ur5e, ur5e};
use symdyn::runtime::{Kinematics, RigidTransform};

fn symdyn(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const Q0: &str = "0 0.5235987755982988 -2.0943951023931953 0 -1.5707963267948966 0";

/// Lecture, numerical IK example: q0 = [0, π/6, −2π/3, 0, −π/2, 0], T_des at
/// (0.4, 0, 0.4) with rotation [[0,0,1],[0,1,0],[−1,0,0]] = ZYZ (0°, 90°, 0°), κ = 0.1.
#[test]
fn lecture_example_converges_with_both_orientation_errors() {
    for method in ["zyz", "so3"] {
        let (ok, stdout, stderr) = symdyn(&[
            "ik",
            "--robot",
            "ur5e",
            "--target",
            "0.4 0 0.4 0 90 0",
            "--q0",
            Q0,
            "--solver",
            "nr",
            "--kappa",
            "0.1",
            "--method",
            method,
            "--json",
        ]);
        assert!(ok, "{method}: {stderr}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["converged"], true);
        // κ = 0.1 shrinks the error by 10 % a step: ~ln(2.3/1e-6)/ln(1/0.9) ≈ 139 steps.
        let it = v["iterations"].as_u64().unwrap();
        assert!((120..=160).contains(&it), "{method}: {it} iterations");
        let pose = &v["pose"];
        let want = [
            [0.0, 0.0, 1.0, 0.4],
            [0.0, 1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0, 0.4],
        ];
        for (r, row) in want.iter().enumerate() {
            for (c, w) in row.iter().enumerate() {
                assert!(
                    (pose[r][c].as_f64().unwrap() - w).abs() < 2e-6,
                    "{method}: pose[{r}][{c}]"
                );
            }
        }
    }
}

#[test]
fn batch_solves_in_order_and_reports_each_row() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    let mut r = common::rng(40);
    let mut text = String::from("x,y,z,qw,qx,qy,qz\n");
    let mut wanted = Vec::new();
    for _ in 0..50 {
        let q = common::random_q(&Ur5e, &mut r);
        let t: RigidTransform = Ur5e.fk(&q);
        let quat = nalgebra::UnitQuaternion::from_matrix(&t.rotation);
        let p = t.translation;
        text.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            p.x, p.y, p.z, quat.w, quat.i, quat.j, quat.k
        ));
        wanted.push(t);
    }
    // An unreachable target is reported, not fatal.
    text.push_str("5,5,5,1,0,0,0\n");
    std::fs::write(&input, text).unwrap();
    let (ok, _, stderr) = symdyn(&[
        "ik",
        "--robot",
        "ur5e",
        "--targets",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains("50 converged, 1 did not (lines 52)"),
        "{stderr}"
    );
    let out = std::fs::read_to_string(&output).unwrap();
    let mut lines = out.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        format!(
            "converged,iterations,pos_err,rot_err,{}",
            ur5e::JOINT_NAMES.join(",")
        )
    );
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        if i == 50 {
            assert_eq!(f[0], "false");
            continue;
        }
        assert_eq!(f[0], "true", "row {i}");
        let q: Vec<f64> = f[4..].iter().map(|s| s.parse().unwrap()).collect();
        let got = Ur5e.fk(&nalgebra::SVector::<f64, 6>::from_column_slice(&q));
        // Rows stay in input order: each solution reaches its own target.
        assert!(
            (got.translation - wanted[i].translation).norm() < 1e-6,
            "row {i}"
        );
    }
}

#[test]
fn malformed_batch_row_names_the_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    for (bad, needle) in [
        (
            "0.4,0,0.4,1,0,0,oops\n",
            "line 3: column qz: \"oops\" is not a number",
        ),
        ("0.4,0,0.4,1,0,0\n", "line 3"),
        ("0.4,0,0.4,2,0,0,0\n", "line 3: quaternion"),
        ("0.4,0,inf,1,0,0,0\n", "line 3: column z: inf is not finite"),
    ] {
        std::fs::write(
            &input,
            format!("x,y,z,qw,qx,qy,qz\n0.4,0,0.4,1,0,0,0\n{bad}"),
        )
        .unwrap();
        let (ok, _, stderr) = symdyn(&[
            "ik",
            "--robot",
            "ur5e",
            "--targets",
            input.to_str().unwrap(),
            "--out",
            output.to_str().unwrap(),
        ]);
        assert!(!ok, "{bad}");
        assert!(stderr.contains(needle), "{bad}: {stderr}");
        assert!(stderr.contains("in.csv"), "names the file: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!output.exists(), "nothing written for {bad}");
    }
    std::fs::write(&input, "a,b\n1,2\n").unwrap();
    let (ok, _, stderr) = symdyn(&[
        "ik",
        "--robot",
        "ur5e",
        "--targets",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("line 1: header must start with x,y,z,qw,qx,qy,qz"),
        "{stderr}"
    );
}

#[test]
fn bad_single_targets_are_clear_errors() {
    for (target, needle) in [
        ("0.4 0 0.4 0 90", "needs 6 numbers"),
        ("0.4 0 nan 0 90 0", "not finite"),
        ("0.4 0 x 0 90 0", "not a number"),
    ] {
        let (ok, _, stderr) = symdyn(&["ik", "--robot", "ur5e", "--target", target]);
        assert!(
            !ok && stderr.contains(needle) && !stderr.contains("panicked"),
            "{target}: {stderr}"
        );
    }
    let (ok, _, stderr) = symdyn(&[
        "ik",
        "--robot",
        "ur5e",
        "--target",
        "0.4 0 0.4 0 90 0",
        "--q0",
        "0 0",
    ]);
    assert!(
        !ok && stderr.contains("--q0 needs 6 joint values"),
        "{stderr}"
    );
}

/// The 5-joint hobby5 (tool tip by default; its jaw is off the path): a full
/// pose it cannot meet fails with the hint naming the joint count and the
/// tasks; the same target with `--task axis` or `--mask x,y,z,rx,ry`
/// (tool z is base −z here, so rz is the roll about it) converges; bad
/// masks and a mask with a Newton-Raphson solver are refused.
#[test]
fn tasks_and_masks_on_a_five_joint_arm() {
    // Pointing down at a reachable point, rolled 180° about the tool axis from
    // the arm's own pose there (beyond the wrist roll's ±2.6 rad).
    let target = "0.165 0.051 0.102 180 180 0";
    let (ok, stdout, stderr) = symdyn(&["ik", "--robot", "hobby5", "--target", target]);
    assert!(!ok, "{stdout}");
    assert!(stdout.contains("tool (5 joints on its path)"), "{stdout}");
    assert!(
        stderr.contains("this tip has 5 joints on its path, so a full 6-D pose is generally unreachable; use --task axis"),
        "{stderr}"
    );
    for extra in [&["--task", "axis"][..], &["--mask", "x,y,z,rx,ry"][..]] {
        let mut args = vec!["ik", "--robot", "hobby5", "--target", target, "--json"];
        args.extend_from_slice(extra);
        let (ok, stdout, stderr) = symdyn(&args);
        assert!(ok, "{extra:?}: {stdout}{stderr}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["path_joints"], 5);
        assert!(v["position_error"].as_f64().unwrap() < 1e-6);
        let gripper = &v["joints"][5];
        assert_eq!(gripper[0], "gripper");
    }
    for (args, needle) in [
        (&["--mask", "x,y,q"][..], "unknown component \"q\""),
        (&["--mask", "1,1,1"][..], "3 weights, not 6"),
        (
            &["--mask", "0,0,0,0,0,0"][..],
            "no component has a positive weight",
        ),
        (
            &["--task", "axis", "--solver", "nr"][..],
            "need --solver lm",
        ),
    ] {
        let mut all = vec!["ik", "--robot", "hobby5", "--target", target];
        all.extend_from_slice(args);
        let (ok, _, stderr) = symdyn(&all);
        assert!(!ok && stderr.contains(needle), "{args:?}: {stderr}");
    }
}
