//! The XML pass before mjcf-rs: every file of the model (the main file and
//! its `<include>`s, in the order MuJoCo splices them) read with roxmltree,
//! which keeps positions, so that errors name a line; and the checks mjcf-rs
//! skips (it accepts a missing include only as a bare I/O error, unknown
//! class names, zero quaternions, negative masses, words where numbers
//! belong, unknown joint and geom types). The pass also records where each
//! body, joint and geom is, in document order, for the messages of the
//! mapping that follows.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, SymmetricEigen};

use crate::error::ModelErrorKind as K;

/// Deepest `<include>` nesting accepted (a cycle is reported before it).
const MAX_INCLUDE_DEPTH: usize = 16;

/// Where an element is: the file (as messages name it) and the line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct At {
    pub file: String,
    pub line: u32,
}

/// A `<body>` as written, with its joints and geoms in document order.
#[derive(Debug, Clone)]
pub(super) struct BodyAt {
    pub name: Option<String>,
    pub at: At,
    pub joints: Vec<At>,
    pub geoms: Vec<GeomAt>,
}

/// A `<geom>` as written: whether it asks for a shell inertia.
#[derive(Debug, Clone)]
pub(super) struct GeomAt {
    pub shell: bool,
}

/// An error of the pass: file, element (with its line) and problem.
#[derive(Debug)]
pub(super) struct Found {
    pub file: String,
    pub element: String,
    pub kind: K,
    pub problem: String,
}

/// What the pass found.
#[derive(Debug, Default)]
pub(super) struct Scan {
    /// Every `<body>` below `<worldbody>`, in document order (mjcf-rs's body order).
    pub bodies: Vec<BodyAt>,
    /// Named elements by tag kind (`joint`, `mesh`, `equality`…) and name.
    pub named: HashMap<(&'static str, String), At>,
    /// `<compiler inertiagrouprange>`, default `0 5`.
    pub group_range: (i32, i32),
    /// Line of the `<mujoco>` root of the main file.
    pub root: Option<At>,
    /// Sections present that symdyn does not read: tag → first place.
    pub ignored: Vec<(&'static str, At)>,
    /// Kinds of `<equality>` constraints present (`connect`, `weld`, …) → first place.
    pub equality_kinds: Vec<(&'static str, At)>,
    /// The `<mesh inertia>` values other than `legacy` given, with where.
    pub mesh_inertia: Vec<(String, At)>,
    /// Every `class`/`childclass` used: the element as messages name it, the class, where.
    pub class_refs: Vec<(String, String, At)>,
    /// Every `<default class>` defined.
    pub classes: HashSet<String>,
}

/// Shown in a message: escaped, at most 60 characters.
pub(super) fn shown(value: &str) -> String {
    const MAX: usize = 60;
    let mut s: String = value.chars().take(MAX).collect();
    if value.chars().count() > MAX {
        s.push('…');
    }
    s.escape_debug().to_string()
}

/// `tag "name" (line N)`, or `tag (line N)` without a name.
pub(super) fn element(tag: &str, name: Option<&str>, line: u32) -> String {
    match name {
        Some(n) => format!("{tag} \"{}\" (line {line})", n.escape_debug()),
        None => format!("<{tag}> (line {line})"),
    }
}

/// Numbers an attribute holds: `(min, max)` counts; `None` for attributes
/// that are not numeric (or that symdyn does not read).
fn numeric(tag: &str, attr: &str) -> Option<(usize, usize)> {
    let placed = matches!(tag, "body" | "frame" | "inertial" | "geom" | "site");
    Some(match attr {
        "pos" if placed || tag == "joint" => (3, 3),
        "quat" if placed => (4, 4),
        "euler" | "zaxis" if placed => (3, 3),
        "axisangle" if placed => (4, 4),
        "xyaxes" if placed => (6, 6),
        "axis" if tag == "joint" => (3, 3),
        "range" if tag == "joint" => (2, 2),
        "ref" | "armature" | "damping" | "stiffness" | "springref" | "frictionloss"
            if tag == "joint" =>
        {
            (1, 1)
        }
        "mass" if matches!(tag, "inertial" | "geom") => (1, 1),
        "diaginertia" if tag == "inertial" => (3, 3),
        "fullinertia" if tag == "inertial" => (6, 6),
        "size" if tag == "geom" => (1, 3),
        "fromto" if tag == "geom" => (6, 6),
        "density" if tag == "geom" => (1, 1),
        "scale" if tag == "mesh" => (3, 3),
        "polycoef" if tag == "joint" => (1, 5),
        _ => return None,
    })
}

/// The numbers of an attribute, each finite, as many as `(min, max)`.
pub(super) fn numbers(value: &str, (min, max): (usize, usize)) -> Result<Vec<f64>, (K, String)> {
    let mut out = Vec::new();
    for w in value.split_whitespace() {
        match w.parse::<f64>() {
            Ok(x) if x.is_finite() => out.push(x),
            Ok(_) => {
                return Err((
                    K::NonFinite,
                    format!(
                        "contains {}, which is not a finite number; every number must be finite",
                        shown(w)
                    ),
                ));
            }
            Err(_) => {
                return Err((
                    K::Parse,
                    format!("contains \"{}\", which is not a number", shown(w)),
                ));
            }
        }
    }
    if out.len() < min || out.len() > max {
        let expected = match (min, max) {
            (1, 1) => "one number".to_string(),
            (a, b) if a == b => format!("{a} numbers separated by spaces"),
            (a, b) => format!("{a} to {b} numbers separated by spaces"),
        };
        return Err((
            K::Parse,
            format!("has {} numbers; expected {expected}", out.len()),
        ));
    }
    Ok(out)
}

const JOINT_TYPES: &[&str] = &["hinge", "slide", "ball", "free"];
const GEOM_TYPES: &[&str] = &[
    "plane",
    "hfield",
    "sphere",
    "capsule",
    "ellipsoid",
    "cylinder",
    "box",
    "mesh",
    "sdf",
];
/// Sections symdyn does not read, warned about once each.
const IGNORED: &[&str] = &["tendon", "actuator", "sensor", "contact", "keyframe"];

struct Walker {
    scan: Scan,
    /// Files being read, innermost last (for cycles).
    open: Vec<PathBuf>,
}

/// Reads `text` (from `file`, displayed as `source`; includes resolve from
/// `dir`) and every file it includes.
pub(super) fn scan(text: &str, source: &str, dir: &Path) -> Result<Scan, Found> {
    let mut w = Walker {
        scan: Scan {
            group_range: (0, 5),
            ..Scan::default()
        },
        open: Vec::new(),
    };
    w.document(text, source, dir, true)?;
    // Every class named exists (MuJoCo refuses an unknown one; mjcf-rs drops it).
    for (label, class, at) in std::mem::take(&mut w.scan.class_refs) {
        if class != "main" && !w.scan.classes.contains(&class) {
            let mut known: Vec<&str> = w.scan.classes.iter().map(String::as_str).collect();
            known.sort_unstable();
            let known = if known.is_empty() {
                "the model defines none".to_string()
            } else {
                format!("defined classes: {}", crate::builder::name_list(known))
            };
            return Err(Found {
                element: label,
                file: at.file,
                kind: K::Parse,
                problem: format!(
                    "names class \"{}\", which no <default class> defines ({known})",
                    class.escape_debug()
                ),
            });
        }
    }
    Ok(w.scan)
}

impl Walker {
    fn document(&mut self, text: &str, source: &str, dir: &Path, main: bool) -> Result<(), Found> {
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        };
        let doc = roxmltree::Document::parse_with_options(text, opts).map_err(|e| {
            let p = e.pos();
            Found {
                file: source.to_string(),
                element: format!("XML at line {}, column {}", p.row, p.col),
                kind: K::Parse,
                problem: format!("is not well-formed XML: {e}"),
            }
        })?;
        let root = doc.root_element();
        let line = |n: roxmltree::Node<'_, '_>| doc.text_pos_at(n.range().start).row;
        let at = |n: roxmltree::Node<'_, '_>| At {
            file: source.to_string(),
            line: line(n),
        };
        if root.tag_name().name() != "mujoco" {
            let what = if main {
                "is the root element: this is XML, but not MJCF, whose root element is <mujoco>"
            } else {
                "is the root element of an included file; MJCF includes have the root <mujoco>"
            };
            return Err(Found {
                file: source.to_string(),
                element: element(root.tag_name().name(), None, line(root)),
                kind: K::Parse,
                problem: what.into(),
            });
        }
        if main {
            self.scan.root = Some(at(root));
        }
        self.element(root, source, dir, &doc, &mut Vec::new(), false)
    }

    /// Walks `node` and its children. `bodies` is the stack of open bodies
    /// (indices into `scan.bodies`); `in_world` is true below `<worldbody>`.
    fn element(
        &mut self,
        node: roxmltree::Node<'_, '_>,
        source: &str,
        dir: &Path,
        doc: &roxmltree::Document<'_>,
        bodies: &mut Vec<usize>,
        in_world: bool,
    ) -> Result<(), Found> {
        let tag = node.tag_name().name();
        let line = doc.text_pos_at(node.range().start).row;
        let at = At {
            file: source.to_string(),
            line,
        };
        let name = node.attribute("name");
        let label = match (tag, node.parent_element().and_then(|p| p.attribute("name"))) {
            ("inertial", Some(body)) => {
                format!(
                    "<inertial> of body \"{}\" (line {line})",
                    body.escape_debug()
                )
            }
            _ => element(tag, name, line),
        };
        let fail = |kind, problem: String| Found {
            file: source.to_string(),
            element: label.clone(),
            kind,
            problem,
        };
        let in_default = node.ancestors().any(|a| a.tag_name().name() == "default");

        // Numbers, wherever an element with numeric attributes is (defaults too).
        for a in node.attributes() {
            if let Some(count) = numeric(tag, a.name()) {
                let v = numbers(a.value(), count).map_err(|(kind, p)| {
                    fail(
                        kind,
                        format!("attribute {}=\"{}\" {p}", a.name(), shown(a.value())),
                    )
                })?;
                if a.name() == "quat" && v.iter().all(|x| *x == 0.0) {
                    return Err(fail(
                        K::Parse,
                        "attribute quat=\"0 0 0 0\" is a zero quaternion, which is no rotation"
                            .into(),
                    ));
                }
            }
        }
        if let Some(class) = node.attribute("class").or(node.attribute("childclass")) {
            if tag == "default" {
                self.scan.classes.insert(class.to_string());
            } else {
                self.scan
                    .class_refs
                    .push((label.clone(), class.to_string(), at.clone()));
            }
        }
        if let (Some(class), true) = (
            node.attribute("childclass"),
            node.attribute("class").is_some(),
        ) {
            self.scan
                .class_refs
                .push((label.clone(), class.to_string(), at.clone()));
        }

        match tag {
            "include" => return self.include(node, source, dir, &at, bodies, in_world),
            "compiler" => {
                if let Some(r) = node.attribute("inertiagrouprange") {
                    let v: Vec<i32> = r
                        .split_whitespace()
                        .map(str::parse)
                        .collect::<Result<_, _>>()
                        .unwrap_or_default();
                    match v.as_slice() {
                        [a, b] => self.scan.group_range = (*a, *b),
                        _ => {
                            return Err(fail(
                                K::Parse,
                                format!(
                                    "attribute inertiagrouprange=\"{}\" is not two integers",
                                    shown(r)
                                ),
                            ));
                        }
                    }
                }
            }
            "joint" if node.parent_element().map(|p| p.tag_name().name()) != Some("equality") => {
                if let Some(t) = node.attribute("type")
                    && !JOINT_TYPES.contains(&t)
                {
                    return Err(fail(
                        K::UnsupportedJoint,
                        format!(
                            "has type \"{}\", which MJCF does not define (hinge, slide, ball, free)",
                            shown(t)
                        ),
                    ));
                }
            }
            "geom" => {
                if let Some(t) = node.attribute("type")
                    && !GEOM_TYPES.contains(&t)
                {
                    return Err(fail(
                        K::Parse,
                        format!(
                            "has type \"{}\", which MJCF does not define ({})",
                            shown(t),
                            GEOM_TYPES.join(", ")
                        ),
                    ));
                }
            }
            "inertial" if !in_default => self.inertial(node, &fail)?,
            "mesh" if node.parent_element().map(|p| p.tag_name().name()) == Some("asset") => {
                if let Some(i) = node.attribute("inertia")
                    && i != "legacy"
                {
                    self.scan.mesh_inertia.push((i.to_string(), at.clone()));
                }
            }
            t @ ("connect" | "weld" | "tendon" | "flex" | "flexvert")
                if node.parent_element().map(|p| p.tag_name().name()) == Some("equality") =>
            {
                let kind = ["connect", "weld", "tendon", "flex", "flexvert"]
                    .into_iter()
                    .find(|k| *k == t)
                    .unwrap_or("constraint");
                if !self.scan.equality_kinds.iter().any(|(k, _)| *k == kind) {
                    self.scan.equality_kinds.push((kind, at.clone()));
                }
            }
            t if IGNORED.contains(&t)
                && node.parent_element().map(|p| p.tag_name().name()) == Some("mujoco")
                && node.children().any(|c| c.is_element()) =>
            {
                let t = IGNORED
                    .iter()
                    .find(|i| **i == t)
                    .copied()
                    .unwrap_or("section");
                if !self.scan.ignored.iter().any(|(k, _)| *k == t) {
                    self.scan.ignored.push((t, at.clone()));
                }
            }
            _ => {}
        }

        // Records, outside <default>.
        let mut pushed = false;
        if !in_default && in_world {
            match tag {
                "body" => {
                    self.scan.bodies.push(BodyAt {
                        name: name.map(str::to_string),
                        at: at.clone(),
                        joints: Vec::new(),
                        geoms: Vec::new(),
                    });
                    bodies.push(self.scan.bodies.len() - 1);
                    pushed = true;
                }
                "joint" | "freejoint" => {
                    // Joints inside a <frame> are dropped by mjcf-rs; only direct children count.
                    if node.parent_element().map(|p| p.tag_name().name()) == Some("body")
                        && let Some(&b) = bodies.last()
                    {
                        self.scan.bodies[b].joints.push(at.clone());
                    }
                }
                "geom" => {
                    if let Some(&b) = bodies.last() {
                        let shell = matches!(node.attribute("shellinertia"), Some("true"));
                        self.scan.bodies[b].geoms.push(GeomAt { shell });
                    }
                }
                _ => {}
            }
        }
        if let Some(n) = name {
            let kind = match tag {
                "body" => Some("body"),
                "joint" | "freejoint" if !in_default => {
                    if node.parent_element().map(|p| p.tag_name().name()) == Some("equality") {
                        Some("equality")
                    } else {
                        Some("joint")
                    }
                }
                "mesh" => Some("mesh"),
                "geom" if !in_default => Some("geom"),
                _ => None,
            };
            if let Some(k) = kind {
                self.scan
                    .named
                    .entry((k, n.to_string()))
                    .or_insert(at.clone());
            }
        }
        let world = in_world || tag == "worldbody";
        for child in node.children().filter(|c| c.is_element()) {
            self.element(child, source, dir, doc, bodies, world)?;
        }
        if pushed {
            bodies.pop();
        }
        Ok(())
    }

    /// An `<inertial>`: a non-negative mass and a positive-definite inertia
    /// that satisfies the triangle inequality, as MuJoCo requires.
    fn inertial(
        &self,
        node: roxmltree::Node<'_, '_>,
        fail: &dyn Fn(K, String) -> Found,
    ) -> Result<(), Found> {
        let get = |a: &str, n| node.attribute(a).and_then(|v| numbers(v, (n, n)).ok());
        match get("mass", 1) {
            None => {
                return Err(fail(
                    K::Parse,
                    "has no mass attribute; MJCF requires one".into(),
                ));
            }
            Some(m) if m[0] < 0.0 => {
                return Err(fail(
                    K::InvalidInertia,
                    format!(
                        "attribute mass=\"{}\" is negative; mass cannot be negative",
                        m[0]
                    ),
                ));
            }
            _ => {}
        }
        let m = if let Some(d) = get("diaginertia", 3) {
            Matrix3::from_diagonal(&nalgebra::Vector3::new(d[0], d[1], d[2]))
        } else if let Some(f) = get("fullinertia", 6) {
            Matrix3::new(f[0], f[3], f[4], f[3], f[1], f[5], f[4], f[5], f[2])
        } else {
            return Err(fail(
                K::Parse,
                "has neither diaginertia nor fullinertia; MJCF requires one".into(),
            ));
        };
        let size = m.amax();
        let e = if size > 0.0 {
            SymmetricEigen::new(m / size).eigenvalues * size
        } else {
            nalgebra::Vector3::zeros()
        };
        let tol = 1e-9 * size.max(1e-300);
        if e.iter().any(|&x| x < -tol) {
            return Err(fail(
                K::InvalidInertia,
                format!(
                    "its inertia is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e}); MuJoCo refuses it",
                    e[0], e[1], e[2]
                ),
            ));
        }
        Ok(())
    }

    fn include(
        &mut self,
        node: roxmltree::Node<'_, '_>,
        source: &str,
        dir: &Path,
        at: &At,
        bodies: &mut Vec<usize>,
        in_world: bool,
    ) -> Result<(), Found> {
        let el = element("include", None, at.line);
        let fail = |kind, problem: String| Found {
            file: source.to_string(),
            element: el.clone(),
            kind,
            problem,
        };
        let Some(file) = node.attribute("file") else {
            return Err(fail(K::Parse, "has no file attribute".into()));
        };
        let path = dir.join(file);
        let canon = path.canonicalize().unwrap_or(path.clone());
        if self.open.contains(&canon) || self.open.len() >= MAX_INCLUDE_DEPTH {
            return Err(fail(
                K::Cycle,
                format!(
                    "includes \"{}\", which is already being read: the includes form a cycle",
                    shown(file)
                ),
            ));
        }
        let text = std::fs::read_to_string(&path).map_err(|e| {
            fail(
                K::Io,
                format!(
                    "names file \"{}\", which cannot be read: {e}",
                    path.display()
                ),
            )
        })?;
        let shown_path = path.display().to_string();
        let sub_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.open.push(canon);
        // The included file's children are spliced in place of <include>.
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        };
        let doc = roxmltree::Document::parse_with_options(&text, opts).map_err(|e| {
            let p = e.pos();
            Found {
                file: shown_path.clone(),
                element: format!("XML at line {}, column {}", p.row, p.col),
                kind: K::Parse,
                problem: format!("is not well-formed XML: {e}"),
            }
        })?;
        let root = doc.root_element();
        if root.tag_name().name() != "mujoco" {
            return Err(Found {
                file: shown_path,
                element: element(
                    root.tag_name().name(),
                    None,
                    doc.text_pos_at(root.range().start).row,
                ),
                kind: K::Parse,
                problem:
                    "is the root element of an included file; MJCF includes have the root <mujoco>"
                        .into(),
            });
        }
        for child in root.children().filter(|c| c.is_element()) {
            self.element(child, &shown_path, &sub_dir, &doc, bodies, in_world)?;
        }
        self.open.pop();
        Ok(())
    }
}
