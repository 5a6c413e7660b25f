//! Colours as the page writes and reads them (`<input type="color">`'s `#rrggbb`).

/// `#rrggbb` (as `<input type="color">` gives it) to RGB; None for anything else, whatever
/// characters it holds.
pub fn parse_color(hex: &str) -> Option<[u8; 3]> {
    let digits = hex.strip_prefix('#')?.as_bytes();
    if digits.len() != 6 {
        return None;
    }
    let nibble = |b: u8| char::from(b).to_digit(16);
    let byte = |i: usize| Some((nibble(digits[i])? * 16 + nibble(digits[i + 1])?) as u8);
    Some([byte(0)?, byte(2)?, byte(4)?])
}

/// RGB as `#rrggbb`.
pub fn color_hex(rgb: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", rgb[0], rgb[1], rgb[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_parse_and_print() {
        assert_eq!(parse_color("#800000"), Some([128, 0, 0]));
        assert_eq!(parse_color("#A0b1C2"), Some([0xa0, 0xb1, 0xc2]));
        assert_eq!(color_hex([128, 0, 0]), "#800000");
        assert_eq!(parse_color(&color_hex([1, 2, 255])), Some([1, 2, 255]));
    }

    #[test]
    fn bad_colours_are_refused_without_panicking() {
        for bad in [
            "", "#", "800000", "#80000", "#8000000", "#80000g", "#+f+f+f", "#ééé", "#€€", "#0€000",
            "#00000é",
        ] {
            assert_eq!(parse_color(bad), None, "{bad:?}");
        }
    }
}
