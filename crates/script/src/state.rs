//! The state `s` a script's `control(s)` receives, and its result read back as a command.

use idlab_core::control::CommandKind;
use idlab_core::reference::ReferenceSample;
use idlab_core::Workspace;
use rhai::{Array, Dynamic, Map, INT};

use crate::api::memory::Memory;
use crate::api::model::insert_terms;
use crate::error::Failure;
use crate::linalg::{Matrix, Vector};

/// The names `s` holds, in docs/scripts.md's order.
pub const STATE_FIELDS: [&str; 20] = [
    "t", "dt", "q", "qd", "q_d", "qd_d", "qdd_d", "wn", "vertical", "target", "x_d", "xd_d",
    "xdd_d", "pen", "M", "C", "B", "phi", "memory", "n",
];

/// What one sample gives the script.
#[derive(Debug, Clone, Copy)]
pub struct StateInput<'a> {
    /// Time, s.
    pub t_s: f64,
    /// The control period, s.
    pub dt_s: f64,
    /// Measured q.
    pub q: &'a [f64],
    /// Measured qd.
    pub qd: &'a [f64],
    /// The reference at `t_s`.
    pub reference: &'a ReferenceSample,
    /// The sheet's wn, rad/s (per joint, or per task axis for a task-space scenario).
    pub wn: &'a [f64],
    /// True for the vertical SCARA (gravity in the arm's plane).
    pub vertical: bool,
    /// The controller model's workspace after `all_terms` at (q, qd): M, C, B, phi, the pen.
    pub model: &'a Workspace,
}

fn vector(values: &[f64]) -> Dynamic {
    Dynamic::from(Vector(values.to_vec()))
}

/// The map `s`, with `memory` (a handle to the map that outlives the call) inside.
pub(crate) fn state_map(input: &StateInput, memory: &Memory) -> Map {
    let r = input.reference;
    let n = input.q.len();
    let mut s = Map::new();
    s.insert("t".into(), Dynamic::from_float(input.t_s));
    s.insert("dt".into(), Dynamic::from_float(input.dt_s));
    s.insert("n".into(), Dynamic::from_int(n as INT));
    s.insert("q".into(), vector(input.q));
    s.insert("qd".into(), vector(input.qd));
    s.insert("q_d".into(), vector(&r.q));
    s.insert("qd_d".into(), vector(&r.qd));
    s.insert("qdd_d".into(), vector(&r.qdd));
    s.insert("wn".into(), vector(input.wn));
    s.insert("vertical".into(), Dynamic::from_bool(input.vertical));
    s.insert("target".into(), vector(&r.x));
    s.insert("x_d".into(), vector(&r.x));
    s.insert("xd_d".into(), vector(&r.xd));
    s.insert("xdd_d".into(), vector(&r.xdd));
    s.insert("pen".into(), vector(input.model.tool_position().as_slice()));
    insert_terms(&mut s, input.model);
    s.insert("memory".into(), Dynamic::from(memory.clone()));
    s
}

/// A command read from control's result: torques (a Vector, an array of numbers, or
/// `#{ torque: [...] }`) or voltages (`#{ voltage: [...] }`), one finite value per joint.
pub(crate) fn command(result: Dynamic, n: usize) -> Result<(CommandKind, Vec<f64>), Failure> {
    let (kind, values) = if result.is_map() {
        let map = result.cast::<Map>();
        let mut keys: Vec<&str> = map.keys().map(|k| k.as_str()).collect();
        keys.sort_unstable();
        let (kind, key) = match keys[..] {
            ["voltage"] => (CommandKind::Voltage, "voltage"),
            ["torque"] => (CommandKind::Torque, "torque"),
            _ => {
                return Err(Failure::NotACommand(format!(
                    "a map with the keys [{}] (expected one key, voltage or torque)",
                    keys.join(", ")
                )))
            }
        };
        let value = map.get(key).cloned().unwrap_or(Dynamic::UNIT);
        (kind, numbers(value, &format!("#{{ {key}: ... }}"))?)
    } else {
        (CommandKind::Torque, numbers(result, "the result")?)
    };
    if values.len() != n {
        return Err(Failure::WrongLength {
            expected: n,
            got: values.len(),
        });
    }
    if let Some((k, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Failure::NotFinite {
            joint: k + 1,
            value: *v,
        });
    }
    Ok((kind, values))
}

fn numbers(value: Dynamic, what: &str) -> Result<Vec<f64>, Failure> {
    if let Some(v) = value.clone().try_cast::<Vector>() {
        return Ok(v.0);
    }
    // The lab's n x 1 matrix is a vector.
    if let Some(v) = value
        .clone()
        .try_cast::<Matrix>()
        .and_then(|m| m.as_column())
    {
        return Ok(v.0);
    }
    if value.is_array() {
        return value
            .cast::<Array>()
            .iter()
            .enumerate()
            .map(|(i, x)| {
                if let Some(f) = x.clone().try_cast::<f64>() {
                    Ok(f)
                } else if let Some(i) = x.clone().try_cast::<INT>() {
                    Ok(i as f64)
                } else {
                    Err(Failure::NotACommand(format!(
                        "{what} with a {} at index {i}",
                        x.type_name()
                    )))
                }
            })
            .collect();
    }
    Err(Failure::NotACommand(format!(
        "{what}: a {}",
        type_name(&value)
    )))
}

/// The script's name for a value's type.
fn type_name(d: &Dynamic) -> String {
    let t = d.type_name();
    if t.ends_with("Vector") {
        String::from("Vector")
    } else if t.ends_with("Matrix") {
        String::from("Matrix")
    } else if t == "()" {
        String::from("() (nothing: is the last line ended with a semicolon?)")
    } else {
        t.to_string()
    }
}
