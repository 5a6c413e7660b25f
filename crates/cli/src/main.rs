//! `idlab`: the lab's dynamics and simulations from the command line.
//!
//! `dynamics` and `simulate` print one JSON object on stdout, `compare` a markdown report,
//! `check` a pass/fail table of the guide's checks on a student's script (exit 1 if one fails),
//! `grade` a folder of students' scripts into a gradebook. Bad
//! input exits with status 2 and one line on stderr that says what was wrong and where; a
//! simulation that diverges exits with status 1, its JSON still printed and the error on one
//! stderr line.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod args;
mod check;
mod compare;
mod dynamics;
mod grade;
mod output;
mod simulate;

/// The idlab command line.
#[derive(Parser)]
#[command(
    name = "idlab",
    version,
    about = "idlab, the inverse dynamics lab, without the browser"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// M, D, C, phi, B and C qd at one state (and tau with --qdd), as one JSON object.
    Dynamics(dynamics::DynamicsArgs),
    /// Runs one simulation (robot, plant, controller, reference) and prints its metrics as JSON.
    Simulate(Box<simulate::SimulateArgs>),
    /// Runs the lab's experiments and prints their metrics as a markdown report.
    Compare(compare::CompareArgs),
    /// Grades a student's control script on the guide's experiments (a pass/fail table).
    Check(check::CheckArgs),
    /// Grades a folder of students' scripts into results.json files and a gradebook.csv.
    Grade(grade::GradeArgs),
}

/// What a command produced: its output, and the error that stopped it after the output was
/// made (exit status 1).
pub struct Report {
    /// Printed on stdout.
    pub stdout: String,
    /// Printed on stderr (one line) when the run failed.
    pub failure: Option<String>,
}

impl Report {
    /// A successful output.
    pub fn ok(stdout: String) -> Report {
        Report {
            stdout,
            failure: None,
        }
    }
}

/// An input error: the message says what and where; the process exits with status 2.
#[derive(Debug)]
pub struct InputError(pub String);

/// clap's error as one line: its first paragraph (e.g. "the following required arguments were
/// not provided:" and the list of them) joined, without the usage and tips after it.
fn clap_error_line(e: &clap::Error) -> String {
    use clap::error::ErrorKind;
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        return String::from(
            "missing command (dynamics, simulate, compare, check, grade); see idlab --help",
        );
    }
    let text = e.to_string();
    let line = text
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ");
    let line = line.trim_start_matches("error: ");
    if line.is_empty() {
        String::from("bad arguments; see idlab --help")
    } else {
        line.to_string()
    }
}

/// The system allocator, counted: a script's budget reads the bytes held
/// (`idlab_script::budget::set_heap_probe`), so that no kind of value can exhaust memory.
#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

fn main() -> ExitCode {
    idlab_script::budget::set_heap_probe(|| ALLOCATOR.allocated());
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            write_stderr(&clap_error_line(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Dynamics(a) => dynamics::run(&a).map(Report::ok),
        Command::Simulate(a) => simulate::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Check(a) => check::run(&a),
        Command::Grade(a) => grade::run(&a),
    };
    match result {
        Ok(report) => {
            // A reader that has gone (`idlab compare | head -1`) is not an error of ours: the
            // rest of the output is simply not wanted, and the status stays the run's. Any other
            // failed write (a full disk) is: the output is lost, so the status is not 0.
            let written = write_stdout(&report.stdout);
            match report.failure {
                Some(msg) => {
                    write_stderr(&msg);
                    ExitCode::from(1)
                }
                None if written => ExitCode::SUCCESS,
                None => ExitCode::from(1),
            }
        }
        Err(InputError(msg)) => {
            write_stderr(&msg);
            ExitCode::from(2)
        }
    }
}

/// Writes the report and a newline: false when it could not be written (a full disk, said on
/// stderr); a closed stdout (the reader gone) ends the output quietly and counts as written.
fn write_stdout(text: &str) -> bool {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let result = writeln!(out, "{}", text.trim_end()).and_then(|()| out.flush());
    match result {
        Ok(()) => true,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => true,
        Err(e) => {
            write_stderr(&format!("cannot write the output to stdout: {e}"));
            false
        }
    }
}

/// One line on stderr, `idlab: <msg>`; nothing more can be done if stderr is closed too.
fn write_stderr(msg: &str) {
    use std::io::Write;
    // Control characters of echoed input (a key with an ESC in it) must not reach the
    // terminal, and the message stays one line.
    let clean: String = msg
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if writeln!(std::io::stderr().lock(), "idlab: {clean}").is_err() {
        // stderr is gone: the exit status is all that is left to say it.
    }
}
