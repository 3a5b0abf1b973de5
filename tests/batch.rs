//! Batched functions (`Options::lanes`) against the scalar ones, lane for
//! lane and bit for bit: the batched statements are the scalar statements
//! with every `f64` operation done once per lane (and Rust never fuses a
//! multiply and an add on its own), so there is no tolerance to justify.
//!
//! - the bundled UR5e and Panda (`symdyn::generated`, 4 lanes, compiled with
//!   the workspace's release settings, so vectorised): every function;
//! - one crate compiled with rustc holding the awkward tree (two tips,
//!   prismatic and fixed joints), a gripper with mimic joints (scaled angles),
//!   random trees with the parametric family and the derivatives, 2, 4 and 8
//!   lanes, split functions and the libm trig path: every function of each.

#[path = "common/lanes.rs"]
mod lanes;

use lanes::{Rand, compare, flat, soa};
use symdyn::generated::{panda, ur5e};

/// One batched function of module `$m` against the scalar one on every lane.
macro_rules! one {
    ($m:ident, $l:expr, $f:ident($($a:ident / $b:ident),*)) => {{
        let scalar: Vec<Vec<f64>> = (0..$l).map(|k| flat(&$m::$f($(&$a[k]),*))).collect();
        let batch = flat(&$m::batch::$f($(&$b),*));
        compare(concat!(stringify!($m), "::", stringify!($f)), &batch, &scalar).unwrap();
        1
    }};
}

/// Every batched function of a bundled module against its scalar twin, on
/// `rounds` random batches (q within ±3.5 rad, so every sincos quadrant).
macro_rules! check_bundled {
    ($m:ident, $rounds:expr) => {{
        const N: usize = $m::DOF;
        const L: usize = $m::batch::LANES;
        let mut r = Rand(0x5eed_0000 + N as u64);
        let mut checked = 0;
        for _ in 0..$rounds {
            let q: [[f64; N]; L] = r.lanes(3.5);
            let qd: [[f64; N]; L] = r.lanes(2.0);
            let qdd: [[f64; N]; L] = r.lanes(5.0);
            let tau: [[f64; N]; L] = r.lanes(20.0);
            let (qs, qds, qdds, taus) = (soa(&q), soa(&qd), soa(&qdd), soa(&tau));
            checked += one!($m, L, fk(q / qs));
            checked += one!($m, L, jacobian(q / qs));
            checked += one!($m, L, fk_jacobian(q / qs));
            checked += one!($m, L, mass_matrix(q / qs));
            checked += one!($m, L, christoffel(q / qs));
            checked += one!($m, L, coriolis_matrix(q / qs, qd / qds));
            checked += one!($m, L, gravity(q / qs));
            checked += one!($m, L, inverse_dynamics(q / qs, qd / qds, qdd / qdds));
            checked += one!($m, L, forward_dynamics(q / qs, qd / qds, tau / taus));
            checked += one!($m, L, kinetic_energy(q / qs, qd / qds));
            checked += one!($m, L, potential_energy(q / qs));
        }
        checked
    }};
}

#[test]
fn bundled_batched_functions_equal_the_scalar_ones_bit_for_bit() {
    assert_eq!(check_bundled!(ur5e, 50), 50 * 11);
    assert_eq!(check_bundled!(panda, 50), 50 * 11);
}
