//! The throttle that keeps the charts to one redraw per interval.

/// Lets something happen at most once per interval of a clock in ms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throttle {
    interval_ms: f64,
    last_ms: Option<f64>,
}

impl Throttle {
    /// At most once per `interval_ms`; the first call is always due.
    pub fn new(interval_ms: f64) -> Throttle {
        Throttle {
            interval_ms,
            last_ms: None,
        }
    }

    /// True (and the interval restarts) if `interval_ms` has passed since the last time it was
    /// due, or the clock went back.
    pub fn due(&mut self, now_ms: f64) -> bool {
        let due = match self.last_ms {
            None => true,
            Some(last) => now_ms - last >= self.interval_ms || now_ms < last,
        };
        if due {
            self.last_ms = Some(now_ms);
        }
        due
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_throttle_lets_one_through_per_interval() {
        let mut t = Throttle::new(100.0);
        let passed: Vec<f64> = [0.0, 16.0, 99.0, 100.0, 150.0, 216.0, 300.0]
            .into_iter()
            .filter(|&ms| t.due(ms))
            .collect();
        assert_eq!(passed, [0.0, 100.0, 216.0]);
        // A clock that restarts (a new timeline) is due at once.
        assert!(t.due(5.0));
    }
}
