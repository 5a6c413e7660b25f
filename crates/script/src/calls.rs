//! The check before the run that every function a script calls exists, with that many
//! arguments: Rhai itself finds a missing function only when the call runs, which for a
//! branch taken at t = 3 s is too late to tell a student.

use std::collections::{BTreeMap, BTreeSet};

use rhai::{ASTNode, Engine, Expr, Position, Stmt, AST};

/// Functions the engine handles itself (keywords that look like calls).
const KEYWORD_FUNCTIONS: [&str; 9] = [
    "print",
    "debug",
    "type_of",
    "Fn",
    "call",
    "curry",
    "is_shared",
    "is_def_var",
    "is_def_fn",
];

/// A call to a function that does not exist.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UnknownCall {
    pub(crate) name: String,
    pub(crate) position: Position,
    pub(crate) message: String,
}

/// Every (name, arity) that a call may reach: the engine's native functions and the
/// script's own.
fn known_functions(engine: &Engine, ast: &AST) -> BTreeMap<String, BTreeSet<usize>> {
    let mut known: BTreeMap<String, BTreeSet<usize>> = BTreeMap::new();
    let native = engine.collect_fn_metadata(
        None,
        |info| Some((info.metadata.name.to_string(), info.metadata.num_params)),
        true,
    );
    for (name, arity) in native {
        known.entry(name).or_default().insert(arity);
    }
    for f in ast.iter_functions() {
        known
            .entry(f.name.to_string())
            .or_default()
            .insert(f.params.len());
    }
    known
}

/// The first call in `ast` to a function that neither the engine nor the script defines (or
/// not with that many arguments). Operators are left to the run (their types are dynamic),
/// and so are calls through a variable holding a function pointer.
pub(crate) fn first_unknown_call(engine: &Engine, ast: &AST) -> Option<UnknownCall> {
    let known = known_functions(engine, ast);
    let mut variables: BTreeSet<String> = ast
        .iter_functions()
        .flat_map(|f| f.params.iter().map(|p| p.to_string()).collect::<Vec<_>>())
        .collect();
    ast.walk(&mut |path: &[ASTNode]| {
        match path.last() {
            Some(ASTNode::Stmt(Stmt::Var(x, ..))) => {
                variables.insert(x.0.name.to_string());
            }
            Some(ASTNode::Expr(Expr::Variable(x, ..))) => {
                variables.insert(x.1.to_string());
            }
            _ => {}
        }
        true
    });
    let mut found = None;
    ast.walk(&mut |path: &[ASTNode]| {
        let (call, position, extra) = match path.last() {
            Some(ASTNode::Expr(Expr::FnCall(call, pos)))
            | Some(ASTNode::Stmt(Stmt::FnCall(call, pos))) => (call, *pos, 0),
            Some(ASTNode::Expr(Expr::MethodCall(call, pos))) => (call, *pos, 1),
            _ => return true,
        };
        let name = call.name.as_str();
        if call.is_operator_call()
            || KEYWORD_FUNCTIONS.contains(&name)
            || variables.contains(name)
            || name.starts_with("anon$")
        {
            return true;
        }
        let arity = call.args.len() + extra;
        let message = match known.get(name) {
            Some(arities) if arities.contains(&arity) => return true,
            Some(arities) => format!(
                "{name} takes {} argument(s), not {arity}",
                arities
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(" or ")
            ),
            None => format!("unknown function {name} (with {arity} argument(s))"),
        };
        found = Some(UnknownCall {
            name: name.to_string(),
            position,
            message,
        });
        false
    });
    found
}
