//! `ScriptRunner::sample_now`: a call at the next step whatever the period (the page calls it
//! when the sheet changed the session under the script), with `s.memory` kept.
#![allow(clippy::unwrap_used)]

use idlab_core::lab::scenario::Scenario;
use idlab_script::{Script, ScriptRunner};

const COUNTER: &str = "fn control(s) {\n    s.memory.n = (s.memory.n ?? 0) + 1;\n    s.phi\n}\n";

#[test]
fn sample_now_calls_at_the_next_step_and_keeps_the_memory() {
    let script = Script::compile("count.rhai", COUNTER).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    // 0.05 s at 40 ms: calls at t = 0 and 0.04.
    runner.run_for(&mut session, 0.05).unwrap();
    assert_eq!(runner.calls(), 2);
    runner.sample_now(&session);
    runner.step(&mut session).unwrap();
    assert_eq!(
        runner.calls(),
        3,
        "a call at the next step, off the 40 ms grid"
    );
    assert_eq!(
        runner.memory()["n"].as_int().unwrap(),
        3,
        "the memory is kept"
    );
    // The period then counts from that call: the next one 40 ms later.
    runner.run_for(&mut session, 0.039).unwrap();
    assert_eq!(runner.calls(), 3);
    runner.run_for(&mut session, 0.002).unwrap();
    assert_eq!(runner.calls(), 4);
    // reset, by contrast, empties the memory.
    runner.reset(&session);
    runner.step(&mut session).unwrap();
    assert_eq!(runner.memory()["n"].as_int().unwrap(), 1);
}
