//! `symdyn precision`: the study of `f32` modules against `f64` on random
//! states (`symdyn_codegen::precision`), for the bundled robots or a URDF.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use symdyn::codegen::precision::{Spread, StateErrors, Study, Summary};
use symdyn::model::Base;

use super::{CliError, load_model_base};

#[derive(Args, Debug)]
pub struct PrecisionArgs {
    /// A URDF file to study instead of the bundled robots.
    urdf: Option<PathBuf>,
    /// Bundled robots to study (repeat or comma-separate); default: every bundled robot.
    #[arg(long, value_delimiter = ',', conflicts_with = "urdf")]
    robot: Vec<String>,
    /// Load the URDF with a floating base (bundled robots come with their own base).
    #[arg(long, requires = "urdf")]
    floating_base: bool,
    /// The tip link of the kinematics (default: the leaf farthest from the root).
    #[arg(long, requires = "urdf")]
    tip: Option<String>,
    /// Random states per robot.
    #[arg(long, default_value_t = 100_000, value_parser = clap::value_parser!(u64).range(1..))]
    states: u64,
    /// Seed of the random states.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the tables as Markdown (as the docs show them).
    #[arg(long)]
    markdown: bool,
}

/// One robot's study.
struct Row {
    name: String,
    tip: String,
    summary: Summary,
    near_singular: usize,
}

pub fn run(a: PrecisionArgs) -> Result<(), CliError> {
    let mut targets: Vec<(String, symdyn::runtime::Model, Option<String>)> = Vec::new();
    if a.urdf.is_some() {
        let base = if a.floating_base {
            Base::Floating
        } else {
            Base::Fixed
        };
        let model = load_model_base(None, a.urdf.as_deref(), false, base)?;
        targets.push((model.name.clone(), model, a.tip.clone()));
    } else {
        let names: Vec<String> = if a.robot.is_empty() {
            symdyn::generated::BUNDLED
                .iter()
                .map(|r| r.name.to_string())
                .collect()
        } else {
            a.robot.clone()
        };
        for name in names {
            let bundled = symdyn::generated::bundled(&name).ok_or_else(|| {
                format!(
                    "unknown robot \"{name}\"; bundled robots are: {}",
                    super::bundled_names()
                )
            })?;
            let base = if bundled.floating {
                Base::Floating
            } else {
                Base::Fixed
            };
            let model = load_model_base(Some(&name), None, false, base)?;
            let tip = bundled.default_tip.map(str::to_string);
            targets.push((name, model, tip));
        }
    }
    let mut rows = Vec::new();
    for (name, model, tip) in &targets {
        let started = std::time::Instant::now();
        let study = Study::new(model, tip.as_deref()).map_err(|e| e.to_string())?;
        let errors: Vec<StateErrors> = (0..a.states)
            .into_par_iter()
            .map(|k| study.errors(a.seed, k))
            .collect();
        eprintln!(
            "{name}: {} states in {:.1} s",
            a.states,
            started.elapsed().as_secs_f64()
        );
        rows.push(Row {
            name: if study.floating() {
                format!("{name} (floating)")
            } else {
                name.clone()
            },
            tip: study.tip().to_string(),
            near_singular: errors.iter().filter(|e| e.near_singular).count(),
            summary: Summary::of(&errors),
        });
    }
    let stdout = std::io::stdout();
    let mut o = stdout.lock();
    print_tables(&mut o, &rows, &a)?;
    Ok(())
}

fn e(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

fn pair(s: &Spread) -> String {
    if s.count == 0 {
        "— (g ≡ 0)".into()
    } else {
        format!("{} / {}", e(s.max), e(s.p99))
    }
}

fn print_tables(o: &mut impl Write, rows: &[Row], a: &PrecisionArgs) -> std::io::Result<()> {
    writeln!(
        o,
        "f32 against f64: {} random states per robot (seed {}), max / 99th percentile",
        a.states, a.seed
    )?;
    writeln!(o)?;
    let header = [
        "robot",
        "tip",
        "FK position (m)",
        "FK rotation (rad)",
        "J (rel.)",
        "M (rel.)",
        "g (rel.)",
        "ID (rel.)",
        "FD (rel.)",
        "max cond(M)",
    ];
    let cells: Vec<[String; 10]> = rows
        .iter()
        .map(|r| {
            let s = &r.summary;
            [
                r.name.clone(),
                r.tip.clone(),
                pair(&s.fk_position),
                pair(&s.fk_rotation),
                pair(&s.jacobian),
                pair(&s.mass_matrix),
                pair(&s.gravity),
                pair(&s.inverse_dynamics),
                pair(&s.forward_dynamics),
                e(s.max_condition),
            ]
        })
        .collect();
    table(o, &header, &cells, a.markdown)?;
    writeln!(o)?;
    writeln!(
        o,
        "forward dynamics by cond(M): relative error max / 99th percentile, and the same over cond(M)·2⁻²⁴"
    )?;
    writeln!(o)?;
    let header = [
        "robot",
        "cond(M)",
        "states",
        "FD (rel.)",
        "FD / (cond(M)·u)",
    ];
    let mut cells = Vec::new();
    for r in rows {
        for (d, fd, ratio) in &r.summary.forward_dynamics_by_condition {
            cells.push([
                r.name.clone(),
                format!("1e{d}–1e{}", d + 1),
                fd.count.to_string(),
                pair(fd),
                format!("{:.2} / {:.2}", ratio.max, ratio.p99),
            ]);
        }
    }
    table(o, &header, &cells, a.markdown)?;
    writeln!(o)?;
    let near: usize = rows.iter().map(|r| r.near_singular).sum();
    writeln!(
        o,
        "{near} of the {} states were drawn near singular configurations; inputs are f32 values, given to both evaluations",
        a.states as usize * rows.len()
    )
}

/// A table as aligned text, or as Markdown.
fn table<const C: usize>(
    o: &mut impl Write,
    header: &[&str; C],
    rows: &[[String; C]],
    markdown: bool,
) -> std::io::Result<()> {
    if markdown {
        writeln!(o, "| {} |", header.join(" | "))?;
        writeln!(o, "|{}", "---|".repeat(C))?;
        for r in rows {
            writeln!(o, "| {} |", r.join(" | "))?;
        }
        return Ok(());
    }
    let mut width = header.map(|h| h.chars().count());
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        cells
            .iter()
            .zip(&width)
            .map(|(c, w)| format!("{c:<w$}", w = w))
            .collect::<Vec<_>>()
            .join("  ")
    };
    writeln!(o, "{}", line(header.to_vec()).trim_end())?;
    for r in rows {
        writeln!(
            o,
            "{}",
            line(r.iter().map(String::as_str).collect()).trim_end()
        )?;
    }
    Ok(())
}
