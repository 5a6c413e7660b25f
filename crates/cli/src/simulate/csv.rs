//! The `--csv` log: the session's columns, then the script's watched values (`watch(name,
//! value)`, `MatrixToRangeF`), one row per control sample.

use idlab_core::sim::Log;
use idlab_script::{watch_columns, WatchRow};

/// How close a log row's time and a call's time must be to be the same sample, s (the
/// session's own tolerance on a due sample).
const SAME_SAMPLE_S: f64 = 1e-9;

/// The log as CSV: the session's header and rows, and after them the watched values' columns
/// (`name` for a number, `name[i]` for a Vector, `name[i][j]` for a Matrix, in the order of
/// their first watch), each row's cells from the call at that row's time, empty where that
/// call did not watch the name.
pub(crate) fn text(log: &Log, watches: &[WatchRow]) -> String {
    let (header, cells) = watch_columns(watches);
    if header.is_empty() {
        return log.to_csv();
    }
    use core::fmt::Write;
    let mut s = log.header();
    for name in &header {
        s.push(',');
        s.push_str(name);
    }
    s.push('\n');
    let mut next = 0;
    for row in log.rows() {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v}");
        }
        let t = row[0];
        // The calls come in time order, as the rows do.
        while next < watches.len() && watches[next].t_s < t - SAME_SAMPLE_S {
            next += 1;
        }
        let call = (next < watches.len() && (watches[next].t_s - t).abs() <= SAME_SAMPLE_S)
            .then_some(&cells[next]);
        for k in 0..header.len() {
            s.push(',');
            if let Some(Some(v)) = call.map(|c| c[k]) {
                let _ = write!(s, "{v}");
            }
        }
        s.push('\n');
    }
    s
}
