//! The lab guide: its steps in order, each with what to do, what to watch and the checks that
//! grade it (picked by id from [`crate::check::catalogue`], with thresholds the guide may set).
//! A guide file is JSON (`docs/file-formats.md`, [`Guide::from_json`]); the seed's own guide
//! (Appendix C: analyse the model, horizontal ID, vertical ID, gravity compensation) ships as
//! `assets/guides/simtwo-lab.json` and is [`Guide::lab`]. `idlab check --guide` grades a
//! script with one, and the page shows one with live checks.

mod file;

pub use file::{GuideError, MAX_CHECKS, MAX_POINTS, MAX_STEPS, MAX_TEXT, MAX_THRESHOLD};

use crate::check::catalogue::Measure;

/// The shipped guide's text (the seed's Appendix C).
pub const LAB_GUIDE_JSON: &str = include_str!("../../../../assets/guides/simtwo-lab.json");

/// A lab guide, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// The guide's title.
    pub title: String,
    /// Free text under the title (may be empty).
    pub description: String,
    /// The steps, in order.
    pub steps: Vec<Step>,
    /// The budget its scripts are graded under (the file's `limits`, `docs/limits.md`).
    pub limits: crate::Limits,
}

/// One step of a guide.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Its title.
    pub title: String,
    /// What to do (the file's `do`).
    pub todo: String,
    /// What to watch (may be empty).
    pub watch: String,
    /// The checks that grade it, in order (may be none).
    pub checks: Vec<GuideCheck>,
}

/// One check of a step.
#[derive(Debug, Clone, PartialEq)]
pub struct GuideCheck {
    /// What is measured.
    pub measure: &'static Measure,
    /// The guide's own wording, if it has one.
    pub name: Option<String>,
    /// The guide's threshold, if it sets one.
    pub threshold: Option<f64>,
    /// Points the check is worth (the file's `points`, 1 by default).
    pub points: f64,
}

impl GuideCheck {
    /// What is measured.
    pub fn measure(&self) -> &'static Measure {
        self.measure
    }

    /// The threshold in force: the guide's, else the check's default (`None` for a threshold
    /// the run measures, 3e's).
    pub fn threshold(&self) -> Option<f64> {
        self.threshold.or(self.measure.threshold)
    }

    /// The row's text: the guide's, else the check's own for its threshold.
    pub fn label(&self) -> String {
        match (&self.name, self.threshold()) {
            (Some(n), _) => n.clone(),
            (None, Some(t)) => self.measure.name(t),
            (None, None) => self.measure.name(f64::NAN),
        }
    }
}

impl Guide {
    /// The seed's guide, as shipped (`assets/guides/simtwo-lab.json`).
    pub fn lab() -> Guide {
        // The shipped file is checked by a test; a broken one would fail it, not the page.
        Guide::from_json(LAB_GUIDE_JSON).unwrap_or_else(|e| Guide {
            title: String::from("idlab"),
            description: e.to_string(),
            steps: Vec::new(),
            limits: crate::Limits::default(),
        })
    }

    /// Every check with the index of its step, in order.
    pub fn checks(&self) -> impl Iterator<Item = (usize, &GuideCheck)> + '_ {
        self.steps
            .iter()
            .enumerate()
            .flat_map(|(i, s)| s.checks.iter().map(move |c| (i, c)))
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
