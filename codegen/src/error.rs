//! Errors of code generation: the generator refusing a robot or its options.

use std::fmt;

use symdyn_model::error::write_located;
use symdyn_model::{ModelError, ModelErrorKind};

/// Why the generator refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum GenerateErrorKind {
    /// The model could not give what the options ask for (an unknown or
    /// ambiguous tip), with the model's own error kind.
    Model(ModelErrorKind),
    /// The robot has no moving joints: there is nothing to generate.
    NoMovingJoints,
    /// More moving joints than [`Options::max_dof`](crate::Options::max_dof).
    TooLarge,
    /// A non-finite option (gravity), or a constant of the emitted code that
    /// overflows a 64-bit float.
    NonFinite,
    /// A joint moves no mass and no inertia about its axis, so the mass
    /// matrix is singular and forward dynamics cannot be generated.
    SingularMassMatrix,
    /// An option out of range ([`Options::lanes`](crate::Options::lanes) not 2, 4 or 8).
    InvalidOption,
    /// Options that do not go together, or with the model (a floating base
    /// asked of a model loaded with a fixed one, and the reverse).
    Unsupported,
    /// A bug in the generator (the emitted module does not parse).
    Internal,
}

/// A generation error that names the file, the element and the problem,
/// displayed as `FILE: ELEMENT: PROBLEM` on one line, like [`ModelError`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GenerateError {
    /// The URDF the model came from (or `<string>`).
    pub file: String,
    /// The element at fault: `robot`, `link "tool0"`, `option gravity`, ...
    pub element: String,
    /// The category, for programs.
    pub kind: GenerateErrorKind,
    /// The problem, for people.
    pub problem: String,
}

impl GenerateError {
    /// Builds an error.
    pub fn new(
        file: impl Into<String>,
        element: impl Into<String>,
        kind: GenerateErrorKind,
        problem: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            element: element.into(),
            kind,
            problem: problem.into(),
        }
    }
}

impl From<ModelError> for GenerateError {
    fn from(e: ModelError) -> Self {
        Self {
            file: e.file,
            element: e.element,
            kind: GenerateErrorKind::Model(e.kind),
            problem: e.problem,
        }
    }
}

impl fmt::Display for GenerateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_located(f, &self.file, &self.element, &self.problem)
    }
}

impl std::error::Error for GenerateError {}
