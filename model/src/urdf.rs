//! URDF → [`Model`]: a streaming pre-check of the XML (line numbers, every
//! number, required attributes, duplicated elements), parsing with `urdf-rs`,
//! validation of the tree and the physics, fixed-joint merging.
//!
//! The pre-check exists because `urdf-rs` is lenient where symdyn must not be:
//! it parses `NaN` and `inf` as numbers, silently drops words it cannot parse
//! inside a vector (`xyz="0 junk 0 1"` reads as `[0, 0, 1]`), keeps one of two
//! `<origin>` elements, and reports errors without saying where they are.

use std::collections::{HashMap, HashSet};

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use quick_xml::events::{BytesStart, Event};

use crate::error::{ModelError, ModelErrorKind as K, ModelWarning};
use crate::inertia::Inertia;
use crate::joint::{Joint, JointKind};
use crate::model::{Base, LinkFrame, Model};
use crate::transform::RigidTransform;

/// Deepest element nesting accepted; URDF needs 5 (`robot/link/visual/geometry/mesh`).
pub const MAX_XML_DEPTH: usize = 32;

/// How many names an error message lists before it says "and N more".
const MAX_LISTED: usize = 8;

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

/// Names for a message: quoted, escaped, at most [`MAX_LISTED`].
fn name_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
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

/// Streams through the XML once and checks what urdf-rs does not: that the
/// text is well-formed XML whose root is `<robot>`, that every number urdf-rs
/// will read is a finite number (and as many as expected), that names and
/// required attributes are present, that no element appears twice where the
/// format allows one, and that limits are ordered. Returns where links and
/// joints are.
fn precheck(text: &str) -> Result<Lines, Pre> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    reader.config_mut().check_comments = true;
    let mut lc = LineCounter::new(text);
    let mut lines = Lines::default();
    let mut stack: Vec<Open> = Vec::new();
    let mut path: Vec<String> = Vec::new();
    let mut roots = 0usize;
    // The link or joint being read, as a message element.
    let mut owner = String::from("robot");
    let mut joint: Option<JointSeen> = None;

    loop {
        let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let pos = usize::try_from(reader.error_position()).unwrap_or(usize::MAX);
                let (l, c) = lc.line_col(pos.max(start));
                let what = if roots == 0 && stack.is_empty() {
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
        match event {
            Event::Start(e) => {
                let line = lc.line(start);
                open_element(
                    &reader, &e, line, &mut stack, &mut path, &mut roots, &mut owner, &mut joint,
                    &mut lines,
                )?;
            }
            Event::Empty(e) => {
                let line = lc.line(start);
                open_element(
                    &reader, &e, line, &mut stack, &mut path, &mut roots, &mut owner, &mut joint,
                    &mut lines,
                )?;
                close_element(&mut stack, &mut path, &mut owner, &mut joint)?;
            }
            Event::End(_) => {
                close_element(&mut stack, &mut path, &mut owner, &mut joint)?;
            }
            Event::Text(t) if stack.is_empty() && t.iter().any(|b| !b.is_ascii_whitespace()) => {
                let (l, c) = lc.line_col(start);
                let problem = if roots == 0 {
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
            Event::CData(_) | Event::GeneralRef(_) if stack.is_empty() => {
                let (l, c) = lc.line_col(start);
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
    if let Some(open) = stack.last() {
        return Err(pre(
            format!("<{}> (line {})", shown(&open.name), open.line),
            K::Parse,
            "is never closed: the file is truncated or a closing tag is missing",
        ));
    }
    if roots == 0 {
        return Err(pre(
            "file",
            K::Parse,
            "contains no XML element: it is not a URDF file",
        ));
    }
    Ok(lines)
}

fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or("").trim().to_string()
}

#[allow(clippy::too_many_arguments)]
fn open_element(
    reader: &quick_xml::Reader<&[u8]>,
    e: &BytesStart<'_>,
    line: usize,
    stack: &mut Vec<Open>,
    path: &mut Vec<String>,
    roots: &mut usize,
    owner: &mut String,
    joint: &mut Option<JointSeen>,
    lines: &mut Lines,
) -> Result<(), Pre> {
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

    if stack.is_empty() {
        *roots += 1;
        if *roots > 1 {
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
    if stack.len() >= MAX_XML_DEPTH {
        return Err(pre(
            at(&tag),
            K::Parse,
            format!("is nested more than {MAX_XML_DEPTH} elements deep; URDF needs 5"),
        ));
    }
    // At most one of some children.
    if let Some(parent) = stack.last_mut() {
        let single = single_children(path);
        if let Some(&k) = single.iter().find(|&&k| k == name)
            && let Some(first) = parent.seen.insert(k, line)
        {
            let el = if path.len() == 2 {
                owner.clone()
            } else {
                format!("{owner} <{}>", shown(&parent.name))
            };
            return Err(pre(
                at(&el),
                K::Parse,
                format!("has a second {tag} (the first is at line {first}); only one is allowed"),
            ));
        }
    }
    path.push(name.clone());
    stack.push(Open {
        name: name.clone(),
        line,
        seen: HashMap::new(),
    });

    let p: Vec<&str> = path.iter().map(String::as_str).collect();
    match p.as_slice() {
        ["robot", "link"] => {
            let Some(n) = attr("name") else {
                return Err(pre(at("link"), K::Parse, "has no name attribute"));
            };
            *owner = format!("link \"{}\"", n.escape_debug());
            if let Some(first) = lines.links.insert(n.to_string(), line) {
                lines.links.insert(n.to_string(), first);
                return Err(pre(
                    at(owner),
                    K::DuplicateName,
                    format!("is defined twice (first at line {first}); link names must be unique"),
                ));
            }
        }
        ["robot", "joint"] => {
            let Some(n) = attr("name") else {
                return Err(pre(at("joint"), K::Parse, "has no name attribute"));
            };
            *owner = format!("joint \"{}\"", n.escape_debug());
            if let Some(first) = lines.joints.insert(n.to_string(), line) {
                lines.joints.insert(n.to_string(), first);
                return Err(pre(
                    at(owner),
                    K::DuplicateName,
                    format!("is defined twice (first at line {first}); joint names must be unique"),
                ));
            }
            match attr("type") {
                None => {
                    return Err(pre(
                        at(owner),
                        K::Parse,
                        "has no type attribute (revolute, continuous, prismatic, fixed, ...)",
                    ));
                }
                Some(t) if !JOINT_TYPES.contains(&t) => {
                    return Err(pre(
                        at(owner),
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
            *joint = Some(JointSeen {
                label: owner.clone(),
                line,
                parent: false,
                child: false,
            });
        }
        ["robot", "joint", role @ ("parent" | "child")] => {
            if attr("link").is_none() {
                return Err(pre(
                    at(&format!("{owner} {tag}")),
                    K::Parse,
                    format!("has no link attribute: which link is the {role}?"),
                ));
            }
            if let Some(j) = joint.as_mut() {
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
    for &(key, count) in numeric_attributes(path) {
        if let Some(v) = attr(key) {
            let el = if path.len() <= 2 {
                owner.clone()
            } else {
                format!("{owner} {tag}")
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
        let el = at(&format!("{owner} {tag}"));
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

fn close_element(
    stack: &mut Vec<Open>,
    path: &mut Vec<String>,
    owner: &mut String,
    joint: &mut Option<JointSeen>,
) -> Result<(), Pre> {
    let depth = path.len();
    stack.pop();
    path.pop();
    if depth == 2 {
        if let Some(j) = joint.take() {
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
        *owner = String::from("robot");
    }
    Ok(())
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

/// `text` with every element that [`kept`] refuses blanked out (its bytes
/// replaced by spaces, newlines kept, so line numbers stay those of the file).
/// The pre-check has accepted the XML; should reading fail anyway, the text
/// is returned unchanged and urdf-rs reports the problem.
fn kinematic_text(text: &str) -> String {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut path: Vec<String> = Vec::new();
    let mut cut: Vec<(usize, usize)> = Vec::new();
    loop {
        let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(_) => return text.to_string(),
        };
        match event {
            Event::Start(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                path.push(name);
                let p: Vec<&str> = path.iter().map(String::as_str).collect();
                if !kept(&p) {
                    if reader.read_to_end(e.name()).is_err() {
                        return text.to_string();
                    }
                    let end = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
                    cut.push((start, end));
                    path.pop();
                }
            }
            Event::Empty(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                path.push(name);
                let p: Vec<&str> = path.iter().map(String::as_str).collect();
                if !kept(&p) {
                    let end = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
                    cut.push((start, end));
                }
                path.pop();
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let mut bytes = text.as_bytes().to_vec();
    for (a, b) in cut {
        for byte in bytes.iter_mut().take(b.min(text.len())).skip(a) {
            if *byte != b'\n' {
                *byte = b' ';
            }
        }
    }
    String::from_utf8(bytes).unwrap_or_else(|_| text.to_string())
}

/// Parses, validates and flattens a URDF document.
#[cfg(test)]
pub(crate) fn build_model(text: &str, source: &str) -> Result<Model, ModelError> {
    build_model_with(text, source, Base::Fixed)
}

/// The name of the free-flyer joint a floating base adds (Pinocchio's).
pub const FREE_FLYER_NAME: &str = "root_joint";

/// Parses and validates URDF text into a model with the given base.
pub(crate) fn build_model_with(text: &str, source: &str, base: Base) -> Result<Model, ModelError> {
    let err =
        |element: String, kind, problem: String| ModelError::new(source, element, kind, problem);

    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(err("file".into(), K::Parse, "is empty, not URDF".into()));
    }
    let lines = precheck(text).map_err(|p| err(p.element, p.kind, p.problem))?;
    let joint_el = |name: &str| lines.joint_el(name);
    let link_el = |name: &str| lines.link_el(name);
    // urdf-rs is given only what symdyn reads: a mesh without a filename or a
    // simulator's extension must not stop a robot from loading.
    let kinematic = kinematic_text(text);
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

    // Names are unique (the pre-check already saw to it; this guards what
    // urdf-rs made of the names).
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(err(
                link_el(&l.name),
                K::DuplicateName,
                "is defined twice".into(),
            ));
        }
    }
    let mut joint_names = HashSet::new();
    for j in &robot.joints {
        if !joint_names.insert(j.name.as_str()) {
            return Err(err(
                joint_el(&j.name),
                K::DuplicateName,
                "is defined twice".into(),
            ));
        }
    }

    // Every number is finite; inertias that are not physical are warned about.
    let mut inertias = Vec::with_capacity(robot.links.len());
    let mut warnings = Vec::new();
    for l in &robot.links {
        let (inertia, flaw) =
            link_inertia(l).map_err(|(kind, p)| err(link_el(&l.name), kind, p))?;
        if let Some(problem) = flaw {
            warnings.push(ModelWarning {
                file: source.to_string(),
                element: link_el(&l.name),
                kind: K::InvalidInertia,
                problem: format!("{problem}; used as given"),
            });
        }
        inertias.push(inertia);
    }

    // Structure: links exist, one parent each, supported types.
    // Mimic joints: joint name → (source joint name, multiplier, offset).
    let mut mimics: HashMap<&str, (&str, f64, f64)> = HashMap::new();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
    for (ji, j) in robot.joints.iter().enumerate() {
        let el = joint_el(&j.name);
        for (role, name) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !link_index.contains_key(name.as_str()) {
                return Err(err(
                    el,
                    K::MissingLink,
                    format!(
                        "names {role} link \"{}\", which does not exist",
                        name.escape_debug()
                    ),
                ));
            }
        }
        if j.parent.link == j.child.link {
            return Err(err(el, K::Cycle, "is its own parent and child".into()));
        }
        if let Some(other) = parent_of.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(err(
                link_el(&j.child.link),
                K::TwoParents,
                format!(
                    "is the child of two joints, \"{}\" and \"{}\"",
                    other.escape_debug(),
                    j.name.escape_debug()
                ),
            ));
        }
        children.entry(j.parent.link.as_str()).or_default().push(ji);
        match j.joint_type {
            urdf_rs::JointType::Floating
            | urdf_rs::JointType::Planar
            | urdf_rs::JointType::Spherical => {
                return Err(err(
                    el,
                    K::UnsupportedJoint,
                    format!(
                        "has type {:?}, which symdyn does not model (revolute, continuous, prismatic and fixed are supported)",
                        j.joint_type
                    )
                    .to_lowercase(),
                ));
            }
            _ => {}
        }
        if let Some(m) = &j.mimic {
            if j.joint_type == urdf_rs::JointType::Fixed {
                warnings.push(ModelWarning {
                    file: source.to_string(),
                    element: el.clone(),
                    kind: K::Mimic,
                    problem: format!(
                        "is fixed, so its <mimic joint=\"{}\"> means nothing; ignored",
                        m.joint.escape_debug()
                    ),
                });
            } else {
                let (a, b) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
                if !(a.is_finite() && b.is_finite()) {
                    return Err(err(
                        el,
                        K::NonFinite,
                        "<mimic> has a non-finite number".into(),
                    ));
                }
                mimics.insert(j.name.as_str(), (m.joint.as_str(), a, b));
            }
        }
        let finite = j
            .origin
            .xyz
            .0
            .iter()
            .chain(j.origin.rpy.0.iter())
            .all(|x| x.is_finite());
        if !finite {
            return Err(err(
                el,
                K::NonFinite,
                "<origin> has a non-finite number".into(),
            ));
        }
    }

    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !parent_of.contains_key(n))
        .collect();
    let root = match roots.as_slice() {
        [one] => *one,
        [] => {
            return Err(err(
                "robot".into(),
                K::Cycle,
                "every link has a parent: the joints form a cycle".into(),
            ));
        }
        many => {
            return Err(err(
                "robot".into(),
                K::Roots,
                format!(
                    "has {} root links ({}); a URDF tree has exactly one, the others must be the child of a joint",
                    many.len(),
                    name_list(many.iter().copied())
                ),
            ));
        }
    };

    // Depth-first walk from the root in file order; fixed joints merge into their parent body.
    let mut model = Model {
        name: robot.name.clone(),
        source: source.to_string(),
        root_link: root.to_string(),
        joints: Vec::new(),
        links: Vec::new(),
        warnings,
    };
    // Stack entries: (link, parent body, parent body → link frame, the moving
    // joint that leads to it). A moving joint gets its index when the walk
    // descends into its child, so indices follow the depth-first order.
    type Entry<'a> = (
        &'a str,
        Option<usize>,
        RigidTransform,
        Option<&'a urdf_rs::Joint>,
    );
    // A floating base is body 0, moved by a free-flyer from the world: the
    // root link and the links fixed to it become that body, with their mass.
    let root_body = match base {
        Base::Fixed => None,
        Base::Floating => {
            if let Some(j) = robot.joints.iter().find(|j| j.name == FREE_FLYER_NAME) {
                return Err(err(
                    joint_el(&j.name),
                    K::UnsupportedJoint,
                    format!(
                        "is called \"{FREE_FLYER_NAME}\", the name of the free-flyer joint a floating base adds; rename it"
                    ),
                ));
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
                child_link: root.to_string(),
                inertia: crate::Inertia::zero(),
                mimic: None,
            });
            Some(0)
        }
    };
    let mut stack: Vec<Entry> = vec![(root, root_body, RigidTransform::identity(), None)];
    while let Some((link, parent_body, origin, via)) = stack.pop() {
        let (body, offset) = match via {
            None => (parent_body, origin),
            Some(j) => {
                let index = model.joints.len();
                model.joints.push(
                    moving_joint(j, parent_body, origin)
                        .map_err(|(k, p)| err(joint_el(&j.name), k, p))?,
                );
                (Some(index), RigidTransform::identity())
            }
        };
        let li = link_index[link];
        let kids = children.get(link).map(Vec::as_slice).unwrap_or(&[]);
        model.links.push(LinkFrame {
            link: link.to_string(),
            body,
            offset,
            is_leaf: kids.is_empty(),
        });
        if let Some(b) = body {
            let lumped = inertias[li].transformed(&offset);
            let inertia = &mut model.joints[b].inertia;
            *inertia = inertia.combined(&lumped);
        }
        // Push in reverse so the first child is visited first.
        for &ji in kids.iter().rev() {
            let j = &robot.joints[ji];
            let origin = offset.compose(&RigidTransform::from_rpy_xyz(
                j.origin.rpy.0,
                j.origin.xyz.0,
            ));
            let via = (j.joint_type != urdf_rs::JointType::Fixed).then_some(j);
            stack.push((j.child.link.as_str(), body, origin, via));
        }
    }

    if model.links.len() != robot.links.len() {
        let seen: HashSet<&str> = model.links.iter().map(|l| l.link.as_str()).collect();
        let stray: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !seen.contains(n))
            .collect();
        return Err(err(
            "robot".into(),
            K::Cycle,
            format!(
                "links {} are not reachable from the root link \"{}\": the joints among them form a cycle",
                name_list(stray.iter().copied()),
                root.escape_debug()
            ),
        ));
    }
    check_derived(&model).map_err(|(element, problem)| err(element, K::NonFinite, problem))?;
    coordinates(&mut model, &mimics, &robot)
        .map_err(|(name, kind, p)| err(joint_el(&name), kind, p))?;
    Ok(model)
}

/// Resolves mimic joints to independent sources (chains composed:
/// `a₂(a₁ q + b₁) + b₂`), then numbers the coordinates: each independent joint
/// gets the next `idx_q`/`idx_v` in depth-first order, a mimic joint none.
fn coordinates(
    model: &mut Model,
    mimics: &HashMap<&str, (&str, f64, f64)>,
    robot: &urdf_rs::Robot,
) -> Result<(), (String, K, String)> {
    let index: HashMap<String, usize> = model
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.clone(), i))
        .collect();
    let mut resolved: Vec<Option<(usize, f64, f64)>> = vec![None; model.joints.len()];
    for (i, joint) in model.joints.iter().enumerate() {
        let Some(&(first, mut a, mut b)) = mimics.get(joint.name.as_str()) else {
            continue;
        };
        let mut source = first;
        let mut seen = vec![joint.name.as_str()];
        loop {
            if seen.contains(&source) {
                let cycle: Vec<String> = seen
                    .iter()
                    .map(|n| format!("\"{}\"", n.escape_debug()))
                    .collect();
                return Err((
                    joint.name.clone(),
                    K::Mimic,
                    format!(
                        "mimic joints {} follow each other in a cycle, so none has a value",
                        cycle.join(" → ")
                    ),
                ));
            }
            if source == FREE_FLYER_NAME && model.joints[0].kind == JointKind::FreeFlyer {
                return Err((
                    joint.name.clone(),
                    K::Mimic,
                    format!(
                        "mimics \"{FREE_FLYER_NAME}\", the floating base, which has no single position to follow"
                    ),
                ));
            }
            let Some(&si) = index.get(source) else {
                let fixed = robot.joints.iter().any(|j| j.name == source);
                let problem = if fixed {
                    format!(
                        "mimics joint \"{}\", which is fixed: it has no position to follow",
                        source.escape_debug()
                    )
                } else {
                    format!(
                        "mimics joint \"{}\", which does not exist",
                        source.escape_debug()
                    )
                };
                return Err((joint.name.clone(), K::Mimic, problem));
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
    for (i, r) in resolved.iter().enumerate() {
        let joint = &mut model.joints[i];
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
            model.joints[i].mimic = Some(crate::joint::Mimic {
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

/// The [`Joint`] for a revolute, continuous or prismatic URDF joint whose
/// parent body is `parent` and whose origin (from that body's frame) is
/// `origin`; its coordinates and mimic constraint are set by [`coordinates`].
fn moving_joint(
    j: &urdf_rs::Joint,
    parent: Option<usize>,
    origin: RigidTransform,
) -> Result<Joint, (K, String)> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        ref t => unreachable!("{t:?} is rejected or merged before"),
    };
    let axis = Vector3::from(j.axis.xyz.0);
    if !axis.iter().all(|x| x.is_finite()) {
        return Err((K::NonFinite, "<axis> has a non-finite number".into()));
    }
    // Scale by the largest component first: the norm of a huge axis
    // (1e300 1e300 0) overflows and would divide the axis to zero.
    let biggest = axis.amax();
    if biggest < 1e-9 {
        return Err((
            K::ZeroAxis,
            format!(
                "<axis xyz=\"{} {} {}\"> has zero length; a moving joint needs a direction",
                axis[0], axis[1], axis[2]
            ),
        ));
    }
    let axis = axis / biggest;
    let norm = axis.norm();
    let (lower, upper) = limits(j, kind)?;
    let positive_or_inf = |v: f64, what: &str| {
        if v.is_nan() || v < 0.0 {
            Err((
                K::InvalidLimits,
                format!("<limit {what}> is {v}; it must be ≥ 0"),
            ))
        } else if v == 0.0 {
            Ok(f64::INFINITY)
        } else {
            Ok(v)
        }
    };
    Ok(Joint {
        name: j.name.clone(),
        kind,
        parent,
        idx_q: 0,
        idx_v: 0,
        origin,
        axis: (axis / norm).map(|x| if x.abs() < 1e-15 { 0.0 } else { x }),
        lower,
        upper,
        velocity_limit: positive_or_inf(j.limit.velocity, "velocity")?,
        effort_limit: positive_or_inf(j.limit.effort, "effort")?,
        child_link: j.child.link.clone(),
        inertia: Inertia::zero(),
        mimic: None,
    })
}

/// Every number derived while flattening (composed origins, lumped
/// inertias) is finite: finite but huge inputs can still overflow.
fn check_derived(model: &Model) -> Result<(), (String, String)> {
    for j in &model.joints {
        let el = || format!("joint \"{}\"", j.name.escape_debug());
        let t = &j.origin;
        if !(t.rotation.iter().all(|x| x.is_finite())
            && t.translation.iter().all(|x| x.is_finite()))
        {
            return Err((
                el(),
                "its origin (with the fixed joints above it folded in) overflows a 64-bit float; the numbers are too large".into(),
            ));
        }
        let i = &j.inertia;
        if !(i.mass.is_finite()
            && i.com.iter().all(|x| x.is_finite())
            && i.inertia.iter().all(|x| x.is_finite()))
        {
            return Err((
                el(),
                "the mass properties of the body it moves (with rigidly attached links lumped in) overflow a 64-bit float; the numbers are too large".into(),
            ));
        }
    }
    for l in &model.links {
        let t = &l.offset;
        if !(t.rotation.iter().all(|x| x.is_finite())
            && t.translation.iter().all(|x| x.is_finite()))
        {
            return Err((
                format!("link \"{}\"", l.link.escape_debug()),
                "its offset from the body it is fixed to overflows a 64-bit float; the numbers are too large".into(),
            ));
        }
    }
    Ok(())
}

/// Position limits per joint kind; `(0, 0)` on a revolute or prismatic joint
/// (what a missing `<limit>` parses to) means unbounded.
fn limits(j: &urdf_rs::Joint, kind: JointKind) -> Result<(f64, f64), (K, String)> {
    if kind == JointKind::Continuous {
        return Ok((f64::NEG_INFINITY, f64::INFINITY));
    }
    let (lo, hi) = (j.limit.lower, j.limit.upper);
    if lo.is_nan() || hi.is_nan() {
        return Err((K::NonFinite, "<limit> lower/upper is NaN".into()));
    }
    if lo == 0.0 && hi == 0.0 {
        return Ok((f64::NEG_INFINITY, f64::INFINITY));
    }
    if lo > hi {
        return Err((
            K::InvalidLimits,
            format!("<limit> lower {lo} is above upper {hi}"),
        ));
    }
    Ok((lo, hi))
}

/// A link's `<inertial>` in the link frame, validated: non-finite numbers and
/// negative mass are errors; an inertia matrix that no rigid body has (beyond
/// a tolerance of 1e-9 of its largest principal moment, which absorbs
/// rounding noise) is returned with the problem, to be warned about.
fn link_inertia(l: &urdf_rs::Link) -> Result<(Inertia, Option<String>), (K, String)> {
    let i = &l.inertial;
    let m = i.mass.value;
    let t = &i.inertia;
    let nums = [m, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz]
        .into_iter()
        .chain(i.origin.xyz.0)
        .chain(i.origin.rpy.0);
    if nums.into_iter().any(|x| !x.is_finite()) {
        return Err((K::NonFinite, "<inertial> has a non-finite number".into()));
    }
    if m < 0.0 {
        return Err((
            K::InvalidInertia,
            format!("<mass value> is {m}; mass cannot be negative"),
        ));
    }
    let local = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    // Eigenvalues of the matrix scaled to unit size (squares of entries near
    // 1e200 would overflow to NaN, and NaN passes every `<` test), scaled back.
    let size = local.amax();
    let eig = if size > 0.0 {
        SymmetricEigen::new(local / size).eigenvalues * size
    } else {
        Vector3::zeros()
    };
    if !eig.iter().all(|e| e.is_finite()) {
        return Err((
            K::InvalidInertia,
            "<inertia> has no finite principal moments; the numbers are too large".into(),
        ));
    }
    let scale = eig.iter().fold(0.0f64, |a, &b| a.max(b.abs())).max(1e-300);
    let tol = 1e-9 * scale;
    let mut flaw = None;
    if eig.iter().any(|&e| e < -tol) {
        flaw = Some(format!(
            "<inertia> is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
            eig[0], eig[1], eig[2]
        ));
    }
    for k in 0..3 {
        let (a, b, c) = (eig[k], eig[(k + 1) % 3], eig[(k + 2) % 3]);
        if flaw.is_none() && a + b < c - tol {
            flaw = Some(format!(
                "<inertia> violates the triangle inequality (principal moments {:.6e} + {:.6e} < {:.6e}); no rigid body has it",
                a, b, c
            ));
        }
    }
    let frame = RigidTransform::from_rpy_xyz(i.origin.rpy.0, i.origin.xyz.0);
    let inertia = Inertia {
        mass: m,
        com: frame.translation,
        inertia: frame.rotation * local * frame.rotation.transpose(),
    };
    Ok((inertia, flaw))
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
            kinematic_text(&text).lines().count(),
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
