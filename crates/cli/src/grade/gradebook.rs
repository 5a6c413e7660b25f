//! `gradebook.csv`: one row per student (score, max_score, status), then each check's result
//! and measured number, then the first thing that went wrong.

use crate::check::gradescope::Results;

/// A student graded: a status of "graded".
pub const GRADED: &str = "graded";

/// One student's row, before it is written.
pub struct Row<'a> {
    /// The student's name.
    pub student: &'a str,
    /// Their results.json.
    pub results: &'a Results,
    /// The points the guide's checks are worth for their scripts, when results has no tests.
    pub max_score: f64,
}

impl Row<'_> {
    /// graded, or the status of a student who could not be.
    pub fn status(&self) -> &str {
        self.results
            .extra_data
            .as_ref()
            .map_or(GRADED, |u| u.status.as_str())
    }
}

/// A field as CSV: quoted when it holds a comma, a quote or a line break; text a spreadsheet
/// would take for a formula gets a leading quote.
fn field(text: &str) -> String {
    let formula =
        text.starts_with(['=', '+', '@']) || (text.starts_with('-') && !text.starts_with("--"));
    let text = if formula {
        format!("'{text}")
    } else {
        text.to_string()
    };
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

/// A number as JSON writes it: shortest, with an exponent when small or large (1.27e-14).
fn number(x: f64) -> String {
    serde_json::to_string(&x).unwrap_or_default()
}

/// The first thing that went wrong: the error of a student not graded, else the first failed
/// check's id and what its test says after the numbers (the note, or the hint).
fn first_error(row: &Row) -> String {
    if let Some(u) = &row.results.extra_data {
        return u.error.clone();
    }
    row.results
        .tests
        .iter()
        .find(|t| t.status != "passed")
        .map_or_else(String::new, |t| {
            let why: Vec<&str> = t.output.lines().skip(1).collect();
            format!("{}: {}", t.extra_data.id, why.join(" "))
        })
}

/// The whole file: a header, then one line per row; `ids` are the guide's checks in order.
pub fn csv(ids: &[&str], rows: &[Row]) -> String {
    let mut header = vec![
        String::from("student"),
        String::from("score"),
        String::from("max_score"),
        String::from("status"),
    ];
    for id in ids {
        header.push(field(id));
        header.push(field(&format!("{id} measured")));
    }
    header.push(String::from("first_error"));
    let mut out = header.join(",");
    out.push('\n');
    for row in rows {
        let r = row.results;
        let max = if r.tests.is_empty() {
            row.max_score
        } else {
            r.max_score()
        };
        let mut line = vec![
            field(row.student),
            number(r.score),
            number(max),
            field(row.status()),
        ];
        for id in ids {
            match r.tests.iter().find(|t| t.extra_data.id == *id) {
                Some(t) => {
                    line.push(String::from(if t.status == "passed" {
                        "pass"
                    } else {
                        "fail"
                    }));
                    line.push(t.extra_data.measured.map_or_else(String::new, number));
                }
                None => {
                    line.push(String::new());
                    line.push(String::new());
                }
            }
        }
        line.push(field(&first_error(row)));
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_quotes_or_formulas_are_quoted() {
        assert_eq!(field("alice"), "alice");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(field("=1+1"), "'=1+1");
        assert_eq!(field("line\nbreak"), "\"line\nbreak\"");
    }

    #[test]
    fn a_student_not_graded_has_empty_checks_and_the_error() {
        let r = Results::ungraded("timed-out", "timed out after 20 s", 20.0);
        let rows = [Row {
            student: "bob",
            results: &r,
            max_score: 7.0,
        }];
        let text = csv(&["2c-set-point"], &rows);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "student,score,max_score,status,2c-set-point,2c-set-point measured,first_error"
        );
        assert_eq!(lines[1], "bob,0.0,7.0,timed-out,,,timed out after 20 s");
    }
}
