//! The floating-point type a module is emitted in ([`Options::scalar`](crate::Options::scalar)).
//!
//! The expression graph is built and folded in `f64` whatever the target; an
//! `f32` module rounds each folded constant once, to the nearest `f32`, and
//! then does every operation of the graph in `f32`. Everything that depends
//! on the type (its name, literals, `libm`'s function names, the `sincos`
//! kernel a module carries) is here, so that the emitter asks one place.

use std::fmt;
use std::str::FromStr;

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// The floating-point type of an emitted module's arguments, results,
/// constants and arithmetic.
///
/// ```
/// use symdyn_codegen::{Options, ScalarType, generate};
/// let urdf = r#"<robot name="one">
///   <link name="base"/>
///   <link name="arm"><inertial><mass value="1"/>
///     <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
///   <joint name="j" type="continuous">
///     <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
///   </joint></robot>"#;
/// let model = symdyn_model::Model::from_urdf_str(urdf, "one.urdf").unwrap();
/// let opts = Options { scalar: ScalarType::F32, ..Options::default() };
/// let module = generate(&model, &opts).unwrap();
/// assert!(module.source.contains("pub fn fk(q: &[f32; DOF]) -> [[f32; 4]; 4]"));
/// assert!(!module.source.contains("f64"));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// Double precision (the default).
    #[default]
    F64,
    /// Single precision, for FPUs without double precision (Cortex-M4F, most
    /// Cortex-M7, ESP32-S3), where every `f64` operation is a software routine.
    F32,
}

impl ScalarType {
    /// Both, in the order commands list them.
    pub const ALL: [ScalarType; 2] = [ScalarType::F64, ScalarType::F32];

    /// The Rust type's name: `f64`, `f32`.
    pub fn name(self) -> &'static str {
        match self {
            ScalarType::F64 => "f64",
            ScalarType::F32 => "f32",
        }
    }

    /// The type as a token.
    pub fn ident(self) -> Ident {
        format_ident!("{}", self.name())
    }

    /// The unit roundoff `u` (half the distance from 1 to the next value):
    /// every basic operation's result is the exact one times `(1 + δ)`, `|δ| ≤ u`.
    pub fn unit_roundoff(self) -> f64 {
        match self {
            ScalarType::F64 => f64::EPSILON / 2.0,
            ScalarType::F32 => f32::EPSILON as f64 / 2.0,
        }
    }

    /// `x` rounded to this type (to nearest, as a literal is read).
    pub fn round(self, x: f64) -> f64 {
        match self {
            ScalarType::F64 => x,
            ScalarType::F32 => x as f32 as f64,
        }
    }

    /// Whether `x` is finite in this type (an `f32` overflows above 3.4e38).
    pub fn is_finite(self, x: f64) -> bool {
        self.round(x).is_finite()
    }

    /// The shortest decimal text that reads back as `x` rounded to this type
    /// (`0.425`, `1e-10`); `x` must be finite there. No sign: the emitter
    /// writes negative values as negations.
    pub fn literal_text(self, x: f64) -> String {
        match self {
            ScalarType::F64 => format!("{:?}", x.abs()),
            ScalarType::F32 => format!("{:?}", (x as f32).abs()),
        }
    }

    /// `x` as an unsuffixed literal of this type (negative values as `-lit`),
    /// which Rust infers to the type from its use.
    pub fn literal(self, x: f64) -> TokenStream {
        debug_assert!(self.is_finite(x));
        let lit = TokenStream::from_str(&self.literal_text(x)).expect("a float literal");
        if x < 0.0 { quote!(-#lit) } else { lit }
    }

    /// `libm`'s function for this type: `sqrt`/`sqrtf`, `sincos`/`sincosf`.
    pub fn libm(self, name: &str) -> TokenStream {
        let f = match self {
            ScalarType::F64 => format_ident!("{name}"),
            ScalarType::F32 => format_ident!("{name}f"),
        };
        quote!(libm::#f)
    }

    /// The text of the `sincos` a module of this type carries with
    /// `fast_trig` on ([`crate::sincos`]).
    pub fn sincos_source(self) -> &'static str {
        match self {
            ScalarType::F64 => crate::sincos::SOURCE,
            ScalarType::F32 => crate::sincos::SOURCE_F32,
        }
    }
}

impl fmt::Display for ScalarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ScalarType {
    type Err = String;

    /// `f64` or `f32` (trimmed, any case).
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "f64" | "double" => Ok(ScalarType::F64),
            "f32" | "float" | "single" => Ok(ScalarType::F32),
            other => Err(format!(
                "unknown scalar type `{other}`: the generator emits `f64` (the default) or `f32`"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ScalarType;

    #[test]
    fn literals_read_back_as_the_rounded_value() {
        for x in [
            0.425,
            0.1,
            1.0 / 3.0,
            9.81,
            1e-10,
            6.123233995736766e-17,
            1e30,
        ] {
            let f32_text = ScalarType::F32.literal_text(x);
            assert_eq!(f32_text.parse::<f32>().unwrap(), x as f32, "{x}");
            let f64_text = ScalarType::F64.literal_text(x);
            assert_eq!(f64_text.parse::<f64>().unwrap(), x, "{x}");
        }
        assert_eq!(ScalarType::F32.literal_text(0.1), "0.1");
        assert_eq!(ScalarType::F32.literal_text(1.0 / 3.0), "0.33333334");
        assert!(!ScalarType::F32.is_finite(1e39));
        assert!(ScalarType::F64.is_finite(1e39));
    }

    #[test]
    fn names_parse_back() {
        for s in ScalarType::ALL {
            assert_eq!(s.name().parse::<ScalarType>(), Ok(s));
        }
        assert_eq!(" F32 ".parse::<ScalarType>(), Ok(ScalarType::F32));
        assert!("f16".parse::<ScalarType>().unwrap_err().contains("f32"));
        assert_eq!(ScalarType::F32.libm("sqrt").to_string(), "libm :: sqrtf");
    }
}
