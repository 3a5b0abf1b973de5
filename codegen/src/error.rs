//! Errors of code generation: the generator refusing a robot or its options.

use std::fmt;

use symdyn_model::error::write_located;
use symdyn_model::{ModelError, ModelErrorKind};

use crate::options::Setting;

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
    /// An option out of range ([`Options::check`](crate::Options::check):
    /// [`Options::lanes`](crate::Options::lanes) not 2, 4 or 8,
    /// [`Options::max_statements`](crate::Options::max_statements) 0).
    InvalidOption,
    /// Options that do not go together, or with the model (a floating base
    /// asked of a model loaded with a fixed one, and the reverse).
    Unsupported,
    /// A bug in the generator (the emitted module does not parse).
    Internal,
}

/// A generation error that names the file, the element and the problem,
/// displayed as `FILE: ELEMENT: PROBLEM` on one line, like [`ModelError`].
///
/// When an option resolves the problem (name the tip, generate kinematics
/// only) the error names it as data, in [`remedy`](Self::remedy), rather than
/// in the words of one interface: `Display` speaks of [`Options`](crate::Options)
/// fields, the [`Builder`](crate::Builder) of its methods, and a command line
/// shows [`worded`](Self::worded) with its flags.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GenerateError {
    /// The URDF the model came from (or `<string>`).
    pub file: String,
    /// The element at fault: `robot`, `link "tool0"`, `option gravity`, ...
    pub element: String,
    /// The category, for programs.
    pub kind: GenerateErrorKind,
    /// The problem, for people; with a [`remedy`](Self::remedy), the words
    /// before the option is named.
    pub problem: String,
    /// The option that resolves the problem, when one does.
    pub remedy: Option<Remedy>,
}

/// The option that resolves a [`GenerateError`], and the rest of the message
/// after it: shown as `PROBLEM (OPTION)REST`, e.g. `name the tip
/// (Options::tips), one of: tip_left, tip_right`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remedy {
    /// The option.
    pub setting: Setting,
    /// What follows its name in the message (`, one of: a, b`); often empty.
    pub rest: String,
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
            remedy: None,
        }
    }

    /// The error with the option that resolves it and the rest of the message.
    pub fn with_remedy(mut self, setting: Setting, rest: impl Into<String>) -> Self {
        self.remedy = Some(Remedy {
            setting,
            rest: rest.into(),
        });
        self
    }

    /// The error shown with `words` naming its option: a command line passes
    /// the flag of each [`Setting`], the Builder [`Setting::builder_words`].
    pub fn worded(&self, words: fn(Setting) -> &'static str) -> Worded<'_> {
        Worded { error: self, words }
    }
}

/// A [`GenerateError`] displayed with an interface's words for its option
/// ([`GenerateError::worded`]).
pub struct Worded<'a> {
    error: &'a GenerateError,
    words: fn(Setting) -> &'static str,
}

impl fmt::Display for Worded<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = self.error;
        match &e.remedy {
            None => write_located(f, &e.file, &e.element, &e.problem),
            Some(r) => {
                let problem = format!("{} ({}){}", e.problem, (self.words)(r.setting), r.rest);
                write_located(f, &e.file, &e.element, &problem)
            }
        }
    }
}

impl From<ModelError> for GenerateError {
    /// The model's error; where it is a choice not made (several leaves and
    /// no tip), the option that makes it is the remedy, with the candidates
    /// after it.
    fn from(e: ModelError) -> Self {
        let rest = e.candidate_list();
        let kind = GenerateErrorKind::Model(e.kind);
        match e.kind {
            ModelErrorKind::AmbiguousTip => {
                Self::new(e.file, e.element, kind, e.problem).with_remedy(Setting::Tips, rest)
            }
            _ => Self::new(e.file, e.element, kind, format!("{}{rest}", e.problem)),
        }
    }
}

impl fmt::Display for GenerateError {
    /// In the words of [`Options`](crate::Options): `(Options::tips)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.worded(Setting::option_words).fmt(f)
    }
}

impl std::error::Error for GenerateError {}
