// The `sincos` that an `f32` module carries with `fast_trig` on, as it is
// emitted: this file is the module's text (`crate::sincos::SOURCE_F32`) and,
// included in `crate::sincos`, the generator's own copy that its tests check.
// Every operation is an `f32` one. Plain comments only: they are not emitted,
// doc comments are.

/// `(sin x, cos x)` in single precision, branch-free, within 2 ulp of the
/// correctly rounded values for |x| < 8192 (NaN for non-finite x). Reduction
/// and kernels after Cephes' `sinf`/`cosf` (Stephen L. Moshier, 1985), in
/// `f32` throughout.
#[allow(clippy::all, clippy::pedantic, clippy::nursery)]
#[inline(always)]
fn sincos(x: f32) -> (f32, f32) {
    let (kr, s, c) = sincos_kernel(x);
    let q = ((kr - 12582912.0) as i32 & 3) as usize;
    ([s, c, -s, -c][q], [c, -s, -c, s][q])
}

/// What [`sincos`] and the lane-wise `sincos` of batched modules share (so
/// that the lanes are bit-identical to it): `k_r = x·2/π + 1.5·2²³`, whose
/// low mantissa bits are the quadrant `k mod 4` (`k = k_r − 1.5·2²³`, exact
/// for |k| < 2²²), and the sine and cosine kernels at the reduced argument.
/// π/2 is split in three parts of few significant bits, so that `k` times
/// each of the first two is exact for |k| < 2¹³.
#[allow(clippy::all, clippy::pedantic, clippy::nursery)]
#[inline(always)]
fn sincos_kernel(x: f32) -> (f32, f32, f32) {
    const TWO_OVER_PI: f32 = 0.636619772;
    const PIO2_1: f32 = 1.5703125;
    const PIO2_2: f32 = 4.837512969970703125e-4;
    const PIO2_3: f32 = 7.54978995489188216e-8;
    const ROUND: f32 = 12582912.0;
    let kr = x * TWO_OVER_PI + ROUND;
    let k = kr - ROUND;
    let y = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = y * y;
    let s = y + y * z * (-1.6666654611e-1 + z * (8.3321608736e-3 + z * -1.9515295891e-4));
    let c = (1.0 - 0.5 * z)
        + z * z * (4.166664568298827e-2 + z * (-1.388731625493765e-3 + z * 2.443315711809948e-5));
    (kr, s, c)
}

/// [`sincos`] kept out of line, for the functions large enough to be split
/// and those that take more than 8 angles, as in double-precision modules.
#[allow(clippy::all, clippy::pedantic, clippy::nursery, dead_code)]
#[inline(never)]
fn sincos_outlined(x: f32) -> (f32, f32) {
    sincos(x)
}
