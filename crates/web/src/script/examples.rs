//! The shipped control scripts (`assets/scripts/*.rhai`), embedded at build time, as the
//! "Control script" panel's `#script-examples` offers them, and the URL flag that hides the
//! solution from it (`?solution=hide`, for an instructor who wants students to write it).

/// One shipped script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Example {
    /// The option's value (the file's stem).
    pub id: &'static str,
    /// What the menu shows.
    pub label: &'static str,
    /// The script.
    pub text: &'static str,
    /// True for the lab's solution (hidden by [`SOLUTION_FLAG`]).
    pub solution: bool,
}

/// The shipped scripts, the starting point first.
pub const EXAMPLES: [Example; 6] = [
    Example {
        id: "starting_point",
        label: "Starting point (ID left for you)",
        text: include_str!("../../../../assets/scripts/starting_point.rhai"),
        solution: false,
    },
    Example {
        id: "computed_torque",
        label: "Computed torque (the solution)",
        text: include_str!("../../../../assets/scripts/computed_torque.rhai"),
        solution: true,
    },
    Example {
        id: "simtwo_control",
        label: "The lab's SimTwo Control procedure (a solution, in Pascal names)",
        text: include_str!("../../../../assets/scripts/simtwo_control.rhai"),
        solution: true,
    },
    Example {
        id: "gravity",
        label: "Gravity compensation only (step 4)",
        text: include_str!("../../../../assets/scripts/gravity.rhai"),
        solution: false,
    },
    Example {
        id: "pd_gravity",
        label: "PD plus gravity",
        text: include_str!("../../../../assets/scripts/pd_gravity.rhai"),
        solution: false,
    },
    Example {
        id: "task_space",
        label: "Task-space inverse dynamics (5.5)",
        text: include_str!("../../../../assets/scripts/task_space.rhai"),
        solution: false,
    },
];

/// The URL parameter and value that hide the solution: `?solution=hide`.
pub const SOLUTION_FLAG: (&str, &str) = ("solution", "hide");

/// The script a new editor starts with.
pub fn starting_point() -> &'static str {
    EXAMPLES[0].text
}

/// True if the page's query string (`?a=b&...`, with or without the `?`) hides the solution.
pub fn solution_hidden(query: &str) -> bool {
    query
        .trim_start_matches('?')
        .split('&')
        .filter_map(|pair| pair.split_once('='))
        .any(|(k, v)| k == SOLUTION_FLAG.0 && v == SOLUTION_FLAG.1)
}

/// The scripts the menu offers: all of them, or all but the solution.
pub fn offered(hide_solution: bool) -> impl Iterator<Item = &'static Example> {
    EXAMPLES
        .iter()
        .filter(move |e| !(hide_solution && e.solution))
}

/// The offered script with this id (none for the hidden solution).
pub fn find(id: &str, hide_solution: bool) -> Option<&'static Example> {
    offered(hide_solution).find(|e| e.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use idlab_script::Script;

    #[test]
    fn every_shipped_script_compiles() {
        for e in EXAMPLES {
            if let Err(err) = Script::compile(e.id, e.text) {
                panic!("{}: {err}", e.id);
            }
        }
        assert!(starting_point().contains("fn control(s)"));
    }

    #[test]
    fn the_two_solutions_are_marked_and_the_flag_hides_only_them() {
        let solutions: Vec<_> = EXAMPLES
            .iter()
            .filter(|e| e.solution)
            .map(|e| e.id)
            .collect();
        // The solution, and the lab's SimTwo Control procedure (the same law in Pascal names).
        assert_eq!(solutions, ["computed_torque", "simtwo_control"]);
        assert_eq!(offered(false).count(), EXAMPLES.len());
        assert_eq!(offered(true).count(), EXAMPLES.len() - 2);
        assert!(offered(true).all(|e| !e.solution));
        assert!(find("computed_torque", false).is_some());
        assert!(find("computed_torque", true).is_none());
        assert!(find("simtwo_control", true).is_none());
        assert!(find("gravity", true).is_some());
        assert!(find("no-such-script", false).is_none());
    }

    #[test]
    fn the_flag_is_read_from_the_query_string() {
        assert!(solution_hidden("?solution=hide"));
        assert!(solution_hidden("backend=webgl2&solution=hide"));
        assert!(!solution_hidden("?solution=show"));
        assert!(!solution_hidden("?xsolution=hide"));
        assert!(!solution_hidden(""));
        assert!(!solution_hidden("?solution"));
    }
}
