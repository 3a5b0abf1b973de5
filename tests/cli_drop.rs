//! `symdyn drop`: the floating-base quadruped in free fall, judged against
//! physics by the command itself; here its output files and its refusals.

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .expect("runs")
}

#[test]
fn drop_checks_momentum_and_energy_and_writes_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = run(&["drop", "--duration", "0.2", "--out", out]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for row in [
        "linear momentum",
        "angular momentum about the CoM",
        "energy T + U",
    ] {
        let line = stdout
            .lines()
            .find(|l| l.contains(row))
            .unwrap_or_else(|| panic!("{stdout}"));
        assert!(line.ends_with("ok"), "{line}");
    }
    let csv = std::fs::read_to_string(dir.path().join("drop.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,px,py,pz,pz_predicted,kx,ky,kz,energy,com_z"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 201);
    // The recorded p_z follows the prediction; k_G stays put.
    for r in &rows {
        assert!((r[3] - r[4]).abs() < 1e-9, "{r:?}");
        assert!((r[5] - rows[0][5]).abs() < 1e-9);
    }
    for f in ["drop_linear.png", "drop_angular.svg", "drop_energy.png"] {
        assert!(dir.path().join(f).metadata().unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn drop_refuses_bad_steps() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, want) in [
        (vec!["--dt", "0"], "--dt must be finite and positive"),
        (
            vec!["--duration", "nan"],
            "--duration must be finite and positive",
        ),
        (vec!["--spin", "inf"], "--spin must be finite"),
        (vec!["--duration", "1e-4"], "less than one --dt"),
    ] {
        let mut all = vec!["drop", "--out", out];
        all.extend(args.iter());
        let o = run(&all);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    }
}
