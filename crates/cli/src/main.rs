//! `idlab`: the lab's dynamics and simulations from the command line.
//!
//! `dynamics` and `simulate` print one JSON object on stdout, `compare` a markdown report,
//! `check` a pass/fail table of the guide's checks on a student's script (exit 1 if one fails). Bad
//! input exits with status 2 and one line on stderr that says what was wrong and where; a
//! simulation that diverges exits with status 1, its JSON still printed and the error on one
//! stderr line.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod args;
mod check;
mod compare;
mod dynamics;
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
            "missing command (dynamics, simulate, compare, check); see idlab --help",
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

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            eprintln!("idlab: {}", clap_error_line(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Dynamics(a) => dynamics::run(&a).map(Report::ok),
        Command::Simulate(a) => simulate::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Check(a) => check::run(&a),
    };
    match result {
        Ok(report) => {
            println!("{}", report.stdout.trim_end());
            match report.failure {
                Some(msg) => {
                    eprintln!("idlab: {msg}");
                    ExitCode::from(1)
                }
                None => ExitCode::SUCCESS,
            }
        }
        Err(InputError(msg)) => {
            eprintln!("idlab: {msg}");
            ExitCode::from(2)
        }
    }
}
