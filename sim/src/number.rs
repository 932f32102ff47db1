//! Numbers as people read them: significant digits, never hundreds of
//! digits, and one convention for values that do not exist.

/// `value` with `digits` significant digits (at least 1), its trailing zeros
/// dropped: fixed notation from 10⁻⁴ to 10⁶, scientific outside, so that no
/// value prints as hundreds of digits and a small one keeps its digits
/// (0.0612, not 0.06). Not-finite values print as Rust prints them.
#[must_use]
pub fn significant(value: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let trim = |text: &str| -> String {
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text.to_string()
        }
    };
    // The exponent after rounding to `digits` (9.99995 rounds to 10.00).
    let scientific = format!("{value:.*e}", digits - 1);
    let Some((mantissa, power)) = scientific.split_once('e') else {
        return scientific;
    };
    let exponent: i64 = power.parse().unwrap_or(0);
    if (-4..6).contains(&exponent) {
        let decimals = usize::try_from(digits as i64 - 1 - exponent).unwrap_or(0);
        trim(&format!("{value:.decimals$}"))
    } else {
        format!("{}e{power}", trim(mantissa))
    }
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn significant_digits_keep_small_values_and_never_print_hundreds_of_digits() {
        assert_eq!(significant(0.061_234_5, 3), "0.0612");
        assert_eq!(significant(2.17, 3), "2.17");
        assert_eq!(significant(249.847_963, 6), "249.848");
        assert_eq!(significant(1e300, 3), "1e300");
        assert_eq!(significant(-3.47e-18, 3), "-3.47e-18");
        assert_eq!(significant(0.0, 3), "0");
        assert_eq!(significant(1.5e-3, 2), "0.0015");
        assert_eq!(significant(9.999_96, 4), "10");
        assert_eq!(significant(0.045, 4), "0.045");
        assert!(significant(1e-300, 6).len() < 10);
    }
}
