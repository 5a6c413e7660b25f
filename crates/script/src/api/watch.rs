//! `watch(name, value)`: a number, Vector or Matrix that the script shows by name, recorded per
//! call of `control` ([`crate::ScriptRunner::watched`]), so that the page can show the script's
//! own values beside the sheet's and the CLI can add them to the CSV log.
//!
//! A name keeps the shape of its first watch (a number, a Vector of n, a Matrix of r x c) for
//! the run, so that the log's columns stay put; an n x 1 Matrix (the lab's vectors) is a
//! Vector of n. Watching a name again in one call replaces its value.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use rhai::{Dynamic, Engine, EvalAltResult, ImmutableString, INT};

use super::linalg::{fail, to_vector};
use super::model::ModelContext;
use crate::linalg::Matrix;

/// The most names one call may watch.
pub const MAX_WATCHES: usize = 32;
/// The most numbers one watched value may hold (an 8 x 8 matrix).
pub const MAX_WATCH_VALUES: usize = 64;
/// The longest name.
pub const MAX_WATCH_NAME: usize = 32;

/// A watched value.
#[derive(Debug, Clone, PartialEq)]
pub enum WatchValue {
    /// A number (an integer or a bool is watched as a number).
    Number(f64),
    /// A Vector (or an array of numbers, or an n x 1 Matrix).
    Vector(Vec<f64>),
    /// A Matrix of `rows` x `cols`, its values row by row.
    Matrix {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// The values, row by row.
        values: Vec<f64>,
    },
}

impl WatchValue {
    /// Its numbers: one, a Vector's in order, a Matrix's row by row.
    pub fn values(&self) -> &[f64] {
        match self {
            WatchValue::Number(x) => core::slice::from_ref(x),
            WatchValue::Vector(v) => v,
            WatchValue::Matrix { values, .. } => values,
        }
    }

    /// What it is, as a message names it: `a number`, `a Vector of 3`, `a 3x3 Matrix`.
    pub fn shape(&self) -> String {
        match self {
            WatchValue::Number(_) => String::from("a number"),
            WatchValue::Vector(v) => format!("a Vector of {}", v.len()),
            WatchValue::Matrix { rows, cols, .. } => format!("a {rows}x{cols} Matrix"),
        }
    }

    /// The CSV columns of a value watched as `name`, one per number: `name` for a number,
    /// `name[0]`, `name[1]`, ... for a Vector, `name[0][0]`, `name[0][1]`, ... (row by row) for
    /// a Matrix, indexed from 0 as the script indexes.
    pub fn column_names(&self, name: &str) -> Vec<String> {
        match self {
            WatchValue::Number(_) => vec![name.to_string()],
            WatchValue::Vector(v) => (0..v.len()).map(|i| format!("{name}[{i}]")).collect(),
            WatchValue::Matrix { rows, cols, .. } => (0..*rows)
                .flat_map(|i| (0..*cols).map(move |j| format!("{name}[{i}][{j}]")))
                .collect(),
        }
    }

    /// A value of the script's: a number (FLOAT, INT or bool), a Vector, an array of numbers
    /// or a Matrix.
    pub(crate) fn from_dynamic(d: &Dynamic) -> Result<WatchValue, String> {
        if let Some(x) = d.clone().try_cast::<f64>() {
            return Ok(WatchValue::Number(x));
        }
        if let Some(i) = d.clone().try_cast::<INT>() {
            return Ok(WatchValue::Number(i as f64));
        }
        if let Some(b) = d.clone().try_cast::<bool>() {
            return Ok(WatchValue::Number(if b { 1.0 } else { 0.0 }));
        }
        if let Some(m) = d.clone().try_cast::<Matrix>() {
            if m.cols() == 1 {
                return Ok(WatchValue::Vector(
                    (0..m.rows()).map(|i| m.at(i, 0)).collect(),
                ));
            }
            let values = (0..m.rows())
                .flat_map(|i| (0..m.cols()).map(move |j| (i, j)))
                .map(|(i, j)| m.at(i, j))
                .collect();
            return Ok(WatchValue::Matrix {
                rows: m.rows(),
                cols: m.cols(),
                values,
            });
        }
        if d.is_array() || d.clone().try_cast::<crate::linalg::Vector>().is_some() {
            return to_vector(d, "the value")
                .map(|v| WatchValue::Vector(v.0))
                .map_err(|e| e.to_string());
        }
        Err(format!(
            "the value must be a number, a Vector or a Matrix, not {}",
            d.type_name().rsplit("::").next().unwrap_or("that")
        ))
    }

    fn same_shape(&self, other: &WatchValue) -> bool {
        match (self, other) {
            (WatchValue::Number(_), WatchValue::Number(_)) => true,
            (WatchValue::Vector(a), WatchValue::Vector(b)) => a.len() == b.len(),
            (
                WatchValue::Matrix { rows, cols, .. },
                WatchValue::Matrix {
                    rows: r2, cols: c2, ..
                },
            ) => rows == r2 && cols == c2,
            _ => false,
        }
    }
}

/// One watched name and its value in a call.
#[derive(Debug, Clone, PartialEq)]
pub struct Watch {
    /// The name the script gave.
    pub name: String,
    /// Its value at the call.
    pub value: WatchValue,
}

/// The values watched in one call of `control`, with the call's time.
#[derive(Debug, Clone, PartialEq)]
pub struct WatchRow {
    /// Time of the call, s.
    pub t_s: f64,
    /// What the call watched, in the order of its first `watch` of each name.
    pub watches: Vec<Watch>,
}

/// What the calls watched: the current call's values, and each name's shape for the run.
#[derive(Debug, Default)]
pub(crate) struct Watches {
    current: Vec<Watch>,
    shapes: BTreeMap<String, WatchValue>,
}

impl Watches {
    /// Forgets the last call's values (a new call starts).
    pub(crate) fn begin_call(&mut self) {
        self.current.clear();
    }

    /// The current call's values, taken out.
    pub(crate) fn take(&mut self) -> Vec<Watch> {
        core::mem::take(&mut self.current)
    }

    /// Forgets the values and the shapes (a new run).
    pub(crate) fn reset(&mut self) {
        self.current.clear();
        self.shapes.clear();
    }

    /// Records `value` as `name` in the current call.
    pub(crate) fn watch(&mut self, name: &str, value: WatchValue) -> Result<(), String> {
        let well_formed = !name.is_empty()
            && name.len() <= MAX_WATCH_NAME
            && name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !well_formed {
            return Err(format!(
                "watch({name:?}, ...): a name is 1 to {MAX_WATCH_NAME} letters, digits or _, \
                 starting with a letter or _ (as a variable's name)"
            ));
        }
        if value.values().len() > MAX_WATCH_VALUES {
            return Err(format!(
                "watch({name:?}, ...): {} holds {} numbers, more than the {MAX_WATCH_VALUES} a \
                 watched value may hold",
                value.shape(),
                value.values().len()
            ));
        }
        if let Some(first) = self.shapes.get(name) {
            if !first.same_shape(&value) {
                return Err(format!(
                    "watch({name:?}, ...): {}, but it was {} at its first watch (a watched name \
                     keeps its shape; watch this one under another name)",
                    value.shape(),
                    first.shape()
                ));
            }
        }
        if let Some(w) = self.current.iter_mut().find(|w| w.name == name) {
            w.value = value;
            return Ok(());
        }
        if self.current.len() >= MAX_WATCHES {
            return Err(format!(
                "watch({name:?}, ...): one call may watch at most {MAX_WATCHES} names"
            ));
        }
        self.shapes
            .entry(name.to_string())
            .or_insert_with(|| value.clone());
        self.current.push(Watch {
            name: name.to_string(),
            value,
        });
        Ok(())
    }
}

/// The CSV columns of a run's watches: the header's names, then one row of cells per
/// `rows` entry (empty where that call did not watch the name). Names come in the order of
/// their first watch in the run.
pub fn watch_columns(rows: &[WatchRow]) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    // Each name's first value fixes its columns.
    let mut names: Vec<(&str, usize, usize)> = Vec::new(); // (name, first column, width)
    let mut header = Vec::new();
    for w in rows.iter().flat_map(|r| &r.watches) {
        if !names.iter().any(|(n, ..)| *n == w.name) {
            let cols = w.value.column_names(&w.name);
            names.push((&w.name, header.len(), cols.len()));
            header.extend(cols);
        }
    }
    let cells = rows
        .iter()
        .map(|r| {
            let mut row = vec![None; header.len()];
            for w in &r.watches {
                if let Some((_, start, width)) = names.iter().find(|(n, ..)| *n == w.name) {
                    for (k, x) in w.value.values().iter().take(*width).enumerate() {
                        row[start + k] = Some(*x);
                    }
                }
            }
            row
        })
        .collect();
    (header, cells)
}

type Res<T> = Result<T, Box<EvalAltResult>>;

/// Records `value` as `name` in `ctx`'s watches (the sheet's writes go through here too).
pub(crate) fn record(ctx: &Rc<RefCell<ModelContext>>, name: &str, value: &Dynamic) -> Res<()> {
    let value = WatchValue::from_dynamic(value)
        .map_err(|e| fail(format!("watch({name:?}, value): {e}")))?;
    ctx.borrow_mut().watches.watch(name, value).map_err(fail)
}

/// Registers `watch(name, value)`.
pub(crate) fn register(engine: &mut Engine, ctx: &Rc<RefCell<ModelContext>>) {
    let c = ctx.clone();
    engine.register_fn("watch", move |name: ImmutableString, value: Dynamic| {
        record(&c, &name, &value)
    });
}
