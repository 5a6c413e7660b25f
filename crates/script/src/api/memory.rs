//! `s.memory`: a map that outlives the call, so that a script can keep what it needs from one
//! control period to the next (a previous error, an integral, a gain computed once).
//!
//! It is a handle to one map shared by every call (Rhai's own shared values may not sit inside
//! a map): `s.memory.x = v` stores, `s.memory.x` reads (`()` when nothing is stored, so
//! `s.memory.x ?? 0.0` gives a default), `"x" in s.memory` asks.

use std::cell::RefCell;
use std::rc::Rc;

use rhai::{Dynamic, Engine, EvalAltResult, ImmutableString, Map, INT};

use super::linalg::fail;

/// The map behind `s.memory`.
#[derive(Debug, Clone, Default)]
pub struct Memory {
    map: Rc<RefCell<Map>>,
    /// The most entries it may hold.
    capacity: usize,
}

impl Memory {
    /// An empty memory of at most `capacity` entries.
    pub(crate) fn new(capacity: usize) -> Memory {
        Memory {
            map: Rc::default(),
            capacity,
        }
    }

    /// A copy of what it holds.
    pub(crate) fn snapshot(&self) -> Map {
        self.map.borrow().clone()
    }

    /// An independent memory holding a copy of this one's entries.
    pub(crate) fn deep_clone(&self) -> Memory {
        Memory {
            map: Rc::new(RefCell::new(self.snapshot())),
            capacity: self.capacity,
        }
    }

    fn get(&self, key: &str) -> Dynamic {
        self.map.borrow().get(key).cloned().unwrap_or(Dynamic::UNIT)
    }

    fn set(&self, key: ImmutableString, value: Dynamic) -> Result<(), Box<EvalAltResult>> {
        let mut map = self.map.borrow_mut();
        if map.len() >= self.capacity && !map.contains_key(key.as_str()) {
            return Err(fail(format!(
                "s.memory holds {} entries already, its limit",
                map.len()
            )));
        }
        map.insert(key.as_str().into(), value);
        Ok(())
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
            m.map
                .borrow_mut()
                .remove(key.as_str())
                .unwrap_or(Dynamic::UNIT)
        })
        .register_fn("clear", |m: &mut Memory| m.map.borrow_mut().clear())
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
