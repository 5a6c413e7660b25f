//! The control script in the browser: the shipped computed-torque script applied on the served
//! page, timed through `window.idlab` against the built-in computed torque on the same run.
//!
//! At a 1 ms control period every physics step calls `control` once, so the extra time of the
//! scripted run over the built-in one, per physics step, is the cost of one call as the page
//! makes it (the state map, M, C, B and phi, the Rhai call, the command's checks).

use crate::root;
use crate::webdriver::{Browser, PageStart};

/// Simulated seconds each timed run lasts.
const RUN_S: f64 = 2.0;

/// What the browser measured.
#[derive(Debug, Clone, Copy)]
pub struct ScriptBench {
    /// µs per call of the shipped computed-torque script (scripted minus built-in, per period).
    pub call_us: f64,
    /// ms of real time per simulated second with the script, at 40 ms and at 1 ms.
    pub scripted_ms_per_s: [f64; 2],
    /// The same with the built-in computed torque.
    pub built_in_ms_per_s: [f64; 2],
}

/// The JS that times `RUN_S` of ID at `period_ms`, built-in then scripted, each after an
/// untimed warm-up run of 0.5 s (the browser compiles the engine's code on its first calls),
/// and returns "built-in ms|scripted ms|status".
fn timing_script(solution: &str, period_ms: u32) -> String {
    let text = serde_json::Value::String(solution.to_string());
    format!(
        r#"const id = () => idlab.press("id-toggle");
const timed = () => {{ idlab.reset(); id(); idlab.step(0.5); id(); idlab.reset(); id();
  const t0 = performance.now(); idlab.step({RUN_S}); const ms = performance.now() - t0; id(); return ms; }};
idlab.reset(); idlab.setRunning(false);
idlab.setCell("control-period", "{period_ms}");
document.getElementById("script-stop").click();
const builtIn = timed();
idlab.setScript({text});
document.getElementById("script-apply").click();
let status = "";
const scripted = (() => {{ idlab.reset(); id(); idlab.step(0.5); id(); idlab.reset(); id();
  const t0 = performance.now(); idlab.step({RUN_S}); const ms = performance.now() - t0;
  status = idlab.state().script.status; id(); return ms; }})();
return [builtIn, scripted, status].join("|");"#
    )
}

/// Parses "built-in ms|scripted ms|status"; the status must be "running".
pub fn parse_timing(reply: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = reply.split('|').collect();
    match parts.as_slice() {
        [a, b, "running"] => match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(a), Ok(b)) if a > 0.0 && b > 0.0 => Ok((a, b)),
            _ => Err(format!("unexpected timing `{reply}`")),
        },
        [_, _, status] => Err(format!("the script did not run: its status is {status}")),
        _ => Err(format!("unexpected timing `{reply}`")),
    }
}

/// Times the shipped solution on the served `dist/` (WebGL2) at 40 ms and at 1 ms.
pub fn measure_script() -> Result<ScriptBench, ()> {
    let path = root().join("assets/scripts/computed_torque.rhai");
    let solution = std::fs::read_to_string(&path)
        .map_err(|e| eprintln!("xtask: bench: read {}: {e}", path.display()))?;
    let browser = Browser::start()?;
    browser.open("?backend=webgl2")?;
    if let PageStart::Error(msg) = browser.wait_for_start()? {
        eprintln!("xtask: bench: the page shows its error banner: {msg}");
        return Err(());
    }
    let mut scripted = [0.0; 2];
    let mut built_in = [0.0; 2];
    for (k, period_ms) in [40, 1].into_iter().enumerate() {
        let reply = browser.run(&timing_script(&solution, period_ms))?;
        let (b, s) = parse_timing(&reply).map_err(|e| eprintln!("xtask: bench: {e}"))?;
        built_in[k] = b / RUN_S;
        scripted[k] = s / RUN_S;
    }
    // 1000 calls per simulated second at 1 ms: the extra ms per second are µs per call.
    let call_us = scripted[1] - built_in[1];
    Ok(ScriptBench {
        call_us,
        scripted_ms_per_s: scripted,
        built_in_ms_per_s: built_in,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_timing_reply_is_read_only_when_the_script_ran() {
        assert_eq!(parse_timing("10.5|30|running"), Ok((10.5, 30.0)));
        assert!(parse_timing("10|30|error").is_err_and(|e| e.contains("error")));
        assert!(parse_timing("x|30|running").is_err());
        assert!(parse_timing("0|30|running").is_err());
        assert!(parse_timing("10|30").is_err());
    }

    #[test]
    fn the_timing_script_applies_the_text_as_a_js_string() {
        let js = timing_script("fn control(s) {\n  \"x\"\n}", 1);
        assert!(
            js.contains(r#"idlab.setScript("fn control(s) {\n  \"x\"\n}");"#),
            "{js}"
        );
        assert!(js.contains(r#"setCell("control-period", "1")"#));
    }
}
