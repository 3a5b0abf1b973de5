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
//! to world axes gives `A_G`. So `A_G` costs a few products on top of `M`,
//! and every entry but the rotation is a function of the joints' trig only.

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::sym::SymOps;

/// `A_G(q)`, row-major `6 × nv`, from `m` = [`crate::crba::mass_matrix`] of a
/// floating-base model (joint 0 the free-flyer).
///
/// # Panics
/// If joint 0 is not a free-flyer.
pub fn centroidal_momentum_matrix(sm: &mut SymModel, m: &[Vec<Id>]) -> Vec<Id> {
    assert!(
        sm.model.is_floating(),
        "the centroidal momentum matrix is generated for a floating base"
    );
    let nv = sm.model.nv();
    let rot = sm.pose[0].r;
    let g = &mut sm.g;
    // Total mass and first moment h = m c (base frame) from the base block.
    let one = g.one();
    let inv_mass = g.div(one, m[0][0]);
    let h = [m[1][5], m[2][3], m[0][4]];
    let c = g.vscale(inv_mass, &h);
    let mut out = vec![g.zero(); 6 * nv];
    for col in 0..nv {
        let f = [m[0][col], m[1][col], m[2][col]];
        let n = [m[3][col], m[4][col], m[5][col]];
        let cxf = g.cross(&c, &f);
        let n_g = g.vsub(&n, &cxf);
        let lin = g.mv(&rot, &f);
        let ang = g.mv(&rot, &n_g);
        for r in 0..3 {
            out[r * nv + col] = lin[r];
            out[(3 + r) * nv + col] = ang[r];
        }
    }
    out
}
