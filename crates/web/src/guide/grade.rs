//! The applied script graded as `idlab check` grades it, in the page, without the DOM (tested
//! natively): the same trials at the default seed ([`idlab_script::check::Grading`]), run a
//! few milliseconds per frame so that the page stays responsive, then the same pass/fail and
//! hints the command line prints, which the guide panel shows at each step and
//! `idlab.state().guide` carries (`graded`, `hint`).
//!
//! Only the inverse-dynamics checks (steps 2 and 3) are graded this way: the applied script is
//! the student's ID law. Step 4's checks (a gravity-only script, the push) are read on the
//! student's own run, as before ([`crate::guide::live`]).

use idlab_script::check::{CheckResult, Grading, GuideScripts, Report, Source, DEFAULT_SEED};
use idlab_script::guide::Guide;

use crate::script::scripted::SCRIPT_NAME;

/// Physics steps between two looks at the clock.
const CHUNK_STEPS: u64 = 2_000;

/// The applied script's grade: under way, done, or none.
#[derive(Debug, Default)]
pub struct ScriptGrade {
    grading: Option<Grading>,
    report: Option<Report>,
    version: u64,
}

impl ScriptGrade {
    /// Starts grading `text` on `guide` (a script that does not compile gets no grade: its
    /// error is the script panel's).
    pub fn start(&mut self, guide: &Guide, text: &str) {
        let scripts = GuideScripts {
            control: Source {
                name: SCRIPT_NAME,
                text,
            },
            gravity: None,
        };
        self.grading = Grading::new(guide, &scripts, DEFAULT_SEED).ok();
        self.report = None;
        self.version += 1;
    }

    /// No grade (no script applied).
    pub fn clear(&mut self) {
        if self.grading.is_some() || self.report.is_some() {
            self.grading = None;
            self.report = None;
            self.version += 1;
        }
    }

    /// Grades for about `budget_ms` of `clock_ms` (at least one chunk); true when the grade
    /// finished now.
    pub fn advance(&mut self, budget_ms: f64, clock_ms: impl Fn() -> f64) -> bool {
        let Some(g) = &mut self.grading else {
            return false;
        };
        let start = clock_ms();
        loop {
            if g.advance(CHUNK_STEPS) {
                self.report = g.report();
                self.grading = None;
                self.version += 1;
                return true;
            }
            if clock_ms() - start >= budget_ms {
                return false;
            }
        }
    }

    /// Runs the grade to its end now (`idlab.finishGrade()`).
    pub fn finish(&mut self) {
        while self.grading.is_some() {
            self.advance(f64::INFINITY, || 0.0);
        }
    }

    /// The finished grade.
    pub fn report(&self) -> Option<&Report> {
        self.report.as_ref()
    }

    /// The result of check `id`, once graded.
    pub fn result(&self, id: &str) -> Option<&CheckResult> {
        self.report.as_ref()?.results.iter().find(|r| r.id == id)
    }

    /// Share of the grade done, 0 to 1, while it runs.
    pub fn progress(&self) -> Option<f64> {
        let (done, total) = self.grading.as_ref()?.progress();
        Some(if total == 0 {
            1.0
        } else {
            done as f64 / total as f64
        })
    }

    /// Counts changes, so that the panel redraws only when something changed.
    pub fn version(&self) -> u64 {
        self.version
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use idlab_script::check::grade;

    const SOLUTION: &str = include_str!("../../../../assets/scripts/computed_torque.rhai");
    const NO_GRAVITY: &str = include_str!("../../../script/tests/laws/gravity-missing.rhai");

    /// Graded a few chunks at a time, the page's grade equals `idlab check`'s (the same
    /// function run at once), hints included; a new script starts over, Stop clears it.
    #[test]
    fn the_page_grades_in_chunks_as_idlab_check_does_at_once() {
        let guide = Guide::lab();
        for text in [SOLUTION, NO_GRAVITY] {
            let mut g = ScriptGrade::default();
            g.start(&guide, text);
            let mut frames = 0;
            // A clock that moves 1 ms per look: each frame runs a few chunks.
            let t = std::cell::Cell::new(0.0);
            while !g.advance(3.0, || {
                t.set(t.get() + 1.0);
                t.get()
            }) {
                frames += 1;
                assert!(g.progress().is_some_and(|p| (0.0..1.0).contains(&p)));
            }
            assert!(frames > 5, "{frames} frames");
            let whole = grade(
                &guide,
                &GuideScripts {
                    control: Source {
                        name: SCRIPT_NAME,
                        text,
                    },
                    gravity: None,
                },
                DEFAULT_SEED,
            )
            .unwrap();
            assert_eq!(g.report(), Some(&whole));
        }
        let mut g = ScriptGrade::default();
        g.start(&guide, NO_GRAVITY);
        g.finish();
        let r = g.result("2c-set-point").unwrap();
        assert!(!r.passed);
        let hint = r.hint.as_ref().unwrap();
        assert_eq!(hint.cause.map(|c| c.id()), Some("gravity-missing"));
        let v = g.version();
        g.clear();
        assert!(g.report().is_none() && g.version() > v);
        g.start(&guide, "fn control(s) {");
        g.finish();
        assert!(
            g.report().is_none(),
            "a script that does not compile has no grade"
        );
    }
}
