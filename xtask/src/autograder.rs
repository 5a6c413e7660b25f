//! `cargo xtask autograder [--out DIR]`: Gradescope's `autograder.zip` for idlab (in
//! `target/autograder/` by default). Gradescope unzips it into `/autograder/source`, runs
//! `setup.sh` there once when it builds the image, then, for each submission, a copy of
//! `run_autograder` as `/autograder/run_autograder`, with the student's files in
//! `/autograder/submission`; the grade is `/autograder/results/results.json`. The package holds:
//!
//! - `idlab`: a static Linux x86_64 build (`x86_64-unknown-linux-musl`), so that `setup.sh`
//!   installs nothing;
//! - `setup.sh`: makes it executable and runs `idlab --version`;
//! - `run_autograder`: finds the student's `control.rhai` (and `gravity.rhai`) and runs
//!   `idlab check --format gradescope` on it with `guide.json` and `--seed ${IDLAB_SEED:-1}`;
//!   when idlab cannot grade (no script, a compile error, idlab stopped) it writes score 0 with
//!   the reason as the output, so `results.json` is never missing;
//! - `guide.json`: the shipped guide, `assets/guides/simtwo-lab.json`.

use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// The target of the static binary.
const MUSL: &str = "x86_64-unknown-linux-musl";
/// `setup.sh`, run once by Gradescope from `/autograder/source`.
const SETUP_SH: &str = include_str!("autograder/setup.sh");
/// `run_autograder`, run once per submission.
const RUN_AUTOGRADER: &str = include_str!("autograder/run_autograder");
/// The guide the package grades with, from the workspace root.
const GUIDE: &str = "assets/guides/simtwo-lab.json";

/// `cargo xtask autograder [--out DIR]`.
pub fn autograder(args: &[String]) -> Result<(), ()> {
    let mut out = crate::root().join("target/autograder");
    let mut args = args.iter();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => match args.next() {
                Some(dir) => out = PathBuf::from(dir),
                None => {
                    eprintln!("xtask: autograder: --out needs a folder");
                    return Err(());
                }
            },
            other => {
                eprintln!("xtask: autograder: unknown argument `{other}`; usage: cargo xtask autograder [--out DIR]");
                return Err(());
            }
        }
    }
    let idlab = static_idlab()?;
    let zip = out.join("autograder.zip");
    write_package(&idlab, &crate::root().join(GUIDE), &zip)?;
    let size = |p: &Path| std::fs::metadata(p).map_or(0, |m| m.len());
    println!(
        "autograder: {} ({:.1} MB; idlab {:.1} MB, static Linux x86_64): upload it as the assignment's autograder (Configure Autograder > Zip file upload)",
        zip.display(),
        size(&zip) as f64 / 1e6,
        size(&idlab) as f64 / 1e6
    );
    Ok(())
}

/// Builds the release `idlab` for `x86_64-unknown-linux-musl` (adding the target first if it is
/// missing) and checks that it is a statically linked x86_64 ELF that runs here: its path.
pub fn static_idlab() -> Result<PathBuf, ()> {
    let installed = crate::output("rustup", &["target", "list", "--installed"]).unwrap_or_default();
    if !installed.lines().any(|l| l.trim() == MUSL) {
        crate::run("rustup", &["target", "add", MUSL])?;
    }
    crate::run(
        "cargo",
        &["build", "--release", "-p", "idlab-cli", "--target", MUSL],
    )?;
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| crate::root().join("target"), PathBuf::from);
    let idlab = target_dir.join(MUSL).join("release/idlab");
    let bytes = std::fs::read(&idlab).map_err(|e| {
        eprintln!("xtask: autograder: cannot read {}: {e}", idlab.display());
    })?;
    static_elf_x86_64(&bytes)
        .map_err(|why| eprintln!("xtask: autograder: {}: {why}", idlab.display()))?;
    let version = crate::output(&idlab.to_string_lossy(), &["--version"]);
    if version.is_none() {
        eprintln!(
            "xtask: autograder: {} --version does not run",
            idlab.display()
        );
        return Err(());
    }
    Ok(idlab)
}

/// Ok when `elf` is a 64-bit little-endian x86_64 executable without a program interpreter
/// (`PT_INTERP`): statically linked (also as a static PIE), so it needs no libc on the grader.
pub fn static_elf_x86_64(elf: &[u8]) -> Result<(), String> {
    let u16_at = |at: usize| {
        elf.get(at..at + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]))
    };
    let u32_at = |at: usize| {
        elf.get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let u64_at = |at: usize| {
        elf.get(at..at + 8)
            .and_then(|b| b.try_into().ok())
            .map(u64::from_le_bytes)
    };
    if elf.get(..4) != Some(b"\x7fELF".as_slice()) {
        return Err("not an ELF file".into());
    }
    if elf.get(4..6) != Some([2, 1].as_slice()) {
        return Err("not a 64-bit little-endian ELF".into());
    }
    if u16_at(18) != Some(62) {
        return Err(format!("not x86_64 (e_machine {:?})", u16_at(18)));
    }
    let (Some(phoff), Some(phentsize), Some(phnum)) = (u64_at(32), u16_at(54), u16_at(56)) else {
        return Err("truncated ELF header".into());
    };
    for i in 0..usize::from(phnum) {
        let at = usize::try_from(phoff).map_err(|_| "bad e_phoff")? + i * usize::from(phentsize);
        match u32_at(at) {
            // PT_INTERP: the dynamic loader a dynamically linked program starts through.
            Some(3) => return Err("dynamically linked (it has a PT_INTERP)".into()),
            Some(_) => {}
            None => return Err("truncated program headers".into()),
        }
    }
    Ok(())
}

/// Writes the package `zip` (its folder made if missing): `setup.sh`, `run_autograder` and
/// `idlab` executable, `guide.json` from `guide`, all at the zip's root as Gradescope wants.
pub fn write_package(idlab: &Path, guide: &Path, zip: &Path) -> Result<(), ()> {
    let read = |p: &Path| {
        std::fs::read(p)
            .map_err(|e| eprintln!("xtask: autograder: cannot read {}: {e}", p.display()))
    };
    let (binary, guide) = (read(idlab)?, read(guide)?);
    let fail = |e: &dyn std::fmt::Display| eprintln!("xtask: autograder: {}: {e}", zip.display());
    if let Some(dir) = zip.parent() {
        std::fs::create_dir_all(dir).map_err(|e| fail(&e))?;
    }
    let file = std::fs::File::create(zip).map_err(|e| fail(&e))?;
    let mut w = zip::ZipWriter::new(file);
    let entries: [(&str, &[u8], u32); 4] = [
        ("setup.sh", SETUP_SH.as_bytes(), 0o755),
        ("run_autograder", RUN_AUTOGRADER.as_bytes(), 0o755),
        ("idlab", &binary, 0o755),
        ("guide.json", &guide, 0o644),
    ];
    for (name, bytes, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .unix_permissions(mode);
        w.start_file(name, options).map_err(|e| fail(&e))?;
        w.write_all(bytes).map_err(|e| fail(&e))?;
    }
    w.finish().map_err(|e| fail(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::io::Read;
    use std::path::{Path, PathBuf};
    use std::process::Command;
    use std::time::Instant;

    use serde_json::Value;

    /// A fresh temporary folder of this test.
    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("idlab-xtask-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("the test's files and JSON");
        dir
    }

    /// The package unzipped into `root/source`, as Gradescope lays it out, and `setup.sh` run
    /// there.
    fn unzip_as_gradescope(zip: &Path, root: &Path) {
        let source = root.join("source");
        let mut archive =
            zip::ZipArchive::new(std::fs::File::open(zip).expect("the test's files and JSON"))
                .expect("the test's files and JSON");
        let mut names: Vec<String> = archive.file_names().map(str::to_string).collect();
        names.sort();
        assert_eq!(names, ["guide.json", "idlab", "run_autograder", "setup.sh"]);
        std::fs::create_dir_all(&source).expect("the test's files and JSON");
        for i in 0..archive.len() {
            let mut entry = archive.by_index(i).expect("the test's files and JSON");
            let mut bytes = Vec::new();
            entry
                .read_to_end(&mut bytes)
                .expect("the test's files and JSON");
            let path = source.join(entry.name());
            std::fs::write(&path, bytes).expect("the test's files and JSON");
            #[cfg(unix)]
            if let Some(mode) = entry.unix_mode() {
                use std::os::unix::fs::PermissionsExt;
                std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode))
                    .expect("the test's files and JSON");
            }
        }
        let setup = Command::new("bash")
            .arg("setup.sh")
            .current_dir(&source)
            .output()
            .expect("the test's files and JSON");
        assert!(setup.status.success(), "setup.sh: {setup:?}");
    }

    /// Gradescope's run for one submission: `submission/` holds `files`, `results/` is made
    /// empty, `run_autograder` runs (as Gradescope's copy of it, `root/run_autograder`); the
    /// results.json it wrote, checked against the specification's names and types.
    fn grade(root: &Path, files: &[(&str, &str)]) -> Value {
        for dir in ["submission", "results"] {
            let _ = std::fs::remove_dir_all(root.join(dir));
            std::fs::create_dir_all(root.join(dir)).expect("the test's files and JSON");
        }
        for (name, text) in files {
            std::fs::write(root.join("submission").join(name), text)
                .expect("the test's files and JSON");
        }
        std::fs::copy(
            root.join("source/run_autograder"),
            root.join("run_autograder"),
        )
        .expect("the test's files and JSON");
        let run = Command::new("bash")
            .arg(root.join("run_autograder"))
            .env("AUTOGRADER_ROOT", root)
            .env_remove("IDLAB_SEED")
            .current_dir(root)
            .output()
            .expect("the test's files and JSON");
        assert!(run.status.success(), "run_autograder: {run:?}");
        let text = std::fs::read_to_string(root.join("results/results.json"))
            .expect("the test's files and JSON");
        let results: Value = serde_json::from_str(&text).expect("the test's files and JSON");
        assert!(results["score"].is_number(), "{text}");
        assert!(results["output"].is_string(), "{text}");
        assert!(results["visibility"].is_string(), "{text}");
        for test in results["tests"]
            .as_array()
            .expect("the test's files and JSON")
        {
            assert!(test["name"].is_string(), "{test}");
            assert!(test["score"].is_number(), "{test}");
            assert!(test["max_score"].is_number(), "{test}");
            assert!(["passed", "failed"]
                .contains(&test["status"].as_str().expect("the test's files and JSON")));
            assert!(test["output"].is_string(), "{test}");
            if let Some(v) = test.get("visibility") {
                assert!(v.is_string(), "{test}");
            }
        }
        results
    }

    fn score(results: &Value) -> f64 {
        results["score"]
            .as_f64()
            .expect("the test's files and JSON")
    }

    fn max_score(results: &Value) -> f64 {
        let tests = results["tests"]
            .as_array()
            .expect("the test's files and JSON");
        tests
            .iter()
            .map(|t| t["max_score"].as_f64().expect("the test's files and JSON"))
            .sum()
    }

    /// The package built as `cargo xtask autograder` builds it (the static binary from the musl
    /// target), unzipped as Gradescope does, grades the shipped solution full marks, a law
    /// without gravity less, and a script that does not compile 0 with the compiler's error.
    #[test]
    fn package_grades_as_gradescope_runs_it() {
        let root = crate::root();
        let idlab = super::static_idlab().expect("the static idlab");
        let dir = temp("autograder");
        let zip = dir.join("autograder.zip");
        super::write_package(&idlab, &root.join(super::GUIDE), &zip)
            .expect("the test's files and JSON");
        let gradescope = dir.join("autograder");
        unzip_as_gradescope(&zip, &gradescope);

        let read =
            |p: &str| std::fs::read_to_string(root.join(p)).expect("the test's files and JSON");
        let solution = read("assets/scripts/computed_torque.rhai");
        let gravity = read("assets/scripts/gravity.rhai");
        let started = Instant::now();
        let full = grade(&gradescope, &[("control.rhai", &solution)]);
        eprintln!(
            "solution graded in {:.2} s",
            started.elapsed().as_secs_f64()
        );
        assert!(max_score(&full) > 0.0);
        assert_eq!(score(&full), max_score(&full), "{full}");
        assert!(
            full["output"]
                .as_str()
                .expect("the test's files and JSON")
                .contains("Seed 1."),
            "{full}"
        );

        // Any one .rhai file is the control script; gravity.rhai next to it grades step 4.
        let both = grade(
            &gradescope,
            &[("lab.rhai", &solution), ("gravity.rhai", &gravity)],
        );
        assert!(max_score(&both) > max_score(&full), "{both}");
        assert_eq!(score(&both), max_score(&both), "{both}");

        let wrong = read("crates/script/tests/laws/gravity-missing.rhai");
        let wrong = grade(&gradescope, &[("control.rhai", &wrong)]);
        assert!(score(&wrong) < max_score(&wrong), "{wrong}");
        assert!(
            wrong["tests"]
                .as_array()
                .expect("the test's files and JSON")
                .iter()
                .any(|t| t["status"] == "failed"),
            "{wrong}"
        );

        let broken = grade(&gradescope, &[("control.rhai", "fn control(s) {")]);
        assert_eq!(score(&broken), 0.0, "{broken}");
        let output = broken["output"]
            .as_str()
            .expect("the test's files and JSON");
        assert!(output.contains("control.rhai:1:"), "{output}");

        let nothing = grade(&gradescope, &[("notes.txt", "no script")]);
        assert_eq!(score(&nothing), 0.0, "{nothing}");
        assert!(
            nothing["output"]
                .as_str()
                .expect("the test's files and JSON")
                .contains("notes.txt"),
            "{nothing}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The GitHub Classroom template runs `bin/idlab check --script control.rhai` on push, and
    /// that command, run as the runner runs it (from the checkout, `bin/idlab` the static
    /// binary), exits 0 on the solution and not on a wrong law.
    #[test]
    fn classroom_template_runs_idlab_check_and_its_exit_status_grades() {
        let root = crate::root();
        let yml = std::fs::read_to_string(root.join("assets/classroom/idlab-check.yml"))
            .expect("assets/classroom/idlab-check.yml");
        let live: Vec<&str> = yml
            .lines()
            .map(str::trim)
            .filter(|l| !l.starts_with('#'))
            .collect();
        assert!(live.contains(&"- push"), "runs on push");
        assert!(live.contains(&"uses: actions/checkout@v4"));
        let commands: Vec<&str> = live
            .iter()
            .filter_map(|l| l.strip_prefix("command: "))
            .collect();
        assert_eq!(commands.len(), 1, "{commands:?}");
        let command = commands[0];
        assert!(command.starts_with("bin/idlab check "), "{command}");
        assert!(command.contains("--script control.rhai"), "{command}");
        // The reporter reads the step's result under its id.
        assert!(live.contains(&"id: idlab-check"));
        assert!(live.contains(&"runners: idlab-check"));

        let idlab = super::static_idlab().expect("the static idlab");
        let repo = temp("classroom");
        std::fs::create_dir_all(repo.join("bin")).expect("bin/");
        std::fs::copy(&idlab, repo.join("bin/idlab")).expect("bin/idlab");
        let status = |law: &str| {
            std::fs::copy(root.join(law), repo.join("control.rhai")).expect("control.rhai");
            let run = Command::new("sh")
                .args(["-c", command])
                .current_dir(&repo)
                .output()
                .expect("sh");
            (
                run.status.code(),
                String::from_utf8_lossy(&run.stdout).into_owned(),
            )
        };
        let (solution, table) = status("assets/scripts/computed_torque.rhai");
        assert_eq!(solution, Some(0), "{table}");
        let (wrong, table) = status("crates/script/tests/laws/gravity-missing.rhai");
        assert_eq!(wrong, Some(1), "{table}");
        let _ = std::fs::remove_dir_all(&repo);
    }

    #[test]
    fn static_elf_check_refuses_what_is_not_a_static_x86_64_program() {
        assert!(super::static_elf_x86_64(b"#!/bin/sh\n").is_err());
        // A 64-bit little-endian x86_64 header with one PT_INTERP program header.
        let mut elf = vec![0u8; 64 + 56];
        elf[..6].copy_from_slice(b"\x7fELF\x02\x01");
        elf[18..20].copy_from_slice(&62u16.to_le_bytes());
        elf[32..40].copy_from_slice(&64u64.to_le_bytes());
        elf[54..56].copy_from_slice(&56u16.to_le_bytes());
        elf[56..58].copy_from_slice(&1u16.to_le_bytes());
        elf[64..68].copy_from_slice(&3u32.to_le_bytes());
        assert!(super::static_elf_x86_64(&elf)
            .expect_err("refused")
            .contains("PT_INTERP"));
        // PT_LOAD instead: static.
        elf[64..68].copy_from_slice(&1u32.to_le_bytes());
        assert_eq!(super::static_elf_x86_64(&elf), Ok(()));
        // aarch64 (183).
        elf[18..20].copy_from_slice(&183u16.to_le_bytes());
        assert!(super::static_elf_x86_64(&elf).is_err());
        // The dynamically linked binary running this test has an interpreter (Linux, glibc).
        if cfg!(all(target_os = "linux", target_env = "gnu")) {
            let me = std::fs::read(std::env::current_exe().expect("the test's files and JSON"))
                .expect("the test's files and JSON");
            assert!(super::static_elf_x86_64(&me).is_err());
        }
    }
}
