//! URDF → [`Model`]: a streaming pre-check of the XML (line numbers, every
//! number, required attributes, duplicated elements), parsing with `urdf-rs`,
//! and one [`ModelBuilder`] call per link and joint, which validates the tree
//! and the physics and merges fixed joints. What stays here is URDF's syntax
//! and its words in messages.
//!
//! The pre-check exists because `urdf-rs` is lenient where symdyn must not be:
//! it parses `NaN` and `inf` as numbers, silently drops words it cannot parse
//! inside a vector (`xyz="0 junk 0 1"` reads as `[0, 0, 1]`), keeps one of two
//! `<origin>` elements, and reports errors without saying where they are.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};
use quick_xml::events::{BytesStart, Event};

use crate::builder::{
    Element, JointSpec, Limits, LinkInertia, MimicSpec, ModelBuilder, Parent, Problem, Wording,
    name_list,
};
use crate::error::{ModelError, ModelErrorKind as K};
use crate::joint::JointKind;
use crate::model::{Base, Model};
use crate::transform::RigidTransform;

/// Deepest element nesting accepted; URDF needs 5 (`robot/link/visual/geometry/mesh`).
pub const MAX_XML_DEPTH: usize = 32;

/// Where each link and joint starts in the file, for messages.
#[derive(Default)]
struct Lines {
    links: HashMap<String, usize>,
    joints: HashMap<String, usize>,
}

impl Lines {
    fn joint_el(&self, name: &str) -> String {
        with_line(
            format!("joint \"{}\"", name.escape_debug()),
            self.joints.get(name),
        )
    }

    fn link_el(&self, name: &str) -> String {
        with_line(
            format!("link \"{}\"", name.escape_debug()),
            self.links.get(name),
        )
    }
}

fn with_line(el: String, line: Option<&usize>) -> String {
    match line {
        Some(l) => format!("{el} (line {l})"),
        None => el,
    }
}

/// An attribute value for a message: escaped and shortened.
fn shown(value: &str) -> String {
    const MAX: usize = 60;
    let mut s: String = value.chars().take(MAX).collect();
    if value.chars().count() > MAX {
        s.push('…');
    }
    s.escape_debug().to_string()
}

/// Byte offset → line and column (1-based), for offsets that only grow.
struct LineCounter<'t> {
    text: &'t [u8],
    pos: usize,
    line: usize,
    line_start: usize,
}

impl<'t> LineCounter<'t> {
    fn new(text: &'t str) -> Self {
        Self {
            text: text.as_bytes(),
            pos: 0,
            line: 1,
            line_start: 0,
        }
    }

    fn line(&mut self, pos: usize) -> usize {
        self.line_col(pos).0
    }

    fn line_col(&mut self, pos: usize) -> (usize, usize) {
        let pos = pos.min(self.text.len());
        if pos < self.pos {
            // Not expected (offsets only grow); count from the start.
            self.pos = 0;
            self.line = 1;
            self.line_start = 0;
        }
        for (i, &b) in self.text[self.pos..pos].iter().enumerate() {
            if b == b'\n' {
                self.line += 1;
                self.line_start = self.pos + i + 1;
            }
        }
        self.pos = pos;
        let col = String::from_utf8_lossy(&self.text[self.line_start..pos])
            .chars()
            .count()
            + 1;
        (self.line, col)
    }
}

/// The numeric attributes symdyn reads from the element at `path`
/// (element names from `<robot>` down), with how many numbers each holds.
/// Visual and collision geometry and materials are not read (see [`kept`]),
/// so their numbers are not checked.
fn numeric_attributes(path: &[String]) -> &'static [(&'static str, usize)] {
    const ORIGIN: &[(&str, usize)] = &[("xyz", 3), ("rpy", 3), ("quat_xyzw", 4)];
    let p: Vec<&str> = path.iter().map(String::as_str).collect();
    match p.as_slice() {
        ["robot", "joint", "origin"] | ["robot", "link", "inertial", "origin"] => ORIGIN,
        ["robot", "link", "inertial", "mass"] => &[("value", 1)],
        ["robot", "link", "inertial", "inertia"] => &[
            ("ixx", 1),
            ("ixy", 1),
            ("ixz", 1),
            ("iyy", 1),
            ("iyz", 1),
            ("izz", 1),
        ],
        ["robot", "joint", "axis"] => &[("xyz", 3)],
        ["robot", "joint", "limit"] => &[
            ("lower", 1),
            ("upper", 1),
            ("effort", 1),
            ("velocity", 1),
            ("acceleration", 1),
            ("deceleration", 1),
            ("jerk", 1),
        ],
        ["robot", "joint", "mimic"] => &[("multiplier", 1), ("offset", 1)],
        ["robot", "joint", "dynamics"] => &[("damping", 1), ("friction", 1)],
        ["robot", "joint", "safety_controller"] => &[
            ("soft_lower_limit", 1),
            ("soft_upper_limit", 1),
            ("k_position", 1),
            ("k_velocity", 1),
        ],
        ["robot", "joint", "calibration"] => &[("rising", 1), ("falling", 1)],
        _ => &[],
    }
}

/// Child elements that may appear at most once under the element at `path`
/// (urdf-rs would silently keep one of two).
fn single_children(path: &[String]) -> &'static [&'static str] {
    let p: Vec<&str> = path.iter().map(String::as_str).collect();
    match p.as_slice() {
        ["robot", "link"] => &["inertial"],
        ["robot", "link", "inertial"] => &["origin", "mass", "inertia"],
        ["robot", "joint"] => &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "mimic",
            "dynamics",
            "calibration",
            "safety_controller",
        ],
        _ => &[],
    }
}

/// The numbers of one attribute: exactly `count`, each finite.
fn parse_numbers(value: &str, count: usize) -> Result<Vec<f64>, (K, String)> {
    let words: Vec<&str> = value.split_whitespace().collect();
    let mut out = Vec::with_capacity(count);
    for w in &words {
        match w.parse::<f64>() {
            Ok(x) if x.is_finite() => out.push(x),
            Ok(x) if x.is_nan() => {
                return Err((
                    K::NonFinite,
                    "contains NaN; every number in a URDF must be finite".into(),
                ));
            }
            Ok(_)
                if w.bytes()
                    .any(|b| b.is_ascii_alphabetic() && b != b'e' && b != b'E') =>
            {
                return Err((
                    K::NonFinite,
                    "contains an infinity; every number in a URDF must be finite".into(),
                ));
            }
            Ok(_) => {
                return Err((
                    K::NonFinite,
                    format!(
                        "contains {}, which overflows a 64-bit float; every number in a URDF must be finite",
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
    if out.len() != count {
        let expected = if count == 1 {
            "one number".to_string()
        } else {
            format!("{count} numbers separated by spaces")
        };
        return Err((
            K::Parse,
            format!("has {} numbers; expected {expected}", out.len()),
        ));
    }
    Ok(out)
}

/// An error of the pre-check.
struct Pre {
    element: String,
    kind: K,
    problem: String,
}

fn pre(element: impl Into<String>, kind: K, problem: impl Into<String>) -> Pre {
    Pre {
        element: element.into(),
        kind,
        problem: problem.into(),
    }
}

/// One open element of the pre-check.
struct Open {
    name: String,
    line: usize,
    /// Line of each single-occurrence child seen so far.
    seen: HashMap<&'static str, usize>,
}

/// The `<joint>` being read.
struct JointSeen {
    label: String,
    line: usize,
    parent: bool,
    child: bool,
}

const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// The state of the pre-check's pass through the XML.
struct Precheck<'t> {
    lc: LineCounter<'t>,
    lines: Lines,
    stack: Vec<Open>,
    /// Element names from `<robot>` down.
    path: Vec<String>,
    roots: usize,
    /// The link or joint being read, as a message element.
    owner: String,
    joint: Option<JointSeen>,
    /// Byte ranges of the elements urdf-rs is not given (see [`kept`]).
    cuts: Vec<(usize, usize)>,
    /// Depth and start of the element being left out, while inside it.
    cutting: Option<(usize, usize)>,
}

/// Streams through the XML once and checks what urdf-rs does not: that the
/// text is well-formed XML whose root is `<robot>`, that every number urdf-rs
/// will read is a finite number (and as many as expected), that names and
/// required attributes are present, that no element appears twice where the
/// format allows one, and that limits are ordered. Returns where links and
/// joints are, and the text urdf-rs is to read: the file with every element
/// that [`kept`] refuses blanked out (its bytes replaced by spaces, newlines
/// kept, so line numbers stay those of the file).
fn precheck(text: &str) -> Result<(Lines, String), Pre> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    reader.config_mut().check_comments = true;
    let mut p = Precheck {
        lc: LineCounter::new(text),
        lines: Lines::default(),
        stack: Vec::new(),
        path: Vec::new(),
        roots: 0,
        owner: String::from("robot"),
        joint: None,
        cuts: Vec::new(),
        cutting: None,
    };
    let position = |pos: u64| usize::try_from(pos).unwrap_or(usize::MAX);
    loop {
        let start = position(reader.buffer_position());
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let pos = position(reader.error_position());
                let (l, c) = p.lc.line_col(pos.max(start));
                let what = if p.roots == 0 && p.stack.is_empty() {
                    "is not XML"
                } else {
                    "is not well-formed XML"
                };
                return Err(pre(
                    format!("XML at line {l}, column {c}"),
                    K::Parse,
                    format!("{what}: {}", first_line(&e.to_string())),
                ));
            }
        };
        let end = position(reader.buffer_position());
        match event {
            Event::Start(e) => p.open(&reader, &e, start)?,
            Event::Empty(e) => {
                p.open(&reader, &e, start)?;
                p.close(end)?;
            }
            Event::End(_) => p.close(end)?,
            Event::Text(t) if p.stack.is_empty() && t.iter().any(|b| !b.is_ascii_whitespace()) => {
                let (l, c) = p.lc.line_col(start);
                let problem = if p.roots == 0 {
                    "is not XML: the text starts with something other than an element"
                } else {
                    "has text after the end of <robot>"
                };
                return Err(pre(
                    format!("XML at line {l}, column {c}"),
                    K::Parse,
                    problem,
                ));
            }
            Event::CData(_) | Event::GeneralRef(_) if p.stack.is_empty() => {
                let (l, c) = p.lc.line_col(start);
                return Err(pre(
                    format!("XML at line {l}, column {c}"),
                    K::Parse,
                    "is not XML: text outside the root element",
                ));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = p.stack.last() {
        return Err(pre(
            format!("<{}> (line {})", shown(&open.name), open.line),
            K::Parse,
            "is never closed: the file is truncated or a closing tag is missing",
        ));
    }
    if p.roots == 0 {
        return Err(pre(
            "file",
            K::Parse,
            "contains no XML element: it is not a URDF file",
        ));
    }
    let mut bytes = text.as_bytes().to_vec();
    for (a, b) in p.cuts {
        for byte in bytes.iter_mut().take(b.min(text.len())).skip(a) {
            if *byte != b'\n' {
                *byte = b' ';
            }
        }
    }
    let kinematic = String::from_utf8(bytes).unwrap_or_else(|_| text.to_string());
    Ok((p.lines, kinematic))
}

fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or("").trim().to_string()
}

impl Precheck<'_> {
    /// An element opens at byte `start`.
    fn open(
        &mut self,
        reader: &quick_xml::Reader<&[u8]>,
        e: &BytesStart<'_>,
        start: usize,
    ) -> Result<(), Pre> {
        let line = self.lc.line(start);
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let tag = format!("<{}>", shown(&name));
        let at = |el: &str| format!("{el} (line {line})");

        // Attributes, unescaped; malformed ones are XML errors.
        let mut attrs: Vec<(String, String)> = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| {
                pre(
                    at(&tag),
                    K::Parse,
                    format!("is not well-formed XML: {}", first_line(&err.to_string())),
                )
            })?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a
                .decode_and_unescape_value(reader.decoder())
                .map_err(|err| {
                    pre(
                        at(&tag),
                        K::Parse,
                        format!(
                            "attribute {}: {}",
                            shown(&key),
                            first_line(&err.to_string())
                        ),
                    )
                })?;
            attrs.push((key, value.into_owned()));
        }
        let attr = |k: &str| {
            attrs
                .iter()
                .find(|(key, _)| key == k)
                .map(|(_, v)| v.as_str())
        };

        if self.stack.is_empty() {
            self.roots += 1;
            if self.roots > 1 {
                return Err(pre(
                    at(&tag),
                    K::Parse,
                    "is a second root element; an XML document has exactly one (<robot>)",
                ));
            }
            if name != "robot" {
                return Err(pre(
                    at(&tag),
                    K::Parse,
                    "is the root element: this is XML, but not URDF, whose root element is <robot>",
                ));
            }
        }
        if self.stack.len() >= MAX_XML_DEPTH {
            return Err(pre(
                at(&tag),
                K::Parse,
                format!("is nested more than {MAX_XML_DEPTH} elements deep; URDF needs 5"),
            ));
        }
        // At most one of some children.
        if let Some(parent) = self.stack.last_mut() {
            let single = single_children(&self.path);
            if let Some(&k) = single.iter().find(|&&k| k == name)
                && let Some(first) = parent.seen.insert(k, line)
            {
                let el = if self.path.len() == 2 {
                    self.owner.clone()
                } else {
                    format!("{} <{}>", self.owner, shown(&parent.name))
                };
                return Err(pre(
                    at(&el),
                    K::Parse,
                    format!(
                        "has a second {tag} (the first is at line {first}); only one is allowed"
                    ),
                ));
            }
        }
        self.path.push(name.clone());
        self.stack.push(Open {
            name: name.clone(),
            line,
            seen: HashMap::new(),
        });

        let p: Vec<&str> = self.path.iter().map(String::as_str).collect();
        if self.cutting.is_none() && !kept(&p) {
            self.cutting = Some((p.len(), start));
        }
        match p.as_slice() {
            ["robot", "link"] => {
                let Some(n) = attr("name") else {
                    return Err(pre(at("link"), K::Parse, "has no name attribute"));
                };
                self.owner = format!("link \"{}\"", n.escape_debug());
                if let Some(first) = self.lines.links.insert(n.to_string(), line) {
                    self.lines.links.insert(n.to_string(), first);
                    return Err(pre(
                        at(&self.owner),
                        K::DuplicateName,
                        format!(
                            "is defined twice (first at line {first}); link names must be unique"
                        ),
                    ));
                }
            }
            ["robot", "joint"] => {
                let Some(n) = attr("name") else {
                    return Err(pre(at("joint"), K::Parse, "has no name attribute"));
                };
                self.owner = format!("joint \"{}\"", n.escape_debug());
                if let Some(first) = self.lines.joints.insert(n.to_string(), line) {
                    self.lines.joints.insert(n.to_string(), first);
                    return Err(pre(
                        at(&self.owner),
                        K::DuplicateName,
                        format!(
                            "is defined twice (first at line {first}); joint names must be unique"
                        ),
                    ));
                }
                match attr("type") {
                    None => {
                        return Err(pre(
                            at(&self.owner),
                            K::Parse,
                            "has no type attribute (revolute, continuous, prismatic, fixed, ...)",
                        ));
                    }
                    Some(t) if !JOINT_TYPES.contains(&t) => {
                        return Err(pre(
                            at(&self.owner),
                            K::Parse,
                            format!(
                                "has type \"{}\", which is not a URDF joint type (one of {})",
                                shown(t),
                                JOINT_TYPES.join(", ")
                            ),
                        ));
                    }
                    Some(_) => {}
                }
                self.joint = Some(JointSeen {
                    label: self.owner.clone(),
                    line,
                    parent: false,
                    child: false,
                });
            }
            ["robot", "joint", role @ ("parent" | "child")] => {
                if attr("link").is_none() {
                    return Err(pre(
                        at(&format!("{} {tag}", self.owner)),
                        K::Parse,
                        format!("has no link attribute: which link is the {role}?"),
                    ));
                }
                if let Some(j) = self.joint.as_mut() {
                    if *role == "parent" {
                        j.parent = true;
                    } else {
                        j.child = true;
                    }
                }
            }
            _ => {}
        }

        // Every number urdf-rs will read.
        let mut numbers: HashMap<&str, f64> = HashMap::new();
        for &(key, count) in numeric_attributes(&self.path) {
            if let Some(v) = attr(key) {
                let el = if self.path.len() <= 2 {
                    self.owner.clone()
                } else {
                    format!("{} {tag}", self.owner)
                };
                let xs = parse_numbers(v, count).map_err(|(kind, problem)| {
                    pre(at(&el), kind, format!("{key}=\"{}\" {problem}", shown(v)))
                })?;
                if count == 1 {
                    numbers.insert(key, xs[0]);
                }
            }
        }
        if p.as_slice() == ["robot", "joint", "limit"] {
            let el = at(&format!("{} {tag}", self.owner));
            if let (Some(&lo), Some(&hi)) = (numbers.get("lower"), numbers.get("upper"))
                && lo > hi
            {
                return Err(pre(
                    el,
                    K::InvalidLimits,
                    format!("lower {lo} is above upper {hi}"),
                ));
            }
            for key in ["effort", "velocity", "acceleration", "deceleration", "jerk"] {
                if let Some(&v) = numbers.get(key)
                    && v < 0.0
                {
                    return Err(pre(
                        el,
                        K::InvalidLimits,
                        format!("{key} is {v}; it must be ≥ 0"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The innermost open element closes; `end` is the byte after it.
    fn close(&mut self, end: usize) -> Result<(), Pre> {
        let depth = self.path.len();
        if let Some((d, start)) = self.cutting
            && d == depth
        {
            self.cuts.push((start, end));
            self.cutting = None;
        }
        self.stack.pop();
        self.path.pop();
        if depth == 2 {
            if let Some(j) = self.joint.take() {
                for (has, role) in [(j.parent, "parent"), (j.child, "child")] {
                    if !has {
                        return Err(pre(
                            format!("{} (line {})", j.label, j.line),
                            K::Parse,
                            format!("has no <{role} link=\"...\"/> element"),
                        ));
                    }
                }
            }
            self.owner = String::from("robot");
        }
        Ok(())
    }
}

/// The elements of a URDF that symdyn reads; everything else (visual and
/// collision geometry, materials, `<gazebo>`, `<transmission>`,
/// `<ros2_control>`, namespaced extensions) is left out before urdf-rs parses.
fn kept(path: &[&str]) -> bool {
    matches!(
        path,
        ["robot"]
            | ["robot", "link" | "joint"]
            | ["robot", "link", "inertial"]
            | ["robot", "link", "inertial", "origin" | "mass" | "inertia"]
            | [
                "robot",
                "joint",
                "parent"
                    | "child"
                    | "origin"
                    | "axis"
                    | "limit"
                    | "mimic"
                    | "dynamics"
                    | "calibration"
                    | "safety_controller",
            ]
    )
}

/// Parses, validates and flattens a URDF document.
#[cfg(test)]
pub(crate) fn build_model(text: &str, source: &str) -> Result<Model, ModelError> {
    build_model_with(text, source, Base::Fixed)
}

/// Parses and validates URDF text into a model with the given base: the
/// pre-check, urdf-rs, then one [`ModelBuilder`] call per link and per joint.
pub(crate) fn build_model_with(text: &str, source: &str, base: Base) -> Result<Model, ModelError> {
    let err =
        |element: String, kind, problem: String| ModelError::new(source, element, kind, problem);

    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(err("file".into(), K::Parse, "is empty, not URDF".into()));
    }
    // urdf-rs is given only what symdyn reads: a mesh without a filename or a
    // simulator's extension must not stop a robot from loading.
    let (lines, kinematic) = precheck(text).map_err(|p| err(p.element, p.kind, p.problem))?;
    let robot = urdf_rs::read_from_string(&kinematic).map_err(|e| {
        let msg = first_line(&e.to_string());
        let msg = msg.strip_prefix("custom: ").unwrap_or(&msg).to_string();
        err(
            "robot".into(),
            K::Parse,
            format!("not a valid URDF document: {msg}"),
        )
    })?;
    if robot.links.is_empty() {
        return Err(err(
            "robot".into(),
            K::Roots,
            "has no <link> elements".into(),
        ));
    }

    let mut builder = ModelBuilder::worded(source, &lines).with_name(&robot.name);
    for l in &robot.links {
        let i = &l.inertial;
        let t = &i.inertia;
        builder.add_link(
            &l.name,
            LinkInertia {
                mass: i.mass.value,
                frame: RigidTransform::from_rpy_xyz(i.origin.rpy.0, i.origin.xyz.0),
                moments: Matrix3::new(
                    t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
                ),
            },
        )?;
    }
    for j in &robot.joints {
        use urdf_rs::JointType as T;
        let parent = Some(Parent::Link(&j.parent.link));
        let child = Parent::Link(&j.child.link);
        let kind = match j.joint_type {
            T::Revolute => Some(JointKind::Revolute),
            T::Continuous => Some(JointKind::Continuous),
            T::Prismatic => Some(JointKind::Prismatic),
            T::Fixed => None,
            T::Floating | T::Planar | T::Spherical => {
                // Its links are checked first, as every joint's are.
                let spec = JointSpec::fixed(&j.name);
                builder.add_joint(parent, RigidTransform::identity(), spec, child)?;
                return Err(err(
                    lines.joint_el(&j.name),
                    K::UnsupportedJoint,
                    format!(
                        "has type {:?}, which symdyn does not model (revolute, continuous, prismatic and fixed are supported)",
                        j.joint_type
                    )
                    .to_lowercase(),
                ));
            }
        };
        // A missing <limit> reads as lower = upper = 0, and as velocity and
        // effort 0: unbounded, not given. A continuous joint has no bounds.
        let (lo, hi) = (j.limit.lower, j.limit.upper);
        let bounded = kind != Some(JointKind::Continuous) && !(lo == 0.0 && hi == 0.0);
        let given = |v: f64| (v != 0.0).then_some(v);
        let spec = JointSpec {
            name: j.name.clone(),
            kind,
            axis: Some(Vector3::from(j.axis.xyz.0)),
            limits: Limits {
                lower: bounded.then_some(lo),
                upper: bounded.then_some(hi),
                velocity: given(j.limit.velocity),
                effort: given(j.limit.effort),
            },
            mimic: j.mimic.as_ref().map(|m| MimicSpec {
                joint: m.joint.clone(),
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            }),
            armature: 0.0,
        };
        let origin = RigidTransform::from_rpy_xyz(j.origin.rpy.0, j.origin.xyz.0);
        builder.add_joint(parent, origin, spec, child)?;
    }
    builder.finish(base)
}

/// Elements with their lines; problems in URDF's terms.
impl Wording for Lines {
    fn element(&self, element: Element<'_>) -> String {
        match element {
            Element::Link(name) => self.link_el(name),
            Element::Joint(name) => self.joint_el(name),
            Element::Robot => "robot".into(),
        }
    }

    fn problem(&self, problem: &Problem) -> String {
        use Problem as P;
        match problem {
            P::InertiaNotFinite => "<inertial> has a non-finite number".into(),
            P::NegativeMass(m) => format!("<mass value> is {m}; mass cannot be negative"),
            P::MomentsNotFinite => {
                "<inertia> has no finite principal moments; the numbers are too large".into()
            }
            P::NotPositiveSemiDefinite(e) => format!(
                "<inertia> is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
                e[0], e[1], e[2]
            ),
            P::TriangleInequality([a, b, c]) => format!(
                "<inertia> violates the triangle inequality (principal moments {a:.6e} + {b:.6e} < {c:.6e}); no rigid body has it"
            ),
            P::MimicOnFixed(source) => format!(
                "is fixed, so its <mimic joint=\"{}\"> means nothing; ignored",
                source.escape_debug()
            ),
            P::MimicNotFinite => "<mimic> has a non-finite number".into(),
            P::PlacementNotFinite => "<origin> has a non-finite number".into(),
            P::AxisNotFinite => "<axis> has a non-finite number".into(),
            P::ZeroAxis([x, y, z]) => format!(
                "<axis xyz=\"{x} {y} {z}\"> has zero length; a moving joint needs a direction"
            ),
            P::LimitNaN => "<limit> lower/upper is NaN".into(),
            P::LimitsReversed { lower, upper } => {
                format!("<limit> lower {lower} is above upper {upper}")
            }
            P::NegativeLimit { what, value } => {
                format!("<limit {what}> is {value}; it must be ≥ 0")
            }
            P::SeveralRoots(roots) => format!(
                "has {} root links ({}); a URDF tree has exactly one, the others must be the child of a joint",
                roots.len(),
                name_list(roots.iter().map(String::as_str))
            ),
            // URDF has no armature: what a program set, in neutral words.
            p @ (P::ArmatureNotFinite | P::NegativeArmature(_) | P::ArmatureOnFixed(_)) => {
                p.to_string()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every element with numbers that urdf-rs reads, each number distinct.
    const FULL: &str = r#"<robot name="full">
  <material name="red"><color rgba="0.9 0.1 0.1 1"/></material>
  <link name="base">
    <visual>
      <origin xyz="0.01 0.02 0.03" rpy="0.04 0.05 0.06"/>
      <geometry><box size="0.1 0.2 0.3"/></geometry>
      <material name="blue"><color rgba="0.1 0.2 0.9 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.07 0.08 0.09" rpy="0.11 0.12 0.13"/>
      <geometry><cylinder radius="0.14" length="0.15"/></geometry>
    </collision>
    <collision><geometry><sphere radius="0.16"/></geometry></collision>
    <collision><geometry><mesh filename="m.stl" scale="0.17 0.18 0.19"/></geometry></collision>
  </link>
  <link name="l1">
    <inertial>
      <origin xyz="0.21 0.22 0.23" rpy="0.24 0.25 0.26"/>
      <mass value="1.27"/>
      <inertia ixx="0.28" ixy="0.001" ixz="0.002" iyy="0.29" iyz="0.003" izz="0.31"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0.32 0.33 0.34" rpy="0.35 0.36 0.37"/>
    <axis xyz="0.38 0.39 0.41"/>
    <limit lower="-0.42" upper="0.43" effort="0.44" velocity="0.45"/>
    <dynamics damping="0.46" friction="0.47"/>
    <safety_controller soft_lower_limit="-0.48" soft_upper_limit="0.49" k_position="0.51" k_velocity="0.52"/>
    <calibration rising="0.53" falling="0.54"/>
  </joint>
</robot>"#;

    fn numbers(text: &str) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        let b = text.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let starts = b[i].is_ascii_digit() || (b[i] == b'-' && b[i + 1].is_ascii_digit());
            if starts && matches!(b[i - 1], b'"' | b' ') {
                let s = i;
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'-') {
                    i += 1;
                }
                v.push((s, i));
            } else {
                i += 1;
            }
        }
        v
    }

    #[test]
    fn the_full_document_is_valid() {
        let m = build_model(FULL, "full.urdf").unwrap();
        assert_eq!(m.dof(), 1);
        assert!(numbers(FULL).len() > 50);
    }

    /// True when byte `at` of `text` lies inside a visual, collision or
    /// top-level material element: geometry symdyn does not read.
    fn in_geometry(text: &str, at: usize) -> bool {
        let before = &text[..at];
        ["visual", "collision", "material"].iter().any(|tag| {
            let open = before.rfind(&format!("<{tag}"));
            let close = before.rfind(&format!("</{tag}>"));
            open.is_some() && open > close
        })
    }

    /// Every number symdyn reads is checked: NaN, an infinity, an
    /// overflowing literal and a word in its place are each refused. Numbers
    /// of visual and collision geometry and materials are not read, so the
    /// same corruptions there load.
    #[test]
    fn every_number_is_validated() {
        let mut tolerated = 0;
        for (s, e) in numbers(FULL) {
            if in_geometry(FULL, s) {
                for bad in ["NaN", "-inf", "1e999", "zero"] {
                    let text = format!("{}{bad}{}", &FULL[..s], &FULL[e..]);
                    let m = build_model(&text, "full.urdf").unwrap_or_else(|err| {
                        panic!("{bad} for {} in geometry refused: {err}", &FULL[s..e])
                    });
                    assert_eq!(m.dof(), 1);
                }
                tolerated += 1;
                continue;
            }
            for (bad, kind) in [
                ("NaN", K::NonFinite),
                ("-inf", K::NonFinite),
                ("1e999", K::NonFinite),
                ("zero", K::Parse),
            ] {
                let text = format!("{}{bad}{}", &FULL[..s], &FULL[e..]);
                let err = build_model(&text, "full.urdf")
                    .expect_err(&format!("{bad} for {} refused", &FULL[s..e]));
                assert_eq!(err.kind, kind, "{bad} for {}: {err}", &FULL[s..e]);
                let line = FULL[..s].matches('\n').count() + 1;
                assert!(
                    err.element.contains(&format!("(line {line})")),
                    "{err} names line {line}"
                );
            }
        }
        assert!(
            tolerated >= 10,
            "the document has geometry numbers ({tolerated})"
        );
    }

    /// A mesh without a filename, a simulator's tags and namespaced
    /// extensions do not stop a robot from loading; line numbers stay right.
    #[test]
    fn geometry_and_extensions_are_not_read() {
        let text = FULL
            .replace(r#"<mesh filename="m.stl" scale="0.17 0.18 0.19"/>"#, r#"<mesh scale="1 1 1"/>"#)
            .replace(
                "</robot>",
                "<gazebo reference=\"l1\"><mu1>0.2</mu1></gazebo>\n<transmission name=\"t\"><type>x</type></transmission>\n<xacro:property name=\"p\" value=\"1\"/>\n<ros2_control name=\"s\"><hardware/></ros2_control>\n</robot>",
            );
        let m = build_model(&text, "full.urdf").unwrap();
        assert_eq!(m.dof(), 1);
        assert_eq!(
            precheck(&text).ok().unwrap().1.lines().count(),
            text.lines().count(),
            "blanking keeps line numbers"
        );
        let broken = text.replace(
            r#"<axis xyz="0.38 0.39 0.41"/>"#,
            r#"<axis xyz="0.38 junk 0.41"/>"#,
        );
        let err = build_model(&broken, "full.urdf").unwrap_err();
        assert_eq!(err.kind, K::Parse, "{err}");
    }

    #[test]
    fn numbers_are_counted() {
        assert!(parse_numbers("1 2 3", 3).is_ok());
        assert_eq!(parse_numbers("1 2", 3).unwrap_err().0, K::Parse);
        assert_eq!(parse_numbers("1 2 3 4", 3).unwrap_err().0, K::Parse);
        assert_eq!(parse_numbers("1 junk 2 3", 3).unwrap_err().0, K::Parse);
        assert_eq!(parse_numbers("", 1).unwrap_err().0, K::Parse);
        assert_eq!(parse_numbers("infinity", 1).unwrap_err().0, K::NonFinite);
        assert_eq!(parse_numbers(" 1e-3\t", 1).unwrap(), vec![1e-3]);
    }

    #[test]
    fn lines_and_columns() {
        let text = "ab\ncd\nü€f";
        let mut lc = LineCounter::new(text);
        assert_eq!(lc.line_col(0), (1, 1));
        assert_eq!(lc.line_col(4), (2, 2));
        assert_eq!(lc.line_col(text.len()), (3, 4));
        assert_eq!(lc.line_col(1), (1, 2), "going back recounts");
    }

    #[test]
    fn huge_but_finite_inertia_is_judged_not_waved_through() {
        // Entries near 1e200: squares overflow, and NaN eigenvalues would pass `<` tests.
        let bad = FULL.replace(r#"ixx="0.28""#, r#"ixx="-1e200""#);
        let model = build_model(&bad, "f.urdf").unwrap();
        let w = &model.warnings()[0];
        assert_eq!(w.kind, K::InvalidInertia, "{w}");
        assert!(w.problem.contains("not positive semi-definite"), "{w}");
        let err = model.refuse_warnings().unwrap_err();
        assert_eq!(err.kind, K::InvalidInertia, "{err}");
        let good = FULL
            .replace(r#"ixx="0.28""#, r#"ixx="1e200""#)
            .replace(r#"iyy="0.29""#, r#"iyy="1e200""#)
            .replace(r#"izz="0.31""#, r#"izz="1e200""#);
        assert!(build_model(&good, "f.urdf").unwrap().warnings().is_empty());
    }

    /// Rounding noise is not even a warning; a placeholder and a
    /// hand-typed mount are warned about, once per link, with the numbers.
    #[test]
    fn inertia_flaws_warn_relative_to_the_largest_moment() {
        let with = |ixx: &str, iyy: &str, izz: &str| {
            let t = FULL
                .replace(r#"ixx="0.28""#, &format!(r#"ixx="{ixx}""#))
                .replace(r#"iyy="0.29""#, &format!(r#"iyy="{iyy}""#))
                .replace(r#"izz="0.31""#, &format!(r#"izz="{izz}""#))
                .replace(r#"ixy="0.001" ixz="0.002""#, r#"ixy="0" ixz="0""#)
                .replace(r#"iyz="0.003""#, r#"iyz="0""#);
            build_model(&t, "f.urdf").unwrap().warnings().to_vec()
        };
        assert!(
            with("-2.2e-22", "3e-6", "3e-6").is_empty(),
            "rounding noise"
        );
        let placeholder = with("-2.2e-22", "0", "3e-6");
        assert_eq!(placeholder.len(), 1);
        assert!(
            placeholder[0].problem.contains("triangle inequality"),
            "{}",
            placeholder[0]
        );
        let mount = with("1.0e-3", "1.0e-3", "1.0e-2");
        assert_eq!(mount.len(), 1);
        assert!(
            mount[0].to_string().starts_with("f.urdf: link \"l1\""),
            "{}",
            mount[0]
        );
        assert!(
            with("-3.5e-8", "1e-4", "1e-4")[0]
                .problem
                .contains("not positive semi-definite")
        );
    }
}
