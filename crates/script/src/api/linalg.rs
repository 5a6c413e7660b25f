//! `Vector` and `Matrix` in Rhai: operators, indexing, constructors and the guide's names.

use rhai::{Array, Dynamic, Engine, EvalAltResult, FloatWrapper, ImmutableString, INT};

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
    if let Some(v) = d.clone().try_cast::<Matrix>().and_then(|m| m.as_column()) {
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
        .register_indexer_set(|v: &mut Vector, i: INT, x: N| v.set(i, x.f()).map_err(fail));
    for name in MMULT {
        engine
            .register_fn(name, |k: N, v: Vector| v.scale(k.f()))
            .register_fn(name, |k: N, m: Matrix| m.scale(k.f()));
    }
    for name in MMULTREAL {
        engine
            .register_fn(name, |m: Matrix, k: N| m.scale(k.f()))
            .register_fn(name, |v: Vector, k: N| v.scale(k.f()))
            .register_fn(name, |k: N, m: Matrix| m.scale(k.f()))
            .register_fn(name, |k: N, v: Vector| v.scale(k.f()));
    }
    for name in MSETV {
        engine
            .register_fn(name, |m: &mut Matrix, i: INT, j: INT, x: N| {
                m.set(i, j, x.f()).map_err(fail)
            })
            .register_fn(name, |v: &mut Vector, i: INT, j: INT, x: N| {
                column_index(v, i, j)?;
                v.set(i, x.f()).map_err(fail)
            });
    }
}

/// The lab's SimTwo names in the spellings its code uses (Pascal ignores letter case, Rhai
/// does not): each one's seed spellings, all lower case and all upper case.
const MADD: [&str; 4] = ["MAdd", "Madd", "madd", "MADD"];
const MSUB: [&str; 4] = ["MSub", "Msub", "msub", "MSUB"];
const MMULT: [&str; 4] = ["MMult", "Mmult", "mmult", "MMULT"];
const MZEROS: [&str; 4] = ["Mzeros", "MZeros", "mzeros", "MZEROS"];
const MEYE: [&str; 4] = ["Meye", "MEye", "meye", "MEYE"];
const MTRAN: [&str; 4] = ["MTran", "Mtran", "mtran", "MTRAN"];
const MMULTREAL: [&str; 5] = [
    "MMultReal",
    "MMultreal",
    "Mmultreal",
    "mmultreal",
    "MMULTREAL",
];
const MGETV: [&str; 5] = ["MGetV", "Mgetv", "MGetv", "mgetv", "MGETV"];
const MSETV: [&str; 5] = ["MSetV", "Msetv", "MSetv", "msetv", "MSETV"];

/// A Vector read as the lab's n x 1 matrix: element (i, j) needs j = 0.
fn column_index(v: &Vector, i: INT, j: INT) -> Res<()> {
    if j == 0 {
        Ok(())
    } else {
        Err(fail(format!(
            "element ({i}, {j}) of a vector of {} elements: a Vector is an n x 1 column, its \
             column is 0",
            v.len()
        )))
    }
}

/// A Vector and an n x 1 Matrix as one Vector (the lab keeps its vectors as n x 1 matrices).
fn column(m: &Matrix, v: &Vector, op: &str) -> Res<Vector> {
    match m.as_column() {
        Some(c) if c.len() == v.len() => Ok(c),
        _ => Err(fail(format!(
            "{op}: a {}x{} matrix and a vector of {} elements (a Vector is an n x 1 column)",
            m.rows(),
            m.cols(),
            v.len()
        ))),
    }
}

/// `^` is XOR in Rhai, on integers only: a power written `x^2` gets this.
const POWER_HINT: &str =
    "`^` is not a power in Rhai (it is XOR, on integers): use `**` for powers, as in x ** 2";

/// What `Vector * Vector` means to write instead.
const VECTOR_PRODUCT_HINT: &str = "Vector * Vector is not defined: element-wise: use \
     hadamard(a, b) or diag(a) * b; dot product: dot(a, b)";

/// `text + x` for a number, Vector or Matrix: the text and the value as `print` writes it; a
/// Matrix's rows line up under its first one.
fn register_strings(engine: &mut Engine) {
    engine
        .register_fn("+", |s: ImmutableString, x: f64| {
            format!("{s}{}", FloatWrapper::new(x))
        })
        .register_fn("+", |x: f64, s: ImmutableString| {
            format!("{}{s}", FloatWrapper::new(x))
        })
        .register_fn("+", |s: ImmutableString, x: INT| format!("{s}{x}"))
        .register_fn("+", |x: INT, s: ImmutableString| format!("{x}{s}"))
        .register_fn("+", |s: ImmutableString, x: bool| format!("{s}{x}"))
        .register_fn("+", |x: bool, s: ImmutableString| format!("{x}{s}"))
        .register_fn("+", |s: ImmutableString, v: Vector| format!("{s}{v}"))
        .register_fn("+", |v: Vector, s: ImmutableString| format!("{v}{s}"))
        .register_fn("+", |s: ImmutableString, m: Matrix| {
            let indent = s.rsplit('\n').next().map_or(0, |l| l.chars().count());
            format!("{s}{}", m.to_text(indent))
        })
        .register_fn("+", |m: Matrix, s: ImmutableString| format!("{m}{s}"));
}

/// The lab's hints, raised where Rhai would only say `Function not found`.
fn register_hints(engine: &mut Engine) {
    engine
        .register_fn("^", |_: f64, _: INT| -> Res<f64> {
            Err(fail(POWER_HINT.into()))
        })
        .register_fn("^", |_: f64, _: f64| -> Res<f64> {
            Err(fail(POWER_HINT.into()))
        })
        .register_fn("^", |_: INT, _: f64| -> Res<f64> {
            Err(fail(POWER_HINT.into()))
        })
        .register_fn("*", |_: Vector, _: Vector| -> Res<Vector> {
            Err(fail(VECTOR_PRODUCT_HINT.into()))
        })
        .register_fn("*", |_: Vector, _: Matrix| -> Res<Vector> {
            Err(fail(String::from(
                "Vector * Matrix is not defined (a Vector is a column): write m * v, or \
                 transpose(m) * v",
            )))
        });
}

/// The lab's SimTwo matrix functions by their names, and a Vector and an n x 1 Matrix mixed.
fn register_pascal(engine: &mut Engine) {
    for name in MADD {
        engine
            .register_fn(name, |a: Vector, b: Vector| a.add(&b).map_err(fail))
            .register_fn(name, |a: Matrix, b: Matrix| a.add(&b).map_err(fail))
            .register_fn(name, |a: Matrix, b: Vector| {
                column(&a, &b, "MAdd(a, b)")?.add(&b).map_err(fail)
            })
            .register_fn(name, |a: Vector, b: Matrix| {
                a.add(&column(&b, &a, "MAdd(a, b)")?).map_err(fail)
            });
    }
    for name in MSUB {
        engine
            .register_fn(name, |a: Vector, b: Vector| a.sub(&b).map_err(fail))
            .register_fn(name, |a: Matrix, b: Matrix| a.sub(&b).map_err(fail))
            .register_fn(name, |a: Matrix, b: Vector| {
                column(&a, &b, "MSub(a, b)")?.sub(&b).map_err(fail)
            })
            .register_fn(name, |a: Vector, b: Matrix| {
                a.sub(&column(&b, &a, "MSub(a, b)")?).map_err(fail)
            });
    }
    for name in MMULT {
        engine
            .register_fn(name, |a: Matrix, v: Vector| a.mul_vector(&v).map_err(fail))
            .register_fn(name, |a: Matrix, b: Matrix| a.mul_matrix(&b).map_err(fail))
            .register_fn(name, |a: Vector, b: Matrix| {
                a.to_column().mul_matrix(&b).map_err(fail)
            });
    }
    for name in MZEROS {
        engine.register_fn(name, |r: INT, c: INT| {
            Matrix::zeros(
                size(r, "Mzeros(rows, cols)")?,
                size(c, "Mzeros(rows, cols)")?,
            )
            .map_err(fail)
        });
    }
    for name in MEYE {
        engine.register_fn(name, |n: INT| {
            Matrix::identity(size(n, "Meye(n)")?).map_err(fail)
        });
    }
    for name in MTRAN {
        engine
            .register_fn(name, |m: Matrix| m.transpose())
            .register_fn(name, |v: Vector| v.to_column().transpose());
    }
    for name in MGETV {
        engine
            .register_fn(name, |m: &mut Matrix, i: INT, j: INT| {
                m.get(i, j).map_err(fail)
            })
            .register_fn(name, |v: &mut Vector, i: INT, j: INT| {
                column_index(v, i, j)?;
                v.get(i).map_err(fail)
            });
    }
    engine
        .register_fn("+", |a: Matrix, b: Vector| {
            column(&a, &b, "matrix + vector")?.add(&b).map_err(fail)
        })
        .register_fn("+", |a: Vector, b: Matrix| {
            a.add(&column(&b, &a, "vector + matrix")?).map_err(fail)
        })
        .register_fn("-", |a: Matrix, b: Vector| {
            column(&a, &b, "matrix - vector")?.sub(&b).map_err(fail)
        })
        .register_fn("-", |a: Vector, b: Matrix| {
            a.sub(&column(&b, &a, "vector - matrix")?).map_err(fail)
        });
}

/// Registers the types, their operators and functions.
pub(crate) fn register(engine: &mut Engine) {
    engine
        .register_type_with_name::<Vector>("Vector")
        .register_type_with_name::<Matrix>("Matrix");
    register_scalar::<f64>(engine);
    register_scalar::<INT>(engine);
    register_strings(engine);
    register_hints(engine);
    register_pascal(engine);
    // Vector.
    engine
        .register_fn("+", |a: Vector, b: Vector| a.add(&b).map_err(fail))
        .register_fn("-", |a: Vector, b: Vector| a.sub(&b).map_err(fail))
        .register_fn("-", |a: Vector| a.scale(-1.0))
        .register_fn("+", |a: Vector| a)
        .register_fn("==", |a: Vector, b: Vector| a == b)
        .register_fn("!=", |a: Vector, b: Vector| a != b)
        .register_indexer_get(|v: &mut Vector, i: INT| v.get(i).map_err(fail))
        .register_fn("len", |v: &mut Vector| v.len() as INT)
        .register_fn("dot", |a: Vector, b: Vector| a.dot(&b).map_err(fail))
        .register_fn("norm", |v: Vector| v.norm())
        .register_fn("cross", |a: Vector, b: Vector| a.cross(&b).map_err(fail))
        .register_fn("hadamard", |a: Vector, b: Vector| {
            a.hadamard(&b).map_err(fail)
        })
        .register_fn("hadamard", |a: Matrix, b: Matrix| {
            a.hadamard(&b).map_err(fail)
        })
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
        .register_fn("to_debug", |m: &mut Matrix| {
            format!("matrix({})", m.to_text(7))
        });
}

fn numbers(values: &[Dynamic]) -> Res<Vector> {
    values
        .iter()
        .enumerate()
        .map(|(i, x)| number(x, &format!("vector(...)'s argument {}", i + 1)))
        .collect::<Res<Vec<f64>>>()
        .map(Vector)
}
