//! Rigid transforms between frames of the model.

use nalgebra::{Matrix3, RealField, Vector3};

/// A rigid transform: `p_parent = rotation * p_child + translation`.
///
/// Stored as a rotation matrix rather than a quaternion so that constant
/// origins written as `rpy="0 0 1.5707963267948966"` keep their exact zeros and
/// ones (see [`RigidTransform::from_rpy_xyz`]): the generator folds them away.
///
/// The scalar `T` is `f64` unless named: the model, the generator and the
/// spatial algebra work in `f64`; `RigidTransform<f32>` is the pose a robot
/// emitted in single precision returns (for controllers on an FPU without
/// double precision). [`cast`](Self::cast) converts between the two.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidTransform<T = f64> {
    /// Orientation of the child frame, columns are its axes in parent coordinates.
    pub rotation: Matrix3<T>,
    /// Origin of the child frame in parent coordinates.
    pub translation: Vector3<T>,
}

impl<T: RealField + Copy> Default for RigidTransform<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: RealField + Copy> RigidTransform<T> {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// The same transform in another scalar type, each entry converted
    /// through `f64` (rounded to nearest from `f64` to `f32`, exact the other
    /// way).
    pub fn cast<U: RealField + Copy>(&self) -> RigidTransform<U> {
        let c = |x: T| nalgebra::convert::<f64, U>(nalgebra::convert_unchecked::<T, f64>(x));
        RigidTransform {
            rotation: self.rotation.map(c),
            translation: self.translation.map(c),
        }
    }

    /// `self * other`.
    pub fn compose(&self, other: &RigidTransform<T>) -> RigidTransform<T> {
        RigidTransform {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> RigidTransform<T> {
        let rt = self.rotation.transpose();
        RigidTransform {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point given in child coordinates to parent coordinates.
    pub fn transform_point(&self, p: &Vector3<T>) -> Vector3<T> {
        self.rotation * p + self.translation
    }

    /// The 4×4 homogeneous matrix, row-major.
    pub fn to_homogeneous(&self) -> [[T; 4]; 4] {
        let r = &self.rotation;
        let t = &self.translation;
        let (o, l) = (T::zero(), T::one());
        [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)], t[0]],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)], t[1]],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)], t[2]],
            [o, o, o, l],
        ]
    }

    /// From a 4×4 homogeneous matrix, row-major (the bottom row is ignored).
    pub fn from_homogeneous(m: &[[T; 4]; 4]) -> Self {
        Self {
            rotation: Matrix3::new(
                m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
            ),
            translation: Vector3::new(m[0][3], m[1][3], m[2][3]),
        }
    }
}

/// The model's constructors, in `f64` (the URDF's precision).
impl RigidTransform {
    /// URDF `<origin xyz rpy>`: `R = Rz(yaw) * Ry(pitch) * Rx(roll)`.
    ///
    /// Entries within a few ulps of 0 or ±1 are snapped to exactly that value,
    /// so that `cos(π/2) = 6e-17` becomes 0. The change is below 1e-15, far
    /// under every tolerance, and both the generator and the generic
    /// algorithms see the same snapped model. (Feature `std`: it needs the
    /// platform's `sin_cos`.)
    #[cfg(feature = "std")]
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Self {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        let r = Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        );
        Self {
            rotation: r.map(snap_unit),
            translation: Vector3::from(xyz),
        }
    }
}

#[cfg(feature = "std")]
/// Snaps values within 4 ulps of -1, 0 or 1 to exactly that value.
fn snap_unit(x: f64) -> f64 {
    const TOL: f64 = 4.0 * f64::EPSILON;
    for target in [-1.0, 0.0, 1.0] {
        if (x - target).abs() <= TOL {
            return target;
        }
    }
    x
}
