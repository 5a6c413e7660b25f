//! The engine the scripts run in: Rhai without its file, module, clock or eval facilities,
//! with limits on every call, plus the lab's types and functions.

pub(crate) mod division;
pub(crate) mod linalg;
mod math;
pub(crate) mod memory;
pub(crate) mod model;
pub(crate) mod sheet;
pub(crate) mod watch;

use std::cell::RefCell;
use std::rc::Rc;

use rhai::packages::{
    ArithmeticPackage, BasicArrayPackage, BasicFnPackage, BasicIteratorPackage, BasicMapPackage,
    BasicMathPackage, BasicStringPackage, LogicPackage, Package,
};
use rhai::Engine;

use crate::Limits;
use model::ModelContext;

/// A sandboxed engine: a raw `Engine` (no module resolver, so no files; no print to stdout)
/// with only the packages a control law needs: arithmetic, logic, strings, arrays, maps,
/// ranges, function pointers and float math. Left out on purpose: the time package (no clock),
/// the language-core package (its `sleep`), `eval` and `import` (disabled symbols).
pub(crate) fn engine(limits: &Limits, ctx: &Rc<RefCell<ModelContext>>) -> Engine {
    let mut engine = Engine::new_raw();
    for module in [
        ArithmeticPackage::new().as_shared_module(),
        LogicPackage::new().as_shared_module(),
        BasicStringPackage::new().as_shared_module(),
        BasicArrayPackage::new().as_shared_module(),
        BasicMapPackage::new().as_shared_module(),
        BasicIteratorPackage::new().as_shared_module(),
        BasicFnPackage::new().as_shared_module(),
        BasicMathPackage::new().as_shared_module(),
    ] {
        engine.register_global_module(module);
    }
    engine.disable_symbol("eval");
    engine.set_strict_variables(true);
    engine.set_fail_on_invalid_map_property(true);
    engine.set_max_operations(limits.operations);
    engine.set_max_call_levels(limits.call_depth);
    engine.set_max_expr_depths(limits.expression_depth, limits.expression_depth);
    engine.set_max_string_size(limits.string_size);
    engine.set_max_array_size(limits.array_size);
    engine.set_max_map_size(limits.map_size);
    engine.on_print(|_| {});
    engine.on_debug(|_, _, _| {});
    linalg::register(&mut engine);
    math::register(&mut engine);
    memory::register(&mut engine);
    model::register(&mut engine, ctx);
    watch::register(&mut engine, ctx);
    sheet::register(&mut engine, ctx);
    engine
}
