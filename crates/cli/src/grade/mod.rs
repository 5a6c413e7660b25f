//! `idlab grade`: a folder of submissions graded, each student by `idlab check --format
//! gradescope` in a child process of its own (at most --jobs at once, each killed after
//! --timeout seconds and limited to --memory-limit-mb), into one results.json per student and a
//! gradebook.csv. A run that was stopped grades, when started again, only the students who have
//! no results.json yet.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use clap::Args;
use idlab_script::check::DEFAULT_SEED;
use idlab_script::guide::Guide;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::check::gradescope::Results;
use crate::check::load_guide;
use crate::{InputError, Report};

mod child;
mod gradebook;
mod students;

use students::Student;

/// The statuses of a student not graded.
const COMPILE_ERROR: &str = "compile-error";
const TIMED_OUT: &str = "timed-out";
const CRASHED: &str = "crashed";

/// Each student's results inside --out.
const RESULTS: &str = "results.json";
/// The gradebook inside --out.
const GRADEBOOK: &str = "gradebook.csv";

/// Arguments of `idlab grade`.
#[derive(Args, Debug)]
#[command(after_help = "\
SUBMISSIONS holds one entry per student: a file NAME.rhai (the control script, steps 2 and 3) \
or a folder NAME/ with control.rhai and, if the student did step 4, gravity.rhai. Hidden \
entries and other files are left out. Each student is graded by `idlab check --format \
gradescope` in a child process of its own (at most --jobs at once; one past --timeout seconds is \
killed and recorded as timed-out, one that crashes or runs out of its --memory-limit-mb as \
crashed; neither stops the others). Writes DIR/NAME/results.json (Gradescope's autograder \
results: the child's, or score 0 with the error as its output) and DIR/gradebook.csv (student, \
score, max_score, status (graded, compile-error, timed-out or crashed), each check's pass/fail \
and measured number, first_error), the gradebook written whole or not at all. Started again on \
the same DIR, it grades only the students without a results.json there. DIR must not be inside \
SUBMISSIONS nor be one of the input files (exit status 2).")]
pub struct GradeArgs {
    /// The folder of submissions: NAME.rhai files and NAME/ folders (see below).
    #[arg(value_name = "SUBMISSIONS")]
    submissions: PathBuf,
    /// Where to write each student's results.json and gradebook.csv (made if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The seed of the conditions every student is graded at (idlab check --seed).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// A guide file: its checks, thresholds and points (idlab check --guide).
    #[arg(long, value_name = "FILE")]
    guide: Option<String>,
    /// Students graded at once [default: the number of processors].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    jobs: Option<u32>,
    /// Seconds a student's grading may take before it is killed (recorded as timed-out).
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    timeout: f64,
    /// The address space each student's grading may take, in MiB (unix).
    #[arg(long, value_name = "MIB", default_value_t = 1024,
          value_parser = clap::value_parser!(u64).range(16..=1_048_576))]
    memory_limit_mb: u64,
}

/// The path `p` resolves to, also when it does not exist yet (its nearest existing ancestor
/// resolved, the rest appended).
fn resolved(p: &Path) -> std::io::Result<PathBuf> {
    let p = std::path::absolute(p)?;
    let mut rest = Vec::new();
    let mut at = p.as_path();
    loop {
        match at.canonicalize() {
            Ok(base) => return Ok(rest.iter().rev().fold(base, |acc, part| acc.join(part))),
            Err(_) => match (at.parent(), at.file_name()) {
                (Some(parent), Some(name)) => {
                    rest.push(name.to_os_string());
                    at = parent;
                }
                _ => return Ok(p),
            },
        }
    }
}

/// Refuses an --out inside SUBMISSIONS or equal to an input file.
fn check_out(
    out: &Path,
    submissions: &Path,
    guide: Option<&str>,
    students: &[Student],
) -> Result<PathBuf, InputError> {
    let bad = |why: String| InputError(format!("--out {}: {why}", out.display()));
    let out_at = resolved(out).map_err(|e| bad(format!("cannot resolve the path: {e}")))?;
    let subs_at = submissions
        .canonicalize()
        .map_err(|e| InputError(format!("{}: {e}", submissions.display())))?;
    if out_at.starts_with(&subs_at) {
        return Err(bad(format!(
            "is inside the submissions folder {}: write the results elsewhere",
            submissions.display()
        )));
    }
    let inputs = guide.map(PathBuf::from).into_iter().chain(
        students
            .iter()
            .flat_map(|s| std::iter::once(s.control.clone()).chain(s.gravity.clone())),
    );
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == out_at) {
            return Err(bad(format!("is the input {}", input.display())));
        }
        // The gradebook is written over whatever is there (each results.json only when missing).
        if crate::output::same_file(&out_at.join(GRADEBOOK), &input) {
            return Err(bad(format!(
                "its {GRADEBOOK} is the input {}: writing it would destroy the input",
                input.display()
            )));
        }
    }
    if out_at.exists() && !out_at.is_dir() {
        return Err(bad(String::from("is a file, not a folder")));
    }
    Ok(out_at)
}

/// What grading a student needs besides the student.
struct Plan<'a> {
    exe: PathBuf,
    seed: u64,
    guide: Option<&'a str>,
    timeout: Duration,
    memory_limit_mb: u64,
}

/// The first line a failed child left on stderr (its one line, or what it said before a
/// backtrace), without the `idlab: ` it begins with.
fn first_line(stderr: &[u8]) -> String {
    let text = String::from_utf8_lossy(stderr);
    let line = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    line.trim().trim_start_matches("idlab: ").to_string()
}

/// Grades one student in a child process: the results.json to write.
fn grade_one(student: &Student, plan: &Plan) -> String {
    let start = Instant::now();
    let ungraded = |status: &str, error: &str| {
        let r = Results::ungraded(status, error, start.elapsed().as_secs_f64().round());
        serde_json::to_string(&r).unwrap_or_default()
    };
    if let Some(problem) = &student.problem {
        return ungraded(COMPILE_ERROR, problem);
    }
    // `--flag=PATH`: a path that begins with '-' is still the flag's value.
    let flag = |name: &str, path: &Path| {
        let mut arg = std::ffi::OsString::from(name);
        arg.push("=");
        arg.push(path);
        arg
    };
    let mut cmd = Command::new(&plan.exe);
    cmd.args(["check", "--format", "gradescope"])
        .arg(flag("--script", &student.control));
    if let Some(g) = &student.gravity {
        cmd.arg(flag("--gravity-script", g));
    }
    cmd.args(["--seed", &plan.seed.to_string()]);
    if let Some(guide) = plan.guide {
        cmd.arg(format!("--guide={guide}"));
    }
    cmd.args(["--memory-limit-mb", &plan.memory_limit_mb.to_string()]);
    match child::run(cmd, plan.timeout) {
        child::Ended::TimedOut => ungraded(
            TIMED_OUT,
            &format!("timed out: killed after {} s", plan.timeout.as_secs_f64()),
        ),
        child::Ended::NotStarted(e) => ungraded(CRASHED, &format!("cannot start idlab check: {e}")),
        child::Ended::Exited {
            status,
            stdout,
            stderr,
        } => {
            let stdout = String::from_utf8_lossy(&stdout);
            match status.code() {
                Some(0 | 1) => match serde_json::from_str::<Results>(stdout.trim()) {
                    Ok(_) => format!("{}\n", stdout.trim()),
                    Err(e) => ungraded(
                        CRASHED,
                        &format!("{}, its results unreadable: {e}", child::describe(status)),
                    ),
                },
                Some(2) => ungraded(COMPILE_ERROR, &first_line(&stderr)),
                _ => {
                    let why = first_line(&stderr);
                    let how = child::describe(status);
                    if why.is_empty() {
                        ungraded(CRASHED, &how)
                    } else {
                        ungraded(CRASHED, &format!("{how}: {why}"))
                    }
                }
            }
        }
    }
}

/// The points a student's scripts can earn on `guide` (step 4 only with a gravity script).
fn max_points(guide: &Guide, student: &Student) -> f64 {
    guide
        .checks()
        .filter(|(_, c)| student.gravity.is_some() || !c.measure().kind.gravity_only())
        .map(|(_, c)| c.points)
        .sum()
}

fn progress_bar(len: usize) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{wide_bar} {pos}/{len} students graded, ETA {eta}")
    {
        bar.set_style(style);
    }
    bar
}

/// Runs the command: every student without results graded, then the gradebook.
pub fn run(a: &GradeArgs) -> Result<Report, InputError> {
    let start = Instant::now();
    let timeout = Duration::try_from_secs_f64(a.timeout)
        .ok()
        .filter(|t| !t.is_zero() && t.as_secs() <= 1_000_000)
        .ok_or_else(|| {
            InputError(format!(
                "--timeout {}: must be a number of seconds > 0 and <= 1000000",
                a.timeout
            ))
        })?;
    if !a.submissions.is_dir() {
        return Err(InputError(format!(
            "{}: not a folder of submissions",
            a.submissions.display()
        )));
    }
    let guide = load_guide(a.guide.as_deref())?;
    let students = students::find(&a.submissions)?;
    let out = check_out(&a.out, &a.submissions, a.guide.as_deref(), &students)?;
    std::fs::create_dir_all(&out).map_err(|e| {
        InputError(format!(
            "--out {}: cannot make the folder: {e}",
            a.out.display()
        ))
    })?;
    let exe = std::env::current_exe()
        .map_err(|e| InputError(format!("cannot find idlab's own program: {e}")))?;
    let plan = Plan {
        exe,
        seed: a.seed,
        guide: a.guide.as_deref(),
        timeout,
        memory_limit_mb: a.memory_limit_mb,
    };
    let results_of = |s: &Student| out.join(&s.name).join(RESULTS);
    let pending: Vec<&Student> = students
        .iter()
        .filter(|s| !results_of(s).exists())
        .collect();
    let done_before = students.len() - pending.len();
    let jobs = a
        .jobs
        .map_or_else(
            || std::thread::available_parallelism().map_or(1, usize::from),
            |j| j as usize,
        )
        .min(pending.len())
        .max(1);
    let bar = progress_bar(pending.len());
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                while let Some(student) = pending.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let text = grade_one(student, &plan);
                    let path = results_of(student);
                    let written = path
                        .parent()
                        .map_or(Ok(()), std::fs::create_dir_all)
                        .and_then(|()| crate::output::write_atomically(&path, text.as_bytes()));
                    if let Err(e) = written {
                        if let Ok(mut f) = failures.lock() {
                            f.push(format!("{}: cannot write it: {e}", path.display()));
                        }
                    }
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();

    let mut all = Vec::with_capacity(students.len());
    for s in &students {
        let path = results_of(s);
        let results = crate::args::read_file("--out", &path)
            .map_err(|InputError(e)| e)
            .and_then(|t| serde_json::from_str::<Results>(&t).map_err(|e| e.to_string()))
            .unwrap_or_else(|e| {
                Results::ungraded(
                    CRASHED,
                    &format!("{}: unreadable: {e}", path.display()),
                    0.0,
                )
            });
        all.push(results);
    }
    let rows: Vec<gradebook::Row> = students
        .iter()
        .zip(&all)
        .map(|(s, results)| gradebook::Row {
            student: &s.name,
            results,
            max_score: max_points(&guide, s),
        })
        .collect();
    let ids: Vec<&str> = guide.checks().map(|(_, c)| c.measure().id).collect();
    let book = out.join(GRADEBOOK);
    crate::output::write_atomically(&book, gradebook::csv(&ids, &rows).as_bytes()).map_err(
        |e| {
            InputError(format!(
                "{}: cannot write the gradebook: {e}",
                book.display()
            ))
        },
    )?;

    let count = |status: &str| rows.iter().filter(|r| r.status() == status).count();
    let stdout = format!(
        "idlab grade: {} students, {} graded now in {:.1} s with {jobs} at once, {done_before} \
         already graded: {} graded, {} {COMPILE_ERROR}, {} {TIMED_OUT}, {} {CRASHED}\n\
         gradebook: {}",
        students.len(),
        pending.len(),
        start.elapsed().as_secs_f64(),
        count(gradebook::GRADED),
        count(COMPILE_ERROR),
        count(TIMED_OUT),
        count(CRASHED),
        book.display(),
    );
    let failures = failures.into_inner().unwrap_or_default();
    Ok(Report {
        stdout,
        failure: (!failures.is_empty()).then(|| failures.join("; ")),
    })
}
