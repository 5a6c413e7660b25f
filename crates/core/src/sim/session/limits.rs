//! Joint limits as hard stops, and the check that the state is still physical.

use alloc::format;

use super::Session;
use crate::algorithm::Len;
use crate::sim::{SessionError, DIVERGED_POSITION, DIVERGED_SPEED};

impl Session {
    /// Joint limits are hard, inelastic stops (the table under the pen, for one): a joint past
    /// a limit is put back on it and loses the speed that pushed it there.
    /// For n = `len` joints (the step's, unrolled for short chains).
    #[inline(always)]
    pub(super) fn stop_at_limits<L: Len>(&mut self, len: L) {
        let n = len.get();
        let (links, q, qd) = (
            &self.plant.links()[..n],
            &mut self.q[..n],
            &mut self.qd[..n],
        );
        for k in 0..n {
            if let Some(lim) = links[k].limits {
                if q[k] > lim.max {
                    q[k] = lim.max;
                    qd[k] = qd[k].min(0.0);
                } else if q[k] < lim.min {
                    q[k] = lim.min;
                    qd[k] = qd[k].max(0.0);
                }
            }
        }
    }

    /// [`Session::check_state`] for n = `len` joints, its every-step case (all within the
    /// bounds) unrolled in the step for short chains.
    #[inline(always)]
    pub(super) fn check_state_len<L: Len>(&self, len: L) -> Result<(), SessionError> {
        let n = len.get();
        let (q, qd) = (&self.q[..n], &self.qd[..n]);
        // A NaN fails the comparisons; `&`, not `&&`: no branch per joint.
        let mut within = true;
        for k in 0..n {
            within &= q[k].abs() <= DIVERGED_POSITION;
            within &= qd[k].abs() <= DIVERGED_SPEED;
        }
        if within {
            return Ok(());
        }
        self.check_state()
    }

    /// An error naming the first joint whose position or speed is not finite or beyond the
    /// divergence bounds.
    pub(super) fn check_state(&self) -> Result<(), SessionError> {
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
