//! Command-line values and checks shared by the commands.

use std::path::Path;

use clap::ValueEnum;
use symdyn::codegen::{Options, Setting};
use symdyn::runtime::simulate::Integrator;

use super::{CliError, CoriolisArg};

/// The integrator.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegratorArg {
    /// Classical Runge–Kutta, 4th order.
    Rk4,
    /// Semi-implicit Euler, 1st order.
    Euler,
}

impl From<IntegratorArg> for Integrator {
    fn from(a: IntegratorArg) -> Self {
        match a {
            IntegratorArg::Rk4 => Integrator::Rk4,
            IntegratorArg::Euler => Integrator::SemiImplicitEuler,
        }
    }
}

/// Checks that `x` is finite and positive (or non-negative).
pub fn check_positive(name: &str, x: f64, allow_zero: bool) -> Result<(), CliError> {
    let ok = x.is_finite() && (x > 0.0 || (allow_zero && x == 0.0));
    if ok {
        Ok(())
    } else if allow_zero {
        Err(format!("--{name} must be finite and non-negative, got {x}").into())
    } else {
        Err(format!("--{name} must be finite and positive, got {x}").into())
    }
}

/// `x` as a person would write it: `4`, `0.001`, `1e9`, `1e-12`.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e6).contains(&a) || !a.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The most samples one run (a `circle` lap and its settling time, one
/// `simulate` experiment) may take: 1000 s at the default 1 ms step. Each
/// sample is kept for the report, CSV and plots (a few hundred bytes for
/// `circle`), so the limit bounds the memory at a few hundred MB.
pub const MAX_SAMPLES: u64 = 1_000_000;

/// The number of samples `k·dt`, `k = 0 ..= round(duration / dt)`, checked
/// against [`MAX_SAMPLES`] before anything is allocated. `duration` and `dt`
/// are finite and positive (or zero for `duration`); `what` says which
/// options set the duration, e.g. `--period 4 s + --settle 0 s`, and
/// `options` which to shorten.
pub fn sample_count(duration: f64, dt: f64, what: &str, options: &str) -> Result<usize, CliError> {
    let n = (duration / dt).round() + 1.0;
    // Written so that NaN and infinity fail too.
    if n <= MAX_SAMPLES as f64 {
        Ok(n as usize)
    } else {
        Err(format!(
            "{what} at --dt {} s needs {n:.3e} samples; the limit is {MAX_SAMPLES} \
             (1000 s at 1 ms): shorten {options} or lengthen --dt",
            num(dt)
        )
        .into())
    }
}

/// Creates the output directory `--out DIR` (before any work, so a bad
/// path is reported at once), saying so when `DIR` is a file.
pub fn create_out_dir(dir: &Path, what: &str) -> Result<(), CliError> {
    if dir.exists() && !dir.is_dir() {
        return Err(format!(
            "--out {}: is a file, not a directory; --out names the directory for {what}",
            dir.display()
        )
        .into());
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("--out {}: cannot create the directory: {e}", dir.display()).into())
}

/// Checks that an output file `path` can be written: its directory exists
/// and it is not itself a directory. `option` is the flag that named it.
pub fn check_out_file(path: &Path, option: &str) -> Result<(), CliError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(format!(
            "{option} {}: cannot write: directory {} does not exist",
            path.display(),
            dir.display()
        )
        .into());
    }
    if path.is_dir() {
        return Err(format!(
            "{option} {}: cannot write: it is a directory; give a file name",
            path.display()
        )
        .into());
    }
    Ok(())
}

/// A function name of `--skip LIST` or `eval`'s function, trimmed, so that
/// `--skip "christoffel, coriolis_matrix"` works as well as without the space.
pub fn parse_function(s: &str) -> Result<symdyn::codegen::Function, String> {
    symdyn::codegen::options::parse_function(s)
}

/// Opens the CSV `path` (fields trimmed) and reads its header; errors name
/// the file (and line 1 for the header).
pub fn read_csv_header(
    path: &Path,
) -> Result<(csv::Reader<std::fs::File>, csv::StringRecord), CliError> {
    let file = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("{file}: cannot read: {e}"))?;
    let header = reader
        .headers()
        .map_err(|e| format!("{file}: line 1: {e}"))?
        .clone();
    Ok((reader, header))
}

/// Writes the CSV `out` atomically: `fill` writes the records into a
/// temporary file beside `out`, which is then renamed over it, so a failure
/// never leaves half a file (the temporary is removed).
pub fn write_csv_atomically(
    out: &Path,
    fill: impl FnOnce(&mut csv::Writer<std::fs::File>) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = dir.join(format!(
        ".{}.tmp",
        out.file_name()
            .map(|f| f.to_string_lossy())
            .unwrap_or_default()
    ));
    let write = || -> Result<(), CliError> {
        let mut w = csv::Writer::from_path(&tmp)
            .map_err(|e| format!("{}: cannot write {}: {e}", out.display(), tmp.display()))?;
        fill(&mut w)?;
        w.flush()?;
        Ok(())
    };
    if let Err(e) = write() {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, out).map_err(|e| format!("{}: cannot write: {e}", out.display()).into())
}

/// The command line's side of the option table (`symdyn_codegen::option_table!`):
/// the flags of `generate` ([`GenerateOptionArgs`]) and of `info`
/// ([`InfoOptionArgs`]), what each sets in the generator's `Options`, and
/// [`flag_words`], an option named as its flag in the generator's errors.
macro_rules! option_args {
    // The table: each option with a `cli` clause is queued as
    // `[Setting { clause }]`, the others as `[Setting]`.
    ($(
        $(#[doc = $doc:literal])*
        $field:ident: $ty:ty {
            default $default:expr;
            setting $setting:ident $words:literal;
            $(builder $builder:tt)?
            $(golden $golden:tt)?
            $(cli $cli:tt)?
        }
    )*) => {
        option_args!(@next [] [] [] $([$setting $($cli)?])*);
    };
    // A flag of both commands, with the help of each.
    (@next [$($g:tt)*] [$($i:tt)*] [$($w:tt)*]
        [$setting:ident {
            $flag:literal
            $(#[$arg:meta])*
            $name:ident: $cli_ty:ty => $apply:expr;
            generate { $(#[doc = $gd:literal])* }
            info { $(#[doc = $id:literal])* }
        }]
        $($rest:tt)*) => {
        option_args!(@next
            [$($g)* [$(#[doc = $gd])* $(#[$arg])* $name: $cli_ty => $apply]]
            [$($i)* [$(#[doc = $id])* $(#[$arg])* $name: $cli_ty => $apply]]
            [$($w)* [$setting $flag]]
            $($rest)*);
    };
    // A flag of `generate` only.
    (@next [$($g:tt)*] [$($i:tt)*] [$($w:tt)*]
        [$setting:ident {
            $flag:literal
            $(#[$arg:meta])*
            $name:ident: $cli_ty:ty => $apply:expr;
            generate { $(#[doc = $gd:literal])* }
        }]
        $($rest:tt)*) => {
        option_args!(@next
            [$($g)* [$(#[doc = $gd])* $(#[$arg])* $name: $cli_ty => $apply]]
            [$($i)*]
            [$($w)* [$setting $flag]]
            $($rest)*);
    };
    // A library-only option.
    (@next [$($g:tt)*] [$($i:tt)*] [$($w:tt)*] [$setting:ident] $($rest:tt)*) => {
        option_args!(@next [$($g)*] [$($i)*] [$($w)*] $($rest)*);
    };
    (@next
        [$([$(#[$ga:meta])* $gn:ident: $gt:ty => $gapply:expr])*]
        [$([$(#[$ia:meta])* $in_:ident: $it:ty => $iapply:expr])*]
        [$([$ws:ident $wf:literal])*]) => {
        // The options' flags of `symdyn generate`, flattened into its arguments.
        #[derive(clap::Args, Debug)]
        pub struct GenerateOptionArgs {
            $($(#[$ga])* $gn: $gt,)*
        }

        impl GenerateOptionArgs {
            /// `opts` with what the flags set.
            pub fn apply(self, opts: &mut Options) {
                $(set(opts, self.$gn, $gapply);)*
            }
        }

        // The options' flags of `symdyn info`, flattened into its arguments.
        #[derive(clap::Args, Debug)]
        pub struct InfoOptionArgs {
            $($(#[$ia])* $in_: $it,)*
        }

        impl InfoOptionArgs {
            /// `opts` with what the flags set.
            pub fn apply(self, opts: &mut Options) {
                $(set(opts, self.$in_, $iapply);)*
            }
        }

        /// `setting` as the command line names it: its flag (`--tip LINK`), or
        /// the library's field for an option without one.
        pub fn flag_words(setting: Setting) -> &'static str {
            match setting {
                $(Setting::$ws => $wf,)*
                _ => setting.option_words(),
            }
        }
    };
}

/// Runs `apply` on `opts` with a flag's value: the closures of the option
/// table get their argument types from here.
fn set<T>(opts: &mut Options, value: T, apply: impl FnOnce(&mut Options, T)) {
    apply(opts, value);
}

symdyn::codegen::option_table!(option_args);
