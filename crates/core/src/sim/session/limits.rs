//! Joint limits as hard stops, and the check that the state is still physical.

use alloc::format;

use super::Session;
use crate::sim::{SessionError, DIVERGED_POSITION, DIVERGED_SPEED};

impl Session {
    /// Joint limits are hard, inelastic stops (the table under the pen, for one): a joint past
    /// a limit is put back on it and loses the speed that pushed it there.
    pub(super) fn stop_at_limits(&mut self) {
        for (k, link) in self.plant.links().iter().enumerate() {
            if let Some(lim) = link.limits {
                if self.q[k] > lim.max {
                    self.q[k] = lim.max;
                    self.qd[k] = self.qd[k].min(0.0);
                } else if self.q[k] < lim.min {
                    self.q[k] = lim.min;
                    self.qd[k] = self.qd[k].max(0.0);
                }
            }
        }
    }

    /// An error naming the first joint whose position or speed is not finite or beyond the
    /// divergence bounds.
    pub(super) fn check_state(&self) -> Result<(), SessionError> {
        // Every step's case first: all within the bounds (a NaN fails the comparison).
        let within = self
            .q
            .iter()
            .zip(&self.qd)
            .all(|(q, v)| q.abs() <= DIVERGED_POSITION && v.abs() <= DIVERGED_SPEED);
        if within {
            return Ok(());
        }
        for k in 0..self.q.len() {
            let (q, v) = (self.q[k], self.qd[k]);
            let what = if !q.is_finite() {
                Some(format!("position is {q}"))
            } else if !v.is_finite() {
                Some(format!("speed is {v}"))
            } else if v.abs() > DIVERGED_SPEED {
                Some(format!("speed {v:.3e} is beyond {DIVERGED_SPEED:e}"))
            } else if q.abs() > DIVERGED_POSITION {
                Some(format!("position {q:.3e} is beyond {DIVERGED_POSITION:e}"))
            } else {
                None
            };
            if let Some(what) = what {
                return Err(SessionError::Diverged {
                    joint: k + 1,
                    t_s: self.t_s,
                    what,
                });
            }
        }
        Ok(())
    }
}
