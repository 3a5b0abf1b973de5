//! A [`Model`] built body by body, independent of the file format it comes
//! from: the shape of Pinocchio's `UrdfVisitorBase`, which its URDF, MJCF and
//! SDF readers share.
//!
//! A reader turns its format's syntax into calls: [`ModelBuilder::add_link`]
//! and [`ModelBuilder::add_joint`] for formats that list links and joints
//! separately (URDF, SDF), [`ModelBuilder::add_body`] for a body and the joint
//! that moves it together (MJCF, or by hand). Everything else is done here,
//! once, for every format: the tree and its checks, merging fixed joints and
//! lumping their links' inertias, the depth-first joint order, `idx_q`/`idx_v`,
//! the free-flyer of [`Base::Floating`], mimic resolution, limit and inertia
//! checks and the warnings. Each joint kind is handled through its `nq`/`nv`
//! alone. A reader words the builder's messages in its format's terms (and
//! adds line numbers) through [`Wording`].
//!
//! ```
//! use nalgebra::{Matrix3, Vector3};
//! use symdyn_model::{Base, Inertia, JointKind, JointSpec, ModelBuilder, RigidTransform};
//!
//! let rod = Inertia {
//!     mass: 1.0,
//!     com: Vector3::new(0.0, 0.0, 0.25),
//!     inertia: Matrix3::from_diagonal(&Vector3::new(0.02, 0.02, 0.001)),
//! };
//! let up = |z: f64| RigidTransform {
//!     translation: Vector3::new(0.0, 0.0, z),
//!     ..RigidTransform::identity()
//! };
//! let mut b = ModelBuilder::new("arm");
//! let base = b.add_link("base", Inertia::zero())?;
//! let joint = |name: &str| JointSpec::new(name, JointKind::Revolute, Vector3::y());
//! let upper = b.add_body(Some(base.into()), up(0.1), joint("shoulder"), "upper", rod)?;
//! b.add_body(Some(upper.into()), up(0.5), joint("elbow"), "fore", rod)?;
//! b.add_body(Some("fore".into()), up(0.5), JointSpec::fixed("wrist"), "tool", rod)?;
//! let model = b.finish(Base::Fixed)?;
//! assert_eq!(model.nv(), 2);
//! assert_eq!(model.joints[1].inertia.mass, 2.0); // the tool is lumped into the forearm
//! assert_eq!(model.link("tool")?.body, Some(1));
//! # Ok::<(), symdyn_model::ModelError>(())
//! ```

use std::collections::HashMap;
use std::fmt;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::{ModelError, ModelErrorKind as K, ModelWarning};
use crate::inertia::Inertia;
use crate::joint::{Joint, JointKind, Mimic};
use crate::model::{Base, LinkFrame, Model};
use crate::transform::RigidTransform;

/// The name of the free-flyer joint a floating base adds (Pinocchio's).
pub const FREE_FLYER_NAME: &str = "root_joint";

/// How many names a message lists before it says "and N more".
const MAX_LISTED: usize = 8;

/// A link added to a [`ModelBuilder`], for naming it as a parent. It becomes
/// a body of its own when its joint moves, and part of its parent's body when
/// the joint is fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BodyId(usize);

/// The parent of a joint: a link added before, by id or by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parent<'a> {
    /// The link [`ModelBuilder::add_link`] or [`ModelBuilder::add_body`] returned.
    Body(BodyId),
    /// A link by name.
    Link(&'a str),
}

impl From<BodyId> for Parent<'_> {
    fn from(id: BodyId) -> Self {
        Parent::Body(id)
    }
}

impl<'a> From<&'a str> for Parent<'a> {
    fn from(name: &'a str) -> Self {
        Parent::Link(name)
    }
}

/// A joint's limits; `None` means unbounded (the position limits) or not
/// given (velocity and effort), which the model stores as infinite.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Limits {
    /// Lower position limit, m or rad.
    pub lower: Option<f64>,
    /// Upper position limit, m or rad.
    pub upper: Option<f64>,
    /// Velocity limit, ≥ 0.
    pub velocity: Option<f64>,
    /// Effort limit, ≥ 0.
    pub effort: Option<f64>,
}

/// A mimic constraint as a file states it: `q = multiplier · q_joint + offset`,
/// `joint` possibly a mimic joint itself (chains are resolved by
/// [`ModelBuilder::finish`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MimicSpec {
    /// The joint followed, by name.
    pub joint: String,
    /// Multiplier (1 when a format leaves it out).
    pub multiplier: f64,
    /// Offset, m or rad (0 when a format leaves it out).
    pub offset: f64,
}

/// A joint between two links, as a reader has it from the file.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// The joint name, unique in the model.
    pub name: String,
    /// The kind of motion; `None` for a fixed joint, whose child link is
    /// merged into the parent's body.
    pub kind: Option<JointKind>,
    /// The axis in the joint frame, any length but zero (normalised when the
    /// model is built); `None` for kinds that have no axis.
    pub axis: Option<Vector3<f64>>,
    /// Position, velocity and effort limits.
    pub limits: Limits,
    /// The joint follows another instead of having coordinates of its own.
    pub mimic: Option<MimicSpec>,
    /// Armature ([`Joint::armature`]), ≥ 0 and finite; 0 for none. On a fixed
    /// joint it moves nothing: warned about and dropped.
    pub armature: f64,
}

impl JointSpec {
    /// A moving joint about or along `axis`, unbounded.
    pub fn new(name: impl Into<String>, kind: JointKind, axis: Vector3<f64>) -> Self {
        Self {
            name: name.into(),
            kind: Some(kind),
            axis: Some(axis),
            limits: Limits::default(),
            mimic: None,
            armature: 0.0,
        }
    }

    /// A fixed joint: its child link's inertia is lumped into the parent's
    /// body and its frame recorded as a [`LinkFrame`].
    pub fn fixed(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            kind: None,
            axis: None,
            limits: Limits::default(),
            mimic: None,
            armature: 0.0,
        }
    }
}

/// A link's mass properties as formats state them: the mass, the frame of
/// the centre of mass in the link frame, and the rotational inertia about the
/// centre of mass in that frame's axes. The inertia is checked there, before
/// it is rotated into the link's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// Mass in kg, ≥ 0.
    pub mass: f64,
    /// Link frame → centre-of-mass frame.
    pub frame: RigidTransform,
    /// Rotational inertia about the centre of mass in `frame`'s axes, kg·m².
    pub moments: Matrix3<f64>,
}

impl From<Inertia> for LinkInertia {
    fn from(i: Inertia) -> Self {
        let frame = RigidTransform {
            translation: i.com,
            ..RigidTransform::identity()
        };
        Self {
            mass: i.mass,
            frame,
            moments: i.inertia,
        }
    }
}

/// The element a message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element<'a> {
    /// The whole description.
    Robot,
    /// A link, by name.
    Link(&'a str),
    /// A joint, by name.
    Joint(&'a str),
}

impl fmt::Display for Element<'_> {
    /// `robot`, `link "NAME"` or `joint "NAME"`, the name escaped.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Element::Robot => f.write_str("robot"),
            Element::Link(n) => write!(f, "link \"{}\"", n.escape_debug()),
            Element::Joint(n) => write!(f, "joint \"{}\"", n.escape_debug()),
        }
    }
}

/// A problem with a value a file gave, which a reader may word in its
/// format's own terms ([`Wording::problem`]); displayed in neutral words.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// A link's mass properties contain NaN or an infinity.
    InertiaNotFinite,
    /// A negative mass.
    NegativeMass(f64),
    /// The inertia matrix's principal moments overflow.
    MomentsNotFinite,
    /// The inertia matrix has a negative principal moment (a warning).
    NotPositiveSemiDefinite([f64; 3]),
    /// Principal moments `a + b < c` (a warning).
    TriangleInequality([f64; 3]),
    /// A fixed joint names a joint to follow (a warning; ignored).
    MimicOnFixed(String),
    /// A mimic multiplier or offset is NaN or infinite.
    MimicNotFinite,
    /// A joint's placement contains NaN or an infinity.
    PlacementNotFinite,
    /// A joint axis contains NaN or an infinity.
    AxisNotFinite,
    /// A joint axis of zero length, as given.
    ZeroAxis([f64; 3]),
    /// A position limit is NaN.
    LimitNaN,
    /// The lower position limit is above the upper one.
    LimitsReversed {
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A negative (or NaN) velocity or effort limit.
    NegativeLimit {
        /// `"velocity"` or `"effort"`.
        what: &'static str,
        /// The limit.
        value: f64,
    },
    /// More than one link has no parent joint: the root links.
    SeveralRoots(Vec<String>),
    /// A joint's armature is NaN or infinite.
    ArmatureNotFinite,
    /// A negative armature.
    NegativeArmature(f64),
    /// A fixed joint has an armature (a warning; dropped).
    ArmatureOnFixed(f64),
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Problem as P;
        match self {
            P::InertiaNotFinite => f.write_str("its mass properties have a non-finite number"),
            P::NegativeMass(m) => write!(f, "its mass is {m}; mass cannot be negative"),
            P::MomentsNotFinite => f.write_str(
                "its inertia has no finite principal moments; the numbers are too large",
            ),
            P::NotPositiveSemiDefinite(e) => write!(
                f,
                "its inertia is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
                e[0], e[1], e[2]
            ),
            P::TriangleInequality([a, b, c]) => write!(
                f,
                "its inertia violates the triangle inequality (principal moments {a:.6e} + {b:.6e} < {c:.6e}); no rigid body has it"
            ),
            P::MimicOnFixed(j) => write!(
                f,
                "is fixed, so following joint \"{}\" means nothing; ignored",
                j.escape_debug()
            ),
            P::MimicNotFinite => f.write_str("its mimic multiplier or offset is not finite"),
            P::PlacementNotFinite => f.write_str("its placement has a non-finite number"),
            P::AxisNotFinite => f.write_str("its axis has a non-finite number"),
            P::ZeroAxis([x, y, z]) => write!(
                f,
                "its axis ({x}, {y}, {z}) has zero length; a moving joint needs a direction"
            ),
            P::LimitNaN => f.write_str("a position limit is NaN"),
            P::LimitsReversed { lower, upper } => {
                write!(
                    f,
                    "its lower limit {lower} is above its upper limit {upper}"
                )
            }
            P::NegativeLimit { what, value } => {
                write!(f, "its {what} limit is {value}; it must be ≥ 0")
            }
            P::SeveralRoots(roots) => write!(
                f,
                "has {} root links ({}); a tree has exactly one, the others must be the child of a joint",
                roots.len(),
                name_list(roots.iter().map(String::as_str))
            ),
            P::ArmatureNotFinite => f.write_str("its armature is not finite"),
            P::NegativeArmature(a) => {
                write!(f, "its armature is {a}; armature cannot be negative")
            }
            P::ArmatureOnFixed(a) => {
                write!(f, "is fixed, so its armature {a} moves nothing; ignored")
            }
        }
    }
}

/// How a reader words what the builder reports: where an element is in the
/// file, and problems with its values in the format's own terms. The
/// defaults are [`Element`]'s and [`Problem`]'s neutral words.
pub trait Wording {
    /// The element as a message names it (`link "arm" (line 12)`, say).
    fn element(&self, element: Element<'_>) -> String {
        element.to_string()
    }

    /// The problem as a message states it.
    fn problem(&self, problem: &Problem) -> String {
        problem.to_string()
    }
}

/// The neutral [`Wording`].
struct Plain;

impl Wording for Plain {}

/// Names for a message: quoted, escaped, at most [`MAX_LISTED`].
pub(crate) fn name_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.into_iter().collect();
    let mut s = names
        .iter()
        .take(MAX_LISTED)
        .map(|n| format!("\"{}\"", n.escape_debug()))
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > MAX_LISTED {
        s.push_str(&format!(" and {} more", names.len() - MAX_LISTED));
    }
    s
}

/// A link as added: its inertia in the link frame and the joint whose child it is.
struct LinkDecl {
    name: String,
    inertia: Inertia,
    parent_joint: Option<usize>,
}

/// A joint as added: `parent` is a link (`None`: the root link).
struct JointDecl {
    spec: JointSpec,
    parent: Option<usize>,
    child: usize,
    placement: RigidTransform,
}

/// Builds a [`Model`] from a reader's links and joints, whatever the format:
/// the tree and its checks, fixed joints merged with their links' inertias
/// lumped, joints in depth-first order, coordinates, the free-flyer of a
/// floating base, mimic joints resolved, warnings. URDF loading
/// ([`Model::from_urdf_str`]) goes through it.
///
/// Links are checked when added (names, inertia), joints when added (links,
/// tree, mimic, placement) and when the model is finished (root, axes,
/// limits, mimic chains, overflow). A refused link or joint is not added
/// (nor, for an unknown parent, [`ModelBuilder::add_body`]'s link).
pub struct ModelBuilder<'w> {
    source: String,
    name: String,
    wording: &'w dyn Wording,
    links: Vec<LinkDecl>,
    joints: Vec<JointDecl>,
    link_index: HashMap<String, usize>,
    joint_index: HashMap<String, usize>,
    warnings: Vec<ModelWarning>,
}

impl ModelBuilder<'static> {
    /// An empty builder; `source` (a file path, say) names it in messages and
    /// is the model's name until [`ModelBuilder::with_name`].
    pub fn new(source: impl Into<String>) -> Self {
        ModelBuilder::worded(source, &Plain)
    }
}

impl<'w> ModelBuilder<'w> {
    /// [`ModelBuilder::new`] with messages worded by `wording`.
    pub fn worded(source: impl Into<String>, wording: &'w dyn Wording) -> Self {
        let source = source.into();
        Self {
            name: source.clone(),
            source,
            wording,
            links: Vec::new(),
            joints: Vec::new(),
            link_index: HashMap::new(),
            joint_index: HashMap::new(),
            warnings: Vec::new(),
        }
    }

    /// The same builder with the robot's name.
    pub fn with_name(self, name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            ..self
        }
    }

    fn error(&self, element: Element<'_>, kind: K, problem: impl Into<String>) -> ModelError {
        ModelError::new(&self.source, self.wording.element(element), kind, problem)
    }

    fn bad(&self, element: Element<'_>, kind: K, problem: Problem) -> ModelError {
        self.error(element, kind, self.wording.problem(&problem))
    }

    fn warn(&mut self, element: Element<'_>, kind: K, problem: String) {
        self.warnings.push(ModelWarning {
            file: self.source.clone(),
            element: self.wording.element(element),
            kind,
            problem,
        });
    }

    /// Adds a link with its mass properties. It becomes the root link if no
    /// joint names it as child; a joint added later may. Its inertia is
    /// checked: non-finite numbers and a negative mass are errors; principal
    /// moments that no rigid body has (beyond 1e-9 of the largest, which
    /// absorbs rounding) are warned about and used as given.
    pub fn add_link(
        &mut self,
        name: &str,
        inertia: impl Into<LinkInertia>,
    ) -> Result<BodyId, ModelError> {
        let el = Element::Link(name);
        if self.link_index.contains_key(name) {
            return Err(self.error(el, K::DuplicateName, "is defined twice"));
        }
        let LinkInertia {
            mass,
            frame,
            moments,
        } = inertia.into();
        if !(mass.is_finite() && all_finite(&moments) && is_finite(&frame)) {
            return Err(self.bad(el, K::NonFinite, Problem::InertiaNotFinite));
        }
        if mass < 0.0 {
            return Err(self.bad(el, K::InvalidInertia, Problem::NegativeMass(mass)));
        }
        // Eigenvalues of the matrix scaled to unit size (squares of entries near
        // 1e200 would overflow to NaN, and NaN passes every `<` test), scaled back.
        let size = moments.amax();
        let eig = if size > 0.0 {
            SymmetricEigen::new(moments / size).eigenvalues * size
        } else {
            Vector3::zeros()
        };
        if !eig.iter().all(|e| e.is_finite()) {
            return Err(self.bad(el, K::InvalidInertia, Problem::MomentsNotFinite));
        }
        let scale = eig.iter().fold(0.0f64, |a, &b| a.max(b.abs())).max(1e-300);
        let tol = 1e-9 * scale;
        let e = [eig[0], eig[1], eig[2]];
        let flaw = if e.iter().any(|&x| x < -tol) {
            Some(Problem::NotPositiveSemiDefinite(e))
        } else {
            (0..3)
                .map(|k| [e[k], e[(k + 1) % 3], e[(k + 2) % 3]])
                .find(|[a, b, c]| a + b < c - tol)
                .map(Problem::TriangleInequality)
        };
        if let Some(p) = flaw {
            let problem = format!("{}; used as given", self.wording.problem(&p));
            self.warn(el, K::InvalidInertia, problem);
        }
        let inertia = Inertia {
            mass,
            com: frame.translation,
            inertia: frame.rotation * moments * frame.rotation.transpose(),
        };
        let id = self.links.len();
        self.link_index.insert(name.to_string(), id);
        self.links.push(LinkDecl {
            name: name.to_string(),
            inertia,
            parent_joint: None,
        });
        Ok(BodyId(id))
    }

    /// Adds a joint from `parent` (`None`: the root link) to `child`, both
    /// added before; `placement` is parent link frame → joint frame. Checked
    /// now: the links exist, the child has no other parent, the mimic numbers
    /// and the placement are finite (a fixed joint's mimic is warned about and
    /// ignored). The axis and limits are checked by [`ModelBuilder::finish`].
    pub fn add_joint(
        &mut self,
        parent: Option<Parent<'_>>,
        placement: RigidTransform,
        mut joint: JointSpec,
        child: Parent<'_>,
    ) -> Result<(), ModelError> {
        let el = Element::Joint(&joint.name);
        if self.joint_index.contains_key(&joint.name) {
            return Err(self.error(el, K::DuplicateName, "is defined twice"));
        }
        let parent = match parent {
            Some(p) => Some(self.resolve(p, "parent", el)?),
            None => None,
        };
        let child = self.resolve(child, "child", el)?;
        if parent == Some(child) {
            return Err(self.error(el, K::Cycle, "is its own parent and child"));
        }
        if let Some(other) = self.links[child].parent_joint {
            let problem = format!(
                "is the child of two joints, \"{}\" and \"{}\"",
                self.joints[other].spec.name.escape_debug(),
                joint.name.escape_debug()
            );
            let link = Element::Link(&self.links[child].name);
            return Err(self.error(link, K::TwoParents, problem));
        }
        match (&joint.kind, &joint.mimic) {
            (None, Some(m)) => {
                let problem = self
                    .wording
                    .problem(&Problem::MimicOnFixed(m.joint.clone()));
                self.warn(el, K::Mimic, problem);
            }
            (Some(_), Some(m)) if !(m.multiplier.is_finite() && m.offset.is_finite()) => {
                return Err(self.bad(el, K::NonFinite, Problem::MimicNotFinite));
            }
            _ => {}
        }
        if !joint.armature.is_finite() {
            return Err(self.bad(el, K::NonFinite, Problem::ArmatureNotFinite));
        }
        if joint.armature < 0.0 {
            let problem = Problem::NegativeArmature(joint.armature);
            return Err(self.bad(el, K::Armature, problem));
        }
        if joint.kind.is_none() && joint.armature != 0.0 {
            let problem = self
                .wording
                .problem(&Problem::ArmatureOnFixed(joint.armature));
            self.warn(el, K::Armature, problem);
            joint.armature = 0.0;
        }
        if !is_finite(&placement) {
            return Err(self.bad(el, K::NonFinite, Problem::PlacementNotFinite));
        }
        let index = self.joints.len();
        self.links[child].parent_joint = Some(index);
        self.joint_index.insert(joint.name.clone(), index);
        self.joints.push(JointDecl {
            spec: joint,
            parent,
            child,
            placement,
        });
        Ok(())
    }

    /// Adds a link and the joint that connects it to `parent` (`None`: the
    /// root link): [`ModelBuilder::add_link`] then [`ModelBuilder::add_joint`].
    /// With [`JointSpec::fixed`] the link is lumped into the parent's body.
    pub fn add_body(
        &mut self,
        parent: Option<Parent<'_>>,
        placement: RigidTransform,
        joint: JointSpec,
        link: &str,
        inertia: impl Into<LinkInertia>,
    ) -> Result<BodyId, ModelError> {
        if let Some(p) = parent {
            // Before the link is added: a mistyped parent leaves the builder as it was.
            self.resolve(p, "parent", Element::Joint(&joint.name))?;
        }
        let id = self.add_link(link, inertia)?;
        self.add_joint(parent, placement, joint, id.into())?;
        Ok(id)
    }

    fn resolve(&self, p: Parent<'_>, role: &str, el: Element<'_>) -> Result<usize, ModelError> {
        let found = match p {
            Parent::Body(BodyId(i)) => (i < self.links.len()).then_some(i),
            Parent::Link(name) => self.link_index.get(name).copied(),
        };
        found.ok_or_else(|| {
            let problem = match p {
                Parent::Body(BodyId(i)) => {
                    format!("names {role} body {i}, which was not added to this builder")
                }
                Parent::Link(name) => format!(
                    "names {role} link \"{}\", which does not exist",
                    name.escape_debug()
                ),
            };
            self.error(el, K::MissingLink, problem)
        })
    }

    /// The model: the root link (the one link no joint has as child) fixed to
    /// the world or, with [`Base::Floating`], moved by a free-flyer named
    /// [`FREE_FLYER_NAME`]; fixed joints merged; moving joints in depth-first
    /// order, children in the order their joints were added; coordinates
    /// numbered in that order, mimic joints resolved to the joints they
    /// follow (chains composed).
    pub fn finish(mut self, base: Base) -> Result<Model, ModelError> {
        if self.links.is_empty() {
            return Err(self.error(Element::Robot, K::Roots, "has no links"));
        }
        let roots: Vec<usize> = (0..self.links.len())
            .filter(|&l| self.links[l].parent_joint.is_none())
            .collect();
        let root = match roots.as_slice() {
            [one] => *one,
            [] => {
                let problem = "every link has a parent: the joints form a cycle";
                return Err(self.error(Element::Robot, K::Cycle, problem));
            }
            many => {
                let names = many.iter().map(|&l| self.links[l].name.clone()).collect();
                return Err(self.bad(Element::Robot, K::Roots, Problem::SeveralRoots(names)));
            }
        };
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.links.len()];
        for (ji, j) in self.joints.iter().enumerate() {
            children[j.parent.unwrap_or(root)].push(ji);
        }

        let mut model = Model {
            name: self.name.clone(),
            source: self.source.clone(),
            root_link: self.links[root].name.clone(),
            joints: Vec::new(),
            links: Vec::new(),
            warnings: std::mem::take(&mut self.warnings),
        };
        // A floating base is body 0, moved by a free-flyer from the world: the
        // root link and the links fixed to it become that body, with their mass.
        let root_body = match base {
            Base::Fixed => None,
            Base::Floating => {
                if self.joint_index.contains_key(FREE_FLYER_NAME) {
                    let problem = format!(
                        "is called \"{FREE_FLYER_NAME}\", the name of the free-flyer joint a floating base adds; rename it"
                    );
                    let el = Element::Joint(FREE_FLYER_NAME);
                    return Err(self.error(el, K::UnsupportedJoint, problem));
                }
                model.joints.push(Joint {
                    name: FREE_FLYER_NAME.to_string(),
                    kind: JointKind::FreeFlyer,
                    parent: None,
                    idx_q: 0,
                    idx_v: 0,
                    origin: RigidTransform::identity(),
                    axis: Vector3::zeros(),
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    velocity_limit: f64::INFINITY,
                    effort_limit: f64::INFINITY,
                    child_link: self.links[root].name.clone(),
                    inertia: Inertia::zero(),
                    mimic: None,
                    armature: 0.0,
                });
                Some(0)
            }
        };

        // Depth-first walk from the root; fixed joints merge into their parent
        // body. Stack entries: (link, parent body, parent body → link frame, the
        // moving joint that leads to it). A moving joint gets its index when the
        // walk descends into its child, so indices follow the depth-first order.
        let mut stack = vec![(root, root_body, RigidTransform::identity(), None)];
        while let Some((link, parent_body, origin, via)) = stack.pop() {
            let (body, offset) = match via {
                None => (parent_body, origin),
                Some(ji) => {
                    let index = model.joints.len();
                    model
                        .joints
                        .push(self.moving_joint(&self.joints[ji], parent_body, origin)?);
                    (Some(index), RigidTransform::identity())
                }
            };
            let kids = &children[link];
            model.links.push(LinkFrame {
                link: self.links[link].name.clone(),
                body,
                offset,
                is_leaf: kids.is_empty(),
            });
            if let Some(b) = body {
                let lumped = self.links[link].inertia.transformed(&offset);
                let inertia = &mut model.joints[b].inertia;
                *inertia = inertia.combined(&lumped);
            }
            // Push in reverse so the first child is visited first.
            for &ji in kids.iter().rev() {
                let j = &self.joints[ji];
                let origin = offset.compose(&j.placement);
                let via = j.spec.kind.is_some().then_some(ji);
                stack.push((j.child, body, origin, via));
            }
        }

        if model.links.len() != self.links.len() {
            let seen: std::collections::HashSet<&str> =
                model.links.iter().map(|l| l.link.as_str()).collect();
            let stray = self
                .links
                .iter()
                .map(|l| l.name.as_str())
                .filter(|n| !seen.contains(n));
            let problem = format!(
                "links {} are not reachable from the root link \"{}\": the joints among them form a cycle",
                name_list(stray),
                model.root_link.escape_debug()
            );
            return Err(self.error(Element::Robot, K::Cycle, problem));
        }
        self.check_derived(&model)?;
        self.coordinates(&mut model, base)?;
        Ok(model)
    }

    /// The [`Joint`] for a moving joint whose parent body is `parent` and
    /// whose origin (from that body's frame) is `origin`; its coordinates and
    /// mimic constraint are set by [`ModelBuilder::coordinates`].
    fn moving_joint(
        &self,
        j: &JointDecl,
        parent: Option<usize>,
        origin: RigidTransform,
    ) -> Result<Joint, ModelError> {
        let spec = &j.spec;
        let el = Element::Joint(&spec.name);
        let bad = |kind, problem| self.bad(el, kind, problem);
        let axis = match spec.axis {
            None => Vector3::zeros(),
            Some(axis) => {
                if !axis.iter().all(|x| x.is_finite()) {
                    return Err(bad(K::NonFinite, Problem::AxisNotFinite));
                }
                // Scale by the largest component first: the norm of a huge axis
                // (1e300 1e300 0) overflows and would divide the axis to zero.
                let biggest = axis.amax();
                if biggest < 1e-9 {
                    return Err(bad(K::ZeroAxis, Problem::ZeroAxis(axis.into())));
                }
                let axis = axis / biggest;
                let norm = axis.norm();
                (axis / norm).map(|x| if x.abs() < 1e-15 { 0.0 } else { x })
            }
        };
        let l = &spec.limits;
        let (lower, upper) = (
            l.lower.unwrap_or(f64::NEG_INFINITY),
            l.upper.unwrap_or(f64::INFINITY),
        );
        if lower.is_nan() || upper.is_nan() {
            return Err(bad(K::NonFinite, Problem::LimitNaN));
        }
        if lower > upper {
            return Err(bad(
                K::InvalidLimits,
                Problem::LimitsReversed { lower, upper },
            ));
        }
        let at_least_zero = |value: Option<f64>, what| match value {
            Some(v) if v.is_nan() || v < 0.0 => Err(bad(
                K::InvalidLimits,
                Problem::NegativeLimit { what, value: v },
            )),
            Some(v) => Ok(v),
            None => Ok(f64::INFINITY),
        };
        Ok(Joint {
            name: spec.name.clone(),
            kind: spec.kind.expect("a moving joint"),
            parent,
            idx_q: 0,
            idx_v: 0,
            origin,
            axis,
            lower,
            upper,
            velocity_limit: at_least_zero(l.velocity, "velocity")?,
            effort_limit: at_least_zero(l.effort, "effort")?,
            child_link: self.links[j.child].name.clone(),
            inertia: Inertia::zero(),
            mimic: None,
            armature: spec.armature,
        })
    }

    /// Every number derived while flattening (composed origins, lumped
    /// inertias) is finite: finite but huge inputs can still overflow. These
    /// values come from several elements, so messages name the element
    /// without a place in the file.
    fn check_derived(&self, model: &Model) -> Result<(), ModelError> {
        let overflow = |el: Element<'_>, problem: &str| {
            ModelError::new(&self.source, el.to_string(), K::NonFinite, problem)
        };
        for j in &model.joints {
            let el = Element::Joint(&j.name);
            if !is_finite(&j.origin) {
                return Err(overflow(
                    el,
                    "its origin (with the fixed joints above it folded in) overflows a 64-bit float; the numbers are too large",
                ));
            }
            let i = &j.inertia;
            if !(i.mass.is_finite() && all_finite(&i.com) && all_finite(&i.inertia)) {
                return Err(overflow(
                    el,
                    "the mass properties of the body it moves (with rigidly attached links lumped in) overflow a 64-bit float; the numbers are too large",
                ));
            }
        }
        for l in &model.links {
            if !is_finite(&l.offset) {
                return Err(overflow(
                    Element::Link(&l.link),
                    "its offset from the body it is fixed to overflows a 64-bit float; the numbers are too large",
                ));
            }
        }
        Ok(())
    }

    /// Resolves mimic joints to independent sources (chains composed:
    /// `a₂(a₁ q + b₁) + b₂`), then numbers the coordinates: each independent
    /// joint gets the next `idx_q`/`idx_v` in depth-first order, a mimic joint
    /// none.
    fn coordinates(&self, model: &mut Model, base: Base) -> Result<(), ModelError> {
        // Moving joints that follow another: name → (followed, multiplier, offset).
        let mimics: HashMap<&str, (&str, f64, f64)> = self
            .joints
            .iter()
            .filter(|j| j.spec.kind.is_some())
            .filter_map(|j| {
                let m = j.spec.mimic.as_ref()?;
                Some((
                    j.spec.name.as_str(),
                    (m.joint.as_str(), m.multiplier, m.offset),
                ))
            })
            .collect();
        let index: HashMap<&str, usize> = model
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        let mut resolved: Vec<Option<(usize, f64, f64)>> = vec![None; model.joints.len()];
        for (i, joint) in model.joints.iter().enumerate() {
            let Some(&(first, mut a, mut b)) = mimics.get(joint.name.as_str()) else {
                continue;
            };
            let el = Element::Joint(&joint.name);
            let mut source = first;
            let mut seen = vec![joint.name.as_str()];
            loop {
                if seen.contains(&source) {
                    let cycle: Vec<String> = seen
                        .iter()
                        .map(|n| format!("\"{}\"", n.escape_debug()))
                        .collect();
                    let problem = format!(
                        "mimic joints {} follow each other in a cycle, so none has a value",
                        cycle.join(" → ")
                    );
                    return Err(self.error(el, K::Mimic, problem));
                }
                if source == FREE_FLYER_NAME && base == Base::Floating {
                    let problem = format!(
                        "mimics \"{FREE_FLYER_NAME}\", the floating base, which has no single position to follow"
                    );
                    return Err(self.error(el, K::Mimic, problem));
                }
                let Some(&si) = index.get(source) else {
                    let what = if self.joint_index.contains_key(source) {
                        "is fixed: it has no position to follow"
                    } else {
                        "does not exist"
                    };
                    let problem =
                        format!("mimics joint \"{}\", which {what}", source.escape_debug());
                    return Err(self.error(el, K::Mimic, problem));
                };
                match mimics.get(source) {
                    // The source follows another joint in turn: compose.
                    Some(&(next, a2, b2)) => {
                        seen.push(source);
                        b += a * b2;
                        a *= a2;
                        source = next;
                    }
                    None => {
                        resolved[i] = Some((si, a, b));
                        break;
                    }
                }
            }
        }
        let (mut nq, mut nv) = (0, 0);
        for (joint, r) in model.joints.iter_mut().zip(&resolved) {
            joint.idx_q = nq;
            joint.idx_v = nv;
            if r.is_none() {
                nq += joint.kind.nq();
                nv += joint.kind.nv();
            }
        }
        for (i, r) in resolved.into_iter().enumerate() {
            if let Some((source, multiplier, offset)) = r {
                let (idx_q, idx_v) = (model.joints[source].idx_q, model.joints[source].idx_v);
                model.joints[i].mimic = Some(Mimic {
                    joint: source,
                    idx_q,
                    idx_v,
                    multiplier,
                    offset,
                });
            }
        }
        Ok(())
    }
}

fn all_finite<'a>(xs: impl IntoIterator<Item = &'a f64>) -> bool {
    xs.into_iter().all(|x| x.is_finite())
}

fn is_finite(t: &RigidTransform) -> bool {
    all_finite(&t.rotation) && all_finite(&t.translation)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ARM: &str = r#"<robot name="arm">
  <link name="base"><inertial><mass value="5"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/><mass value="2"/>
    <inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.02" iyz="0.002" izz="0.015"/></inertial></link>
  <link name="slide"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="mount"><inertial><origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/><mass value="0.5"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.002"/></inertial></link>
  <link name="hand"><inertial><mass value="0.3"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.5"/><axis xyz="0 2 0"/>
    <limit lower="-1.5" upper="2" effort="40" velocity="3"/></joint>
  <joint name="reach" type="prismatic"><parent link="upper"/><child link="slide"/>
    <origin xyz="0 0 0.4"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/></joint>
  <joint name="bolt" type="fixed"><parent link="slide"/><child link="mount"/>
    <origin xyz="0.2 0 0" rpy="0 -0.7 0"/></joint>
  <joint name="wrist" type="continuous"><parent link="mount"/><child link="hand"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
</robot>"#;

    fn inertia(mass: f64, rpy: [f64; 3], xyz: [f64; 3], m: [f64; 6]) -> LinkInertia {
        LinkInertia {
            mass,
            frame: RigidTransform::from_rpy_xyz(rpy, xyz),
            moments: Matrix3::new(m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5]),
        }
    }

    fn origin(rpy: [f64; 3], xyz: [f64; 3]) -> RigidTransform {
        RigidTransform::from_rpy_xyz(rpy, xyz)
    }

    /// The same arm by hand, through `add_body`, is the URDF reader's model
    /// bit for bit (`Debug` shows every float exactly, signed zeros too).
    #[test]
    fn by_hand_is_the_urdf_model() {
        let from_urdf = Model::from_urdf_str(ARM, "arm.urdf").unwrap();
        let mut b = ModelBuilder::new("arm.urdf").with_name("arm");
        let base = b
            .add_link(
                "base",
                inertia(5.0, [0.0; 3], [0.0; 3], [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]),
            )
            .unwrap();
        let limits = |lower, upper, effort, velocity| Limits {
            lower: Some(lower),
            upper: Some(upper),
            velocity: Some(velocity),
            effort: Some(effort),
        };
        let shoulder = JointSpec {
            limits: limits(-1.5, 2.0, 40.0, 3.0),
            ..JointSpec::new("shoulder", JointKind::Revolute, Vector3::new(0.0, 2.0, 0.0))
        };
        let m = [0.03, 0.001, 0.0, 0.02, 0.002, 0.015];
        let upper = b
            .add_body(
                Some(base.into()),
                origin([0.0, 0.0, 0.5], [0.0, 0.0, 0.3]),
                shoulder,
                "upper",
                inertia(2.0, [0.1, 0.2, 0.3], [0.0, 0.0, 0.2], m),
            )
            .unwrap();
        let reach = JointSpec {
            limits: limits(0.0, 0.2, 100.0, 0.5),
            ..JointSpec::new("reach", JointKind::Prismatic, Vector3::x())
        };
        let m = [0.01, 0.0, 0.0, 0.01, 0.0, 0.01];
        b.add_body(
            Some(upper.into()),
            origin([0.0; 3], [0.0, 0.0, 0.4]),
            reach,
            "slide",
            inertia(1.0, [0.0; 3], [0.1, 0.0, 0.0], m),
        )
        .unwrap();
        let m = [0.002, 0.0, 0.0, 0.001, 0.0, 0.002];
        let rx = [std::f64::consts::FRAC_PI_2, 0.0, 0.0];
        b.add_body(
            Some("slide".into()),
            origin([0.0, -0.7, 0.0], [0.2, 0.0, 0.0]),
            JointSpec::fixed("bolt"),
            "mount",
            inertia(0.5, rx, [0.0, 0.05, 0.0], m),
        )
        .unwrap();
        let m = [0.001, 0.0, 0.0, 0.001, 0.0, 0.001];
        b.add_body(
            Some("mount".into()),
            origin([0.0; 3], [0.0, 0.0, 0.1]),
            JointSpec::new("wrist", JointKind::Continuous, Vector3::z()),
            "hand",
            inertia(0.3, [0.0; 3], [0.0; 3], m),
        )
        .unwrap();
        let by_hand = b.finish(Base::Fixed).unwrap();
        assert_eq!(format!("{by_hand:?}"), format!("{from_urdf:?}"));
        assert_eq!(by_hand, from_urdf);
        assert_eq!((by_hand.nv(), by_hand.links.len()), (3, 5));
        assert!(by_hand.warnings().is_empty());
        assert_eq!(by_hand.link("mount").unwrap().body, Some(1));
    }

    #[test]
    fn an_unknown_parent_is_named() {
        let mut b = ModelBuilder::new("arm");
        b.add_link("base", Inertia::zero()).unwrap();
        let elbow = JointSpec::new("elbow", JointKind::Revolute, Vector3::z());
        let err = b
            .add_body(
                Some("nowhere".into()),
                RigidTransform::identity(),
                elbow,
                "fore",
                Inertia::zero(),
            )
            .unwrap_err();
        assert_eq!(err.kind, K::MissingLink, "{err}");
        assert_eq!(
            err.to_string(),
            "arm: joint \"elbow\": names parent link \"nowhere\", which does not exist"
        );
        // An id from another builder.
        let mut other = ModelBuilder::new("other");
        other.add_link("a", Inertia::zero()).unwrap();
        let foreign = other.add_link("b", Inertia::zero()).unwrap();
        let bolt = JointSpec::fixed("bolt");
        let err = b
            .add_body(
                Some(foreign.into()),
                RigidTransform::identity(),
                bolt,
                "tool",
                Inertia::zero(),
            )
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "arm: joint \"bolt\": names parent body 1, which was not added to this builder"
        );
        // Neither body was added.
        assert_eq!(b.finish(Base::Fixed).unwrap().links.len(), 1);
    }

    /// A non-physical inertia is a warning naming the link (an error under
    /// strict loading); a negative mass is an error naming the link.
    #[test]
    fn a_bad_inertia_is_named() {
        let mut b = ModelBuilder::new("arm");
        let base = b.add_link("base", Inertia::zero()).unwrap();
        let bent = Inertia {
            mass: 1.0,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(-0.1, 0.2, 0.2)),
        };
        let elbow = JointSpec::new("elbow", JointKind::Revolute, Vector3::z());
        b.add_body(
            Some(base.into()),
            RigidTransform::identity(),
            elbow,
            "fore",
            bent,
        )
        .unwrap();
        let model = b.finish(Base::Fixed).unwrap();
        let err = model.refuse_warnings().unwrap_err();
        assert_eq!(err.kind, K::InvalidInertia);
        assert!(
            err.to_string().starts_with(
                "arm: link \"fore\": its inertia is not positive semi-definite (principal moments"
            ),
            "{err}"
        );
        assert!(err.to_string().ends_with("; used as given"), "{err}");

        let heavy = Inertia {
            mass: -1.0,
            ..Inertia::zero()
        };
        let err = ModelBuilder::new("arm")
            .add_link("lead", heavy)
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "arm: link \"lead\": its mass is -1; mass cannot be negative"
        );
    }

    /// Any joint kind: coordinates follow its `nq` and `nv`; kinds without an
    /// axis get none. A floating base adds the free-flyer as joint 0.
    #[test]
    fn every_kind_is_numbered_by_its_sizes() {
        let mut b = ModelBuilder::new("mixed");
        b.add_link("base", Inertia::zero()).unwrap();
        let kinds = [
            JointKind::Revolute,
            JointKind::Spherical,
            JointKind::Planar,
            JointKind::Prismatic,
        ];
        let mut parent = "base".to_string();
        for (i, kind) in kinds.into_iter().enumerate() {
            let name = format!("l{i}");
            let joint = JointSpec {
                axis: (kind.nv() == 1).then_some(Vector3::x()),
                ..JointSpec::new(format!("j{i}"), kind, Vector3::x())
            };
            let one = Inertia {
                mass: 1.0,
                ..Inertia::zero()
            };
            b.add_body(
                Some(parent.as_str().into()),
                RigidTransform::identity(),
                joint,
                &name,
                one,
            )
            .unwrap();
            parent = name;
        }
        let model = b.finish(Base::Floating).unwrap();
        let at: Vec<_> = model.joints.iter().map(|j| (j.idx_q, j.idx_v)).collect();
        assert_eq!(at, [(0, 0), (7, 6), (8, 7), (12, 10), (16, 13)]);
        assert_eq!((model.nq(), model.nv()), (17, 14));
        assert_eq!(model.joints[2].axis, Vector3::zeros());
        assert_eq!(model.joints[0].name, FREE_FLYER_NAME);
    }

    /// Armature is carried to the model's joint; a negative or non-finite one
    /// is refused naming the joint; on a fixed joint it is warned about and
    /// dropped.
    #[test]
    fn armature_is_carried_checked_and_dropped_on_fixed() {
        let body = |b: &mut ModelBuilder<'_>, joint: JointSpec, link: &str| {
            b.add_body(
                Some("base".into()),
                RigidTransform::identity(),
                joint,
                link,
                Inertia {
                    mass: 1.0,
                    ..Inertia::zero()
                },
            )
        };
        let mut b = ModelBuilder::new("arm");
        b.add_link("base", Inertia::zero()).unwrap();
        let elbow = JointSpec {
            armature: 0.25,
            ..JointSpec::new("elbow", JointKind::Revolute, Vector3::z())
        };
        body(&mut b, elbow, "fore").unwrap();
        let bolt = JointSpec {
            armature: 0.5,
            ..JointSpec::fixed("bolt")
        };
        body(&mut b, bolt, "tool").unwrap();
        let model = b.finish(Base::Floating).unwrap();
        assert_eq!(model.joints[0].armature, 0.0, "the free-flyer has none");
        assert_eq!(model.joints[1].armature, 0.25);
        assert_eq!(model.warnings().len(), 1);
        let w = &model.warnings()[0];
        assert_eq!(w.kind, K::Armature);
        assert_eq!(
            w.to_string(),
            "arm: joint \"bolt\": is fixed, so its armature 0.5 moves nothing; ignored"
        );

        for (value, kind, words) in [
            (
                -0.1,
                K::Armature,
                "its armature is -0.1; armature cannot be negative",
            ),
            (f64::NAN, K::NonFinite, "its armature is not finite"),
            (f64::INFINITY, K::NonFinite, "its armature is not finite"),
        ] {
            let mut b = ModelBuilder::new("arm");
            b.add_link("base", Inertia::zero()).unwrap();
            let elbow = JointSpec {
                armature: value,
                ..JointSpec::new("elbow", JointKind::Revolute, Vector3::z())
            };
            let err = body(&mut b, elbow, "fore").unwrap_err();
            assert_eq!(err.kind, kind, "{err}");
            assert_eq!(err.to_string(), format!("arm: joint \"elbow\": {words}"));
        }
    }
}
