//! The students of a submissions folder: each `NAME.rhai` file is one (its control script),
//! and so is each `NAME/` folder (its `control.rhai`, and `gravity.rhai` if there is one).

use std::path::{Path, PathBuf};

use crate::InputError;

/// The control script's name inside a student's folder.
pub const CONTROL: &str = "control.rhai";
/// The gravity-only script's name inside a student's folder.
pub const GRAVITY: &str = "gravity.rhai";

/// One student's submission.
#[derive(Debug, Clone, PartialEq)]
pub struct Student {
    /// The file's stem or the folder's name: the row of the gradebook and the folder of the
    /// results.
    pub name: String,
    /// The control script (steps 2 and 3).
    pub control: PathBuf,
    /// The gravity-only script (step 4), if submitted.
    pub gravity: Option<PathBuf>,
    /// Why the submission cannot be graded at all (a folder without its control script).
    pub problem: Option<String>,
}

/// Every student of `dir`, by name. Hidden entries (`.name`) and files that are not `.rhai`
/// are left out; a file and a folder of the same name are refused.
pub fn find(dir: &Path) -> Result<Vec<Student>, InputError> {
    let what =
        |e: std::io::Error| InputError(format!("{}: cannot list the folder: {e}", dir.display()));
    let mut students: Vec<Student> = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(what)? {
        let entry = entry.map_err(what)?;
        let path = entry.path();
        let file_name = entry.file_name().to_string_lossy().into_owned();
        if file_name.starts_with('.') {
            continue;
        }
        // Follows links: a linked folder or script is a student like any other.
        let Ok(meta) = std::fs::metadata(&path) else {
            continue;
        };
        let student = if meta.is_dir() {
            let control = path.join(CONTROL);
            let gravity = path.join(GRAVITY);
            Student {
                problem: (!control.is_file()).then(|| format!("{file_name}/ has no {CONTROL}")),
                name: file_name,
                control,
                gravity: gravity.is_file().then_some(gravity),
            }
        } else if let Some(stem) = file_name.strip_suffix(".rhai").filter(|s| !s.is_empty()) {
            Student {
                name: stem.to_string(),
                control: path,
                gravity: None,
                problem: None,
            }
        } else {
            continue;
        };
        students.push(student);
    }
    students.sort_by(|a, b| a.name.cmp(&b.name));
    if let Some(w) = students.windows(2).find(|w| w[0].name == w[1].name) {
        return Err(InputError(format!(
            "{}: both {}.rhai and {}/ are there: which one is the student's?",
            dir.display(),
            w[0].name,
            w[0].name
        )));
    }
    Ok(students)
}
