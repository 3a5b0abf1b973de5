//! `symdyn ilqr`: the default run (UR5e, generated derivatives) reaches the
//! goal with the cost falling every iteration and the CSVs consistent with
//! the report; bad arguments exit 1 with a message naming the option.

mod common;

use common::{symdyn, text};

#[test]
fn default_run_reaches_the_goal_within_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = symdyn(&["ilqr", "--no-plots", "--out", out]);
    let report = text(&o.stdout);
    assert!(o.status.success(), "{report}{}", text(&o.stderr));
    assert!(report.contains("(converged)"), "{report}");
    let costs: Vec<f64> = std::fs::read_to_string(dir.path().join("cost.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(
        costs.len() > 3 && costs.windows(2).all(|w| w[1] < w[0]),
        "{costs:?}"
    );
    let csv = std::fs::read_to_string(dir.path().join("ilqr.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 3 * 6);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // 0.5 s at 10 ms: 51 states; the start is the robot's IK seed at rest.
    assert_eq!(rows.len(), 51);
    let seed = [
        0.0,
        std::f64::consts::FRAC_PI_6,
        -2.0 * std::f64::consts::PI / 3.0,
        0.0,
        -std::f64::consts::FRAC_PI_2,
        0.0,
    ];
    for (j, s) in seed.iter().enumerate() {
        assert!((rows[0][1 + j] - s).abs() < 1e-12);
    }
    // The default goal: the start + 0.8 rad per joint; reached at rest.
    let last = &rows[50];
    for j in 0..6 {
        assert!(
            (last[1 + j] - (seed[j] + 0.8)).abs() < 1e-3,
            "joint {j}: {}",
            last[1 + j]
        );
        assert!(
            last[7 + j].abs() < 1e-2,
            "joint {j} still moves: {}",
            last[7 + j]
        );
    }
    // Torque limits 0.3 × the UR5e's effort limits (150, 150, 150, 28, 28, 28).
    let limit = [45.0, 45.0, 45.0, 8.4, 8.4, 8.4];
    for r in &rows {
        for j in 0..6 {
            assert!(r[13 + j].abs() <= limit[j] + 1e-12);
        }
    }
}

#[test]
fn bad_arguments_are_refused_with_the_option_named() {
    for (args, expected) in [
        (&["--goal", "0", "0"][..], "--goal needs 6 values"),
        (
            &["--goal", "9", "0", "0", "0", "0", "0"][..],
            "--goal: joint 1",
        ),
        (&["--torque-scale", "0.05"][..], "raise --torque-scale"),
        (
            &["--duration", "0"][..],
            "--duration must be finite and positive",
        ),
        (&["--duration", "0.01"][..], "needs at least 2"),
        (
            &["--iterations", "0"][..],
            "--iterations must be at least 1",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let mut all = vec!["ilqr", "--no-plots", "--out", dir.path().to_str().unwrap()];
        all.extend_from_slice(args);
        let o = symdyn(&all);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}
