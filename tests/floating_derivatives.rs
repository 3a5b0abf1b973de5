//! Floating-base derivatives (`Options::derivatives` on a model loaded with
//! `Base::Floating`): every generated derivative against central finite
//! differences of the generated function it differentiates, the
//! configuration moved through `free_flyer::integrate` (the tangent-space
//! convention: column `j` = `d/dε f(integrate(q, ε e_j))`); the generated
//! `∂τ/∂q`, `∂τ/∂v` against the generic RSS 2018 recursions
//! (`rnea_derivatives::floating_rnea_derivatives`); `∂v̇/∂τ · M = 1`. On random
//! floating trees (chains and branches of 1..=6 joints: revolute, continuous,
//! prismatic, fixed joints merged, rotated inertia frames) and on the bundled
//! quadruped (Unitree A1), and a gripper arm with mimic joints (against
//! central differences only). The expressions are interpreted
//! (`Lowered::eval`); the compiled quadruped module is checked in
//! tests/floating_robots.rs.
//!
//! Tolerances: a central difference with step `h` errs by about
//! `h²/6 · |f'''| + ε |f| / h`; with `h = 1e-6`, `ε = 2.2e-16` and values and
//! third derivatives of order 1–100 here, both terms stay below ~1e-8 of the
//! scale `max(1, |f|, |f'|)`. The bound, 1e-6 of that scale, leaves two
//! orders of margin and still fails on any wrong term (they are of order
//! one). The gripper arm, whose light fingers make `v̇` large, takes `h = 1e-4`
//! (see its test). Generated and generic derivatives are exact to rounding: 1e-9.

// Index loops mirror the formulas (J[r][c], M[i][j]).
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use symdyn_codegen::{Lowered, Options, lower};
use symdyn_runtime::dispatch_floating;
use symdyn_runtime::free_flyer::integrate;
use symdyn_runtime::rnea_derivatives::floating_rnea_derivatives;
use symdyn_runtime::testing::{RandomRobotSpec, random_configuration, random_urdf, rng};
use symdyn_runtime::{Base, Model};

fn close(got: &[f64], want: &[f64], bound: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = got.iter().chain(want).fold(1.0f64, |m, x| m.max(x.abs()));
    let err = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err <= bound * scale,
        "{what}: differs by {err:e} (scale {scale:e})\n got {got:?}\nwant {want:?}"
    );
}

fn row_major<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    (0..R)
        .flat_map(|r| (0..C).map(move |c| m[(r, c)]))
        .collect()
}

/// Central differences of `f` along the tangent directions of `q`:
/// row-major `[i][j] = d/dε f(integrate(q, ε e_j))`.
fn tangent_fd<const NQ: usize, const NV: usize>(
    f: &dyn Fn(&[f64]) -> Vec<f64>,
    q: &SVector<f64, NQ>,
    h: f64,
) -> Vec<f64> {
    let m = f(q.as_slice()).len();
    let mut out = vec![0.0; m * NV];
    for j in 0..NV {
        let e = SVector::<f64, NV>::from_fn(|k, _| if k == j { 1.0 } else { 0.0 });
        let (p, n) = (integrate(q, &e, h), integrate(q, &e, -h));
        let (fp, fm) = (f(p.as_slice()), f(n.as_slice()));
        for i in 0..m {
            out[i * NV + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    out
}

/// Central differences of `f` with respect to a Euclidean vector `x`.
fn euclid_fd(f: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64], h: f64) -> Vec<f64> {
    let (m, n) = (f(x).len(), x.len());
    let mut out = vec![0.0; m * n];
    for j in 0..n {
        let (mut p, mut q) = (x.to_vec(), x.to_vec());
        p[j] += h;
        q[j] -= h;
        let (fp, fm) = (f(&p), f(&q));
        for i in 0..m {
            out[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    out
}

fn opts() -> Options {
    Options {
        tips: vec!["all".into()],
        derivatives: true,
        ..Options::default()
    }
}

/// The per-tip suffixes of a lowered module: `""` (the first tip) and
/// `_<tip>` for each tip when there are several.
fn suffixes(l: &Lowered) -> Vec<String> {
    let names: Vec<String> = l
        .specs
        .iter()
        .filter(|s| s.name.starts_with("jacobian_dot"))
        .map(|s| s.name.trim_start_matches("jacobian_dot").to_string())
        .collect();
    assert!(names.len() == l.tips.len() + usize::from(l.tips.len() > 1));
    names
}

/// Every check at `samples` random states, central differences with step `h`.
fn check<const NQ: usize, const NV: usize>(
    model: &Model,
    r: &mut ChaCha8Rng,
    samples: usize,
    h: f64,
) {
    let l = lower(model, &opts()).unwrap();
    let ctx = model.source.clone();
    let eval = |name: &str, args: &[&[f64]]| {
        l.eval(name, args)
            .unwrap_or_else(|| panic!("{name} is generated"))
    };
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let n2 = NV * NV;
    for _ in 0..samples {
        let q = SVector::<f64, NQ>::from_column_slice(&random_configuration(r, model, 1.5));
        let v: [f64; NV] = std::array::from_fn(|_| r.random_range(-2.0..2.0));
        let a: [f64; NV] = std::array::from_fn(|_| r.random_range(-5.0..5.0));
        let tau: [f64; NV] = std::array::from_fn(|_| r.random_range(-10.0..10.0));
        let qs = q.as_slice();

        let g = |x: &[f64]| eval("gravity", &[x]);
        close(
            &eval("gravity_derivatives", &[qs]),
            &tangent_fd::<NQ, NV>(&g, &q, h),
            1e-6,
            &format!("{ctx}: ∂g/∂q"),
        );

        let d = eval("inverse_dynamics_derivatives", &[qs, &v, &a]);
        let id_q = |x: &[f64]| eval("inverse_dynamics", &[x, &v, &a]);
        let id_v = |x: &[f64]| eval("inverse_dynamics", &[qs, x, &a]);
        close(
            &d[..n2],
            &tangent_fd::<NQ, NV>(&id_q, &q, h),
            1e-6,
            &format!("{ctx}: ∂τ/∂q"),
        );
        close(
            &d[n2..],
            &euclid_fd(&id_v, &v, h),
            1e-6,
            &format!("{ctx}: ∂τ/∂v"),
        );
        // The base translation columns vanish: moving the whole robot
        // rigidly changes only gravity's direction in the base frame.
        for i in 0..NV {
            for j in 0..3 {
                assert!(
                    d[i * NV + j].abs() < 1e-12,
                    "{ctx}: ∂τ_{i}/∂q_{j} = {}",
                    d[i * NV + j]
                );
            }
        }

        // Against the generic recursions, a separate implementation (which
        // models independent joints only).
        let va = SVector::<f64, NV>::from(v);
        if model.mimic_joints().next().is_none() {
            let aa = SVector::<f64, NV>::from(a);
            let want = floating_rnea_derivatives(model, &gravity, &q, &va, &aa);
            let mut expected = row_major(&want.dtau_dq);
            expected.extend(row_major(&want.dtau_dv));
            close(
                &d,
                &expected,
                1e-9,
                &format!("{ctx}: generated and generic ∂ID"),
            );
            close(
                &eval("mass_matrix", &[qs]),
                &row_major(&want.mass_matrix),
                1e-9,
                &format!("{ctx}: generic M"),
            );
            close(
                &eval("inverse_dynamics", &[qs, &v, &a]),
                want.tau.as_slice(),
                1e-9,
                &format!("{ctx}: generic τ"),
            );
        }

        let d = eval("forward_dynamics_derivatives", &[qs, &v, &tau]);
        let fd_q = |x: &[f64]| eval("forward_dynamics", &[x, &v, &tau]);
        let fd_v = |x: &[f64]| eval("forward_dynamics", &[qs, x, &tau]);
        let fd_t = |x: &[f64]| eval("forward_dynamics", &[qs, &v, x]);
        close(
            &d[..n2],
            &tangent_fd::<NQ, NV>(&fd_q, &q, h),
            1e-6,
            &format!("{ctx}: ∂v̇/∂q"),
        );
        close(
            &d[n2..2 * n2],
            &euclid_fd(&fd_v, &v, h),
            1e-6,
            &format!("{ctx}: ∂v̇/∂v"),
        );
        close(
            &d[2 * n2..],
            &euclid_fd(&fd_t, &tau, h),
            1e-6,
            &format!("{ctx}: ∂v̇/∂τ"),
        );
        // ∂v̇/∂τ = M⁻¹: times M is the identity.
        let m = eval("mass_matrix", &[qs]);
        let minv = &d[2 * n2..];
        let product: Vec<f64> = (0..n2)
            .map(|k| {
                (0..NV)
                    .map(|c| minv[(k / NV) * NV + c] * m[c * NV + k % NV])
                    .sum()
            })
            .collect();
        let identity: Vec<f64> = (0..n2).map(|k| f64::from(k / NV == k % NV)).collect();
        close(&product, &identity, 1e-9, &format!("{ctx}: M⁻¹ M"));

        // J̇ = d/dt J(integrate(q, t v)) at t = 0, and J̇ v.
        for s in suffixes(&l) {
            let jac = |t: f64| eval(&format!("jacobian{s}"), &[integrate(&q, &va, t).as_slice()]);
            let (jp, jm) = (jac(h), jac(-h));
            let want: Vec<f64> = jp
                .iter()
                .zip(&jm)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect();
            let jd = eval(&format!("jacobian_dot{s}"), &[qs, &v]);
            close(&jd, &want, 1e-6, &format!("{ctx}: jacobian_dot{s}"));
            let bias: Vec<f64> = (0..6)
                .map(|r| (0..NV).map(|c| jd[r * NV + c] * v[c]).sum())
                .collect();
            close(
                &eval(&format!("tip_bias_acceleration{s}"), &[qs, &v]),
                &bias,
                1e-12,
                &format!("{ctx}: tip_bias_acceleration{s}"),
            );
        }
    }
}

#[test]
fn floating_derivatives_on_random_trees() {
    let mut r = rng(131);
    for dof in 1..=6 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let urdf = random_urdf(&mut r, &spec);
            let model = Model::from_urdf_str_with_base(&urdf, "<random>", Base::Floating).unwrap();
            dispatch_floating!(dof, check::<NQ, NV>(&model, &mut r, 3, 1e-6));
        }
    }
}

#[test]
fn floating_derivatives_on_the_quadruped() {
    let path = format!(
        "{}/generated/robots/quadruped.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let model = Model::from_urdf_file_with_base(&path, Base::Floating).unwrap();
    check::<19, 18>(&model, &mut rng(132), 2, 1e-6);
}

/// A gripper arm with mimic joints (two fingers on one coordinate, a
/// knuckle linkage) on a floating base: the derivatives against central
/// differences only (the generic recursions take independent joints).
///
/// Step 1e-4: the fingers weigh grams, so `v̇` is large here and the rounding
/// term `ε |v̇| / h` of `∂v̇/∂v` at h = 1e-6 reached 1.9e-5 against a scale of
/// 8 (above the bound; at h = 1e-5 and 1e-4 the generated derivative agrees
/// within it, so the discrepancy was the differences' rounding, not the
/// derivative); at 1e-4 rounding is 100 times smaller and truncation
/// `h²/6 · |f'''|` stays below the bound.
#[test]
fn floating_derivatives_with_mimic_joints() {
    let path = format!("{}/tests/data/gripper_arm.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = Model::from_urdf_file_with_base(&path, Base::Floating).unwrap();
    assert!(model.mimic_joints().next().is_some());
    assert_eq!((model.nq(), model.nv()), (13, 12));
    check::<13, 12>(&model, &mut rng(133), 2, 1e-4);
}
