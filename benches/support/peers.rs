//! The peer comparison: every (robot, function, library) case, set up from the
//! same URDF file and checked for agreement before anything is timed.
//!
//! A case is a closure `FnMut(usize)` that computes one call on input set
//! `i` (of [`NI`]) and passes the result to `black_box`. [`Visitor`]s decide
//! what to do with each case: time it with criterion (`benches/peers.rs`) or
//! run it a fixed number of times under callgrind (`benches/callgrind.rs`).
//! The visitor's method is generic, so no case is called through a pointer.
//!
//! Conventions bridged here (and checked, not assumed):
//! - Jacobian rows: symdyn and `k` give `[v; ω]` (linear first), dynibo
//!   `[ω; v]`, column-major; all at the tip-link origin in base axes.
//! - dynibo's gravity is fixed at 9.80665 m/s² (its `GRAVITY` constant),
//!   symdyn's bundled modules use 9.81: g and the gravity part of ID and FD
//!   are compared after scaling by 9.81 / 9.80665 (the cost of a call does
//!   not depend on the constant).
//! - Joint order: symdyn numbers joints depth-first, dynibo in URDF order,
//!   `k` by its tree walk; for these serial arms the orders agree, which the
//!   check asserts by joint name.

#![allow(dead_code)]

use std::hint::black_box;

use nalgebra::SVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::runtime::{GenericRobot, Kinematics, Model};

/// Input sets per robot; cases cycle through them (a power of two).
pub const NI: usize = 64;

/// dynibo's built-in gravity, m/s².
pub const DYNIBO_G: f64 = 9.80665;
/// The gravity the bundled symdyn modules were generated for, m/s².
pub const SYMDYN_G: f64 = 9.81;

/// Receives the cases.
pub trait Visitor {
    /// One case: `f(i)` computes one call on input set `i < NI`.
    fn case<F: FnMut(usize)>(&mut self, robot: &str, function: &str, library: &str, f: F);
    /// Whether to run the agreement checks before the cases.
    fn check(&self) -> bool {
        true
    }
}

/// Random joint states inside the joint limits (clamped to ±π), fixed seed.
pub struct Inputs<const N: usize> {
    pub q: Vec<[f64; N]>,
    pub qd: Vec<[f64; N]>,
    pub qdd: Vec<[f64; N]>,
    pub tau: Vec<[f64; N]>,
    pub qv: Vec<SVector<f64, N>>,
    pub qdv: Vec<SVector<f64, N>>,
    pub qddv: Vec<SVector<f64, N>>,
    pub tauv: Vec<SVector<f64, N>>,
}

impl<const N: usize> Inputs<N> {
    pub fn new(model: &Model, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut q = Vec::new();
        let mut qd = Vec::new();
        let mut qdd = Vec::new();
        let mut tau = Vec::new();
        for _ in 0..NI {
            q.push(std::array::from_fn(|j| {
                let lo = model.joints[j].lower.max(-std::f64::consts::PI);
                let hi = model.joints[j].upper.min(std::f64::consts::PI);
                rng.random_range(lo..hi)
            }));
            qd.push(std::array::from_fn(|_| rng.random_range(-1.0..1.0)));
            qdd.push(std::array::from_fn(|_| rng.random_range(-1.0..1.0)));
            tau.push(std::array::from_fn(|_| rng.random_range(-5.0..5.0)));
        }
        let v = |a: &Vec<[f64; N]>| a.iter().map(|x| SVector::from(*x)).collect();
        Self {
            qv: v(&q),
            qdv: v(&qd),
            qddv: v(&qdd),
            tauv: v(&tau),
            q,
            qd,
            qdd,
            tau,
        }
    }
}

/// Asserts `|a − b|∞ ≤ 1e-9 · max(1, |b|∞)`.
#[track_caller]
pub fn assert_close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        err <= 1e-9 * scale,
        "{what}: disagreement {err:e} (scale {scale:e})\n  a = {a:?}\n  b = {b:?}"
    );
}

/// Absolute path of a bundled URDF.
pub fn urdf_path(robot: &str) -> String {
    format!(
        "{}/../generated/robots/{robot}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Row-major 4×4 of a symdyn [`RigidTransform`](symdyn::runtime::RigidTransform).
pub fn rt_rows(t: &symdyn::runtime::RigidTransform) -> Vec<f64> {
    t.to_homogeneous().iter().flatten().copied().collect()
}

macro_rules! robot_cases {
    ($name:ident, $module:ident, $robot:literal, $tip:literal, $k_tip:literal) => {
        /// Every case of this robot, checked first unless the visitor says not to.
        pub fn $name<V: Visitor>(v: &mut V) {
            use symdyn::generated::$module as g;
            const N: usize = g::DOF;
            let path = urdf_path($robot);
            let model = Model::from_urdf_file(&path).unwrap();
            let generic = GenericRobot::<N>::new(model.clone(), Some($tip)).unwrap();
            let mut dy = dynibo::Robot::from_urdf(&path).unwrap();
            let dy_tip = dy.link_id($tip).unwrap();
            let k_chain = k::Chain::<f64>::from_urdf_file(&path).unwrap();
            let k_arm = k::SerialChain::from_end(k_chain.find($k_tip).unwrap());
            let inp = Inputs::<N>::new(&model, 0x5eed);
            assert_eq!(g::TIP_LINKS[0], $tip);

            if v.check() {
                assert_eq!(dy.joint_count(), N);
                assert_eq!(k_arm.dof(), N);
                let k_names: Vec<String> = k_arm.iter_joints().map(|j| j.name.clone()).collect();
                for j in 0..N {
                    assert_eq!(dy.joint_name(j).unwrap(), g::JOINT_NAMES[j]);
                    assert_eq!(k_names[j], g::JOINT_NAMES[j]);
                }
                let gscale = SYMDYN_G / DYNIBO_G;
                for i in 0..NI {
                    let (q, qd, qdd, tau) = (&inp.q[i], &inp.qd[i], &inp.qdd[i], &inp.tau[i]);
                    let what = |f: &str, lib: &str| format!("{} {f} {lib} input {i}", $robot);
                    // FK, row-major 4×4.
                    let fk: Vec<f64> = g::fk(q).iter().flatten().copied().collect();
                    assert_close(
                        &what("fk", "generic"),
                        &rt_rows(&generic.fk(&inp.qv[i])),
                        &fk,
                    );
                    let d = dy.forward_kinematics(q, dy_tip).unwrap().to_homogeneous();
                    let d: Vec<f64> = (0..4)
                        .flat_map(|r| (0..4).map(move |c| d[(r, c)]))
                        .collect();
                    assert_close(&what("fk", "dynibo"), &d, &fk);
                    k_arm.set_joint_positions(q).unwrap();
                    let kt = k_arm.end_transform().to_homogeneous();
                    let kt: Vec<f64> = (0..4)
                        .flat_map(|r| (0..4).map(move |c| kt[(r, c)]))
                        .collect();
                    assert_close(&what("fk", "k"), &kt, &fk);
                    // Jacobian, row-major 6×N, rows [v; ω].
                    let jac: Vec<f64> = g::jacobian(q).iter().flatten().copied().collect();
                    let gj = generic.jacobian(&inp.qv[i]);
                    let gj: Vec<f64> = (0..6)
                        .flat_map(|r| (0..N).map(move |c| gj[(r, c)]))
                        .collect();
                    assert_close(&what("jacobian", "generic"), &gj, &jac);
                    let mut dj = [0.0; 6 * N];
                    dy.jacobian(q, dy_tip, &mut dj).unwrap();
                    // Column-major [ω; v] → row-major [v; ω].
                    let dj: Vec<f64> = (0..6)
                        .flat_map(|r| (0..N).map(move |c| (r, c)))
                        .map(|(r, c)| dj[6 * c + (r + 3) % 6])
                        .collect();
                    assert_close(&what("jacobian", "dynibo"), &dj, &jac);
                    let kj = k::jacobian(&k_arm);
                    let kj: Vec<f64> = (0..6)
                        .flat_map(|r| (0..N).map(move |c| (r, c)))
                        .map(|(r, c)| kj[(r, c)])
                        .collect();
                    assert_close(&what("jacobian", "k"), &kj, &jac);
                    // M, symmetric (dynibo column-major).
                    let m: Vec<f64> = g::mass_matrix(q).iter().flatten().copied().collect();
                    let mut dm = [0.0; N * N];
                    dy.mass_matrix(q, &mut dm).unwrap();
                    assert_close(&what("mass_matrix", "dynibo"), &dm, &m);
                    // g, scaled to symdyn's 9.81.
                    let gg = g::gravity(q);
                    let mut dg = [0.0; N];
                    dy.gravity(q, &[], &mut dg).unwrap();
                    let dgs: Vec<f64> = dg.iter().map(|x| x * gscale).collect();
                    assert_close(&what("gravity", "dynibo"), &dgs, &gg);
                    // ID: the gravity-free part, and g as above.
                    let id = g::inverse_dynamics(q, qd, qdd);
                    let mut did = [0.0; N];
                    dy.inverse_dynamics(q, qd, qdd, &[], &mut did).unwrap();
                    let a: Vec<f64> = (0..N).map(|j| did[j] - dg[j]).collect();
                    let b: Vec<f64> = (0..N).map(|j| id[j] - gg[j]).collect();
                    assert_close(&what("inverse_dynamics", "dynibo"), &a, &b);
                    // C q̇ against dynibo's velocity-product forces; Γ against C.
                    let c = g::coriolis_matrix(q, qd);
                    let cqd: Vec<f64> = (0..N)
                        .map(|r| (0..N).map(|k| c[r][k] * qd[k]).sum())
                        .collect();
                    let mut dc = [0.0; N];
                    dy.velocity_product_forces(q, qd, &mut dc).unwrap();
                    assert_close(&what("coriolis_matrix·qd", "dynibo"), &dc, &cqd);
                    let gam = g::christoffel(q);
                    let cg: Vec<f64> = (0..N)
                        .flat_map(|r| (0..N).map(move |k| (r, k)))
                        .map(|(r, k)| (0..N).map(|l| gam[r][k][l] * qd[l]).sum())
                        .collect();
                    let cf: Vec<f64> = c.iter().flatten().copied().collect();
                    assert_close(&what("christoffel·qd", "generated coriolis"), &cg, &cf);
                    // FD: dynibo with its gravity equals ours with τ shifted by
                    // the gravity difference.
                    let mut dfd = [0.0; N];
                    dy.forward_dynamics(q, qd, tau, &[], &mut dfd).unwrap();
                    let tau2: [f64; N] =
                        std::array::from_fn(|j| tau[j] + gg[j] * (1.0 - 1.0 / gscale));
                    let fd = g::forward_dynamics(q, qd, &tau2);
                    assert_close(&what("forward_dynamics", "dynibo"), &dfd, &fd);
                    // Round trip on our side: FD(ID) = q̈.
                    assert_close(
                        &what("forward_dynamics(ID)", "generated"),
                        &g::forward_dynamics(q, qd, &id),
                        qdd,
                    );
                }
                generic_dynamics_checks(
                    &generic,
                    &inp,
                    |q| g::mass_matrix(q),
                    |q| g::gravity(q),
                    |q, qd, qdd| g::inverse_dynamics(q, qd, qdd),
                    |q, qd, t| g::forward_dynamics(q, qd, t),
                    |q, qd| g::coriolis_matrix(q, qd),
                    |q| g::christoffel(q),
                    $robot,
                );
                eprintln!(
                    "{}: generated, generic, dynibo and k agree to 1e-9 on {NI} random inputs",
                    $robot
                );
            }

            let r = $robot;
            v.case(r, "overhead", "loop", |i| {
                black_box(black_box(&inp.q[i]));
            });

            v.case(r, "fk", "generated", |i| {
                black_box(g::fk(black_box(&inp.q[i])));
            });
            v.case(r, "fk", "generic", |i| {
                black_box(generic.fk(black_box(&inp.qv[i])));
            });
            v.case(r, "fk", "dynibo", |i| {
                black_box(dy.forward_kinematics(black_box(&inp.q[i]), dy_tip).unwrap());
            });
            v.case(r, "fk", "k", |i| {
                k_arm.set_joint_positions_unchecked(black_box(&inp.q[i]));
                black_box(k_arm.end_transform());
            });

            v.case(r, "jacobian", "generated", |i| {
                black_box(g::jacobian(black_box(&inp.q[i])));
            });
            v.case(r, "jacobian", "generic", |i| {
                black_box(generic.jacobian(black_box(&inp.qv[i])));
            });
            let mut buf6 = [0.0; 6 * N];
            v.case(r, "jacobian", "dynibo", |i| {
                dy.jacobian(black_box(&inp.q[i]), dy_tip, &mut buf6)
                    .unwrap();
                black_box(&buf6);
            });
            v.case(r, "jacobian", "k", |i| {
                k_arm.set_joint_positions_unchecked(black_box(&inp.q[i]));
                black_box(k::jacobian(&k_arm));
            });

            v.case(r, "mass_matrix", "generated", |i| {
                black_box(g::mass_matrix(black_box(&inp.q[i])));
            });
            generic_case(v, r, "mass_matrix", &generic, &inp);
            let mut bufm = [0.0; N * N];
            v.case(r, "mass_matrix", "dynibo", |i| {
                dy.mass_matrix(black_box(&inp.q[i]), &mut bufm).unwrap();
                black_box(&bufm);
            });

            v.case(r, "gravity", "generated", |i| {
                black_box(g::gravity(black_box(&inp.q[i])));
            });
            generic_case(v, r, "gravity", &generic, &inp);
            let mut bufn = [0.0; N];
            v.case(r, "gravity", "dynibo", |i| {
                dy.gravity(black_box(&inp.q[i]), &[], &mut bufn).unwrap();
                black_box(&bufn);
            });

            v.case(r, "inverse_dynamics", "generated", |i| {
                black_box(g::inverse_dynamics(
                    black_box(&inp.q[i]),
                    black_box(&inp.qd[i]),
                    black_box(&inp.qdd[i]),
                ));
            });
            generic_case(v, r, "inverse_dynamics", &generic, &inp);
            v.case(r, "inverse_dynamics", "dynibo", |i| {
                dy.inverse_dynamics(
                    black_box(&inp.q[i]),
                    black_box(&inp.qd[i]),
                    black_box(&inp.qdd[i]),
                    &[],
                    &mut bufn,
                )
                .unwrap();
                black_box(&bufn);
            });

            v.case(r, "forward_dynamics", "generated", |i| {
                black_box(g::forward_dynamics(
                    black_box(&inp.q[i]),
                    black_box(&inp.qd[i]),
                    black_box(&inp.tau[i]),
                ));
            });
            generic_case(v, r, "forward_dynamics", &generic, &inp);
            v.case(r, "forward_dynamics", "dynibo", |i| {
                dy.forward_dynamics(
                    black_box(&inp.q[i]),
                    black_box(&inp.qd[i]),
                    black_box(&inp.tau[i]),
                    &[],
                    &mut bufn,
                )
                .unwrap();
                black_box(&bufn);
            });

            v.case(r, "coriolis_matrix", "generated", |i| {
                black_box(g::coriolis_matrix(
                    black_box(&inp.q[i]),
                    black_box(&inp.qd[i]),
                ));
            });
            generic_case(v, r, "coriolis_matrix", &generic, &inp);

            v.case(r, "christoffel", "generated", |i| {
                black_box(g::christoffel(black_box(&inp.q[i])));
            });
            generic_case(v, r, "christoffel", &generic, &inp);

            // Not the same function, a neighbour for scale: dynibo has no
            // Coriolis matrix, only the product C(q, q̇) q̇.
            v.case(r, "coriolis_times_qd", "dynibo", |i| {
                dy.velocity_product_forces(black_box(&inp.q[i]), black_box(&inp.qd[i]), &mut bufn)
                    .unwrap();
                black_box(&bufn);
            });
        }
    };
}

robot_cases!(ur5e_cases, ur5e, "ur5e", "tool0", "flange-tool0");
robot_cases!(panda_cases, panda, "panda", "panda_link8", "panda_joint8");

/// The robots, for the binaries' command lines.
pub const ROBOTS: [&str; 2] = ["ur5e", "panda"];

/// Visits the cases of `robot` (`"ur5e"` or `"panda"`).
pub fn robot_cases<V: Visitor>(robot: &str, v: &mut V) {
    match robot {
        "ur5e" => ur5e_cases(v),
        "panda" => panda_cases(v),
        _ => panic!("unknown robot {robot}"),
    }
}

include!("generic_dynamics.rs");
