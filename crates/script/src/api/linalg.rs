//! `Vector` and `Matrix` in Rhai: operators, indexing, constructors and the guide's names.

use rhai::{Array, Dynamic, Engine, EvalAltResult, INT};

use crate::linalg::{check_size, Matrix, Vector};

/// A Rhai error from a message (Rhai adds the call's position).
pub(crate) fn fail(message: String) -> Box<EvalAltResult> {
    message.into()
}

type Res<T> = Result<T, Box<EvalAltResult>>;

/// A number (FLOAT or INT) as f64.
pub(crate) fn number(d: &Dynamic, what: &str) -> Res<f64> {
    if let Some(x) = d.clone().try_cast::<f64>() {
        Ok(x)
    } else if let Some(i) = d.clone().try_cast::<INT>() {
        Ok(i as f64)
    } else {
        Err(fail(format!(
            "{what} must be a number, got {}",
            d.type_name()
        )))
    }
}

/// A Vector, or an array of numbers, as a Vector.
pub(crate) fn to_vector(d: &Dynamic, what: &str) -> Res<Vector> {
    if let Some(v) = d.clone().try_cast::<Vector>() {
        return Ok(v);
    }
    if d.is_array() {
        let a = d.clone().cast::<Array>();
        check_size(what, a.len()).map_err(fail)?;
        let values = a
            .iter()
            .enumerate()
            .map(|(i, x)| number(x, &format!("{what}[{i}]")))
            .collect::<Res<Vec<f64>>>()?;
        return Ok(Vector(values));
    }
    Err(fail(format!(
        "{what} must be a Vector or an array of numbers, got {}",
        d.type_name()
    )))
}

fn size(n: INT, what: &str) -> Res<usize> {
    usize::try_from(n).map_err(|_| fail(format!("{what} must be >= 0, got {n}")))
}

/// A number type the scripts write: FLOAT or INT.
trait Num: Copy + Clone + Send + Sync + 'static {
    fn f(self) -> f64;
}
impl Num for f64 {
    fn f(self) -> f64 {
        self
    }
}
impl Num for INT {
    fn f(self) -> f64 {
        self as f64
    }
}

/// Number-with-vector and number-with-matrix operators for one number type.
fn register_scalar<N: Num>(engine: &mut Engine) {
    engine
        .register_fn("*", |k: N, v: Vector| v.scale(k.f()))
        .register_fn("*", |v: Vector, k: N| v.scale(k.f()))
        .register_fn("/", |v: Vector, k: N| v.scale(1.0 / k.f()))
        .register_fn("*", |k: N, m: Matrix| m.scale(k.f()))
        .register_fn("*", |m: Matrix, k: N| m.scale(k.f()))
        .register_fn("/", |m: Matrix, k: N| m.scale(1.0 / k.f()))
        .register_fn("MMult", |k: N, v: Vector| v.scale(k.f()))
        .register_fn("MMult", |k: N, m: Matrix| m.scale(k.f()))
        .register_indexer_set(|v: &mut Vector, i: INT, x: N| v.set(i, x.f()).map_err(fail));
}

/// Registers the types, their operators and functions.
pub(crate) fn register(engine: &mut Engine) {
    engine
        .register_type_with_name::<Vector>("Vector")
        .register_type_with_name::<Matrix>("Matrix");
    register_scalar::<f64>(engine);
    register_scalar::<INT>(engine);
    // Vector.
    engine
        .register_fn("+", |a: Vector, b: Vector| a.add(&b).map_err(fail))
        .register_fn("-", |a: Vector, b: Vector| a.sub(&b).map_err(fail))
        .register_fn("-", |a: Vector| a.scale(-1.0))
        .register_fn("+", |a: Vector| a)
        .register_fn("MAdd", |a: Vector, b: Vector| a.add(&b).map_err(fail))
        .register_fn("MSub", |a: Vector, b: Vector| a.sub(&b).map_err(fail))
        .register_fn("==", |a: Vector, b: Vector| a == b)
        .register_fn("!=", |a: Vector, b: Vector| a != b)
        .register_indexer_get(|v: &mut Vector, i: INT| v.get(i).map_err(fail))
        .register_fn("len", |v: &mut Vector| v.len() as INT)
        .register_fn("dot", |a: Vector, b: Vector| a.dot(&b).map_err(fail))
        .register_fn("norm", |v: Vector| v.norm())
        .register_fn("cross", |a: Vector, b: Vector| a.cross(&b).map_err(fail))
        .register_fn("to_array", |v: Vector| -> Array {
            v.0.into_iter().map(Dynamic::from_float).collect()
        })
        .register_fn("zeros", |n: INT| {
            Vector::zeros(size(n, "zeros(n)")?).map_err(fail)
        })
        .register_fn("to_string", |v: &mut Vector| v.to_string())
        .register_fn("to_debug", |v: &mut Vector| format!("vector({v})"));
    // vector(...): from an array, a Vector, or 1 to 6 numbers.
    engine
        .register_fn("vector", |a: Array| {
            to_vector(&Dynamic::from_array(a), "vector(a)")
        })
        .register_fn("vector", |v: Vector| v)
        .register_fn("vector", |a: Dynamic| numbers(&[a]))
        .register_fn("vector", |a: Dynamic, b: Dynamic| numbers(&[a, b]))
        .register_fn("vector", |a: Dynamic, b: Dynamic, c: Dynamic| {
            numbers(&[a, b, c])
        })
        .register_fn(
            "vector",
            |a: Dynamic, b: Dynamic, c: Dynamic, d: Dynamic| numbers(&[a, b, c, d]),
        )
        .register_fn(
            "vector",
            |a: Dynamic, b: Dynamic, c: Dynamic, d: Dynamic, e: Dynamic| numbers(&[a, b, c, d, e]),
        )
        .register_fn(
            "vector",
            |a: Dynamic, b: Dynamic, c: Dynamic, d: Dynamic, e: Dynamic, f: Dynamic| {
                numbers(&[a, b, c, d, e, f])
            },
        );
    // Matrix.
    engine
        .register_fn("+", |a: Matrix, b: Matrix| a.add(&b).map_err(fail))
        .register_fn("-", |a: Matrix, b: Matrix| a.sub(&b).map_err(fail))
        .register_fn("-", |a: Matrix| a.scale(-1.0))
        .register_fn("+", |a: Matrix| a)
        .register_fn("*", |a: Matrix, v: Vector| a.mul_vector(&v).map_err(fail))
        .register_fn("*", |a: Matrix, b: Matrix| a.mul_matrix(&b).map_err(fail))
        .register_fn("MAdd", |a: Matrix, b: Matrix| a.add(&b).map_err(fail))
        .register_fn("MSub", |a: Matrix, b: Matrix| a.sub(&b).map_err(fail))
        .register_fn("MMult", |a: Matrix, v: Vector| {
            a.mul_vector(&v).map_err(fail)
        })
        .register_fn("MMult", |a: Matrix, b: Matrix| {
            a.mul_matrix(&b).map_err(fail)
        })
        .register_fn("==", |a: Matrix, b: Matrix| a == b)
        .register_fn("!=", |a: Matrix, b: Matrix| a != b)
        .register_indexer_get_set(
            |m: &mut Matrix, i: INT| m.row(i).map_err(fail),
            |m: &mut Matrix, i: INT, row: Vector| m.set_row(i, &row).map_err(fail),
        )
        .register_fn("len", |m: &mut Matrix| m.rows() as INT)
        .register_fn("rows", |m: &mut Matrix| m.rows() as INT)
        .register_fn("cols", |m: &mut Matrix| m.cols() as INT)
        .register_fn("transpose", |m: Matrix| m.transpose())
        .register_fn("inverse", |m: Matrix| m.inverse().map_err(fail))
        .register_fn("diag", |v: Vector| Matrix::diag(&v).map_err(fail))
        .register_fn("diag", |a: Array| {
            Matrix::diag(&to_vector(&Dynamic::from_array(a), "diag(a)")?).map_err(fail)
        })
        .register_fn("diag", |m: Matrix| m.diagonal())
        .register_fn("identity", |n: INT| {
            Matrix::identity(size(n, "identity(n)")?).map_err(fail)
        })
        .register_fn("zeros", |r: INT, c: INT| {
            Matrix::zeros(size(r, "zeros(rows, cols)")?, size(c, "zeros(rows, cols)")?)
                .map_err(fail)
        })
        .register_fn("matrix", |rows: Array| {
            check_size("matrix(rows)", rows.len()).map_err(fail)?;
            let rows = rows
                .iter()
                .enumerate()
                .map(|(i, r)| to_vector(r, &format!("row {i}")).map(|v| v.0))
                .collect::<Res<Vec<_>>>()?;
            Matrix::from_rows(&rows).map_err(fail)
        })
        .register_fn("to_string", |m: &mut Matrix| m.to_string())
        .register_fn("to_debug", |m: &mut Matrix| format!("matrix({m})"));
}

fn numbers(values: &[Dynamic]) -> Res<Vector> {
    values
        .iter()
        .enumerate()
        .map(|(i, x)| number(x, &format!("vector(...)'s argument {}", i + 1)))
        .collect::<Res<Vec<f64>>>()
        .map(Vector)
}
