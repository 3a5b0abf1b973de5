//! [`impl_generated_robot!`](crate::impl_generated_robot): the robot traits
//! for a generated module, so IK, control and simulation run on generated
//! code, and the functions it derives for those a module was generated
//! without.
//!
//! The macro's forms match what was generated:
//!
//! | generated with | form | implements |
//! |---|---|---|
//! | every function (the default) | `impl_generated_robot!(pub struct Arm => arm);` | [`Kinematics`], [`Dynamics`] |
//! | `.kinematics_only()` / `--kinematics-only` | `impl_generated_robot!(pub struct Arm => arm, kinematics_only);` | [`Kinematics`] |
//! | `.skip(…)` / `--skip …` | `impl_generated_robot!(pub struct Arm => arm, skip [christoffel, coriolis_matrix]);` | [`Kinematics`], [`Dynamics`] |
//!
//! With `skip [...]`, listing exactly the skipped functions, each trait
//! method whose function is missing is derived from the generated ones:
//!
//! | skipped | derived from | cost |
//! |---|---|---|
//! | `christoffel` | (no trait method uses it) | - |
//! | `fk`, `jacobian` | `fk_jacobian` | 1 call |
//! | `fk_jacobian` | `fk` and `jacobian` | 2 calls |
//! | `mass_matrix` | `inverse_dynamics`: `M e_j = ID(q, 0, e_j) − ID(q, 0, 0)` ([`mass_matrix_from_inverse_dynamics`]) | n + 1 ID |
//! | `coriolis_matrix` | `inverse_dynamics`, by polarisation of `C(q, v) v` ([`coriolis_matrix_from_inverse_dynamics`]) | 2n ID |
//! | `gravity` | `inverse_dynamics`: `g = ID(q, 0, 0)` | 1 ID |
//! | `inverse_dynamics` | `mass_matrix`, `coriolis_matrix`, `gravity`: `M q̈ + C q̇ + g` | 3 calls |
//! | `forward_dynamics` | `M` and `ID(q, q̇, 0)` (generated or derived), Cholesky ([`solve_mass_matrix`]) | |
//! | `kinetic_energy` | `M` (generated or derived): `½ q̇ᵀ M q̇` | |
//!
//! A skip that leaves nothing to derive from (`mass_matrix` and
//! `inverse_dynamics`, `potential_energy`, `fk` and `fk_jacobian`, ...) or an
//! unknown name is a compile error saying so. Everything is allocation-free
//! and works under `#![no_std]`.
//!
//! The traits are implemented in the module's scalar, `$m::Scalar` (`pub
//! type Scalar = f64;` or `f32` at the top of every emitted module): a module
//! emitted in `f32` gives `Kinematics<N, f32>` and `Dynamics<N, f32>`, on
//! which the controllers, the IK step and the simulator step run in `f32`.
//!
//! [`Kinematics`]: crate::Kinematics
//! [`Dynamics`]: crate::Dynamics

use crate::robot::{JointMatrix, JointVector, Real};

/// The mass matrix from inverse dynamics: column `j` is
/// `ID(q, 0, e_j) − ID(q, 0, 0)` (`n + 1` calls), symmetrised.
pub fn mass_matrix_from_inverse_dynamics<const N: usize, T: Real>(
    q: &[T; N],
    inverse_dynamics: impl Fn(&[T; N], &[T; N], &[T; N]) -> [T; N],
) -> JointMatrix<N, T> {
    let zero = [T::zero(); N];
    let bias = inverse_dynamics(q, &zero, &zero);
    let mut m = JointMatrix::<N, T>::zeros();
    let mut e = [T::zero(); N];
    for j in 0..N {
        e[j] = T::one();
        let column = inverse_dynamics(q, &zero, &e);
        e[j] = T::zero();
        for i in 0..N {
            m[(i, j)] = column[i] - bias[i];
        }
    }
    (m + m.transpose()) * T::of_f64(0.5)
}

/// The Coriolis matrix `C(q, q̇)` of the Christoffel form,
/// `C_ij = Σ_k Γ_ijk q̇_k`, from inverse dynamics (`2n` calls).
///
/// `c(v) = ID(q, v, 0) − g(q) = C(q, v) v` is the quadratic form of the
/// bilinear `B(a, b) = Σ_jk Γ_·jk a_j b_k` (`Γ` is symmetric in `j, k`), and
/// `C(q, q̇) e_j = B(e_j, q̇)`. By polarisation,
/// `B(s e_j, q̇) = (c(s e_j + q̇) − c(s e_j − q̇)) / 4`, in which `g` cancels;
/// `s = |q̇|∞` keeps both arguments of one size.
pub fn coriolis_matrix_from_inverse_dynamics<const N: usize, T: Real>(
    q: &[T; N],
    qd: &[T; N],
    inverse_dynamics: impl Fn(&[T; N], &[T; N], &[T; N]) -> [T; N],
) -> JointMatrix<N, T> {
    let mut c = JointMatrix::<N, T>::zeros();
    if qd.iter().all(|v| *v == T::zero()) {
        return c;
    }
    // NaN in q̇ is carried into the result by the calls below.
    let s = qd.iter().fold(T::zero(), |m, v| m.max(v.abs()));
    let zero = [T::zero(); N];
    for j in 0..N {
        let mut plus = *qd;
        let mut minus = qd.map(|v| -v);
        plus[j] += s;
        minus[j] += s;
        let cp = inverse_dynamics(q, &plus, &zero);
        let cm = inverse_dynamics(q, &minus, &zero);
        for i in 0..N {
            c[(i, j)] = (cp[i] - cm[i]) / (T::of_f64(4.0) * s);
        }
    }
    c
}

/// `q̈ = M⁻¹ rhs` by Cholesky; NaN in every entry when `M` is not positive
/// definite (a simulation then stops with [`SimError::NonFinite`](crate::simulate::SimError::NonFinite)).
pub fn solve_mass_matrix<const N: usize, T: Real>(
    m: &JointMatrix<N, T>,
    rhs: &JointVector<N, T>,
) -> JointVector<N, T> {
    match m.cholesky() {
        Some(c) => c.solve(rhs),
        None => JointVector::repeat(T::of_f64(f64::NAN)),
    }
}

/// Declares a unit struct that implements [`Kinematics`](crate::Kinematics)
/// and [`Dynamics`](crate::Dynamics) (or only `Kinematics`) by calling the
/// functions of a module emitted by `symdyn-codegen`. The module must be in
/// scope. The forms follow what was generated (see the [module docs](crate::adapter)):
///
/// ```ignore
/// pub mod ur5e { include!(concat!(env!("OUT_DIR"), "/ur5e.rs")); }
/// symdyn_runtime::impl_generated_robot!(
///     /// The UR5e, generated with every function.
///     pub struct Ur5e => ur5e
/// );
/// // Generated with `.kinematics_only()`: Kinematics only (IK).
/// symdyn_runtime::impl_generated_robot!(pub struct Arm => arm, kinematics_only);
/// // Generated with `.skip(Function::Christoffel).skip(Function::CoriolisMatrix)`:
/// // the Coriolis matrix is derived from inverse dynamics.
/// symdyn_runtime::impl_generated_robot!(pub struct Big => big, skip [christoffel, coriolis_matrix]);
/// ```
#[macro_export]
macro_rules! impl_generated_robot {
    ($(#[$meta:meta])* $vis:vis struct $name:ident => $m:ident) => {
        $crate::impl_generated_robot!($(#[$meta])* $vis struct $name => $m, skip []);
    };
    ($(#[$meta:meta])* $vis:vis struct $name:ident => $m:ident, kinematics_only
     $(, skip [$($skip:ident),* $(,)?])?) => {
        $($($crate::__symdyn_check_skip!($skip);)*)?
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        $vis struct $name;
        $crate::__symdyn_kinematics!($name, $m, [$($($skip)*)?]);
    };
    ($(#[$meta:meta])* $vis:vis struct $name:ident => $m:ident, skip [$($skip:ident),* $(,)?]) => {
        $($crate::__symdyn_check_skip!($skip);)*
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        $vis struct $name;
        $crate::__symdyn_kinematics!($name, $m, [$($skip)*]);
        $crate::__symdyn_dynamics!($name, $m, [$($skip)*]);
    };
}

/// Implements [`DynamicsDerivatives`](crate::linearize::DynamicsDerivatives)
/// for a struct of [`impl_generated_robot!`] whose module was generated with
/// the derivatives (`Builder::derivatives(true)`, `--derivatives`), by the
/// generated `forward_dynamics` and `forward_dynamics_derivatives`.
///
/// ```ignore
/// symdyn_runtime::impl_generated_robot!(pub struct Ur5e => ur5e);
/// symdyn_runtime::impl_generated_derivatives!(Ur5e => ur5e);
/// ```
#[macro_export]
macro_rules! impl_generated_derivatives {
    ($name:ident => $m:ident) => {
        impl $crate::linearize::DynamicsDerivatives<{ $m::DOF }, $m::Scalar> for $name {
            #[inline]
            fn forward_dynamics_derivatives(
                &self,
                q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                qd: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                tau: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
            ) -> $crate::linearize::ForwardDynamicsDerivatives<{ $m::DOF }, $m::Scalar> {
                let (q, qd, tau) = (&q.data.0[0], &qd.data.0[0], &tau.data.0[0]);
                let (dq, dqd, dtau) = $m::forward_dynamics_derivatives(q, qd, tau);
                let m = |a: &[[$m::Scalar; $m::DOF]; $m::DOF]| {
                    $crate::JointMatrix::<{ $m::DOF }, $m::Scalar>::from_fn(|i, j| a[i][j])
                };
                $crate::linearize::ForwardDynamicsDerivatives {
                    qdd: $m::forward_dynamics(q, qd, tau).into(),
                    dqdd_dq: m(&dq),
                    dqdd_dqd: m(&dqd),
                    dqdd_dtau: m(&dtau),
                }
            }
        }
    };
}

/// A compile error unless `name` is a generated function.
#[doc(hidden)]
#[macro_export]
macro_rules! __symdyn_check_skip {
    (fk) => {};
    (jacobian) => {};
    (fk_jacobian) => {};
    (mass_matrix) => {};
    (christoffel) => {};
    (coriolis_matrix) => {};
    (gravity) => {};
    (inverse_dynamics) => {};
    (forward_dynamics) => {};
    (kinetic_energy) => {};
    (potential_energy) => {};
    ($other:ident) => {
        compile_error!(concat!(
            "impl_generated_robot!: `",
            stringify!($other),
            "` in skip [...] is not a generated function; they are fk, jacobian, fk_jacobian, \
             mass_matrix, christoffel, coriolis_matrix, gravity, inverse_dynamics, \
             forward_dynamics, kinetic_energy, potential_energy"
        ));
    };
}

/// `{yes}` if `name` is in the list `[...]`, else `{no}`.
#[doc(hidden)]
#[macro_export]
macro_rules! __symdyn_if_skipped {
    (fk [fk $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (jacobian [jacobian $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (fk_jacobian [fk_jacobian $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (mass_matrix [mass_matrix $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (coriolis_matrix [coriolis_matrix $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (gravity [gravity $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (inverse_dynamics [inverse_dynamics $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (forward_dynamics [forward_dynamics $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (kinetic_energy [kinetic_energy $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    (potential_energy [potential_energy $($rest:ident)*] {$($y:tt)*} $n:tt) => { { $($y)* } };
    ($f:ident [] $y:tt {$($n:tt)*}) => { { $($n)* } };
    ($f:ident [$head:ident $($rest:ident)*] $y:tt $n:tt) => {
        $crate::__symdyn_if_skipped!($f [$($rest)*] $y $n)
    };
}

/// `{body}` if none of the named functions is in the skip list, else a
/// compile error with `msg`.
#[doc(hidden)]
#[macro_export]
macro_rules! __symdyn_require {
    ($skips:tt; $msg:literal; {$($body:tt)*}) => { { $($body)* } };
    ($skips:tt $first:ident $($more:ident)*; $msg:literal; $body:tt) => {
        $crate::__symdyn_if_skipped!($first $skips { compile_error!($msg) } {
            $crate::__symdyn_require!($skips $($more)*; $msg; $body)
        })
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __symdyn_kinematics {
    ($name:ident, $m:ident, $skips:tt) => {
        impl $crate::Kinematics<{ $m::DOF }, $m::Scalar> for $name {
            #[inline]
            fn joint_names(&self) -> [&str; $m::DOF] {
                $m::JOINT_NAMES
            }
            #[inline]
            fn q_min(&self) -> $crate::JointVector<{ $m::DOF }, $m::Scalar> {
                $crate::JointVector::from($m::Q_MIN)
            }
            #[inline]
            fn q_max(&self) -> $crate::JointVector<{ $m::DOF }, $m::Scalar> {
                $crate::JointVector::from($m::Q_MAX)
            }
            #[inline]
            fn fk(&self, q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>) -> $crate::RigidTransform<$m::Scalar> {
                $crate::__symdyn_if_skipped!(fk $skips {
                    $crate::__symdyn_require!($skips fk_jacobian;
                        "impl_generated_robot!: fk and fk_jacobian are both skipped; Kinematics needs one of them";
                        { $crate::RigidTransform::from_homogeneous(&$m::fk_jacobian(&q.data.0[0]).0) })
                } {
                    $crate::RigidTransform::from_homogeneous(&$m::fk(&q.data.0[0]))
                })
            }
            #[inline]
            fn jacobian(&self, q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>) -> $crate::Jacobian<{ $m::DOF }, $m::Scalar> {
                let j = $crate::__symdyn_if_skipped!(jacobian $skips {
                    $crate::__symdyn_require!($skips fk_jacobian;
                        "impl_generated_robot!: jacobian and fk_jacobian are both skipped; Kinematics needs one of them";
                        { $m::fk_jacobian(&q.data.0[0]).1 })
                } {
                    $m::jacobian(&q.data.0[0])
                });
                $crate::Jacobian::from_fn(|r, c| j[r][c])
            }
            #[inline]
            fn fk_jacobian(
                &self,
                q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
            ) -> ($crate::RigidTransform<$m::Scalar>, $crate::Jacobian<{ $m::DOF }, $m::Scalar>) {
                $crate::__symdyn_if_skipped!(fk_jacobian $skips {
                    (
                        <Self as $crate::Kinematics<{ $m::DOF }, $m::Scalar>>::fk(self, q),
                        <Self as $crate::Kinematics<{ $m::DOF }, $m::Scalar>>::jacobian(self, q),
                    )
                } {
                    let (t, j) = $m::fk_jacobian(&q.data.0[0]);
                    (
                        $crate::RigidTransform::from_homogeneous(&t),
                        $crate::Jacobian::from_fn(|r, c| j[r][c]),
                    )
                })
            }
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __symdyn_dynamics {
    ($name:ident, $m:ident, $skips:tt) => {
        impl $crate::Dynamics<{ $m::DOF }, $m::Scalar> for $name {
            #[inline]
            fn mass_matrix(&self, q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>) -> $crate::JointMatrix<{ $m::DOF }, $m::Scalar> {
                $crate::__symdyn_if_skipped!(mass_matrix $skips {
                    $crate::__symdyn_require!($skips inverse_dynamics;
                        "impl_generated_robot!: mass_matrix and inverse_dynamics are both skipped; Dynamics needs one of them";
                        { $crate::adapter::mass_matrix_from_inverse_dynamics(&q.data.0[0], $m::inverse_dynamics) })
                } {
                    let m = $m::mass_matrix(&q.data.0[0]);
                    $crate::JointMatrix::from_fn(|r, c| m[r][c])
                })
            }
            #[inline]
            fn gravity(&self, q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>) -> $crate::JointVector<{ $m::DOF }, $m::Scalar> {
                $crate::__symdyn_if_skipped!(gravity $skips {
                    $crate::__symdyn_require!($skips inverse_dynamics;
                        "impl_generated_robot!: gravity and inverse_dynamics are both skipped; Dynamics needs one of them";
                        {
                            let zero = [0.0; $m::DOF];
                            $crate::JointVector::from($m::inverse_dynamics(&q.data.0[0], &zero, &zero))
                        })
                } {
                    $crate::JointVector::from($m::gravity(&q.data.0[0]))
                })
            }
            #[inline]
            fn coriolis_matrix(
                &self,
                q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                qd: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
            ) -> $crate::JointMatrix<{ $m::DOF }, $m::Scalar> {
                $crate::__symdyn_if_skipped!(coriolis_matrix $skips {
                    $crate::__symdyn_require!($skips inverse_dynamics;
                        "impl_generated_robot!: coriolis_matrix and inverse_dynamics are both skipped; Dynamics needs one of them";
                        {
                            $crate::adapter::coriolis_matrix_from_inverse_dynamics(
                                &q.data.0[0],
                                &qd.data.0[0],
                                $m::inverse_dynamics,
                            )
                        })
                } {
                    let c = $m::coriolis_matrix(&q.data.0[0], &qd.data.0[0]);
                    $crate::JointMatrix::from_fn(|r, k| c[r][k])
                })
            }
            #[inline]
            fn inverse_dynamics(
                &self,
                q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                qd: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                qdd: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
            ) -> $crate::JointVector<{ $m::DOF }, $m::Scalar> {
                $crate::__symdyn_if_skipped!(inverse_dynamics $skips {
                    $crate::__symdyn_require!($skips mass_matrix coriolis_matrix gravity;
                        "impl_generated_robot!: inverse_dynamics is skipped, and so is one of mass_matrix, coriolis_matrix, gravity, which deriving it needs";
                        {
                            let (qa, va) = (&q.data.0[0], &qd.data.0[0]);
                            let m = $m::mass_matrix(qa);
                            let c = $m::coriolis_matrix(qa, va);
                            let g = $m::gravity(qa);
                            $crate::JointVector::from_fn(|i, _| {
                                let mut t = g[i];
                                for j in 0..$m::DOF {
                                    t += m[i][j] * qdd[j] + c[i][j] * qd[j];
                                }
                                t
                            })
                        })
                } {
                    $crate::JointVector::from($m::inverse_dynamics(&q.data.0[0], &qd.data.0[0], &qdd.data.0[0]))
                })
            }
            #[inline]
            fn forward_dynamics(
                &self,
                q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                qd: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                tau: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
            ) -> $crate::JointVector<{ $m::DOF }, $m::Scalar> {
                $crate::__symdyn_if_skipped!(forward_dynamics $skips {
                    let m = <Self as $crate::Dynamics<{ $m::DOF }, $m::Scalar>>::mass_matrix(self, q);
                    let bias = <Self as $crate::Dynamics<{ $m::DOF }, $m::Scalar>>::inverse_dynamics(
                        self,
                        q,
                        qd,
                        &$crate::JointVector::zeros(),
                    );
                    $crate::adapter::solve_mass_matrix(&m, &(tau - bias))
                } {
                    $crate::JointVector::from($m::forward_dynamics(&q.data.0[0], &qd.data.0[0], &tau.data.0[0]))
                })
            }
            #[inline]
            fn kinetic_energy(
                &self,
                q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
                qd: &$crate::JointVector<{ $m::DOF }, $m::Scalar>,
            ) -> $m::Scalar {
                $crate::__symdyn_if_skipped!(kinetic_energy $skips {
                    let m = <Self as $crate::Dynamics<{ $m::DOF }, $m::Scalar>>::mass_matrix(self, q);
                    0.5 * qd.dot(&(m * qd))
                } {
                    $m::kinetic_energy(&q.data.0[0], &qd.data.0[0])
                })
            }
            #[inline]
            fn potential_energy(&self, q: &$crate::JointVector<{ $m::DOF }, $m::Scalar>) -> $m::Scalar {
                $crate::__symdyn_if_skipped!(potential_energy $skips {
                    compile_error!("impl_generated_robot!: potential_energy is skipped; Dynamics needs it and it cannot be derived from the other functions: keep it, or use the `kinematics_only` form")
                } {
                    $m::potential_energy(&q.data.0[0])
                })
            }
        }
    };
}
