//! `idlab check`'s default output: a markdown table, one row per check, and a summary.

use std::fmt::Write;

use super::{measured_text, threshold_text, warning_text, Graded};

/// The table, the summary line and what became of step 4.
pub(super) fn render(g: &Graded) -> String {
    let results = g.results();
    let mut out = String::new();
    let _ = writeln!(out, "# idlab check: {}\n", g.script);
    let _ = writeln!(out, "Conditions, {}.\n", g.grade.conditions.describe());
    if !g.warnings.is_empty() {
        let _ = writeln!(
            out,
            "Warnings (the script runs, but these are most likely mistakes):\n"
        );
        for w in &g.warnings {
            let _ = writeln!(out, "- {}", warning_text(w).replace('|', "\\|"));
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "| step | check | measured | threshold | result | note |\n|---|---|---:|---|---|---|"
    );
    for r in results {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            r.step,
            r.name.replace('|', "\\|"),
            measured_text(r),
            threshold_text(r),
            if r.passed { "pass" } else { "FAIL" },
            match &r.hint {
                Some(h) => h.text.replace('|', "\\|"),
                None => r.note.replace('|', "\\|"),
            },
        );
    }
    let failed = g.failed();
    let _ = writeln!(
        out,
        "\n{} of {} checks passed{}",
        results.len() - failed.len(),
        results.len(),
        if failed.is_empty() {
            String::from(".")
        } else {
            format!("; failed: {}.", failed.join(", "))
        }
    );
    match g.gravity_script {
        _ if !results.iter().any(|r| r.step == "4") && g.gravity_script.is_some() => {
            let _ = writeln!(out, "Step 4 (gravity only): the guide has no such check.");
        }
        Some(file) => {
            let _ = writeln!(out, "Step 4 (gravity only) graded on {file}.");
        }
        None => {
            let _ = writeln!(
                out,
                "Step 4 (gravity only) not graded: give its script with --gravity-script FILE."
            );
        }
    }
    out
}
