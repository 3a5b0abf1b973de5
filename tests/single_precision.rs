//! `f32` modules against `f64` ones of the same functions, with tolerances
//! derived from the operations and the condition of each evaluation.
//!
//! The tolerance of every output is Wilkinson's running error bound
//! (`symdyn_codegen::tape::Tape::error_bound`): each operation's result is
//! the exact result times `(1 + δ)` with `|δ| ≤ u`, so along the function's
//! own operations a bound `e` on the error propagates as
//!
//! ```text
//! a ± b: e_a + e_b + u|a ± b|     a·b: |a| e_b + |b| e_a + u|ab|     a/b: (e_a + |a/b| e_b)/|b| + u|a/b|
//! ```
//!
//! (plus second-order terms), starting from the rounding of each constant
//! to `f32` and the error of the module's `sincos` (2·2⁻²⁴, checked by
//! codegen's tests). The bound grows by `u·|value|` per operation — the
//! operation count — and keeps the errors of terms that cancel — the
//! condition: `M⁻¹`'s pivots enter forward dynamics through the divisions.
//! With `u = 2⁻²⁴ + 2⁻⁵³` it bounds `|f32 − f64|` (the f64 result's own
//! error is the same polynomial in `2⁻⁵³`). Both evaluations get the same
//! f32-representable arguments.
//!
//! Checked: the UR5e's compiled `f32` module against its compiled `f64`
//! module, every bundled robot (floating quadruped and humanoid included)
//! and 8 random trees through the tapes, which evaluate the emitted
//! operations in the emitted order; the tape is bit-identical to the
//! compiled `f32` module (first test), so the others check what an `f32`
//! module computes.

mod common;

use rand::Rng;
use symdyn::codegen::precision::Study;
use symdyn::codegen::tape::Tape;
use symdyn::codegen::{Function, Options, lower};
use symdyn::generated::{ur5e, ur5e_f32};
use symdyn::model::{Base, Model};
use symdyn::runtime::testing::{RandomRobotSpec, random_model, rng};

const FUNCTIONS: [&str; 6] = [
    "fk",
    "jacobian",
    "mass_matrix",
    "gravity",
    "inverse_dynamics",
    "forward_dynamics",
];

fn flat<const R: usize, const C: usize, T: Copy>(m: [[T; C]; R]) -> Vec<T> {
    m.iter().flatten().copied().collect()
}

fn narrow(x: &[f64]) -> Vec<f32> {
    x.iter().map(|&v| v as f32).collect()
}

/// The studied functions of `model` as tapes, for the tip the study takes.
fn tapes(model: &Model, study: &Study) -> Vec<Tape> {
    let opts = Options {
        tips: vec![study.tip().to_string()],
        skip: vec![
            Function::Christoffel,
            Function::CoriolisMatrix,
            Function::KineticEnergy,
            Function::PotentialEnergy,
            Function::CentroidalMomentumMatrix,
        ],
        ..Options::default()
    };
    let lowered = lower(model, &opts).unwrap();
    FUNCTIONS
        .iter()
        .map(|f| lowered.tape(f, opts.fast_trig).unwrap())
        .collect()
}

/// The arguments of each studied function at one state, in f64 (all
/// f32-representable): `[q]`, or `[q, q̇, q̈]` for ID, `[q, q̇, τ]` for FD
/// with `τ = ID(q, q̇, q̈)` rounded to f32.
fn arguments(study: &Study, id: &Tape, seed: u64, k: u64) -> Vec<Vec<Vec<f64>>> {
    let (q, v, a, _) = study.state(seed, k);
    let (mut scratch, mut tau) = (Vec::new(), Vec::new());
    id.eval::<f64>(&[&q, &v, &a], &mut scratch, &mut tau);
    let tau: Vec<f64> = tau.iter().map(|&x| x as f32 as f64).collect();
    let mut args = vec![vec![q.clone()]; 4];
    args.push(vec![q.clone(), v.clone(), a]);
    args.push(vec![q, v, tau]);
    args
}

/// How the bounds fared: per function, the largest over states of
/// `max |f32 − f64| / max bound` over its outputs (normwise, so that an
/// output that is one rounded constant, whose error is its bound, does not
/// decide it), and the number of outputs checked.
#[derive(Debug, Default)]
struct Tightness {
    worst: [f64; 6],
    /// Whether some output of the function had a positive bound (a function
    /// that vanishes identically, planar2r's gravity, has none to check).
    bounded: [bool; 6],
    outputs: usize,
}

impl Tightness {
    /// The bounds are not vacuous: for every function, at some state the
    /// largest error reaches at least 1/1000 of the largest bound. The bound
    /// adds the magnitudes of rounding errors that in fact partly cancel, so
    /// it overestimates by up to about the square root of the operation count
    /// (√4000 ≈ 60 for the forward dynamics of a 9-joint tree); a bound off by
    /// more than a thousand would let a wrong constant or a lost digit through.
    ///
    /// Except for the humanoid's forward dynamics: through the 30 pivots of its
    /// elimination (cond(M) up to 1.4e5) the worst case that the bound must
    /// cover compounds, and it is 10⁵ times the largest error met. There the
    /// bound still holds, and the error itself is measured by `symdyn
    /// precision` (it follows cond(M)·2⁻²⁴).
    fn assert_informative(&self, label: &str) {
        for ((f, w), bounded) in FUNCTIONS.iter().zip(self.worst).zip(self.bounded) {
            let exempt = label == "humanoid" && *f == "forward_dynamics";
            assert!(
                !bounded || exempt || w > 1e-3,
                "{label} {f}: the worst error is {w:.2e} of the bound"
            );
        }
    }
}

/// Checks `got` (f32) against `want` (f64) within `bound`, output by output.
fn within(label: &str, f: usize, got: &[f32], want: &[f64], bound: &[f64], t: &mut Tightness) {
    assert_eq!(got.len(), want.len(), "{label}");
    let (mut err_max, mut bound_max) = (0.0f64, 0.0f64);
    for (i, ((&g, &w), &b)) in got.iter().zip(want).zip(bound).enumerate() {
        assert!(b.is_finite(), "{label}[{i}]: the bound is not finite");
        let err = (g as f64 - w).abs();
        assert!(
            err <= b,
            "{label}[{i}]: |f32 − f64| = {err:e} exceeds the derived bound {b:e} (f32 {g:e}, f64 {w:e})"
        );
        err_max = err_max.max(err);
        bound_max = bound_max.max(b);
        t.outputs += 1;
    }
    if bound_max > 0.0 {
        t.worst[f] = t.worst[f].max(err_max / bound_max);
        t.bounded[f] = true;
    }
}

/// `states` states of `model`'s study: the tape in f32 against the tape in
/// f64, within the derived bounds.
fn check_model(label: &str, model: &Model, tip: Option<&str>, states: u64, seed: u64) -> Tightness {
    let study = Study::new(model, tip).unwrap();
    let tapes = tapes(model, &study);
    let mut t = Tightness::default();
    let (mut scratch, mut out32) = (Vec::new(), Vec::new());
    let (mut want, mut bound) = (Vec::new(), Vec::new());
    for k in 0..states {
        let args = arguments(&study, &tapes[4], seed, k);
        for (f, ((name, tape), args)) in FUNCTIONS.iter().zip(&tapes).zip(&args).enumerate() {
            let a64: Vec<&[f64]> = args.iter().map(Vec::as_slice).collect();
            let a32: Vec<Vec<f32>> = args.iter().map(|a| narrow(a)).collect();
            let a32: Vec<&[f32]> = a32.iter().map(Vec::as_slice).collect();
            tape.eval::<f32>(&a32, &mut scratch, &mut out32);
            tape.f32_against_f64_bound(&a64, &mut want, &mut bound);
            within(
                &format!("{label} {name} state {k}"),
                f,
                &out32,
                &want,
                &bound,
                &mut t,
            );
        }
    }
    t
}

fn bundled_model(name: &str) -> Model {
    let r = symdyn::generated::bundled(name).unwrap();
    let base = if r.floating {
        Base::Floating
    } else {
        Base::Fixed
    };
    Model::from_urdf_str_with_base(r.urdf, r.file, base).unwrap()
}

/// The tape in f32 is the compiled f32 module, bit for bit: the same
/// operations in the same order on the same constants.
#[test]
fn the_tape_in_f32_is_the_compiled_f32_module_bit_for_bit() {
    let model = bundled_model("ur5e");
    let study = Study::new(&model, None).unwrap();
    assert_eq!(study.tip(), "tool0");
    let tapes = tapes(&model, &study);
    let (mut scratch, mut out) = (Vec::new(), Vec::new());
    for k in 0..500 {
        let args = arguments(&study, &tapes[4], 11, k);
        let q = narrow(&args[0][0]).try_into().unwrap();
        let v: [f32; 6] = narrow(&args[4][1]).try_into().unwrap();
        let a: [f32; 6] = narrow(&args[4][2]).try_into().unwrap();
        let tau: [f32; 6] = narrow(&args[5][2]).try_into().unwrap();
        let compiled: [Vec<f32>; 6] = [
            flat(ur5e_f32::fk(&q)),
            flat(ur5e_f32::jacobian(&q)),
            flat(ur5e_f32::mass_matrix(&q)),
            ur5e_f32::gravity(&q).to_vec(),
            ur5e_f32::inverse_dynamics(&q, &v, &a).to_vec(),
            ur5e_f32::forward_dynamics(&q, &v, &tau).to_vec(),
        ];
        for ((name, tape), (args, want)) in
            FUNCTIONS.iter().zip(&tapes).zip(args.iter().zip(&compiled))
        {
            let a32: Vec<Vec<f32>> = args.iter().map(|a| narrow(a)).collect();
            let a32: Vec<&[f32]> = a32.iter().map(Vec::as_slice).collect();
            tape.eval::<f32>(&a32, &mut scratch, &mut out);
            let same = out
                .iter()
                .zip(want)
                .all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(
                same,
                "{name} at state {k}: tape {out:?} vs compiled {want:?}"
            );
        }
    }
}

/// The compiled UR5e modules: f32 against f64 within the derived bounds.
#[test]
fn compiled_f32_ur5e_against_compiled_f64_within_derived_bounds() {
    let model = bundled_model("ur5e");
    let study = Study::new(&model, None).unwrap();
    let tapes = tapes(&model, &study);
    let mut t = Tightness::default();
    let (mut want, mut bound) = (Vec::new(), Vec::new());
    for k in 0..2000 {
        let args = arguments(&study, &tapes[4], 5, k);
        let q64: [f64; 6] = args[0][0].clone().try_into().unwrap();
        let (v64, a64, tau64): ([f64; 6], [f64; 6], [f64; 6]) = (
            args[4][1].clone().try_into().unwrap(),
            args[4][2].clone().try_into().unwrap(),
            args[5][2].clone().try_into().unwrap(),
        );
        let n = |x: &[f64; 6]| x.map(|v| v as f32);
        let (q, v, a, tau) = (n(&q64), n(&v64), n(&a64), n(&tau64));
        let pairs: [(Vec<f32>, Vec<f64>); 6] = [
            (flat(ur5e_f32::fk(&q)), flat(ur5e::fk(&q64))),
            (flat(ur5e_f32::jacobian(&q)), flat(ur5e::jacobian(&q64))),
            (
                flat(ur5e_f32::mass_matrix(&q)),
                flat(ur5e::mass_matrix(&q64)),
            ),
            (ur5e_f32::gravity(&q).to_vec(), ur5e::gravity(&q64).to_vec()),
            (
                ur5e_f32::inverse_dynamics(&q, &v, &a).to_vec(),
                ur5e::inverse_dynamics(&q64, &v64, &a64).to_vec(),
            ),
            (
                ur5e_f32::forward_dynamics(&q, &v, &tau).to_vec(),
                ur5e::forward_dynamics(&q64, &v64, &tau64).to_vec(),
            ),
        ];
        for (f, (((name, tape), args), (f32_out, f64_out))) in FUNCTIONS
            .iter()
            .zip(&tapes)
            .zip(&args)
            .zip(&pairs)
            .enumerate()
        {
            let a: Vec<&[f64]> = args.iter().map(Vec::as_slice).collect();
            tape.f32_against_f64_bound(&a, &mut want, &mut bound);
            // The compiled f64 module is the tape in f64.
            assert_eq!(&want, f64_out, "{name}");
            within(
                &format!("ur5e {name} state {k}"),
                f,
                f32_out,
                f64_out,
                &bound,
                &mut t,
            );
        }
    }
    eprintln!(
        "ur5e compiled: worst error / bound {:.3?} over {} outputs",
        t.worst, t.outputs
    );
    t.assert_informative("ur5e compiled");
}

/// Every bundled robot (the floating quadruped and the humanoid included),
/// f32 against f64 within the derived bounds.
#[test]
fn every_bundled_robot_in_f32_within_derived_bounds() {
    for r in symdyn::generated::BUNDLED {
        let states = if r.name == "humanoid" { 60 } else { 400 };
        let t = check_model(r.name, &bundled_model(r.name), r.default_tip, states, 3);
        eprintln!(
            "{}: worst error / bound {:.3?} over {} outputs",
            r.name, t.worst, t.outputs
        );
        t.assert_informative(r.name);
    }
}

/// Random trees (prismatic, fixed and revolute joints, unnormalised axes,
/// rotated inertias, branches): f32 against f64 within the derived bounds.
#[test]
fn random_trees_in_f32_within_derived_bounds() {
    let mut r = rng(2027);
    for i in 0..8 {
        let dof = r.random_range(3..=9);
        let model = random_model(&mut r, &RandomRobotSpec::tree(dof));
        let t = check_model(&format!("random tree {i}"), &model, None, 200, r.random());
        eprintln!(
            "random tree {i} ({dof} DoF): worst error / bound {:.3?} over {} outputs",
            t.worst, t.outputs
        );
        t.assert_informative(&format!("random tree {i}"));
    }
}
