//! A compiled script: parsed and checked once when applied, then called every control period.

use std::cell::RefCell;
use std::rc::Rc;

use rhai::{ASTNode, CallFnOptions, Dynamic, Engine, EvalAltResult, Map, Position, Scope, AST};

use crate::api::model::ModelContext;
use crate::error::{Failure, ScriptError};
use crate::Limits;

/// The function every script defines.
pub const CONTROL_FN: &str = "control";

/// A student's script, compiled and checked: it parses, defines `fn control(s)`, calls only
/// functions that exist, and its top-level statements ran once without error.
pub struct Script {
    name: String,
    engine: Engine,
    ast: AST,
    limits: Limits,
    pub(crate) ctx: Rc<RefCell<ModelContext>>,
    /// Where a bad result is reported: control's last statement.
    result_position: Position,
}

impl core::fmt::Debug for Script {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Script")
            .field("name", &self.name)
            .field("limits", &self.limits)
            .finish_non_exhaustive()
    }
}

/// (line, col) of a Rhai position, 1-based (1:1 when unknown).
pub(crate) fn line_col(p: Position) -> (usize, usize) {
    (p.line().unwrap_or(1), p.position().unwrap_or(1))
}

fn before(a: Position, b: Position) -> bool {
    line_col(a) < line_col(b)
}

impl Script {
    /// Compiles `source` with the default [`Limits`]; `name` (the file) prefixes every message.
    pub fn compile(name: &str, source: &str) -> Result<Script, ScriptError> {
        Script::compile_with_limits(name, source, Limits::default())
    }

    /// Compiles `source` with these limits.
    pub fn compile_with_limits(
        name: &str,
        source: &str,
        limits: Limits,
    ) -> Result<Script, ScriptError> {
        let ctx = Rc::new(RefCell::new(ModelContext::default()));
        let engine = crate::api::engine(&limits, &ctx);
        let file = name.to_string();
        let ast = engine.compile(source).map_err(|e| {
            let (line, col) = line_col(e.position());
            ScriptError::Syntax {
                file: file.clone(),
                line,
                col,
                message: e.err_type().to_string(),
            }
        })?;
        let control = ast.iter_fn_def().find(|f| f.name == CONTROL_FN);
        let (start, end) = match control {
            Some(f) if f.params.len() == 1 => (f.body.start_position(), f.body.end_position()),
            Some(f) => {
                let (line, col) = line_col(f.body.start_position());
                return Err(ScriptError::NoControl {
                    file,
                    line,
                    col,
                    message: format!(
                        "fn control must take one parameter (the state s), it takes {}",
                        f.params.len()
                    ),
                });
            }
            None => return Err(ScriptError::NoControl {
                file,
                line: 1,
                col: 1,
                message: String::from(
                    "the script defines no fn control(s), the function called every control period",
                ),
            }),
        };
        if let Some(call) = crate::calls::first_unknown_call(&engine, &ast) {
            let (line, col) = line_col(call.position);
            return Err(ScriptError::UnknownFunction {
                file,
                line,
                col,
                name: call.name,
                message: call.message,
            });
        }
        // control's last statement: the last one at its body's top level.
        let mut result_position = start;
        ast.walk(&mut |path: &[ASTNode]| {
            if let [ASTNode::Stmt(stmt)] = path {
                let p = stmt.position();
                if before(start, p) && before(p, end) && before(result_position, p) {
                    result_position = p;
                }
            }
            true
        });
        let script = Script {
            name: file,
            engine,
            ast,
            limits,
            ctx,
            result_position,
        };
        // The top-level statements run once, now, so that their errors come before the run.
        let mut scope = Scope::new();
        if let Err(e) = script.engine.run_ast_with_scope(&mut scope, &script.ast) {
            let (position, failure) = script.failure(*e);
            let (line, col) = line_col(position);
            return Err(ScriptError::Load {
                file: script.name,
                line,
                col,
                message: failure.to_string(),
            });
        }
        Ok(script)
    }

    /// The script's name (its file), as the messages give it.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The limits it runs under.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Sends what the script prints (`print(x)`, `debug(x)`) to `sink`; by default it goes
    /// nowhere.
    pub fn on_print(&mut self, sink: impl Fn(&str) + 'static) {
        let sink = Rc::new(sink);
        let s = sink.clone();
        self.engine.on_print(move |text| s(text));
        self.engine.on_debug(move |text, _, _| sink(text));
    }

    /// Where a bad result is reported.
    pub(crate) fn result_position(&self) -> Position {
        self.result_position
    }

    /// Calls `control(s)`: its result, or where and why it failed.
    pub(crate) fn call_control(&self, s: Map) -> Result<Dynamic, (Position, Failure)> {
        let mut scope = Scope::new();
        let options = CallFnOptions::new().eval_ast(false).rewind_scope(true);
        self.engine
            .call_fn_with_options::<Dynamic>(options, &mut scope, &self.ast, CONTROL_FN, (s,))
            .map_err(|e| self.failure(*e))
    }

    /// The innermost error of a chain of calls, its position and what it means.
    fn failure(&self, e: EvalAltResult) -> (Position, Failure) {
        let mut e = e;
        loop {
            match e {
                EvalAltResult::ErrorInFunctionCall(_, _, inner, _) => e = *inner,
                EvalAltResult::ErrorTooManyOperations(p) => {
                    return (
                        p,
                        Failure::TooManyOperations {
                            limit: self.limits.operations,
                        },
                    )
                }
                EvalAltResult::ErrorStackOverflow(p) => {
                    return (
                        p,
                        Failure::TooDeep {
                            limit: self.limits.call_depth,
                        },
                    )
                }
                EvalAltResult::ErrorRuntime(ref value, p) => {
                    let message = match value.clone().into_immutable_string() {
                        Ok(s) => s.to_string(),
                        Err(_) => format!("the script threw {value}"),
                    };
                    return (p, Failure::Error(message));
                }
                other => {
                    let p = other.position();
                    let mut message = other.to_string();
                    // Rhai appends " (line L, position C)"; the prefix already says where.
                    if let Some(i) = message.rfind(" (line ") {
                        message.truncate(i);
                    }
                    return (p, Failure::Error(message));
                }
            }
        }
    }
}
