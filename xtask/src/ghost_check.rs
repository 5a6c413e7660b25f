//! `cargo xtask ghost`, a stage of `cargo xtask test`: the served `dist/`'s ghost run against
//! the `idlab` command line itself. In headless Chromium the lab is set up (wn 2 = 7, set point
//! y = 0.3, ID on) and compared with the joint PIDs, the built-in computed torque and the
//! shipped PD + gravity script in turn; after 1.5 s the ghost's metrics in
//! `idlab.state().ghost` must equal what `idlab simulate` prints for the same settings
//! (`--robot scara-horizontal --wn 5,7,5 --target 0.6,0.3,0 --control-period 0.04 --duration
//! 1.5`, with `--controller` or `--script`), to 1e-9 relative: the page's wasm and the native
//! CLI may round a libm call differently, nothing more. The wasm-bindgen browser test
//! (`crates/web/src/ghost_browser_tests.rs`) checks the same against a scenario written out
//! in the test; this stage checks it against the CLI's own defaults and flags.

use std::process::Command;

use serde_json::Value;

use crate::root;
use crate::webdriver::{Browser, PageStart};

/// At least this many per-joint metrics must be compared (simulate prints six: final, RMS
/// and max error, settling time, max |u|, saturated time).
const MIN_METRICS: usize = 6;
/// Relative tolerance between the page's wasm and the native CLI.
const REL_TOL: f64 = 1e-9;
/// The simulated time both run, s.
const DURATION_S: f64 = 1.5;

/// The ghost controllers compared: `#compare-with`'s value and the CLI's flags for it.
const CASES: [(&str, &[&str]); 3] = [
    ("pid", &["--controller", "pid"]),
    ("computed-torque", &["--controller", "computed-torque"]),
    (
        "example:pd_gravity",
        &["--script", "assets/scripts/pd_gravity.rhai"],
    ),
];

fn fail<T>(what: String) -> Result<T, ()> {
    eprintln!("xtask: ghost: {what}");
    Err(())
}

/// `idlab simulate` for the page's settings and `extra`, its JSON.
fn simulate(extra: &[&str]) -> Result<Value, ()> {
    let mut args = vec![
        "run",
        "-q",
        "-p",
        "idlab-cli",
        "--",
        "simulate",
        "--robot",
        "scara-horizontal",
        "--wn",
        "5,7,5",
        "--target",
        "0.6,0.3,0",
        "--control-period",
        "0.04",
    ];
    let duration = DURATION_S.to_string();
    args.extend(["--duration", duration.as_str()]);
    args.extend(extra);
    eprintln!("xtask: $ cargo {}", args.join(" "));
    let out = Command::new(env!("CARGO"))
        .args(&args)
        .current_dir(root())
        .output()
        .map_err(|e| eprintln!("xtask: ghost: cargo run: {e}"))?;
    if !out.status.success() {
        return fail(format!(
            "idlab simulate failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| eprintln!("xtask: ghost: simulate's JSON: {e}"))
}

/// Where the page's metrics differ from the CLI's, for every per-joint metric (array) the CLI
/// prints (an empty list when they agree): a number beyond [`REL_TOL`] (relative to the
/// larger, with 1e-12 absolute at zero), a null beside a number, a metric the page lacks, or
/// fewer than [`MIN_METRICS`] metrics.
pub fn differences(page: &Value, cli: &Value) -> Vec<String> {
    let mut out = Vec::new();
    let keys: Vec<&String> = cli
        .as_object()
        .map(|o| {
            o.iter()
                .filter(|(_, v)| v.is_array())
                .map(|(k, _)| k)
                .collect()
        })
        .unwrap_or_default();
    if keys.len() < MIN_METRICS {
        out.push(format!(
            "simulate printed {} per-joint metrics: {cli}",
            keys.len()
        ));
    }
    for key in keys {
        let key = key.as_str();
        let (Some(a), Some(b)) = (page[key].as_array(), cli[key].as_array()) else {
            out.push(format!("{key}: page {} / cli {}", page[key], cli[key]));
            continue;
        };
        if a.len() != b.len() {
            out.push(format!("{key}: {} joints / {}", a.len(), b.len()));
            continue;
        }
        for (j, (x, y)) in a.iter().zip(b).enumerate() {
            let agree = match (x.as_f64(), y.as_f64()) {
                (Some(x), Some(y)) => (x - y).abs() <= REL_TOL * x.abs().max(y.abs()) + 1e-12,
                (None, None) => x.is_null() && y.is_null(),
                _ => false,
            };
            if !agree {
                out.push(format!("{key}[{}]: page {x} / cli {y}", j + 1));
            }
        }
    }
    out
}

/// `cargo xtask ghost`: the check above, on the built `dist/`.
pub fn check() -> Result<(), ()> {
    let mut expected = Vec::new();
    for (value, flags) in CASES {
        expected.push((value, simulate(flags)?));
    }
    let browser = Browser::start()?;
    for (value, cli) in &expected {
        browser.open("?backend=webgl2")?;
        if let PageStart::Error(message) = browser.wait_for_start()? {
            return fail(format!("the page shows its error banner: {message}"));
        }
        let script = format!(
            "idlab.setRunning(false); idlab.reset(); idlab.setCell('wn-2', '7'); idlab.setCell('setpoint-y', '0.3'); \
             idlab.press('id-toggle'); idlab.compareWith({value:?}); idlab.step({DURATION_S}); \
             const g = idlab.state().ghost; return JSON.stringify(g);"
        );
        let state = browser.run(&script)?;
        let state: Value = serde_json::from_str(&state)
            .map_err(|e| eprintln!("xtask: ghost: state().ghost {state:.200}: {e}"))?;
        if state["controller"].as_str() != Some(value) {
            return fail(format!("{value}: the ghost runs {}", state["controller"]));
        }
        let page = &state["ghost"];
        let diff = differences(page, cli);
        if !diff.is_empty() {
            return fail(format!(
                "{value}: the ghost differs from idlab simulate: {}",
                diff.join("; ")
            ));
        }
        eprintln!(
            "xtask: ghost: {value}: the page's ghost equals idlab simulate (rms error {}, max |u| {})",
            page["rms_error"], page["max_abs_u"]
        );
    }
    browser.no_csp_violation("ghost")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn metrics(v: f64, settle: Value) -> Value {
        json!({
            "final_error": [v, 0.0, 0.0], "rms_error": [1.0, 2.0, 3.0],
            "max_abs_error": [1.0, 2.0, 3.0], "settling_time_s": [settle, 1.0, null],
            "max_abs_u": [1.0, 2.0, 3.0], "saturated_s": [0.0, 0.0, 0.0]
        })
    }

    #[test]
    fn equal_metrics_agree_within_rounding_and_differences_are_named() {
        assert!(differences(
            &metrics(0.5, json!(1.2)),
            &metrics(0.5 * (1.0 + 1e-12), json!(1.2))
        )
        .is_empty());
        let d = differences(&metrics(0.5, json!(1.2)), &metrics(0.5001, json!(1.2)));
        assert_eq!(d.len(), 1);
        assert!(d[0].starts_with("final_error[1]"), "{d:?}");
        let d = differences(&metrics(0.5, json!(1.2)), &metrics(0.5, Value::Null));
        assert!(d[0].starts_with("settling_time_s[1]"), "{d:?}");
        let d = differences(&json!({}), &metrics(0.5, json!(1.0)));
        assert_eq!(d.len(), MIN_METRICS);
        let d = differences(
            &metrics(0.5, json!(1.0)),
            &json!({"final_error": [0.5, 0.0, 0.0]}),
        );
        assert!(d[0].starts_with("simulate printed 1"), "{d:?}");
    }
}
