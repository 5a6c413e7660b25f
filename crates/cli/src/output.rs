//! Output files (`simulate --csv`, `grade --out`'s files): never one of the run's inputs, and
//! always written whole or not at all, every write checked.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::InputError;

/// Whether `a` and `b` name the same file: the same path as given, the same path once both are
/// resolved (`..`, `.`, links), or the same file under two names (a hard link: the same device
/// and inode on unix).
pub fn same_file(a: &Path, b: &Path) -> bool {
    if a == b {
        return true;
    }
    if let (Ok(ca), Ok(cb)) = (a.canonicalize(), b.canonicalize()) {
        if ca == cb {
            return true;
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
    }
    false
}

/// Refuses the output `out` given to `flag` when it is one of `inputs` (each a flag and its
/// path): writing it would destroy the input (a student's script overwritten by its own log).
pub fn refuse_inputs(
    flag: &str,
    out: &str,
    inputs: &[(&str, Option<&str>)],
) -> Result<(), InputError> {
    for (input_flag, input) in inputs {
        let Some(input) = input else { continue };
        if same_file(Path::new(out), Path::new(input)) {
            return Err(InputError(format!(
                "{flag} {out}: is the file of {input_flag} {input}: writing it would destroy the \
                 input; write the output elsewhere"
            )));
        }
    }
    Ok(())
}

/// An output file being made: a temporary file beside the destination, renamed over it by
/// [`OutputFile::commit`] once it is written whole (an interrupted run leaves the old file or
/// the new one, never half of one); removed if never committed. A destination that exists and
/// is not a regular file (`/dev/stdout`, `/dev/full`, a FIFO) is written in place.
pub struct OutputFile {
    file: File,
    /// The temporary file and the destination it is renamed to; `None` when written in place.
    rename: Option<(PathBuf, PathBuf)>,
}

impl OutputFile {
    /// Starts the output `path`: fails now (before any work) if it cannot be made.
    pub fn create(path: &Path) -> std::io::Result<OutputFile> {
        let existing = match std::fs::metadata(path) {
            Ok(meta) => Some(meta),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(e),
        };
        let dest = match &existing {
            Some(meta) if meta.is_dir() => {
                return Err(std::io::Error::other("is a folder, not a file"));
            }
            Some(meta) if !meta.is_file() => {
                let file = std::fs::OpenOptions::new().write(true).open(path)?;
                return Ok(OutputFile { file, rename: None });
            }
            // A link's target is replaced, the link kept.
            Some(_) => path.canonicalize()?,
            None => path.to_path_buf(),
        };
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let name = dest
            .file_name()
            .map_or_else(|| String::from("out"), |n| n.to_string_lossy().into_owned());
        let tmp = dest.with_file_name(format!(
            ".{name}.idlab-tmp-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        if let Some(meta) = &existing {
            // The new file keeps the old one's permissions.
            let _ = file.set_permissions(meta.permissions());
        }
        Ok(OutputFile {
            file,
            rename: Some((tmp, dest)),
        })
    }

    /// Writes `bytes` as the whole file, flushed to the disk, and puts it in place.
    pub fn commit(mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.file.write_all(bytes)?;
        self.file.flush()?;
        if let Some((tmp, dest)) = &self.rename {
            // A full disk may only say so here.
            self.file.sync_all()?;
            std::fs::rename(tmp, dest)?;
            self.rename = None;
        }
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if let Some((tmp, _)) = &self.rename {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Writes `bytes` to `path` whole or not at all (see [`OutputFile`]).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    OutputFile::create(path)?.commit(bytes)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("idlab-output-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_file_is_replaced_whole_and_no_temporary_file_is_left() {
        let d = dir("whole");
        let f = d.join("a.csv");
        std::fs::write(&f, "old").unwrap();
        let out = OutputFile::create(&f).unwrap();
        // Until the commit the old file is there.
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "old");
        out.commit(b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "new");
        // Dropped without a commit: the old file stays, the temporary one goes.
        drop(OutputFile::create(&f).unwrap());
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "new");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn the_same_file_is_found_by_another_path_and_by_a_hard_link() {
        let d = dir("same");
        let f = d.join("s.rhai");
        std::fs::write(&f, "x").unwrap();
        let other = d.join(".").join("s.rhai");
        assert!(same_file(&f, &other));
        let link = d.join("t.rhai");
        std::fs::hard_link(&f, &link).unwrap();
        assert!(same_file(&f, &link));
        assert!(!same_file(&f, &d.join("u.rhai")));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
