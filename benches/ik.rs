//! Inverse kinematics benchmark: success rate, mean
//! iterations, median and p99 time per solve, on the bundled `ur5e` (tip
//! `tool0`) and `panda` (tip `panda_link8`), for symdyn's solvers on the
//! generated and on the generic (`GenericRobot<N>`) model, and for the `k`
//! crate's `JacobianIkSolver` on the same URDF file.
//!
//! ```sh
//! cargo bench -p symdyn-benches --bench ik                          # the protocol, 10000 problems per robot
//! cargo bench -p symdyn-benches --bench ik -- --targets 2000 --robots ur5e
//! cargo bench -p symdyn-benches --bench ik -- --k 0.5:1000            # other k configurations (κ:num_max_try,…)
//! cargo bench -p symdyn-benches --bench ik -- trace-k panda 17 [κ]  # k's iteration, replayed, on problem 17
//! cargo bench -p symdyn-benches --bench ik -- probe-lm ur5e 5630      # symdyn LM variants on one problem
//! cargo bench -p symdyn-benches --bench ik -- sweep panda 0,0.5 [N] # the default LM with other null-space gains
//! cargo bench -p symdyn-benches --bench ik -- tasks [N]             # hobby5: position + tool-axis targets
//! cargo bench -p symdyn-benches --bench ik -- pinv                  # cost of one J⁺e (MP and DLS)
//! cargo bench -p symdyn-benches --bench ik -- criterion             # criterion means over 256 problems
//! ```
//!
//! Protocol (`support/ik.rs`): fixed RNG seed; targets are FK of random
//! configurations uniform within the URDF limits, seeds drawn the same way;
//! 1e-6 m and 1e-6 rad. Every solve is timed on its own (`Instant` around the
//! call, after a warm-up of the first 500 problems per solver), solvers
//! interleaved problem by problem so that they see the same machine load.
//! A claimed convergence counts only after an independent check (another
//! library's FK within tolerance of the target, `q` within the limits).
//!
//! `k` is given the same target, seed and tolerances: `allowable_target_distance
//! = 1e-6`, `allowable_target_angle = 1e-6` (it compares with `<`, symdyn with
//! `≤`), its step multiplier, a maximum number of iterations, no restarts (it
//! has none), no null-space function; its arm is set to the seed with
//! `set_joint_positions_unchecked` inside the timed region. `k` does not report
//! iterations: they are recovered afterwards, untimed, as the smallest
//! `num_max_try` with which the same solve succeeds (its iteration does not
//! depend on `num_max_try`; the recovered run is checked to end at the same `q`).

use std::hint::black_box;
use std::time::{Duration, Instant};

use k::InverseKinematicsSolver;
use nalgebra::DMatrix;
use symdyn::generated::{Hobby5, Panda, Ur5e};
use symdyn::runtime::ik::{IkSolver, LevenbergMarquardt, NewtonRaphson, Task};
use symdyn::runtime::{GenericRobot, JointVector, Kinematics, Model};

#[path = "support/ik.rs"]
mod protocol;

use protocol::{Problem, TOL_ORIENTATION, TOL_POSITION, Verdict, median, quantile, verify};

/// Problems solved untimed by every solver before the timed pass.
const WARM_UP: usize = 500;

/// `k` configurations: (step multiplier, maximum iterations).
const K_CONFIGS: [(f64, usize); 2] = [(0.5, 100), (1.0, 100)];

/// What a solver returned, in a common form.
#[derive(Clone, Copy)]
struct Outcome<const N: usize> {
    claimed: bool,
    q: [f64; N],
    iterations: Option<usize>,
    restarts: usize,
    /// The solver's own final errors (m, rad), where it reports them.
    position: f64,
    orientation: f64,
    note: &'static str,
}

type SolveFn<'a, const N: usize> = Box<dyn FnMut(&Problem<N>) -> Outcome<N> + 'a>;
type IterFn<'a, const N: usize> = Box<dyn FnMut(&Problem<N>, &[f64; N]) -> usize + 'a>;

struct Case<'a, const N: usize> {
    solver: String,
    model: &'static str,
    solve: SolveFn<'a, N>,
    /// `k` only: recovers the iteration count of a successful solve.
    k_iterations: Option<IterFn<'a, N>>,
    /// Who verifies: `true` = symdyn's generated FK, `false` = k's FK.
    verify_with_generated: bool,
    max_iterations: usize,
    /// `k` only: (step multiplier, maximum iterations).
    k_config: Option<(f64, usize)>,
}

struct Record<const N: usize> {
    ns: f64,
    out: Outcome<N>,
    verdict: Option<Verdict>,
}

struct Options {
    targets: usize,
    k_configs: Vec<(f64, usize)>,
    robots: Vec<String>,
    show_failures: usize,
}

fn symdyn_case<'a, const N: usize, R: Kinematics<N>, S: IkSolver + 'a>(
    solver: String,
    model: &'static str,
    robot: &'a R,
    s: S,
    max_iterations: usize,
) -> Case<'a, N> {
    Case {
        solver,
        model,
        solve: Box::new(move |p: &Problem<N>| {
            let sol = s.solve(robot, &p.target, &p.seed).expect("valid input");
            Outcome {
                claimed: sol.converged,
                q: sol.q.into(),
                iterations: Some(sol.iterations),
                restarts: sol.restarts,
                position: sol.position_error,
                orientation: sol.orientation_error,
                note: "",
            }
        }),
        k_iterations: None,
        verify_with_generated: false,
        max_iterations,
        k_config: None,
    }
}

fn k_arm(robot: &str, k_tip: &str) -> k::SerialChain<f64> {
    let chain = k::Chain::<f64>::from_urdf_file(protocol::urdf_path(robot)).unwrap();
    k::SerialChain::from_end(chain.find(k_tip).unwrap())
}

fn k_solver(kappa: f64, max: usize) -> k::JacobianIkSolver<f64> {
    k::JacobianIkSolver::new(TOL_POSITION, TOL_ORIENTATION, kappa, max)
}

fn k_case<'a, const N: usize>(robot: &str, k_tip: &str, kappa: f64, max: usize) -> Case<'a, N> {
    let arm = k_arm(robot, k_tip);
    let solver = k_solver(kappa, max);
    let arm2 = k_arm(robot, k_tip);
    Case {
        solver: format!("k JacobianIkSolver, κ = {kappa}, {max} it"),
        model: "k",
        solve: Box::new(move |p: &Problem<N>| {
            arm.set_joint_positions_unchecked(&p.seed_vec);
            let r = solver.solve(&arm, &p.k_target);
            let qv = arm.joint_positions();
            let q: [f64; N] = std::array::from_fn(|i| qv[i]);
            let (claimed, position, orientation, note) = match r {
                Ok(()) => (true, f64::NAN, f64::NAN, ""),
                Err(k::Error::NotConvergedError {
                    position_diff,
                    rotation_diff,
                    ..
                }) => (
                    false,
                    position_diff.norm(),
                    rotation_diff.norm(),
                    "not converged",
                ),
                Err(k::Error::InverseMatrixError) => (false, f64::NAN, f64::NAN, "singular LU"),
                Err(_) => (false, f64::NAN, f64::NAN, "other error"),
            };
            Outcome {
                claimed,
                q,
                iterations: None,
                restarts: 0,
                position,
                orientation,
                note,
            }
        }),
        k_iterations: Some(Box::new(move |p: &Problem<N>, q: &[f64; N]| {
            // Smallest num_max_try that succeeds (monotone: the iterates do
            // not depend on num_max_try).
            let ok = |m: usize| {
                arm2.set_joint_positions_unchecked(&p.seed_vec);
                k_solver(kappa, m).solve(&arm2, &p.k_target).is_ok()
            };
            let (mut lo, mut hi) = (1usize, max);
            assert!(ok(hi), "k solve not reproducible");
            while lo < hi {
                let mid = (lo + hi) / 2;
                if ok(mid) {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            assert!(ok(lo));
            let again = arm2.joint_positions();
            assert!(
                again.iter().zip(q).all(|(a, b)| a == b),
                "k's recovered run ends elsewhere"
            );
            lo
        })),
        verify_with_generated: true,
        max_iterations: max,
        k_config: Some((kappa, max)),
    }
}

/// Smallest singular value of the Jacobian at `q`.
fn sigma_min<const N: usize, R: Kinematics<N>>(robot: &R, q: &JointVector<N>) -> f64 {
    let j = robot.jacobian(q);
    let d = DMatrix::from_fn(6, N, |r, c| j[(r, c)]);
    d.singular_values().min()
}

/// Smallest distance of `q` to a joint limit, rad.
fn limit_margin<const N: usize>(q: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    (0..N).fold(f64::INFINITY, |m, i| m.min(q[i] - lo[i]).min(hi[i] - q[i]))
}

fn fmt_q(q: &[f64]) -> String {
    let s: Vec<String> = q.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", s.join(", "))
}

fn instant_overhead_ns() -> f64 {
    let mut t: Vec<f64> = (0..100_000)
        .map(|_| {
            let t0 = Instant::now();
            black_box(());
            t0.elapsed().as_nanos() as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    median(&t)
}

/// The 5-joint `hobby5` arm (tip `tool`; its gripper jaw is off the tip
/// path): position + tool z axis targets, FK of configurations uniform within
/// the limits, seeds drawn the same way; the default LM with
/// `Task::PositionAxis(z)`, timed per solve on the generated robot, verified
/// with the generic FK (position within 1e-6 m, tool axis within 1e-6 rad,
/// `q` inside the limits, the jaw left at its seed value).
fn tasks(targets: usize) {
    let model = Model::from_urdf_file(protocol::urdf_path("hobby5")).unwrap();
    let (lower, upper) = (model.q_min(), model.q_max());
    let generic = GenericRobot::<6>::new(model, Some("tool")).unwrap();
    let problems = protocol::problems(&Hobby5, targets, 5);
    let lm = LevenbergMarquardt {
        task: Task::PositionAxis(nalgebra::Vector3::z()),
        ..LevenbergMarquardt::default()
    };
    for p in problems.iter().take(WARM_UP) {
        black_box(lm.solve(&Hobby5, &p.target, &p.seed).unwrap());
    }
    let mut t = Vec::with_capacity(problems.len());
    let (mut ok, mut first, mut iters, mut claimed) = (0usize, 0usize, 0usize, 0usize);
    for p in &problems {
        let t0 = Instant::now();
        let sol = lm.solve(&Hobby5, black_box(&p.target), &p.seed).unwrap();
        t.push(t0.elapsed().as_nanos() as f64 * 1e-3);
        iters += sol.iterations;
        if !sol.converged {
            continue;
        }
        claimed += 1;
        let pose = generic.fk(&sol.q);
        let dp = (pose.translation - p.target.translation).norm();
        let (a, ad) = (pose.rotation.column(2), p.target.rotation.column(2));
        let angle = a.cross(&ad).norm().atan2(a.dot(&ad));
        let inside = (0..6).all(|i| lower[i] <= sol.q[i] && sol.q[i] <= upper[i]);
        if dp <= TOL_POSITION && angle <= TOL_ORIENTATION && inside && sol.q[5] == p.seed[5] {
            ok += 1;
            first += usize::from(sol.restarts == 0);
        }
    }
    t.sort_by(f64::total_cmp);
    let n = problems.len() as f64;
    println!(
        "\n## hobby5 (5 joints on the tip path + gripper jaw), position + tool z axis, {targets} problems\n"
    );
    println!(
        "| solver | success (verified) | claimed | first attempt | mean iterations | median µs | p99 µs | mean µs |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    println!(
        "| symdyn LM, Task::PositionAxis(z) | {:.2} % ({ok}) | {claimed} | {:.2} % | {:.1} | {:.2} | {:.1} | {:.2} |",
        100.0 * ok as f64 / n,
        100.0 * first as f64 / n,
        iters as f64 / n,
        median(&t),
        quantile(&t, 0.99),
        t.iter().sum::<f64>() / n
    );
}

/// The default LM with other null-space gains (`LevenbergMarquardt::null_space_gain`),
/// on the protocol's problems: interleaved, timed per solve, verified with the
/// generic FK (the generated robot solves), `q` inside the limits.
fn sweep<const N: usize, G: Kinematics<N>>(
    robot: &str,
    salt: u64,
    generated: &G,
    gains: &[f64],
    targets: usize,
) {
    let model = Model::from_urdf_file(protocol::urdf_path(robot)).unwrap();
    let (lower, upper) = (model.q_min(), model.q_max());
    let generic = GenericRobot::<N>::new(model, None).unwrap();
    let problems = protocol::problems(generated, targets, salt);
    let solvers: Vec<LevenbergMarquardt> = gains
        .iter()
        .map(|&g| LevenbergMarquardt {
            null_space_gain: g,
            ..LevenbergMarquardt::default()
        })
        .collect();
    for s in &solvers {
        for p in problems.iter().take(WARM_UP) {
            black_box(s.solve(generated, &p.target, &p.seed).unwrap());
        }
    }
    let mut rec: Vec<Vec<(f64, bool, usize, usize)>> = vec![Vec::new(); solvers.len()];
    for p in &problems {
        for (s, r) in solvers.iter().zip(rec.iter_mut()) {
            let t0 = Instant::now();
            let sol = s.solve(generated, black_box(&p.target), &p.seed).unwrap();
            let ns = t0.elapsed().as_nanos() as f64;
            let ok = sol.converged && {
                let fk = generic.fk(&sol.q).to_homogeneous();
                verify(&fk, &p.target_h, sol.q.as_slice(), &lower, &upper).ok
            };
            r.push((ns * 1e-3, ok, sol.iterations, sol.restarts));
        }
    }
    println!("\n## {robot}: default LM with null_space_gain β, {targets} problems (salt {salt})\n");
    println!(
        "| β | success | first attempt | mean iterations | mean restarts | median µs | p90 µs | p99 µs | mean µs |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let n = problems.len() as f64;
    for (g, r) in gains.iter().zip(&rec) {
        let ok = r.iter().filter(|x| x.1).count();
        let first = r.iter().filter(|x| x.1 && x.3 == 0).count();
        let mut t: Vec<f64> = r.iter().map(|x| x.0).collect();
        t.sort_by(f64::total_cmp);
        println!(
            "| {g} | {:.2} % ({ok}) | {:.2} % | {:.1} | {:.3} | {:.2} | {:.2} | {:.1} | {:.2} |",
            100.0 * ok as f64 / n,
            100.0 * first as f64 / n,
            r.iter().map(|x| x.2).sum::<usize>() as f64 / n,
            r.iter().map(|x| x.3).sum::<usize>() as f64 / n,
            median(&t),
            quantile(&t, 0.9),
            quantile(&t, 0.99),
            t.iter().sum::<f64>() / n,
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn run_robot<const N: usize, G: Kinematics<N>>(
    robot: &str,
    salt: u64,
    generated: &G,
    tip: &str,
    k_tip: &str,
    opts: &Options,
) {
    let model = Model::from_urdf_file(protocol::urdf_path(robot)).unwrap();
    let (lower, upper) = (model.q_min(), model.q_max());
    let generic = GenericRobot::<N>::new(model, Some(tip)).unwrap();
    assert_eq!(generated.joint_names(), generic.joint_names());
    let verifier_arm = k_arm(robot, k_tip);
    let k_names: Vec<String> = verifier_arm.iter_joints().map(|j| j.name.clone()).collect();
    assert_eq!(k_names, generated.joint_names(), "joint order");

    let problems = protocol::problems(generated, opts.targets, salt);
    // The bridge: k's FK of q_target is the target, to 1e-9.
    for p in problems.iter().take(64) {
        verifier_arm
            .set_joint_positions(&p.q_target.iter().copied().collect::<Vec<_>>())
            .unwrap();
        let (dp, dr) = protocol::pose_distance(
            &protocol::k_rows(&verifier_arm.end_transform()),
            &p.target_h,
        );
        assert!(
            dp < 1e-9 && dr < 1e-9,
            "k and symdyn FK disagree: {dp} {dr}"
        );
        let (dp, dr) = protocol::pose_distance(&protocol::k_rows(&p.k_target), &p.target_h);
        assert!(dp < 1e-12 && dr < 1e-12, "pose bridge: {dp} {dr}");
    }

    let lm = LevenbergMarquardt::default();
    let lm0 = LevenbergMarquardt {
        max_restarts: 0,
        ..lm
    };
    let nr = NewtonRaphson::default();
    let lm_budget = lm.max_iterations * (lm.max_restarts + 1);
    let mut cases: Vec<Case<N>> = vec![
        symdyn_case(
            "symdyn LM (default)".into(),
            "generated",
            generated,
            lm,
            lm_budget,
        ),
        symdyn_case(
            "symdyn LM (default)".into(),
            "generic",
            &generic,
            lm,
            lm_budget,
        ),
        symdyn_case(
            "symdyn LM, β = 0 (no null-space pull)".into(),
            "generated",
            generated,
            LevenbergMarquardt {
                null_space_gain: 0.0,
                ..lm
            },
            lm_budget,
        ),
        symdyn_case(
            "symdyn LM, no restarts".into(),
            "generated",
            generated,
            lm0,
            lm0.max_iterations,
        ),
        symdyn_case(
            "symdyn Newton-Raphson (default)".into(),
            "generated",
            generated,
            nr,
            nr.max_iterations,
        ),
    ];
    for &(kappa, max) in &opts.k_configs {
        cases.push(k_case(robot, k_tip, kappa, max));
    }

    // Warm-up.
    for case in cases.iter_mut() {
        for p in problems.iter().take(WARM_UP) {
            black_box((case.solve)(black_box(p)));
        }
    }
    // Timed pass, interleaved.
    let mut records: Vec<Vec<Record<N>>> = cases
        .iter()
        .map(|_| Vec::with_capacity(problems.len()))
        .collect();
    let wall = Instant::now();
    // The order is rotated by one case per problem: the solver that runs
    // right after `k` (whose allocations evict the caches) pays for it, and
    // without the rotation that was always the first case (it cost the
    // Panda's default LM about 20 % of its median).
    let nc = cases.len();
    for (pi, p) in problems.iter().enumerate() {
        for c in 0..nc {
            let ci = (c + pi) % nc;
            let t0 = Instant::now();
            let out = (cases[ci].solve)(black_box(p));
            let ns = t0.elapsed().as_nanos() as f64;
            records[ci].push(Record {
                ns,
                out: black_box(out),
                verdict: None,
            });
        }
    }
    let wall = wall.elapsed();

    // Untimed: verification and k's iteration counts.
    for (case, rec) in cases.iter_mut().zip(records.iter_mut()) {
        for (p, r) in problems.iter().zip(rec.iter_mut()) {
            if r.out.claimed {
                let fk = if case.verify_with_generated {
                    generated.fk(&JointVector::from(r.out.q)).to_homogeneous()
                } else {
                    verifier_arm.set_joint_positions_unchecked(&r.out.q);
                    protocol::k_rows(&verifier_arm.end_transform())
                };
                r.verdict = Some(verify(&fk, &p.target_h, &r.out.q, &lower, &upper));
            }
            if r.out.iterations.is_none() {
                r.out.iterations = Some(match (&mut case.k_iterations, r.out.claimed) {
                    (Some(f), true) => f(p, &r.out.q),
                    _ => case.max_iterations,
                });
            }
        }
    }

    println!(
        "\n## {robot} ({N} DoF, tip {tip}; k tip joint {k_tip}): {} problems, timed pass {:.1} s",
        problems.len(),
        wall.as_secs_f64()
    );
    println!();
    println!(
        "| solver | model | success | claimed, rejected | first attempt | mean iterations | mean restarts | median µs | p99 µs | mean µs | max µs |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let n = problems.len() as f64;
    for (case, rec) in cases.iter().zip(&records) {
        let ok = rec
            .iter()
            .filter(|r| r.verdict.is_some_and(|v| v.ok))
            .count();
        let rejected = rec
            .iter()
            .filter(|r| r.out.claimed && !r.verdict.unwrap().ok)
            .count();
        let first = rec
            .iter()
            .filter(|r| r.verdict.is_some_and(|v| v.ok) && r.out.restarts == 0)
            .count();
        let iters: usize = rec.iter().map(|r| r.out.iterations.unwrap()).sum();
        let restarts: usize = rec.iter().map(|r| r.out.restarts).sum();
        let mut t: Vec<f64> = rec.iter().map(|r| r.ns * 1e-3).collect();
        t.sort_by(f64::total_cmp);
        println!(
            "| {} | {} | {:.2} % ({ok}) | {rejected} | {:.2} % | {:.1} | {:.3} | {:.2} | {:.1} | {:.2} | {:.0} |",
            case.solver,
            case.model,
            100.0 * ok as f64 / n,
            100.0 * first as f64 / n,
            iters as f64 / n,
            restarts as f64 / n,
            median(&t),
            quantile(&t, 0.99),
            t.iter().sum::<f64>() / n,
            t[t.len() - 1],
        );
    }

    println!("\nTime per solve, µs, quantiles (nearest rank):\n");
    println!(
        "| solver | model | p1 | p10 | p25 | p50 | p75 | p90 | p99 | p99.9 | successes only: p50 / p99 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (case, rec) in cases.iter().zip(&records) {
        let mut t: Vec<f64> = rec.iter().map(|r| r.ns * 1e-3).collect();
        t.sort_by(f64::total_cmp);
        let mut ts: Vec<f64> = rec
            .iter()
            .filter(|r| r.verdict.is_some_and(|v| v.ok))
            .map(|r| r.ns * 1e-3)
            .collect();
        ts.sort_by(f64::total_cmp);
        let q = |p| format!("{:.2}", quantile(&t, p));
        let succ = if ts.is_empty() {
            "–".to_string()
        } else {
            format!("{:.2} / {:.1}", median(&ts), quantile(&ts, 0.99))
        };
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {succ} |",
            case.solver,
            case.model,
            q(0.01),
            q(0.10),
            q(0.25),
            q(0.50),
            q(0.75),
            q(0.90),
            q(0.99),
            q(0.999),
        );
    }

    // Failures.
    for (case, rec) in cases.iter().zip(&records) {
        let failed: Vec<usize> = (0..rec.len())
            .filter(|&i| !rec[i].verdict.is_some_and(|v| v.ok))
            .collect();
        if failed.is_empty() {
            continue;
        }
        println!(
            "\nFailures of {} ({}): {} of {}",
            case.solver,
            case.model,
            failed.len(),
            rec.len()
        );
        let rejected: Vec<usize> = failed
            .iter()
            .copied()
            .filter(|&i| rec[i].out.claimed)
            .collect();
        for &i in &rejected {
            println!(
                "  problem {i}: claimed converged, verifier says {:?}",
                rec[i].verdict.unwrap()
            );
        }
        if let Some((kappa, max)) = case.k_config {
            // Why k failed: its final error, and its last iterate by the replay.
            let mut near = 0;
            let mut singular = 0;
            let mut pinned = 0;
            let mut pinned_all = 0;
            let mut big_step_failed = 0;
            let mut mismatch = 0;
            let mut big_step_ok = 0;
            let mut examples_near = Vec::new();
            let mut examples_pinned = Vec::new();
            let arm = k_arm(robot, k_tip);
            let limits = k_limits(&arm);
            for i in 0..rec.len() {
                let r = k_replay(&arm, &limits, &problems[i], kappa, max, false);
                let o = &rec[i].out;
                if r.converged_at.is_some() != o.claimed
                    || (o.claimed && r.q[..] != o.q[..])
                    || (r.singular_at.is_some() != (o.note == "singular LU"))
                {
                    mismatch += 1;
                }
                let ok = rec[i].verdict.is_some_and(|v| v.ok);
                if ok {
                    big_step_ok += usize::from(r.max_step > std::f64::consts::PI);
                    continue;
                }
                big_step_failed += usize::from(r.max_step > std::f64::consts::PI);
                if r.singular_at.is_some() {
                    singular += 1;
                } else {
                    if o.position <= 1e-3 && o.orientation <= 1e-3 {
                        near += 1;
                        examples_near.push(i);
                    }
                    if r.at_limits > 0 {
                        pinned += 1;
                        examples_pinned.push(i);
                    }
                    if r.at_limits == N {
                        pinned_all += 1;
                    }
                }
            }
            let nf = failed.len();
            println!(
                "  replay (k's loop re-run with its public API) disagrees with k on {mismatch} of {} problems",
                rec.len()
            );
            println!(
                "  of the {nf} failures: {singular} singular LU (k gives up); {near} end within 1e-3 m and 1e-3 rad \
                 of the target (by k's own final error); {pinned} end with at least one joint at a limit, \
                 {pinned_all} with all {N}; {big_step_failed} took a step |κΔq| > π rad \
                 (of the {} successes: {big_step_ok})",
                rec.len() - nf
            );
            examples_near.truncate(5);
            examples_pinned.truncate(5);
            println!(
                "  e.g. (`cargo bench -p symdyn-benches --bench ik -- trace-k {robot} INDEX {kappa}`): near {examples_near:?}, \
                 at a limit {examples_pinned:?}"
            );
        }
        for &i in failed.iter().take(opts.show_failures) {
            let (p, o) = (&problems[i], &rec[i].out);
            println!(
                "  problem {i}: {}; iterations {}, restarts {}, solver's final error {:.2e} m {:.2e} rad; \
                 σ_min J(q_target) {:.2e}, limit margin of q_target {:.3}, of q {:.3}\n    q_target {}\n    seed     {}\n    q        {}",
                if o.note.is_empty() {
                    "not converged"
                } else {
                    o.note
                },
                o.iterations.unwrap(),
                o.restarts,
                o.position,
                o.orientation,
                sigma_min(generated, &p.q_target),
                limit_margin::<N>(p.q_target.as_slice(), &lower, &upper),
                limit_margin::<N>(&o.q, &lower, &upper),
                fmt_q(p.q_target.as_slice()),
                fmt_q(p.seed.as_slice()),
                fmt_q(&o.q),
            );
        }
    }
}

/// `k`'s iteration replayed with k's public API (`solve_one_loop` of
/// `k::JacobianIkSolver` without constraints or null space: error
/// `[p_des − p; log(R_des Rᵀ)]`, `k::jacobian`, LU solve for 6 joints, SVD
/// solve with cut-off 1e-4 for more, `q += κ Δq`, `set_joint_positions_clamped`,
/// convergence by k's own `<` test), to see why a solve fails: k restores the
/// seed on failure, so its last iterate is not visible otherwise.
struct Replay {
    /// Iteration at which k's test passed.
    converged_at: Option<usize>,
    /// Iteration at which the LU solve failed (k returns `InverseMatrixError`).
    singular_at: Option<usize>,
    /// The last iterate.
    q: Vec<f64>,
    /// Joints of the last iterate at a limit.
    at_limits: usize,
    /// Largest `|κ Δq|` (2-norm) of any step before clamping.
    max_step: f64,
}

fn k_limits(arm: &k::SerialChain<f64>) -> Vec<(f64, f64)> {
    arm.iter_joints()
        .map(|j| {
            let l = j.limits.as_ref().expect("limited joints");
            (l.min, l.max)
        })
        .collect()
}

fn k_replay<const N: usize>(
    arm: &k::SerialChain<f64>,
    limits: &[(f64, f64)],
    p: &Problem<N>,
    kappa: f64,
    max: usize,
    verbose: bool,
) -> Replay {
    let error = |arm: &k::SerialChain<f64>| {
        let t = arm.end_transform();
        let pd = p.k_target.translation.vector - t.translation.vector;
        let wd = t.rotation.rotation_to(&p.k_target.rotation).scaled_axis();
        (pd, wd)
    };
    arm.set_joint_positions_unchecked(&p.seed_vec);
    let mut r = Replay {
        converged_at: None,
        singular_at: None,
        q: p.seed_vec.clone(),
        at_limits: 0,
        max_step: 0.0,
    };
    for it in 1..=max {
        let (pd, wd) = error(arm);
        let err = k::nalgebra::DVector::from_iterator(6, pd.iter().chain(wd.iter()).copied());
        let jac = k::jacobian(arm);
        let dq = if N > 6 {
            jac.svd(true, true).solve(&err, 1e-4).unwrap()
        } else {
            match jac.lu().solve(&err) {
                Some(d) => d,
                None => {
                    if verbose {
                        println!("  it {it}: singular LU, k gives up");
                    }
                    r.singular_at = Some(it);
                    break;
                }
            }
        };
        let q0 = arm.joint_positions();
        let q1: Vec<f64> = q0
            .iter()
            .zip(dq.iter())
            .map(|(a, d)| a + kappa * d)
            .collect();
        arm.set_joint_positions_clamped(&q1);
        let q = arm.joint_positions();
        r.max_step = r.max_step.max(kappa * dq.norm());
        r.at_limits = (0..N)
            .filter(|&i| q[i] <= limits[i].0 || q[i] >= limits[i].1)
            .count();
        let (pd1, wd1) = error(arm);
        let done = pd1.norm() < TOL_POSITION && wd1.norm() < TOL_ORIENTATION;
        if verbose && (it <= 10 || it % 10 == 0 || done) {
            let at: Vec<usize> = (0..N)
                .filter(|&i| q[i] <= limits[i].0 || q[i] >= limits[i].1)
                .collect();
            println!(
                "  it {it:3}: error {:.2e} m {:.2e} rad → {:.2e} m {:.2e} rad; |κΔq| {:.2e}; at limits {at:?}; q {}",
                pd.norm(),
                wd.norm(),
                pd1.norm(),
                wd1.norm(),
                dq.norm() * kappa,
                fmt_q(&q)
            );
        }
        r.q = q;
        if done {
            r.converged_at = Some(it);
            break;
        }
    }
    r
}

/// `trace-k`: one problem's replay, printed, and compared with k itself.
fn trace_k<const N: usize, G: Kinematics<N>>(
    robot: &str,
    salt: u64,
    generated: &G,
    k_tip: &str,
    index: usize,
    kappa: f64,
    max: usize,
) {
    let problems = protocol::problems(generated, index + 1, salt);
    let p = &problems[index];
    let arm = k_arm(robot, k_tip);
    println!("{robot} problem {index}, κ = {kappa}, {max} iterations");
    println!("  q_target {}", fmt_q(p.q_target.as_slice()));
    println!("  seed     {}", fmt_q(&p.seed_vec));
    let r = k_replay(&arm, &k_limits(&arm), p, kappa, max, true);
    let arm_k = k_arm(robot, k_tip);
    arm_k.set_joint_positions_unchecked(&p.seed_vec);
    let res = k_solver(kappa, max).solve(&arm_k, &p.k_target);
    println!(
        "  replay: {}; k itself: {}",
        match (r.converged_at, r.singular_at) {
            (Some(i), _) => format!("converged at iteration {i}"),
            (_, Some(i)) => format!("singular LU at iteration {i}"),
            _ => format!("not converged in {max}, {} joints at limits", r.at_limits),
        },
        match res {
            Ok(()) => format!(
                "converged, same q as the replay: {}",
                arm_k.joint_positions() == r.q
            ),
            Err(k::Error::NotConvergedError {
                position_diff,
                rotation_diff,
                ..
            }) => format!(
                "not converged, final error {:.2e} m {:.2e} rad",
                position_diff.norm(),
                rotation_diff.norm()
            ),
            Err(e) => format!("{e}"),
        }
    );
}

/// `probe-lm`: one problem with variants of symdyn's LM, to see why the
/// default failed (budget, restarts, or the target itself).
fn probe_lm<const N: usize, G: Kinematics<N>>(robot: &str, salt: u64, generated: &G, index: usize) {
    let problems = protocol::problems(generated, index + 1, salt);
    let p = &problems[index];
    let lm = LevenbergMarquardt::default();
    println!("{robot} problem {index}");
    println!("  q_target {}", fmt_q(p.q_target.as_slice()));
    println!("  seed     {}", fmt_q(p.seed.as_slice()));
    let j = generated.jacobian(&p.q_target);
    let d = DMatrix::from_fn(6, N, |r, c| j[(r, c)]);
    let sv: Vec<String> = d
        .singular_values()
        .iter()
        .map(|x| format!("{x:.2e}"))
        .collect();
    println!("  singular values of J(q_target): {}", sv.join(" "));
    let near = JointVector::<N>::from_fn(|i, _| p.q_target[i] + 1e-3 * ((i % 3) as f64 - 1.0));
    let near = near.zip_zip_map(&generated.q_min(), &generated.q_max(), |x, lo, hi| {
        x.clamp(lo, hi)
    });
    let variants: Vec<(String, LevenbergMarquardt, JointVector<N>)> = vec![
        ("default".into(), lm, p.seed),
        (
            "max_iterations 500".into(),
            LevenbergMarquardt {
                max_iterations: 500,
                ..lm
            },
            p.seed,
        ),
        (
            "max_restarts 1000".into(),
            LevenbergMarquardt {
                max_restarts: 1000,
                ..lm
            },
            p.seed,
        ),
        (
            "restart seed 1".into(),
            LevenbergMarquardt { seed: 1, ..lm },
            p.seed,
        ),
        (
            "min_damping 0 (w E only)".into(),
            LevenbergMarquardt {
                min_damping: 0.0,
                ..lm
            },
            p.seed,
        ),
        (
            "seed = q_target + 1e-3".into(),
            LevenbergMarquardt {
                max_restarts: 0,
                ..lm
            },
            near,
        ),
        (
            "seed = q_target + 1e-3, max_iterations 5000".into(),
            LevenbergMarquardt {
                max_restarts: 0,
                max_iterations: 5000,
                ..lm
            },
            near,
        ),
    ];
    for (name, s, seed) in variants {
        let sol = s.solve(generated, &p.target, &seed).unwrap();
        println!(
            "  {name}: converged {}, iterations {}, restarts {}, error {:.2e} m {:.2e} rad, limit margin {:.3}, q {}",
            sol.converged,
            sol.iterations,
            sol.restarts,
            sol.position_error,
            sol.orientation_error,
            limit_margin::<N>(
                sol.q.as_slice(),
                generated.q_min().as_slice(),
                generated.q_max().as_slice()
            ),
            fmt_q(sol.q.as_slice())
        );
    }
}

/// `pinv`: time of one `PseudoInverse::apply` (Moore-Penrose and damped least
/// squares) at a fixed configuration, median of 21 batches of 1000 calls: the
/// per-iteration cost inside the Newton-Raphson rows.
fn pinv_cost<const N: usize, G: Kinematics<N>>(robot: &str, generated: &G) {
    use symdyn::runtime::ik::PseudoInverse;
    let q = JointVector::<N>::from_fn(|i, _| 0.3 + 0.1 * i as f64);
    let j = generated.jacobian(&q);
    let e = nalgebra::Vector6::new(0.1, 0.2, 0.3, 0.01, 0.02, 0.03);
    for p in [
        PseudoInverse::default(),
        PseudoInverse::DampedLeastSquares { lambda: 1e-3 },
    ] {
        let mut t: Vec<f64> = (0..21)
            .map(|_| {
                let t0 = Instant::now();
                for _ in 0..1000 {
                    black_box(p.apply(black_box(&j), black_box(&e)));
                }
                t0.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        t.sort_by(f64::total_cmp);
        println!("{robot} (6×{N}) {p:?}: {:.2} µs per call", median(&t));
    }
}

/// Criterion means of the default solvers and k, cycling through the first
/// 256 problems of each robot (the mean includes the slow tail, which the
/// per-solve medians of the main pass do not).
fn criterion_means(filter: Option<&str>) {
    use criterion::Criterion;
    let mut c = Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    if let Some(f) = filter {
        c = c.with_filter(f);
    }
    fn group<const N: usize, G: Kinematics<N>>(
        c: &mut Criterion,
        robot: &str,
        salt: u64,
        g: &G,
        tip: &str,
        k_tip: &str,
    ) {
        let model = Model::from_urdf_file(protocol::urdf_path(robot)).unwrap();
        let generic = GenericRobot::<N>::new(model, Some(tip)).unwrap();
        let problems = protocol::problems(g, 256, salt);
        let lm = LevenbergMarquardt::default();
        let mut group = c.benchmark_group(format!("ik/{robot}"));
        let mut i = 0usize;
        group.bench_function("lm_generated", |b| {
            b.iter(|| {
                i = (i + 1) & 255;
                let p = &problems[i];
                black_box(lm.solve(g, &p.target, &p.seed).unwrap())
            })
        });
        group.bench_function("lm_generic", |b| {
            b.iter(|| {
                i = (i + 1) & 255;
                let p = &problems[i];
                black_box(lm.solve(&generic, &p.target, &p.seed).unwrap())
            })
        });
        let arm = k_arm(robot, k_tip);
        let ks = k_solver(K_CONFIGS[0].0, K_CONFIGS[0].1);
        group.bench_function("k", |b| {
            b.iter(|| {
                i = (i + 1) & 255;
                let p = &problems[i];
                arm.set_joint_positions_unchecked(&p.seed_vec);
                black_box(ks.solve(&arm, &p.k_target).is_ok())
            })
        });
        group.finish();
    }
    group(&mut c, "ur5e", 1, &Ur5e, "tool0", "flange-tool0");
    group(&mut c, "panda", 2, &Panda, "panda_link8", "panda_joint8");
    c.final_summary();
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    match a[..] {
        ["trace-k", robot, index, ref rest @ ..] => {
            let index: usize = index.parse().expect("INDEX is a number");
            let kappa: f64 = rest.first().map_or(K_CONFIGS[0].0, |s| s.parse().unwrap());
            let max = K_CONFIGS[0].1;
            match robot {
                "ur5e" => trace_k(robot, 1, &Ur5e, "flange-tool0", index, kappa, max),
                "panda" => trace_k(robot, 2, &Panda, "panda_joint8", index, kappa, max),
                _ => panic!("unknown robot {robot}"),
            }
            return;
        }
        ["probe-lm", robot, index] => {
            let index: usize = index.parse().expect("INDEX is a number");
            match robot {
                "ur5e" => probe_lm(robot, 1, &Ur5e, index),
                "panda" => probe_lm(robot, 2, &Panda, index),
                _ => panic!("unknown robot {robot}"),
            }
            return;
        }
        ["sweep", robot, gains, ref rest @ ..] => {
            let gains: Vec<f64> = gains.split(',').map(|g| g.parse().expect("GAIN")).collect();
            let n = rest
                .first()
                .map(|t| t.parse().expect("TARGETS"))
                .unwrap_or(10_000);
            match robot {
                "ur5e" => sweep(robot, 1, &Ur5e, &gains, n),
                "panda" => sweep(robot, 2, &Panda, &gains, n),
                _ => panic!("unknown robot {robot}"),
            }
            return;
        }
        ["tasks", ref rest @ ..] => {
            tasks(
                rest.first()
                    .map(|t| t.parse().expect("TARGETS"))
                    .unwrap_or(2000),
            );
            return;
        }
        ["pinv"] => {
            pinv_cost("ur5e", &Ur5e);
            pinv_cost("panda", &Panda);
            return;
        }
        ["criterion", ref rest @ ..] => {
            criterion_means(rest.first().copied());
            return;
        }
        _ => {}
    }
    let mut opts = Options {
        targets: 10_000,
        k_configs: K_CONFIGS.to_vec(),
        robots: vec!["ur5e".into(), "panda".into()],
        show_failures: 8,
    };
    let mut it = a.iter();
    while let Some(&arg) = it.next() {
        match arg {
            "--targets" => opts.targets = it.next().expect("--targets N").parse().unwrap(),
            "--robots" => {
                opts.robots = it
                    .next()
                    .expect("--robots LIST")
                    .split(',')
                    .map(String::from)
                    .collect()
            }
            "--k" => {
                opts.k_configs = it
                    .next()
                    .expect("--k KAPPA:MAX,...")
                    .split(',')
                    .map(|c| {
                        let (a, b) = c.split_once(':').expect("KAPPA:MAX");
                        (a.parse().unwrap(), b.parse().unwrap())
                    })
                    .collect()
            }
            "--show-failures" => {
                opts.show_failures = it.next().expect("--show-failures N").parse().unwrap()
            }
            other => panic!("unknown argument {other}"),
        }
    }
    println!("# symdyn IK benchmark (benches/ik.rs)");
    println!(
        "tolerances {TOL_POSITION:e} m, {TOL_ORIENTATION:e} rad; RNG seed {:#x}; warm-up {WARM_UP} problems per solver; \
         Instant::now() pair overhead (median) {:.0} ns",
        protocol::RNG_SEED,
        instant_overhead_ns()
    );
    let lm = LevenbergMarquardt::default();
    let nr = NewtonRaphson::default();
    println!(
        "symdyn LM: {} trial steps per attempt, ≤ {} restarts, w = {}, λ̄ = {:e}, limits {:?}; \
         NR: {:?} error, {:?}, κ = {}, {} iterations",
        lm.max_iterations,
        lm.max_restarts,
        lm.error_damping,
        lm.min_damping,
        lm.joint_limits,
        nr.orientation,
        nr.pseudo_inverse,
        nr.kappa,
        nr.max_iterations
    );
    println!(
        "k: JacobianIkSolver::new(allowable_target_distance {TOL_POSITION:e}, allowable_target_angle {TOL_ORIENTATION:e}, \
         jacobian_multiplier κ, num_max_try), configs (κ, num_max_try) = {:?}; no restarts, no null-space function",
        opts.k_configs
    );
    for robot in &opts.robots {
        match robot.as_str() {
            "ur5e" => run_robot(robot, 1, &Ur5e, "tool0", "flange-tool0", &opts),
            "panda" => run_robot(robot, 2, &Panda, "panda_link8", "panda_joint8", &opts),
            other => panic!("unknown robot {other}"),
        }
    }
}
