//! The bundled floating-base robots: the compiled quadruped module
//! (`symdyn_generated::quadruped`, Unitree A1 on a free-flyer) and the
//! humanoid (Unitree H2, lowered and interpreted: it is not compiled into the
//! test suite) against the generic floating-base reference, the Jacobians
//! against finite differences of the generated FK through `integrate`, and
//! the invariances of a floating base.
//!
//! Tolerances: generated and generic are the same quantities by different
//! algorithms (1e-10 relative, rounding is 1e-14); finite differences with
//! central step h = 1e-6 have truncation h²/6 · |x⃛| < 1e-11 (|x⃛| ≲ 10 for
//! links under 1 m) and rounding 1e-16/h = 1e-10, so 1e-8.

// Index loops mirror the formulas (J[r][c], M[i][j]).
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use symdyn_codegen::{Options, lower};
use symdyn_generated::quadruped;
use symdyn_runtime::free_flyer::integrate;
use symdyn_runtime::testing::{random_configuration, rng};
use symdyn_runtime::{Base, Model, floating, so3};

const NQ: usize = quadruped::NQ;
const NV: usize = quadruped::NV;
const FEET: [&str; 4] = ["FR_foot", "FL_foot", "RR_foot", "RL_foot"];

fn model(name: &str) -> Model {
    let (file, text) = symdyn_generated::bundled_urdf(name)
        .map(|(f, t)| (f.to_string(), t.to_string()))
        .unwrap_or_else(|| {
            let path = format!(
                "{}/generated/robots/{name}.urdf",
                env!("CARGO_MANIFEST_DIR")
            );
            (path.clone(), std::fs::read_to_string(&path).unwrap())
        });
    Model::from_urdf_str_with_base(&text, &file, Base::Floating).unwrap()
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn flat<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    (0..R)
        .flat_map(|r| (0..C).map(move |c| m[(r, c)]))
        .collect()
}

fn state(r: &mut ChaCha8Rng, m: &Model) -> ([f64; NQ], [f64; NV], [f64; NV]) {
    let q: [f64; NQ] = random_configuration(r, m, 1.5).try_into().unwrap();
    let v = std::array::from_fn(|_| r.random_range(-2.0..2.0));
    let a = std::array::from_fn(|_| r.random_range(-5.0..5.0));
    (q, v, a)
}

#[test]
fn the_quadruped_is_the_published_a1_on_a_free_flyer() {
    let m = model("quadruped");
    assert_eq!((m.nq(), m.nv(), NQ, NV), (19, 18, 19, 18));
    assert!((m.total_mass() - 13.741).abs() < 1e-12);
    assert_eq!(quadruped::TOTAL_MASS, m.total_mass());
    assert_eq!(quadruped::JOINTS, 12);
    assert_eq!(quadruped::TIP_LINKS, FEET);
}

#[test]
fn generated_quadruped_matches_the_generic_reference() {
    let m = model("quadruped");
    let g = Vector3::from(quadruped::GRAVITY);
    let mut r = rng(31);
    for _ in 0..20 {
        let (q, v, a) = state(&mut r, &m);
        let (qv, vv, av) = (SVector::from(q), SVector::from(v), SVector::from(a));
        let mass = floating::crba::<NQ, NV>(&m, &qv);
        let tau = floating::rnea(&m, &g, &qv, &vv, &av);
        let checks: Vec<(&str, Vec<f64>, Vec<f64>)> = vec![
            (
                "mass_matrix",
                quadruped::mass_matrix(&q).concat(),
                flat(&mass),
            ),
            (
                "gravity",
                quadruped::gravity(&q).to_vec(),
                floating::generalized_gravity::<NQ, NV>(&m, &g, &qv)
                    .as_slice()
                    .to_vec(),
            ),
            (
                "inverse_dynamics",
                quadruped::inverse_dynamics(&q, &v, &a).to_vec(),
                tau.as_slice().to_vec(),
            ),
            (
                "forward_dynamics(ID)",
                quadruped::forward_dynamics(&q, &v, &tau.into()).to_vec(),
                a.to_vec(),
            ),
            (
                "kinetic_energy",
                vec![quadruped::kinetic_energy(&q, &v)],
                vec![0.5 * vv.dot(&(mass * vv))],
            ),
            (
                "potential_energy",
                vec![quadruped::potential_energy(&q)],
                vec![floating::potential_energy::<NQ, NV>(&m, &g, &qv)],
            ),
            (
                "centroidal_momentum_matrix",
                quadruped::centroidal_momentum_matrix(&q).concat(),
                flat(&floating::centroidal_momentum_matrix::<NQ, NV>(&m, &qv)),
            ),
        ];
        for (name, got, want) in checks {
            assert!(rel(&got, &want) < 1e-10, "{name}: {:e}", rel(&got, &want));
        }
        let ag = quadruped::centroidal_momentum_matrix(&q);
        let h: Vec<f64> = (0..6)
            .map(|i| (0..NV).map(|j| ag[i][j] * v[j]).sum())
            .collect();
        let want = floating::centroidal_momentum(&m, &qv, &vv);
        assert!(
            rel(&h, want.as_slice()) < 1e-10,
            "A_G v vs body-by-body momentum"
        );
        let fks = [
            quadruped::fk_fr_foot(&q),
            quadruped::fk_fl_foot(&q),
            quadruped::fk_rr_foot(&q),
            quadruped::fk_rl_foot(&q),
        ];
        let jacs = [
            quadruped::jacobian_fr_foot(&q),
            quadruped::jacobian_fl_foot(&q),
            quadruped::jacobian_rr_foot(&q),
            quadruped::jacobian_rl_foot(&q),
        ];
        for (k, foot) in FEET.iter().enumerate() {
            let (pose, jac) = floating::fk_jacobian::<NQ, NV>(&m, m.link(foot).unwrap(), &qv);
            assert!(
                rel(&fks[k].concat(), &pose.to_homogeneous().concat()) < 1e-12,
                "fk {foot}"
            );
            assert!(
                rel(&jacs[k].concat(), &flat(&jac)) < 1e-12,
                "jacobian {foot}"
            );
        }
    }
}

#[test]
fn generated_feet_jacobians_are_derivatives_of_generated_fk_through_integrate() {
    let m = model("quadruped");
    let mut r = rng(32);
    let fk = |q: &SVector<f64, NQ>| {
        let q: [f64; NQ] = (*q).into();
        [
            quadruped::fk_fr_foot(&q),
            quadruped::fk_fl_foot(&q),
            quadruped::fk_rr_foot(&q),
            quadruped::fk_rl_foot(&q),
        ]
    };
    for _ in 0..10 {
        let (q, _, _) = state(&mut r, &m);
        let jacs = [
            quadruped::jacobian_fr_foot(&q),
            quadruped::jacobian_fl_foot(&q),
            quadruped::jacobian_rr_foot(&q),
            quadruped::jacobian_rl_foot(&q),
        ];
        let qv = SVector::from(q);
        let h = 1e-6;
        for c in 0..NV {
            let e = SVector::<f64, NV>::from_fn(|i, _| if i == c { h } else { 0.0 });
            let (plus, minus) = (
                fk(&integrate(&qv, &e, 1.0)),
                fk(&integrate(&qv, &(-e), 1.0)),
            );
            for f in 0..4 {
                let p = symdyn_runtime::RigidTransform::from_homogeneous(&plus[f]);
                let mi = symdyn_runtime::RigidTransform::from_homogeneous(&minus[f]);
                let lin = (p.translation - mi.translation) / (2.0 * h);
                let ang = so3::log(&(p.rotation * mi.rotation.transpose())) / (2.0 * h);
                for i in 0..3 {
                    assert!(
                        (jacs[f][i][c] - lin[i]).abs() < 1e-8,
                        "{} column {c} linear",
                        FEET[f]
                    );
                    assert!(
                        (jacs[f][3 + i][c] - ang[i]).abs() < 1e-8,
                        "{} column {c} angular",
                        FEET[f]
                    );
                }
            }
        }
    }
}

/// M depends on the joints only (base-frame velocities); g does not change
/// when the base moves horizontally (or vertically) in a uniform field, and
/// its joint part is that of the fixed-base robot under gravity seen in the
/// base frame.
#[test]
fn base_motion_invariances_of_the_generated_quadruped() {
    let m = model("quadruped");
    let mut r = rng(33);
    for _ in 0..20 {
        let (q, _, _) = state(&mut r, &m);
        let mut moved = q;
        moved[0] += r.random_range(-10.0..10.0);
        moved[1] += r.random_range(-10.0..10.0);
        assert!(
            rel(
                &quadruped::mass_matrix(&q).concat(),
                &quadruped::mass_matrix(&moved).concat()
            ) < 1e-14
        );
        assert!(rel(&quadruped::gravity(&q), &quadruped::gravity(&moved)) < 1e-13);
        let mut turned = q;
        let other = random_configuration(&mut r, &m, 1.0);
        turned[3..7].copy_from_slice(&other[3..7]);
        assert!(
            rel(
                &quadruped::mass_matrix(&q).concat(),
                &quadruped::mass_matrix(&turned).concat()
            ) < 1e-13
        );
        let up = {
            let mut u = q;
            u[2] += 1.0;
            u
        };
        let du = quadruped::potential_energy(&up) - quadruped::potential_energy(&q);
        assert!((du - quadruped::TOTAL_MASS * 9.81).abs() < 1e-10);
    }
}

/// The humanoid (31 joints + free-flyer, NV = 37), lowered with the
/// floating base and interpreted, against the generic reference.
#[test]
fn floating_humanoid_expressions_match_the_generic_reference() {
    const HQ: usize = 38;
    const HV: usize = 37;
    let path = format!(
        "{}/generated/robots/humanoid.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let m = Model::from_urdf_file_with_base(&path, Base::Floating).unwrap();
    assert_eq!((m.nq(), m.nv()), (HQ, HV));
    let opts = Options {
        tips: vec!["all".into()],
        ..Options::default()
    };
    let lowered = lower(&m, &opts).unwrap();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut r = rng(34);
    for _ in 0..3 {
        let q = SVector::<f64, HQ>::from_column_slice(&random_configuration(&mut r, &m, 1.0));
        let v = SVector::<f64, HV>::from_fn(|_, _| r.random_range(-2.0..2.0));
        let a = SVector::<f64, HV>::from_fn(|_, _| r.random_range(-5.0..5.0));
        let eval = |name: &str, args: &[&[f64]]| lowered.eval(name, args).unwrap();
        let tau = floating::rnea(&m, &g, &q, &v, &a);
        let checks: Vec<(&str, Vec<f64>, Vec<f64>)> = vec![
            (
                "mass_matrix",
                eval("mass_matrix", &[q.as_slice()]),
                flat(&floating::crba::<HQ, HV>(&m, &q)),
            ),
            (
                "inverse_dynamics",
                eval(
                    "inverse_dynamics",
                    &[q.as_slice(), v.as_slice(), a.as_slice()],
                ),
                tau.as_slice().to_vec(),
            ),
            (
                "forward_dynamics(ID)",
                eval(
                    "forward_dynamics",
                    &[q.as_slice(), v.as_slice(), tau.as_slice()],
                ),
                a.as_slice().to_vec(),
            ),
            (
                "centroidal_momentum_matrix",
                eval("centroidal_momentum_matrix", &[q.as_slice()]),
                flat(&floating::centroidal_momentum_matrix::<HQ, HV>(&m, &q)),
            ),
        ];
        for (name, got, want) in checks {
            assert!(rel(&got, &want) < 1e-10, "{name}: {:e}", rel(&got, &want));
        }
        for (t, tip) in lowered.tips.iter().enumerate() {
            let name = format!("jacobian_{}", symdyn_codegen::sanitize_ident(&tip.link));
            let (_, jac) = floating::fk_jacobian::<HQ, HV>(&m, tip, &q);
            assert!(
                rel(&eval(&name, &[q.as_slice()]), &flat(&jac)) < 1e-12,
                "{name} ({t})"
            );
        }
    }
}

/// The README's whole-body example, verbatim: feet Jacobians plus M and g
/// give the stance's contact forces and joint torques. Checked: the feet
/// carry the robot's weight, and the torques hold it (ID at rest with the
/// contact forces added is zero on the base and τ on the joints).
#[test]
fn readme_whole_body_example() {
    use symdyn_generated::quadruped as a1;
    use symdyn_runtime::nalgebra::{SMatrix, SVector};

    let mut q = [0.0; a1::NQ];
    q[2] = 0.3; // trunk 0.3 m above the world origin
    q[6] = 1.0; // orientation [qx qy qz qw] = identity
    for leg in 0..4 {
        q[8 + 3 * leg] = 0.8; // thigh
        q[9 + 3 * leg] = -1.6; // calf
    }
    let m = SMatrix::<f64, { a1::NV }, { a1::NV }>::from_fn(|i, j| a1::mass_matrix(&q)[i][j]);
    let g = SVector::<f64, { a1::NV }>::from(a1::gravity(&q));
    // The feet's linear rows, world axes: 12 × NV.
    let feet = [
        a1::jacobian_fr_foot(&q),
        a1::jacobian_fl_foot(&q),
        a1::jacobian_rr_foot(&q),
        a1::jacobian_rl_foot(&q),
    ];
    let jc = SMatrix::<f64, 12, { a1::NV }>::from_fn(|r, c| feet[r / 3][r % 3][c]);
    // Standing still: g = Sᵀ τ + J_cᵀ f, the base unactuated. Its 6 rows give
    // the contact forces (least norm), the joint rows the torques.
    let jb = jc.fixed_columns::<6>(0).transpose(); // 6 × 12
    let f = jb.pseudo_inverse(1e-12).unwrap() * g.fixed_rows::<6>(0);
    let tau = g - jc.transpose() * f; // τ[0..6] ≈ 0: the base needs no push
    let weight = a1::TOTAL_MASS * 9.81;
    assert!((f[2] + f[5] + f[8] + f[11] - weight).abs() < 1e-9 * weight);
    assert!(tau.fixed_rows::<6>(0).norm() < 1e-9 * weight);
    // The same stance through the dynamics: M v̇ + g − J_cᵀ f − τ = 0 at v̇ = 0.
    let zero = [0.0; a1::NV];
    let id = SVector::<f64, { a1::NV }>::from(a1::inverse_dynamics(&q, &zero, &zero));
    assert!((id - jc.transpose() * f - tau).norm() < 1e-9 * weight);
    assert!(m.cholesky().is_some());
}

/// The compiled quadruped's derivatives (its module is generated with
/// `derivatives(true)`): `∂τ/∂q`, `∂τ/∂v` against the generic recursions
/// (`floating_rnea_derivatives`, exact to rounding: 1e-9), `∂g/∂q` the
/// same at rest, `∂v̇/∂x = −M⁻¹ ∂τ/∂x` at `v̇ = FD` and `∂v̇/∂τ · M = 1`, `J̇ v`
/// against central differences of the compiled Jacobian along `integrate(q,
/// t v)` (h = 1e-6: truncation and rounding below 1e-9 of the scale here, the
/// bound 1e-6 of it). The interpreted expressions are checked against finite
/// differences of every function in tests/floating_derivatives.rs; this is
/// the emitted code.
#[test]
fn compiled_quadruped_derivatives_match_the_generic_recursions() {
    use symdyn_runtime::rnea_derivatives::floating_rnea_derivatives;
    let m = model("quadruped");
    let g = Vector3::from(quadruped::GRAVITY);
    let mut r = rng(33);
    let rows = |x: &[[f64; NV]; NV]| x.concat();
    let generic_rows = |x: &SMatrix<f64, NV, NV>| flat(x);
    for _ in 0..4 {
        let (q, v, a) = state(&mut r, &m);
        let tau: [f64; NV] = std::array::from_fn(|_| r.random_range(-10.0..10.0));
        let (qv, vv, av) = (SVector::from(q), SVector::from(v), SVector::from(a));
        let want = floating_rnea_derivatives(&m, &g, &qv, &vv, &av);
        let (dq, dv) = quadruped::inverse_dynamics_derivatives(&q, &v, &a);
        assert!(
            rel(&rows(&dq), &generic_rows(&want.dtau_dq)) < 1e-9,
            "∂τ/∂q"
        );
        assert!(
            rel(&rows(&dv), &generic_rows(&want.dtau_dv)) < 1e-9,
            "∂τ/∂v"
        );
        let zero = SVector::<f64, NV>::zeros();
        let rest = floating_rnea_derivatives(&m, &g, &qv, &zero, &zero);
        let dg = quadruped::gravity_derivatives(&q);
        assert!(
            rel(&rows(&dg), &generic_rows(&rest.dtau_dq)) < 1e-9,
            "∂g/∂q"
        );

        let (fq, fv, minv) = quadruped::forward_dynamics_derivatives(&q, &v, &tau);
        let mm = SMatrix::<f64, NV, NV>::from_row_slice(&quadruped::mass_matrix(&q).concat());
        let mi = SMatrix::<f64, NV, NV>::from_row_slice(&rows(&minv));
        assert!(
            rel(
                flat(&(mi * mm)).as_slice(),
                flat(&SMatrix::<f64, NV, NV>::identity()).as_slice()
            ) < 1e-9,
            "M⁻¹ M"
        );
        let acc = SVector::from(quadruped::forward_dynamics(&q, &v, &tau));
        let at = floating_rnea_derivatives(&m, &g, &qv, &vv, &acc);
        let (want_q, want_v) = (-mi * at.dtau_dq, -mi * at.dtau_dv);
        assert!(rel(&rows(&fq), &flat(&want_q)) < 1e-9, "∂v̇/∂q");
        assert!(rel(&rows(&fv), &flat(&want_v)) < 1e-9, "∂v̇/∂v");

        let h = 1e-6;
        let jac = |t: f64| {
            let qt: [f64; NQ] = integrate(&qv, &vv, t).into();
            quadruped::jacobian_rl_foot(&qt).concat()
        };
        let (jp, jm) = (jac(h), jac(-h));
        let numeric: Vec<f64> = jp
            .iter()
            .zip(&jm)
            .map(|(p, q)| (p - q) / (2.0 * h))
            .collect();
        let jd = quadruped::jacobian_dot_rl_foot(&q, &v);
        assert!(rel(&jd.concat(), &numeric) < 1e-6, "J̇");
        let jdv: Vec<f64> = (0..6)
            .map(|i| (0..NV).map(|c| jd[i][c] * v[c]).sum())
            .collect();
        assert!(
            rel(&quadruped::tip_bias_acceleration_rl_foot(&q, &v), &jdv) < 1e-12,
            "J̇ v"
        );
    }
}
