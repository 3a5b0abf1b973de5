//! The centroidal momentum matrix of a floating base (Orin & Goswami):
//! `h_G = A_G v`, `h_G = [linear momentum; angular momentum about the centre
//! of mass]` in world axes (Pinocchio's `ccrba` layout, linear first).
//!
//! The base rows of the mass matrix are already the robot's total momentum
//! in the base frame per unit velocity, `M[0..6, :] = U₁ M` (Wensing & Orin):
//! the force rows `F` are the linear momentum, the moment rows `N` the
//! angular momentum about the base origin. Moving the point to the CoM,
//! `N − c × F` with `c = h/m` the CoM in the base frame (`h` read off the
//! base block, which is `−[h]×` in its linear-angular corner), and rotating
//! to world axes gives `A_G`: a few products on top of `M`.

use crate::algebra::{Transform, cross, mv, vscale, vsub};
use crate::scalar::Scalar;

/// `A_G(q)` into `out` (row-major `6 × nv`) from the mass matrix `m`
/// (row-major `nv × nv`, [`crate::crba::crba`]) of a model whose joint 0 is
/// the free-flyer, and the base's world pose `base`.
pub fn centroidal_momentum_matrix<S: Scalar>(
    base: &Transform<S>,
    m: &[S],
    nv: usize,
    out: &mut [S],
) {
    let at = |r: usize, c: usize| m[r * nv + c];
    // Total mass and first moment h = m c (base frame) from the base block.
    let inv_mass = S::one() / at(0, 0);
    let h = [at(1, 5), at(2, 3), at(0, 4)];
    let c = vscale(inv_mass, &h);
    for col in 0..nv {
        let f = [at(0, col), at(1, col), at(2, col)];
        let n = [at(3, col), at(4, col), at(5, col)];
        let cxf = cross(&c, &f);
        let n_g = vsub(&n, &cxf);
        let lin = mv(&base.r, &f);
        let ang = mv(&base.r, &n_g);
        for r in 0..3 {
            out[r * nv + col] = lin[r];
            out[(3 + r) * nv + col] = ang[r];
        }
    }
}
