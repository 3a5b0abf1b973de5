//! MJCF (MuJoCo's XML) → [`Model`]: a pass over the XML with roxmltree for
//! line numbers and the checks mjcf-rs skips ([`scan`]), parsing with
//! mjcf-rs (includes, `<default>` classes and `childclass`, angle units,
//! `eulerseq`, `<frame>`, every orientation form), then one
//! [`ModelBuilder::add_body`] per body and joint: the builder makes the
//! tree, lumps rigidly attached bodies, numbers the joints and checks the
//! physics. What stays here is MuJoCo's conventions:
//!
//! - joint coordinates are MuJoCo's `qpos`: a hinge or slide is measured
//!   from its `ref` (the XML places the body at `q = ref`), so its placement
//!   at `q = 0` is the XML placement moved by `−ref`;
//! - a joint moves its body about (or along) its `pos` in the body frame; a
//!   body with several joints becomes a chain of massless links, one per
//!   joint, in the order written;
//! - a free joint (`<freejoint>`, `type="free"`) at a child of the world
//!   body makes the base floating, its body the root link;
//! - a body without `<inertial>` gets its mass from its geoms as MuJoCo's
//!   compiler does (`inertiafromgeom`, `inertiagrouprange`, `density`,
//!   `mass`, `fromto`; meshes read from STL or OBJ).

mod inertia;
mod scan;

use std::collections::HashMap;
use std::path::Path;

use mjcf_rs::body::{GeomType, InertiaSpec, JointType};
use mjcf_rs::compiler::InertiaFromGeom;
use mjcf_rs::equality::Equality;
use nalgebra::{Matrix3, Vector3};

use crate::builder::{
    Element, JointSpec, Limits, LinkInertia, MimicSpec, ModelBuilder, Parent, Problem, Wording,
};
use crate::error::{ModelError, ModelErrorKind as K, ModelWarning};
use crate::inertia::Inertia;
use crate::joint::{JointKind, axis_angle, quaternion_to_rotation};
use crate::model::{Base, Model};
use crate::transform::RigidTransform;
use scan::{At, Scan, shown};

/// The name of the world body's link, when the model needs one (MuJoCo's
/// name for the world body).
pub const WORLD_LINK: &str = "world";

/// Geoms lighter than this carry no mass (MuJoCo's `mjEPS`).
const MJ_EPS: f64 = 1e-14;

/// True when `text` is MJCF: its first element is `<mujoco>`.
pub fn is_mjcf(text: &str) -> bool {
    let mut rest = text.strip_prefix('\u{feff}').unwrap_or(text);
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<?") {
            rest = r.split_once("?>").map_or("", |(_, t)| t);
        } else if let Some(r) = rest.strip_prefix("<!--") {
            rest = r.split_once("-->").map_or("", |(_, t)| t);
        } else if let Some(r) = rest.strip_prefix("<!") {
            rest = r.split_once('>').map_or("", |(_, t)| t);
        } else {
            break;
        }
    }
    rest.strip_prefix("<mujoco")
        .is_some_and(|r| r.starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/'))
}

/// Where links and joints are, for the builder's messages.
struct Lines {
    source: String,
    links: HashMap<String, At>,
    joints: HashMap<String, At>,
}

impl Lines {
    fn label(&self, what: &str, name: &str, at: Option<&At>) -> String {
        let base = format!("{what} \"{}\"", name.escape_debug());
        match at {
            Some(a) if a.file == self.source => format!("{base} (line {})", a.line),
            Some(a) => format!("{base} (line {} of {})", a.line, a.file),
            None => base,
        }
    }
}

impl Wording for Lines {
    fn element(&self, element: Element<'_>) -> String {
        match element {
            Element::Link(n) => self.label("body", n, self.links.get(n)),
            Element::Joint(n) => self.label("joint", n, self.joints.get(n)),
            Element::Robot => "<mujoco>".into(),
        }
    }

    fn problem(&self, problem: &Problem) -> String {
        use Problem as P;
        match problem {
            P::NegativeMass(m) => format!("its mass is {m}; mass cannot be negative"),
            P::ZeroAxis([x, y, z]) => {
                format!("axis=\"{x} {y} {z}\" has zero length; a hinge or slide needs a direction")
            }
            P::LimitsReversed { lower, upper } => {
                format!("range=\"{lower} {upper}\": the lower limit is above the upper one")
            }
            P::SeveralRoots(roots) => format!(
                "has {} root bodies ({}); symdyn models one tree",
                roots.len(),
                crate::builder::name_list(roots.iter().map(String::as_str))
            ),
            other => other.to_string(),
        }
    }
}

fn pose(p: &mjcf_rs::Pose) -> RigidTransform {
    let q = p.rotation;
    RigidTransform {
        rotation: quaternion_to_rotation(&[q.x, q.y, q.z, q.w]).map(snap_unit),
        translation: Vector3::new(p.translation.x, p.translation.y, p.translation.z),
    }
}

/// Snaps values within 4 ulps of −1, 0 or 1 to exactly that value, as the
/// URDF reader does for its `rpy` rotations: an axis-aligned MJCF rotation
/// then gives the same matrix whichever way it is written.
fn snap_unit(x: f64) -> f64 {
    const TOL: f64 = 4.0 * f64::EPSILON;
    for target in [-1.0, 0.0, 1.0] {
        if (x - target).abs() <= TOL {
            return target;
        }
    }
    x
}

fn translation(v: Vector3<f64>) -> RigidTransform {
    RigidTransform {
        translation: v,
        ..RigidTransform::identity()
    }
}

/// Reads MJCF text; `source` names it in messages and `dir` is where its
/// includes and meshes are found.
pub(crate) fn build_model(
    text: &str,
    source: &str,
    dir: &Path,
    base: Base,
) -> Result<Model, ModelError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(ModelError::new(
            source,
            "file",
            K::Parse,
            "is empty, not MJCF",
        ));
    }
    let scan = scan::scan(text, source, dir)
        .map_err(|f| ModelError::new(f.file, f.element, f.kind, f.problem))?;
    let root_el = match &scan.root {
        Some(a) => format!("<mujoco> (line {})", a.line),
        None => "<mujoco>".into(),
    };
    let mj = mjcf_rs::Model::from_str(text, dir).map_err(|e| {
        let msg = e.to_string();
        let msg = msg.lines().next().unwrap_or("").to_string();
        ModelError::new(
            source,
            &root_el,
            K::Parse,
            format!("is not valid MJCF: {msg}"),
        )
    })?;
    Reader {
        mj: &mj,
        scan: &scan,
        source,
        dir,
        meshes: HashMap::new(),
    }
    .read(base)
}

struct Reader<'a> {
    mj: &'a mjcf_rs::Model,
    scan: &'a Scan,
    source: &'a str,
    dir: &'a Path,
    meshes: HashMap<String, inertia::MeshProps>,
}

/// A body's joints as the model names them.
struct Named {
    link: Vec<String>,
    joints: Vec<Vec<String>>,
}

impl Reader<'_> {
    /// The place of body `i` (mjcf-rs index, world = 0) in the file.
    fn body_at(&self, i: usize) -> Option<&scan::BodyAt> {
        let same_count = self.scan.bodies.len() + 1 == self.mj.bodies.len();
        let name = self.mj.bodies[i].body.name.as_deref();
        if same_count && i > 0 {
            let b = &self.scan.bodies[i - 1];
            if b.name.as_deref() == name {
                return Some(b);
            }
        }
        name.and_then(|n| {
            self.scan
                .bodies
                .iter()
                .find(|b| b.name.as_deref() == Some(n))
        })
    }

    fn joint_at(&self, body: usize, k: usize, name: &str) -> Option<At> {
        self.scan
            .named
            .get(&("joint", name.to_string()))
            .cloned()
            .or_else(|| self.body_at(body).and_then(|b| b.joints.get(k).cloned()))
    }

    /// File and element of body `i` for a message.
    fn body_el(&self, i: usize, link: &str) -> (String, String) {
        match self.body_at(i) {
            Some(b) => (
                b.at.file.clone(),
                scan::element("body", Some(link), b.at.line),
            ),
            None => (
                self.source.to_string(),
                format!("body \"{}\"", link.escape_debug()),
            ),
        }
    }

    fn names(&self) -> Named {
        let n = self.mj.bodies.len();
        let mut link = Vec::with_capacity(n);
        let mut joints = Vec::with_capacity(n);
        for (i, e) in self.mj.bodies.iter().enumerate() {
            let l = match (&e.body.name, i) {
                (_, 0) => WORLD_LINK.to_string(),
                (Some(name), _) => name.clone(),
                (None, _) => format!("body{i}"),
            };
            let js = e.body.joints.len();
            joints.push(
                e.body
                    .joints
                    .iter()
                    .enumerate()
                    .map(|(k, j)| match &j.name {
                        Some(name) => name.clone(),
                        None if js == 1 => format!("{l}_joint"),
                        None => format!("{l}_joint{k}"),
                    })
                    .collect(),
            );
            link.push(l);
        }
        Named { link, joints }
    }

    fn read(mut self, requested: Base) -> Result<Model, ModelError> {
        let mj = self.mj;
        let names = self.names();
        let children: Vec<Vec<usize>> = {
            let mut c = vec![Vec::new(); mj.bodies.len()];
            for (i, e) in mj.bodies.iter().enumerate().skip(1) {
                c[e.parent.unwrap_or(0)].push(i);
            }
            c
        };
        let moves = |i: usize| -> bool {
            let mut stack = vec![i];
            while let Some(b) = stack.pop() {
                if !mj.bodies[b].body.joints.is_empty() {
                    return true;
                }
                stack.extend(&children[b]);
            }
            false
        };

        // Free joints: only at a child of the world, alone in their body, one tree.
        let mut free_body: Option<usize> = None;
        for (i, e) in mj.bodies.iter().enumerate().skip(1) {
            for (k, j) in e.body.joints.iter().enumerate() {
                if j.type_ != JointType::Free {
                    continue;
                }
                let jname = &names.joints[i][k];
                let at = self.joint_at(i, k, jname);
                let fail = |problem: String| {
                    let (file, el) = match &at {
                        Some(a) => (a.file.clone(), scan::element("joint", Some(jname), a.line)),
                        None => (
                            self.source.to_string(),
                            format!("joint \"{}\"", jname.escape_debug()),
                        ),
                    };
                    ModelError::new(file, el, K::UnsupportedJoint, problem)
                };
                if e.parent != Some(0) {
                    return Err(fail(format!(
                        "is a free joint in body \"{}\", which is not a child of the world body; MuJoCo allows free joints only there",
                        names.link[i].escape_debug()
                    )));
                }
                if e.body.joints.len() > 1 {
                    return Err(fail(format!(
                        "is a free joint in body \"{}\", which has other joints; a free joint must be its body's only joint",
                        names.link[i].escape_debug()
                    )));
                }
                if let Some(other) = free_body {
                    return Err(fail(format!(
                        "is a second free joint (body \"{}\" has one too); symdyn models one floating tree",
                        names.link[other].escape_debug()
                    )));
                }
                free_body = Some(i);
            }
        }
        let tops = &children[0];
        // The root link: the floating body, a lone top body, or the world.
        let (root, base) = match free_body {
            Some(b) => (Some(b), Base::Floating),
            None => {
                let lone = match tops.as_slice() {
                    [t] if mj.bodies[*t].body.joints.is_empty() => Some(*t),
                    _ => None,
                };
                match (requested, lone) {
                    (Base::Floating, Some(t)) => (Some(t), Base::Floating),
                    (Base::Fixed, Some(t))
                        if pose(&mj.bodies[t].body.pose) == RigidTransform::identity() =>
                    {
                        (Some(t), Base::Fixed)
                    }
                    (b, _) => (None, b),
                }
            }
        };

        let mut lines = Lines {
            source: self.source.to_string(),
            links: HashMap::new(),
            joints: HashMap::new(),
        };
        for i in 1..mj.bodies.len() {
            if let Some(b) = self.body_at(i) {
                lines.links.insert(names.link[i].clone(), b.at.clone());
            }
            for (k, j) in names.joints[i].iter().enumerate() {
                if let Some(a) = self.joint_at(i, k, j) {
                    lines.joints.insert(j.clone(), a);
                }
            }
        }
        let mut warnings = Vec::new();
        let mimics = self.equalities(&names, &mut warnings)?;
        let model_name = mj.name.clone().unwrap_or_else(|| self.source.to_string());
        let mut builder = ModelBuilder::worded(self.source, &lines).with_name(model_name);

        // Bodies below the root, in document order (parents first).
        let mut attached = vec![false; mj.bodies.len()];
        match root {
            Some(r) => {
                let inertia = self.body_inertia(r, &names.link[r])?;
                builder.add_link(&names.link[r], inertia)?;
                attached[r] = true;
                for &t in tops.iter().filter(|&&t| t != r) {
                    if moves(t) {
                        let (file, el) = self.body_el(t, &names.link[t]);
                        let problem = format!(
                            "moves independently of body \"{}\", the root of the robot; symdyn models one tree",
                            names.link[r].escape_debug()
                        );
                        return Err(ModelError::new(file, el, K::Roots, problem));
                    }
                    let (file, element) = self.body_el(t, &names.link[t]);
                    warnings.push(ModelWarning {
                        file,
                        element,
                        kind: K::Roots,
                        problem: "is fixed to the world, not part of the floating robot; ignored"
                            .into(),
                    });
                }
            }
            None => {
                builder.add_link(WORLD_LINK, Inertia::zero())?;
                attached[0] = true;
            }
        }
        for i in 1..mj.bodies.len() {
            let parent = mj.bodies[i].parent.unwrap_or(0);
            if attached[i] || !attached[parent] {
                continue;
            }
            attached[i] = true;
            self.add_body(&mut builder, i, parent, &names, &mimics, &mut warnings)?;
        }
        let mut model = builder.finish(base)?;
        if let Some(b) = free_body
            && let Some(name) = &mj.bodies[b].body.joints[0].name
        {
            // The free-flyer keeps the file's name for the free joint.
            if model.joints.iter().skip(1).any(|j| &j.name == name) {
                let problem = "is the free joint's name and another joint's; rename one";
                return Err(ModelError::new(
                    self.source,
                    lines.element(Element::Joint(name)),
                    K::DuplicateName,
                    problem,
                ));
            }
            model.joints[0].name = name.clone();
        }
        for (kind, at) in &self.scan.ignored {
            warnings.push(ModelWarning {
                file: at.file.clone(),
                element: scan::element(kind, None, at.line),
                kind: K::Parse,
                problem: format!(
                    "{} are not part of the rigid-body model; ignored",
                    plural(kind)
                ),
            });
        }
        // MuJoCo's default; symdyn's gravity is the generator's option, so a
        // file that asks for another one must be told.
        let g = self.mj.option.gravity;
        if g != [0.0, 0.0, -9.81] {
            warnings.push(ModelWarning {
                file: self.source.to_string(),
                element: "<option gravity>".into(),
                kind: K::Parse,
                problem: format!(
                    "gravity=\"{} {} {}\" is not read: the dynamics use the generator's gravity (default 0 0 -9.81); pass --gravity {} {} {} (Options::gravity) for the file's",
                    g[0], g[1], g[2], g[0], g[1], g[2]
                ),
            });
        }
        for (value, at) in &self.scan.mesh_inertia {
            warnings.push(ModelWarning {
                file: at.file.clone(),
                element: scan::element("mesh", None, at.line),
                kind: K::InvalidInertia,
                problem: format!(
                    "inertia=\"{}\": symdyn computes mesh inertia as MuJoCo's legacy mode does (the mesh as given, not its convex hull or shell)",
                    shown(value)
                ),
            });
        }
        model.warnings.extend(warnings);
        Ok(model)
    }

    /// Adds body `i` under `parent`: its joints (a chain of massless links
    /// when there are several, or when a joint is not at the body origin)
    /// and then the body itself.
    fn add_body(
        &mut self,
        builder: &mut ModelBuilder<'_>,
        i: usize,
        parent: usize,
        names: &Named,
        mimics: &HashMap<String, MimicSpec>,
        warnings: &mut Vec<ModelWarning>,
    ) -> Result<(), ModelError> {
        let body = &self.mj.bodies[i].body;
        let link = &names.link[i];
        let inertia = self.body_inertia(i, link)?;
        let autolimits = self.mj.compiler.autolimits;
        let mut parent_link = names.link[parent].clone();
        let mut offset = pose(&body.pose);
        let n = body.joints.len();
        for (k, j) in body.joints.iter().enumerate() {
            let jname = &names.joints[i][k];
            let at = |a: &At| scan::element("joint", Some(jname), a.line);
            let pos = Vector3::from(j.pos);
            let axis = Vector3::from(j.axis);
            let limited = j.limited.resolve(autolimits, j.range.is_some());
            let range = if limited {
                match j.range {
                    Some(r) => Some(r),
                    None => {
                        let a = self.joint_at(i, k, jname);
                        let (file, el) = match &a {
                            Some(a) => (a.file.clone(), at(a)),
                            None => (
                                self.source.to_string(),
                                format!("joint \"{}\"", jname.escape_debug()),
                            ),
                        };
                        return Err(ModelError::new(
                            file,
                            el,
                            K::InvalidLimits,
                            "is limited but has no range",
                        ));
                    }
                }
            } else {
                None
            };
            let limits = Limits {
                lower: range.map(|r| r[0]),
                upper: range.map(|r| r[1]),
                ..Limits::default()
            };
            let unit = axis.try_normalize(0.0).unwrap_or(axis);
            // The XML places the body at q = ref: q = 0 is −ref from there.
            let (kind, back, spec_axis) = match j.type_ {
                JointType::Hinge => (
                    if limited {
                        JointKind::Revolute
                    } else {
                        JointKind::Continuous
                    },
                    RigidTransform {
                        rotation: if j.ref_ == 0.0 {
                            Matrix3::identity()
                        } else {
                            axis_angle(&unit, -j.ref_)
                        },
                        translation: Vector3::zeros(),
                    },
                    Some(axis),
                ),
                JointType::Slide => (
                    JointKind::Prismatic,
                    translation(-unit * j.ref_),
                    Some(axis),
                ),
                JointType::Ball => {
                    if limited {
                        let (file, element) = match self.joint_at(i, k, jname) {
                            Some(a) => (a.file.clone(), at(&a)),
                            None => (
                                self.source.to_string(),
                                format!("joint \"{}\"", jname.escape_debug()),
                            ),
                        };
                        warnings.push(ModelWarning {
                            file,
                            element,
                            kind: K::InvalidLimits,
                            problem: "its range is a cone limit of a ball joint, which symdyn does not model; ignored".into(),
                        });
                    }
                    (JointKind::Spherical, RigidTransform::identity(), None)
                }
                JointType::Free => unreachable!("free joints are the base, checked before"),
            };
            let mut spec = JointSpec::new(jname.clone(), kind, axis);
            spec.axis = spec_axis;
            spec.limits = if kind == JointKind::Spherical {
                Limits::default()
            } else {
                limits
            };
            spec.mimic = mimics.get(jname).cloned();
            // Reflected rotor inertia, which MuJoCo adds to M's diagonal.
            spec.armature = j.armature;
            let placement = offset.compose(&translation(pos)).compose(&back);
            let last = k + 1 == n;
            if last && pos == Vector3::zeros() {
                builder.add_body(
                    Some(Parent::Link(&parent_link)),
                    placement,
                    spec,
                    link,
                    inertia,
                )?;
                return Ok(());
            }
            let between = format!("{link}:{jname}");
            builder.add_body(
                Some(Parent::Link(&parent_link)),
                placement,
                spec,
                &between,
                Inertia::zero(),
            )?;
            parent_link = between;
            offset = translation(-pos);
        }
        builder.add_body(
            Some(Parent::Link(&parent_link)),
            offset,
            JointSpec::fixed(format!("{link}_fixed")),
            link,
            inertia,
        )?;
        Ok(())
    }

    /// `<equality><joint>`: linear ones become mimic joints (MuJoCo:
    /// `q1 − ref1 = c0 + c1 (q2 − ref2)`); others are warned about.
    fn equalities(
        &self,
        names: &Named,
        warnings: &mut Vec<ModelWarning>,
    ) -> Result<HashMap<String, MimicSpec>, ModelError> {
        let mut out = HashMap::new();
        let mut warned: Vec<&str> = Vec::new();
        let mut warn_kind =
            |kind: &'static str, problem: &str, warnings: &mut Vec<ModelWarning>| {
                if warned.contains(&kind) {
                    return;
                }
                warned.push(kind);
                // The first constraint of the kind, else the file's root.
                let first = self
                    .scan
                    .equality_kinds
                    .iter()
                    .find(|(k, _)| *k == kind)
                    .map(|(_, at)| at)
                    .or(self.scan.root.as_ref());
                let (file, element) = match first {
                    Some(a) => (
                        a.file.clone(),
                        format!("<equality><{kind}> (line {})", a.line),
                    ),
                    None => (self.source.to_string(), format!("<equality><{kind}>")),
                };
                warnings.push(ModelWarning {
                    file,
                    element,
                    kind: K::Mimic,
                    problem: problem.into(),
                });
            };
        let find = |name: &str| -> Option<(usize, usize)> {
            names
                .joints
                .iter()
                .enumerate()
                .find_map(|(b, js)| js.iter().position(|j| j == name).map(|k| (b, k)))
        };
        for e in &self.mj.equality {
            match e {
                Equality::Joint(j) => {
                    let el = || {
                        let at = self
                            .scan
                            .named
                            .get(&("equality", j.common.name.clone().unwrap_or_default()));
                        match at {
                            Some(a) => (
                                a.file.clone(),
                                format!(
                                    "<equality><joint joint1=\"{}\"> (line {})",
                                    j.joint1.escape_debug(),
                                    a.line
                                ),
                            ),
                            None => (
                                self.source.to_string(),
                                format!("<equality><joint joint1=\"{}\">", j.joint1.escape_debug()),
                            ),
                        }
                    };
                    let c = j.polycoef;
                    let warn = |problem: String, warnings: &mut Vec<ModelWarning>| {
                        let (file, element) = el();
                        warnings.push(ModelWarning {
                            file,
                            element,
                            kind: K::Mimic,
                            problem,
                        });
                    };
                    if !j.common.active {
                        warn("is inactive; ignored".into(), warnings);
                        continue;
                    }
                    let Some(j2) = &j.joint2 else {
                        warn("holds joint1 at a constant (no joint2), which symdyn does not model; ignored".into(), warnings);
                        continue;
                    };
                    if c[2] != 0.0 || c[3] != 0.0 || c[4] != 0.0 {
                        warn(
                            format!(
                                "polycoef=\"{} {} {} {} {}\" is not linear; symdyn models q1 = c0 + c1·q2 only; ignored",
                                c[0], c[1], c[2], c[3], c[4]
                            ),
                            warnings,
                        );
                        continue;
                    }
                    let (Some((b1, k1)), Some((b2, k2))) = (find(&j.joint1), find(j2)) else {
                        let (file, element) = el();
                        let missing = if find(&j.joint1).is_none() {
                            &j.joint1
                        } else {
                            j2
                        };
                        return Err(ModelError::new(
                            file,
                            element,
                            K::Mimic,
                            format!(
                                "names joint \"{}\", which does not exist",
                                missing.escape_debug()
                            ),
                        ));
                    };
                    let ref1 = self.mj.bodies[b1].body.joints[k1].ref_;
                    let ref2 = self.mj.bodies[b2].body.joints[k2].ref_;
                    if out.contains_key(&j.joint1) {
                        warn("is a second equality on joint1; ignored".into(), warnings);
                        continue;
                    }
                    out.insert(
                        j.joint1.clone(),
                        MimicSpec {
                            joint: j2.clone(),
                            multiplier: c[1],
                            offset: ref1 + c[0] - c[1] * ref2,
                        },
                    );
                }
                Equality::Connect(_) => warn_kind(
                    "connect",
                    "connect constraints (closed loops) are not modelled; the tree is kept open and they are ignored",
                    warnings,
                ),
                Equality::Weld(_) => warn_kind(
                    "weld",
                    "weld constraints are not modelled; ignored",
                    warnings,
                ),
                Equality::Tendon(_) => warn_kind(
                    "tendon",
                    "tendon constraints are not modelled; ignored",
                    warnings,
                ),
            }
        }
        Ok(out)
    }

    /// Body `i`'s mass properties: its `<inertial>`, or from its geoms.
    fn body_inertia(&mut self, i: usize, link: &str) -> Result<LinkInertia, ModelError> {
        let body = &self.mj.bodies[i].body;
        let from_geoms = match self.mj.compiler.inertia_from_geom {
            InertiaFromGeom::True => true,
            InertiaFromGeom::False => false,
            InertiaFromGeom::Auto => body.inertial.is_none(),
        };
        if !from_geoms {
            let Some(inertial) = &body.inertial else {
                return Ok(Inertia::zero().into());
            };
            let moments = match inertial.inertia {
                InertiaSpec::Diagonal(d) => Matrix3::from_diagonal(&Vector3::from(d)),
                InertiaSpec::Full(f) => {
                    Matrix3::new(f[0], f[3], f[4], f[3], f[1], f[5], f[4], f[5], f[2])
                }
            };
            return Ok(LinkInertia {
                mass: inertial.mass,
                frame: pose(&inertial.pose),
                moments,
            });
        }
        let (lo, hi) = self.scan.group_range;
        let mut total = Inertia::zero();
        let geoms_at: Vec<scan::GeomAt> =
            self.body_at(i).map(|b| b.geoms.clone()).unwrap_or_default();
        for (gi, g) in body.geoms.iter().enumerate() {
            if g.group < lo || g.group > hi || g.mass.is_some_and(|m| m <= MJ_EPS) {
                continue;
            }
            let density = g.density.unwrap_or(1000.0);
            if g.mass.is_none() && density <= MJ_EPS {
                continue;
            }
            let (efile, eel) = self.body_el(i, link);
            let fail =
                |kind, problem: String| ModelError::new(efile.clone(), eel.clone(), kind, problem);
            if geoms_at.get(gi).is_some_and(|a| a.shell) {
                return Err(fail(K::InvalidInertia, "has no <inertial>, and a geom with shellinertia=\"true\", which symdyn does not compute; give the body an <inertial>".into()));
            }
            let gp = pose(&g.pose);
            let (volume, unit, rotation, centre) = if g.type_ == GeomType::Mesh {
                let Some(mname) = &g.mesh else {
                    return Err(fail(
                        K::Parse,
                        "has a mesh geom without a mesh attribute".into(),
                    ));
                };
                let props = self.mesh(mname).map_err(|p| fail(K::Io, format!("has no <inertial>, so its inertia comes from its geoms, but mesh \"{}\" {p}", mname.escape_debug())))?;
                (
                    props.volume,
                    props.inertia,
                    gp.rotation,
                    gp.transform_point(&props.com),
                )
            } else {
                let (size, rotation, centre) = match (g.fromto, g.type_) {
                    (
                        Some(ft),
                        GeomType::Capsule
                        | GeomType::Cylinder
                        | GeomType::Box
                        | GeomType::Ellipsoid,
                    ) => {
                        let (a, b) = (
                            Vector3::new(ft[0], ft[1], ft[2]),
                            Vector3::new(ft[3], ft[4], ft[5]),
                        );
                        let half = (b - a).norm() / 2.0;
                        let size = match g.type_ {
                            GeomType::Capsule | GeomType::Cylinder => [g.size[0], half, 0.0],
                            _ => [g.size[0], g.size[0], half],
                        };
                        let rot = if half > 0.0 {
                            inertia::z_onto(b - a)
                        } else {
                            Matrix3::identity()
                        };
                        (size, rot, (a + b) / 2.0)
                    }
                    _ => (g.size, gp.rotation, gp.translation),
                };
                match inertia::primitive(g.type_, size) {
                    Some((v, unit)) => (v, unit, rotation, centre),
                    None => continue,
                }
            };
            let mass = g.mass.unwrap_or(density * volume);
            total = total.combined(&inertia::placed(mass, volume, &unit, &rotation, centre));
        }
        Ok(total.into())
    }

    /// A mesh asset's properties, loaded once: its vertices scaled, then
    /// moved into its `refpos`/`refquat` frame, as MuJoCo does.
    fn mesh(&mut self, name: &str) -> Result<inertia::MeshProps, String> {
        let Some(mesh) = self.mj.assets.mesh(name) else {
            return Err("is not defined in <asset>".into());
        };
        if let Some(p) = self.meshes.get(name) {
            return Ok(*p);
        }
        let mut tri = if let (Some(v), Some(f)) = (&mesh.inline_vertices, &mesh.inline_faces) {
            let tri = inertia::TriMesh {
                vertices: v
                    .chunks_exact(3)
                    .map(|c| Vector3::new(c[0], c[1], c[2]))
                    .collect(),
                triangles: f
                    .chunks_exact(3)
                    .map(|c| [c[0] as usize, c[1] as usize, c[2] as usize])
                    .collect(),
            };
            if tri
                .triangles
                .iter()
                .flatten()
                .any(|&k| k >= tri.vertices.len())
            {
                return Err("has a face naming a missing vertex".into());
            }
            tri
        } else {
            let Some(path) = self.mj.resolve_mesh_file(mesh, self.dir) else {
                return Err("has no file and no inline vertices and faces".into());
            };
            if !path.is_file() {
                return Err(format!("(file \"{}\") does not exist", path.display()));
            }
            inertia::load_mesh(&path).map_err(|e| format!("(file \"{}\") {e}", path.display()))?
        };
        let scale = Vector3::from(if mesh.scale == [0.0; 3] {
            [1.0; 3]
        } else {
            mesh.scale
        });
        let reference = pose(&mesh.refpose).inverse();
        for v in &mut tri.vertices {
            *v = reference.transform_point(&v.component_mul(&scale));
        }
        let props = inertia::mesh_props(&tri, [1.0; 3])?;
        self.meshes.insert(name.to_string(), props);
        Ok(props)
    }
}

fn plural(kind: &str) -> &'static str {
    match kind {
        "tendon" => "tendons",
        "actuator" => "actuators",
        "sensor" => "sensors",
        "contact" => "contact pairs and exclusions",
        "keyframe" => "keyframes",
        _ => "these elements",
    }
}
