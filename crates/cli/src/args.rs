//! Parsing of the values the commands take: robots and vectors.

use idlab_core::{presets, Robot};

use crate::InputError;

/// A preset name or a path to a robot file: idlab's JSON, or a URDF (a `.urdf` file, or any
/// file whose text starts with `<`), converted by `idlab-urdf` (gravity 9.81 m/s^2 along the
/// URDF root's -z, ideal torque actuators) and checked against the URDF's kinematics.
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
    let urdf = path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("urdf"))
        || text
            .trim_start_matches('\u{feff}')
            .trim_start()
            .starts_with('<');
    if urdf {
        return idlab_urdf::robot_from_urdf(&text)
            .map(|c| c.robot)
            .map_err(|e| InputError(format!("--robot {spec}: {e}")));
    }
    idlab_core::json::robot_from_json(&text).map_err(|e| InputError(format!("--robot {spec}: {e}")))
}

/// What kind of thing a path that is not a regular file names, for the messages.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}

/// The text of the file `path` given to `flag` (a control script, a robot file, a scenario, a
/// path file, a guide file), at most [`idlab_core::bounds::MAX_INPUT_BYTES`]; see
/// [`read_bounded`].
pub fn read_file(flag: &str, path: impl AsRef<std::path::Path>) -> Result<String, InputError> {
    read_bounded(
        flag,
        path.as_ref(),
        idlab_core::bounds::MAX_INPUT_BYTES,
        "idlab_core::bounds::MAX_INPUT_BYTES",
    )
}

/// The one reader of every file the CLI takes. A path that is not a regular file (a FIFO, a
/// device such as `/dev/zero`, a folder) is refused before it is opened (opening a FIFO would
/// wait for a writer forever), and so is a file larger than `max` bytes (the constant `bound`),
/// also one that grows while it is read.
fn read_bounded(
    flag: &str,
    path: &std::path::Path,
    max: u64,
    bound: &str,
) -> Result<String, InputError> {
    use std::io::Read;
    let shown = path.display();
    let refuse = |why: String| InputError(format!("{flag} {shown}: {why}"));
    let cannot = |e: std::io::Error| refuse(format!("cannot read the file: {e}"));
    // Follows links, as opening does: a link to a regular file is read.
    let meta = std::fs::metadata(path).map_err(cannot)?;
    if !meta.file_type().is_file() {
        return Err(refuse(format!(
            "{} where a regular file belongs: refused before reading",
            kind_of(meta.file_type())
        )));
    }
    let too_large = |len: u64| {
        refuse(format!(
            "the file is larger than {max} bytes ({} MiB, {bound}){}",
            max / (1024 * 1024),
            if len > max {
                format!(": {len} bytes")
            } else {
                String::new()
            }
        ))
    };
    if meta.len() > max {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(cannot)?;
    // The path may have been swapped between the two looks: the opened file is looked at too.
    let opened = file.metadata().map_err(cannot)?;
    if !opened.file_type().is_file() {
        return Err(refuse(format!(
            "{} where a regular file belongs",
            kind_of(opened.file_type())
        )));
    }
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > max {
        return Err(too_large(0));
    }
    String::from_utf8(bytes).map_err(|e| {
        refuse(format!(
            "cannot read the file: not UTF-8 text (byte {})",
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
