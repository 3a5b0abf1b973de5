//! The branch-free `sincos` that generated modules carry (privately) when
//! `fast_trig` is on; compiled here too so that it is tested.
//!
//! Cody-Waite reduction by π/2 (rounding with the 1.5·2⁵² trick, since `core`
//! has no `round`), fdlibm's minimax kernels on [−π/4, π/4], and the quadrant
//! picked by indexing rather than branching. `k·PIO2_1` is exact for
//! |k| < 2²⁰ (PIO2_1 has 33 significant bits), so the reduction is exact to
//! rounding for |x| < 1.6e6 rad — far beyond any joint angle.

/// The text of the `sincos`, `sincos_kernel` and `sincos_outlined` that a
/// module carries (private to it), emitted as it stands. The same text is
/// compiled into this crate, crate-private at its root, for the tests here
/// and the batch template (`crate::lanes`).
pub const SOURCE: &str = include_str!("sincos_kernel.rs");

/// The single-precision `sincos` of `f32` modules ([`ScalarType::F32`](crate::float::ScalarType::F32)):
/// Cody-Waite reduction by π/2 in three parts, Cephes' minimax kernels, all
/// in `f32`. Within 2 ulp, and within 2·2⁻²⁴ absolute, for |x| ≤ 8192 rad.
pub const SOURCE_F32: &str = include_str!("sincos_kernel_f32.rs");

/// The `f32` module's text compiled here, for its tests and the f32
/// evaluation of the expression graph ([`crate::tape`]).
pub(crate) mod single {
    include!("sincos_kernel_f32.rs");

    /// The emitted `sincos`, for the crate.
    pub(crate) fn sin_cos(x: f32) -> (f32, f32) {
        sincos(x)
    }
}

/// The largest error of [`SOURCE_F32`]'s `sincos` for |x| ≤ 8192, in units
/// of `2⁻²⁴` (the unit roundoff of `f32`) absolute, as the test
/// `single_precision_within_its_stated_bound` checks: the error analysis of
/// `f32` modules ([`crate::tape::Tape::error_bound`]) takes each sine and
/// cosine as exact within this. (The sweep's worst is 1.54.)
pub const SINCOS_F32_ERROR_UNITS: f64 = 2.0;

/// The same for [`SOURCE`]'s `sincos`, in units of `2⁻⁵³`: within 2 ulp or
/// 1.2e-16 (test `matches_std_within_two_ulps_or_1e16_absolute`), so within
/// 4 units of `2⁻⁵³` for values of magnitude up to 1.
pub const SINCOS_F64_ERROR_UNITS: f64 = 4.0;

#[cfg(test)]
mod tests {
    use crate::sincos;

    /// Distance in units of the last place of the reference value.
    fn ulps(got: f64, want: f64) -> f64 {
        let spacing = f64::from_bits(want.abs().to_bits() + 1) - want.abs();
        (got - want).abs() / spacing.max(f64::EPSILON * 1e-3)
    }

    #[test]
    fn matches_std_within_two_ulps_or_1e16_absolute() {
        // A deterministic sweep plus joint-like values and quadrant boundaries.
        let mut xs: Vec<f64> = (-200_000..=200_000).map(|i| i as f64 * 1.0e-4).collect();
        xs.extend((-1000..=1000).map(|k| k as f64 * std::f64::consts::FRAC_PI_2));
        xs.extend([1e-300, -1e-300, 1e-9, 1e5 + 0.3, -1.5e6, 0.0, -0.0]);
        for x in xs {
            let (s, c) = sincos(x);
            let (ws, wc) = x.sin_cos();
            // Absolute error is what a pose needs; ulps near zeros of sin/cos are
            // meaningless, so accept either bound.
            for (got, want) in [(s, ws), (c, wc)] {
                assert!(
                    (got - want).abs() <= 1.2e-16 || ulps(got, want) <= 2.0,
                    "x = {x:e}: {got:e} vs {want:e}"
                );
            }
        }
    }

    /// Sweeps |x| ≤ 8192 against the f64 sine and cosine of the same (f32) x.
    #[test]
    fn single_precision_within_its_stated_bound() {
        let mut xs: Vec<f32> = (-400_000..=400_000).map(|i| i as f32 * 2.5e-5).collect();
        xs.extend((-5215..=5215).map(|k| (k as f64 * std::f64::consts::FRAC_PI_2) as f32));
        xs.extend((-8192..=8192).map(|k| k as f32 + 0.37));
        xs.extend([1e-30, -1e-30, 1e-9, 8191.9, -8191.9, 0.0, -0.0]);
        let mut worst_units = 0.0f64;
        let mut worst_ulps_away_from_zero = 0.0f64;
        for x in xs {
            let (s, c) = super::single::sin_cos(x);
            let (ws, wc) = (x as f64).sin_cos();
            for (got, want) in [(s, ws), (c, wc)] {
                let err = (got as f64 - want).abs();
                worst_units = worst_units.max(err / 2f64.powi(-24));
                if want.abs() > 0.5 {
                    // Where the value is not small, the error in its own ulps.
                    let ulp = f32::EPSILON as f64 * 2f64.powi(want.abs().log2().floor() as i32);
                    worst_ulps_away_from_zero = worst_ulps_away_from_zero.max(err / ulp);
                }
            }
        }
        assert!(
            worst_units <= super::SINCOS_F32_ERROR_UNITS,
            "worst absolute error {worst_units} × 2⁻²⁴"
        );
        assert!(
            worst_ulps_away_from_zero <= 2.0,
            "{worst_ulps_away_from_zero} ulp"
        );
    }

    #[test]
    fn single_precision_non_finite_input_gives_nan() {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let (s, c) = super::single::sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }

    #[test]
    fn the_emitted_text_is_three_private_functions() {
        for source in [super::SOURCE, super::SOURCE_F32] {
            the_text_is_three_private_functions(source);
        }
    }

    fn the_text_is_three_private_functions(source: &str) {
        let file: syn::File = syn::parse_str(source).expect("valid Rust");
        let names: Vec<String> = file
            .items
            .iter()
            .map(|item| match item {
                syn::Item::Fn(f) => {
                    assert!(matches!(f.vis, syn::Visibility::Inherited), "private");
                    f.sig.ident.to_string()
                }
                _ => panic!("only functions"),
            })
            .collect();
        assert_eq!(names, ["sincos", "sincos_kernel", "sincos_outlined"]);
    }

    #[test]
    fn non_finite_input_gives_nan_not_a_panic() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sincos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }
}
