//! Floating-base dynamics side by side in one run: the generated modules of
//! the quadruped (Unitree A1, 12 joints + free-flyer, NV = 18) and the
//! humanoid (Unitree H2, 31 joints + free-flyer, NV = 37) against the generic
//! floating-base reference (`symdyn_runtime::floating`) on the same inputs,
//! after checking that they agree: FK of all feet, M, g, ID and FD; and the
//! quadruped's derivatives (∂ID against the generic RSS recursions and central
//! differences of the generated ID; ∂FD, ∂g, J̇, J̇ v).
//!
//! `cargo bench -p symdyn-benches --bench floating` (filter: `-- quadruped/`).

use std::time::Duration;

use std::hint::black_box;

use criterion::Criterion;
use nalgebra::{SVector, Vector3};
use rand::Rng;
use symdyn_runtime::testing::{random_configuration, rng};
use symdyn_runtime::{Base, LinkFrame, Model, floating};

mod quadruped_floating {
    #![allow(dead_code)]
    include!(concat!(env!("OUT_DIR"), "/quadruped_floating.rs"));
}
mod humanoid_floating {
    #![allow(dead_code)]
    include!(concat!(env!("OUT_DIR"), "/humanoid_floating.rs"));
}

/// Inputs cycled through (a power of two).
const NI: usize = 64;

struct Inputs<const NQ: usize, const NV: usize> {
    q: Vec<[f64; NQ]>,
    v: Vec<[f64; NV]>,
    a: Vec<[f64; NV]>,
    tau: Vec<[f64; NV]>,
}

fn inputs<const NQ: usize, const NV: usize>(model: &Model, seed: u64) -> Inputs<NQ, NV> {
    let mut r = rng(seed);
    let mut out = Inputs {
        q: vec![],
        v: vec![],
        a: vec![],
        tau: vec![],
    };
    for _ in 0..NI {
        out.q
            .push(random_configuration(&mut r, model, 1.0).try_into().unwrap());
        out.v
            .push(std::array::from_fn(|_| r.random_range(-2.0..2.0)));
        out.a
            .push(std::array::from_fn(|_| r.random_range(-5.0..5.0)));
        out.tau
            .push(std::array::from_fn(|_| r.random_range(-10.0..10.0)));
    }
    out
}

fn load(name: &str) -> Model {
    let path = format!(
        "{}/../generated/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Model::from_urdf_file_with_base(path, Base::Floating).unwrap()
}

fn close(a: &[f64], b: &[f64], what: &str) {
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    let e = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    assert!(e < 1e-9, "{what}: generated and generic disagree by {e:e}");
}

/// The generic feet poses: one forward pass, then each foot's offset.
fn generic_feet<const NQ: usize, const NV: usize>(
    model: &Model,
    feet: &[LinkFrame],
    q: &SVector<f64, NQ>,
) -> [[f64; 3]; 4] {
    let poses = floating::body_poses::<NQ, NV>(model, q);
    let mut out = [[0.0; 3]; 4];
    for (k, f) in feet.iter().enumerate() {
        out[k] = poses[f.body.unwrap()].compose(&f.offset).translation.into();
    }
    out
}

macro_rules! bench_robot {
    ($c:expr, $name:literal, $m:ident, [$($fk:ident),*], $feet:expr) => {{
        const NQ: usize = $m::NQ;
        const NV: usize = $m::NV;
        let model = load($name);
        let feet: Vec<LinkFrame> = $feet.iter().map(|f: &&str| model.link(f).unwrap().clone()).collect();
        let g = Vector3::from($m::GRAVITY);
        let x = inputs::<NQ, NV>(&model, 7);
        // Agreement first, on every input.
        for i in 0..NI {
            let (q, v, a, tau) = (SVector::from(x.q[i]), SVector::from(x.v[i]), SVector::from(x.a[i]), SVector::from(x.tau[i]));
            close(&$m::inverse_dynamics(&x.q[i], &x.v[i], &x.a[i]), floating::rnea(&model, &g, &q, &v, &a).as_slice(), "ID");
            close(&$m::forward_dynamics(&x.q[i], &x.v[i], &x.tau[i]), floating::forward_dynamics(&model, &g, &q, &v, &tau).unwrap().as_slice(), "FD");
            close(&$m::mass_matrix(&x.q[i]).concat(), floating::crba::<NQ, NV>(&model, &q).transpose().as_slice(), "M");
            close(&$m::gravity(&x.q[i]), floating::generalized_gravity::<NQ, NV>(&model, &g, &q).as_slice(), "g");
            let gen_pos: Vec<f64> = [$($m::$fk(&x.q[i])),*].iter().flat_map(|t| [t[0][3], t[1][3], t[2][3]]).collect();
            let gen_feet = generic_feet::<NQ, NV>(&model, &feet, &q);
            close(&gen_pos, &gen_feet[..feet.len()].concat(), "FK feet");
        }
        let xs: Vec<(SVector<f64, NQ>, SVector<f64, NV>, SVector<f64, NV>, SVector<f64, NV>)> = (0..NI)
            .map(|i| (SVector::from(x.q[i]), SVector::from(x.v[i]), SVector::from(x.a[i]), SVector::from(x.tau[i])))
            .collect();
        let mut case = |function: &str, library: &str, f: &mut dyn FnMut(usize)| {
            let mut group = $c.benchmark_group(format!("{}/{function}", $name));
            group.bench_function(library, |b| {
                let mut i = 0usize;
                b.iter(|| {
                    i = (i + 1) & (NI - 1);
                    f(i)
                })
            });
            group.finish();
        };
        case("fk_feet", "generated", &mut |i| { black_box(($($m::$fk(black_box(&x.q[i]))),*)); });
        case("fk_feet", "generic", &mut |i| { black_box(generic_feet::<NQ, NV>(&model, &feet, black_box(&xs[i].0))); });
        case("mass_matrix", "generated", &mut |i| { black_box($m::mass_matrix(black_box(&x.q[i]))); });
        case("mass_matrix", "generic", &mut |i| { black_box(floating::crba::<NQ, NV>(&model, black_box(&xs[i].0))); });
        case("gravity", "generated", &mut |i| { black_box($m::gravity(black_box(&x.q[i]))); });
        case("gravity", "generic", &mut |i| { black_box(floating::generalized_gravity::<NQ, NV>(&model, &g, black_box(&xs[i].0))); });
        case("inverse_dynamics", "generated", &mut |i| { black_box($m::inverse_dynamics(black_box(&x.q[i]), &x.v[i], &x.a[i])); });
        case("inverse_dynamics", "generic", &mut |i| { black_box(floating::rnea(&model, &g, black_box(&xs[i].0), &xs[i].1, &xs[i].2)); });
        case("forward_dynamics", "generated", &mut |i| { black_box($m::forward_dynamics(black_box(&x.q[i]), &x.v[i], &x.tau[i])); });
        case("forward_dynamics", "generic", &mut |i| { black_box(floating::forward_dynamics(&model, &g, black_box(&xs[i].0), &xs[i].1, &xs[i].3).unwrap()); });
    }};
}

/// Central differences of the generated ID of the quadruped: `∂τ/∂q` along
/// the tangent directions through `integrate`, `∂τ/∂v` per coordinate (the
/// naive way to the derivatives, 4 NV evaluations of ID).
fn quadruped_id_central_differences(
    q: &SVector<f64, { quadruped_floating::NQ }>,
    v: &[f64; quadruped_floating::NV],
    a: &[f64; quadruped_floating::NV],
) -> (
    [[f64; quadruped_floating::NV]; quadruped_floating::NV],
    [[f64; quadruped_floating::NV]; quadruped_floating::NV],
) {
    use quadruped_floating as m;
    const NV: usize = m::NV;
    let h = 1e-6;
    let (mut dq, mut dv) = ([[0.0; NV]; NV], [[0.0; NV]; NV]);
    for j in 0..NV {
        let e = SVector::<f64, NV>::from_fn(|k, _| if k == j { h } else { 0.0 });
        let (p, n): ([f64; m::NQ], [f64; m::NQ]) = (
            symdyn_runtime::free_flyer::integrate(q, &e, 1.0).into(),
            symdyn_runtime::free_flyer::integrate(q, &e, -1.0).into(),
        );
        let qa: [f64; m::NQ] = (*q).into();
        let (tp, tn) = (m::inverse_dynamics(&p, v, a), m::inverse_dynamics(&n, v, a));
        let (mut vp, mut vn) = (*v, *v);
        vp[j] += h;
        vn[j] -= h;
        let (up, un) = (
            m::inverse_dynamics(&qa, &vp, a),
            m::inverse_dynamics(&qa, &vn, a),
        );
        for i in 0..NV {
            dq[i][j] = (tp[i] - tn[i]) / (2.0 * h);
            dv[i][j] = (up[i] - un[i]) / (2.0 * h);
        }
    }
    (dq, dv)
}

/// The quadruped's derivatives: generated ∂ID against the generic RSS
/// recursions (`floating_rnea_derivatives`) and central differences of the
/// generated ID, ∂FD, ∂g, J̇ and J̇ v (the ID, FD and g rows above are the
/// functions they differentiate), after checking the agreement.
fn bench_quadruped_derivatives(c: &mut Criterion) {
    use quadruped_floating as m;
    use symdyn_runtime::rnea_derivatives::floating_rnea_derivatives;
    const NV: usize = m::NV;
    let model = load("quadruped");
    let g = Vector3::from(m::GRAVITY);
    let x = inputs::<{ m::NQ }, NV>(&model, 7);
    let qs: Vec<SVector<f64, { m::NQ }>> = x.q.iter().map(|q| SVector::from(*q)).collect();
    let vs: Vec<SVector<f64, NV>> = x.v.iter().map(|v| SVector::from(*v)).collect();
    let acc: Vec<SVector<f64, NV>> = x.a.iter().map(|a| SVector::from(*a)).collect();
    for i in 0..NI {
        let (dq, dv) = m::inverse_dynamics_derivatives(&x.q[i], &x.v[i], &x.a[i]);
        let want = floating_rnea_derivatives(&model, &g, &qs[i], &vs[i], &acc[i]);
        close(&dq.concat(), want.dtau_dq.transpose().as_slice(), "∂τ/∂q");
        close(&dv.concat(), want.dtau_dv.transpose().as_slice(), "∂τ/∂v");
    }
    let mut case = |function: &str, library: &str, f: &mut dyn FnMut(usize)| {
        let mut group = c.benchmark_group(format!("quadruped/{function}"));
        group.bench_function(library, |b| {
            let mut i = 0usize;
            b.iter(|| {
                i = (i + 1) & (NI - 1);
                f(i)
            })
        });
        group.finish();
    };
    case("inverse_dynamics_derivatives", "generated", &mut |i| {
        black_box(m::inverse_dynamics_derivatives(
            black_box(&x.q[i]),
            &x.v[i],
            &x.a[i],
        ));
    });
    case("inverse_dynamics_derivatives", "generic", &mut |i| {
        black_box(floating_rnea_derivatives(
            &model,
            &g,
            black_box(&qs[i]),
            &vs[i],
            &acc[i],
        ));
    });
    case(
        "inverse_dynamics_derivatives",
        "central differences of generated ID",
        &mut |i| {
            black_box(quadruped_id_central_differences(
                black_box(&qs[i]),
                &x.v[i],
                &x.a[i],
            ));
        },
    );
    case("forward_dynamics_derivatives", "generated", &mut |i| {
        black_box(m::forward_dynamics_derivatives(
            black_box(&x.q[i]),
            &x.v[i],
            &x.tau[i],
        ));
    });
    case("gravity_derivatives", "generated", &mut |i| {
        black_box(m::gravity_derivatives(black_box(&x.q[i])));
    });
    case("jacobian_dot_fr_foot", "generated", &mut |i| {
        black_box(m::jacobian_dot_fr_foot(black_box(&x.q[i]), &x.v[i]));
    });
    case("tip_bias_acceleration_fr_foot", "generated", &mut |i| {
        black_box(m::tip_bias_acceleration_fr_foot(
            black_box(&x.q[i]),
            &x.v[i],
        ));
    });
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(40)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    bench_robot!(
        c,
        "quadruped",
        quadruped_floating,
        [fk_fr_foot, fk_fl_foot, fk_rr_foot, fk_rl_foot],
        ["FR_foot", "FL_foot", "RR_foot", "RL_foot"]
    );
    bench_quadruped_derivatives(&mut c);
    bench_robot!(
        c,
        "humanoid",
        humanoid_floating,
        [fk_left_ankle_pitch_link, fk_right_ankle_pitch_link],
        ["left_ankle_pitch_link", "right_ankle_pitch_link"]
    );
    c.final_summary();
}
