//! The CSV files of `symdyn identify`: recorded samples in, estimates out.
//!
//! A recording has a header line and one row per sample, with the columns
//! `q1..q<nq>`, `qd1..qd<nv>`, `qdd1..qdd<nv>`, `tau1..tau<nv>` (joints in
//! model order, numbered from 1, as in `circle.csv`), in any order; other
//! columns (a time `t`) are ignored.

use std::path::Path;

use symdyn::runtime::identify::Sample;

use crate::cli::CliError;

/// The column names a recording of a robot with `nq` positions and `nv`
/// velocities needs, in the order `measurements.csv` writes them.
pub fn column_names(nq: usize, nv: usize) -> Vec<String> {
    let mut names: Vec<String> = (1..=nq).map(|i| format!("q{i}")).collect();
    for prefix in ["qd", "qdd", "tau"] {
        names.extend((1..=nv).map(|i| format!("{prefix}{i}")));
    }
    names
}

/// Reads a recording; every problem is one line naming the file and line.
pub fn read(path: &Path, nq: usize, nv: usize) -> Result<Vec<Sample>, CliError> {
    let file = path.display();
    let text = std::fs::read(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_slice());
    let mut records = reader.records();
    let line_of = |e: &csv::Error| e.position().map_or(0, |p| p.line());
    let header = match records.next() {
        None => {
            return Err(format!(
                "{file}: empty; the first line must name the columns ({})",
                summary(nq, nv)
            )
            .into());
        }
        Some(Err(e)) => return Err(format!("{file}: line {}: {e}", line_of(&e)).into()),
        Some(Ok(h)) => h,
    };
    let names: Vec<&str> = header.iter().collect();
    for (k, n) in names.iter().enumerate() {
        if let Some(first) = names[..k].iter().position(|m| m == n) {
            return Err(format!(
                "{file}: line 1: column \"{}\" appears twice (columns {} and {})",
                n.escape_debug(),
                first + 1,
                k + 1
            )
            .into());
        }
    }
    let wanted = column_names(nq, nv);
    let missing: Vec<&str> = wanted
        .iter()
        .filter(|w| !names.contains(&w.as_str()))
        .map(String::as_str)
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{file}: line 1: missing column{} {}; a recording needs {} (any order; other columns are ignored)",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            summary(nq, nv)
        )
        .into());
    }
    let index: Vec<usize> = wanted
        .iter()
        .map(|w| names.iter().position(|n| n == w).unwrap_or(0))
        .collect();
    let mut samples = Vec::new();
    for record in records {
        let record = record.map_err(|e| format!("{file}: line {}: {e}", line_of(&e)))?;
        let line = record.position().map_or(0, |p| p.line());
        if record.len() == 1 && record.get(0) == Some("") {
            continue; // a blank line
        }
        if record.len() != names.len() {
            return Err(format!(
                "{file}: line {line}: {} fields, but the header has {}",
                record.len(),
                names.len()
            )
            .into());
        }
        let mut values = Vec::with_capacity(index.len());
        for (w, &c) in wanted.iter().zip(&index) {
            let field = record.get(c).unwrap_or("");
            let x: f64 = field.parse().map_err(|_| {
                format!(
                    "{file}: line {line}: column {w}: \"{}\" is not a number",
                    field.escape_debug()
                )
            })?;
            if !x.is_finite() {
                return Err(format!("{file}: line {line}: column {w}: {x} is not finite").into());
            }
            values.push(x);
        }
        samples.push(Sample {
            q: values[..nq].to_vec(),
            qd: values[nq..nq + nv].to_vec(),
            qdd: values[nq + nv..nq + 2 * nv].to_vec(),
            tau: values[nq + 2 * nv..].to_vec(),
        });
    }
    if samples.is_empty() {
        return Err(format!("{file}: no samples after the header line").into());
    }
    Ok(samples)
}

fn summary(nq: usize, nv: usize) -> String {
    format!("q1..q{nq}, qd1..qd{nv}, qdd1..qdd{nv}, tau1..tau{nv}")
}

/// Writes `t` and the samples as a recording `read` accepts.
pub fn write_samples(
    path: &Path,
    times: &[f64],
    samples: &[Sample],
    nq: usize,
    nv: usize,
) -> Result<(), CliError> {
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut header = vec!["t".to_string()];
    header.extend(column_names(nq, nv));
    w.write_record(&header)?;
    for (t, s) in times.iter().zip(samples) {
        let row: Vec<String> = std::iter::once(t)
            .chain(&s.q)
            .chain(&s.qd)
            .chain(&s.qdd)
            .chain(&s.tau)
            .map(|x| format!("{x:e}"))
            .collect();
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

/// One row of `estimates.csv`.
pub struct EstimateRow<'a> {
    pub name: &'a str,
    pub urdf: f64,
    pub estimate: f64,
    pub std_dev: f64,
    pub truth: Option<f64>,
}

/// Writes `estimates.csv`: `index,name,urdf,estimate,std_dev` and, in
/// simulation, `true`.
pub fn write_estimates(path: &Path, rows: &[EstimateRow]) -> Result<(), CliError> {
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let simulated = rows.first().is_some_and(|r| r.truth.is_some());
    let mut header = vec!["index", "name", "urdf", "estimate", "std_dev"];
    if simulated {
        header.push("true");
    }
    w.write_record(&header)?;
    for (k, r) in rows.iter().enumerate() {
        let mut row = vec![
            k.to_string(),
            r.name.to_string(),
            format!("{:e}", r.urdf),
            format!("{:e}", r.estimate),
            format!("{:e}", r.std_dev),
        ];
        if let Some(t) = r.truth {
            row.push(format!("{t:e}"));
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}
