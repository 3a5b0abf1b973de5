//! Random robots for property tests (cargo feature `testing`).
//!
//! [`random_urdf`] writes a random but valid URDF robot as text, so that the
//! tests exercise the whole path a user's robot takes (parsing, fixed-joint
//! merging, axis normalisation) rather than a hand-built [`Model`]:
//!
//! - chains or trees of `1..` moving joints (revolute, continuous, prismatic),
//!   with fixed joints interleaved anywhere, including before the first moving
//!   joint and after the last;
//! - joint axes neither unit nor (usually) aligned with a coordinate axis;
//! - joint origins with random `xyz` and `rpy`;
//! - on every link a random physical inertia: mass in a range, centre of mass
//!   and inertial frame orientation random, and a full (non-diagonal)
//!   rotational inertia, built as a rotated solid box so that it is positive
//!   definite and obeys the triangle inequality.
//!
//! Everything is drawn from the caller's RNG, so a fixed seed ([`rng`])
//! reproduces a robot exactly. (The runtime's `dispatch_dof!` reaches
//! const-generic code from a run-time DoF.)
//!
//! ```
//! use symdyn_model::testing::{random_model, rng, RandomRobotSpec};
//! let mut r = rng(7);
//! let model = random_model(&mut r, &RandomRobotSpec::tree(5));
//! assert_eq!(model.dof(), 5);
//! ```

use core::f64::consts::PI;
use core::fmt::Write;

use nalgebra::{Matrix3, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::inertia::Inertia;
use crate::model::Model;
use crate::transform::RigidTransform;

/// The RNG the tests use: ChaCha8 from a fixed seed, the same on every platform.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The shape of the kinematic tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Topology {
    /// Every joint's parent is the link created just before it.
    Chain,
    /// Every joint's parent is a link drawn uniformly from those created so far.
    Tree,
}

/// What kind of random robot [`random_urdf`] writes.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomRobotSpec {
    /// Number of moving joints (the model's DoF).
    pub dof: usize,
    /// Chain or tree.
    pub topology: Topology,
    /// Chance, before each moving joint and once after the last, of a fixed
    /// joint (repeated while the coin keeps coming up, so fixed joints chain).
    pub fixed_joint_probability: f64,
    /// Link masses are drawn uniformly from this range, kg.
    pub mass_range: (f64, f64),
    /// When true, links without children get no `<inertial>` (mass 0), as
    /// tool frames in real URDFs do; the mass matrix may then be singular.
    pub massless_leaves: bool,
}

impl RandomRobotSpec {
    /// A chain of `dof` moving joints with the default options.
    pub fn chain(dof: usize) -> Self {
        Self {
            dof,
            topology: Topology::Chain,
            fixed_joint_probability: 0.3,
            mass_range: (0.1, 3.0),
            massless_leaves: false,
        }
    }

    /// A tree of `dof` moving joints with the default options.
    pub fn tree(dof: usize) -> Self {
        Self {
            topology: Topology::Tree,
            ..Self::chain(dof)
        }
    }
}

/// A random robot as URDF text; see the [module docs](self).
pub fn random_urdf<R: Rng + ?Sized>(rng: &mut R, spec: &RandomRobotSpec) -> String {
    let mut tree = UrdfTree {
        links: vec!["base".into()],
        has_child: vec![false],
        joints: String::new(),
        moving: 0,
        fixed: 0,
    };
    for _ in 0..spec.dof {
        tree.maybe_fixed(rng, spec);
        let kind = ["revolute", "continuous", "prismatic"][rng.random_range(0..3)];
        tree.add_joint(rng, spec, Some(kind));
    }
    tree.maybe_fixed(rng, spec);

    let mut urdf = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n");
    for (link, &parent) in tree.links.iter().zip(tree.has_child.iter()) {
        if spec.massless_leaves && !parent {
            let _ = writeln!(urdf, "  <link name=\"{link}\"/>");
        } else {
            let _ = writeln!(
                urdf,
                "  <link name=\"{link}\">\n{}  </link>",
                random_inertial(rng, spec.mass_range)
            );
        }
    }
    urdf.push_str(&tree.joints);
    urdf.push_str("</robot>\n");
    urdf
}

/// The links and joints written so far.
struct UrdfTree {
    links: Vec<String>,
    has_child: Vec<bool>,
    joints: String,
    moving: usize,
    fixed: usize,
}

impl UrdfTree {
    /// Fixed joints while a coin with `spec.fixed_joint_probability` says so.
    fn maybe_fixed<R: Rng + ?Sized>(&mut self, rng: &mut R, spec: &RandomRobotSpec) {
        while rng.random_bool(spec.fixed_joint_probability) {
            self.add_joint(rng, spec, None);
        }
    }

    /// A joint of `kind` (`None` for fixed) and its child link.
    fn add_joint<R: Rng + ?Sized>(
        &mut self,
        rng: &mut R,
        spec: &RandomRobotSpec,
        kind: Option<&str>,
    ) {
        let parent = match spec.topology {
            Topology::Chain => self.links.len() - 1,
            Topology::Tree => rng.random_range(0..self.links.len()),
        };
        let (name, child) = match kind {
            None => {
                self.fixed += 1;
                (
                    format!("fixed{}", self.fixed),
                    format!("frame{}", self.fixed),
                )
            }
            Some(_) => {
                self.moving += 1;
                (format!("j{}", self.moving), format!("link{}", self.moving))
            }
        };
        self.has_child[parent] = true;
        let (rpy, xyz) = random_origin(rng, 0.4);
        let j = &mut self.joints;
        let _ = write!(
            j,
            "  <joint name=\"{name}\" type=\"{}\">\n    <parent link=\"{}\"/><child link=\"{child}\"/>\n    <origin xyz=\"{}\" rpy=\"{}\"/>\n",
            kind.unwrap_or("fixed"),
            self.links[parent],
            triple(xyz),
            triple(rpy),
        );
        if let Some(kind) = kind {
            let _ = writeln!(j, "    <axis xyz=\"{}\"/>", triple(random_axis(rng)));
            let (lo, hi) = if kind == "prismatic" {
                (-1.0, 1.0)
            } else {
                (-PI, PI)
            };
            if kind != "continuous" {
                let _ = writeln!(
                    j,
                    "    <limit lower=\"{lo}\" upper=\"{hi}\" effort=\"10\" velocity=\"2\"/>"
                );
            }
        }
        j.push_str("  </joint>\n");
        self.links.push(child);
        self.has_child.push(false);
    }
}

/// [`random_urdf`], loaded.
///
/// # Panics
/// If the URDF does not load, which is a bug of this module; the message
/// holds the URDF text.
pub fn random_model<R: Rng + ?Sized>(rng: &mut R, spec: &RandomRobotSpec) -> Model {
    let urdf = random_urdf(rng, spec);
    Model::from_urdf_str(&urdf, "<random>")
        .unwrap_or_else(|e| panic!("random URDF does not load: {e}\n{urdf}"))
}

/// [`random_urdf`], loaded with a floating base ([`crate::Base::Floating`]):
/// the random tree on a free-flyer, the root link (with its mass) body 0.
///
/// # Panics
/// As [`random_model`].
pub fn random_floating_model<R: Rng + ?Sized>(rng: &mut R, spec: &RandomRobotSpec) -> Model {
    let urdf = random_urdf(rng, spec);
    Model::from_urdf_str_with_base(&urdf, "<random>", crate::Base::Floating)
        .unwrap_or_else(|e| panic!("random URDF does not load: {e}\n{urdf}"))
}

/// A random configuration of `model` (length `nq`): joint coordinates uniform
/// in `[−half_width, half_width]`; for a free-flyer, a position in the same
/// range and a uniformly random unit quaternion (a normalised Gaussian 4-vector).
pub fn random_configuration<R: Rng + ?Sized>(
    rng: &mut R,
    model: &Model,
    half_width: f64,
) -> Vec<f64> {
    let mut q: Vec<f64> = (0..model.nq())
        .map(|_| rng.random_range(-half_width..=half_width))
        .collect();
    for j in &model.joints {
        if j.kind == crate::JointKind::FreeFlyer {
            // Box–Muller: four standard normals, so the direction is uniform on S³.
            let mut quat = [0.0; 4];
            for pair in quat.chunks_mut(2) {
                let u1: f64 = rng.random_range(f64::EPSILON..1.0);
                let u2: f64 = rng.random_range(0.0..1.0);
                let r = (-2.0 * u1.ln()).sqrt();
                let t = 2.0 * PI * u2;
                pair[0] = r * t.cos();
                pair[1] = r * t.sin();
            }
            let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            for (k, x) in quat.iter().enumerate() {
                q[j.idx_q + 3 + k] = x / n;
            }
        }
    }
    q
}

/// A vector with entries uniform in `[−half_width, half_width]`.
pub fn random_vector<R: Rng + ?Sized, const N: usize>(
    rng: &mut R,
    half_width: f64,
) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|_, _| rng.random_range(-half_width..=half_width))
}

/// `x y z` with `{}` formatting, which prints the shortest text that parses
/// back to the same `f64`: the URDF holds exactly the numbers drawn.
fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

/// Random `(rpy, xyz)`; one time in five the rotation is left out, so that
/// exact identity origins are exercised too.
fn random_origin<R: Rng + ?Sized>(rng: &mut R, reach: f64) -> ([f64; 3], [f64; 3]) {
    let xyz = [(); 3].map(|_| rng.random_range(-reach..=reach));
    let rpy = if rng.random_bool(0.2) {
        [0.0; 3]
    } else {
        [(); 3].map(|_| rng.random_range(-PI..=PI))
    };
    (rpy, xyz)
}

/// A joint axis of random, non-unit length: usually a random direction, one
/// time in four a (signed, scaled) coordinate axis as real URDFs write them.
fn random_axis<R: Rng + ?Sized>(rng: &mut R) -> [f64; 3] {
    let scale = rng.random_range(0.3..3.0);
    if rng.random_bool(0.25) {
        let mut a = [0.0; 3];
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        a[rng.random_range(0..3)] = sign * scale;
        return a;
    }
    loop {
        let a: [f64; 3] = [(); 3].map(|_| rng.random_range(-1.0..=1.0));
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        // Keep the direction well defined; rejection keeps it uniform.
        if (0.2..=1.0).contains(&n) {
            return a.map(|x| x * scale / n);
        }
    }
}

/// The rotational inertia of a solid box of mass `m`, random size, in a
/// random orientation: physical, and a box's principal moments satisfy the
/// triangle inequality with margin.
fn random_box<R: Rng + ?Sized>(rng: &mut R, m: f64) -> Matrix3<f64> {
    let [a, b, c] = [(); 3].map(|_| rng.random_range(0.02..0.4));
    let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
    ));
    let spin = [(); 3].map(|_| rng.random_range(-PI..=PI));
    let r = RigidTransform::from_rpy_xyz(spin, [0.0; 3]).rotation;
    r * d * r.transpose()
}

/// A random physical body: mass in `[lo, hi]`, centre of mass within 0.2 m
/// of the body origin on each axis, a rotated solid-box inertia (as in the
/// random URDFs), for tests that give a model other parameters.
pub fn random_inertia<R: Rng + ?Sized>(rng: &mut R, (lo, hi): (f64, f64)) -> Inertia {
    let mass = rng.random_range(lo..=hi);
    let inertia = random_box(rng, mass);
    let com = nalgebra::Vector3::from_fn(|_, _| rng.random_range(-0.2..=0.2));
    Inertia { mass, com, inertia }
}

/// An `<inertial>` element: a solid box of random size and mass, rotated by a
/// random rotation inside a random inertial frame.
fn random_inertial<R: Rng + ?Sized>(rng: &mut R, (lo, hi): (f64, f64)) -> String {
    let m = rng.random_range(lo..=hi);
    let i = random_box(rng, m);
    let (rpy, xyz) = random_origin(rng, 0.2);
    format!(
        "    <inertial>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      <mass value=\"{m}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n",
        triple(xyz),
        triple(rpy),
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)],
    )
}

/// Calls a const-generic function with `N` equal to a run-time DoF in `1..=16`:
/// `dispatch_dof!(model.dof(), check::<N>(&model, &mut rng))` becomes a
/// `match` over `N`. Any other DoF panics, naming it.
#[macro_export]
macro_rules! dispatch_dof {
    ($dof:expr, $f:ident :: <N> ( $($arg:expr),* $(,)? )) => {
        match $dof {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            9 => $f::<9>($($arg),*),
            10 => $f::<10>($($arg),*),
            11 => $f::<11>($($arg),*),
            12 => $f::<12>($($arg),*),
            13 => $f::<13>($($arg),*),
            14 => $f::<14>($($arg),*),
            15 => $f::<15>($($arg),*),
            16 => $f::<16>($($arg),*),
            n => panic!("dispatch_dof!: DoF {n} is outside 1..=16"),
        }
    };
}

/// [`dispatch_dof!`] for a floating base: calls `f::<NQ, NV>` with
/// `NQ = 7 + n`, `NV = 6 + n` for a run-time number of joints `n` in `1..=6`:
/// `dispatch_floating!(joints, check::<NQ, NV>(&model, &mut rng))`.
#[macro_export]
macro_rules! dispatch_floating {
    ($joints:expr, $f:ident :: <NQ, NV> ( $($arg:expr),* $(,)? )) => {
        match $joints {
            1 => $f::<8, 7>($($arg),*),
            2 => $f::<9, 8>($($arg),*),
            3 => $f::<10, 9>($($arg),*),
            4 => $f::<11, 10>($($arg),*),
            5 => $f::<12, 11>($($arg),*),
            6 => $f::<13, 12>($($arg),*),
            n => panic!("dispatch_floating!: {n} joints is outside 1..=6"),
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_robots_load_with_the_requested_dof() {
        let mut r = rng(1);
        for dof in 1..=8 {
            for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
                let model = random_model(&mut r, &spec);
                assert_eq!(model.dof(), dof);
                if spec.topology == Topology::Chain {
                    for (i, j) in model.joints.iter().enumerate() {
                        assert_eq!(j.parent, i.checked_sub(1));
                    }
                }
            }
        }
    }

    #[test]
    fn same_seed_same_robot() {
        let spec = RandomRobotSpec::tree(6);
        assert_eq!(
            random_urdf(&mut rng(3), &spec),
            random_urdf(&mut rng(3), &spec)
        );
    }
}
