//! `symdyn precision`: the f32-against-f64 study prints one row per robot
//! with errors of single precision (order 1e-7 for FK, M and ID on an arm),
//! and refuses unknown robots.

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .unwrap()
}

/// The `max / p99` pair of column `col` in the row of `robot`.
fn cell(table: &str, robot: &str, col: usize) -> (f64, f64) {
    let line = table
        .lines()
        .find(|l| l.starts_with(&format!("| {robot} |")))
        .unwrap_or_else(|| panic!("no row for {robot} in\n{table}"));
    let cells: Vec<&str> = line.split('|').map(str::trim).collect();
    let (max, p99) = cells[col + 1].split_once(" / ").expect("max / p99");
    (max.parse().unwrap(), p99.parse().unwrap())
}

#[test]
fn the_study_reports_single_precision_errors_per_robot() {
    let out = run(&[
        "precision",
        "--robot",
        "planar2r,ur5e",
        "--states",
        "400",
        "--markdown",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    // Columns: robot, tip, FK position, FK rotation, J, M, g, ID, FD.
    let (fk_max, fk_p99) = cell(&table, "ur5e", 2);
    assert!(
        fk_max < 1e-6 && fk_p99 <= fk_max && fk_p99 > 1e-9,
        "{table}"
    );
    for col in [3, 4, 5, 7] {
        let (max, p99) = cell(&table, "ur5e", col);
        // Relative errors of a few f32 roundings: above 2⁻²⁴/10, below 1e-5.
        assert!(
            max < 1e-5 && p99 > 6e-9,
            "column {col}: {max} / {p99}\n{table}"
        );
    }
    // FD divides by M's pivots: its error is larger, and so reported.
    let (fd_max, _) = cell(&table, "ur5e", 8);
    assert!(fd_max > 1e-6, "{table}");
    // The planar arm's gravity vanishes identically (it moves in the horizontal plane).
    assert!(
        table.contains("| planar2r | tip |") && table.contains("— (g ≡ 0)"),
        "{table}"
    );
    assert!(
        table.contains("cond(M)"),
        "the FD-by-condition table: {table}"
    );
}

#[test]
fn unknown_robots_are_refused() {
    let out = run(&["precision", "--robot", "r2d2"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown robot \"r2d2\"") && err.contains("ur5e"),
        "{err}"
    );
}
