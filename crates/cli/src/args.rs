//! Parsing of the values the commands take: robots and vectors.

use idlab_core::{presets, Robot};

use crate::InputError;

/// A preset name or a path to a robot JSON file.
pub fn robot(spec: &str) -> Result<Robot, InputError> {
    if let Some(r) = presets::by_name(spec) {
        return Ok(r);
    }
    let path = std::path::Path::new(spec);
    if !path.exists() {
        return Err(InputError(format!(
            "--robot {spec}: neither a preset ({}) nor an existing file",
            presets::NAMES.join(", ")
        )));
    }
    let text = read_file("--robot", spec)?;
    idlab_core::json::robot_from_json(&text).map_err(|e| InputError(format!("--robot {spec}: {e}")))
}

/// The text of the file `path` given to `flag`, refused past
/// [`idlab_core::bounds::MAX_INPUT_BYTES`] (so `/dev/zero` or a huge file cannot exhaust memory).
pub fn read_file(flag: &str, path: &str) -> Result<String, InputError> {
    use std::io::Read;
    let max = idlab_core::bounds::MAX_INPUT_BYTES;
    let file = std::fs::File::open(path)
        .map_err(|e| InputError(format!("{flag} {path}: cannot read the file: {e}")))?;
    let mut bytes = Vec::new();
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| InputError(format!("{flag} {path}: cannot read the file: {e}")))?;
    if bytes.len() as u64 > max {
        return Err(InputError(format!(
            "{flag} {path}: the file is larger than {max} bytes"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        InputError(format!(
            "{flag} {path}: cannot read the file: not UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// A comma-separated vector of finite numbers of length `n`, for flag `flag`.
pub fn vector(flag: &str, text: &str, n: usize) -> Result<Vec<f64>, InputError> {
    let values = numbers(flag, text)?;
    if values.len() != n {
        return Err(InputError(format!(
            "{flag} {text}: expected {n} comma-separated values (one per joint), got {}",
            values.len()
        )));
    }
    Ok(values)
}

/// A comma-separated list of finite numbers.
pub fn numbers(flag: &str, text: &str) -> Result<Vec<f64>, InputError> {
    text.split(',')
        .enumerate()
        .map(|(i, s)| {
            let s = s.trim();
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(InputError(format!(
                    "{flag} {text}: value {} ({s}) is not finite",
                    i + 1
                ))),
                Err(_) => Err(InputError(format!(
                    "{flag} {text}: value {} ({s:?}) is not a number",
                    i + 1
                ))),
            }
        })
        .collect()
}
