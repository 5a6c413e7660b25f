//! Robot files: the JSON format of `docs/file-formats.md`, read strictly and written back.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::json_shape::{objects_where_expected, without_bom};

use crate::model::ModelError;
use crate::model::{box_inertia, JointKind, Limits, Link, Motor, Robot};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    gravity: [f64; 3],
    links: Vec<LinkFile>,
    /// Where the numbers come from (a note for readers; the model does not keep it). Last, so
    /// that a positional array of the three fields above still reaches the shape check.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    source: Option<String>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkFile {
    joint: JointKind,
    #[serde(default)]
    theta: f64,
    #[serde(default)]
    d: f64,
    #[serde(default)]
    a: f64,
    #[serde(default)]
    alpha: f64,
    mass: f64,
    #[serde(default)]
    com: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inertia: Option<[[f64; 3]; 3]>,
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    size: Option<[f64; 3]>,
    /// Absent: an ideal torque actuator ([`Motor::IDEAL`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    motor: Option<MotorFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    limits: Option<LimitsFile>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorFile {
    gear_ratio: f64,
    km: f64,
    kb: f64,
    #[serde(default)]
    jm: f64,
    #[serde(default)]
    bm: f64,
    resistance: f64,
    v_max: f64,
    i_max: f64,
    #[serde(default)]
    coulomb: f64,
    /// A/s; absent means no slew limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    current_rate_max: Option<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsFile {
    min: f64,
    max: f64,
}

/// Where a robot file has objects (`json_shape`): serde would take arrays there by position.
const ROBOT_OBJECTS: &[&str] = &["", "links[]", "links[].motor", "links[].limits"];

/// Reads and validates a robot file. Unknown keys, wrong types and every check of
/// [`Robot::new`] give a [`ModelError`] that names the key, or the link and field. A link
/// without `motor` gets an ideal torque actuator ([`Motor::IDEAL`]: torque = command); a
/// top-level `source` string says where the numbers come from and is not kept.
pub fn robot_from_json(text: &str) -> Result<Robot, ModelError> {
    if text.len() as u64 > crate::model::bounds::MAX_INPUT_BYTES {
        return Err(ModelError::TooLarge {
            bytes: text.len(),
            max: crate::model::bounds::MAX_INPUT_BYTES,
        });
    }
    let text = without_bom(text);
    let file: RobotFile = serde_json::from_str(text).map_err(|e| {
        let place = locate(text, e.line(), e.column());
        ModelError::Json {
            message: if place.is_empty() {
                e.to_string()
            } else {
                format!("{place}: {e}")
            },
        }
    })?;
    objects_where_expected(text, ROBOT_OBJECTS).map_err(|message| ModelError::Json { message })?;
    let mut links = Vec::with_capacity(file.links.len());
    for (i, l) in file.links.into_iter().enumerate() {
        let n = i + 1;
        let inertia = match (l.inertia, l.size) {
            (Some(rows), None) => Matrix3::from_fn(|r, c| rows[r][c]),
            (None, Some(size)) => {
                if !size.iter().all(|s| s.is_finite()) {
                    return Err(ModelError::NonFinite {
                        field: format!("link {n} box"),
                    });
                }
                if size.iter().any(|&s| s <= 0.0) {
                    return Err(ModelError::NonPositiveBox {
                        link: n,
                        lx: size[0],
                        ly: size[1],
                        lz: size[2],
                    });
                }
                box_inertia(l.mass, size)
            }
            _ => return Err(ModelError::InertiaSpec { link: n }),
        };
        let motor = match l.motor {
            None => Motor::IDEAL,
            Some(m) => Motor {
                gear_ratio: m.gear_ratio,
                km: m.km,
                kb: m.kb,
                jm: m.jm,
                bm: m.bm,
                resistance: m.resistance,
                v_max: m.v_max,
                i_max: m.i_max,
                coulomb: m.coulomb,
                current_rate_max: m.current_rate_max.unwrap_or(f64::INFINITY),
            },
        };
        links.push(Link {
            joint: l.joint,
            theta: l.theta,
            d: l.d,
            a: l.a,
            alpha: l.alpha,
            mass: l.mass,
            com: Vector3::from(l.com),
            inertia,
            motor,
            limits: l.limits.map(|x| Limits {
                min: x.min,
                max: x.max,
            }),
        });
    }
    Robot::new(file.name, Vector3::from(file.gravity), links)
}

/// One step of the path from the file's root to a value.
enum Step {
    Key(String),
    Index(usize),
}

/// Where serde stopped in a robot file, as a path a person reads: `link 2 motor.km`,
/// `link 1 inertia[0][2]`, `gravity[1]`, or empty at the top level.
fn locate(text: &str, line: usize, column: usize) -> String {
    let steps = json_steps(text, line, column);
    let (mut out, rest) = match steps.as_slice() {
        [Step::Key(k), Step::Index(n), rest @ ..] if k == "links" => {
            (format!("link {}", n + 1), rest)
        }
        _ => (String::new(), steps.as_slice()),
    };
    for (j, step) in rest.iter().enumerate() {
        match step {
            Step::Key(k) => {
                if j > 0 {
                    out.push('.');
                } else if !out.is_empty() {
                    out.push(' ');
                }
                out.push_str(k);
            }
            Step::Index(n) => out.push_str(&format!("[{n}]")),
        }
    }
    out
}

/// Where serde stopped in any JSON `text` (its 1-based `line` and `column`) as a JSON path:
/// `controller.wn[1]`, `reference.circle.radius`, or empty at the top level. serde_json's
/// errors carry only a line and column; this names the field.
pub fn json_path(text: &str, line: usize, column: usize) -> String {
    let mut out = String::new();
    for step in json_steps(text, line, column) {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(&k);
            }
            Step::Index(n) => out.push_str(&format!("[{n}]")),
        }
    }
    out
}

/// The keys and indices open at a position of `text`.
fn json_steps(text: &str, line: usize, column: usize) -> Vec<Step> {
    enum Frame {
        Object { key: Option<String>, in_value: bool },
        Array { index: usize },
    }
    // Byte offset of the error: serde_json counts columns in bytes from the line's start.
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let mut end = start.saturating_add(column).min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let bytes = &text.as_bytes()[..end];
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                let first = i + 1;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                let s = text.get(first..i.min(bytes.len())).unwrap_or("");
                if let Some(Frame::Object {
                    key,
                    in_value: false,
                }) = stack.last_mut()
                {
                    *key = Some(s.to_string());
                }
            }
            b'{' => stack.push(Frame::Object {
                key: None,
                in_value: false,
            }),
            b'[' => stack.push(Frame::Array { index: 0 }),
            b'}' | b']' => {
                stack.pop();
            }
            b':' => {
                if let Some(Frame::Object { in_value, .. }) = stack.last_mut() {
                    *in_value = true;
                }
            }
            b',' => match stack.last_mut() {
                Some(Frame::Object { key, in_value }) => {
                    *key = None;
                    *in_value = false;
                }
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            _ => {}
        }
        i += 1;
    }
    stack
        .into_iter()
        .filter_map(|f| match f {
            Frame::Object { key, .. } => key.map(Step::Key),
            Frame::Array { index } => Some(Step::Index(index)),
        })
        .collect()
}

/// Writes a robot in the file format (inertia as a full tensor), so that
/// `robot_from_json(&robot_to_json(r))` gives `r` back.
pub fn robot_to_json(robot: &Robot) -> String {
    let file = RobotFile {
        name: robot.name().to_string(),
        gravity: robot.gravity().into(),
        links: robot
            .links()
            .iter()
            .map(|l| LinkFile {
                joint: l.joint,
                theta: l.theta,
                d: l.d,
                a: l.a,
                alpha: l.alpha,
                mass: l.mass,
                com: l.com.into(),
                inertia: Some(core::array::from_fn(|r| {
                    core::array::from_fn(|c| l.inertia[(r, c)])
                })),
                size: None,
                motor: (!l.motor.is_ideal()).then(|| MotorFile {
                    gear_ratio: l.motor.gear_ratio,
                    km: l.motor.km,
                    kb: l.motor.kb,
                    jm: l.motor.jm,
                    bm: l.motor.bm,
                    resistance: l.motor.resistance,
                    v_max: l.motor.v_max,
                    i_max: l.motor.i_max,
                    coulomb: l.motor.coulomb,
                    current_rate_max: l
                        .motor
                        .current_rate_max
                        .is_finite()
                        .then_some(l.motor.current_rate_max),
                }),
                limits: l.limits.map(|x| LimitsFile {
                    min: x.min,
                    max: x.max,
                }),
            })
            .collect(),
        source: None,
    };
    serde_json::to_string_pretty(&file).unwrap_or_default()
}
