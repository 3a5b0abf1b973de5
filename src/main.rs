//! `symdyn`: generate code from URDF, inspect robots, solve IK, run the demos.

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

mod cli;

fn main() -> ExitCode {
    // Every failure exits 1, a usage error found by clap (an unknown option,
    // a value that does not parse) as well as one found later; `--help` and
    // `--version` exit 0.
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // The reader went away (`symdyn info | head`): stop quietly, as a
            // program killed by SIGPIPE would, rather than report it.
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            {
                return ExitCode::from(141);
            }
            // Never panic on a closed stderr either.
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::FAILURE
        }
    }
}
