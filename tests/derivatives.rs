//! Generated derivatives (`Options::derivatives`) against central finite
//! differences of the generated functions they differentiate, on the bundled
//! robots and random trees.
//!
//! Tolerance: a central difference with step `h` errs by about
//! `h²/6 · |f'''| + ε |f| / h`. With `h = 1e-6`, `ε = 2.2e-16` and the
//! functions' values and third derivatives of order 1–100 here, both terms
//! stay below ~1e-8 of the scale `max(1, |f|, |f'|)`; the bound asserted,
//! 1e-6 of that scale, leaves two orders of margin and still fails on any
//! wrong term (they are of order one).

use std::path::Path;

use rand::Rng;
use symdyn::codegen::{Lowered, Options, lower};
use symdyn::runtime::Model;
use symdyn::runtime::testing::{RandomRobotSpec, random_model, rng};

const H: f64 = 1e-6;

fn models() -> Vec<Model> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots");
    let mut out: Vec<Model> = ["planar2r", "ur5e", "panda", "awkward"]
        .iter()
        .map(|n| Model::from_urdf_file(dir.join(format!("{n}.urdf"))).unwrap())
        .collect();
    // Mimic joints (a gripper's two fingers, one coordinate).
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    out.push(Model::from_urdf_file(data.join("gripper_arm.urdf")).unwrap());
    let mut r = rng(91);
    for dof in [1, 3, 5, 7] {
        out.push(random_model(&mut r, &RandomRobotSpec::chain(dof)));
        out.push(random_model(&mut r, &RandomRobotSpec::tree(dof)));
    }
    out
}

fn eval(l: &Lowered, name: &str, args: &[&[f64]]) -> Vec<f64> {
    l.eval(name, args)
        .unwrap_or_else(|| panic!("{name} is generated"))
}

/// Central differences of `f` at `args` with respect to argument `k`:
/// row-major `[i][j] = ∂f_i/∂args[k][j]`.
fn numeric(f: &dyn Fn(&[Vec<f64>]) -> Vec<f64>, args: &[Vec<f64>], k: usize) -> Vec<f64> {
    let m = f(args).len();
    let n = args[k].len();
    let mut out = vec![0.0; m * n];
    for j in 0..n {
        let (mut plus, mut minus) = (args.to_vec(), args.to_vec());
        plus[k][j] += H;
        minus[k][j] -= H;
        let (fp, fm) = (f(&plus), f(&minus));
        for i in 0..m {
            out[i * n + j] = (fp[i] - fm[i]) / (2.0 * H);
        }
    }
    out
}

fn close(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = got.iter().chain(want).fold(1.0f64, |m, x| m.max(x.abs()));
    let err = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err <= 1e-6 * scale,
        "{what}: differs from central differences by {err:e} (scale {scale:e})"
    );
}

#[test]
fn derivatives_match_central_differences() {
    let mut r = rng(3);
    for model in models() {
        let opts = Options {
            tips: vec![model.tip_candidates()[0].to_string()],
            derivatives: true,
            ..Options::default()
        };
        let l = lower(&model, &opts).unwrap();
        let n = model.dof();
        let ctx = model.source.clone();
        for _ in 0..4 {
            let q: Vec<f64> = (0..n).map(|_| r.random_range(-2.0..2.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| r.random_range(-1.5..1.5)).collect();
            let qdd: Vec<f64> = (0..n).map(|_| r.random_range(-3.0..3.0)).collect();
            let tau: Vec<f64> = (0..n).map(|_| r.random_range(-5.0..5.0)).collect();

            let g = |a: &[Vec<f64>]| eval(&l, "gravity", &[&a[0]]);
            close(
                &eval(&l, "gravity_derivatives", &[&q]),
                &numeric(&g, std::slice::from_ref(&q), 0),
                &format!("{ctx}: ∂g/∂q"),
            );

            let id = |a: &[Vec<f64>]| eval(&l, "inverse_dynamics", &[&a[0], &a[1], &a[2]]);
            let args = [q.clone(), qd.clone(), qdd.clone()];
            let d = eval(&l, "inverse_dynamics_derivatives", &[&q, &qd, &qdd]);
            close(
                &d[..n * n],
                &numeric(&id, &args, 0),
                &format!("{ctx}: ∂τ/∂q"),
            );
            close(
                &d[n * n..],
                &numeric(&id, &args, 1),
                &format!("{ctx}: ∂τ/∂q̇"),
            );
            // ∂τ/∂q̈ is M: the same differences, against the generated mass matrix.
            close(
                &eval(&l, "mass_matrix", &[&q]),
                &numeric(&id, &args, 2),
                &format!("{ctx}: ∂τ/∂q̈ = M"),
            );

            let fd = |a: &[Vec<f64>]| eval(&l, "forward_dynamics", &[&a[0], &a[1], &a[2]]);
            let args = [q.clone(), qd.clone(), tau.clone()];
            let d = eval(&l, "forward_dynamics_derivatives", &[&q, &qd, &tau]);
            for (k, what) in ["∂q̈/∂q", "∂q̈/∂q̇", "∂q̈/∂τ"].iter().enumerate() {
                close(
                    &d[k * n * n..(k + 1) * n * n],
                    &numeric(&fd, &args, k),
                    &format!("{ctx}: {what}"),
                );
            }

            // J̇ along q̇: d/dt J(q + t q̇) at t = 0; J̇ q̇ the bias acceleration.
            let jac = |a: &[Vec<f64>]| eval(&l, "jacobian", &[&a[0]]);
            let jq = numeric(&jac, std::slice::from_ref(&q), 0); // [(6n) x n]
            let jd: Vec<f64> = (0..6 * n)
                .map(|i| (0..n).map(|j| jq[i * n + j] * qd[j]).sum())
                .collect();
            let got = eval(&l, "jacobian_dot", &[&q, &qd]);
            close(&got, &jd, &format!("{ctx}: J̇"));
            let bias: Vec<f64> = (0..6)
                .map(|r| (0..n).map(|c| got[r * n + c] * qd[c]).sum())
                .collect();
            close(
                &eval(&l, "tip_bias_acceleration", &[&q, &qd]),
                &bias,
                &format!("{ctx}: J̇ q̇"),
            );
        }
    }
}

/// The generated `∂τ/∂q`, `∂τ/∂q̇` against the generic runtime's analytical
/// derivatives (`rnea_derivatives`), on the bundled robots and random trees
/// without mimic joints. Both run `symdyn_algorithms::rnea_derivatives`, the
/// generated code in the formulation that folds to the fewest operations and
/// the runtime in its fixed one (root frames), so this checks the scalar and
/// that every formulation gives the same answer; the finite differences above
/// are the independent oracle. Both are exact up to rounding, so the bound is
/// 1e-9 of the scale.
#[test]
fn id_derivatives_match_the_generic_analytical_ones() {
    use symdyn::runtime::JointVector;
    use symdyn::runtime::rnea_derivatives::rnea_derivatives;
    fn check<const N: usize>(model: &Model, l: &Lowered, r: &mut rand_chacha::ChaCha8Rng) {
        let g = symdyn::runtime::nalgebra::Vector3::new(0.0, 0.0, -9.81);
        for _ in 0..4 {
            let q = JointVector::<N>::from_fn(|_, _| r.random_range(-2.0..2.0));
            let qd = JointVector::<N>::from_fn(|_, _| r.random_range(-1.5..1.5));
            let qdd = JointVector::<N>::from_fn(|_, _| r.random_range(-3.0..3.0));
            let want = rnea_derivatives(model, &g, &q, &qd, &qdd);
            let got = eval(
                l,
                "inverse_dynamics_derivatives",
                &[q.as_slice(), qd.as_slice(), qdd.as_slice()],
            );
            let row_major = |m: &symdyn::runtime::JointMatrix<N>| -> Vec<f64> {
                (0..N)
                    .flat_map(|i| (0..N).map(move |j| m[(i, j)]))
                    .collect()
            };
            let mut expected = row_major(&want.dtau_dq);
            expected.extend(row_major(&want.dtau_dqd));
            let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let err = got
                .iter()
                .zip(&expected)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                err <= 1e-9 * scale,
                "{}: generated and generic ∂ID differ by {err:e} (scale {scale:e})",
                model.source
            );
        }
    }
    let mut r = rng(5);
    for model in models()
        .into_iter()
        .filter(|m| m.mimic_joints().next().is_none())
    {
        let opts = Options {
            tips: vec![model.tip_candidates()[0].to_string()],
            derivatives: true,
            ..Options::default()
        };
        let l = lower(&model, &opts).unwrap();
        symdyn::runtime::dispatch_dof!(model.dof(), check::<N>(&model, &l, &mut r));
    }
}
