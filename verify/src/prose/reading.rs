//! What a check reads off a printed sentence: its inline mathematics, the
//! assignments and symbols in it, its numbers and a table row's value and
//! unit. A check that reads its sentence through these follows the text: alter
//! the sentence and the check sees the altered claim.

/// The inline mathematics of `text`, the contents of each `$…$`.
pub fn math_segments(text: &str) -> Vec<&str> {
    text.split('$')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s.trim())
        .collect()
}

/// A state symbol of the paper's LaTeX as the reading names it.
pub fn symbol(latex: &str) -> Option<&'static str> {
    match latex.trim() {
        "\\alpha" => Some("alpha"),
        "\\dot{\\alpha}" => Some("alpha_dot"),
        "\\theta" => Some("theta"),
        "\\dot{\\theta}" => Some("theta_dot"),
        "v" => Some("v"),
        "\\dot{v}" => Some("v_dot"),
        _ => None,
    }
}

/// The state symbols a sentence sets, with their values: `x = n` for an
/// integer n, and a symbol named alone (`the angular speeds $\theta$ and
/// $\alpha$ have gone to zero`, `$\alpha$ is negligible`) at 0. Assignments
/// to anything but an integer are skipped.
pub fn assignments(text: &str) -> Vec<(&'static str, i64)> {
    let mut out = Vec::new();
    for segment in math_segments(text) {
        for part in segment.split(',') {
            let mut sides = part.split('=');
            let Some(name) = sides.next().and_then(symbol) else {
                continue;
            };
            match sides.next() {
                None => out.push((name, 0)),
                Some(value) => {
                    if let Ok(n) = value.trim().parse::<i64>() {
                        out.push((name, n));
                    }
                }
            }
        }
    }
    out
}

/// The first number (digits with at most one point) of `text` after the
/// first occurrence of `marker`.
pub fn number_after(text: &str, marker: &str) -> Option<f64> {
    let start = text.find(marker)? + marker.len();
    first_number(&text[start..])
}

/// The first number of `text`, digits with at most one decimal point.
pub fn first_number(text: &str) -> Option<f64> {
    let bytes = text.as_bytes();
    let begin = bytes.iter().position(u8::is_ascii_digit)?;
    let mut end = begin;
    let mut point = false;
    while end < bytes.len() && (bytes[end].is_ascii_digit() || (bytes[end] == b'.' && !point)) {
        point |= bytes[end] == b'.';
        end += 1;
    }
    text[begin..end].trim_end_matches('.').parse().ok()
}

/// A table row without its label: the text after the first `$…$` segment
/// when the row starts with one (or the table's title does), else after the
/// first word.
pub fn row_without_label(row: &str) -> &str {
    let row = row.trim();
    let Some(first_dollar) = row.find('$') else {
        return row.split_once(' ').map_or("", |(_, rest)| rest);
    };
    let after_first = &row[first_dollar + 1..];
    match after_first.find('$') {
        Some(close) if first_dollar == 0 || row.starts_with("TABLE") => &after_first[close + 1..],
        _ => row.split_once(' ').map_or("", |(_, rest)| rest),
    }
}

/// A table row's value: the first number after its label.
pub fn row_value(row: &str) -> Option<f64> {
    first_number(row_without_label(row))
}

/// A row's unit: its last word.
pub fn row_unit(row: &str) -> &str {
    row.split_whitespace().last().unwrap_or("")
}

/// A unit as powers of seconds and radians (`s/rad` is (1, −1), `rad/s`
/// (−1, 1), `N/(rad/s)` (1, −1) with the newton ignored): `None` for a unit
/// it cannot read.
pub fn seconds_and_radians(unit: &str) -> Option<(i32, i32)> {
    let unit = unit.trim();
    let (numerator, denominator) = match unit.split_once('/') {
        Some((n, d)) => (n, d.trim_start_matches('(').trim_end_matches(')')),
        None => (unit, ""),
    };
    let powers = |part: &str, sign: i32| -> Option<(i32, i32)> {
        let mut out = (0, 0);
        for factor in part.split('/').filter(|f| !f.is_empty()) {
            match factor {
                "s" => out.0 += sign,
                "rad" => out.1 += sign,
                "N" | "m" | "1" => {}
                _ => return None,
            }
        }
        Some(out)
    };
    // In a denominator written `(a/b)`, b is back in the numerator.
    let (d_first, d_rest) = match denominator.split_once('/') {
        Some((a, b)) => (a, b),
        None => (denominator, ""),
    };
    let n = powers(numerator, 1)?;
    let d = powers(d_first, -1)?;
    let back = powers(d_rest, 1)?;
    Some((n.0 + d.0 + back.0, n.1 + d.1 + back.1))
}

/// The powers of seconds and radians of a state symbol: α in rad, α̇ in rad/s.
pub fn symbol_dimensions(symbol: &str) -> Option<(i32, i32)> {
    match symbol {
        "alpha" | "theta" => Some((0, 1)),
        "alpha_dot" | "theta_dot" => Some((-1, 1)),
        _ => None,
    }
}

/// The symbol inside the first `|…|` of the first math segment that has one.
pub fn inside_bars(text: &str) -> Option<&'static str> {
    math_segments(text).into_iter().find_map(|segment| {
        let open = segment.find('|')?;
        let close = segment[open + 1..].find('|')? + open + 1;
        symbol(&segment[open + 1..close])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_read_values_and_symbols_named_alone() {
        assert_eq!(
            assignments("in the steady state $\\alpha = 0, \\dot{\\theta} = 0$ and"),
            vec![("alpha", 0), ("theta_dot", 0)]
        );
        assert_eq!(
            assignments("the angular speeds $\\theta$ and $\\alpha$ have gone to zero"),
            vec![("theta", 0), ("alpha", 0)]
        );
        assert_eq!(assignments("$v = v_{ss}$ = $f_{ss}$"), vec![]);
    }

    #[test]
    fn numbers_and_table_rows_are_read_after_their_labels() {
        assert_eq!(number_after("in about 15 s.", "about"), Some(15.0));
        assert_eq!(
            number_after("restricted to $\\pm 5^{\\circ}$ .", "\\pm"),
            Some(5.0)
        );
        assert_eq!(
            row_value("TABLE I SIMULATION PARAMETERS $M_h$ 35.00 $\\overline{\\text{Kg}}$"),
            Some(35.0)
        );
        assert_eq!(row_value("R. 0.25 m"), Some(0.25));
        assert_eq!(row_value("$\\alpha(t_0)$ 0 rad"), Some(0.0));
        assert_eq!(row_value("$\\theta(t_0)$ $0.1\\,$ rad/s"), Some(0.1));
        assert_eq!(row_value("$(t_0)$ 2.5 m"), Some(2.5));
        assert_eq!(row_unit("$\\hat{k}$ 100 s/rad"), "s/rad");
    }

    #[test]
    fn units_are_powers_of_seconds_and_radians() {
        assert_eq!(seconds_and_radians("s/rad"), Some((1, -1)));
        assert_eq!(seconds_and_radians("rad/s"), Some((-1, 1)));
        assert_eq!(seconds_and_radians("N/(rad/s)"), Some((1, -1)));
        assert_eq!(seconds_and_radians("furlongs"), None);
        assert_eq!(inside_bars("by $e^{-\\hat{k}|\\alpha|}$ ,"), Some("alpha"));
    }
}
