//! `s.memory`: a map that outlives the call, so that a script can keep what it needs from one
//! control period to the next (a previous error, an integral, a gain computed once).
//!
//! It is a handle to one map shared by every call (Rhai's own shared values may not sit inside
//! a map): `s.memory.x = v` stores, `s.memory.x` reads (`()` when nothing is stored, so
//! `s.memory.x ?? 0.0` gives a default), `"x" in s.memory` asks.

use std::cell::{Cell, RefCell};
use std::collections::BTreeSet;
use std::rc::Rc;

use rhai::{Dynamic, Engine, EvalAltResult, ImmutableString, Map, INT};

use super::linalg::fail;
use crate::budget::{held_bytes, Unmeasured};
use crate::error::Exceeded;

/// What a call changed, so that it can be undone (a call stopped by a limit runs again from
/// the memory as it was, to find its line): each key's value before the call's first change
/// of it. A call that changes nothing costs nothing, and no call copies the memory.
#[derive(Debug, Default)]
struct Journal {
    touched: BTreeSet<String>,
    before: Vec<(String, Option<Dynamic>)>,
}

/// The map behind `s.memory`.
#[derive(Debug, Clone, Default)]
pub struct Memory {
    map: Rc<RefCell<Map>>,
    journal: Rc<RefCell<Journal>>,
    /// Bytes it holds, everything its values reach counted.
    held: Rc<Cell<u64>>,
    /// The most entries it may hold.
    capacity: usize,
    /// The most bytes it may hold.
    max_bytes: u64,
}

impl Memory {
    /// An empty memory of at most `capacity` entries and `max_bytes` bytes.
    pub(crate) fn new(capacity: usize, max_bytes: u64) -> Memory {
        Memory {
            capacity,
            max_bytes,
            ..Memory::default()
        }
    }

    /// A copy of what it holds.
    pub(crate) fn snapshot(&self) -> Map {
        self.map.borrow().clone()
    }

    /// A call starts: what it changes from now on can be undone ([`Memory::rollback`]).
    pub(crate) fn begin(&self) -> Memory {
        let mut j = self.journal.borrow_mut();
        j.touched.clear();
        j.before.clear();
        self.clone()
    }

    /// Undoes what was changed since [`Memory::begin`] (or the last rollback), and goes on
    /// recording, so that a replay can be undone again.
    pub(crate) fn rollback(&self) -> &Memory {
        let undo = core::mem::take(&mut *self.journal.borrow_mut());
        let mut map = self.map.borrow_mut();
        for (key, value) in undo.before.into_iter().rev() {
            match value {
                Some(v) => map.insert(key.as_str().into(), v),
                None => map.remove(key.as_str()),
            };
        }
        let held = map.values().map(|v| held_bytes(v).unwrap_or(0)).sum();
        self.held.set(held);
        self
    }

    /// Keeps `previous`, `key`'s value before its first change in this call (moved, not
    /// copied); a later change's previous value is dropped.
    fn record(&self, key: &str, previous: Option<Dynamic>) {
        let mut j = self.journal.borrow_mut();
        if j.touched.insert(key.to_string()) {
            j.before.push((key.to_string(), previous));
        }
    }

    fn get(&self, key: &str) -> Dynamic {
        self.map.borrow().get(key).cloned().unwrap_or(Dynamic::UNIT)
    }

    fn measure(value: &Dynamic) -> Result<u64, Box<EvalAltResult>> {
        held_bytes(value).map_err(|why| {
            fail(String::from(match why {
                Unmeasured::HoldsMemory => "s.memory cannot hold s.memory itself",
                Unmeasured::TooManyParts => {
                    "the value has too many parts for s.memory (or reaches itself)"
                }
            }))
        })
    }

    fn set(&self, key: ImmutableString, value: Dynamic) -> Result<(), Box<EvalAltResult>> {
        let new = Memory::measure(&value)?;
        let mut map = self.map.borrow_mut();
        if map.len() >= self.capacity && !map.contains_key(key.as_str()) {
            return Err(fail(format!(
                "s.memory holds {} entries already, its limit",
                map.len()
            )));
        }
        let old = map
            .get(key.as_str())
            .map_or(0, |v| held_bytes(v).unwrap_or(0));
        let held = self.held.get().saturating_sub(old).saturating_add(new);
        if held > self.max_bytes {
            return Err(fail(format!(
                "stopped: {}",
                Exceeded::MemoryBytes {
                    limit: self.max_bytes
                }
            )));
        }
        self.held.set(held);
        let previous = map.insert(key.as_str().into(), value);
        drop(map);
        self.record(key.as_str(), previous);
        Ok(())
    }

    fn remove(&self, key: &str) -> Dynamic {
        let mut map = self.map.borrow_mut();
        if !map.contains_key(key) {
            return Dynamic::UNIT;
        }
        let v = map.remove(key).unwrap_or(Dynamic::UNIT);
        drop(map);
        self.held
            .set(self.held.get().saturating_sub(held_bytes(&v).unwrap_or(0)));
        // The script gets the value; the journal keeps a copy (a rare call).
        self.record(key, Some(v.clone()));
        v
    }

    fn clear(&self) {
        let keys: Vec<String> = self.map.borrow().keys().map(|k| k.to_string()).collect();
        for k in keys {
            let _ = self.remove(&k);
        }
    }
}

/// Registers `Memory`'s indexer (which also serves `s.memory.x`) and functions.
pub(crate) fn register(engine: &mut Engine) {
    engine
        .register_type_with_name::<Memory>("Memory")
        .register_indexer_get(|m: &mut Memory, key: ImmutableString| m.get(&key))
        .register_indexer_set(|m: &mut Memory, key: ImmutableString, value: Dynamic| {
            m.set(key, value)
        })
        .register_fn("contains", |m: &mut Memory, key: ImmutableString| {
            m.map.borrow().contains_key(key.as_str())
        })
        .register_fn("remove", |m: &mut Memory, key: ImmutableString| {
            m.remove(&key)
        })
        .register_fn("clear", |m: &mut Memory| m.clear())
        .register_fn("len", |m: &mut Memory| m.map.borrow().len() as INT)
        .register_fn("keys", |m: &mut Memory| -> rhai::Array {
            m.map
                .borrow()
                .keys()
                .map(|k| Dynamic::from(k.to_string()))
                .collect()
        })
        .register_fn("to_string", |m: &mut Memory| {
            format!("{:?}", Dynamic::from_map(m.snapshot()))
        })
        .register_fn("to_debug", |m: &mut Memory| {
            format!("memory {:?}", Dynamic::from_map(m.snapshot()))
        });
}
