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

    #[test]
    fn the_emitted_text_is_three_private_functions() {
        let file: syn::File = syn::parse_str(super::SOURCE).expect("valid Rust");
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
