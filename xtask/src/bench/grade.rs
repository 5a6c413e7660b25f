//! The native bench's grading row: students graded per minute by the release `idlab grade` on
//! a made-up class, and the time a class of 300 would take at that rate on this machine.
//!
//! The class is [`STUDENTS`] submissions: the shipped solution as `NAME.rhai` files, some as
//! `NAME/` folders with the gravity-only script too (step 4 graded: more experiments), and a
//! few laws of the grader's corpus (`crates/script/tests/laws/`), which fail checks and get
//! their hints, as a real class has.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::root;

/// The row's name: `cargo xtask bench grade` runs it alone.
pub const ROW: &str = "grade";
/// Submissions in the made-up class.
pub const STUDENTS: usize = 60;
/// Of them, folders with control.rhai and gravity.rhai.
const WITH_GRAVITY: usize = 10;
/// Of them, laws of the corpus (the rest are the solution alone).
const LAWS: [&str; 5] = [
    "gravity-missing.rhai",
    "coriolis-sign.rhai",
    "damping-missing.rhai",
    "k1-zero.rhai",
    "error-sign.rhai",
];
/// The class the row's last number is about, and the time it should take.
const CLASS: f64 = 300.0;
const CLASS_TARGET_S: f64 = 180.0;

/// Whether the filter keeps the row: no filter, or a word the row's name contains.
pub fn kept(filter: &[&str]) -> bool {
    filter.is_empty() || filter.iter().any(|w| ROW.contains(w))
}

/// Whether the filter asks for this row only (every word is its name): the other native
/// benches are then not run at all.
pub fn only(filter: &[&str]) -> bool {
    !filter.is_empty() && filter.iter().all(|w| *w == ROW)
}

/// Students per minute, and the seconds a class of [`CLASS`] takes at that rate.
pub fn rate(students: usize, seconds: f64) -> (f64, f64) {
    let per_min = students as f64 / seconds * 60.0;
    (per_min, CLASS / per_min * 60.0)
}

/// Makes the class in `dir/submissions`, grades it with `idlab` into `dir/grades`, and prints
/// the row (one JSON object with `json`).
pub fn bench_grade(build_first: bool, json: bool) -> Result<(), ()> {
    if build_first {
        crate::run("cargo", &["build", "--release", "-p", "idlab-cli"])?;
    }
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from);
    let idlab = target.join("release/idlab");
    let dir = std::env::temp_dir().join(format!("idlab-bench-grade-{}", std::process::id()));
    let result =
        class(&dir).and_then(|submissions| time(&idlab, &submissions, &dir.join("grades")));
    let _ = std::fs::remove_dir_all(&dir);
    let seconds = result?;
    let (per_min, class_s) = rate(STUDENTS, seconds);
    let jobs = std::thread::available_parallelism().map_or(1, usize::from);
    if json {
        println!(
            "{}",
            serde_json::json!({
                "routine": ROW,
                "students": STUDENTS,
                "s": seconds,
                "students_per_min": per_min,
                "jobs": jobs,
                "class_300_s": class_s,
            })
        );
    } else {
        println!(
            "grade: {STUDENTS} students in {seconds:.1} s = {per_min:.0} students/min on this machine ({jobs} at once); a class of {CLASS} in {class_s:.0} s (target: under {CLASS_TARGET_S} s)"
        );
    }
    Ok(())
}

/// The class's submissions folder inside `dir` (made afresh).
fn class(dir: &Path) -> Result<PathBuf, ()> {
    let fail = |e: std::io::Error| eprintln!("xtask: bench: grade: {}: {e}", dir.display());
    let _ = std::fs::remove_dir_all(dir);
    let submissions = dir.join("submissions");
    std::fs::create_dir_all(&submissions).map_err(fail)?;
    let read = |p: PathBuf| {
        std::fs::read_to_string(&p)
            .map_err(|e| eprintln!("xtask: bench: grade: {}: {e}", p.display()))
    };
    let solution = read(root().join("assets/scripts/computed_torque.rhai"))?;
    let gravity = read(root().join("assets/scripts/gravity.rhai"))?;
    let write = |p: PathBuf, text: &str| std::fs::write(p, text).map_err(fail);
    for (i, law) in LAWS.iter().enumerate() {
        let text = read(root().join("crates/script/tests/laws").join(law))?;
        write(submissions.join(format!("law-{i}.rhai")), &text)?;
    }
    for i in 0..WITH_GRAVITY {
        let folder = submissions.join(format!("folder-{i:02}"));
        std::fs::create_dir_all(&folder).map_err(fail)?;
        write(folder.join("control.rhai"), &solution)?;
        write(folder.join("gravity.rhai"), &gravity)?;
    }
    for i in 0..STUDENTS - WITH_GRAVITY - LAWS.len() {
        write(submissions.join(format!("student-{i:02}.rhai")), &solution)?;
    }
    Ok(submissions)
}

/// Seconds `idlab grade submissions --out grades` takes; Err unless every student is graded.
fn time(idlab: &Path, submissions: &Path, grades: &Path) -> Result<f64, ()> {
    eprintln!(
        "xtask: $ {} grade {} --out {}",
        idlab.display(),
        submissions.display(),
        grades.display()
    );
    let started = Instant::now();
    let run = Command::new(idlab)
        .arg("grade")
        .arg(submissions)
        .arg("--out")
        .arg(grades)
        .output()
        .map_err(|e| eprintln!("xtask: bench: grade: cannot run {}: {e}", idlab.display()))?;
    let seconds = started.elapsed().as_secs_f64();
    if !run.status.success() {
        eprintln!(
            "xtask: bench: grade: idlab grade failed ({}): {}",
            run.status,
            String::from_utf8_lossy(&run.stderr)
        );
        return Err(());
    }
    let gradebook = std::fs::read_to_string(grades.join("gradebook.csv"))
        .map_err(|e| eprintln!("xtask: bench: grade: gradebook.csv: {e}"))?;
    let graded = gradebook
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(3) == Some("graded"))
        .count();
    if graded != STUDENTS {
        eprintln!("xtask: bench: grade: {graded} of {STUDENTS} students graded:\n{gradebook}");
        return Err(());
    }
    Ok(seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_keeps_the_row_by_its_name_and_runs_it_alone_by_it() {
        assert!(kept(&[]) && !only(&[]));
        assert!(kept(&["grade"]) && only(&["grade"]));
        assert!(kept(&["gra"]) && !only(&["gra"]));
        assert!(!kept(&["crba"]) && !only(&["crba"]));
        assert!(kept(&["crba", "grade"]) && !only(&["crba", "grade"]));
    }

    #[test]
    fn the_rate_is_per_minute_and_a_class_of_300_takes_300_over_it() {
        let (per_min, class_s) = rate(60, 30.0);
        assert_eq!(per_min, 120.0);
        assert_eq!(class_s, 150.0);
    }
}
