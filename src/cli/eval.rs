//! `symdyn eval`: one generated function over a CSV of states, through the
//! batched (SIMD-lane) code, in parallel chunks.
//!
//! Columns follow the IK batch files: `q` is one column per joint named
//! after the joint (as IK's seeds and results), `qd`, `qdd` and `tau` the
//! same names prefixed `qd.`, `qdd.`, `tau.`; other columns are ignored, so an
//! `ik --out` file is an `eval --function fk` input. A pose is written as
//! `x,y,z,qw,qx,qy,qz`, IK's target columns, so `eval --function fk` writes
//! an `ik --targets` file.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use symdyn::codegen::{Arg, Function};
use symdyn::generated::{panda_lanes, ur5e_lanes};
use symdyn::runtime::batch::{Lanes, par_eval};

use super::CliError;
use super::args::{check_out_file, write_csv_atomically};

#[derive(Args, Debug)]
#[command(
    after_help = "Input columns: q as one column per joint named after the joint (as in `ik` files), \
                  qd, qdd and tau as the joint names prefixed `qd.`, `qdd.`, `tau.`; other columns \
                  are ignored. Output: vectors one column per joint; fk as x,y,z,qw,qx,qy,qz; \
                  matrices `M.<row joint>.<column joint>` (jacobian rows vx vy vz wx wy wz)."
)]
pub struct EvalArgs {
    /// A bundled robot with a batched module: ur5e or panda.
    #[arg(long)]
    robot: String,
    /// The function: fk, jacobian, fk_jacobian, mass_matrix, christoffel,
    /// coriolis_matrix, gravity, inverse_dynamics, forward_dynamics,
    /// kinetic_energy, potential_energy.
    #[arg(long, value_parser = super::args::parse_function)]
    function: Function,
    /// Input CSV: a header line naming the columns, one state per line.
    #[arg(long = "in", value_name = "IN.csv")]
    input: PathBuf,
    /// Output CSV, written atomically: one line per input state, in order.
    #[arg(long, value_name = "OUT.csv")]
    out: PathBuf,
}

/// Lanes of the bundled batched modules.
const L: usize = 4;

/// Flattens a result row-major.
trait Flat {
    fn flat(&self, out: &mut Vec<f64>);
}
impl Flat for f64 {
    fn flat(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
}
impl<T: Flat, const N: usize> Flat for [T; N] {
    fn flat(&self, out: &mut Vec<f64>) {
        self.iter().for_each(|x| x.flat(out));
    }
}
impl<A: Flat, B: Flat> Flat for (A, B) {
    fn flat(&self, out: &mut Vec<f64>) {
        self.0.flat(out);
        self.1.flat(out);
    }
}

/// One state: `q`, `qd`, `qdd`, `tau` (those the function does not take are zero).
type State<const N: usize> = ([f64; N], [f64; N], [f64; N], [f64; N]);

/// The argument prefix of a column: `q` has none.
fn prefix(arg: Arg) -> &'static str {
    match arg {
        Arg::Q => "",
        Arg::Qd => "qd.",
        Arg::Qdd => "qdd.",
        Arg::Tau => "tau.",
        Arg::Params => "params.",
    }
}

/// Reads the states; every problem names the file, the line and the column.
fn read_states<const N: usize>(
    path: &Path,
    joints: &[&str; N],
    args: &[Arg],
) -> Result<(Vec<State<N>>, Vec<u64>), CliError> {
    let file = path.display();
    let (mut reader, header) = super::args::read_csv_header(path)?;
    let cols: Vec<&str> = header.iter().collect();
    for (k, c) in cols.iter().enumerate() {
        if let Some(first) = cols[..k].iter().position(|d| d == c) {
            return Err(format!(
                "{file}: line 1: column \"{}\" appears twice (columns {} and {})",
                c.escape_debug(),
                first + 1,
                k + 1
            )
            .into());
        }
    }
    // (argument slot, joint) → column index.
    let mut wanted = Vec::new();
    let mut missing = Vec::new();
    for (slot, &arg) in args.iter().enumerate() {
        for (j, name) in joints.iter().enumerate() {
            let col = format!("{}{name}", prefix(arg));
            match cols.iter().position(|c| *c == col) {
                Some(i) => wanted.push((slot, j, i)),
                None => missing.push(col),
            }
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "{file}: line 1: missing column{} {} (q is one column per joint named after it, \
             qd/qdd/tau the joint names prefixed qd., qdd., tau.)",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(",")
        )
        .into());
    }
    let mut states = Vec::new();
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            format!("{file}: line {line}: {e}")
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let mut s: State<N> = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        for &(slot, j, i) in &wanted {
            let field = record.get(i).ok_or_else(|| {
                format!(
                    "{file}: line {line}: {} fields, but column {} is number {}",
                    record.len(),
                    cols[i],
                    i + 1
                )
            })?;
            let x: f64 = field.parse().map_err(|_| {
                format!(
                    "{file}: line {line}: column {}: \"{}\" is not a number",
                    cols[i],
                    field.escape_debug()
                )
            })?;
            if !x.is_finite() {
                return Err(format!(
                    "{file}: line {line}: column {}: {field} is not finite",
                    cols[i]
                )
                .into());
            }
            let v = match slot {
                0 => &mut s.0,
                1 => &mut s.1,
                2 => &mut s.2,
                _ => &mut s.3,
            };
            v[j] = x;
        }
        states.push(s);
        lines.push(line);
    }
    Ok((states, lines))
}

/// `f` over every state through [`par_eval`], flattened row by row, and
/// the time `par_eval` took.
fn run_batched<const N: usize, O: Lanes<L> + Flat + Send>(
    states: &[State<N>],
    zero: O,
    f: impl Fn(&<State<N> as Lanes<L>>::Packed) -> O::Packed + Sync,
) -> (Vec<Vec<f64>>, std::time::Duration) {
    let mut out = vec![zero; states.len()];
    let started = std::time::Instant::now();
    par_eval::<L, _, _, _>(states, &mut out, f);
    let elapsed = started.elapsed();
    let rows = out
        .iter()
        .map(|o| {
            let mut v = Vec::new();
            o.flat(&mut v);
            v
        })
        .collect();
    (rows, elapsed)
}

/// The results of `function` for every state, and the output's column names.
macro_rules! evaluate {
    ($m:ident, $function:expr, $states:expr) => {{
        use $m::batch as b;
        const N: usize = $m::DOF;
        let s: &[State<N>] = $states;
        let v = [0.0; N];
        let m = [[0.0; N]; N];
        match $function {
            Function::Fk => run_batched(s, [[0.0; 4]; 4], |x| b::fk(&x.0)),
            Function::Jacobian => run_batched(s, [[0.0; N]; 6], |x| b::jacobian(&x.0)),
            Function::FkJacobian => {
                run_batched(s, ([[0.0; 4]; 4], [[0.0; N]; 6]), |x| b::fk_jacobian(&x.0))
            }
            Function::MassMatrix => run_batched(s, m, |x| b::mass_matrix(&x.0)),
            Function::Christoffel => run_batched(s, [m; N], |x| b::christoffel(&x.0)),
            Function::CoriolisMatrix => run_batched(s, m, |x| b::coriolis_matrix(&x.0, &x.1)),
            Function::Gravity => run_batched(s, v, |x| b::gravity(&x.0)),
            Function::InverseDynamics => {
                run_batched(s, v, |x| b::inverse_dynamics(&x.0, &x.1, &x.2))
            }
            Function::ForwardDynamics => {
                run_batched(s, v, |x| b::forward_dynamics(&x.0, &x.1, &x.3))
            }
            Function::KineticEnergy => run_batched(s, 0.0, |x| b::kinetic_energy(&x.0, &x.1)),
            Function::PotentialEnergy => run_batched(s, 0.0, |x| b::potential_energy(&x.0)),
            other => {
                return Err(format!(
                    "--function {other}: the bundled batched modules have fk, jacobian, \
                     fk_jacobian, mass_matrix, christoffel, coriolis_matrix, gravity, \
                     inverse_dynamics, forward_dynamics, kinetic_energy, potential_energy \
                     (generate a module with `symdyn generate --lanes 4 --parameters \
                     --derivatives` for the others)"
                )
                .into());
            }
        }
    }};
}

/// The output columns of `function` for joints `joints`.
fn columns(function: Function, joints: &[&str]) -> Vec<String> {
    let pose = || -> Vec<String> {
        ["x", "y", "z", "qw", "qx", "qy", "qz"]
            .map(String::from)
            .to_vec()
    };
    let jac = || -> Vec<String> {
        ["vx", "vy", "vz", "wx", "wy", "wz"]
            .iter()
            .flat_map(|r| joints.iter().map(move |j| format!("{r}.{j}")))
            .collect()
    };
    let matrix = |name: &str| -> Vec<String> {
        joints
            .iter()
            .flat_map(|i| joints.iter().map(move |j| format!("{name}.{i}.{j}")))
            .collect()
    };
    match function {
        Function::Fk => pose(),
        Function::Jacobian => jac(),
        Function::FkJacobian => [pose(), jac()].concat(),
        Function::MassMatrix => matrix("M"),
        Function::CoriolisMatrix => matrix("C"),
        Function::Christoffel => joints
            .iter()
            .flat_map(|i| matrix(&format!("Gamma.{i}")))
            .collect(),
        Function::KineticEnergy | Function::PotentialEnergy => vec![function.name().to_string()],
        _ => joints.iter().map(|j| j.to_string()).collect(),
    }
}

/// A row of the 4×4 pose as `x,y,z,qw,qx,qy,qz`; other results as they are.
fn output_row(function: Function, values: &[f64]) -> Vec<f64> {
    if !matches!(function, Function::Fk | Function::FkJacobian) {
        return values.to_vec();
    }
    let r = Matrix3::from_fn(|i, j| values[4 * i + j]);
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let mut row = vec![values[3], values[7], values[11], q.w, q.i, q.j, q.k];
    row.extend_from_slice(&values[16..]);
    row
}

fn with_module<const N: usize>(
    a: &EvalArgs,
    joints: &[&str; N],
    eval: impl Fn(&[State<N>]) -> Result<(Vec<Vec<f64>>, std::time::Duration), CliError>,
) -> Result<(), CliError> {
    let args = a.function.def().args;
    let (states, lines) = read_states(&a.input, joints, args)?;
    let (results, elapsed) = eval(&states)?;
    // Finite inputs give finite results; say where if not, rather than write NaN.
    if let Some(k) = results
        .iter()
        .position(|r| r.iter().any(|x| !x.is_finite()))
    {
        return Err(format!(
            "{}: line {}: {} of this state is not finite",
            a.input.display(),
            lines[k],
            a.function
        )
        .into());
    }
    let header = columns(a.function, joints);
    let out = &a.out;
    write_csv_atomically(out, |w| {
        w.write_record(&header)?;
        for r in &results {
            // `{}` prints the shortest text that reads back as the same f64.
            w.write_record(output_row(a.function, r).iter().map(|v| v.to_string()))?;
        }
        Ok(())
    })?;
    let mut err = std::io::stderr().lock();
    let per_state = if states.is_empty() {
        String::new()
    } else {
        format!(
            " ({:.0} ns per state)",
            elapsed.as_secs_f64() * 1e9 / states.len() as f64
        )
    };
    writeln!(
        err,
        "{} states through batch::{} ({L} lanes, {} threads) in {:.3} s{per_state}",
        states.len(),
        a.function,
        rayon::current_num_threads(),
        elapsed.as_secs_f64()
    )?;
    writeln!(err, "wrote {}", out.display())?;
    Ok(())
}

pub fn run(a: EvalArgs) -> Result<(), CliError> {
    check_out_file(&a.out, "--out")?;
    match a.robot.as_str() {
        "ur5e" => with_module(&a, &ur5e_lanes::JOINT_NAMES, |s| {
            Ok(evaluate!(ur5e_lanes, a.function, s))
        }),
        "panda" => with_module(&a, &panda_lanes::JOINT_NAMES, |s| {
            Ok(evaluate!(panda_lanes, a.function, s))
        }),
        other => Err(format!(
            "--robot {other}: symdyn eval runs the bundled robots with batched modules, ur5e and panda \
             (for another robot, `symdyn generate --lanes 4` emits one for your crate)"
        )
        .into()),
    }
}
