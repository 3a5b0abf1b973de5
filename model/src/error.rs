//! Errors of model loading.

use std::fmt;

/// What went wrong while loading a robot description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ModelErrorKind {
    /// The file could not be read (missing, a directory, not UTF-8).
    Io,
    /// The text is not XML, or not URDF: malformed or truncated XML, a root
    /// other than `<robot>`, a word or the wrong count where numbers belong,
    /// a missing name/type/parent/child, a second `<origin>` (or other
    /// single element), an unknown joint type.
    Parse,
    /// Two links or two joints share a name.
    DuplicateName,
    /// A joint names a link that does not exist.
    MissingLink,
    /// A link is the child of two joints.
    TwoParents,
    /// The joints form a cycle.
    Cycle,
    /// The description has no links, or several root links.
    Roots,
    /// A joint type symdyn does not model (floating, planar, spherical).
    UnsupportedJoint,
    /// Mimic joints are refused rather than silently dropped.
    Mimic,
    /// A number is NaN or infinite (written so, or overflowing: `1e999`), or
    /// a value derived from finite numbers overflows.
    NonFinite,
    /// A joint axis of zero length.
    ZeroAxis,
    /// Negative mass, or an inertia that no rigid body can have.
    InvalidInertia,
    /// A negative joint armature (an error), or an armature on a fixed joint
    /// (a warning: it is dropped).
    Armature,
    /// A program named a joint the model has no moving joint of (fixed
    /// joints are merged away), or one that cannot take the setting.
    UnknownJoint,
    /// Lower limit above upper limit, or a negative velocity/effort/acceleration limit.
    InvalidLimits,
    /// The named tip is not a link, or is fixed to the root (no joint moves it).
    UnknownTip,
    /// Several leaf links and no tip named.
    AmbiguousTip,
    /// The robot has no moving joints, so there is no tip.
    NoMovingJoints,
    /// The model's DoF differs from the one a typed robot (`GenericRobot<N>`) was asked for.
    DofMismatch,
}

/// A model-loading error that names the file, the element and the problem.
///
/// Displayed as `FILE: ELEMENT: PROBLEM`, e.g.
/// `robots/arm.urdf: joint "elbow": axis has zero length`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError {
    /// The file (or `<string>`) being read.
    pub file: String,
    /// The element at fault, e.g. `joint "elbow"`.
    pub element: String,
    /// The category, for programs.
    pub kind: ModelErrorKind,
    /// The problem, for people; with [`candidates`](Self::candidates), the
    /// words before they are listed.
    pub problem: String,
    /// What to choose among when the problem is a choice not made (the leaf
    /// links of [`ModelErrorKind::AmbiguousTip`]); empty otherwise. As data,
    /// so that an interface can name the option that makes the choice in its
    /// own words (`name the tip (--tip LINK), one of: a, b`).
    pub candidates: Vec<String>,
}

impl ModelError {
    /// Builds an error.
    pub fn new(
        file: impl Into<String>,
        element: impl Into<String>,
        kind: ModelErrorKind,
        problem: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            element: element.into(),
            kind,
            problem: problem.into(),
            candidates: Vec::new(),
        }
    }

    /// The error with what to choose among.
    pub fn with_candidates(mut self, candidates: Vec<String>) -> Self {
        self.candidates = candidates;
        self
    }

    /// The candidates as the message lists them after the problem,
    /// `, one of: a, b`; empty without candidates.
    pub fn candidate_list(&self) -> String {
        if self.candidates.is_empty() {
            String::new()
        } else {
            format!(", one of: {}", self.candidates.join(", "))
        }
    }
}

impl fmt::Display for ModelError {
    /// One line: control characters (a newline in a link name, say) and
    /// invisible direction overrides are shown escaped, never printed raw.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let problem = format!("{}{}", self.problem, self.candidate_list());
        write_located(f, &self.file, &self.element, &problem)
    }
}

/// A flaw in a robot description that does not stop it loading: a
/// non-physical inertia from CAD rounding or a placeholder, a `<mimic>` in a
/// fixed joint. Displayed like [`ModelError`], `FILE: ELEMENT: PROBLEM`.
/// [`Model::refuse_warnings`](crate::Model::refuse_warnings) turns them into
/// errors for pipelines that want strictness.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelWarning {
    /// The file (or `<string>`) being read.
    pub file: String,
    /// The element at fault, e.g. `link "antenna" (line 40)`.
    pub element: String,
    /// The category: the error it would be under strict loading.
    pub kind: ModelErrorKind,
    /// The problem, for people.
    pub problem: String,
}

impl fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_located(f, &self.file, &self.element, &self.problem)
    }
}

impl From<ModelWarning> for ModelError {
    fn from(w: ModelWarning) -> Self {
        ModelError::new(w.file, w.element, w.kind, w.problem)
    }
}

/// Writes `FILE: ELEMENT: PROBLEM` on one line (see [`OneLine`]): the shape
/// of every symdyn error and warning.
pub fn write_located(
    f: &mut fmt::Formatter<'_>,
    file: &str,
    element: &str,
    problem: &str,
) -> fmt::Result {
    write!(
        f,
        "{}: {}: {}",
        OneLine(file),
        OneLine(element),
        OneLine(problem)
    )
}

/// Text shown on one line: control and bidirectional-override characters
/// escaped. Every symdyn error message is displayed through it, so a name
/// with a newline (or a right-to-left override) cannot forge a second line.
pub struct OneLine<'a>(pub &'a str);

impl fmt::Display for OneLine<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use fmt::Write;
        for c in self.0.chars() {
            let hidden = c.is_control()
                || matches!(c, '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{feff}');
            if hidden {
                write!(f, "{}", c.escape_default())?;
            } else {
                f.write_char(c)?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for ModelError {}
