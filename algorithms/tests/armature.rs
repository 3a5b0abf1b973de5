//! Armature against the identities that define it, on random chains and
//! trees (revolute, continuous, prismatic and fixed joints), on a floating
//! base and on an arm with mimic joints: with `a` the diagonal the armature
//! adds (computed here from the joints, independently of the library),
//!
//! - `M(a) = M(0) + diag(a)` (CRBA, and the mass matrix of the RSS 2018
//!   recursions);
//! - `ID(a) = ID(0) + a ∘ q̈`, gravity and bias forces unchanged bit for bit,
//!   `∂τ/∂q`, `∂τ/∂q̇` unchanged bit for bit;
//! - `p = M q̇` (generalised momentum), `T = ½ q̇ᵀ M q̇` (kinetic energy);
//! - `FD(ID(q̈)) = q̈` through the sparse `Lᵀ D L` solve of `M(a)`;
//! - mimic joints: `M_r(a) = Sᵀ M_full(a) S`, `M_full` the model with every
//!   mimic joint given a coordinate (and its armature) of its own.
//!
//! Tolerances are relative to the size of the quantities (1e-12), the
//! rounding of a few hundred operations.

use nalgebra::{DMatrix, DVector, Vector3};
use rand::Rng;
use symdyn_algorithms::forward_dynamics::{dof_parents, solve_mass_matrix};
use symdyn_algorithms::rnea::{generalized_momentum, rnea, velocities};
use symdyn_algorithms::rnea_derivatives::{Outputs, rnea_derivatives};
use symdyn_algorithms::{BodyInertia, Formulation, Heap, Inertia, Placements, crba::crba, energy};
use symdyn_model::testing::{
    RandomRobotSpec, random_configuration, random_floating_model, random_model, rng,
};
use symdyn_model::{JointKind, Model};

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

fn inertias(model: &Model) -> impl Fn(usize) -> Inertia<f64> + '_ {
    |i| Inertia::constant(&model.joints[i].inertia)
}

fn mass(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let x = Placements::<f64, Heap>::new(model, q);
    let n = model.nv();
    let mut m = vec![0.0; n * n];
    crba::<f64, Heap>(model, &x.local, inertias(model), &mut m);
    DMatrix::from_row_slice(n, n, &m)
}

fn id(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> DVector<f64> {
    let x = Placements::<f64, Heap>::new(model, q);
    let mut tau = vec![0.0; model.nv()];
    rnea::<f64, Heap>(model, &x.local, inertias(model), v, a, &G, &mut tau);
    DVector::from_vec(tau)
}

/// The diagonal the armature adds, from the joints: a joint's own
/// coordinates get its armature; a mimic joint's source `multiplier²` times it.
fn expected_diagonal(model: &Model) -> DVector<f64> {
    let mut d = DVector::zeros(model.nv());
    for j in &model.joints {
        match &j.mimic {
            Some(m) => d[m.idx_v] += m.multiplier.powi(2) * j.armature,
            None => {
                for k in j.idx_v..j.idx_v + j.nv() {
                    d[k] += j.armature;
                }
            }
        }
    }
    d
}

/// A random armature on every joint but the free-flyer.
fn with_armature(model: &Model, r: &mut impl Rng) -> Model {
    let mut m = model.clone();
    for j in &mut m.joints {
        if j.kind != JointKind::FreeFlyer {
            j.armature = r.random_range(0.01..0.5);
        }
    }
    m
}

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) {
    let scale = a.amax().max(b.amax()).max(1.0);
    let err = (a - b).amax();
    assert!(
        err <= 1e-12 * scale,
        "{what}: error {err:e} (scale {scale:e})\n{a}\n{b}"
    );
}

fn close_v(a: &DVector<f64>, b: &DVector<f64>, what: &str) {
    close(
        &DMatrix::from_column_slice(a.len(), 1, a.as_slice()),
        &DMatrix::from_column_slice(b.len(), 1, b.as_slice()),
        what,
    );
}

fn models() -> Vec<(String, Model)> {
    let mut out = Vec::new();
    for seed in 0..6u64 {
        let mut r = rng(seed);
        let dof = 1 + (seed as usize % 6);
        let spec = if seed % 2 == 0 {
            RandomRobotSpec::chain(dof)
        } else {
            RandomRobotSpec::tree(dof + 1)
        };
        out.push((format!("random {seed}"), random_model(&mut r, &spec)));
        let spec = RandomRobotSpec::tree(3);
        out.push((
            format!("floating {seed}"),
            random_floating_model(&mut r, &spec),
        ));
    }
    let gripper = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/gripper_arm.urdf"
    );
    let m = Model::from_urdf_file(gripper).unwrap();
    assert!(m.mimic_joints().count() >= 2);
    out.push(("gripper (mimic)".into(), m));
    let m = Model::from_urdf_file_with_base(gripper, symdyn_model::Base::Floating).unwrap();
    out.push(("floating gripper (mimic)".into(), m));
    // Every kind of joint must be among them.
    let kinds: Vec<JointKind> = out
        .iter()
        .flat_map(|(_, m)| m.joints.iter().map(|j| j.kind))
        .collect();
    for k in [
        JointKind::Revolute,
        JointKind::Continuous,
        JointKind::Prismatic,
        JointKind::FreeFlyer,
    ] {
        assert!(kinds.contains(&k), "{k:?}");
    }
    out
}

#[test]
fn armature_adds_its_diagonal_to_m_and_a_qdd_to_id() {
    let mut r = rng(77);
    for (label, plain) in models() {
        let model = with_armature(&plain, &mut r);
        let a = expected_diagonal(&model);
        assert!(a.iter().any(|&x| x > 0.0), "{label}");
        assert_eq!(model.armature_diagonal(), a.as_slice().to_vec(), "{label}");
        for _ in 0..5 {
            let q = random_configuration(&mut r, &model, 2.0);
            let nv = model.nv();
            let v: Vec<f64> = (0..nv).map(|_| r.random_range(-2.0..2.0)).collect();
            let acc: Vec<f64> = (0..nv).map(|_| r.random_range(-3.0..3.0)).collect();
            let zero = vec![0.0; nv];

            let (m0, m) = (mass(&plain, &q), mass(&model, &q));
            close(
                &m,
                &(&m0 + DMatrix::from_diagonal(&a)),
                &format!("{label}: M"),
            );

            let (t0, t) = (id(&plain, &q, &v, &acc), id(&model, &q, &v, &acc));
            let aqdd = a.component_mul(&DVector::from_column_slice(&acc));
            close_v(&t, &(&t0 + aqdd), &format!("{label}: ID"));
            // τ = M q̈ + b with b = ID(q, q̇, 0).
            let b = id(&model, &q, &v, &zero);
            let mq = &m * DVector::from_column_slice(&acc) + &b;
            close_v(&t, &mq, &format!("{label}: ID = M q̈ + b"));

            // Gravity and bias forces do not change, to the bit.
            assert_eq!(
                id(&model, &q, &zero, &zero),
                id(&plain, &q, &zero, &zero),
                "{label}: g"
            );
            assert_eq!(b, id(&plain, &q, &v, &zero), "{label}: bias");

            // p = M q̇ and T = ½ q̇ᵀ M q̇.
            let x = Placements::<f64, Heap>::new(&model, &q);
            let mut p = vec![0.0; nv];
            generalized_momentum::<f64, Heap>(&model, &x.local, inertias(&model), &v, &mut p);
            let vd = DVector::from_column_slice(&v);
            close_v(&DVector::from_vec(p), &(&m * &vd), &format!("{label}: p"));
            let vel = velocities::<f64, Heap>(&model, &x.local, &v);
            let ke = energy::kinetic_energy::<f64, Heap>(&model, &vel.v, &v, inertias(&model));
            let want = 0.5 * vd.dot(&(&m * &vd));
            assert!(
                (ke - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{label}: T {ke} vs {want}"
            );

            // FD(ID(q̈)) = q̈ through the sparse solve of M(a).
            let mut parent = vec![None; nv];
            dof_parents(&model, &mut parent);
            let mut h: Vec<f64> = (0..nv * nv).map(|k| m[(k / nv, k % nv)]).collect();
            let mut rhs: Vec<f64> = (&t - &b).iter().copied().collect();
            solve_mass_matrix::<f64, Heap>(&parent, &mut h, &mut rhs, |_, d| d.abs() < 1e-300)
                .unwrap();
            let cond = m.clone().symmetric_eigenvalues();
            let kappa = cond.amax() / cond.iter().fold(f64::INFINITY, |a, &b| a.min(b.abs()));
            let err = (DVector::from_vec(rhs) - DVector::from_column_slice(&acc)).amax();
            assert!(
                err <= 1e-13 * kappa * 3.0,
                "{label}: FD(ID) error {err:e}, κ {kappa:e}"
            );
        }
    }
}

/// The RSS 2018 recursions: their `τ` and `M` take the armature, `∂τ/∂q` and
/// `∂τ/∂q̇` do not change.
#[test]
fn derivatives_by_q_and_qd_do_not_change() {
    let mut r = rng(5);
    for (label, plain) in models() {
        let model = with_armature(&plain, &mut r);
        let q = random_configuration(&mut r, &model, 2.0);
        let nv = model.nv();
        let v: Vec<f64> = (0..nv).map(|_| r.random_range(-2.0..2.0)).collect();
        let acc: Vec<f64> = (0..nv).map(|_| r.random_range(-3.0..3.0)).collect();
        let run = |m: &Model| {
            let x = Placements::<f64, Heap>::new(m, &q);
            let (mut dq, mut dv) = (vec![0.0; nv * nv], vec![0.0; nv * nv]);
            let (mut tau, mut mm) = (vec![0.0; nv], vec![0.0; nv * nv]);
            rnea_derivatives::<f64, Heap>(
                m,
                &x.local,
                |i| BodyInertia::of(m, i),
                &v,
                &acc,
                &G,
                Formulation::ROOT,
                Outputs {
                    dtau_dq: &mut dq,
                    dtau_dqd: &mut dv,
                    tau: Some(&mut tau),
                    mass_matrix: Some(&mut mm),
                },
            );
            (
                dq,
                dv,
                DVector::from_vec(tau),
                DMatrix::from_row_slice(nv, nv, &mm),
            )
        };
        let (dq0, dv0, _, _) = run(&plain);
        let (dq, dv, tau, mm) = run(&model);
        assert_eq!(dq, dq0, "{label}: ∂τ/∂q");
        assert_eq!(dv, dv0, "{label}: ∂τ/∂q̇");
        close_v(&tau, &id(&model, &q, &v, &acc), &format!("{label}: τ"));
        close(&mm, &mass(&model, &q), &format!("{label}: M"));
    }
}

/// A mimic joint's armature acts on its source as `multiplier² · armature`:
/// the reduced mass matrix is `Sᵀ M_full S` of the model whose mimic joints
/// have coordinates (and the same armature) of their own.
#[test]
fn mimic_armature_is_reflected_through_the_constraint() {
    let mut r = rng(9);
    let gripper = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/gripper_arm.urdf"
    );
    let model = with_armature(&Model::from_urdf_file(gripper).unwrap(), &mut r);
    let full = model.without_mimics();
    let (s, b) = model.mimic_map();
    let s = DMatrix::from_fn(s.len(), model.nv(), |i, j| s[i][j]);
    for _ in 0..5 {
        let q = random_configuration(&mut r, &model, 1.5);
        let qf = &s * DVector::from_column_slice(&q) + DVector::from_vec(b.clone());
        let mf = mass(&full, qf.as_slice());
        close(
            &mass(&model, &q),
            &(s.transpose() * mf * &s),
            "M_r = Sᵀ M S",
        );
    }
}
