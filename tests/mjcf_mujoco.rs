//! MJCF models from MuJoCo Menagerie (`tests/data/mjcf/`) loaded by symdyn and
//! compared with MuJoCo itself: the reference data (`reference.json` beside
//! each model, written by `scripts/mujoco_reference.py` with MuJoCo 4.2.0)
//! hold MuJoCo's body poses, mass matrix, bias forces, inverse and forward
//! dynamics at random states, with every constraint, passive force and
//! actuator disabled. The generic floating-base algorithms
//! (`symdyn_runtime::floating`) are checked on every model, and on the
//! fixed-base UR5e the generated code as well (the lowered expressions,
//! interpreted).
//!
//! MuJoCo's coordinates differ from symdyn's on a free joint: its `qpos` is
//! `[x y z, qw qx qy qz]` (symdyn `[x y z, qx qy qz qw]`) and its `qvel` is
//! `[v, ω]` with `v` the world-frame velocity of the body frame's origin and
//! `ω` in the body frame, where symdyn's base twist has both in the base
//! frame. So `v_sym = T v_mj` with `T = blockdiag(Rᵀ, 1, …)` (and the
//! permutation of the two orders of the degrees of freedom): `T` is
//! orthogonal, so forces map the same way, `τ_sym = T⁻ᵀ τ_mj = T τ_mj`, and
//! `M_sym = T M_mj Tᵀ`. Because `T` depends on the orientation, accelerations
//! pick up `Ṫ v`: `d/dt (Rᵀ v_w) = Rᵀ a_w − ω × (Rᵀ v_w)` (with `Ṙ = R [ω]×`),
//! so `v̇_sym = T v̇_mj + Ṫ v_mj` where `Ṫ v_mj` is `−ω × v_sym,lin` in the
//! base's linear rows (checked against central differences below). MuJoCo's
//! bias `qfrc_bias` is its inverse dynamics at `q̈_mj = 0`, so it is compared
//! with symdyn's at `v̇_sym = Ṫ v_mj`. A ball joint's quaternion is
//! `[w x y z]` in MuJoCo and `[x y z w]` in symdyn, its velocity the same
//! (the child's angular velocity relative to its parent, child axes); a hinge
//! or slide coordinate is MuJoCo's `qpos` itself (the reader places the body
//! at its modelled pose when `q = ref`).
//!
//! Tolerance: every quantity agrees to 1e-9 normwise relative error
//! (`‖x − x_mj‖ / ‖x_mj‖` per state), a bound far above the rounding of
//! either side (about 1e-13 here, and the fixtures' 13 significant digits)
//! and far below any modelling difference.

// Index loops mirror the formulas (T[i][j], M[i][j]).
#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{
    DMatrix, DVector, Matrix3, Quaternion, Rotation3, SVector, UnitQuaternion, Vector3,
};
use serde_json::Value;
use symdyn::codegen::{Options, lower, sanitize_ident};
use symdyn::model::{JointKind, Model, RigidTransform};
use symdyn::runtime::floating;

const TOLERANCE: f64 = 1e-9;

/// Whether symdyn's model carries the joints' armature, which then enters its
/// `M` (and inverse and forward dynamics) as it enters MuJoCo's: compared with
/// MuJoCo's terms with armature when it does, otherwise with the armature
/// zeroed.
fn armature_modelled(model: &Model) -> bool {
    model.has_armature()
}

fn data_dir(robot: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/mjcf")
        .join(robot)
}

// ---------------------------------------------------------------------------
// The reference data.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum MjKind {
    Free,
    Ball,
    Slide,
    Hinge,
}

struct MjJoint {
    name: String,
    kind: MjKind,
    qposadr: usize,
    dofadr: usize,
}

struct State {
    qpos: Vec<f64>,
    qvel: DVector<f64>,
    qacc: DVector<f64>,
    tau: DVector<f64>,
    m: DMatrix<f64>,
    bias: DVector<f64>,
    inverse: DVector<f64>,
    forward: DVector<f64>,
    inverse_armature0: DVector<f64>,
    forward_armature0: DVector<f64>,
    xpos: HashMap<String, Vector3<f64>>,
    xquat: HashMap<String, UnitQuaternion<f64>>,
}

struct Reference {
    nq: usize,
    nv: usize,
    gravity: Vector3<f64>,
    armature: DVector<f64>,
    joints: Vec<MjJoint>,
    bodies: Vec<String>,
    states: Vec<State>,
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn vector(v: &Value) -> DVector<f64> {
    DVector::from_vec(floats(v))
}

/// MuJoCo's `[w x y z]`.
fn mj_quaternion(w: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(w[0], w[1], w[2], w[3]))
}

fn load_reference(robot: &str) -> Reference {
    let path = data_dir(robot).join("reference.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let doc: Value = serde_json::from_str(&text).expect("reference.json is JSON");
    let nq = doc["nq"].as_u64().unwrap() as usize;
    let nv = doc["nv"].as_u64().unwrap() as usize;
    let g = floats(&doc["gravity"]);
    let joints = doc["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| MjJoint {
            name: j["name"].as_str().unwrap().to_string(),
            kind: match j["type"].as_str().unwrap() {
                "free" => MjKind::Free,
                "ball" => MjKind::Ball,
                "slide" => MjKind::Slide,
                "hinge" => MjKind::Hinge,
                other => panic!("joint type {other}"),
            },
            qposadr: j["qposadr"].as_u64().unwrap() as usize,
            dofadr: j["dofadr"].as_u64().unwrap() as usize,
        })
        .collect();
    let bodies = doc["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_str().unwrap().to_string())
        .collect();
    let states = doc["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| State {
            qpos: floats(&s["qpos"]),
            qvel: vector(&s["qvel"]),
            qacc: vector(&s["qacc"]),
            tau: vector(&s["tau"]),
            m: DMatrix::from_row_slice(nv, nv, &floats(&s["M"])),
            bias: vector(&s["qfrc_bias"]),
            inverse: vector(&s["qfrc_inverse"]),
            forward: vector(&s["qacc_forward"]),
            inverse_armature0: vector(&s["qfrc_inverse_armature0"]),
            forward_armature0: vector(&s["qacc_forward_armature0"]),
            xpos: s["xpos"]
                .as_object()
                .unwrap()
                .iter()
                .map(|(k, v)| (k.clone(), Vector3::from_vec(floats(v))))
                .collect(),
            xquat: s["xquat"]
                .as_object()
                .unwrap()
                .iter()
                .map(|(k, v)| (k.clone(), mj_quaternion(&floats(v))))
                .collect(),
        })
        .collect();
    Reference {
        nq,
        nv,
        gravity: Vector3::new(g[0], g[1], g[2]),
        armature: vector(&doc["dof_armature"]),
        joints,
        bodies,
        states,
    }
}

// ---------------------------------------------------------------------------
// MuJoCo's coordinates → symdyn's.

/// How each symdyn joint's coordinates sit in MuJoCo's vectors.
struct CoordinateMap {
    /// (symdyn joint index, MuJoCo joint index).
    pairs: Vec<(usize, usize)>,
    nq: usize,
    nv: usize,
}

impl CoordinateMap {
    fn new(model: &Model, reference: &Reference) -> Self {
        assert_eq!(model.nq(), reference.nq, "nq of symdyn and MuJoCo");
        assert_eq!(model.nv(), reference.nv, "nv of symdyn and MuJoCo");
        assert_eq!(
            model.joints.len(),
            reference.joints.len(),
            "moving joints of symdyn and MuJoCo"
        );
        let pairs = model
            .joints
            .iter()
            .enumerate()
            .map(|(i, joint)| {
                let k = reference
                    .joints
                    .iter()
                    .position(|mj| match joint.kind {
                        JointKind::FreeFlyer => mj.kind == MjKind::Free,
                        _ => mj.name == joint.name,
                    })
                    .unwrap_or_else(|| panic!("no MuJoCo joint for symdyn's {:?}", joint.name));
                let expected = match joint.kind {
                    JointKind::FreeFlyer => MjKind::Free,
                    JointKind::Spherical => MjKind::Ball,
                    JointKind::Prismatic => MjKind::Slide,
                    JointKind::Revolute | JointKind::Continuous => MjKind::Hinge,
                    other => panic!("joint {:?} is {other:?}, which MJCF has not", joint.name),
                };
                assert_eq!(reference.joints[k].kind, expected, "joint {:?}", joint.name);
                (i, k)
            })
            .collect();
        Self {
            pairs,
            nq: reference.nq,
            nv: reference.nv,
        }
    }

    fn q(&self, model: &Model, reference: &Reference, qpos: &[f64]) -> Vec<f64> {
        let mut q = vec![f64::NAN; self.nq];
        for &(i, k) in &self.pairs {
            let (s, a) = (model.joints[i].idx_q, reference.joints[k].qposadr);
            match reference.joints[k].kind {
                MjKind::Free => {
                    q[s..s + 3].copy_from_slice(&qpos[a..a + 3]);
                    q[s + 3..s + 6].copy_from_slice(&qpos[a + 4..a + 7]);
                    q[s + 6] = qpos[a + 3];
                }
                MjKind::Ball => {
                    q[s..s + 3].copy_from_slice(&qpos[a + 1..a + 4]);
                    q[s + 3] = qpos[a];
                }
                MjKind::Slide | MjKind::Hinge => q[s] = qpos[a],
            }
        }
        assert!(q.iter().all(|x| x.is_finite()), "every coordinate mapped");
        q
    }

    /// `T` with `v_sym = T v_mj` at `qpos` (orthogonal).
    fn t(&self, model: &Model, reference: &Reference, qpos: &[f64]) -> DMatrix<f64> {
        let mut t = DMatrix::zeros(self.nv, self.nv);
        for &(i, k) in &self.pairs {
            let joint = &model.joints[i];
            let mj = &reference.joints[k];
            let (s, d) = (joint.idx_v, mj.dofadr);
            for c in 0..joint.nv() {
                t[(s + c, d + c)] = 1.0;
            }
            if mj.kind == MjKind::Free {
                let a = mj.qposadr;
                let r = free_rotation(&qpos[a + 3..a + 7]);
                for row in 0..3 {
                    for col in 0..3 {
                        t[(s + row, d + col)] = r[(col, row)];
                    }
                }
            }
        }
        t
    }

    /// `Ṫ v_mj`: `−ω × (Rᵀ v_world)` in a free joint's linear rows.
    fn t_dot_v(
        &self,
        model: &Model,
        reference: &Reference,
        qpos: &[f64],
        qvel: &DVector<f64>,
    ) -> DVector<f64> {
        let mut out = DVector::zeros(self.nv);
        for &(i, k) in &self.pairs {
            let mj = &reference.joints[k];
            if mj.kind == MjKind::Free {
                let (a, d, s) = (mj.qposadr, mj.dofadr, model.joints[i].idx_v);
                let r = free_rotation(&qpos[a + 3..a + 7]);
                let v_world = Vector3::new(qvel[d], qvel[d + 1], qvel[d + 2]);
                let omega = Vector3::new(qvel[d + 3], qvel[d + 4], qvel[d + 5]);
                let term = -omega.cross(&(r.transpose() * v_world));
                out.rows_mut(s, 3).copy_from(&term);
            }
        }
        out
    }
}

/// The body's orientation from a free joint's MuJoCo quaternion `[w x y z]`.
fn free_rotation(wxyz: &[f64]) -> Matrix3<f64> {
    mj_quaternion(wxyz).to_rotation_matrix().into_inner()
}

// ---------------------------------------------------------------------------
// The comparison.

fn rel(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let diff: f64 = got.iter().zip(want).map(|(a, b)| (a - b).powi(2)).sum();
    let norm: f64 = want.iter().map(|b| b * b).sum();
    (diff / norm).sqrt()
}

/// The largest relative error of each quantity over the states, in order of
/// first report.
#[derive(Default)]
struct Agreement {
    worst: Vec<(String, f64, usize)>,
}

impl Agreement {
    fn record(&mut self, quantity: &str, state: usize, error: f64) {
        assert!(!error.is_nan(), "{quantity} at state {state} is NaN");
        match self.worst.iter_mut().find(|(q, _, _)| q == quantity) {
            Some(w) if error > w.1 => (w.1, w.2) = (error, state),
            Some(_) => {}
            None => self.worst.push((quantity.to_string(), error, state)),
        }
    }

    fn check(&self, robot: &str) {
        let mut failures = Vec::new();
        for (quantity, error, state) in &self.worst {
            eprintln!("{robot:>22}  {quantity:<28} max relative error {error:.3e} (state {state})");
            if *error > TOLERANCE {
                failures.push(format!("{quantity} {error:.3e} at state {state}"));
            }
        }
        assert!(
            failures.is_empty(),
            "{robot}: beyond {TOLERANCE:e}: {}",
            failures.join(", ")
        );
    }
}

/// MuJoCo's world pose of each body that symdyn has as a link, in symdyn's
/// base frame (the world, or for a fixed base the root body's frame).
fn reference_poses(model: &Model, state: &State) -> Vec<(String, RigidTransform)> {
    let pose = |name: &str| RigidTransform {
        rotation: state.xquat[name].to_rotation_matrix().into_inner(),
        translation: state.xpos[name],
    };
    let base = if model.is_floating() || !state.xpos.contains_key(&model.root_link) {
        RigidTransform::identity()
    } else {
        pose(&model.root_link)
    };
    let base_inv = base.inverse();
    model
        .links
        .iter()
        .filter(|l| state.xpos.contains_key(&l.link))
        .map(|l| (l.link.clone(), base_inv.compose(&pose(&l.link))))
        .collect()
}

fn flatten_rotation(m: &Matrix3<f64>) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}

fn compare_generic<const NQ: usize, const NV: usize>(robot: &str, file: &str) {
    let path = data_dir(robot).join(file);
    let model = Model::from_mjcf_file(&path).unwrap_or_else(|e| panic!("{robot}: {e}"));
    let reference = load_reference(robot);
    let map = CoordinateMap::new(&model, &reference);
    let with_armature = armature_modelled(&model);
    let g = reference.gravity;
    let mut agreement = Agreement::default();
    // Every MuJoCo body is a symdyn link.
    for body in reference.bodies.iter().filter(|b| *b != "world") {
        assert!(
            model.links.iter().any(|l| &l.link == body),
            "{robot}: MuJoCo body {body:?} is no symdyn link"
        );
    }
    for (n, s) in reference.states.iter().enumerate() {
        let q = SVector::<f64, NQ>::from_column_slice(&map.q(&model, &reference, &s.qpos));
        let t = map.t(&model, &reference, &s.qpos);
        let t_dot_v = map.t_dot_v(&model, &reference, &s.qpos, &s.qvel);
        let sym = |x: DVector<f64>| SVector::<f64, NV>::from_column_slice(x.as_slice());
        let v = sym(&t * &s.qvel);
        let (m_mj, inverse_mj, forward_mj) = if with_armature {
            (s.m.clone(), &s.inverse, &s.forward)
        } else {
            let m0 = &s.m - DMatrix::from_diagonal(&reference.armature);
            (m0, &s.inverse_armature0, &s.forward_armature0)
        };

        // Poses.
        let (mut pos_got, mut pos_want, mut rot_got, mut rot_want) =
            (vec![], vec![], vec![], vec![]);
        for (link, want) in reference_poses(&model, s) {
            let got = floating::fk::<NQ, NV>(&model, model.link(&link).unwrap(), &q);
            pos_got.extend(got.translation.iter());
            pos_want.extend(want.translation.iter());
            rot_got.extend(flatten_rotation(&got.rotation));
            rot_want.extend(flatten_rotation(&want.rotation));
        }
        agreement.record("body positions", n, rel(&pos_got, &pos_want));
        agreement.record("body orientations", n, rel(&rot_got, &rot_want));

        // M.
        let m = floating::crba::<NQ, NV>(&model, &q);
        let m_want = &t * m_mj * t.transpose();
        agreement.record("M", n, rel(m.as_slice(), m_want.as_slice()));

        // C v + g: MuJoCo's inverse dynamics at q̈_mj = 0.
        let bias = floating::rnea::<NQ, NV>(&model, &g, &q, &v, &sym(t_dot_v.clone()));
        let bias_want = &t * &s.bias;
        agreement.record(
            "C v + g (bias)",
            n,
            rel(bias.as_slice(), bias_want.as_slice()),
        );

        // Inverse dynamics at MuJoCo's q̈.
        let a = sym(&t * &s.qacc + &t_dot_v);
        let tau = floating::rnea::<NQ, NV>(&model, &g, &q, &v, &a);
        let tau_want = &t * inverse_mj;
        agreement.record(
            "inverse dynamics",
            n,
            rel(tau.as_slice(), tau_want.as_slice()),
        );

        // Forward dynamics under MuJoCo's applied forces.
        let tau_sym = sym(&t * &s.tau);
        let acc = floating::forward_dynamics::<NQ, NV>(&model, &g, &q, &v, &tau_sym)
            .unwrap_or_else(|e| panic!("{robot}: {e}"));
        let acc_want = &t * forward_mj + &t_dot_v;
        agreement.record(
            "forward dynamics",
            n,
            rel(acc.as_slice(), acc_want.as_slice()),
        );
    }
    eprintln!(
        "{robot}: {} states, armature {}",
        reference.states.len(),
        if with_armature {
            "modelled (MuJoCo's M)"
        } else {
            "not modelled (MuJoCo's M with armature zeroed)"
        }
    );
    agreement.check(robot);
}

#[test]
fn ur5e_matches_mujoco() {
    compare_generic::<6, 6>("universal_robots_ur5e", "ur5e.xml");
}

#[test]
fn anymal_c_matches_mujoco() {
    compare_generic::<19, 18>("anybotics_anymal_c", "anymal_c.xml");
}

#[test]
fn h1_matches_mujoco() {
    compare_generic::<26, 25>("unitree_h1", "h1.xml");
}

#[test]
fn cassie_matches_mujoco_without_its_loop_closures() {
    let model = Model::from_mjcf_file(data_dir("agility_cassie").join("cassie.xml")).unwrap();
    // The four `connect` equalities close the legs' loops: symdyn models the
    // open tree and says so.
    let connects = model
        .warnings()
        .iter()
        .filter(|w| w.to_string().contains("connect"))
        .count();
    assert!(
        connects >= 1,
        "no warning names the connect equalities: {:?}",
        model.warnings()
    );
    compare_generic::<35, 32>("agility_cassie", "cassie.xml");
}

/// The generated code of the fixed-base UR5e (lowered and interpreted)
/// against MuJoCo: every leaf's pose, M, the bias, inverse and forward
/// dynamics.
#[test]
fn ur5e_generated_code_matches_mujoco() {
    let robot = "universal_robots_ur5e";
    let model = Model::from_mjcf_file(data_dir(robot).join("ur5e.xml")).unwrap();
    let reference = load_reference(robot);
    let map = CoordinateMap::new(&model, &reference);
    assert!(!model.is_floating());
    let g = reference.gravity;
    let opts = Options {
        tips: vec!["all".into()],
        gravity: [g.x, g.y, g.z],
        ..Options::default()
    };
    let lowered = lower(&model, &opts).unwrap();
    let eval = |name: &str, args: &[&[f64]]| {
        lowered
            .eval(name, args)
            .unwrap_or_else(|| panic!("no function {name}"))
    };
    let with_armature = armature_modelled(&model);
    let leaves: Vec<String> = model
        .links
        .iter()
        .filter(|l| l.is_leaf && l.body.is_some())
        .map(|l| l.link.clone())
        .collect();
    assert!(!leaves.is_empty());
    let mut agreement = Agreement::default();
    for (n, s) in reference.states.iter().enumerate() {
        let q = map.q(&model, &reference, &s.qpos);
        let t = map.t(&model, &reference, &s.qpos);
        let v = &t * &s.qvel;
        let (m_mj, inverse_mj, forward_mj) = if with_armature {
            (s.m.clone(), &s.inverse, &s.forward)
        } else {
            let m0 = &s.m - DMatrix::from_diagonal(&reference.armature);
            (m0, &s.inverse_armature0, &s.forward_armature0)
        };
        let poses: HashMap<String, RigidTransform> =
            reference_poses(&model, s).into_iter().collect();
        let (mut got, mut want) = (vec![], vec![]);
        for leaf in &leaves {
            // One tip: `fk`; several: `fk_<tip>` for each.
            let name = if leaves.len() == 1 {
                "fk".to_string()
            } else {
                format!("fk_{}", sanitize_ident(leaf))
            };
            let h = eval(&name, &[&q]);
            got.extend(h);
            want.extend(poses[leaf].to_homogeneous().iter().flatten());
        }
        agreement.record("leaf poses (generated fk)", n, rel(&got, &want));
        let m = eval("mass_matrix", &[&q]);
        let m_want = (&t * m_mj * t.transpose()).transpose(); // row-major
        agreement.record("M (generated)", n, rel(&m, m_want.as_slice()));
        let zero = vec![0.0; model.nv()];
        let bias = eval("inverse_dynamics", &[&q, v.as_slice(), &zero]);
        agreement.record(
            "C v + g (generated)",
            n,
            rel(&bias, (&t * &s.bias).as_slice()),
        );
        let a = &t * &s.qacc;
        let tau = eval("inverse_dynamics", &[&q, v.as_slice(), a.as_slice()]);
        agreement.record(
            "inverse dynamics (generated)",
            n,
            rel(&tau, (&t * inverse_mj).as_slice()),
        );
        let acc = eval(
            "forward_dynamics",
            &[&q, v.as_slice(), (&t * &s.tau).as_slice()],
        );
        agreement.record(
            "forward dynamics (generated)",
            n,
            rel(&acc, (&t * forward_mj).as_slice()),
        );
    }
    agreement.check(robot);
}

/// The velocity map's derivative: `d/dt (T v_mj) = T a_mj + Ṫ v_mj` along a
/// motion with MuJoCo's conventions (the orientation moving as
/// `Ṙ = R [ω]×`, `ω` in the body frame; the linear velocity, world frame,
/// changing by `a`), by central differences on every state of the floating
/// models.
#[test]
fn free_joint_velocity_map_derivative_matches_central_differences() {
    for (robot, file) in [
        ("anybotics_anymal_c", "anymal_c.xml"),
        ("agility_cassie", "cassie.xml"),
    ] {
        let reference = load_reference(robot);
        let free = reference
            .joints
            .iter()
            .find(|j| j.kind == MjKind::Free)
            .unwrap_or_else(|| panic!("{robot}/{file} has a free joint"));
        let (a, d) = (free.qposadr, free.dofadr);
        for s in &reference.states {
            let r0 = free_rotation(&s.qpos[a + 3..a + 7]);
            let v = Vector3::new(s.qvel[d], s.qvel[d + 1], s.qvel[d + 2]);
            let w = Vector3::new(s.qvel[d + 3], s.qvel[d + 4], s.qvel[d + 5]);
            let acc = Vector3::new(s.qacc[d], s.qacc[d + 1], s.qacc[d + 2]);
            // The base-frame linear velocity along the motion.
            let f = |t: f64| {
                let r = r0 * Rotation3::new(w * t).into_inner();
                r.transpose() * (v + acc * t)
            };
            let h = 1e-5;
            let numeric = (f(h) - f(-h)) / (2.0 * h);
            let analytic = r0.transpose() * acc - w.cross(&(r0.transpose() * v));
            let e = (numeric - analytic).norm() / analytic.norm();
            // Central differences: truncation h² |f'''| / 6 ≈ 1e-10, rounding 1e-16 / h.
            assert!(e < 1e-8, "{robot}: Ṫ v off by {e:e}");
        }
    }
}

/// The armature the reader puts in the model is MuJoCo's, dof by dof.
#[test]
fn armature_is_mujocos() {
    for (robot, file) in [
        ("universal_robots_ur5e", "ur5e.xml"),
        ("anybotics_anymal_c", "anymal_c.xml"),
        ("unitree_h1", "h1.xml"),
        ("agility_cassie", "cassie.xml"),
    ] {
        let model = Model::from_mjcf_file(data_dir(robot).join(file)).unwrap();
        let reference = load_reference(robot);
        let map = CoordinateMap::new(&model, &reference);
        let sym = DVector::from_vec(model.armature_diagonal());
        // T is orthogonal: v_mj = Tᵀ v_sym (the free joint has no armature).
        let t = map.t(&model, &reference, &reference.states[0].qpos);
        let mj = t.transpose() * sym;
        assert_eq!(
            mj, reference.armature,
            "{robot}: armature per dof, MuJoCo's order"
        );
    }
}
