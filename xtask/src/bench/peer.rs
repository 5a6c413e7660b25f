//! The peer comparison of `cargo xtask bench --peer BIN`: the peer's and the core's JSON lines
//! captured in turn, medians per row, and the table of idlab against Pinocchio.

use std::process::{Command, Stdio};

/// Stdout of a command (stderr goes to ours), or Err when it fails.
pub(super) fn captured(program: &str, args: &[&str]) -> Result<String, ()> {
    eprintln!("xtask: $ {program} {}", args.join(" "));
    match Command::new(program)
        .args(args)
        .stderr(Stdio::inherit())
        .output()
    {
        Ok(out) if out.status.success() => Ok(String::from_utf8_lossy(&out.stdout).into_owned()),
        Ok(out) => {
            eprintln!(
                "xtask: `{program} {}` failed ({})",
                args.join(" "),
                out.status
            );
            Err(())
        }
        Err(e) => {
            eprintln!("xtask: cannot run `{program}`: {e}");
            Err(())
        }
    }
}

/// The peer's keys for the core's routine names, in the peer's order.
const PEER_KEYS: [(&str, &str); 5] = [
    ("crba", "crba_ns"),
    ("coriolis", "coriolis_ns"),
    ("gravity", "gravity_ns"),
    ("rnea", "rnea_ns"),
    ("forward_dynamics", "aba_ns"),
];

fn json_lines(text: &str) -> impl Iterator<Item = serde_json::Value> + '_ {
    text.lines().filter_map(|l| serde_json::from_str(l).ok())
}

/// The median (of an even count, the mean of the middle two); NaN of none.
pub(super) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// One of the core's rows, its numbers the medians over the runs.
pub(super) struct Row {
    robot: String,
    routine: String,
    controller: String,
    ns: f64,
    pub(super) json: String,
}

pub(super) fn median_rows(runs: &[String]) -> Vec<Row> {
    let parsed: Vec<Vec<serde_json::Value>> =
        runs.iter().map(|r| json_lines(r).collect()).collect();
    let key = |v: &serde_json::Value| {
        let s = |k: &str| v[k].as_str().unwrap_or("").to_string();
        (s("robot"), s("routine"), s("controller"))
    };
    let mut rows = Vec::new();
    for first in parsed.first().map_or(&[][..], Vec::as_slice) {
        let (robot, routine, controller) = key(first);
        let same: Vec<&serde_json::Value> = parsed
            .iter()
            .flatten()
            .filter(|v| key(v) == (robot.clone(), routine.clone(), controller.clone()))
            .collect();
        let ns = median(same.iter().filter_map(|v| v["ns"].as_f64()).collect());
        let runs = same.len();
        let json = if controller.is_empty() {
            format!("{{\"robot\":\"{robot}\",\"routine\":\"{routine}\",\"ns\":{ns:.1},\"runs\":{runs}}}")
        } else {
            let steps = median(
                same.iter()
                    .filter_map(|v| v["steps_per_s"].as_f64())
                    .collect(),
            );
            format!(
                "{{\"robot\":\"{robot}\",\"routine\":\"{routine}\",\"controller\":\"{controller}\",\"ns\":{ns:.1},\"steps_per_s\":{steps:.0},\"runs\":{runs}}}"
            )
        };
        rows.push(Row {
            robot,
            routine,
            controller,
            ns,
            json,
        });
    }
    rows
}

/// The peer's numbers per robot, medians over its runs.
pub(super) struct PeerRow {
    robot: String,
    ns: Vec<(&'static str, f64)>,
    pub(super) json: String,
}

pub(super) fn median_peer(runs: &[String]) -> Vec<PeerRow> {
    let lines: Vec<serde_json::Value> = runs.iter().flat_map(|r| json_lines(r)).collect();
    let mut robots: Vec<String> = Vec::new();
    for l in &lines {
        if let Some(r) = l["robot"].as_str() {
            if !robots.iter().any(|x| x == r) {
                robots.push(r.to_string());
            }
        }
    }
    robots
        .into_iter()
        .map(|robot| {
            let mine: Vec<&serde_json::Value> = lines
                .iter()
                .filter(|l| l["robot"] == robot.as_str())
                .collect();
            let peer = mine[0]["peer"].as_str().unwrap_or("peer").to_string();
            let ns: Vec<(&'static str, f64)> = PEER_KEYS
                .iter()
                .map(|&(routine, key)| {
                    (
                        routine,
                        median(mine.iter().filter_map(|l| l[key].as_f64()).collect()),
                    )
                })
                .collect();
            let fields: String = PEER_KEYS
                .iter()
                .zip(&ns)
                .map(|((_, key), (_, v))| format!(",\"{key}\":{v:.1}"))
                .collect();
            let json = format!(
                "{{\"peer\":\"{peer}\",\"robot\":\"{robot}\"{fields},\"runs\":{}}}",
                mine.len()
            );
            PeerRow { robot, ns, json }
        })
        .collect()
}

/// A table of the core's rows with the peer's median where it has the routine.
pub(super) fn print_comparison(ours: &[Row], theirs: &[PeerRow]) {
    println!(
        "{:<18} {:<18} {:<16} {:>10} {:>14} {:>10}",
        "robot", "routine", "controller", "idlab ns", "pinocchio ns", "speed-up"
    );
    for row in ours {
        let peer = theirs
            .iter()
            .find(|p| p.robot == row.robot)
            .and_then(|p| p.ns.iter().find(|(r, _)| *r == row.routine))
            .map(|&(_, v)| v);
        let (peer_ns, ratio) = match peer {
            Some(p) => (format!("{p:.1}"), format!("{:.2}x", p / row.ns)),
            None => (String::new(), String::new()),
        };
        let steps = if row.controller.is_empty() {
            String::new()
        } else {
            format!("  {:.2} M steps/s", 1e3 / row.ns)
        };
        println!(
            "{:<18} {:<18} {:<16} {:>10.1} {peer_ns:>14} {ratio:>10}{steps}",
            row.robot, row.routine, row.controller, row.ns
        );
    }
}
