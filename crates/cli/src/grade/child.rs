//! One child process run to its end or killed at a time limit, its stdout and stderr read
//! while it runs (a full pipe must not stall it).

use std::io::Read;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// At most this much of a child's stdout or stderr is kept (the rest is read and dropped).
const KEEP_BYTES: u64 = 16 * 1024 * 1024;

/// How often a running child is looked at.
const POLL: Duration = Duration::from_millis(10);

/// How a child ended.
#[derive(Debug)]
pub enum Ended {
    /// It exited, or was killed by a signal that was not ours.
    Exited {
        /// Its exit status.
        status: ExitStatus,
        /// What it printed on stdout.
        stdout: Vec<u8>,
        /// What it printed on stderr.
        stderr: Vec<u8>,
    },
    /// It ran past the time limit and was killed.
    TimedOut,
    /// It could not be started.
    NotStarted(String),
}

fn reader(pipe: Option<impl Read + Send + 'static>) -> JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut kept = Vec::new();
        if let Some(pipe) = pipe {
            let mut pipe = pipe.take(KEEP_BYTES);
            let _ = pipe.read_to_end(&mut kept);
            // Whatever is past the limit is drained so the child never blocks on a full pipe.
            let _ = std::io::copy(&mut pipe.into_inner(), &mut std::io::sink());
        }
        kept
    })
}

fn wait(child: &mut Child, timeout: Duration) -> Option<std::io::Result<ExitStatus>> {
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return Some(Ok(status)),
            Ok(None) if start.elapsed() >= timeout => return None,
            Ok(None) => std::thread::sleep(POLL),
            Err(e) => return Some(Err(e)),
        }
    }
}

/// Runs `cmd` (stdin closed, stdout and stderr captured), killing it after `timeout`.
pub fn run(mut cmd: Command, timeout: Duration) -> Ended {
    let mut child = match cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => return Ended::NotStarted(e.to_string()),
    };
    let out = reader(child.stdout.take());
    let err = reader(child.stderr.take());
    let ended = wait(&mut child, timeout);
    if ended.is_none() {
        let _ = child.kill();
        let _ = child.wait();
    }
    let stdout = out.join().unwrap_or_default();
    let stderr = err.join().unwrap_or_default();
    match ended {
        None => Ended::TimedOut,
        Some(Err(e)) => Ended::NotStarted(format!("cannot wait for it: {e}")),
        Some(Ok(status)) => Ended::Exited {
            status,
            stdout,
            stderr,
        },
    }
}

/// "killed by signal 9 (SIGKILL)" or "exit status 3".
pub fn describe(status: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            let name = match signal {
                4 => " (SIGILL)",
                6 => " (SIGABRT)",
                7 => " (SIGBUS)",
                8 => " (SIGFPE)",
                9 => " (SIGKILL)",
                11 => " (SIGSEGV)",
                15 => " (SIGTERM)",
                _ => "",
            };
            return format!("killed by signal {signal}{name}");
        }
    }
    match status.code() {
        Some(code) => format!("exit status {code}"),
        None => String::from("ended without an exit status"),
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn a_child_past_its_time_is_killed_and_said_to_have_timed_out() {
        let mut cmd = Command::new("sleep");
        cmd.arg("30");
        let start = Instant::now();
        let ended = run(cmd, Duration::from_millis(200));
        assert!(matches!(ended, Ended::TimedOut), "{ended:?}");
        assert!(start.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn a_child_killed_by_a_signal_is_described_by_it() {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "echo out; echo err >&2; kill -9 $$"]);
        match run(cmd, Duration::from_secs(20)) {
            Ended::Exited {
                status,
                stdout,
                stderr,
            } => {
                assert_eq!(describe(status), "killed by signal 9 (SIGKILL)");
                assert_eq!(stdout, b"out\n");
                assert_eq!(stderr, b"err\n");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_child_that_prints_more_than_a_pipe_holds_still_ends() {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "head -c 1000000 /dev/zero; exit 3"]);
        match run(cmd, Duration::from_secs(20)) {
            Ended::Exited { status, stdout, .. } => {
                assert_eq!(describe(status), "exit status 3");
                assert_eq!(stdout.len(), 1_000_000);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_missing_program_is_not_started() {
        let cmd = Command::new("/nonexistent/idlab-child");
        assert!(matches!(
            run(cmd, Duration::from_secs(1)),
            Ended::NotStarted(_)
        ));
    }
}
