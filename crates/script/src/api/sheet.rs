//! The SimTwo sheet's cells that idlab mirrors, by the lab's (row, col) coordinates
//! (`../shared/reference/simtwo-scara.md`, the sheet's layout): `RangeToMatrix(row, col, rows,
//! cols)` and `GetRCValue(row, col)` read them, `MatrixToRangeF(row, col, m, fmt)` writes the
//! r, aq, u (and M, C, B, phi) cells, which is `watch("r", m)` and so on. Any letter case, as
//! Pascal.
//!
//! The cells read are the call's state: (12..14, 10) wn, (12..14, 9) the set point, (10, 2)
//! the Vertical flag, (2..4, 8) the measured q (deg, deg, m), (12..14, 8) the measured pen,
//! (20..22, 8) the error q - q_d (deg, deg, m), (24..26, 7..9) M, (24..26, 10) phi,
//! (28..30, 7..9) C, (32..34, 7..9) B.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::{JointKind, Robot};
use rhai::{Dynamic, Engine, EvalAltResult, ImmutableString, INT};

use super::linalg::fail;
use super::model::ModelContext;
use super::watch::{record, WatchValue};
use crate::linalg::Matrix;
use crate::state::StateInput;

type Res<T> = Result<T, Box<EvalAltResult>>;

/// A rectangle of cells holding one quantity.
#[derive(Debug, Clone)]
struct Block {
    row: usize,
    col: usize,
    rows: usize,
    cols: usize,
    what: &'static str,
    /// Row by row.
    values: Vec<f64>,
}

impl Block {
    fn holds(&self, row: usize, col: usize) -> bool {
        (self.row..self.row + self.rows).contains(&row)
            && (self.col..self.col + self.cols).contains(&col)
    }

    fn at(&self, row: usize, col: usize) -> f64 {
        self.values[(row - self.row) * self.cols + (col - self.col)]
    }

    /// `(12..14, 10) wn`.
    fn describe(&self) -> String {
        let span = |start: usize, len: usize| {
            if len == 1 {
                start.to_string()
            } else {
                format!("{start}..{}", start + len - 1)
            }
        };
        format!(
            "({}, {}) {}",
            span(self.row, self.rows),
            span(self.col, self.cols),
            self.what
        )
    }
}

/// The cells the script writes: (row, col) of the top-left cell, the watched name, and
/// whether the block is a column (n x 1) or square (n x n).
const WRITTEN: [(usize, usize, &str, bool); 7] = [
    (16, 8, "r", true),
    (16, 9, "aq", true),
    (16, 10, "u", true),
    (24, 7, "M", false),
    (24, 10, "phi", true),
    (28, 7, "C", false),
    (32, 7, "B", false),
];

/// The sheet as the current call sees it.
#[derive(Debug, Default)]
pub(crate) struct Sheet {
    blocks: Vec<Block>,
}

fn column(row: usize, col: usize, what: &'static str, values: &[f64]) -> Block {
    Block {
        row,
        col,
        rows: values.len(),
        cols: 1,
        what,
        values: values.to_vec(),
    }
}

fn square(row: usize, col: usize, what: &'static str, m: &Matrix) -> Block {
    Block {
        row,
        col,
        rows: m.rows(),
        cols: m.cols(),
        what,
        values: (0..m.rows())
            .flat_map(|i| (0..m.cols()).map(move |j| (i, j)))
            .map(|(i, j)| m.at(i, j))
            .collect(),
    }
}

impl Sheet {
    /// The cells of one call: the state the runner gives `control(s)`.
    pub(crate) fn fill(&mut self, robot: &Robot, input: &StateInput) {
        // The sheet shows revolute joints in degrees, the pen axis in metres.
        let shown = |k: usize, x: f64| match robot.links().get(k).map(|l| l.joint) {
            Some(JointKind::Revolute) => x.to_degrees(),
            _ => x,
        };
        let q_shown: Vec<f64> = input
            .q
            .iter()
            .enumerate()
            .map(|(k, x)| shown(k, *x))
            .collect();
        let error: Vec<f64> = input
            .q
            .iter()
            .zip(&input.reference.q)
            .enumerate()
            .map(|(k, (q, q_d))| shown(k, q - q_d))
            .collect();
        let m = input.model;
        let phi = m.phi.as_slice().to_vec();
        self.blocks = vec![
            column(
                10,
                2,
                "Vertical (1 for the vertical SCARA, else 0)",
                &[if input.vertical { 1.0 } else { 0.0 }],
            ),
            column(2, 8, "measured q (deg, deg, m)", &q_shown),
            column(
                12,
                8,
                "measured pen x, y, z (m)",
                &m.tool_position().as_slice()[..3],
            ),
            column(12, 9, "set point X, Y, Z (m)", &input.reference.x),
            column(12, 10, "wn (rad/s)", input.wn),
            column(20, 8, "error q - q_d (deg, deg, m)", &error),
            square(24, 7, "M", &Matrix::from_nalgebra(&m.m)),
            column(24, 10, "phi", &phi),
            square(28, 7, "C", &Matrix::from_nalgebra(&m.c)),
            square(32, 7, "B", &Matrix::from_nalgebra(&m.b)),
        ];
    }

    fn listing(&self) -> String {
        self.blocks
            .iter()
            .map(Block::describe)
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn cell(&self, call: &str, row: usize, col: usize) -> Res<f64> {
        if self.blocks.is_empty() {
            return Err(fail(format!(
                "{call}: the sheet's cells hold the state of a call: read them inside fn \
                 control(s), not at the script's top level"
            )));
        }
        if let Some(b) = self.blocks.iter().find(|b| b.holds(row, col)) {
            return Ok(b.at(row, col));
        }
        if let Some((.., name, _)) = WRITTEN
            .iter()
            .find(|(r, c, ..)| *c == col && (*r..*r + 3).contains(&row))
        {
            return Err(fail(format!(
                "{call}: cell ({row}, {col}) is {name}, which the script writes \
                 (MatrixToRangeF or watch); idlab does not read it back: keep the value in a \
                 variable"
            )));
        }
        Err(fail(format!(
            "{call}: cell ({row}, {col}) is not one that idlab's sheet mirrors; the cells read \
             are {}",
            self.listing()
        )))
    }
}

fn index(x: INT, what: &str) -> Res<usize> {
    usize::try_from(x)
        .ok()
        .filter(|x| (1..=1000).contains(x))
        .ok_or_else(|| fail(format!("{what} is a sheet coordinate from 1, got {x}")))
}

/// `RangeToMatrix(row, col, rows, cols)`: the cells as a rows x cols Matrix.
fn range_to_matrix(
    ctx: &Rc<RefCell<ModelContext>>,
    r: INT,
    c: INT,
    rows: INT,
    cols: INT,
) -> Res<Matrix> {
    let call = format!("RangeToMatrix({r}, {c}, {rows}, {cols})");
    let (row, col) = (index(r, "row")?, index(c, "col")?);
    let size = |x: INT, what: &str| {
        usize::try_from(x)
            .ok()
            .filter(|x| (1..=10).contains(x))
            .ok_or_else(|| fail(format!("{call}: {what} is 1 to 10, got {x}")))
    };
    let (rows, cols) = (size(rows, "rows")?, size(cols, "cols")?);
    let ctx = ctx.borrow();
    let values = (0..rows)
        .map(|i| {
            (0..cols)
                .map(|j| ctx.sheet.cell(&call, row + i, col + j))
                .collect::<Res<Vec<f64>>>()
        })
        .collect::<Res<Vec<Vec<f64>>>>()?;
    Matrix::from_rows(&values).map_err(fail)
}

/// `MatrixToRangeF(row, col, m, fmt)`: writes one of the script's blocks, as `watch`.
fn matrix_to_range(
    ctx: &Rc<RefCell<ModelContext>>,
    r: INT,
    c: INT,
    m: &Dynamic,
    call: &str,
) -> Res<()> {
    let Some((.., name, is_column)) = WRITTEN
        .iter()
        .find(|(row, col, ..)| INT::try_from(*row) == Ok(r) && INT::try_from(*col) == Ok(c))
    else {
        let cells = WRITTEN
            .iter()
            .map(|(row, col, name, _)| format!("({row}, {col}) {name}"))
            .collect::<Vec<_>>()
            .join(", ");
        return Err(fail(format!(
            "{call}({r}, {c}, ...): idlab's sheet takes the script's r, aq, u (and M, phi, C, \
             B) at their first cell: {cells}"
        )));
    };
    let value = WatchValue::from_dynamic(m).map_err(|e| fail(format!("{call}: {e}")))?;
    let fits = match &value {
        WatchValue::Vector(_) => *is_column,
        WatchValue::Matrix { rows, cols, .. } => !is_column && rows == cols,
        WatchValue::Number(_) => false,
    };
    if !fits {
        return Err(fail(format!(
            "{call}({r}, {c}, ...): the cells of {name} hold {}, not {}",
            if *is_column {
                "a column (a Vector or an n x 1 Matrix)"
            } else {
                "a square Matrix"
            },
            value.shape()
        )));
    }
    record(ctx, name, m)
}

/// The spellings of each name (Pascal ignores case, Rhai does not).
const RANGE_TO_MATRIX: [&str; 4] = [
    "RangeToMatrix",
    "Rangetomatrix",
    "rangetomatrix",
    "RANGETOMATRIX",
];
const MATRIX_TO_RANGE_F: [&str; 5] = [
    "MatrixToRangeF",
    "MatrixToRangef",
    "Matrixtorangef",
    "matrixtorangef",
    "MATRIXTORANGEF",
];
const MATRIX_TO_RANGE: [&str; 4] = [
    "MatrixToRange",
    "Matrixtorange",
    "matrixtorange",
    "MATRIXTORANGE",
];
const GET_RC_VALUE: [&str; 5] = [
    "GetRCValue",
    "GetRcValue",
    "Getrcvalue",
    "getrcvalue",
    "GETRCVALUE",
];

/// Registers the sheet's functions over `ctx`.
pub(crate) fn register(engine: &mut Engine, ctx: &Rc<RefCell<ModelContext>>) {
    for name in RANGE_TO_MATRIX {
        let c = ctx.clone();
        engine.register_fn(name, move |r: INT, col: INT, rows: INT, cols: INT| {
            range_to_matrix(&c, r, col, rows, cols)
        });
    }
    for name in MATRIX_TO_RANGE_F {
        let c = ctx.clone();
        engine.register_fn(
            name,
            move |r: INT, col: INT, m: Dynamic, _format: ImmutableString| {
                matrix_to_range(&c, r, col, &m, "MatrixToRangeF")
            },
        );
    }
    for name in MATRIX_TO_RANGE {
        let c = ctx.clone();
        engine.register_fn(name, move |r: INT, col: INT, m: Dynamic| {
            matrix_to_range(&c, r, col, &m, "MatrixToRange")
        });
    }
    for name in GET_RC_VALUE {
        let c = ctx.clone();
        engine.register_fn(name, move |r: INT, col: INT| -> Res<f64> {
            let call = format!("GetRCValue({r}, {col})");
            let (row, column) = (index(r, "row")?, index(col, "col")?);
            let value = c.borrow().sheet.cell(&call, row, column);
            value
        });
    }
}
