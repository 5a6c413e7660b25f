//! The scripts' `Vector` and `Matrix` of f64: plain row-major storage and the operations the
//! guide's formulas need, each checking its sizes and saying which ones disagree.

use core::fmt;

/// The most elements a script's vector or matrix may hold (a 100 x 100 matrix), so that
/// `zeros(1e9)` is an error, not an allocation of gigabytes.
pub const MAX_ELEMENTS: usize = 10_000;

/// A column vector of f64.
#[derive(Debug, PartialEq, Default)]
pub struct Vector(pub Vec<f64>);

/// A matrix of f64, stored row by row.
#[derive(Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

// Every operation below charges the script's budget (crate::budget) for its floating-point
// operations and the bytes of the value it makes; outside a script's call that costs nothing.
use crate::budget::charge;

/// Bytes of `n` numbers.
const fn bytes(n: usize) -> usize {
    8 * n
}

/// A copy (Rhai copies a value to pass it to a function) is charged as a new value.
impl Clone for Vector {
    fn clone(&self) -> Vector {
        crate::budget::copied(self.0.len());
        Vector(self.0.clone())
    }
}

impl Clone for Matrix {
    fn clone(&self) -> Matrix {
        crate::budget::copied(self.data.len());
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.clone(),
        }
    }
}

/// Checks a requested size against [`MAX_ELEMENTS`].
pub fn check_size(what: &str, elements: usize) -> Result<(), String> {
    if elements > MAX_ELEMENTS {
        Err(format!(
            "{what} would hold {elements} numbers, more than the {MAX_ELEMENTS} a script may make"
        ))
    } else {
        Ok(())
    }
}

impl Vector {
    /// `n` zeros.
    pub fn zeros(n: usize) -> Result<Vector, String> {
        check_size("zeros(n)", n)?;
        charge(n, bytes(n));
        Ok(Vector(vec![0.0; n]))
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True when the vector has no elements.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    fn same_len(&self, other: &Vector, op: &str) -> Result<(), String> {
        if self.len() == other.len() {
            Ok(())
        } else {
            Err(format!(
                "{op}: the vectors have {} and {} elements",
                self.len(),
                other.len()
            ))
        }
    }

    /// Element-wise a + b.
    pub fn add(&self, other: &Vector) -> Result<Vector, String> {
        self.same_len(other, "vector + vector")?;
        charge(self.len(), bytes(self.len()));
        Ok(Vector(
            self.0.iter().zip(&other.0).map(|(a, b)| a + b).collect(),
        ))
    }

    /// Element-wise a - b.
    pub fn sub(&self, other: &Vector) -> Result<Vector, String> {
        self.same_len(other, "vector - vector")?;
        charge(self.len(), bytes(self.len()));
        Ok(Vector(
            self.0.iter().zip(&other.0).map(|(a, b)| a - b).collect(),
        ))
    }

    /// k v.
    pub fn scale(&self, k: f64) -> Vector {
        charge(self.len(), bytes(self.len()));
        Vector(self.0.iter().map(|a| k * a).collect())
    }

    /// a . b.
    pub fn dot(&self, other: &Vector) -> Result<f64, String> {
        self.same_len(other, "dot(a, b)")?;
        charge(self.len(), 0);
        Ok(self.0.iter().zip(&other.0).map(|(a, b)| a * b).sum())
    }

    /// The Euclidean norm.
    pub fn norm(&self) -> f64 {
        charge(self.len(), 0);
        self.0.iter().map(|a| a * a).sum::<f64>().sqrt()
    }

    /// a x b of two 3-vectors.
    pub fn cross(&self, other: &Vector) -> Result<Vector, String> {
        match (&self.0[..], &other.0[..]) {
            ([a0, a1, a2], [b0, b1, b2]) => Ok(Vector(vec![
                a1 * b2 - a2 * b1,
                a2 * b0 - a0 * b2,
                a0 * b1 - a1 * b0,
            ])),
            _ => Err(format!(
                "cross(a, b) needs two 3-vectors, got {} and {} elements",
                self.len(),
                other.len()
            )),
        }
    }

    /// The element-wise (Hadamard) product a .* b.
    pub fn hadamard(&self, other: &Vector) -> Result<Vector, String> {
        self.same_len(other, "hadamard(a, b)")?;
        charge(self.len(), bytes(self.len()));
        Ok(Vector(
            self.0.iter().zip(&other.0).map(|(a, b)| a * b).collect(),
        ))
    }

    /// The vector as an n x 1 matrix (the lab's shape for a vector).
    pub fn to_column(&self) -> Matrix {
        charge(self.len(), bytes(self.len()));
        Matrix {
            rows: self.len(),
            cols: 1,
            data: self.0.clone(),
        }
    }

    /// Element `i`, or an error naming the length.
    pub fn get(&self, i: i64) -> Result<f64, String> {
        let k = index(i, self.len(), "vector")?;
        Ok(self.0[k])
    }

    /// Sets element `i`.
    pub fn set(&mut self, i: i64, value: f64) -> Result<(), String> {
        let k = index(i, self.len(), "vector")?;
        self.0[k] = value;
        Ok(())
    }
}

/// A script's index as a position, or an error naming the valid range.
fn index(i: i64, len: usize, what: &str) -> Result<usize, String> {
    usize::try_from(i)
        .ok()
        .filter(|&k| k < len)
        .ok_or_else(|| match len {
            0 => format!("index {i} of an empty {what}"),
            _ => format!("index {i} is outside the {what}'s 0..{}", len - 1),
        })
}

impl Matrix {
    /// A `rows` x `cols` matrix of zeros.
    pub fn zeros(rows: usize, cols: usize) -> Result<Matrix, String> {
        check_size("the matrix", rows.saturating_mul(cols))?;
        charge(rows * cols, bytes(rows * cols));
        Ok(Matrix {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        })
    }

    /// The `n` x `n` identity.
    pub fn identity(n: usize) -> Result<Matrix, String> {
        let mut m = Matrix::zeros(n, n)?;
        for k in 0..n {
            m.data[k * n + k] = 1.0;
        }
        Ok(m)
    }

    /// diag(v).
    pub fn diag(v: &Vector) -> Result<Matrix, String> {
        let n = v.len();
        let mut m = Matrix::zeros(n, n)?;
        for (k, x) in v.0.iter().enumerate() {
            m.data[k * n + k] = *x;
        }
        Ok(m)
    }

    /// A matrix from its rows, which must all have the same length.
    pub fn from_rows(rows: &[Vec<f64>]) -> Result<Matrix, String> {
        let cols = rows.first().map_or(0, Vec::len);
        if let Some((i, r)) = rows.iter().enumerate().find(|(_, r)| r.len() != cols) {
            return Err(format!(
                "matrix rows must have equal lengths: row 0 has {cols}, row {i} has {}",
                r.len()
            ));
        }
        let mut m = Matrix::zeros(rows.len(), cols)?;
        for (i, r) in rows.iter().enumerate() {
            m.data[i * cols..(i + 1) * cols].copy_from_slice(r);
        }
        Ok(m)
    }

    /// A matrix from an nalgebra matrix.
    pub fn from_nalgebra<R: nalgebra::Dim, C: nalgebra::Dim, S>(
        m: &nalgebra::Matrix<f64, R, C, S>,
    ) -> Matrix
    where
        S: nalgebra::RawStorage<f64, R, C>,
    {
        let (rows, cols) = m.shape();
        charge(rows * cols, bytes(rows * cols));
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(m[(i, j)]);
            }
        }
        Matrix { rows, cols, data }
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Element (i, j), 0-based, unchecked beyond the slice's own bounds check.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.cols + j]
    }

    /// Row `i` as a vector.
    pub fn row(&self, i: i64) -> Result<Vector, String> {
        let k = index(i, self.rows, "matrix's rows")?;
        charge(self.cols, bytes(self.cols));
        Ok(Vector(
            self.data[k * self.cols..(k + 1) * self.cols].to_vec(),
        ))
    }

    /// Sets row `i`.
    pub fn set_row(&mut self, i: i64, v: &Vector) -> Result<(), String> {
        let k = index(i, self.rows, "matrix's rows")?;
        if v.len() != self.cols {
            return Err(format!(
                "row {i} of a {}x{} matrix needs {} elements, got {}",
                self.rows,
                self.cols,
                self.cols,
                v.len()
            ));
        }
        self.data[k * self.cols..(k + 1) * self.cols].copy_from_slice(&v.0);
        Ok(())
    }

    /// An n x 1 matrix as a Vector (the lab's shape for a vector), or `None` for another
    /// shape.
    pub fn as_column(&self) -> Option<Vector> {
        (self.cols == 1).then(|| {
            charge(self.rows, bytes(self.rows));
            Vector(self.data.to_vec())
        })
    }

    /// Element (i, j) of a script's 0-based indices, or an error naming the shape.
    pub fn get(&self, i: i64, j: i64) -> Result<f64, String> {
        let (r, c) = self.cell(i, j)?;
        Ok(self.at(r, c))
    }

    /// Sets element (i, j), 0-based.
    pub fn set(&mut self, i: i64, j: i64, value: f64) -> Result<(), String> {
        let (r, c) = self.cell(i, j)?;
        self.data[r * self.cols + c] = value;
        Ok(())
    }

    fn cell(&self, i: i64, j: i64) -> Result<(usize, usize), String> {
        let inside = |k: i64, n: usize| usize::try_from(k).ok().filter(|&k| k < n);
        match (inside(i, self.rows), inside(j, self.cols)) {
            (Some(r), Some(c)) => Ok((r, c)),
            _ => Err(format!(
                "element ({i}, {j}) is outside the {}x{} matrix (rows 0..{}, columns 0..{})",
                self.rows,
                self.cols,
                self.rows as i64 - 1,
                self.cols as i64 - 1
            )),
        }
    }

    /// The element-wise (Hadamard) product of two matrices of one shape.
    pub fn hadamard(&self, other: &Matrix) -> Result<Matrix, String> {
        self.same_shape(other, "hadamard(a, b)")?;
        Ok(self.zip(other, |a, b| a * b))
    }

    /// The diagonal as a vector.
    pub fn diagonal(&self) -> Vector {
        let n = self.rows.min(self.cols);
        charge(n, bytes(n));
        Vector(
            (0..self.rows.min(self.cols))
                .map(|k| self.at(k, k))
                .collect(),
        )
    }

    fn same_shape(&self, other: &Matrix, op: &str) -> Result<(), String> {
        if self.rows == other.rows && self.cols == other.cols {
            Ok(())
        } else {
            Err(format!(
                "{op}: a {}x{} and a {}x{} matrix",
                self.rows, self.cols, other.rows, other.cols
            ))
        }
    }

    /// A + B.
    pub fn add(&self, other: &Matrix) -> Result<Matrix, String> {
        self.same_shape(other, "matrix + matrix")?;
        Ok(self.zip(other, |a, b| a + b))
    }

    /// A - B.
    pub fn sub(&self, other: &Matrix) -> Result<Matrix, String> {
        self.same_shape(other, "matrix - matrix")?;
        Ok(self.zip(other, |a, b| a - b))
    }

    fn zip(&self, other: &Matrix, f: impl Fn(f64, f64) -> f64) -> Matrix {
        charge(self.data.len(), bytes(self.data.len()));
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(a, b)| f(*a, *b))
                .collect(),
        }
    }

    /// k A.
    pub fn scale(&self, k: f64) -> Matrix {
        charge(self.data.len(), bytes(self.data.len()));
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|a| k * a).collect(),
        }
    }

    /// A v.
    pub fn mul_vector(&self, v: &Vector) -> Result<Vector, String> {
        if self.cols != v.len() {
            return Err(format!(
                "matrix * vector: a {}x{} matrix times a vector of {} elements",
                self.rows,
                self.cols,
                v.len()
            ));
        }
        charge(self.data.len(), bytes(self.rows));
        Ok(Vector(
            (0..self.rows)
                .map(|i| {
                    let row = &self.data[i * self.cols..(i + 1) * self.cols];
                    row.iter().zip(&v.0).map(|(a, b)| a * b).sum()
                })
                .collect(),
        ))
    }

    /// A B.
    pub fn mul_matrix(&self, other: &Matrix) -> Result<Matrix, String> {
        if self.cols != other.rows {
            return Err(format!(
                "matrix * matrix: a {}x{} times a {}x{} matrix",
                self.rows, self.cols, other.rows, other.cols
            ));
        }
        let mut m = Matrix::zeros(self.rows, other.cols)?;
        // A multiply-add counts one: n^3 for two n x n matrices.
        charge(self.rows * self.cols * other.cols, 0);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.at(i, k);
                for j in 0..other.cols {
                    m.data[i * other.cols + j] += a * other.at(k, j);
                }
            }
        }
        Ok(m)
    }

    /// A^T.
    pub fn transpose(&self) -> Matrix {
        charge(self.data.len(), bytes(self.data.len()));
        let mut data = Vec::with_capacity(self.data.len());
        for j in 0..self.cols {
            for i in 0..self.rows {
                data.push(self.at(i, j));
            }
        }
        Matrix {
            rows: self.cols,
            cols: self.rows,
            data,
        }
    }

    /// A^-1 by LU with partial pivoting, or an error for a non-square or singular matrix.
    pub fn inverse(&self) -> Result<Matrix, String> {
        if self.rows != self.cols {
            return Err(format!(
                "inverse(m) needs a square matrix, got {}x{}",
                self.rows, self.cols
            ));
        }
        let n = self.rows;
        // LU and the solve for n columns: about n^3 multiply-adds, and copies inside.
        charge(n * n * n, bytes(2 * n * n));
        let a = nalgebra::DMatrix::from_row_slice(n, n, &self.data);
        match a.try_inverse() {
            Some(inv) if inv.iter().all(|x| x.is_finite()) => Ok(Matrix::from_nalgebra(&inv)),
            _ => Err(format!("inverse(m): the {n}x{n} matrix is singular")),
        }
    }
}

/// What writing one number as text is charged, in flops (it takes about as long as 100 of
/// them).
const FORMAT_FLOPS: usize = 100;

/// Significant digits a script's printed numbers keep.
pub const PRINT_DIGITS: usize = 6;

/// `x` as a script prints it inside a Vector or a Matrix: at most [`PRINT_DIGITS`]
/// significant digits, trailing zeros dropped (`0.25`, `-1.5`, `3`), in scientific notation
/// below 1e-4 or from 1e6 on (`1.23457e-5`), `NaN`, `inf`, `-inf`.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return String::from("0");
    }
    if x.is_nan() {
        return String::from("NaN");
    }
    if x.is_infinite() {
        return String::from(if x > 0.0 { "inf" } else { "-inf" });
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        let magnitude = a.log10().floor() as i64;
        let decimals = usize::try_from(PRINT_DIGITS as i64 - 1 - magnitude).unwrap_or(0);
        let text = format!("{x:.decimals$}");
        trim_zeros(&text).to_string()
    } else {
        let text = format!("{x:.prec$e}", prec = PRINT_DIGITS - 1);
        match text.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim_zeros(mantissa)),
            None => text,
        }
    }
}

/// `1.500` -> `1.5`, `2.000` -> `2` (only after a decimal point).
fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

impl Matrix {
    /// The matrix as a script prints it: one row a line, the columns right-aligned, every
    /// line after the first indented by `indent` spaces (so that the rows line up under a
    /// prefix of that width): `[[1, 0],\n [0, 1]]`.
    pub fn to_text(&self, indent: usize) -> String {
        if self.rows == 0 {
            return String::from("[]");
        }
        charge(FORMAT_FLOPS * self.data.len(), 16 * self.data.len());
        let cells: Vec<String> = self.data.iter().map(|x| format_number(*x)).collect();
        let widths: Vec<usize> = (0..self.cols)
            .map(|j| {
                (0..self.rows)
                    .map(|i| cells[i * self.cols + j].chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut out = String::from("[");
        for i in 0..self.rows {
            if i > 0 {
                out.push_str(",\n");
                out.push_str(&" ".repeat(indent + 1));
            }
            out.push('[');
            for j in 0..self.cols {
                if j > 0 {
                    out.push_str(", ");
                }
                let cell = &cells[i * self.cols + j];
                out.push_str(&" ".repeat(widths[j] - cell.chars().count()));
                out.push_str(cell);
            }
            out.push(']');
        }
        out.push(']');
        out
    }
}

/// `[1, 2.5, -0.333333]`: each element by [`format_number`].
impl fmt::Display for Vector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        charge(FORMAT_FLOPS * self.0.len(), 16 * self.0.len());
        write!(f, "[")?;
        for (i, x) in self.0.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            f.write_str(&format_number(*x))?;
        }
        write!(f, "]")
    }
}

/// [`Matrix::to_text`] with no indent: one row a line.
impl fmt::Display for Matrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text(0))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn products_follow_the_definitions() {
        let a = Matrix::from_rows(&[vec![1.0, 2.0], vec![3.0, 4.0]]).unwrap();
        let v = Vector(vec![5.0, 6.0]);
        assert_eq!(a.mul_vector(&v).unwrap(), Vector(vec![17.0, 39.0]));
        let ab = a.mul_matrix(&a.transpose()).unwrap();
        assert_eq!(
            ab,
            Matrix::from_rows(&[vec![5.0, 11.0], vec![11.0, 25.0]]).unwrap()
        );
        let inv = a.inverse().unwrap();
        let i = a.mul_matrix(&inv).unwrap();
        for r in 0..2 {
            for c in 0..2 {
                let expected = if r == c { 1.0 } else { 0.0 };
                assert!((i.at(r, c) - expected).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn size_errors_name_the_sizes() {
        let a = Matrix::identity(3).unwrap();
        let e = a.mul_vector(&Vector(vec![1.0, 2.0])).unwrap_err();
        assert!(e.contains("3x3") && e.contains("2 elements"), "{e}");
        let singular = Matrix::zeros(2, 2).unwrap();
        assert!(singular.inverse().unwrap_err().contains("singular"));
        assert!(Vector::zeros(MAX_ELEMENTS + 1).is_err());
        assert!(Vector(vec![1.0]).get(1).unwrap_err().contains("0..0"));
    }
}
