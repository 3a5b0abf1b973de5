//! `symdyn identify`: the simulated experiment's report, a recording written
//! here from a simulated robot, and malformed recordings.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use symdyn::runtime::Model;
use symdyn::runtime::identify::{
    self, ExcitationSpec, add_noise, measure, model_params, perturbed_masses, torque_rms,
    with_payload,
};

mod common;

use common::{symdyn, text};

/// The numbers at the end of the report line that starts with `label`.
fn row(report: &str, label: &str) -> Vec<f64> {
    let line = report
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no line {label:?} in\n{report}"));
    line[line.find(label).unwrap() + label.len()..]
        .split_whitespace()
        .filter_map(|v| v.trim_matches(|c| c == '(' || c == ')').parse().ok())
        .collect()
}

/// `estimates.csv` as (name, estimate, std_dev, last column).
fn estimates(path: &Path) -> Vec<(String, f64, f64, f64)> {
    let csv = std::fs::read_to_string(path).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("index,name,urdf,estimate,std_dev"),
        "{header}"
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let x = |i: usize| f[i].parse::<f64>().unwrap();
            (f[1].to_string(), x(3), x(4), x(f.len() - 1))
        })
        .collect()
}

#[test]
fn identify_ur5e_reports_estimates_within_the_noise() {
    let dir = tempfile::tempdir().unwrap();
    let out = symdyn(&[
        "identify",
        "--robot",
        "ur5e",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let report = text(&out.stdout);
    assert!(out.status.success(), "{report}\n{}", text(&out.stderr));
    assert!(
        report.starts_with(
            "identify ur5e: 6 joints, 6 bodies, 60 inertial parameters, 36 base parameters"
        ),
        "{report}"
    );
    let cond = row(&report, "condition number of the stacked base regressor");
    assert!(
        cond[0].is_finite() && cond[0] >= 1.0 && cond[0] <= cond[1],
        "{report}"
    );
    let errors = row(&report, "|β − β_true| / |β_true|");
    assert!(
        errors[1] < errors[0],
        "identified no better than the URDF:\n{report}"
    );
    let z = row(&report, "max |β̂_k − β_true,k| / σ(β̂_k)");
    assert!(z[0] <= 5.0, "{report}");
    let sigma = row(&report, "noise σ");
    let identified = row(&report, "identified model");
    assert_eq!((sigma.len(), identified.len()), (6, 6));
    for (r, s) in identified.iter().zip(&sigma) {
        assert!(
            *r <= 1.5 * s,
            "prediction RMS {r} above 1.5 σ = {}:\n{report}",
            1.5 * s
        );
    }
    // 36 rows in the table and in estimates.csv, each within 5 σ of the truth.
    let rows = estimates(&dir.path().join("estimates.csv"));
    assert_eq!(rows.len(), 36);
    for (name, est, sd, truth) in &rows {
        assert!(
            (est - truth).abs() <= 5.0 * sd,
            "{name}: {est} vs {truth} ± {sd}"
        );
    }
    // The recording it wrote is one that --data reads.
    let data = dir.path().join("measurements.csv");
    let again = symdyn(&[
        "identify",
        "--robot",
        "ur5e",
        "--data",
        data.to_str().unwrap(),
    ]);
    assert!(again.status.success(), "{}", text(&again.stderr));
    assert!(
        text(&again.stdout)
            .contains("1000 samples; estimate on the first 750, validate on the last 250")
    );
}

#[test]
fn identify_from_a_recording_of_a_simulated_robot() {
    // The "true" robot: URDF masses perturbed, 1.5 kg payload; 1 % noise.
    let model = Model::from_urdf_file(common::urdf("ur5e")).unwrap();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let base = identify::base_params(&model, &g).unwrap();
    let e = identify::excitation(&model, &g, &base, &ExcitationSpec::default()).unwrap();
    let (mut truth, _) = perturbed_masses(&model_params(&model), 0.15, 4);
    with_payload(
        &mut truth,
        1.5,
        Vector3::new(0.0, 0.01, 0.04),
        Matrix3::identity() * 2e-3,
    )
    .unwrap();
    let t: Vec<f64> = (0..400).map(|k| k as f64 * 0.025).collect();
    let mut samples = measure(&model, &g, &truth, &e.trajectory, &t).unwrap();
    let sigma: Vec<f64> = torque_rms(&samples).iter().map(|r| 0.01 * r).collect();
    add_noise(&mut samples, &sigma, 5);
    // Columns in another order, with a time column that is ignored.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.csv");
    let mut csv = String::new();
    let cols = |p: &str| {
        (1..=6)
            .map(|i| format!("{p}{i}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    csv += &format!(
        "{},t,{},{},{}\n",
        cols("tau"),
        cols("q"),
        cols("qdd"),
        cols("qd")
    );
    for (s, t) in samples.iter().zip(&t) {
        let v: Vec<String> = s
            .tau
            .iter()
            .chain([t])
            .chain(&s.q)
            .chain(&s.qdd)
            .chain(&s.qd)
            .map(|x| format!("{x:e}"))
            .collect();
        csv += &v.join(",");
        csv += "\n";
    }
    std::fs::write(&path, csv).unwrap();
    let out_dir = dir.path().join("out");
    let out = symdyn(&[
        "identify",
        "--robot",
        "ur5e",
        "--data",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let report = text(&out.stdout);
    assert!(out.status.success(), "{report}\n{}", text(&out.stderr));
    assert!(
        report.contains("400 samples; estimate on the first 300, validate on the last 100"),
        "{report}"
    );
    // The noise estimated from the residuals is the noise that was added.
    let est_sigma = row(&report, "noise σ (estimated)");
    for (s, want) in est_sigma.iter().zip(&sigma) {
        assert!(
            (s / want - 1.0).abs() < 0.25,
            "σ estimated {s}, added {want}\n{report}"
        );
    }
    let urdf = row(&report, "URDF model");
    let identified = row(&report, "identified model");
    for j in 0..6 {
        assert!(identified[j] <= 1.5 * sigma[j], "joint {j}: {report}");
        assert!(identified[j] < urdf[j], "joint {j}: {report}");
    }
    let beta = base.of(&truth);
    let rows = estimates(&out_dir.join("estimates.csv"));
    assert_eq!(rows.len(), beta.len());
    for ((name, est, sd, _), b) in rows.iter().zip(&beta) {
        assert!((est - b).abs() <= 5.0 * sd, "{name}: {est} vs {b} ± {sd}");
    }
}

#[test]
fn malformed_recordings_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cols = |p: &str| (1..=6).map(|i| format!("{p}{i}")).collect::<Vec<_>>();
    let header: Vec<String> = ["q", "qd", "qdd", "tau"]
        .iter()
        .flat_map(|p| cols(p))
        .collect();
    let good_row = vec!["0.1"; 24].join(",");
    let with = |k: usize, v: &str| {
        let mut f = vec!["0.1"; 24];
        f[k] = v;
        f.join(",")
    };
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "missing.csv",
            format!(
                "{}\n{}\n",
                header
                    .iter()
                    .filter(|c| *c != "qdd3")
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(","),
                vec!["0.1"; 23].join(",")
            ),
            "line 1: missing column qdd3; a recording needs q1..q6, qd1..qd6, qdd1..qdd6, tau1..tau6",
        ),
        (
            "word.csv",
            format!("{}\n{good_row}\n{}\n", header.join(","), with(7, "abc")),
            "line 3: column qd2: \"abc\" is not a number",
        ),
        (
            "short.csv",
            format!("{}\n{good_row}\n{good_row}\n0.1,0.2\n", header.join(",")),
            "line 4: 2 fields, but the header has 24",
        ),
        (
            "nan.csv",
            format!("{}\n{}\n", header.join(","), with(23, "NaN")),
            "line 2: column tau6: NaN is not finite",
        ),
        (
            "twice.csv",
            format!("{},q1\n", header.join(",")),
            "line 1: column \"q1\" appears twice (columns 1 and 25)",
        ),
        (
            "empty.csv",
            String::new(),
            "empty; the first line must name the columns",
        ),
        (
            "header_only.csv",
            format!("{}\n", header.join(",")),
            "no samples after the header line",
        ),
    ];
    for (name, content, message) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let out = symdyn(&[
            "identify",
            "--robot",
            "ur5e",
            "--data",
            path.to_str().unwrap(),
        ]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: one line, got {err}");
        assert!(err.starts_with("error: "), "{name}: {err}");
        assert!(
            err.contains(&format!("{}: {message}", path.display())),
            "{name}: {err}"
        );
    }
    // Too few samples for 36 parameters, and a recording that does not move.
    let path = dir.path().join("still.csv");
    let rows = vec![good_row.clone(); 40].join("\n");
    std::fs::write(&path, format!("{}\n{rows}\n", header.join(","))).unwrap();
    let out = symdyn(&[
        "identify",
        "--robot",
        "ur5e",
        "--data",
        path.to_str().unwrap(),
        "--validate",
        "0",
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("do not excite every base parameter"), "{err}");
    let missing = dir.path().join("nope.csv");
    let out = symdyn(&[
        "identify",
        "--robot",
        "ur5e",
        "--data",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("nope.csv: cannot read"));
}
