//! Command-line values and checks shared by `circle` and `simulate`.

use clap::ValueEnum;
use symdyn::runtime::simulate::Integrator;

use super::CliError;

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
