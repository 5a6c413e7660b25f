//! The control-sample log: a ring of fixed-width rows (the CSV's columns), reserved once.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// The control-sample log: a ring of fixed-width rows, the CSV's columns.
#[derive(Debug, Clone)]
pub struct Log {
    n: usize,
    width: usize,
    capacity: usize,
    data: Vec<f64>,
    start: usize,
    len: usize,
}

impl Log {
    pub(super) fn new(n: usize, capacity: usize) -> Log {
        let width = 1 + 6 * n + 3;
        Log {
            n,
            width,
            capacity: capacity.max(1),
            // Reserved once, so that logging never allocates while the session runs.
            data: Vec::with_capacity(capacity.max(1) * width),
            start: 0,
            len: 0,
        }
    }

    /// The CSV header: `t,q1..qn,q_d1..q_dn,qd1..qdn,u1..un,V1..Vn,I1..In,pen_x,pen_y,pen_z`.
    pub fn header(&self) -> String {
        let mut h = String::from("t");
        for group in ["q", "q_d", "qd", "u", "V", "I"] {
            for k in 1..=self.n {
                h.push_str(&format!(",{group}{k}"));
            }
        }
        h.push_str(",pen_x,pen_y,pen_z");
        h
    }

    /// Values per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows kept.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is logged.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Row `i` (0 = oldest kept).
    pub fn row(&self, i: usize) -> &[f64] {
        let slot = (self.start + i) % self.capacity;
        &self.data[slot * self.width..(slot + 1) * self.width]
    }

    /// The rows, oldest first.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> + '_ {
        (0..self.len).map(move |i| self.row(i))
    }

    /// Forgets every row.
    pub fn clear(&mut self) {
        self.start = 0;
        self.len = 0;
    }

    /// Column index of a group's first joint: `q` 1, `q_d` 1 + n, `qd` 1 + 2n, `u` 1 + 3n,
    /// `V` 1 + 4n, `I` 1 + 5n, pen at 1 + 6n.
    pub fn column(&self, group: LogColumn) -> usize {
        let n = self.n;
        match group {
            LogColumn::Time => 0,
            LogColumn::Q => 1,
            LogColumn::QDesired => 1 + n,
            LogColumn::Qd => 1 + 2 * n,
            LogColumn::U => 1 + 3 * n,
            LogColumn::Voltage => 1 + 4 * n,
            LogColumn::Current => 1 + 5 * n,
            LogColumn::Pen => 1 + 6 * n,
        }
    }

    /// Claims the next row (the oldest one once full) and returns its slot.
    pub(super) fn push_index(&mut self) -> usize {
        let slot = if self.len < self.capacity {
            let slot = (self.start + self.len) % self.capacity;
            self.len += 1;
            slot
        } else {
            let slot = self.start;
            self.start = (self.start + 1) % self.capacity;
            slot
        };
        let end = (slot + 1) * self.width;
        if self.data.len() < end {
            self.data.resize(end, 0.0);
        }
        slot
    }

    pub(super) fn row_mut(&mut self, slot: usize) -> &mut [f64] {
        &mut self.data[slot * self.width..(slot + 1) * self.width]
    }

    /// The log as CSV text (header and one line per row).
    pub fn to_csv(&self) -> String {
        use core::fmt::Write;
        let mut s = self.header();
        s.push('\n');
        for row in self.rows() {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{v}");
            }
            s.push('\n');
        }
        s
    }
}

/// The column groups of the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogColumn {
    /// t, s.
    Time,
    /// Measured q.
    Q,
    /// q_d.
    QDesired,
    /// Measured qd.
    Qd,
    /// Joint-side actuator torque.
    U,
    /// Motor voltage.
    Voltage,
    /// Motor current.
    Current,
    /// Pen tip x, y, z.
    Pen,
}
