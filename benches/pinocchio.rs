//! Pinocchio as a peer: symdyn's generated code and Pinocchio 4.1 (C++, from
//! the `pin` wheel on PyPI) side by side in one run, on the same URDF files
//! and the same inputs, after checking that they agree.
//!
//! `scripts/pinocchio.sh` installs the wheel into a virtualenv under the
//! target directory, compiles `benches/pinocchio/harness.cpp` against it and
//! runs this bench with `SYMDYN_PINOCCHIO_HARNESS` set to the harness binary.
//! Without that variable (e.g. under a plain `cargo bench`) the bench says so
//! and does nothing.
//!
//! For each robot the harness loads the URDF with Pinocchio's parser and
//! reads the input sets written here (fixed seed):
//! - fixed base (`peers::Inputs`): UR5e, Panda, the bundled humanoid, a
//!   random 32-joint chain;
//! - floating base (`FloatingInputs`: unit quaternions, checked on both
//!   sides): `quadruped_floating` and `humanoid_floating`, the bundled
//!   quadruped and humanoid loaded by Pinocchio with
//!   `urdf::buildModel(path, JointModelFreeFlyer(), model)` against the
//!   modules `benches/build.rs` generates with `floating_base(true)`. The
//!   conventions are the same (q = [x y z, qx qy qz qw, joints], v = [base
//!   linear, base angular in the base frame, joints], τ's first six the base
//!   wrench in the base frame), so every output is compared one to one.
//!
//! Filter: robots whose name contains any argument (`-- floating`).
//! Then:
//!
//! 1. **Agreement** on all input sets, to `1e-9 · max(1, |Pinocchio|∞)`, per
//!    function (`eval`), with the joints matched by name (Pinocchio orders a
//!    link's children by joint name, the modules by the file: the harness
//!    moves inputs and outputs between the orders; Pinocchio's free-flyer is
//!    `root_joint`); a disagreement panics (non-zero exit) before anything is
//!    timed.
//! 2. **Timing**, alternating: for each function, [`ROUNDS`] rounds of one
//!    batch of generated calls and one batch of Pinocchio calls (which goes
//!    first alternates), each batch the same number of calls cycling through
//!    the input sets, inputs and outputs through `black_box` (the harness:
//!    an empty `asm` barrier). Reported: the median ns per call of each, and
//!    the median, minimum and maximum over the rounds of Pinocchio ÷ generated.
//!
//! Functions compared (Pinocchio's call):
//! - `fk`: the first tip's pose; Pinocchio: its joint step
//!   (`ForwardKinematicZeroStep`) on the joints supporting the tip only, and
//!   the frame placement (the path to the tip, as the generated `fk`).
//! - `fk_all` (several tips, fixed-base humanoid): every tip's pose;
//!   Pinocchio: `forwardKinematics` (all joints) and `updateFramePlacement`
//!   per tip.
//! - `fk_feet` (floating base): every foot's world pose, generated: one
//!   `fk_<foot>` call per foot (each from q, base pose included; inlined, so
//!   the compiler may share the base rotation between them); Pinocchio: its
//!   joint step on the union of the joints supporting the feet (free-flyer
//!   included; on the humanoid the two legs, not the arms and head), then the
//!   frame placement of each foot.
//! - `jacobian`: `computeFrameJacobian(.., LOCAL_WORLD_ALIGNED)` (rows `[v; ω]`
//!   at the tip origin in base axes, as symdyn's); includes its kinematics.
//! - `mass_matrix`: `crba` (Pinocchio fills the upper triangle only; the check
//!   symmetrises it outside the timed call).
//! - `gravity`: `computeGeneralizedGravity`; `inverse_dynamics`: `rnea`;
//!   `forward_dynamics`: `aba` (on a floating base: free flight);
//!   `coriolis_matrix`: `computeCoriolisMatrix` (on a floating base the
//!   generated C is the body-level factorisation, not Christoffel symbols).
//! - `centroidal_momentum_matrix` (floating base): `computeCentroidalMap`
//!   (A_G, rows linear then angular momentum about the CoM, world axes).
//! - The floating quadruped's module has the derivatives too (not the
//!   humanoid's): the three derivative cases below, in the tangent space.
//! - With `--derivatives --parameters` (UR5e, Panda: `benches/build.rs`):
//!   `gravity_derivatives`: `computeGeneralizedGravityDerivatives`;
//!   `inverse_dynamics_derivatives`: `computeRNEADerivatives` (∂τ/∂q, ∂τ/∂q̇);
//!   `forward_dynamics_derivatives`: `computeABADerivatives` (∂q̈/∂q, ∂q̈/∂q̇;
//!   both sides also form M⁻¹); `regressor`: `computeJointTorqueRegressor`
//!   (the same parameter order and frames, `symdyn_model::params`).

use std::hint::black_box;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Instant;

use rand::Rng;
use symdyn::runtime::Model;
use symdyn::runtime::{Base, testing};

#[path = "support/peers.rs"]
mod peers;

use peers::{Inputs, NI, assert_close};

#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod ur5e_x {
    include!(concat!(env!("OUT_DIR"), "/ur5e_extras.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod panda_x {
    include!(concat!(env!("OUT_DIR"), "/panda_extras.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod humanoid {
    include!(concat!(env!("OUT_DIR"), "/humanoid.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod chain32 {
    include!(concat!(env!("OUT_DIR"), "/chain32.rs"));
}

#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod quadruped_floating {
    include!(concat!(env!("OUT_DIR"), "/quadruped_floating.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod humanoid_floating {
    include!(concat!(env!("OUT_DIR"), "/humanoid_floating.rs"));
}

/// Alternating rounds per function.
const ROUNDS: usize = 15;
/// Target length of one batch, ns.
const BATCH_NS: f64 = 4e6;

/// The harness process: one robot, commands on stdin, answers on stdout.
struct Harness {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Harness {
    fn spawn(exe: &str, free_flyer: bool, urdf: &str, inputs: &Path, tips: &[&str]) -> Self {
        let mut child = Command::new(exe)
            .args(free_flyer.then_some("--free-flyer"))
            .arg(urdf)
            .arg(inputs)
            .arg(tips.join(","))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot run the Pinocchio harness {exe}: {e}"));
        let stdin = child.stdin.take().unwrap();
        let stdout = BufReader::new(child.stdout.take().unwrap());
        Self {
            child,
            stdin,
            stdout,
        }
    }

    fn ask(&mut self, line: &str) -> String {
        writeln!(self.stdin, "{line}").unwrap();
        self.stdin.flush().unwrap();
        let mut answer = String::new();
        self.stdout.read_line(&mut answer).unwrap();
        assert!(
            !answer.is_empty() && !answer.starts_with("error"),
            "harness: `{line}`: {answer:?} (did it crash? run it by hand to see)"
        );
        answer.trim().to_owned()
    }

    fn eval(&mut self, function: &str, i: usize) -> Vec<f64> {
        self.ask(&format!("eval {function} {i}"))
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect()
    }

    /// ns for `iters` calls.
    fn time(&mut self, function: &str, iters: usize) -> f64 {
        self.ask(&format!("time {function} {iters}"))
            .parse()
            .unwrap()
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = writeln!(self.stdin, "quit");
        let _ = self.stdin.flush();
        let _ = self.child.wait();
    }
}

/// Writes the input sets as the harness reads them (`{:e}` round-trips):
/// a line `NQ NV SETS`, a line of the generated module's joint names (by
/// which the harness matches Pinocchio's joints), then per set q, q̇ (or v),
/// q̈, τ.
fn write_inputs<const NQ: usize, const NV: usize>(
    path: &Path,
    names: &[&str],
    q: &[[f64; NQ]],
    qd: &[[f64; NV]],
    qdd: &[[f64; NV]],
    tau: &[[f64; NV]],
) {
    let mut s = format!("{NQ} {NV} {NI}\n{}\n", names.join(" "));
    for i in 0..NI {
        for v in [&q[i][..], &qd[i], &qdd[i], &tau[i]] {
            for x in v {
                s.push_str(&format!("{x:e} "));
            }
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

/// Inputs of a floating-base robot, as the generated floating modules take
/// them: q = [x y z, qx qy qz qw, joints] with a unit quaternion uniform on
/// S³ (`symdyn_runtime::testing::random_configuration`: base position and
/// joints uniform in [−1, 1]), v, v̇ uniform in [−1, 1], τ in [−5, 5] (the
/// fixed-base inputs' ranges).
struct FloatingInputs<const NQ: usize, const NV: usize> {
    q: Vec<[f64; NQ]>,
    qd: Vec<[f64; NV]>,
    qdd: Vec<[f64; NV]>,
    tau: Vec<[f64; NV]>,
}

impl<const NQ: usize, const NV: usize> FloatingInputs<NQ, NV> {
    fn new(model: &Model, seed: u64) -> Self {
        let mut r = testing::rng(seed);
        let mut inp = Self {
            q: vec![],
            qd: vec![],
            qdd: vec![],
            tau: vec![],
        };
        for _ in 0..NI {
            let q: [f64; NQ] = testing::random_configuration(&mut r, model, 1.0)
                .try_into()
                .expect("NQ coordinates");
            let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(
                (norm - 1.0).abs() < 1e-12,
                "base quaternion of norm {norm}, not unit"
            );
            inp.q.push(q);
            inp.qd
                .push(std::array::from_fn(|_| r.random_range(-1.0..1.0)));
            inp.qdd
                .push(std::array::from_fn(|_| r.random_range(-1.0..1.0)));
            inp.tau
                .push(std::array::from_fn(|_| r.random_range(-5.0..5.0)));
        }
        inp
    }
}

/// Pinocchio's joints (`names`, its order) are the generated module's (the
/// free-flyer `root_joint` first on a floating base). The harness matches
/// them by name; this says so when the orders differ.
fn same_joints(robot: &str, names: &str, ours: &[&str], free_flyer: bool) {
    let mut theirs: Vec<&str> = names.split_whitespace().collect();
    if free_flyer {
        assert_eq!(
            theirs.first(),
            Some(&"root_joint"),
            "{robot}: Pinocchio's free-flyer"
        );
        theirs.remove(0);
    }
    let (mut a, mut b) = (theirs.clone(), ours.to_vec());
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(
        a, b,
        "{robot}: Pinocchio's joints and the generated module's"
    );
    if theirs != ours {
        eprintln!(
            "{robot}: Pinocchio orders the joints {theirs:?}, the generated module {ours:?}: \
             matched by name"
        );
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One function of one robot: the generated call (with its output
/// flattened row-major, for the check) and Pinocchio's name for it.
struct Case<'a> {
    function: &'static str,
    run: Box<dyn FnMut(usize) + 'a>,
    output: Box<dyn Fn(usize) -> Vec<f64> + 'a>,
}

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// Checks every case on every input set, then times them alternating.
fn compare(robot: &str, pin: &mut Harness, cases: Vec<Case<'_>>, rows: &mut Vec<String>) {
    for case in &cases {
        for i in 0..NI {
            let p = pin.eval(case.function, i);
            assert_close(
                &format!(
                    "{robot} {} input {i} (generated vs Pinocchio)",
                    case.function
                ),
                &(case.output)(i),
                &p,
            );
        }
    }
    eprintln!(
        "{robot}: generated and Pinocchio agree to 1e-9 on {NI} inputs: {}",
        cases
            .iter()
            .map(|c| c.function)
            .collect::<Vec<_>>()
            .join(", ")
    );
    for mut case in cases {
        // Batch size from a short Pinocchio run (both get the same).
        let probe = pin.time(case.function, 200) / 200.0;
        let iters = ((BATCH_NS / probe.max(1.0)) as usize).clamp(50, 2_000_000);
        let (mut ours, mut theirs, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
        for round in 0..ROUNDS {
            let mut rust = || {
                let t = Instant::now();
                for k in 0..iters {
                    (case.run)((k + 1) & (NI - 1));
                }
                t.elapsed().as_nanos() as f64 / iters as f64
            };
            let (r, p) = if round % 2 == 0 {
                let r = rust();
                (r, pin.time(case.function, iters) / iters as f64)
            } else {
                let p = pin.time(case.function, iters) / iters as f64;
                (rust(), p)
            };
            ours.push(r);
            theirs.push(p);
            ratio.push(p / r);
        }
        let (lo, hi) = ratio
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        let row = format!(
            "| {robot} | {} | {:.1} | {:.1} | {:.2} | {lo:.2}–{hi:.2} |",
            case.function,
            median(&mut ours),
            median(&mut theirs),
            median(&mut ratio)
        );
        println!("{row}");
        rows.push(row);
    }
}

/// The cases every module has.
macro_rules! core_cases {
    ($g:ident, $inp:expr) => {{
        let inp = $inp;
        let v: Vec<Case> = vec![
            Case {
                function: "fk",
                run: Box::new(|i| {
                    black_box($g::fk(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| flat(&$g::fk(&inp.q[i]))),
            },
            Case {
                function: "jacobian",
                run: Box::new(|i| {
                    black_box($g::jacobian(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| flat(&$g::jacobian(&inp.q[i]))),
            },
            Case {
                function: "mass_matrix",
                run: Box::new(|i| {
                    black_box($g::mass_matrix(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| flat(&$g::mass_matrix(&inp.q[i]))),
            },
            Case {
                function: "gravity",
                run: Box::new(|i| {
                    black_box($g::gravity(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| $g::gravity(&inp.q[i]).to_vec()),
            },
            Case {
                function: "inverse_dynamics",
                run: Box::new(|i| {
                    black_box($g::inverse_dynamics(
                        black_box(&inp.q[i]),
                        black_box(&inp.qd[i]),
                        black_box(&inp.qdd[i]),
                    ));
                }),
                output: Box::new(|i| {
                    $g::inverse_dynamics(&inp.q[i], &inp.qd[i], &inp.qdd[i]).to_vec()
                }),
            },
            Case {
                function: "forward_dynamics",
                run: Box::new(|i| {
                    black_box($g::forward_dynamics(
                        black_box(&inp.q[i]),
                        black_box(&inp.qd[i]),
                        black_box(&inp.tau[i]),
                    ));
                }),
                output: Box::new(|i| {
                    $g::forward_dynamics(&inp.q[i], &inp.qd[i], &inp.tau[i]).to_vec()
                }),
            },
            Case {
                function: "coriolis_matrix",
                run: Box::new(|i| {
                    black_box($g::coriolis_matrix(
                        black_box(&inp.q[i]),
                        black_box(&inp.qd[i]),
                    ));
                }),
                output: Box::new(|i| flat(&$g::coriolis_matrix(&inp.q[i], &inp.qd[i]))),
            },
        ];
        v
    }};
}

/// The derivative and regressor cases (modules generated with
/// `--derivatives --parameters`).
macro_rules! extra_cases {
    ($g:ident, $inp:expr) => {{
        let inp = $inp;
        let mut v: Vec<Case> = derivative_cases!($g, inp);
        v.push(Case {
            function: "regressor",
            run: Box::new(|i| {
                black_box($g::regressor(
                    black_box(&inp.q[i]),
                    black_box(&inp.qd[i]),
                    black_box(&inp.qdd[i]),
                ));
            }),
            output: Box::new(|i| flat(&$g::regressor(&inp.q[i], &inp.qd[i], &inp.qdd[i]))),
        });
        v
    }};
}

/// The derivative cases (modules generated with `--derivatives`; on a
/// floating base the derivatives in q are in the tangent space, NV columns,
/// as Pinocchio's).
macro_rules! derivative_cases {
    ($g:ident, $inp:expr) => {{
        let inp = $inp;
        let v: Vec<Case> = vec![
            Case {
                function: "gravity_derivatives",
                run: Box::new(|i| {
                    black_box($g::gravity_derivatives(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| flat(&$g::gravity_derivatives(&inp.q[i]))),
            },
            Case {
                function: "inverse_dynamics_derivatives",
                run: Box::new(|i| {
                    black_box($g::inverse_dynamics_derivatives(
                        black_box(&inp.q[i]),
                        black_box(&inp.qd[i]),
                        black_box(&inp.qdd[i]),
                    ));
                }),
                output: Box::new(|i| {
                    let (dq, dv) =
                        $g::inverse_dynamics_derivatives(&inp.q[i], &inp.qd[i], &inp.qdd[i]);
                    [flat(&dq), flat(&dv)].concat()
                }),
            },
            Case {
                function: "forward_dynamics_derivatives",
                run: Box::new(|i| {
                    black_box($g::forward_dynamics_derivatives(
                        black_box(&inp.q[i]),
                        black_box(&inp.qd[i]),
                        black_box(&inp.tau[i]),
                    ));
                }),
                output: Box::new(|i| {
                    let (dq, dv, _minv) =
                        $g::forward_dynamics_derivatives(&inp.q[i], &inp.qd[i], &inp.tau[i]);
                    [flat(&dq), flat(&dv)].concat()
                }),
            },
        ];
        v
    }};
}

/// Sets up one robot: inputs, harness, joint order, then the comparison.
macro_rules! robot {
    ($exe:expr, $rows:expr, $robot:literal, $urdf:expr, $g:ident, $extras:ident, $all:ident) => {{
        const N: usize = $g::DOF;
        let urdf: String = $urdf;
        let model = Model::from_urdf_file(&urdf).unwrap();
        let inp = Inputs::<N>::new(&model, 0x5eed);
        let path =
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(concat!("pinocchio_", $robot, ".txt"));
        write_inputs(&path, &$g::JOINT_NAMES, &inp.q, &inp.qd, &inp.qdd, &inp.tau);
        let mut pin = Harness::spawn($exe, false, &urdf, &path, &$g::TIP_LINKS);
        same_joints($robot, &pin.ask("names"), &$g::JOINT_NAMES, false);
        #[allow(unused_mut)] // extended only for some robots
        let mut cases = core_cases!($g, &inp);
        all_tips!($all, cases, &inp);
        extras!($extras, cases, &inp);
        compare($robot, &mut pin, cases, $rows);
    }};
}

/// A floating-base robot: the same URDF loaded by Pinocchio with a
/// `JointModelFreeFlyer` root, against the module generated with
/// `floating_base(true)` (`benches/build.rs`); `$feet` returns every foot's
/// pose (`fk_feet`).
macro_rules! floating_robot {
    ($exe:expr, $rows:expr, $robot:literal, $urdf:expr, $g:ident, $feet:ident, $derivatives:ident) => {{
        const NQ: usize = $g::NQ;
        const NV: usize = $g::NV;
        let urdf: String = $urdf;
        let model = Model::from_urdf_file_with_base(&urdf, Base::Floating).unwrap();
        let inp = FloatingInputs::<NQ, NV>::new(&model, 0x5eed);
        let path =
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(concat!("pinocchio_", $robot, ".txt"));
        write_inputs(&path, &$g::JOINT_NAMES, &inp.q, &inp.qd, &inp.qdd, &inp.tau);
        let mut pin = Harness::spawn($exe, true, &urdf, &path, &$g::TIP_LINKS);
        same_joints($robot, &pin.ask("names"), &$g::JOINT_NAMES, true);
        let mut cases = core_cases!($g, &inp);
        let inp = &inp;
        cases.insert(
            1,
            Case {
                function: "fk_feet",
                run: Box::new(|i| {
                    black_box($feet(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| $feet(&inp.q[i]).iter().flat_map(flat).collect()),
            },
        );
        cases.push(Case {
            function: "centroidal_momentum_matrix",
            run: Box::new(|i| {
                black_box($g::centroidal_momentum_matrix(black_box(&inp.q[i])));
            }),
            output: Box::new(|i| flat(&$g::centroidal_momentum_matrix(&inp.q[i]))),
        });
        floating_derivatives!($derivatives, $g, cases, inp);
        compare($robot, &mut pin, cases, $rows);
    }};
}

macro_rules! floating_derivatives {
    (none, $g:ident, $cases:ident, $inp:expr) => {};
    (derivatives, $g:ident, $cases:ident, $inp:expr) => {
        $cases.extend(derivative_cases!($g, $inp));
    };
}

/// The quadruped's four feet, world frame.
fn quadruped_feet(q: &[f64; quadruped_floating::NQ]) -> [[[f64; 4]; 4]; 4] {
    [
        quadruped_floating::fk_fr_foot(q),
        quadruped_floating::fk_fl_foot(q),
        quadruped_floating::fk_rr_foot(q),
        quadruped_floating::fk_rl_foot(q),
    ]
}

/// The humanoid's two feet (ankle pitch links), world frame.
fn humanoid_feet(q: &[f64; humanoid_floating::NQ]) -> [[[f64; 4]; 4]; 2] {
    [
        humanoid_floating::fk_left_ankle_pitch_link(q),
        humanoid_floating::fk_right_ankle_pitch_link(q),
    ]
}

/// `fk_all` for a robot with several tips (`$f` returns every tip's pose).
macro_rules! all_tips {
    (none, $cases:ident, $inp:expr) => {};
    ($f:ident, $cases:ident, $inp:expr) => {{
        let inp = $inp;
        $cases.insert(
            1,
            Case {
                function: "fk_all",
                run: Box::new(|i| {
                    black_box($f(black_box(&inp.q[i])));
                }),
                output: Box::new(|i| $f(&inp.q[i]).iter().flat_map(flat).collect()),
            },
        );
    }};
}

macro_rules! extras {
    (none, $cases:ident, $inp:expr) => {};
    ($x:ident, $cases:ident, $inp:expr) => {
        $cases.extend(extra_cases!($x, $inp));
    };
}

/// The humanoid's five tips.
fn fk_all(q: &[f64; humanoid::DOF]) -> [[[f64; 4]; 4]; 5] {
    [
        humanoid::fk_left_ankle_pitch_link(q),
        humanoid::fk_right_ankle_pitch_link(q),
        humanoid::fk_head_yaw_link(q),
        humanoid::fk_left_hand_link(q),
        humanoid::fk_right_hand_link(q),
    ]
}

fn main() {
    // Under `cargo bench` the harness passes `--bench`; nothing else is taken.
    let Some(exe) = std::env::var_os("SYMDYN_PINOCCHIO_HARNESS") else {
        eprintln!(
            "pinocchio: skipped: SYMDYN_PINOCCHIO_HARNESS is not set (run scripts/pinocchio.sh, \
             which builds the Pinocchio harness and sets it)"
        );
        return;
    };
    let exe = exe.into_string().expect("harness path");
    // Robots whose name contains any argument (all without one).
    let only: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let want = |r: &str| only.is_empty() || only.iter().any(|o| r.contains(o.as_str()));
    assert_eq!(humanoid::TIP_LINKS.len(), 5);
    let mut rows = Vec::new();
    if want("ur5e") {
        robot!(
            &exe,
            &mut rows,
            "ur5e",
            peers::urdf_path("ur5e"),
            ur5e_x,
            ur5e_x,
            none
        );
    }
    if want("panda") {
        robot!(
            &exe,
            &mut rows,
            "panda",
            peers::urdf_path("panda"),
            panda_x,
            panda_x,
            none
        );
    }
    if want("humanoid") {
        robot!(
            &exe,
            &mut rows,
            "humanoid",
            peers::urdf_path("humanoid"),
            humanoid,
            none,
            fk_all
        );
    }
    if want("chain32") {
        let urdf = concat!(env!("OUT_DIR"), "/chain32.urdf").to_owned();
        robot!(&exe, &mut rows, "chain32", urdf, chain32, none, none);
    }
    if want("quadruped_floating") {
        floating_robot!(
            &exe,
            &mut rows,
            "quadruped_floating",
            peers::urdf_path("quadruped"),
            quadruped_floating,
            quadruped_feet,
            derivatives
        );
    }
    if want("humanoid_floating") {
        floating_robot!(
            &exe,
            &mut rows,
            "humanoid_floating",
            peers::urdf_path("humanoid"),
            humanoid_floating,
            humanoid_feet,
            none
        );
    }
    println!(
        "\n| robot | function | generated ns | Pinocchio ns | Pinocchio ÷ generated (median) | range over {ROUNDS} rounds |"
    );
    println!("|---|---|---|---|---|---|");
    for r in rows {
        println!("{r}");
    }
}
