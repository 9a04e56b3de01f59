//! Numbers for cells: the most precise form of a value that fits a width, fixed or exponent,
//! never cut. Where no form fits, the caller drops the cell's column.

/// Significant digits a cell shows at most.
pub const DIGITS: usize = 4;

/// The value in at most `width` characters with at most `DIGITS` significant digits.
pub fn fit(x: f64, width: usize) -> Option<String> {
    fit_digits(x, width, DIGITS)
}

/// The most precise form of `x` within `width` characters and `digits` significant digits:
/// fixed (trailing zeros dropped) or exponent (`6.3e-2`). None when no form keeps at least
/// one significant digit, so that a small value never reads as zero.
pub fn fit_digits(x: f64, width: usize, digits: usize) -> Option<String> {
    if !x.is_finite() {
        let word = if x.is_nan() {
            "nan"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        };
        return (word.len() <= width).then(|| word.to_string());
    }
    if x == 0.0 {
        return (width >= 1).then(|| "0".to_string());
    }
    let digits = digits.max(1);
    let magnitude = x.abs().log10().floor() as i32;
    // (resolution, prefer, text): the finest last digit wins, then the preferred form, then
    // the shorter text.
    let mut best: Option<(f64, bool, String)> = None;
    let mut offer = |text: String, fixed: bool| {
        let Some(res) = resolution(&text) else { return };
        if significant(&text) == 0 || text.chars().count() > width {
            return;
        }
        // Fixed reads better in the usual range; exponent for the very large and small.
        let prefer = fixed == (1e-3..1e6).contains(&x.abs());
        let better = match &best {
            None => true,
            Some((r, p, t)) => {
                let finer = res < r * (1.0 - 1e-9);
                let same = !finer && res <= r * (1.0 + 1e-9);
                finer || (same && (prefer, std::cmp::Reverse(text.len())) > (*p, std::cmp::Reverse(t.len())))
            }
        };
        if better {
            best = Some((res, prefer, text));
        }
    };
    let max_decimals = (digits as i32 - 1 - magnitude).clamp(0, 30) as usize;
    for decimals in 0..=max_decimals {
        offer(trim_fraction(format!("{x:.decimals$}")), true);
    }
    for mantissa in 0..digits {
        offer(exponent(x, mantissa), false);
    }
    best.map(|(_, _, text)| text)
}

/// Rust's exponent form with the mantissa's trailing zeros dropped: `6.3e-2`, `-2e-13`.
fn exponent(x: f64, mantissa_decimals: usize) -> String {
    let text = format!("{x:.mantissa_decimals$e}");
    match text.split_once('e') {
        Some((m, e)) => format!("{}e{e}", trim_fraction(m.to_string())),
        None => text,
    }
}

fn trim_fraction(text: String) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Significant digits of a printed number: its mantissa's digits less leading zeros (and the
/// trailing zeros of an integer, which say nothing).
pub fn significant(text: &str) -> usize {
    let mantissa = text.split(['e', 'E']).next().unwrap_or("");
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let digits = digits.trim_start_matches('0');
    if mantissa.contains('.') {
        digits.len()
    } else {
        digits.trim_end_matches('0').len().max(usize::from(!digits.is_empty()))
    }
}

/// The half-width of the last printed digit of `text` (a number as `fit` prints it): the
/// printed value equals the true one to within this.
pub fn resolution(text: &str) -> Option<f64> {
    let (mantissa, exp) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().ok()?),
        None => (text, 0),
    };
    mantissa.parse::<f64>().ok()?;
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    Some(0.5 * 10f64.powi(exp - decimals))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The printed text equals the value to its printed precision.
    fn true_to(x: f64, text: &str) -> bool {
        let p: f64 = text.parse().unwrap();
        (p - x).abs() <= resolution(text).unwrap() * (1.0 + 1e-9)
    }

    #[test]
    fn the_most_precise_form_that_fits() {
        assert_eq!(fit(-2.0e-13, 7).as_deref(), Some("-2e-13"));
        assert_eq!(fit(-2.2e-13, 8).as_deref(), Some("-2.2e-13"));
        assert_eq!(fit(0.063, 6).as_deref(), Some("0.063"));
        assert_eq!(fit(0.0632441, 7).as_deref(), Some("0.06324"));
        assert_eq!(fit(0.0632441, 5).as_deref(), Some("0.063"));
        assert_eq!(fit(0.0632441, 4).as_deref(), Some("0.06"));
        assert_eq!(fit(0.0632441, 3).as_deref(), Some("0.1"));
        assert_eq!(fit(1234.5, 6).as_deref(), Some("1234"));
        assert_eq!(fit(1e-10, 6).as_deref(), Some("1e-10"));
        assert_eq!(fit(150000.0, 4).as_deref(), Some("2e5"));
        assert_eq!(fit(150000.0, 2).as_deref(), None);
        assert_eq!(fit(150000.0, 6).as_deref(), Some("150000"));
        assert_eq!(fit(0.0, 1).as_deref(), Some("0"));
        assert_eq!(fit(f64::NAN, 2), None);
    }

    #[test]
    fn every_fit_is_true_to_its_precision() {
        for &x in &[-2.0e-13, 6.3e-2, 0.0632441, -0.9998, 9.99996, 123456.7, 1.5e-300, -7.25e12, 0.5, 1.0] {
            for width in 1..12 {
                if let Some(text) = fit(x, width) {
                    assert!(text.chars().count() <= width, "{x} at {width}: {text}");
                    assert!(true_to(x, &text), "{x} at {width}: {text}");
                }
            }
        }
    }
}
