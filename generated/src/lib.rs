//! # symdyn-generated
//!
//! Kinematics and dynamics of symdyn's bundled robots, generated from the
//! URDFs in `robots/` by `build.rs` on every `cargo build` that changes them.
//! [`BUNDLED`] lists the robots, what is compiled of each and how; `build.rs`
//! compiles from that list. Each module (`planar2r`, `ur5e`, `panda`,
//! `awkward`, `hobby5`, and the floating-base [`quadruped`]; the humanoid is
//! a URDF only) is standalone code with the API of `symdyn-codegen`; each
//! fixed-base robot also has a unit struct implementing the runtime's
//! [`Kinematics`](symdyn_runtime::Kinematics),
//! [`Dynamics`](symdyn_runtime::Dynamics) and, for `planar2r`, `ur5e` and
//! `panda`, which are generated with the derivatives
//! (`Builder::derivatives(true)`, for `linearize` and iLQR),
//! [`DynamicsDerivatives`](symdyn_runtime::linearize::DynamicsDerivatives)
//! (the test robots `awkward` and `hobby5` are generated without, to keep the
//! build short).
//!
//! ```
//! use symdyn_generated::{ur5e, Ur5e};
//! use symdyn_runtime::Kinematics;
//! let q = [0.1, -0.5, 0.9, 0.0, 1.2, -0.3];
//! let t = ur5e::fk(&q);
//! assert_eq!(t[3], [0.0, 0.0, 0.0, 1.0]);
//! assert_eq!(Ur5e.fk(&q.into()).translation[0], t[0][3]);
//! ```

macro_rules! bundled {
    ($($(#[$doc:meta])* $module:ident => $robot:ident, $file:literal $(, $derivatives:ident)?;)*) => {$(
        $(#[$doc])*
        pub mod $module {
            include!(concat!(env!("OUT_DIR"), "/", $file));
        }
        symdyn_runtime::impl_generated_robot!(
            $(#[$doc])*
            pub struct $robot => $module
        );
        $(bundled!(@$derivatives $robot => $module);)?
    )*};
    (@derivatives $robot:ident => $module:ident) => {
        symdyn_runtime::impl_generated_derivatives!($robot => $module);
    };
}

bundled! {
    /// The lecture's planar 2R arm (L1 = 1.0 m, L2 = 0.8 m).
    planar2r => Planar2r, "planar2r.rs", derivatives;
    /// A 6-DoF Universal Robots UR5e-class arm.
    ur5e => Ur5e, "ur5e.rs", derivatives;
    /// A 7-DoF Franka Emika Panda-class arm.
    panda => Panda, "panda.rs", derivatives;
    /// symdyn's awkward test robot: a tree with two tips, prismatic and fixed joints.
    awkward => Awkward, "awkward.rs";
    /// A 5-joint hobby-style desktop arm with a gripper jaw (plausible parameters, tip `tool`).
    hobby5 => Hobby5, "hobby5.rs";
}

/// The UR5e with a `batch` submodule: every default function over 4
/// configurations at once, in structure-of-arrays form
/// (`ur5e_lanes::batch::inverse_dynamics(&q, &qd, &qdd)` with `q: [[f64; 4]; 6]`);
/// the scalar functions are [`ur5e`]'s.
pub mod ur5e_lanes {
    include!(concat!(env!("OUT_DIR"), "/ur5e_lanes.rs"));
}

/// The Panda with a 4-lane `batch` submodule (see [`ur5e_lanes`]).
pub mod panda_lanes {
    include!(concat!(env!("OUT_DIR"), "/panda_lanes.rs"));
}

/// The UR5e in single precision (`Builder::scalar(ScalarType::F32)`, `symdyn
/// generate --scalar f32`): every argument, result, constant and operation
/// in `f32`, for controllers on FPUs without double precision, with an
/// 8-lane `batch` submodule (`[f32; 8]` rows, one AVX2 register). `symdyn
/// precision` reports its accuracy against [`ur5e`].
pub mod ur5e_f32 {
    include!(concat!(env!("OUT_DIR"), "/ur5e_f32.rs"));
}

symdyn_runtime::impl_generated_robot!(
    /// The UR5e in single precision: [`Kinematics`](symdyn_runtime::Kinematics)
    /// and [`Dynamics`](symdyn_runtime::Dynamics) in `f32` ([`ur5e_f32`]).
    pub struct Ur5eF32 => ur5e_f32
);

/// The UR5e module generated with every function split into `#[inline(never)]`
/// parts of at most 64 statements (a test of the splitting; use [`ur5e`]).
#[doc(hidden)]
pub mod ur5e_split {
    include!(concat!(env!("OUT_DIR"), "/ur5e_split.rs"));
}

/// The Unitree A1 quadruped (12 revolute joints, published parameters) on a
/// floating base: `q = [x y z, qx qy qz qw, 12 joints]` (`NQ = 19`), `v` the
/// trunk's twist in the trunk frame (linear first) and the joint rates (`NV =
/// 18`); `fk_<foot>`/`jacobian_<foot>` for the four feet in the world frame,
/// `mass_matrix`, `gravity`, `inverse_dynamics`, `forward_dynamics` (free
/// flight), the energies and `centroidal_momentum_matrix`; and the
/// derivatives (`inverse_dynamics_derivatives`, `forward_dynamics_derivatives`,
/// `gravity_derivatives`, `jacobian_dot_<foot>`, `tip_bias_acceleration_<foot>`),
/// `∂/∂q` in the tangent space of `integrate` (NV × NV). Integrate with
/// `symdyn_runtime::free_flyer::integrate`.
///
/// ```
/// use symdyn_generated::quadruped;
/// let mut q = [0.0; quadruped::NQ];
/// q[6] = 1.0; // identity orientation
/// let m = quadruped::mass_matrix(&q);
/// assert!((m[0][0] - quadruped::TOTAL_MASS).abs() < 1e-12);
/// ```
pub mod quadruped {
    include!(concat!(env!("OUT_DIR"), "/quadruped.rs"));
}

mod bundled;
pub use bundled::{BUNDLED, BundledRobot};

/// The bundled robot `name` ([`BUNDLED`]).
pub fn bundled(name: &str) -> Option<&'static BundledRobot> {
    BUNDLED.iter().find(|r| r.name == name)
}

/// The URDF text of the bundled robot `name`, with its file name.
pub fn bundled_urdf(name: &str) -> Option<(&'static str, &'static str)> {
    bundled(name).map(|r| (r.file, r.urdf))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every URDF in `robots/` is listed, by its file name, with its text.
    #[test]
    fn bundled_lists_every_urdf_of_the_robots_directory() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|f| f.ends_with(".urdf"))
            .collect();
        files.sort();
        let mut listed: Vec<&str> = BUNDLED.iter().map(|r| r.file).collect();
        listed.sort();
        assert_eq!(files, listed);
        for r in BUNDLED {
            assert_eq!(r.file, format!("{}.urdf", r.name));
            assert_eq!(r.urdf, std::fs::read_to_string(dir.join(r.file)).unwrap());
            assert_eq!(bundled_urdf(r.name), Some((r.file, r.urdf)));
        }
        assert_eq!(bundled("nosuch"), None);
    }

    /// The compiled modules are the compiled entries, generated for their tips.
    #[test]
    fn the_modules_are_the_compiled_entries() {
        let modules: [(&str, &[&str]); 6] = [
            ("planar2r", &planar2r::TIP_LINKS),
            ("ur5e", &ur5e::TIP_LINKS),
            ("panda", &panda::TIP_LINKS),
            ("awkward", &awkward::TIP_LINKS),
            ("hobby5", &hobby5::TIP_LINKS),
            ("quadruped", &quadruped::TIP_LINKS),
        ];
        let compiled: Vec<&str> = BUNDLED
            .iter()
            .filter(|r| r.compiled)
            .map(|r| r.name)
            .collect();
        assert_eq!(compiled, modules.map(|m| m.0));
        for (name, tips) in modules {
            let r = bundled(name).unwrap();
            if !r.tips.is_empty() {
                assert_eq!(r.tips, tips, "{name}");
            }
            if let Some(tip) = r.default_tip {
                assert!(tips.contains(&tip), "{name}: {tip}");
            }
        }
    }
}
