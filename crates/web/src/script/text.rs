//! Text helpers of the plain editor (the textarea that stands in until CodeMirror loads):
//! positions are in UTF-16 code units, as the DOM's selection counts them.

/// What Tab inserts.
pub const INDENT: &str = "    ";

/// The UTF-16 offset of byte `byte` of `text` (clamped to its end).
fn utf16_at(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].encode_utf16().count()
}

/// The byte offset of UTF-16 offset `unit` of `text` (clamped to its end, and to a char
/// boundary).
fn byte_at(text: &str, unit: usize) -> usize {
    let mut units = 0;
    for (byte, c) in text.char_indices() {
        if units >= unit {
            return byte;
        }
        units += c.len_utf16();
    }
    text.len()
}

/// Start and end (UTF-16 offsets, the end before the newline) of line `line` (1-based) of
/// `text`; past the last line, the last line.
pub fn line_span(text: &str, line: usize) -> (usize, usize) {
    let mut start = 0;
    for _ in 1..line.max(1) {
        match text[start..].find('\n') {
            Some(k) => start += k + 1,
            None => break,
        }
    }
    let end = text[start..].find('\n').map_or(text.len(), |k| start + k);
    (utf16_at(text, start), utf16_at(text, end))
}

/// `text` with the selection `start..end` (UTF-16 offsets) replaced by [`INDENT`], and the
/// caret after it.
pub fn insert_indent(text: &str, start: usize, end: usize) -> (String, usize) {
    let (a, b) = (byte_at(text, start.min(end)), byte_at(text, start.max(end)));
    let out = format!("{}{INDENT}{}", &text[..a], &text[b..]);
    (out, utf16_at(text, a) + INDENT.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_found_in_utf16_units() {
        let text = "ab\n\u{3c6} = 1\nlast";
        assert_eq!(line_span(text, 1), (0, 2));
        // phi is one UTF-16 unit (two bytes).
        assert_eq!(line_span(text, 2), (3, 8));
        assert_eq!(line_span(text, 3), (9, 13));
        assert_eq!(line_span(text, 99), (9, 13), "past the end: the last line");
        assert_eq!(line_span(text, 0), (0, 2));
        assert_eq!(line_span("", 3), (0, 0));
    }

    #[test]
    fn tab_replaces_the_selection_with_four_spaces() {
        assert_eq!(insert_indent("ab", 1, 1), ("a    b".to_string(), 5));
        assert_eq!(insert_indent("abcd", 1, 3), ("a    d".to_string(), 5));
        assert_eq!(insert_indent("abcd", 3, 1), ("a    d".to_string(), 5));
        // After a character of two UTF-16 units.
        assert_eq!(
            insert_indent("\u{1F600}x", 2, 2),
            ("\u{1F600}    x".to_string(), 6)
        );
        // Offsets past the end are clamped.
        assert_eq!(insert_indent("ab", 9, 9), ("ab    ".to_string(), 6));
    }
}
