//! What serde's derived structs let through and the file formats do not: a JSON array where a
//! format has an object (the derived code takes the fields by position, so
//! `["planar-2r", [0, -9.81, 0], [...]]` would pass for a robot file, past
//! `deny_unknown_fields`), and the byte-order mark some editors put first.

use alloc::format;
use alloc::string::String;
use serde_json::Value;

/// `text` without a leading UTF-8 byte-order mark (U+FEFF), which JSON parsers may ignore
/// (RFC 8259, 8.1) and serde_json does not.
pub(crate) fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Checks that every place `objects` names holds a JSON object, not an array. A place is a
/// JSON path from the root: `""` the root, `"plant"` a key, `"links[]"` every element of an
/// array, `"links[].motor"` a key of each. A missing key is not checked (serde says whether it
/// may be missing). The error is the path of the first array found, as `links[1].motor`.
pub(crate) fn objects_where_expected(text: &str, objects: &[&str]) -> Result<(), String> {
    // Only called on text serde has already read, so a parse failure here cannot happen;
    // if it did, serde's own error stands.
    let Ok(root) = serde_json::from_str::<Value>(text) else {
        return Ok(());
    };
    for place in objects {
        let steps: alloc::vec::Vec<&str> = place.split('.').filter(|s| !s.is_empty()).collect();
        check(&root, &steps, String::new())?;
    }
    Ok(())
}

fn check(value: &Value, steps: &[&str], path: String) -> Result<(), String> {
    let Some((step, rest)) = steps.split_first() else {
        return match value {
            Value::Array(_) => Err(if path.is_empty() {
                String::from("the file is a JSON array; it must be an object { ... }")
            } else {
                format!("{path}: an array where an object {{ ... }} with named keys belongs")
            }),
            _ => Ok(()),
        };
    };
    let (key, each) = match step.strip_suffix("[]") {
        Some(key) => (key, true),
        None => (*step, false),
    };
    let Some(inner) = value.as_object().and_then(|o| o.get(key)) else {
        return Ok(());
    };
    let here = if path.is_empty() {
        String::from(key)
    } else {
        format!("{path}.{key}")
    };
    if !each {
        return check(inner, rest, here);
    }
    if let Value::Array(items) = inner {
        for (i, item) in items.iter().enumerate() {
            if rest.is_empty() {
                check(item, &[], format!("{here}[{i}]"))?;
            } else {
                check(item, rest, format!("{here}[{i}]"))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn arrays_where_objects_belong_are_named_by_path() {
        let places = ["", "links[]", "links[].motor"];
        assert!(objects_where_expected(r#"{"links": [{"motor": {}}]}"#, &places).is_ok());
        let root = objects_where_expected(r#"["a", [1], []]"#, &places).unwrap_err();
        assert!(root.contains("JSON array"), "{root}");
        let link = objects_where_expected(r#"{"links": [{}, ["revolute", 0]]}"#, &places);
        assert_eq!(
            link.unwrap_err(),
            "links[1]: an array where an object { ... } with named keys belongs"
        );
        let motor = objects_where_expected(r#"{"links": [{"motor": [1, 2]}]}"#, &places);
        assert!(motor.unwrap_err().starts_with("links[0].motor: "));
        // Numbers in arrays (vectors) are not places; a missing key is serde's business.
        assert!(objects_where_expected(r#"{"gravity": [0, 0, -9.8]}"#, &places).is_ok());
    }

    #[test]
    fn a_byte_order_mark_is_dropped_and_nothing_else() {
        assert_eq!(without_bom("\u{feff}{}"), "{}");
        assert_eq!(without_bom("{}\u{feff}"), "{}\u{feff}");
        assert_eq!(without_bom(""), "");
    }
}
