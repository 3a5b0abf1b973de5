//! Joint models: what a joint contributes to the tree, independent of the
//! algorithm that uses it.
//!
//! As in Pinocchio, a joint is described by
//! - its sizes in the configuration and velocity vectors, `nq` and `nv`, and
//!   where its coordinates start, `idx_q` and `idx_v`;
//! - its configuration map `q_j ↦ M_j(q_j)`, the motion of the child frame
//!   relative to the joint frame ([`Joint::joint_motion`]);
//! - its motion subspace `S`, the body's velocity relative to its parent per
//!   unit joint velocity, in body coordinates ([`Joint::motion_subspace`]).
//!
//! The recursive algorithms touch joints only through these, so a new kind of
//! joint (a free-flyer root with `nq = 7, nv = 6`) is a new [`JointKind`], not
//! a change to each algorithm.
//!
//! A *mimic* joint ([`Joint::mimic`]) moves as its kind says, but has no
//! coordinates of its own (`nq = nv = 0`): its position is
//! `multiplier · q_source + offset`, its velocity `multiplier · v_source`.

use nalgebra::{Matrix3, Vector3};

use crate::error::{ModelError, ModelErrorKind};
use crate::inertia::Inertia;
use crate::model::Model;
use crate::spatial::Motion;
use crate::transform::RigidTransform;

/// The kinds of joint a [`Model`](crate::Model) can hold. Fixed joints are merged away.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the axis, bounded by limits.
    Revolute,
    /// Rotation about the axis, unbounded (one angle, not a cos/sin pair).
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// The free-flyer root of a floating-base model (Pinocchio's
    /// `JointModelFreeFlyer`): `q = [x y z, qx qy qz qw]`, the base position
    /// in the world frame and its orientation as a unit quaternion (`nq = 7`);
    /// `v = [vx vy vz, wx wy wz]`, the base's spatial velocity in the base
    /// frame, linear first (`nv = 6`). Not a URDF joint type: added at the
    /// root by [`Base::Floating`](crate::model::Base::Floating).
    FreeFlyer,
    /// A ball joint (Pinocchio's `JointModelSpherical`): `q = [qx qy qz qw]`,
    /// the child frame's orientation as a unit quaternion (`nq = 4`); `v` the
    /// angular velocity in the child frame (`nv = 3`). The axis is unused.
    Spherical,
    /// Motion in the joint frame's xy plane (Pinocchio's `JointModelPlanar`):
    /// `q = [x y, cos θ, sin θ]` (`nq = 4`, the angle as a unit complex number),
    /// `v = [vx vy ω]`, the linear velocity in the child frame and the rate
    /// about z (`nv = 3`). The plane normal is the joint frame's z axis.
    Planar,
}

impl JointKind {
    /// True for revolute and continuous joints.
    pub fn is_rotational(self) -> bool {
        matches!(self, JointKind::Revolute | JointKind::Continuous)
    }

    /// The URDF spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::FreeFlyer => "floating",
            JointKind::Spherical => "spherical",
            JointKind::Planar => "planar",
        }
    }

    /// Number of configuration coordinates.
    pub fn nq(self) -> usize {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => 1,
            JointKind::FreeFlyer => 7,
            JointKind::Spherical | JointKind::Planar => 4,
        }
    }

    /// Number of velocity coordinates (the joint's degrees of freedom).
    pub fn nv(self) -> usize {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => 1,
            JointKind::FreeFlyer => 6,
            JointKind::Spherical | JointKind::Planar => 3,
        }
    }

    /// The neutral configuration of one joint of this kind (Pinocchio's
    /// `neutral`): zeros, the identity quaternion `[0, 0, 0, 1]`, the angle
    /// `(cos, sin) = (1, 0)`.
    pub fn neutral(self) -> &'static [f64] {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => &[0.0],
            JointKind::FreeFlyer => &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            JointKind::Spherical => &[0.0, 0.0, 0.0, 1.0],
            JointKind::Planar => &[0.0, 0.0, 1.0, 0.0],
        }
    }
}

/// The constraint of a mimic joint: `q = multiplier · q_source + offset`,
/// where the source is an independent joint (chains of mimics are resolved
/// when the model is built).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the source joint in [`Model::joints`](crate::Model::joints).
    pub joint: usize,
    /// Index of the source's coordinate in `q`.
    pub idx_q: usize,
    /// Index of the source's coordinate in `v`.
    pub idx_v: usize,
    /// `multiplier` of the URDF (1 when not given).
    pub multiplier: f64,
    /// `offset` of the URDF (0 when not given), m or rad.
    pub offset: f64,
}

/// One moving joint and the body it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Index of the parent body, `None` for the root link.
    pub parent: Option<usize>,
    /// Index of the joint's first coordinate in the configuration vector `q`.
    pub idx_q: usize,
    /// Index of the joint's first coordinate in the velocity vector `v` (and
    /// in accelerations and generalised forces).
    pub idx_v: usize,
    /// Parent body frame → joint frame at `q = 0` (fixed joints in between folded in).
    pub origin: RigidTransform,
    /// Unit joint axis in the joint frame.
    pub axis: Vector3<f64>,
    /// Lower position limit; `-inf` when unbounded.
    pub lower: f64,
    /// Upper position limit; `+inf` when unbounded.
    pub upper: f64,
    /// Velocity limit from the URDF (`inf` when not given).
    pub velocity_limit: f64,
    /// Effort limit from the URDF (`inf` when not given).
    pub effort_limit: f64,
    /// Name of the URDF link this joint moves.
    pub child_link: String,
    /// Mass properties of the moved body (with rigidly attached links lumped in), body frame.
    pub inertia: Inertia,
    /// `Some` for a mimic joint, which then has no coordinates of its own.
    pub mimic: Option<Mimic>,
    /// Armature, kg·m² (rotational) or kg (prismatic), ≥ 0: an inertia added
    /// to the mass matrix's diagonal entry of each of the joint's degrees of
    /// freedom (MuJoCo's `armature`, a motor's rotor inertia reflected through
    /// its gearbox, `J_rotor · gear_ratio²`). It enters `M`, inverse dynamics
    /// (`τ += armature · q̈`), forward dynamics and the kinetic energy and
    /// momentum, not gravity or the bias forces. A mimic joint's armature acts
    /// on its source as `multiplier² · armature`. 0 for the free-flyer.
    pub armature: f64,
}

impl Joint {
    /// Number of configuration coordinates of its own (0 for a mimic joint).
    pub fn nq(&self) -> usize {
        if self.mimic.is_some() {
            0
        } else {
            self.kind.nq()
        }
    }

    /// Number of velocity coordinates of its own (0 for a mimic joint).
    pub fn nv(&self) -> usize {
        if self.mimic.is_some() {
            0
        } else {
            self.kind.nv()
        }
    }

    /// The joint's position in configuration `q`: its own coordinate, or
    /// `multiplier · q_source + offset` for a mimic joint.
    pub fn position(&self, q: &[f64]) -> f64 {
        match &self.mimic {
            Some(m) => m.multiplier * q[m.idx_q] + m.offset,
            None => q[self.idx_q],
        }
    }

    /// The joint's own coordinates in the configuration vector `q`.
    pub fn q_range(&self) -> core::ops::Range<usize> {
        self.idx_q..self.idx_q + self.nq()
    }

    /// The joint's own coordinates in the velocity vector `v`.
    pub fn v_range(&self) -> core::ops::Range<usize> {
        self.idx_v..self.idx_v + self.nv()
    }

    /// The configuration map: joint frame → body frame for the joint's own
    /// coordinates `q_j` (`nq` of them): a rotation about, or a translation
    /// along, the axis; for the free-flyer, the base pose (the quaternion
    /// taken as given, not normalised: see [`quaternion_to_rotation`]).
    pub fn joint_motion(&self, q_j: &[f64]) -> RigidTransform {
        match self.kind {
            JointKind::FreeFlyer => RigidTransform {
                rotation: quaternion_to_rotation(&[q_j[3], q_j[4], q_j[5], q_j[6]]),
                translation: Vector3::new(q_j[0], q_j[1], q_j[2]),
            },
            JointKind::Prismatic => RigidTransform {
                rotation: Matrix3::identity(),
                translation: self.axis * q_j[0],
            },
            JointKind::Revolute | JointKind::Continuous => RigidTransform {
                rotation: axis_angle(&self.axis, q_j[0]),
                translation: Vector3::zeros(),
            },
            JointKind::Spherical => RigidTransform {
                rotation: quaternion_to_rotation(&[q_j[0], q_j[1], q_j[2], q_j[3]]),
                translation: Vector3::zeros(),
            },
            JointKind::Planar => RigidTransform {
                rotation: Matrix3::new(q_j[2], -q_j[3], 0.0, q_j[3], q_j[2], 0.0, 0.0, 0.0, 1.0),
                translation: Vector3::new(q_j[0], q_j[1], 0.0),
            },
        }
    }

    /// `parent body frame → body frame` in configuration `q` (the whole
    /// configuration vector; the joint reads its own coordinates).
    pub fn transform(&self, q: &[f64]) -> RigidTransform {
        let motion = if self.kind.nq() == 1 {
            self.joint_motion(&[self.position(q)])
        } else {
            self.joint_motion(&q[self.q_range()])
        };
        self.origin.compose(&motion)
    }

    /// The joint's motion subspace `S` in body coordinates: the body's
    /// velocity relative to its parent per unit `q̇`. `(a, 0)` for a rotational
    /// joint, `(0, a)` for a prismatic one, `a` the unit axis. It is constant,
    /// because the axis is fixed in the frame the joint moves.
    ///
    /// # Panics
    /// For the free-flyer, whose subspace has six columns: see
    /// [`Joint::motion_column`].
    pub fn motion_subspace(&self) -> Motion {
        assert!(
            self.kind.nv() == 1,
            "a joint with several motion columns: use Joint::motion_column"
        );
        if self.kind.is_rotational() {
            Motion::new(self.axis, Vector3::zeros())
        } else {
            Motion::new(Vector3::zeros(), self.axis)
        }
    }
}

impl Joint {
    /// Column `k < kind.nv()` of the motion subspace `S` (body coordinates):
    /// [`Joint::motion_subspace`] for a one-degree-of-freedom joint; for the
    /// free-flyer `S = 1₆` in the velocity order `[v, ω]`, so columns 0–2 are
    /// unit linear motions and 3–5 unit angular ones.
    pub fn motion_column(&self, k: usize) -> Motion {
        match self.kind {
            JointKind::FreeFlyer => {
                let mut e = Vector3::zeros();
                e[k % 3] = 1.0;
                if k < 3 {
                    Motion::new(Vector3::zeros(), e)
                } else {
                    Motion::new(e, Vector3::zeros())
                }
            }
            JointKind::Spherical => {
                let mut e = Vector3::zeros();
                e[k] = 1.0;
                Motion::new(e, Vector3::zeros())
            }
            JointKind::Planar => match k {
                2 => Motion::new(Vector3::z(), Vector3::zeros()),
                _ => {
                    let mut e = Vector3::zeros();
                    e[k] = 1.0;
                    Motion::new(Vector3::zeros(), e)
                }
            },
            _ => self.motion_subspace(),
        }
    }
}

impl Model {
    /// Sets the armature of the moving joint called `joint` ([`Joint::armature`],
    /// kg·m² for a rotational joint, kg for a prismatic one): a reflected rotor
    /// inertia added to `M`'s diagonal entry of each of its degrees of freedom.
    /// A mimic joint's armature acts on its source as `multiplier² · value`.
    ///
    /// # Errors
    /// [`ModelErrorKind::UnknownJoint`] when no moving joint has that name
    /// (fixed joints are merged away; the message names the nearest moving
    /// joint) or it is the free-flyer, which has no armature;
    /// [`ModelErrorKind::NonFinite`] or [`ModelErrorKind::Armature`] for a
    /// value that is not finite or negative.
    pub fn set_armature(&mut self, joint: &str, value: f64) -> Result<(), ModelError> {
        let element = format!("joint \"{}\"", joint.escape_debug());
        let err = |kind, problem: String| ModelError::new(&self.source, &element, kind, problem);
        let Some(i) = self.joints.iter().position(|j| j.name == joint) else {
            let names: Vec<&str> = self
                .joints
                .iter()
                .filter(|j| j.kind != JointKind::FreeFlyer)
                .map(|j| j.name.as_str())
                .collect();
            let problem = match nearest(joint, &names) {
                Some(near) => format!(
                    "no such moving joint; the nearest is \"{}\" (moving joints: {})",
                    near.escape_debug(),
                    crate::builder::name_list(names.iter().copied())
                ),
                None => "no such moving joint; the model has none".to_string(),
            };
            return Err(err(ModelErrorKind::UnknownJoint, problem));
        };
        if self.joints[i].kind == JointKind::FreeFlyer {
            let problem = "is the free-flyer of the floating base, which has no armature".into();
            return Err(err(ModelErrorKind::UnknownJoint, problem));
        }
        if !value.is_finite() {
            return Err(err(
                ModelErrorKind::NonFinite,
                "its armature is not finite".into(),
            ));
        }
        if value < 0.0 {
            let problem = format!("its armature is {value}; armature cannot be negative");
            return Err(err(ModelErrorKind::Armature, problem));
        }
        self.joints[i].armature = value;
        Ok(())
    }

    /// What the armature adds to `M`'s diagonal, one entry per velocity
    /// coordinate: each joint's armature on its own coordinates, and a mimic
    /// joint's `multiplier² · armature` on its source's (`M_r = Sᵀ M S`).
    pub fn armature_diagonal(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.nv()];
        for j in &self.joints {
            match &j.mimic {
                Some(m) => d[m.idx_v] += m.multiplier * m.multiplier * j.armature,
                None => {
                    for k in j.v_range() {
                        d[k] += j.armature;
                    }
                }
            }
        }
        d
    }

    /// True when some joint has an armature.
    pub fn has_armature(&self) -> bool {
        self.joints.iter().any(|j| j.armature != 0.0)
    }
}

/// The name in `names` nearest to `name` by edit distance (case-insensitive;
/// the first of equals), `None` when `names` is empty.
pub(crate) fn nearest<'a>(name: &str, names: &[&'a str]) -> Option<&'a str> {
    let lower = name.to_lowercase();
    names
        .iter()
        .copied()
        .min_by_key(|n| edit_distance(&lower, &n.to_lowercase()))
}

/// Levenshtein distance over characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (diag + usize::from(ca != cb)).min(up + 1).min(row[j] + 1);
            diag = up;
        }
    }
    row[b.len()]
}

/// The rotation matrix of the quaternion `[qx, qy, qz, qw]` by the unit
/// formula (`R = 1 + 2w[u]× + 2[u]×²`, written out as Eigen's
/// `toRotationMatrix`), without normalising: the input is taken as given, as
/// in Pinocchio. A quaternion of norm `s` gives `R` off the rotation group by
/// `O(s² − 1)`; keep it unit with `integrate`. No branch, so generated code
/// does the same.
pub fn quaternion_to_rotation(quat: &[f64; 4]) -> Matrix3<f64> {
    let [x, y, z, w] = *quat;
    let (tx, ty, tz) = (2.0 * x, 2.0 * y, 2.0 * z);
    let (twx, twy, twz) = (tx * w, ty * w, tz * w);
    let (txx, txy, txz) = (tx * x, ty * x, tz * x);
    let (tyy, tyz, tzz) = (ty * y, tz * y, tz * z);
    Matrix3::new(
        1.0 - (tyy + tzz),
        txy - twz,
        txz + twy,
        txy + twz,
        1.0 - (txx + tzz),
        tyz - twx,
        txz - twy,
        tyz + twx,
        1.0 - (txx + tyy),
    )
}

/// Rotation by `angle` about the unit vector `axis`:
/// `R = a aᵀ + cos θ (1 − a aᵀ) + sin θ [a]×` (Rodrigues).
pub fn axis_angle(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let aat = axis * axis.transpose();
    aat + (Matrix3::identity() - aat) * c + axis.cross_matrix() * s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Base, JointSpec, ModelBuilder};

    fn two_joints(base: Base) -> Model {
        let mut b = ModelBuilder::new("arm");
        b.add_link("base", Inertia::zero()).unwrap();
        let one = Inertia {
            mass: 1.0,
            ..Inertia::zero()
        };
        let t = RigidTransform::identity();
        let shoulder = JointSpec::new("shoulder", JointKind::Revolute, Vector3::z());
        b.add_body(Some("base".into()), t, shoulder, "upper", one)
            .unwrap();
        let elbow = JointSpec {
            mimic: Some(crate::builder::MimicSpec {
                joint: "shoulder".into(),
                multiplier: -3.0,
                offset: 0.1,
            }),
            ..JointSpec::new("elbow", JointKind::Revolute, Vector3::z())
        };
        b.add_body(Some("upper".into()), t, elbow, "fore", one)
            .unwrap();
        b.finish(base).unwrap()
    }

    #[test]
    fn set_armature_checks_and_reflects_mimics() {
        let mut model = two_joints(Base::Fixed);
        assert!(!model.has_armature());
        model.set_armature("shoulder", 0.5).unwrap();
        model.set_armature("elbow", 0.25).unwrap();
        assert_eq!(model.joints[0].armature, 0.5);
        // The mimic's armature lands on its source, times multiplier².
        assert_eq!(model.armature_diagonal(), vec![0.5 + 9.0 * 0.25]);

        let err = model.set_armature("elbw", 1.0).unwrap_err();
        assert_eq!(err.kind, ModelErrorKind::UnknownJoint);
        assert_eq!(
            err.to_string(),
            "arm: joint \"elbw\": no such moving joint; the nearest is \"elbow\" (moving joints: \"shoulder\", \"elbow\")"
        );
        let err = model.set_armature("shoulder", -1.0).unwrap_err();
        assert_eq!(err.kind, ModelErrorKind::Armature);
        assert_eq!(
            err.to_string(),
            "arm: joint \"shoulder\": its armature is -1; armature cannot be negative"
        );
        let err = model.set_armature("shoulder", f64::NAN).unwrap_err();
        assert_eq!(err.kind, ModelErrorKind::NonFinite);
        assert_eq!(
            model.joints[0].armature, 0.5,
            "a refused value changes nothing"
        );

        let mut floating = two_joints(Base::Floating);
        let err = floating.set_armature("root_joint", 1.0).unwrap_err();
        assert!(err.to_string().contains("free-flyer"), "{err}");
        floating.set_armature("shoulder", 2.0).unwrap();
        assert_eq!(
            floating.armature_diagonal(),
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]
        );
    }

    #[test]
    fn nearest_names() {
        assert_eq!(
            nearest("Elbo", &["shoulder", "elbow", "wrist"]),
            Some("elbow")
        );
        assert_eq!(nearest("x", &[]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
