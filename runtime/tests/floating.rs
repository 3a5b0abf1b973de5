//! The floating-base reference (`symdyn_runtime::floating`,
//! `symdyn_runtime::free_flyer`) on random floating trees (chains and
//! branches, revolute, continuous and prismatic joints, fixed joints merged,
//! rotated inertia frames), against computations that share no code with it:
//!
//! - on a fixed base, the general loops equal the established fixed-base
//!   `rnea`/`crba`/energies;
//! - with the base at rest, the joint rows of the floating RNE and the
//!   joint block of `M` equal the fixed-base robot's under gravity seen in the
//!   base frame;
//! - Newton–Euler for the whole robot: the wrench `τ[0..6]` that the RNE asks
//!   of the base equals the rate of change of the centroidal momentum (summed
//!   body by body, differentiated along a trajectory through `integrate`)
//!   minus gravity;
//! - `RNE(q, v, a) − RNE(q, v, 0) = M a`, `½ vᵀ M v` = kinetic energy summed
//!   over bodies, `g = ∂U/∂q` through `integrate`, `FD(ID) = a`;
//! - `A_G v` = the centroidal momentum summed body by body;
//! - the Jacobians against finite differences of FK through `integrate`;
//! - `integrate`/`difference` inverse to each other, and the group property
//!   of the constant-twist flow;
//! - M does not depend on the base pose at all (base-frame velocities); `g`
//!   not on a horizontal translation.
//!
//! Tolerances: exact identities at 1e-10 relative to the terms' size
//! (rounding is ~1e-14); finite differences with central steps `h` have
//! truncation `O(h²)` times third derivatives of order 1–100 here, derived
//! where used.

// Index loops mirror the formulas (J[r][c], M[i][j]).
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use symdyn_runtime::dispatch_floating;
use symdyn_runtime::floating::{
    self, center_of_mass, centroidal_momentum, centroidal_momentum_matrix, crba, fk_jacobian,
    forward_dynamics, generalized_gravity, kinetic_energy, potential_energy, rnea,
};
use symdyn_runtime::free_flyer::{difference, integrate, quaternion_norm_error, rkmk4_step};
use symdyn_runtime::testing::{
    RandomRobotSpec, random_configuration, random_floating_model, random_model, rng,
};
use symdyn_runtime::{Base, Model, so3};

const STATES: usize = 6;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// Random floating trees: chains and trees of 1..=6 joints, two each.
fn robots(seed: u64) -> Vec<(Model, String)> {
    let mut r = rng(seed);
    let mut out = Vec::new();
    for dof in 1..=6 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            for _ in 0..2 {
                let urdf = symdyn_runtime::testing::random_urdf(&mut r, &spec);
                let m = Model::from_urdf_str_with_base(&urdf, "<random>", Base::Floating).unwrap();
                out.push((m, urdf));
            }
        }
    }
    out
}

fn config<const NQ: usize>(r: &mut ChaCha8Rng, model: &Model) -> SVector<f64, NQ> {
    SVector::from_column_slice(&random_configuration(r, model, 1.5))
}

fn vector<const N: usize>(r: &mut ChaCha8Rng, half: f64) -> SVector<f64, N> {
    SVector::from_fn(|_, _| r.random_range(-half..=half))
}

fn assert_close<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    rel: f64,
    what: &str,
) {
    let scale = 1.0 + a.amax().max(b.amax());
    let err = (a - b).amax();
    assert!(
        err <= rel * scale,
        "{what}: error {err:e} (scale {scale:e})\n{a}\n{b}"
    );
}

#[test]
fn floating_model_structure() {
    let mut r = rng(1);
    let m = random_floating_model(&mut r, &RandomRobotSpec::tree(4));
    assert!(m.is_floating());
    assert_eq!((m.nq(), m.nv(), m.bodies()), (11, 10, 5));
    assert_eq!(m.joints[0].name, "root_joint");
    for j in &m.joints[1..] {
        assert!(j.parent.is_some(), "every URDF joint hangs below the base");
        assert_eq!(j.idx_q, j.idx_v + 1);
    }
    // The root link's mass is body 0's.
    assert!(m.joints[0].inertia.mass > 0.0);
    let fixed = Model::from_urdf_str(
        &symdyn_runtime::testing::random_urdf(&mut rng(2), &RandomRobotSpec::chain(2)),
        "<r>",
    )
    .unwrap();
    assert!(!fixed.is_floating());
    assert_eq!(m.q_min().len(), m.nq());
    let e = symdyn_runtime::GenericRobot::<10>::new(m.clone(), Some("base")).unwrap_err();
    assert!(e.to_string().contains("floating base"), "{e}");
    assert_eq!(m.neutral()[6], 1.0);
}

#[test]
fn a_urdf_joint_called_root_joint_is_refused() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"/>
      <joint name="root_joint" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#;
    let e = Model::from_urdf_str_with_base(urdf, "r.urdf", Base::Floating).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("r.urdf") && text.contains("root_joint") && text.contains("rename"),
        "{text}"
    );
    // A fixed base has no free-flyer and keeps the name.
    assert!(Model::from_urdf_str(urdf, "r.urdf").is_ok());
}

/// On a fixed base the general loops are the established algorithms.
#[test]
fn general_loops_equal_the_fixed_base_algorithms() {
    fn check<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        for _ in 0..STATES {
            let q = vector::<N>(r, 2.0);
            let (v, a) = (vector::<N>(r, 2.0), vector::<N>(r, 2.0));
            assert_close(
                &rnea::<N, N>(model, &g, &q, &v, &a),
                &symdyn_runtime::rnea(model, &g, &q, &v, &a),
                1e-12,
                "rnea",
            );
            assert_close(
                &crba::<N, N>(model, &q),
                &symdyn_runtime::crba(model, &q),
                1e-12,
                "crba",
            );
            let e = kinetic_energy::<N, N>(model, &q, &v)
                - symdyn_runtime::kinetic_energy(model, &q, &v);
            assert!(e.abs() < 1e-12 * (1.0 + v.norm_squared()));
            let u = potential_energy::<N, N>(model, &g, &q)
                - symdyn_runtime::potential_energy(model, &g, &q);
            assert!(u.abs() < 1e-11);
        }
    }
    let mut r = rng(3);
    for dof in 1..=6 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let model = random_model(&mut r, &spec);
            symdyn_runtime::dispatch_dof!(dof, check::<N>(&model, &mut r));
        }
    }
}

/// With the base at rest the joints see the fixed-base robot under gravity
/// expressed in the base frame.
#[test]
fn joint_rows_equal_the_fixed_base_robot_under_rotated_gravity() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, fixed: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        for _ in 0..STATES {
            let q = config::<NQ>(r, model);
            let rot = symdyn_model::quaternion_to_rotation(&[q[3], q[4], q[5], q[6]]);
            let g_base = rot.transpose() * g;
            let mut v = vector::<NV>(r, 2.0);
            let mut a = vector::<NV>(r, 2.0);
            for k in 0..6 {
                v[k] = 0.0;
                a[k] = 0.0;
            }
            let tau = rnea(model, &g, &q, &v, &a);
            let n = NV - 6;
            let qj: Vec<f64> = q.as_slice()[7..].to_vec();
            // Fixed-base model has NQ = NV = n: call the general loops with n.
            let tau_fixed = fixed_rnea(fixed, &g_base, &qj, &v.as_slice()[6..], &a.as_slice()[6..]);
            for k in 0..n {
                let e = (tau[6 + k] - tau_fixed[k]).abs();
                assert!(
                    e < 1e-10 * (1.0 + tau_fixed[k].abs()),
                    "joint {k}: {} vs {}",
                    tau[6 + k],
                    tau_fixed[k]
                );
            }
            let m = crba::<NQ, NV>(model, &q);
            let m_fixed = fixed_crba(fixed, &qj);
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (m[(6 + i, 6 + j)] - m_fixed[i][j]).abs()
                            < 1e-12 * (1.0 + m_fixed[i][j].abs())
                    );
                }
            }
        }
    }
    fn fixed_rnea(m: &Model, g: &Vector3<f64>, q: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
        fn f<const N: usize>(
            m: &Model,
            g: &Vector3<f64>,
            q: &[f64],
            v: &[f64],
            a: &[f64],
        ) -> Vec<f64> {
            let (q, v, a) = (
                SVector::<f64, N>::from_column_slice(q),
                SVector::<f64, N>::from_column_slice(v),
                SVector::<f64, N>::from_column_slice(a),
            );
            symdyn_runtime::rnea(m, g, &q, &v, &a).as_slice().to_vec()
        }
        symdyn_runtime::dispatch_dof!(q.len(), f::<N>(m, g, q, v, a))
    }
    fn fixed_crba(m: &Model, q: &[f64]) -> Vec<Vec<f64>> {
        fn f<const N: usize>(m: &Model, q: &[f64]) -> Vec<Vec<f64>> {
            let mm = symdyn_runtime::crba(m, &SVector::<f64, N>::from_column_slice(q));
            (0..N)
                .map(|i| (0..N).map(|j| mm[(i, j)]).collect())
                .collect()
        }
        symdyn_runtime::dispatch_dof!(q.len(), f::<N>(m, q))
    }
    let mut r = rng(4);
    for (model, urdf) in robots(5) {
        let fixed = Model::from_urdf_str(&urdf, "<random>").unwrap();
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &fixed, &mut r));
    }
}

/// The world-frame wrench on the base (`R τ_lin`, and its moment about the
/// CoM) plus gravity is the rate of change of the centroidal momentum.
#[test]
fn base_wrench_is_the_rate_of_centroidal_momentum() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        let mass = model.total_mass();
        for _ in 0..STATES {
            let q = config::<NQ>(r, model);
            let (v, a) = (vector::<NV>(r, 1.5), vector::<NV>(r, 1.5));
            let tau = rnea(model, &g, &q, &v, &a);
            // Along q(t) = q ⊕ (v t + a t²/2) the velocity is v + a t up to
            // even O(t²) terms, which cancel in the central difference.
            let h_at = |t: f64| {
                let qt = integrate(&q, &(v * t + a * (0.5 * t * t)), 1.0);
                centroidal_momentum(model, &qt, &(v + a * t))
            };
            let step = 1e-4;
            let rate = (h_at(step) - h_at(-step)) / (2.0 * step);
            let rot = symdyn_model::quaternion_to_rotation(&[q[3], q[4], q[5], q[6]]);
            let force = rot * Vector3::new(tau[0], tau[1], tau[2]);
            let moment = rot * Vector3::new(tau[3], tau[4], tau[5]);
            let lever = Vector3::new(q[0], q[1], q[2]) - center_of_mass::<NQ, NV>(model, &q);
            let lin = force + g * mass;
            let ang = moment + lever.cross(&force);
            let expect = SVector::<f64, 6>::from([lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]);
            // Truncation h² |h⃛|/6 with |h⃛| ≲ 1e3 here: ~2e-6 absolute.
            assert_close(&rate, &expect, 1e-6, "ḣ_G vs base wrench");
        }
    }
    let mut r = rng(6);
    for (model, _) in robots(7) {
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &mut r));
    }
}

#[test]
fn lagrangian_identities_hold() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        for _ in 0..STATES {
            let q = config::<NQ>(r, model);
            let (v, a) = (vector::<NV>(r, 2.0), vector::<NV>(r, 2.0));
            let m = crba::<NQ, NV>(model, &q);
            assert_close(&m, &m.transpose(), 1e-14, "M symmetric");
            let ma = rnea(model, &g, &q, &v, &a) - rnea(model, &g, &q, &v, &SVector::zeros());
            assert_close(&ma, &(m * a), 1e-10, "RNE(a) - RNE(0) = M a");
            let t = kinetic_energy(model, &q, &v);
            assert!((t - 0.5 * v.dot(&(m * v))).abs() < 1e-10 * (1.0 + t));
            // g_k = d/dε U(q ⊕ ε e_k), central step 1e-5: error ~1e-10·|U'''|.
            let grav = generalized_gravity::<NQ, NV>(model, &g, &q);
            let fd = SVector::<f64, NV>::from_fn(|k, _| {
                let e = SVector::<f64, NV>::from_fn(|i, _| if i == k { 1e-5 } else { 0.0 });
                (potential_energy::<NQ, NV>(model, &g, &integrate(&q, &e, 1.0))
                    - potential_energy::<NQ, NV>(model, &g, &integrate(&q, &(-e), 1.0)))
                    / 2e-5
            });
            assert_close(&grav, &fd, 1e-7, "g = ∂U/∂q through integrate");
            let tau = rnea(model, &g, &q, &v, &a);
            let back = forward_dynamics(model, &g, &q, &v, &tau).unwrap();
            assert_close(&back, &a, 1e-9, "FD(ID) = a");
            // The centroidal momentum matrix against the body-by-body sum.
            let ag = centroidal_momentum_matrix(model, &q);
            assert_close(
                &(ag * v),
                &centroidal_momentum(model, &q, &v),
                1e-12,
                "A_G v",
            );
            // The linear rows of A_G are the total mass times the CoM velocity.
            let lin = (ag * v).fixed_rows::<3>(0).into_owned();
            let step = 1e-6;
            let com_rate = (center_of_mass::<NQ, NV>(model, &integrate(&q, &v, step))
                - center_of_mass::<NQ, NV>(model, &integrate(&q, &v, -step)))
                / (2.0 * step);
            assert_close(&lin, &(com_rate * model.total_mass()), 1e-7, "m ċ");
        }
    }
    let mut r = rng(8);
    for (model, _) in robots(9) {
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &mut r));
    }
}

#[test]
fn jacobians_are_derivatives_of_fk_through_integrate() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        for _ in 0..STATES {
            let q = config::<NQ>(r, model);
            for link in &model.links {
                let (_, jac) = fk_jacobian::<NQ, NV>(model, link, &q);
                let h = 1e-6;
                for k in 0..NV {
                    let e = SVector::<f64, NV>::from_fn(|i, _| if i == k { h } else { 0.0 });
                    let plus = floating::fk::<NQ, NV>(model, link, &integrate(&q, &e, 1.0));
                    let minus = floating::fk::<NQ, NV>(model, link, &integrate(&q, &(-e), 1.0));
                    let lin = (plus.translation - minus.translation) / (2.0 * h);
                    let ang = so3::log(&(plus.rotation * minus.rotation.transpose())) / (2.0 * h);
                    // Truncation h²/6 · |x⃛| with |x⃛| ≲ 10: below 1e-10, rounding 1e-16/h = 1e-10.
                    for i in 0..3 {
                        assert!(
                            (jac[(i, k)] - lin[i]).abs() < 1e-8,
                            "{} col {k} lin",
                            link.link
                        );
                        assert!(
                            (jac[(3 + i, k)] - ang[i]).abs() < 1e-8,
                            "{} col {k} ang",
                            link.link
                        );
                    }
                }
            }
        }
    }
    let mut r = rng(10);
    for (model, _) in robots(11).into_iter().step_by(2) {
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &mut r));
    }
}

#[test]
fn mass_matrix_ignores_the_base_pose_and_gravity_a_horizontal_move() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        for _ in 0..STATES {
            let q = config::<NQ>(r, model);
            let mut other = config::<NQ>(r, model);
            for k in 7..NQ {
                other[k] = q[k];
            }
            assert_close(
                &crba::<NQ, NV>(model, &q),
                &crba::<NQ, NV>(model, &other),
                1e-12,
                "M(base pose)",
            );
            let mut moved = q;
            moved[0] += r.random_range(-5.0..5.0);
            moved[1] += r.random_range(-5.0..5.0);
            assert_close(
                &generalized_gravity::<NQ, NV>(model, &g, &q),
                &generalized_gravity::<NQ, NV>(model, &g, &moved),
                1e-12,
                "g(x, y)",
            );
            // A vertical move changes U but not g either (uniform field).
            let (mut up, mut u0) = (q, potential_energy::<NQ, NV>(model, &g, &q));
            up[2] += 1.0;
            u0 += model.total_mass() * 9.81;
            assert!(
                (potential_energy::<NQ, NV>(model, &g, &up) - u0).abs() < 1e-9 * (1.0 + u0.abs())
            );
        }
    }
    let mut r = rng(12);
    for (model, _) in robots(13).into_iter().step_by(3) {
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &mut r));
    }
}

#[test]
fn integrate_and_difference_are_inverse_on_the_manifold() {
    let mut r = rng(14);
    let model = random_floating_model(&mut r, &RandomRobotSpec::chain(3));
    for _ in 0..50 {
        let q = config::<10>(&mut r, &model);
        let v = vector::<9>(&mut r, 2.0);
        let dt = r.random_range(0.0..1.0);
        let q1 = integrate(&q, &v, dt);
        assert!(quaternion_norm_error(&q1).abs() < 1e-14);
        assert_close(
            &difference(&q, &q1),
            &(v * dt),
            1e-12,
            "difference(q, q ⊕ v dt)",
        );
        // The constant-twist flow is a one-parameter group.
        let half = integrate(&integrate(&q, &v, 0.5 * dt), &v, 0.5 * dt);
        assert_close(&half, &q1, 1e-13, "two half steps");
        // The base moves with body velocity v: the world velocity of the base
        // origin is R v_lin.
        let rot = symdyn_model::quaternion_to_rotation(&[q[3], q[4], q[5], q[6]]);
        let h = 1e-6;
        let (p, m) = (integrate(&q, &v, h), integrate(&q, &v, -h));
        let rate = Vector3::new(p[0] - m[0], p[1] - m[1], p[2] - m[2]) / (2.0 * h);
        assert!((rate - rot * Vector3::new(v[0], v[1], v[2])).norm() < 1e-8);
        // Tiny twists take the series branches; they must agree with the others.
        let tiny = v * 1e-6;
        assert_close(
            &difference(&q, &integrate(&q, &tiny, 1.0)),
            &tiny,
            1e-12,
            "tiny",
        );
    }
    let q = config::<10>(&mut r, &model);
    assert_eq!(integrate(&q, &SVector::<f64, 9>::zeros(), 1.0), q);
}

/// A free-flying robot with no torques keeps its angular momentum about the
/// CoM and gains exactly m g t of linear momentum, and its energy: FD
/// integrated by RKMK4 on the manifold. Errors are the method's, O(dt⁴):
/// with dt = 1e-3 and |v| ~ 1 far below the tolerances.
#[test]
fn free_flight_conserves_momentum() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        let mut q = config::<NQ>(r, model);
        let mut v = vector::<NV>(r, 1.0);
        let zero = SVector::<f64, NV>::zeros();
        let h0 = centroidal_momentum(model, &q, &v);
        let e0 = kinetic_energy(model, &q, &v) + potential_energy::<NQ, NV>(model, &g, &q);
        let dt = 1e-3;
        let steps = 300;
        let f = |q: &SVector<f64, NQ>, v: &SVector<f64, NV>| {
            forward_dynamics(model, &g, q, v, &zero).unwrap()
        };
        for _ in 0..steps {
            (q, v) = rkmk4_step(&q, &v, dt, f);
        }
        let t = dt * steps as f64;
        let h1 = centroidal_momentum(model, &q, &v);
        let gained = g * (model.total_mass() * t);
        let scale = 1.0 + h0.amax();
        for k in 0..3 {
            assert!(
                (h1[k] - h0[k] - gained[k]).abs() < 1e-6 * scale,
                "linear {k}: {} vs {}",
                h1[k] - h0[k],
                gained[k]
            );
            assert!(
                (h1[3 + k] - h0[3 + k]).abs() < 1e-6 * scale,
                "angular {k}: {} → {}",
                h0[3 + k],
                h1[3 + k]
            );
        }
        let e1 = kinetic_energy(model, &q, &v) + potential_energy::<NQ, NV>(model, &g, &q);
        assert!(
            (e1 - e0).abs() < 1e-6 * (1.0 + e0.abs()),
            "energy {e0} → {e1}"
        );
    }
    let mut r = rng(15);
    for (model, _) in robots(16).into_iter().step_by(4) {
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &mut r));
    }
}

/// RKMK4 is fourth order: halving the step divides the energy error by ~16.
#[test]
fn rkmk4_is_fourth_order() {
    let mut r = rng(17);
    let model = random_floating_model(&mut r, &RandomRobotSpec::tree(3));
    let g = gravity();
    let q0 = config::<10>(&mut r, &model);
    let v0 = vector::<9>(&mut r, 3.0);
    let zero = SVector::<f64, 9>::zeros();
    let energy = |q: &SVector<f64, 10>, v: &SVector<f64, 9>| {
        kinetic_energy(&model, q, v) + potential_energy::<10, 9>(&model, &g, q)
    };
    let e0 = energy(&q0, &v0);
    let error = |dt: f64| {
        let (mut q, mut v) = (q0, v0);
        for _ in 0..(0.4 / dt).round() as usize {
            (q, v) = rkmk4_step(&q, &v, dt, |q, v| {
                forward_dynamics(&model, &g, q, v, &zero).unwrap()
            });
        }
        (energy(&q, &v) - e0).abs()
    };
    let (coarse, fine) = (error(0.02), error(0.01));
    let ratio = coarse / fine;
    assert!(
        ratio > 10.0 && ratio < 25.0,
        "error {coarse:e} → {fine:e}, ratio {ratio}"
    );
}

/// The Coriolis matrix: `C v` is the bias without gravity, `Ṁ − 2C` is
/// skew-symmetric (`Ṁ` by central differences along `q ⊕ v t`, step 1e-6:
/// error ~1e-12·|M⃛|), and on a fixed base it is the Christoffel one.
#[test]
fn coriolis_matrix_identities() {
    fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let g = gravity();
        for _ in 0..STATES {
            let q = config::<NQ>(r, model);
            let v = vector::<NV>(r, 2.0);
            let c = floating::coriolis_matrix(model, &q, &v);
            let bias = floating::nonlinear_effects(model, &g, &q, &v)
                - generalized_gravity::<NQ, NV>(model, &g, &q);
            assert_close(&(c * v), &bias, 1e-10, "C v");
            let h = 1e-6;
            let m_dot = (crba::<NQ, NV>(model, &integrate(&q, &v, h))
                - crba::<NQ, NV>(model, &integrate(&q, &v, -h)))
                / (2.0 * h);
            let n = m_dot - c * 2.0;
            assert_close(&n, &(-n.transpose()), 1e-7, "Ṁ − 2C skew");
        }
    }
    let mut r = rng(18);
    for (model, _) in robots(19).into_iter().step_by(2) {
        dispatch_floating!(model.nv() - 6, check::<NQ, NV>(&model, &mut r));
    }
    fn fixed<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
        for _ in 0..STATES {
            let q = vector::<N>(r, 2.0);
            let v = vector::<N>(r, 2.0);
            assert_close(
                &floating::coriolis_matrix::<N, N>(model, &q, &v),
                &symdyn_runtime::coriolis_matrix(model, &q, &v),
                1e-10,
                "fixed-base C",
            );
        }
    }
    for dof in 1..=5 {
        let model = random_model(&mut r, &RandomRobotSpec::tree(dof));
        symdyn_runtime::dispatch_dof!(dof, fixed::<N>(&model, &mut r));
    }
}
