//! `symdyn eval`: a CSV of states through the batched modules equals the
//! scalar functions state by state; bad rows are errors with line numbers
//! and a non-zero exit, and leave no output behind.

use std::process::Command;

use symdyn::generated::{panda, ur5e};

fn symdyn(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .expect("symdyn runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A states file with `n` rows (not a multiple of 4: the padded group is
/// exercised), q/qd/qdd columns in a shuffled order and an ignored `t`.
fn states_csv(joints: &[&str], n: usize) -> (String, Vec<[Vec<f64>; 3]>) {
    let mut cols = vec!["t".to_string()];
    for prefix in ["qdd.", "", "qd."] {
        cols.extend(joints.iter().map(|j| format!("{prefix}{j}")));
    }
    let mut text = cols.join(",") + "\n";
    let mut rows = Vec::new();
    for i in 0..n {
        let v = |s: f64, k: usize| -> Vec<f64> {
            (0..joints.len())
                .map(|j| s * (((i * 37 + j * 11 + k * 5) % 97) as f64 / 48.5 - 1.0))
                .collect()
        };
        let (q, qd, qdd) = (v(3.0, 0), v(2.0, 1), v(5.0, 2));
        let fields: Vec<String> = std::iter::once(i as f64 * 0.01)
            .chain(qdd.iter().copied())
            .chain(q.iter().copied())
            .chain(qd.iter().copied())
            .map(|x| x.to_string())
            .collect();
        text += &(fields.join(",") + "\n");
        rows.push([q, qd, qdd]);
    }
    (text, rows)
}

/// `symdyn eval --robot ROBOT --function FUNCTION --in INPUT --out OUT`.
fn eval(
    robot: &str,
    function: &str,
    input: &std::path::Path,
    out: &std::path::Path,
) -> (bool, String) {
    symdyn(&[
        "eval",
        "--robot",
        robot,
        "--function",
        function,
        "--in",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn inverse_dynamics_and_fk_of_a_batch_file_equal_the_scalar_functions() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("states.csv");
    let (text, rows) = states_csv(&ur5e::JOINT_NAMES, 23);
    std::fs::write(&input, text).unwrap();
    let out = dir.path().join("tau.csv");
    let (ok, err) = eval("ur5e", "inverse_dynamics", &input, &out);
    assert!(ok, "{err}");
    assert!(err.contains("23 states"), "{err}");
    let (header, got) = read_csv(&out);
    assert_eq!(header, ur5e::JOINT_NAMES.map(String::from));
    assert_eq!(got.len(), 23);
    for (g, [q, qd, qdd]) in got.iter().zip(&rows) {
        let tau = ur5e::inverse_dynamics(
            &q.clone().try_into().unwrap(),
            &qd.clone().try_into().unwrap(),
            &qdd.clone().try_into().unwrap(),
        );
        // Printed with `{}`: the shortest text that reads back as the same f64.
        assert_eq!(g.as_slice(), tau.as_slice());
    }
    // FK of the Panda as IK target columns.
    let (text, rows) = states_csv(&panda::JOINT_NAMES, 9);
    std::fs::write(&input, text).unwrap();
    let pose = dir.path().join("pose.csv");
    let (ok, err) = eval("panda", "fk", &input, &pose);
    assert!(ok, "{err}");
    let (header, got) = read_csv(&pose);
    assert_eq!(header, ["x", "y", "z", "qw", "qx", "qy", "qz"]);
    for (g, [q, _, _]) in got.iter().zip(&rows) {
        let t = panda::fk(&q.clone().try_into().unwrap());
        assert_eq!([g[0], g[1], g[2]], [t[0][3], t[1][3], t[2][3]]);
        // The quaternion's rotation is the matrix (to rounding of the conversion).
        let (w, x, y, z) = (g[3], g[4], g[5], g[6]);
        let r00 = 1.0 - 2.0 * (y * y + z * z);
        let r01 = 2.0 * (x * y - w * z);
        let r12 = 2.0 * (y * z - w * x);
        for (a, b) in [(r00, t[0][0]), (r01, t[0][1]), (r12, t[1][2])] {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }
}

#[test]
fn bad_rows_and_columns_are_errors_with_line_numbers_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("bad.csv");
    let out = dir.path().join("out.csv");
    let (text, _) = states_csv(&ur5e::JOINT_NAMES, 5);
    let run = |text: &str| {
        std::fs::write(&input, text).unwrap();
        eval("ur5e", "inverse_dynamics", &input, &out)
    };
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[4] = lines[4]
        .replacen(",", ",abc,", 1)
        .replacen(",abc,", ",abc", 1);
    let (ok, err) = run(&(lines.join("\n") + "\n"));
    assert!(!ok);
    assert!(err.contains("bad.csv: line 5: column"), "{err}");
    assert!(
        err.contains("\"abc") && err.contains("is not a number"),
        "{err}"
    );
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[2] = lines[2].replacen(",", ",inf,", 1);
    lines[2] = lines[2].rsplit_once(',').unwrap().0.to_string();
    let (ok, err) = run(&(lines.join("\n") + "\n"));
    assert!(!ok);
    assert!(
        err.contains("line 3: column") && err.contains("not finite"),
        "{err}"
    );
    let (ok, err) = run(&text.replacen("qd.elbow_joint", "qd_elbow", 1));
    assert!(!ok);
    assert!(
        err.contains("line 1: missing column qd.elbow_joint"),
        "{err}"
    );
    assert!(!out.exists(), "no output after a failure");
    let (ok, err) = eval("planar2r", "fk", &input, &out);
    assert!(!ok && err.contains("ur5e and panda"), "{err}");
    let (ok, err) = symdyn(&["generate", "--robot", "planar2r", "--lanes", "3"]);
    assert!(!ok && err.contains("2, 4 or 8"), "{err}");
}
