//! The check before the run that every function a script calls exists, with that many
//! arguments: Rhai itself finds a missing function only when the call runs, which for a
//! branch taken at t = 3 s is too late to tell a student.

use std::collections::{BTreeMap, BTreeSet};

use rhai::{ASTFlags, ASTNode, Engine, Expr, Position, Stmt, AST};

use crate::state::STATE_FIELDS;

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
            None => {
                let mut message = format!("unknown function {name} (with {arity} argument(s))");
                // The lab's Pascal ignores letter case; Rhai does not.
                if let Some(other) = known
                    .keys()
                    .find(|k| k.eq_ignore_ascii_case(name) && k.as_str() != name)
                {
                    message.push_str(&format!("; did you mean {other}? (Rhai minds letter case)"));
                }
                message
            }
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

/// Edit distance (Levenshtein) between two names.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = if ca == *cb {
                diagonal
            } else {
                1 + diagonal.min(above).min(row[j])
            };
            diagonal = above;
        }
    }
    row[b.len()]
}

/// The field of `s` closest to `name`, when it is close (a typo or another letter case):
/// compared without case first, then with.
pub(crate) fn closest_field(name: &str) -> Option<&'static str> {
    let lower = name.to_lowercase();
    STATE_FIELDS
        .iter()
        .map(|f| (distance(&lower, &f.to_lowercase()), distance(name, f), *f))
        .min_by_key(|(without_case, with_case, _)| (*without_case, *with_case))
        .filter(|(without_case, ..)| *without_case <= 2.min(name.chars().count()))
        .map(|(.., f)| f)
}

/// What a read of a field that `s` does not hold gets: the fields it holds, and the closest
/// one. `s` is the name control gives its parameter.
pub(crate) fn field_hint(s: &str, name: &str) -> String {
    let mut hint = String::new();
    if let Some(f) = closest_field(name) {
        hint.push_str(&format!("did you mean `{s}.{f}`? "));
    }
    hint.push_str(&format!("{s} holds {}", STATE_FIELDS.join(", ")));
    hint
}

/// A read of a field of control's parameter that the state does not hold.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UnknownField {
    pub(crate) name: String,
    pub(crate) position: Position,
    pub(crate) message: String,
}

/// The first `s.x` in `fn control(s)` whose `x` the state does not hold (nor the script
/// stores into `s` itself, `s.x = ...`). A control that declares or assigns its parameter
/// anew is left to the run.
pub(crate) fn first_unknown_field(ast: &AST, control: &str, param: &str) -> Option<UnknownField> {
    let body =
        ast.clone_functions_only_filtered(|_, _, _, name, arity| name == control && arity == 1);
    let is_param = |e: &Expr| matches!(e, Expr::Variable(x, ..) if x.1.as_str() == param);
    // The first property of `s.<this>...`.
    fn property(e: &Expr) -> Option<(String, Position)> {
        match e {
            Expr::Property(x, pos) => Some((x.2.to_string(), *pos)),
            Expr::Dot(x, _, _) | Expr::Index(x, _, _) => property(&x.lhs),
            _ => None,
        }
    }
    let mut stored = BTreeSet::new();
    let mut rebound = false;
    let mut reads = Vec::new();
    body.walk(&mut |path: &[ASTNode]| {
        match path.last() {
            Some(ASTNode::Stmt(Stmt::Var(x, ..))) if x.0.name.as_str() == param => rebound = true,
            Some(ASTNode::Stmt(Stmt::Assignment(x))) => {
                let lhs = &x.1.lhs;
                if is_param(lhs) {
                    rebound = true;
                }
                if let Expr::Dot(d, ..) = lhs {
                    if is_param(&d.lhs) {
                        if let Some((name, _)) = property(&d.rhs) {
                            stored.insert(name);
                        }
                    }
                }
            }
            Some(ASTNode::Expr(Expr::Dot(d, ..))) if is_param(&d.lhs) => {
                if let Some(read) = property(&d.rhs) {
                    reads.push(read);
                }
            }
            _ => {}
        }
        true
    });
    if rebound {
        return None;
    }
    reads
        .into_iter()
        .find(|(name, _)| !STATE_FIELDS.contains(&name.as_str()) && !stored.contains(name))
        .map(|(name, position)| UnknownField {
            message: format!("{param} has no field {name}: {}", field_hint(param, &name)),
            name,
            position,
        })
}

/// What the compiler lets pass but is most likely a mistake: an integer division of two
/// literals that is not exact (`7/10` is 0), and `^` (XOR in Rhai, not a power). Each with
/// its position, in the order of the text.
pub(crate) fn warnings(ast: &AST) -> Vec<(Position, String)> {
    let mut found = Vec::new();
    ast.walk(&mut |path: &[ASTNode]| {
        if let Some(ASTNode::Expr(Expr::FnCall(call, pos))) = path.last() {
            if !call.is_operator_call() {
                return true;
            }
            match (call.name.as_str(), &call.args[..]) {
                ("/", [Expr::IntegerConstant(a, at), Expr::IntegerConstant(b, _)]) => {
                    if let (Some(q), Some(r)) = (a.checked_div(*b), a.checked_rem(*b)) {
                        if r != 0 {
                            found.push((
                                *at,
                                format!("{a}/{b} is {q} in integer arithmetic; write {a}.0/{b}.0"),
                            ));
                        }
                    }
                }
                ("^", _) => found.push((
                    *pos,
                    String::from(
                        "`^` is XOR in Rhai (integers only), not a power: use `**` for \
                         powers, as in x ** 2",
                    ),
                )),
                _ => {}
            }
        }
        true
    });
    found.sort_by_key(|(p, _)| crate::script::line_col(*p));
    found
}

/// A variable that Rhai says is undefined inside a function but that the script declares at
/// its top level (which a function does not see): the message that says so and how to fix
/// it. `lenient` is the script compiled without strict variables.
pub(crate) fn top_level_variable(lenient: &AST, name: &str, at: Position) -> Option<String> {
    let constant = lenient.statements().iter().find_map(|stmt| match stmt {
        Stmt::Var(x, flags, _) if x.0.name.as_str() == name => {
            Some(flags.contains(ASTFlags::CONSTANT))
        }
        _ => None,
    })?;
    let at = crate::script::line_col(at);
    let function = lenient
        .iter_fn_def()
        .find(|f| {
            crate::script::line_col(f.body.start_position()) <= at
                && at <= crate::script::line_col(f.body.end_position())
        })
        .map_or_else(
            || String::from(crate::script::CONTROL_FN),
            |f| f.name.to_string(),
        );
    let what = if constant { "constant" } else { "variable" };
    let fix = if function == crate::script::CONTROL_FN {
        "write it inside control, or keep it in s.memory"
    } else {
        "write it inside that function, or pass it as a parameter"
    };
    Some(format!(
        "{name} is declared at the top level: a top-level {what} is not visible inside fn \
         {function}; {fix}"
    ))
}
