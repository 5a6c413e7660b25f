//! Numbers as the page writes and reads them.

/// Significant digits of a cell's value as written into its input: enough for anything a
/// student types, few enough that 0.6 reads `0.6` and 25.000000000000004 reads `25`.
pub const CELL_DIGITS: i32 = 10;

/// A live value with fixed decimals, never "-0.000".
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(magnitude) if magnitude.chars().all(|c| c == '0' || c == '.') => magnitude.to_string(),
        _ => s,
    }
}

/// A cell's value as the student would type it: [`CELL_DIGITS`] significant digits, no
/// trailing zeros, no trailing point (`0.6`, `5`, `0.075`, `40`, `-30`).
pub fn cell_text(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let magnitude = v.abs().log10().floor() as i32;
    let decimals = (CELL_DIGITS - 1 - magnitude).clamp(0, 17) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// The speed as the page shows it beside the slider.
pub fn speed_text(speed: f64) -> String {
    format!("{speed:.1}x")
}

/// A JSON error message without its trailing ` at line L column C`: for text the page made
/// itself (a script's object turned into JSON), where the position means nothing to the
/// caller and the field path at the front says where.
pub fn without_position(message: &str) -> &str {
    let Some(at) = message.rfind(" at line ") else {
        return message;
    };
    let rest = &message[at + " at line ".len()..];
    let mut parts = rest.splitn(2, " column ");
    let numbers =
        |p: Option<&str>| p.is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    if numbers(parts.next()) && numbers(parts.next()) {
        &message[..at]
    } else {
        message
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_position_is_dropped_only_when_it_is_one() {
        let m = "duration_s: invalid type: string \"3\", expected f64 at line 1 column 18";
        assert_eq!(
            without_position(m),
            "duration_s: invalid type: string \"3\", expected f64"
        );
        assert_eq!(without_position("no position here"), "no position here");
        assert_eq!(without_position("at line 3 column x"), "at line 3 column x");
        assert_eq!(
            without_position("x at line  column 2"),
            "x at line  column 2"
        );
    }

    #[test]
    fn fixed_rounds_and_drops_the_sign_of_zero() {
        assert_eq!(fixed(1.23456, 2), "1.23");
        assert_eq!(fixed(-0.0001, 3), "0.000");
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-1.5, 1), "-1.5");
    }

    #[test]
    fn cell_text_reads_as_typed() {
        assert_eq!(cell_text(0.6), "0.6");
        assert_eq!(cell_text(5.0), "5");
        assert_eq!(cell_text(0.075), "0.075");
        assert_eq!(cell_text(40.0), "40");
        assert_eq!(cell_text(-30.0), "-30");
        assert_eq!(cell_text(0.0), "0");
        assert_eq!(cell_text(-0.0), "0");
        assert_eq!(cell_text(0.1 + 0.2), "0.3");
        assert_eq!(cell_text(0.025 * 1000.0), "25");
        assert_eq!(cell_text(0.6000000000000001), "0.6");
        assert_eq!(cell_text(0.6000000001), "0.6000000001", "typed digits stay");
        assert_eq!(cell_text(1e-12), "0.000000000001");
        assert_eq!(cell_text(123456.5), "123456.5");
    }

    #[test]
    fn cell_text_parses_back_to_the_value_it_shows() {
        for v in [0.6, 0.4, 0.075, 0.12, -20.0, 50.0, 5.0, 0.15, 1.0 / 3.0] {
            let back: f64 = cell_text(v).parse().expect("a number");
            assert!((back - v).abs() <= 1e-9 * v.abs(), "{v} -> {back}");
        }
    }
}
