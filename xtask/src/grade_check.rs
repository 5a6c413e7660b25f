//! `cargo xtask grade`, a stage of `cargo xtask test`: the page's grade of an applied script
//! against `idlab check`'s. In headless Chromium the served `dist/` is given the starting
//! script and five laws of the grader's corpus through `idlab.setScript` and Apply; once
//! graded (`idlab.finishGrade()`), every inverse-dynamics check in `idlab.state().guide` must
//! pass or fail as `idlab check --json` says at the default seed, with the same hint, and
//! every step's `graded` must be the AND of its checks'.

use std::process::Command;

use serde_json::Value;

use crate::root;
use crate::webdriver::{Browser, PageStart};

/// The scripts graded in both: the starting point, then laws of the corpus, each with a
/// different mistake.
const SCRIPTS: [&str; 6] = [
    "assets/scripts/starting_point.rhai",
    "crates/script/tests/laws/gravity-missing.rhai",
    "crates/script/tests/laws/inertia-missing.rhai",
    "crates/script/tests/laws/k1-wn.rhai",
    "crates/script/tests/laws/gains-fixed.rhai",
    "crates/script/tests/laws/coriolis-transposed.rhai",
];

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: grade: {what}");
    Err(())
}

/// `idlab check --json` of `script`, its checks.
fn check(script: &str) -> Result<Vec<Value>, ()> {
    let args = [
        "run",
        "-q",
        "-p",
        "idlab-cli",
        "--",
        "check",
        "--script",
        script,
        "--json",
    ];
    eprintln!("xtask: $ cargo {}", args.join(" "));
    let out = Command::new(env!("CARGO"))
        .args(args)
        .current_dir(root())
        .output()
        .map_err(|e| eprintln!("xtask: grade: cargo run: {e}"))?;
    // Exit status 1 is a failed check, which most of these scripts must have.
    if out.status.code() == Some(2) {
        return fail(format!(
            "idlab check refused {script}: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let v: Value = serde_json::from_slice(&out.stdout)
        .map_err(|e| eprintln!("xtask: grade: check's JSON for {script}: {e}"))?;
    Ok(v["checks"].as_array().cloned().unwrap_or_default())
}

/// Where the page's guide differs from `idlab check`'s checks (empty when they agree), and
/// how many checks were compared.
pub fn differences(guide: &Value, cli: &[Value]) -> (Vec<String>, usize) {
    let mut out = Vec::new();
    let mut compared = 0;
    let steps = guide.as_array().cloned().unwrap_or_default();
    for c in cli.iter().filter(|c| c["step"].as_str() != Some("4")) {
        let id = c["id"].as_str().unwrap_or("?");
        let found = steps.iter().find_map(|s| {
            s["checks"]
                .as_array()?
                .iter()
                .find(|p| p["id"].as_str() == Some(id))
                .cloned()
        });
        let Some(p) = found else {
            out.push(format!("{id}: not in the page's guide"));
            continue;
        };
        compared += 1;
        if p["graded"] != c["passed"] {
            out.push(format!(
                "{id}: page graded {} / check passed {}",
                p["graded"], c["passed"]
            ));
        }
        if p["hint"] != c["hint"] {
            out.push(format!(
                "{id}: page hint {} / check hint {}",
                p["hint"], c["hint"]
            ));
        }
        if p["cause"] != c["cause"] {
            out.push(format!(
                "{id}: page cause {} / check cause {}",
                p["cause"], c["cause"]
            ));
        }
    }
    for s in &steps {
        let graded: Vec<bool> = s["checks"]
            .as_array()
            .map(|cs| cs.iter().filter_map(|c| c["graded"].as_bool()).collect())
            .unwrap_or_default();
        let expected = (!graded.is_empty()).then(|| graded.iter().all(|g| *g));
        if s["graded"].as_bool() != expected {
            out.push(format!(
                "step {}: graded {} for checks {graded:?}",
                s["title"], s["graded"]
            ));
        }
    }
    (out, compared)
}

/// `cargo xtask grade`: the check above, on the built `dist/`.
pub fn check_page() -> Result<(), ()> {
    let mut expected = Vec::new();
    for script in SCRIPTS {
        let text = std::fs::read_to_string(root().join(script))
            .map_err(|e| eprintln!("xtask: grade: {script}: {e}"))?;
        expected.push((script, text, check(script)?));
    }
    let browser = Browser::start()?;
    browser.open("?backend=webgl2")?;
    if let PageStart::Error(message) = browser.wait_for_start()? {
        return fail(format!("the page shows its error banner: {message}"));
    }
    for (script, text, cli) in &expected {
        let js = format!(
            "idlab.setRunning(false); idlab.setScript({}); document.getElementById('script-apply').click(); \
             if (!idlab.finishGrade()) {{ return 'not graded'; }} return JSON.stringify(idlab.state().guide);",
            serde_json::to_string(text).unwrap_or_default()
        );
        let guide = browser.run(&js)?;
        let guide: Value = serde_json::from_str(&guide)
            .map_err(|e| eprintln!("xtask: grade: {script}: state().guide {guide:.200}: {e}"))?;
        let (diff, compared) = differences(&guide, cli);
        if compared < 7 {
            return fail(format!("{script}: only {compared} checks compared"));
        }
        if !diff.is_empty() {
            return fail(format!(
                "{script}: the page's grade differs from idlab check: {}",
                diff.join("; ")
            ));
        }
        let failed = cli
            .iter()
            .filter(|c| c["passed"] == Value::Bool(false))
            .count();
        eprintln!("xtask: grade: {script}: the page grades {compared} checks as idlab check does ({failed} failed, same hints)");
    }
    browser.no_csp_violation("grade")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_grade_that_differs_is_named_and_an_equal_one_is_not() {
        let cli = vec![
            json!({"id": "2c-set-point", "step": "2c", "passed": false, "hint": "h", "cause": "gravity-missing"}),
            json!({"id": "4-vertical-holds", "step": "4", "passed": true, "hint": null, "cause": null}),
        ];
        let page = |graded: bool, hint: &str, step: bool| {
            json!([{ "title": "2", "graded": step, "checks": [
                {"id": "2c-set-point", "graded": graded, "hint": hint, "cause": "gravity-missing"}
            ]}])
        };
        assert_eq!(differences(&page(false, "h", false), &cli), (vec![], 1));
        let (d, _) = differences(&page(true, "h", false), &cli);
        assert!(
            d.iter().any(|x| x.starts_with("2c-set-point: page graded")),
            "{d:?}"
        );
        assert!(d.iter().any(|x| x.starts_with("step")), "{d:?}");
        let (d, _) = differences(&page(false, "other", false), &cli);
        assert!(d[0].contains("hint"), "{d:?}");
        let (d, n) = differences(&json!([]), &cli);
        assert_eq!((d.len(), n), (1, 0));
    }
}
