//! The pen trace from the session into the renderer's list, incrementally: the renderer uploads
//! only the points it has not seen, so new points are appended, and the list is rewritten (and
//! its generation bumped) only when the session's trace was cleared, replaced, or has dropped so
//! many old points that the drawn list is much longer than what the session keeps.

use std::collections::VecDeque;

use idlab_core::sim::{Session, TracePoint as SessionPoint};
use idlab_render::TracePoint;

/// How far the drawn trace may outgrow the session's ring before it is rewritten from it, as a
/// fraction of the ring's capacity: rewriting costs a full upload, so not at every dropped point.
pub const REWRITE_SLACK: f64 = 0.25;

/// What the session says about its trace.
#[derive(Debug, Clone, Copy)]
pub struct TraceFeed<'a> {
    /// The points it keeps, oldest first.
    pub points: &'a VecDeque<SessionPoint>,
    /// Points it ever recorded (including the dropped and cleared ones).
    pub added: u64,
    /// Times it was cleared.
    pub clears: u64,
    /// Most points it keeps.
    pub capacity: usize,
}

impl<'a> TraceFeed<'a> {
    /// The trace of `session`.
    pub fn of(session: &'a Session) -> TraceFeed<'a> {
        TraceFeed {
            points: session.trace(),
            added: session.trace_added(),
            clears: session.trace_clears(),
            capacity: session.config().trace_capacity,
        }
    }
}

/// What a sync did to the drawn list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Synced {
    /// Nothing new.
    Unchanged,
    /// This many points appended.
    Appended(usize),
    /// Cleared and refilled from the session: bump the trace generation.
    Rewritten,
}

/// The renderer's point for a session point (table coordinates, colour 0..1).
pub fn render_point(p: &SessionPoint) -> TracePoint {
    TracePoint {
        x: p.x_m as f32,
        y: p.y_m as f32,
        rgb: p.color.map(|c| f32::from(c) / 255.0),
    }
}

/// How much of the session's trace the drawn list already holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TraceSync {
    added: u64,
    clears: u64,
}

impl TraceSync {
    /// Brings `drawn` up to the session's trace: appends the points recorded since the last
    /// sync, or rewrites it when the session was cleared, replaced (its count went back) or
    /// `drawn` has outgrown the ring by more than [`REWRITE_SLACK`].
    pub fn sync(&mut self, feed: &TraceFeed<'_>, drawn: &mut Vec<TracePoint>) -> Synced {
        let slack = (feed.capacity as f64 * REWRITE_SLACK) as usize;
        let rewrite = feed.clears != self.clears
            || feed.added < self.added
            || drawn.len() > feed.capacity.saturating_add(slack);
        let result = if rewrite {
            drawn.clear();
            drawn.extend(feed.points.iter().map(render_point));
            Synced::Rewritten
        } else {
            // Points recorded since the last sync; those already dropped from the ring are gone.
            let new = usize::try_from(feed.added - self.added)
                .unwrap_or(usize::MAX)
                .min(feed.points.len());
            drawn.extend(
                feed.points
                    .iter()
                    .skip(feed.points.len() - new)
                    .map(render_point),
            );
            if new > 0 {
                Synced::Appended(new)
            } else {
                Synced::Unchanged
            }
        };
        self.added = feed.added;
        self.clears = feed.clears;
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A session-like ring: records points as the session does (the oldest dropped at capacity).
    struct Ring {
        points: VecDeque<SessionPoint>,
        added: u64,
        clears: u64,
        capacity: usize,
    }

    impl Ring {
        fn new(capacity: usize) -> Ring {
            Ring {
                points: VecDeque::new(),
                added: 0,
                clears: 0,
                capacity,
            }
        }

        fn record(&mut self, n: usize) {
            for _ in 0..n {
                if self.points.len() >= self.capacity {
                    self.points.pop_front();
                }
                self.points.push_back(SessionPoint {
                    x_m: self.added as f64,
                    y_m: 0.0,
                    color: [255, 0, 0],
                    stroke_start: false,
                });
                self.added += 1;
            }
        }

        fn clear(&mut self) {
            self.points.clear();
            self.clears += 1;
        }

        fn feed(&self) -> TraceFeed<'_> {
            TraceFeed {
                points: &self.points,
                added: self.added,
                clears: self.clears,
                capacity: self.capacity,
            }
        }
    }

    fn xs(drawn: &[TracePoint]) -> Vec<f32> {
        drawn.iter().map(|p| p.x).collect()
    }

    #[test]
    fn new_points_are_appended_and_nothing_else_changes() {
        let mut ring = Ring::new(100);
        let (mut sync, mut drawn) = (TraceSync::default(), Vec::new());
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Unchanged);
        ring.record(3);
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Appended(3));
        ring.record(2);
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Appended(2));
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Unchanged);
        assert_eq!(xs(&drawn), [0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(drawn[0].rgb, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn a_clear_rewrites_the_list_from_the_session() {
        let mut ring = Ring::new(100);
        let (mut sync, mut drawn) = (TraceSync::default(), Vec::new());
        ring.record(5);
        sync.sync(&ring.feed(), &mut drawn);
        ring.clear();
        ring.record(2);
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Rewritten);
        assert_eq!(xs(&drawn), [5.0, 6.0]);
        ring.record(1);
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Appended(1));
        assert_eq!(xs(&drawn), [5.0, 6.0, 7.0]);
    }

    #[test]
    fn a_replaced_session_whose_count_went_back_is_rewritten() {
        let mut old = Ring::new(100);
        let (mut sync, mut drawn) = (TraceSync::default(), Vec::new());
        old.record(10);
        sync.sync(&old.feed(), &mut drawn);
        // A loaded scenario: a new session with fewer points ever recorded.
        let mut new = Ring::new(100);
        new.record(4);
        assert_eq!(sync.sync(&new.feed(), &mut drawn), Synced::Rewritten);
        assert_eq!(xs(&drawn), [0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn an_overflowing_ring_keeps_appending_then_rewrites_within_the_slack() {
        let cap = 40;
        let mut ring = Ring::new(cap);
        let (mut sync, mut drawn) = (TraceSync::default(), Vec::new());
        let mut rewrites = 0;
        for _ in 0..100 {
            ring.record(3);
            if sync.sync(&ring.feed(), &mut drawn) == Synced::Rewritten {
                rewrites += 1;
            }
            let limit = cap + (cap as f64 * REWRITE_SLACK) as usize;
            assert!(drawn.len() <= limit + 3, "{} points drawn", drawn.len());
            // The newest point drawn is always the session's newest.
            assert_eq!(
                drawn.last().map(|p| p.x),
                ring.points.back().map(|p| p.x_m as f32)
            );
        }
        assert!(rewrites > 0, "the drawn list was never trimmed");
        assert!(
            rewrites < 100 / 2,
            "rewritten {rewrites} times: not incremental"
        );
    }

    #[test]
    fn more_new_points_than_the_ring_keeps_appends_only_those_kept() {
        let mut ring = Ring::new(10);
        let (mut sync, mut drawn) = (TraceSync::default(), Vec::new());
        ring.record(25);
        assert_eq!(sync.sync(&ring.feed(), &mut drawn), Synced::Appended(10));
        assert_eq!(xs(&drawn).first(), Some(&15.0));
    }
}
