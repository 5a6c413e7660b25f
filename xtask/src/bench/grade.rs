//! The native bench's grading row: students graded per minute by the release `idlab grade` on
//! a made-up class, and the time a class of 300 would take at that rate on this machine.
//!
//! The class is [`STUDENTS`] submissions: the shipped solution as `NAME.rhai` files, some as
//! `NAME/` folders with the gravity-only script too (step 4 graded: more experiments), a few
//! laws of the grader's corpus (`crates/script/tests/laws/`), which fail checks and get their
//! hints, as a real class has, and the hostile ones an instructor meets: `loop {}`, a 10 MB
//! file, an empty file and binary garbage. The row fails unless each is graded as it should
//! be: the solution full marks, a corpus law less, the hostile ones 0.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::root;

/// The row's name: `cargo xtask bench grade` runs it alone.
pub const ROW: &str = "grade";
/// Submissions in the made-up class: a class of 300, as the target speaks of.
pub const STUDENTS: usize = 300;
/// Of them, folders with control.rhai and gravity.rhai.
const WITH_GRAVITY: usize = 30;

/// What a submission's grade must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    /// Every check passed.
    Full,
    /// Some check failed, some points kept or none.
    Less,
    /// Score 0.
    Zero,
}

/// The hostile submissions: name, content, and their grade (the 10 MB file, a wrong law under
/// its padding, is over the 1 MiB a script may have: refused before parsing, it scores 0).
fn hostile() -> Vec<(&'static str, Vec<u8>, Expect)> {
    let mut big = Vec::with_capacity(10 << 20);
    while big.len() < 10 << 20 {
        big.extend_from_slice(
            b"// padding, padding, padding, padding, padding, padding, padding\n",
        );
    }
    big.extend_from_slice(b"fn control(s) { s.phi }\n");
    vec![
        (
            "loop.rhai",
            b"fn control(s) { loop {} }\n".to_vec(),
            Expect::Zero,
        ),
        ("big.rhai", big, Expect::Zero),
        ("empty.rhai", Vec::new(), Expect::Zero),
        (
            "garbage.rhai",
            (0..4096u32)
                .map(|i| (i.wrapping_mul(2654435761) >> 24) as u8)
                .collect(),
            Expect::Zero,
        ),
    ]
}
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
    let result = class(&dir).and_then(|(submissions, expected)| {
        time(&idlab, &submissions, &dir.join("grades"), &expected)
    });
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

/// The class's submissions folder inside `dir` (made afresh), with what each student's grade
/// must be.
fn class(dir: &Path) -> Result<(PathBuf, Vec<(String, Expect)>), ()> {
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
    let write = |p: PathBuf, text: &[u8]| std::fs::write(p, text).map_err(fail);
    let mut expected = Vec::new();
    for (i, law) in LAWS.iter().enumerate() {
        let text = read(root().join("crates/script/tests/laws").join(law))?;
        write(submissions.join(format!("law-{i}.rhai")), text.as_bytes())?;
        expected.push((format!("law-{i}"), Expect::Less));
    }
    let hostile = hostile();
    for (name, bytes, grade) in &hostile {
        write(submissions.join(name), bytes)?;
        expected.push((name.trim_end_matches(".rhai").to_string(), *grade));
    }
    for i in 0..WITH_GRAVITY {
        let folder = submissions.join(format!("folder-{i:03}"));
        std::fs::create_dir_all(&folder).map_err(fail)?;
        write(folder.join("control.rhai"), solution.as_bytes())?;
        write(folder.join("gravity.rhai"), gravity.as_bytes())?;
        expected.push((format!("folder-{i:03}"), Expect::Full));
    }
    for i in 0..STUDENTS - WITH_GRAVITY - LAWS.len() - hostile.len() {
        write(
            submissions.join(format!("student-{i:03}.rhai")),
            solution.as_bytes(),
        )?;
        expected.push((format!("student-{i:03}"), Expect::Full));
    }
    Ok((submissions, expected))
}

/// Seconds `idlab grade submissions --out grades` takes; Err unless every student's grade is
/// the expected one.
fn time(
    idlab: &Path,
    submissions: &Path,
    grades: &Path,
    expected: &[(String, Expect)],
) -> Result<f64, ()> {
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
    let wrong = misgraded(&gradebook, expected);
    if !wrong.is_empty() {
        eprintln!("xtask: bench: grade: graded wrongly: {}", wrong.join("; "));
        return Err(());
    }
    Ok(seconds)
}

/// The students of `gradebook` (CSV: student, score, max_score, status, ...) whose grade is
/// not the expected one, or who are missing, each with what was found.
fn misgraded(gradebook: &str, expected: &[(String, Expect)]) -> Vec<String> {
    let rows: Vec<Vec<&str>> = gradebook
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let mut out = Vec::new();
    for (name, want) in expected {
        let Some(row) = rows.iter().find(|r| r.first() == Some(&name.as_str())) else {
            out.push(format!("{name}: not in the gradebook"));
            continue;
        };
        let num = |i: usize| row.get(i).and_then(|v| v.parse::<f64>().ok());
        let (score, max) = (num(1), num(2));
        let ok = match (want, score, max) {
            (Expect::Full, Some(s), Some(m)) => m > 0.0 && s == m,
            (Expect::Less, Some(s), Some(m)) => s < m,
            (Expect::Zero, Some(s), _) => s == 0.0,
            _ => false,
        };
        if !ok {
            out.push(format!("{name}: expected {want:?}, got {}", row.join(",")));
        }
    }
    if rows.len() != expected.len() {
        out.push(format!(
            "{} rows for {} students",
            rows.len(),
            expected.len()
        ));
    }
    out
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
    fn a_grade_that_is_not_the_expected_one_is_named() {
        let book = "student,score,max_score,status\nok,7,7,graded\nlaw,3,7,graded\nbad,0,7,compile-error\n";
        let expected = |x: [Expect; 3]| {
            ["ok", "law", "bad"]
                .iter()
                .zip(x)
                .map(|(n, e)| (n.to_string(), e))
                .collect::<Vec<_>>()
        };
        assert!(misgraded(book, &expected([Expect::Full, Expect::Less, Expect::Zero])).is_empty());
        let w = misgraded(book, &expected([Expect::Less, Expect::Full, Expect::Zero]));
        assert_eq!(w.len(), 2, "{w:?}");
        let mut more = expected([Expect::Full, Expect::Less, Expect::Zero]);
        more.push(("gone".to_string(), Expect::Full));
        let w = misgraded(book, &more);
        assert!(w.iter().any(|x| x.starts_with("gone: not in")), "{w:?}");
    }

    #[test]
    fn the_rate_is_per_minute_and_a_class_of_300_takes_300_over_it() {
        let (per_min, class_s) = rate(60, 30.0);
        assert_eq!(per_min, 120.0);
        assert_eq!(class_s, 150.0);
    }
}
