//! Where a NaN or an infinity came from: a call whose command is not finite runs again in an
//! engine whose divisions check their result, so that the message names the division that
//! first made one from finite numbers (`x / (1/2)` divides by the integer 0), not control's last
//! line. Only that replay pays for the checks: the engine that runs the script keeps Rhai's
//! fast built-in operators.

use std::cell::RefCell;
use std::rc::Rc;

use rhai::{CallFnOptions, Dynamic, Engine, EvalAltResult, Map, Position, Scope, INT};

use super::linalg::fail;
use super::model::ModelContext;
use crate::linalg::{Matrix, Vector};
use crate::Limits;

/// What the checking divisions raise, so that their error is told from any other.
const MARK: &str = "idlab:division:";

type Res<T> = Result<T, Box<EvalAltResult>>;

fn check(a: f64, b: f64, q: f64) -> Res<f64> {
    if a.is_finite() && b.is_finite() && !q.is_finite() {
        Err(fail(format!(
            "{MARK}{} / {} = {q}",
            crate::linalg::format_number(a),
            crate::linalg::format_number(b)
        )))
    } else {
        Ok(q)
    }
}

fn check_all(finite_before: bool, k: f64, values: &[f64], what: &str) -> Res<()> {
    if finite_before && k.is_finite() && values.iter().any(|x| !x.is_finite()) {
        Err(fail(format!(
            "{MARK}{what} / {} holds {}",
            crate::linalg::format_number(k),
            values
                .iter()
                .find(|x| !x.is_finite())
                .copied()
                .unwrap_or(f64::NAN)
        )))
    } else {
        Ok(())
    }
}

fn vector_div(v: Vector, k: f64) -> Res<Vector> {
    let finite = v.0.iter().all(|x| x.is_finite());
    let out = v.scale(1.0 / k);
    check_all(finite, k, &out.0, "Vector")?;
    Ok(out)
}

fn matrix_div(m: Matrix, k: f64) -> Res<Matrix> {
    let finite = (0..m.rows()).all(|i| (0..m.cols()).all(|j| m.at(i, j).is_finite()));
    let out = m.scale(1.0 / k);
    let values: Vec<f64> = (0..out.rows())
        .flat_map(|i| (0..out.cols()).map(move |j| (i, j)))
        .map(|(i, j)| out.at(i, j))
        .collect();
    check_all(finite, k, &values, "Matrix")?;
    Ok(out)
}

/// The checking divisions, over the engine's own.
fn register(engine: &mut Engine) {
    engine.set_fast_operators(false);
    engine
        .register_fn("/", |a: f64, b: f64| check(a, b, a / b))
        .register_fn("/", |a: f64, b: INT| check(a, b as f64, a / b as f64))
        .register_fn("/", |a: INT, b: f64| check(a as f64, b, a as f64 / b))
        .register_fn("/=", |a: &mut f64, b: f64| -> Res<()> {
            *a = check(*a, b, *a / b)?;
            Ok(())
        })
        .register_fn("/=", |a: &mut f64, b: INT| -> Res<()> {
            *a = check(*a, b as f64, *a / b as f64)?;
            Ok(())
        })
        .register_fn("/", |v: Vector, k: f64| vector_div(v, k))
        .register_fn("/", |v: Vector, k: INT| vector_div(v, k as f64))
        .register_fn("/", |m: Matrix, k: f64| matrix_div(m, k))
        .register_fn("/", |m: Matrix, k: INT| matrix_div(m, k as f64));
}

/// Runs `control(s)` of `source` again with checking divisions: the position of the first
/// division that made a NaN or an infinity from finite numbers, and what it gave; `None` when
/// no division did (the value came from elsewhere: `sqrt(-1.0)`, a NaN in s.memory).
pub(crate) fn first_non_finite(
    limits: &Limits,
    ctx: &Rc<RefCell<ModelContext>>,
    source: &str,
    s: Map,
) -> Option<(Position, String)> {
    let mut engine = crate::api::engine(limits, ctx);
    register(&mut engine);
    let ast = engine.compile(source).ok()?;
    // The top-level statements (functions' constants are in the script's own text).
    let options = CallFnOptions::new().eval_ast(false).rewind_scope(true);
    let result = engine.call_fn_with_options::<Dynamic>(
        options,
        &mut Scope::new(),
        &ast,
        crate::script::CONTROL_FN,
        (s,),
    );
    let mut e = *result.err()?;
    loop {
        match e {
            EvalAltResult::ErrorInFunctionCall(_, _, inner, _) => e = *inner,
            EvalAltResult::ErrorRuntime(ref value, p) => {
                let text = value.clone().into_immutable_string().ok()?;
                return text
                    .strip_prefix(MARK)
                    .map(|message| (p, message.to_string()));
            }
            _ => return None,
        }
    }
}
