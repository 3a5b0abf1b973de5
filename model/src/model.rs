//! The kinematic tree of a robot, as both the generator and the generic
//! algorithms see it.
//!
//! A [`Model`] is built once from a URDF or MJCF file ([`Model::from_file`])
//! and never changes afterwards. Fixed joints are merged away: every body of the
//! model is moved by exactly one joint, so joints and bodies share one index
//! `0..bodies()`, in depth-first order from the root link (URDF child order).
//! Body `i` is the child link of joint `i` with the links rigidly attached
//! below it lumped in; its frame is joint `i`'s frame after the joint's motion.
//!
//! Coordinates are indexed separately, as in Pinocchio: joint `i` owns
//! `q[idx_q..idx_q + nq]` and `v[idx_v..idx_v + nv]` (see [`crate::joint`]).
//! Every URDF joint kind has `nq = nv = 1`, so for a fixed base the three
//! indices coincide; a floating base ([`Base::Floating`]) adds a free-flyer
//! (`nq = 7`, `nv = 6`) as joint 0, and algorithms read a joint's
//! coordinates through `idx_q`/`idx_v`.

use std::collections::HashMap;
use std::path::Path;

use crate::error::{ModelError, ModelErrorKind, ModelWarning};
use crate::joint::{Joint, JointKind};
use crate::transform::RigidTransform;
/// What the root link is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Base {
    /// Bolted to the world: the root link is the frame of every pose and has
    /// no coordinates.
    #[default]
    Fixed,
    /// Free in space: a free-flyer joint ([`JointKind::FreeFlyer`], named
    /// `root_joint` as in Pinocchio) moves the root link, which becomes body
    /// 0 with the mass of the root link and of every link fixed to it. Poses
    /// are then in the world frame, `q` starts with `[x y z, qx qy qz qw]`
    /// and `v` with the base's spatial velocity in the base frame `[v, ω]`.
    Floating,
}

/// Where a URDF link sits in the model: on which body, at which offset.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFrame {
    /// The URDF link name.
    pub link: String,
    /// The body the link is rigidly attached to; `None` for the root link and
    /// links fixed to it.
    pub body: Option<usize>,
    /// Body frame → link frame.
    pub offset: RigidTransform,
    /// True when no joint has this link as parent.
    pub is_leaf: bool,
}

/// A robot's kinematic tree with fixed joints merged; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The URDF robot name.
    pub name: String,
    /// Where the model came from (a file path, or `<string>`), for messages.
    pub source: String,
    /// The root link; the base frame of every pose.
    pub root_link: String,
    /// Moving joints in depth-first order; joint `i` moves body `i`.
    pub joints: Vec<Joint>,
    /// Every URDF link, in depth-first order.
    pub links: Vec<LinkFrame>,
    /// What loading tolerated (see [`Model::warnings`]).
    pub warnings: Vec<ModelWarning>,
}

impl Model {
    /// Flaws that loading tolerated, one per offending element, in file
    /// order: inertias that are not physical (beyond rounding noise, which
    /// is not even a warning) and `<mimic>` elements of fixed joints. The
    /// model uses the values as given, as Pinocchio and Drake do.
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// The model, or the first warning as an error: strict loading, for
    /// pipelines that must not accept a flawed file.
    pub fn refuse_warnings(self) -> Result<Self, ModelError> {
        match self.warnings.first() {
            Some(w) => Err(w.clone().into()),
            None => Ok(self),
        }
    }

    /// Degrees of freedom: the length of the velocity vector, [`Model::nv`].
    pub fn dof(&self) -> usize {
        self.nv()
    }

    /// Length of the configuration vector `q`: the joints' `nq` summed.
    pub fn nq(&self) -> usize {
        self.joints.last().map_or(0, |j| j.idx_q + j.nq())
    }

    /// Length of the velocity vector `v` (and of accelerations and
    /// generalised forces): the joints' `nv` summed.
    pub fn nv(&self) -> usize {
        self.joints.last().map_or(0, |j| j.idx_v + j.nv())
    }

    /// Number of moving bodies: one per joint (fixed joints merged).
    pub fn bodies(&self) -> usize {
        self.joints.len()
    }

    /// Loads and validates a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            ModelError::new(
                &source,
                "file",
                ModelErrorKind::Io,
                format!("cannot read: {e}"),
            )
        })?;
        Self::from_urdf_str(&text, &source)
    }

    /// Parses and validates URDF text; `source` names it in error messages.
    pub fn from_urdf_str(text: &str, source: &str) -> Result<Self, ModelError> {
        crate::urdf::build_model_with(text, source, Base::Fixed)
    }

    /// [`Model::from_urdf_str`] with the given base: [`Base::Floating`] adds a
    /// free-flyer at the root link.
    pub fn from_urdf_str_with_base(
        text: &str,
        source: &str,
        base: Base,
    ) -> Result<Self, ModelError> {
        crate::urdf::build_model_with(text, source, base)
    }

    /// [`Model::from_urdf_file`] with the given base.
    pub fn from_urdf_file_with_base(
        path: impl AsRef<Path>,
        base: Base,
    ) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            ModelError::new(
                &source,
                "file",
                ModelErrorKind::Io,
                format!("cannot read: {e}"),
            )
        })?;
        Self::from_urdf_str_with_base(&text, &source, base)
    }

    /// Loads and validates a robot file, URDF or MJCF, told apart by the
    /// root element (`<mujoco>` is MJCF, anything else is read as URDF), so
    /// that every tool that takes a robot file takes both.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Self::from_file_inner(path.as_ref(), None)
    }

    /// [`Model::from_file`] with the given base. For MJCF a free joint in
    /// the file already makes the base floating; [`Base::Floating`] adds a
    /// free-flyer to a model without one, as for URDF.
    pub fn from_file_with_base(path: impl AsRef<Path>, base: Base) -> Result<Self, ModelError> {
        Self::from_file_inner(path.as_ref(), Some(base))
    }

    fn from_file_inner(path: &Path, base: Option<Base>) -> Result<Self, ModelError> {
        let source = path.display().to_string();
        let text = read(path, &source)?;
        let base = base.unwrap_or_default();
        if crate::mjcf::is_mjcf(&text) {
            crate::mjcf::build_model(&text, &source, &dir_of(path), base)
        } else {
            crate::urdf::build_model_with(&text, &source, base)
        }
    }

    /// Loads and validates an MJCF (MuJoCo XML) file; includes and meshes
    /// are found relative to its directory (and `<compiler meshdir>`).
    pub fn from_mjcf_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Self::from_mjcf_file_with_base(path, Base::Fixed)
    }

    /// [`Model::from_mjcf_file`] with the given base: [`Base::Floating`]
    /// adds a free-flyer when the file has no free joint of its own.
    pub fn from_mjcf_file_with_base(
        path: impl AsRef<Path>,
        base: Base,
    ) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let text = read(path, &source)?;
        crate::mjcf::build_model(&text, &source, &dir_of(path), base)
    }

    /// Parses and validates MJCF text; `source` names it in messages, and
    /// its directory (the current one for a bare name) is where `<include>`
    /// files and meshes are looked for.
    ///
    /// The file decides the base: a free joint at a child of the world body
    /// makes it floating (that body the root link, the free joint
    /// [`JointKind::FreeFlyer`] under the file's name). Otherwise the base is
    /// fixed; the root link is the world (`world`), or the world body's only
    /// child when that body has no joint and sits at the world origin.
    ///
    /// Joint coordinates are MuJoCo's `qpos`: a hinge or slide measures from
    /// its `ref`; a hinge is [`JointKind::Revolute`] when limited
    /// (`limited`, or a `range` under `autolimits`), else
    /// [`JointKind::Continuous`]; a ball joint is [`JointKind::Spherical`]
    /// (`q = [x y z w]`, MuJoCo's `[w x y z]` reordered). A body with several
    /// joints, or a joint away from the body origin, gets massless links
    /// named `BODY:JOINT` between them. Bodies without `<inertial>` take
    /// their mass from their geoms as MuJoCo's compiler does: solid
    /// primitives (with `fromto`), and STL or OBJ meshes as MuJoCo's default
    /// `legacy` mesh inertia; a mesh file that cannot be read is then an
    /// error naming the body. A linear `<equality><joint>` makes `joint1` a
    /// mimic of `joint2`. Tendons, actuators, sensors, contacts, keyframes
    /// and the other equality constraints are not part of the rigid-body
    /// model: each kind is one warning ([`Model::warnings`]).
    ///
    /// ```
    /// use symdyn_model::{JointKind, Model};
    /// let xml = r#"<mujoco model="pendulum">
    ///   <worldbody>
    ///     <body name="arm" pos="0 0 1">
    ///       <joint name="hinge" axis="0 1 0" range="-90 90"/>
    ///       <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.02"/>
    ///     </body>
    ///   </worldbody>
    ///   <actuator><motor joint="hinge"/></actuator>
    /// </mujoco>"#;
    /// let model = Model::from_mjcf_str(xml, "pendulum.xml")?;
    /// assert_eq!(model.nv(), 1);
    /// let hinge = &model.joints[0];
    /// assert_eq!(hinge.kind, JointKind::Revolute); // limited by its range (degrees by default)
    /// assert!((hinge.upper - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    /// assert!(hinge.inertia.mass > 0.0); // from the capsule, density 1000
    /// assert_eq!(model.warnings().len(), 1); // the actuator, ignored
    /// # Ok::<(), symdyn_model::ModelError>(())
    /// ```
    pub fn from_mjcf_str(text: &str, source: &str) -> Result<Self, ModelError> {
        Self::from_mjcf_str_with_base(text, source, Base::Fixed)
    }

    /// [`Model::from_mjcf_str`] with the given base.
    pub fn from_mjcf_str_with_base(
        text: &str,
        source: &str,
        base: Base,
    ) -> Result<Self, ModelError> {
        crate::mjcf::build_model(text, source, &dir_of(Path::new(source)), base)
    }

    /// The base: floating when joint 0 is a free-flyer.
    pub fn base(&self) -> Base {
        match self.joints.first() {
            Some(j) if j.kind == JointKind::FreeFlyer => Base::Floating,
            _ => Base::Fixed,
        }
    }

    /// True for a floating-base model ([`Base::Floating`]).
    pub fn is_floating(&self) -> bool {
        self.base() == Base::Floating
    }

    /// Total mass of the moving bodies (of the whole robot when floating).
    pub fn total_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.inertia.mass).sum()
    }

    /// The neutral configuration (Pinocchio's `neutral`): zeros, with the
    /// identity quaternion `[0, 0, 0, 1]` for a free-flyer or a ball joint
    /// ([`JointKind::neutral`]).
    pub fn neutral(&self) -> Vec<f64> {
        self.independent_joints()
            .flat_map(|j| j.kind.neutral().iter().copied())
            .collect()
    }

    /// The link called `name`.
    pub fn link(&self, name: &str) -> Result<&LinkFrame, ModelError> {
        self.links.iter().find(|l| l.link == name).ok_or_else(|| {
            ModelError::new(
                &self.source,
                format!("link \"{}\"", name.escape_debug()),
                ModelErrorKind::UnknownTip,
                format!(
                    "no such link; links are: {}",
                    self.links
                        .iter()
                        .map(|l| l.link.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// Leaf links that at least one moving joint moves: the candidate tips.
    pub fn tip_candidates(&self) -> Vec<&str> {
        self.links
            .iter()
            .filter(|l| l.is_leaf && l.body.is_some())
            .map(|l| l.link.as_str())
            .collect()
    }

    /// The end-effector link: `name` if given (it must be moved by a joint),
    /// else the single candidate of [`Model::tip_candidates`].
    pub fn tip(&self, name: Option<&str>) -> Result<&LinkFrame, ModelError> {
        if let Some(name) = name {
            let link = self.link(name)?;
            if link.body.is_none() {
                return Err(ModelError::new(
                    &self.source,
                    format!("link \"{}\"", name.escape_debug()),
                    ModelErrorKind::UnknownTip,
                    "is fixed to the root link: no joint moves it, so it cannot be a tip",
                ));
            }
            return Ok(link);
        }
        let candidates = self.tip_candidates();
        match candidates.as_slice() {
            [one] => self.link(one),
            [] => Err(ModelError::new(
                &self.source,
                "robot",
                ModelErrorKind::NoMovingJoints,
                "no link is moved by a joint, so there is no tip",
            )),
            many => Err(ModelError::new(
                &self.source,
                "robot",
                ModelErrorKind::AmbiguousTip,
                format!("the tree has {} leaf links; name the tip", many.len()),
            )
            .with_candidates(many.iter().map(|l| l.to_string()).collect())),
        }
    }

    /// Bodies on the path from the root to `body`, root first (body included).
    pub fn path_to(&self, body: usize) -> Vec<usize> {
        let mut path = vec![body];
        let mut b = body;
        while let Some(p) = self.joints[b].parent {
            path.push(p);
            b = p;
        }
        path.reverse();
        path
    }

    /// True when joint `j` moves body `b` (j is `b` or one of its ancestors).
    pub fn supports(&self, j: usize, b: usize) -> bool {
        let mut cur = Some(b);
        while let Some(c) = cur {
            if c == j {
                return true;
            }
            cur = self.joints[c].parent;
        }
        false
    }

    /// Lower joint limits, one per configuration coordinate (a free-flyer:
    /// unbounded position, `-1` for the quaternion's components).
    pub fn q_min(&self) -> Vec<f64> {
        self.independent_joints()
            .flat_map(|j| match j.kind {
                JointKind::FreeFlyer => vec![
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                    -1.0,
                    -1.0,
                    -1.0,
                    -1.0,
                ],
                JointKind::Spherical => vec![-1.0; 4],
                JointKind::Planar => vec![f64::NEG_INFINITY, f64::NEG_INFINITY, -1.0, -1.0],
                _ => vec![j.lower],
            })
            .collect()
    }

    /// Upper joint limits, one per configuration coordinate (a free-flyer:
    /// unbounded position, `1` for the quaternion's components).
    pub fn q_max(&self) -> Vec<f64> {
        self.independent_joints()
            .flat_map(|j| match j.kind {
                JointKind::FreeFlyer => vec![
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::INFINITY,
                    1.0,
                    1.0,
                    1.0,
                    1.0,
                ],
                JointKind::Spherical => vec![1.0; 4],
                JointKind::Planar => vec![f64::INFINITY, f64::INFINITY, 1.0, 1.0],
                _ => vec![j.upper],
            })
            .collect()
    }

    /// The joints with coordinates of their own (not mimic joints), in
    /// coordinate order.
    pub fn independent_joints(&self) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(|j| j.mimic.is_none())
    }

    /// The mimic joints, in model order.
    pub fn mimic_joints(&self) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(|j| j.mimic.is_some())
    }

    /// The same tree with every mimic constraint removed: each mimic joint
    /// gets a coordinate of its own. With [`Model::mimic_map`], the
    /// independent computation the reduced dynamics are checked against.
    pub fn without_mimics(&self) -> Model {
        let mut full = self.clone();
        let (mut nq, mut nv) = (0, 0);
        for j in &mut full.joints {
            j.mimic = None;
            j.idx_q = nq;
            j.idx_v = nv;
            nq += j.nq();
            nv += j.nv();
        }
        full
    }

    /// The constraint of the mimic joints as an affine map from this model's
    /// coordinates to those of [`Model::without_mimics`]:
    /// `q_full = S q + b` and `v_full = S v`. Returns `S` row-major
    /// (`full nv` rows × `nv` columns) and `b`. For a fixed base (one row per
    /// body, `nq = nv`).
    pub fn mimic_map(&self) -> (Vec<Vec<f64>>, Vec<f64>) {
        let rows = self.bodies();
        let mut s = vec![vec![0.0; self.nv()]; rows];
        let mut b = vec![0.0; rows];
        for (i, j) in self.joints.iter().enumerate() {
            match &j.mimic {
                Some(m) => {
                    s[i][m.idx_v] = m.multiplier;
                    b[i] = m.offset;
                }
                None => s[i][j.idx_v] = 1.0,
            }
        }
        (s, b)
    }

    /// Map from joint name to index.
    pub fn joint_index(&self) -> HashMap<&str, usize> {
        self.joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect()
    }
}

/// The text of a robot file, or an error naming it.
fn read(path: &Path, source: &str) -> Result<String, ModelError> {
    std::fs::read_to_string(path).map_err(|e| {
        ModelError::new(
            source,
            "file",
            ModelErrorKind::Io,
            format!("cannot read: {e}"),
        )
    })
}

/// The directory a file's relative references start from.
fn dir_of(path: &Path) -> std::path::PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    }
}
