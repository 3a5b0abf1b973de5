// The `sincos` that a generated module carries with `fast_trig` on, as it
// is emitted: this file is the module's text (`crate::sincos::SOURCE`) and,
// included at the crate's root, the generator's own copy that its tests
// check. Plain comments only: they are not emitted, doc comments are.

/// `(sin x, cos x)`, branch-free, within 2 ulp of the correctly rounded values
/// for |x| < 1.6e6 (NaN for non-finite x). Kernels from fdlibm (Sun Microsystems, 1993).
#[allow(clippy::all, clippy::pedantic, clippy::nursery)]
#[inline(always)]
fn sincos(x: f64) -> (f64, f64) {
    let (kr, s, c) = sincos_kernel(x);
    let q = ((kr - 6755399441055744.0) as i64 & 3) as usize;
    ([s, c, -s, -c][q], [c, -s, -c, s][q])
}

/// What [`sincos`] and the lane-wise `sincos` of batched modules share (so
/// that the lanes are bit-identical to it): `k_r = x·2/π + 1.5·2⁵²`, whose
/// low mantissa bits are the quadrant `k mod 4` (`k = k_r − 1.5·2⁵²`, exact
/// for |k| < 2⁵¹), and the sine and cosine kernels at the reduced argument.
#[allow(clippy::all, clippy::pedantic, clippy::nursery)]
#[inline(always)]
fn sincos_kernel(x: f64) -> (f64, f64, f64) {
    const TWO_OVER_PI: f64 = 6.36619772367581382433e-01;
    const PIO2_1: f64 = 1.57079632673412561417e+00;
    const PIO2_1T: f64 = 6.07710050650619224932e-11;
    const ROUND: f64 = 6755399441055744.0;
    let kr = x * TWO_OVER_PI + ROUND;
    let k = kr - ROUND;
    let y = (x - k * PIO2_1) - k * PIO2_1T;
    let z = y * y;
    let s = y + y
        * z
        * (-1.66666666666666324348e-01
            + z * (8.33333333332248946124e-03
                + z * (-1.98412698298579493134e-04
                    + z * (2.75573137070700676789e-06
                        + z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w
        + (((1.0 - w) - hz)
            + z * z
                * (4.16666666666666019037e-02
                    + z * (-1.38888888888741095749e-03
                        + z * (2.48015872894767294178e-05
                            + z * (-2.75573143513906633035e-07
                                + z * (2.08757232129817482790e-09
                                    + z * -1.13596475577881948265e-11))))));
    (kr, s, c)
}

/// [`sincos`] kept out of line, for the functions large enough to be split
/// and those that take more than 8 angles: inlined once per joint there, its
/// body (≈ 0.5 KB) took a fifth of the humanoid's inverse dynamics, which
/// then no longer fitted the L1 instruction cache and ran at half speed; a
/// call costs a few cycles.
#[allow(clippy::all, clippy::pedantic, clippy::nursery, dead_code)]
#[inline(never)]
fn sincos_outlined(x: f64) -> (f64, f64) {
    sincos(x)
}
