//! A compiled script: parsed and checked once when applied, then called every control period.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use rhai::debugger::{DebuggerCommand, DebuggerEvent};
use rhai::{
    ASTNode, CallFnOptions, Dynamic, Engine, EvalAltResult, Map, ParseErrorType, Position, Scope,
    Stmt, AST,
};

use crate::api::model::ModelContext;
use crate::budget::Meter;
use crate::error::{Exceeded, Failure, ScriptError, ScriptWarning};
use crate::Limits;

/// Most functions a script may define: Rhai's parser takes time that grows as the square of
/// their number (a megabyte of one-line functions took 24 s), and a control law needs a few.
pub const MAX_FUNCTIONS: usize = 1_000;

/// The engine of a script, its progress callback reading `meter`.
fn metered_engine(limits: &Limits, ctx: &Rc<RefCell<ModelContext>>, meter: &Rc<Meter>) -> Engine {
    let mut engine = crate::api::engine(limits, ctx);
    let m = meter.clone();
    engine.on_progress(move |ops| m.progress(ops));
    engine
}

/// Most variables a script may declare (`let` and `const`): the parser's time grows as the
/// square of their number too (30 000 took 7 s).
pub const MAX_VARIABLES: usize = 2_000;

/// How many times the keyword `word` appears, counted cheaply before parsing: a whole word
/// (`fnord` and `my_fn` are not `fn`), anywhere (in a string or a comment too, which errs on
/// the safe side).
fn keywords(source: &str, word: &str) -> usize {
    let b = source.as_bytes();
    let w = word.as_bytes();
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    b.windows(w.len())
        .enumerate()
        .filter(|&(i, x)| {
            x == w && (i == 0 || !ident(b[i - 1])) && b.get(i + w.len()).is_none_or(|&c| !ident(c))
        })
        .count()
}

/// Refuses a text too large to compile in bounded time, before the parser sees it.
fn check_size(file: &str, source: &str) -> Result<(), ScriptError> {
    let max = idlab_core::bounds::MAX_SCRIPT_BYTES;
    let refuse = |message: String| ScriptError::Syntax {
        file: file.to_string(),
        line: 1,
        col: 1,
        message,
    };
    if source.len() > max {
        return Err(refuse(format!(
            "the script is {} bytes, more than the {max} a script may have",
            source.len()
        )));
    }
    let fns = keywords(source, "fn");
    if fns > MAX_FUNCTIONS {
        return Err(refuse(format!(
            "the script defines {fns} functions, more than the {MAX_FUNCTIONS} a script may have"
        )));
    }
    let vars = keywords(source, "let") + keywords(source, "const");
    if vars > MAX_VARIABLES {
        return Err(refuse(format!(
            "the script declares {vars} variables (let, const), more than the {MAX_VARIABLES} a \
             script may have"
        )));
    }
    Ok(())
}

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
    /// What the calls have spent of the budget.
    pub(crate) meter: Rc<Meter>,
    /// Where a bad result is reported: control's last statement.
    result_position: Position,
    /// What compiles but is most likely a mistake.
    warnings: Vec<ScriptWarning>,
    /// The text, for the replay that finds a non-finite division.
    source: Rc<str>,
}

/// A copy with an engine of its own (nothing shared with the original, so that two runs of one
/// compiled script cannot see each other): the same text compiled once, not again.
impl Clone for Script {
    fn clone(&self) -> Script {
        let ctx = Rc::new(RefCell::new(ModelContext::default()));
        // The clone's runs have their own budget; the submission's clock is shared.
        let meter = Rc::new(Meter::with_wall(&self.limits, self.meter.wall()));
        let engine = metered_engine(&self.limits, &ctx, &meter);
        Script {
            meter,
            name: self.name.clone(),
            engine,
            ast: self.ast.clone(),
            limits: self.limits.clone(),
            ctx,
            result_position: self.result_position,
            warnings: self.warnings.clone(),
            source: self.source.clone(),
        }
    }
}

impl core::fmt::Debug for Script {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Script")
            .field("name", &self.name)
            .field("limits", &self.limits)
            .finish_non_exhaustive()
    }
}

/// What a stepped replay saw.
#[derive(Debug, Clone, Copy, Default)]
struct Trace {
    /// The last statement or expression reached.
    last: Position,
    /// The last `return` reached in the replayed function itself (not in one it called).
    returned: Option<Position>,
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
        check_size(name, source)?;
        let ctx = Rc::new(RefCell::new(ModelContext::default()));
        let meter = Rc::new(Meter::new(&limits));
        let mut engine = metered_engine(&limits, &ctx, &meter);
        let file = name.to_string();
        let ast = match engine.compile(source) {
            Ok(ast) => ast,
            Err(e) => {
                let (line, col) = line_col(e.position());
                let mut message = e.err_type().to_string();
                // A top-level name used in a function: Rhai's functions do not see it.
                if let ParseErrorType::VariableUndefined(name) = e.err_type() {
                    engine.set_strict_variables(false);
                    if let Ok(lenient) = engine.compile(source) {
                        if let Some(m) =
                            crate::calls::top_level_variable(&lenient, name, e.position())
                        {
                            message = m;
                        }
                    }
                }
                return Err(ScriptError::Syntax {
                    file,
                    line,
                    col,
                    message,
                });
            }
        };
        let control = ast.iter_fn_def().find(|f| f.name == CONTROL_FN);
        let (start, end, param) = match control {
            Some(f) if f.params.len() == 1 => (
                f.body.start_position(),
                f.body.end_position(),
                f.params[0].to_string(),
            ),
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
        if let Some(field) = crate::calls::first_unknown_field(&ast, CONTROL_FN, &param) {
            let (line, col) = line_col(field.position);
            return Err(ScriptError::UnknownField {
                file,
                line,
                col,
                name: field.name,
                message: field.message,
            });
        }
        let warnings = crate::calls::warnings(&ast)
            .into_iter()
            .map(|(p, message)| {
                let (line, col) = line_col(p);
                ScriptWarning { line, col, message }
            })
            .collect();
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
            meter,
            result_position,
            warnings,
            source: Rc::from(source),
        };
        // The top-level statements run once, now, so that their errors come before the run.
        let mut scope = Scope::new();
        let loaded = {
            let _call = script.meter.begin();
            script.engine.run_ast_with_scope(&mut scope, &script.ast)
        };
        let loaded = script.over_budget(loaded);
        script.meter.reset_run();
        if let Err(e) = loaded {
            let (mut position, failure) = script.failure(*e);
            if position.is_none() {
                position = script
                    .replay(|engine, ast| {
                        let _ = engine.run_ast_with_scope(&mut Scope::new(), ast);
                    })
                    .last;
            }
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

    /// What compiles but is most likely a mistake (an integer division that is not exact,
    /// `^` written for a power), in the order of the text: for the command line and the page to
    /// list beside the script.
    pub fn warnings(&self) -> Vec<ScriptWarning> {
        self.warnings.clone()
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

    /// Where control's result came from in this call: the `return` it took, else its last
    /// statement. `s` is the call's state as it was (with the memory as it was): the call runs
    /// again, stepped.
    pub(crate) fn result_position(&self, s: Map) -> Position {
        self.replay(|engine, ast| {
            let _ = call(engine, ast, s);
        })
        .returned
        .unwrap_or(self.result_position)
    }

    /// The first division in this call that made a NaN or an infinity from finite numbers:
    /// where, and what it gave. `s` is the call's state as it was: the call runs again with
    /// checking divisions.
    pub(crate) fn non_finite_division(&self, s: Map) -> Option<(Position, String)> {
        crate::api::division::first_non_finite(&self.limits, &self.ctx, &self.source, s)
    }

    /// Calls `control(s)`: its result, or where and why it failed. A limit (operations, call
    /// depth, sizes) comes from Rhai without a position; then `replay` gives `s` as it was
    /// before this call (with the memory as it was), and the call runs again, stepped, to the
    /// same point, which gives the line.
    pub(crate) fn call_control(
        &self,
        s: Map,
        replay: impl FnOnce() -> Map,
    ) -> Result<Dynamic, (Position, Failure)> {
        let result = {
            let _call = self.meter.begin();
            call(&self.engine, &self.ast, s)
        };
        self.over_budget(result).map_err(|e| {
            let (position, failure) = self.failure(*e);
            if position.is_none() {
                let s = replay();
                let trace = self.replay(|engine, ast| {
                    let _ = call(engine, ast, s);
                });
                (trace.last, failure)
            } else {
                (position, failure)
            }
        })
    }

    /// Runs `run` again in an engine like this one, with a debugger that steps through every
    /// statement and expression.
    fn replay(&self, run: impl FnOnce(&Engine, &AST)) -> Trace {
        let meter = self.meter.for_replay(&self.limits);
        let mut engine = metered_engine(&self.limits, &self.ctx, &meter);
        let _call = meter.begin();
        let trace = Rc::new(Cell::new(Trace::default()));
        let seen = trace.clone();
        let top_level = Rc::new(Cell::new(None));
        #[allow(deprecated)] // Rhai marks its debugger API volatile, not deprecated.
        engine.register_debugger(
            |_, debugger| debugger,
            move |context, event, node, _, position| {
                if matches!(event, DebuggerEvent::Step) && !position.is_none() {
                    let level = context.call_level();
                    let top = *top_level.get().get_or_insert(level);
                    top_level.set(Some(top));
                    let mut t = seen.get();
                    t.last = position;
                    if level == top && matches!(node, ASTNode::Stmt(Stmt::Return(..))) {
                        t.returned = Some(position);
                    }
                    seen.set(t);
                }
                Ok(DebuggerCommand::StepInto)
            },
        );
        run(&engine, &self.ast);
        trace.get()
    }

    /// A call that went over the budget in its last operation (no operation came after to
    /// stop it) as the error it is.
    fn over_budget<T>(
        &self,
        result: Result<T, Box<EvalAltResult>>,
    ) -> Result<T, Box<EvalAltResult>> {
        match (result, self.meter.exceeded()) {
            (Ok(_), Some(_)) => Err(Box::new(EvalAltResult::ErrorTerminated(
                Dynamic::UNIT,
                Position::NONE,
            ))),
            (r, _) => r,
        }
    }

    /// Sets (or clears) the time this script's calls may take together from now on, until it
    /// is set again: a call still running when it is spent stops ([`Exceeded::Frame`]). The
    /// page gives each frame's advance such a budget, so that a slow script cannot hang it.
    pub fn set_frame_budget(&self, budget: Option<web_time::Duration>) {
        self.meter.set_frame_budget(budget);
    }

    /// Wall-clock time spent in this script's calls so far, its clones' included.
    pub fn wall_spent(&self) -> web_time::Duration {
        self.meter.wall_spent()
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
                EvalAltResult::ErrorTerminated(_, p) => {
                    let what = self.meter.exceeded().unwrap_or(Exceeded::Wall {
                        limit_ms: self.limits.wall_ms,
                    });
                    return (p, Failure::OverBudget(what));
                }
                EvalAltResult::ErrorStackOverflow(p) => {
                    return (
                        p,
                        Failure::TooDeep {
                            limit: self.limits.call_depth,
                        },
                    )
                }
                EvalAltResult::ErrorDataTooLarge(what, p) => {
                    return (p, Failure::TooLarge(what.to_lowercase()))
                }
                EvalAltResult::ErrorRuntime(ref value, p) => {
                    let message = match value.clone().into_immutable_string() {
                        Ok(s) => s.to_string(),
                        Err(_) => format!("the script threw {value}"),
                    };
                    return (p, Failure::Error(message));
                }
                EvalAltResult::ErrorPropertyNotFound(ref name, p)
                    if !crate::state::STATE_FIELDS.contains(&name.as_str()) =>
                {
                    return (
                        p,
                        Failure::Error(format!(
                            "Property not found: {name} ({})",
                            crate::calls::field_hint("s", name)
                        )),
                    );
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

/// One call of `control(s)`.
fn call(engine: &Engine, ast: &AST, s: Map) -> Result<Dynamic, Box<EvalAltResult>> {
    let options = CallFnOptions::new().eval_ast(false).rewind_scope(true);
    engine.call_fn_with_options::<Dynamic>(options, &mut Scope::new(), ast, CONTROL_FN, (s,))
}
