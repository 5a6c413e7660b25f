//! The findings under `idlab compare`'s table: sentences that read the numbers (and say
//! only what the numbers show).

use std::fmt::Write;

use idlab_core::lab::scenario::{ControllerKind, RobotPreset};

use super::*;

/// The report's conclusions for one robot, from its rows.
pub(super) fn findings(out: &mut String, robot: RobotPreset, rows: &[Row]) {
    let name = robot.name();
    let model = presets::scara_model(robot.orientation());
    let find = |experiment: &str, kind: ControllerKind| {
        rows.iter()
            .find(|r| r.robot == robot && r.experiment == experiment && r.kind == kind)
    };
    if let (Some(pid), Some(ct)) = (
        find(SET_POINT, ControllerKind::Pid),
        find(SET_POINT, ControllerKind::ComputedTorque),
    ) {
        let s = Scenario {
            robot,
            ..Scenario::default()
        };
        if let Ok(session) = s.build() {
            // The set point's joint values, from the reference itself.
            let mut ws = Workspace::new(session.model());
            let mut sample = ReferenceSample::new(session.model().dof());
            session
                .reference()
                .sample(session.model(), &mut ws, 0.0, &mut sample);
            let kp = idlab_core::control::PidGains::simtwo().kp;
            // e = q_d - q at the fixed point; the table shows q - q_d.
            let predicted: Vec<f64> =
                idlab_core::control::pid_droop(session.plant(), &sample.q, &kp)
                    .iter()
                    .map(|e| -e)
                    .collect();
            let _ = writeln!(
                out,
                "- {name}, set point: PID stops at ({}) (deg, deg, mm); its gains predict ({}), \
                 the fixed point of e = phi(q_d - e) / (Kp Km / R), which Coulomb friction widens \
                 into a dead band. Computed torque ends at ({}), inside the dead band of \
                 friction against its gains (about Fc / (M_kk wn^2)).",
                joint_values(&model, &pid.metrics.final_error),
                joint_values(&model, &predicted),
                joint_values(&model, &ct.metrics.final_error),
            );
        }
    }
    let paths = |experiment: &str| -> Option<(f64, f64)> {
        let pid = path_mm(find(experiment, ControllerKind::Pid)?)?;
        let ct = path_mm(find(experiment, ControllerKind::ComputedTorque)?)?;
        Some((pid, ct))
    };
    if let Some((pid, ct)) = paths(CIRCLE) {
        // Whether the plant's unknowns (friction, g) set what is left follows from the same
        // controller on the exact model, when that run is there.
        let rest = match paths(CIRCLE_EXACT) {
            Some((_, ct_exact)) if ct > 2.0 * ct_exact => format!(
                "; the plant's friction and g, unknown to the model, set most of what is left \
                 ({} mm with the exact model)",
                num(ct_exact)
            ),
            Some((_, ct_exact)) => format!(
                "; with the exact model it is {} mm, so the plant's unknowns are not what \
                 limits it",
                num(ct_exact)
            ),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "- {name}, circle on SimTwo's plant: path RMS error {} mm under PID, {} mm under \
             computed torque at the same 10 ms period ({}x less){rest}.",
            num(pid),
            num(ct),
            num(pid / ct)
        );
    }
    if let Some((pid, ct)) = paths(CIRCLE_EXACT) {
        let _ = writeln!(
            out,
            "- {name}, circle with the exact model: {} mm under PID, {} mm under computed torque, \
             {}x less.",
            num(pid),
            num(ct),
            num(pid / ct)
        );
        if let Some((pid_l, ct_l)) = paths(CIRCLE_PAYLOAD) {
            let verdict = if ct_l < pid_l {
                format!(
                    "computed torque's advantage shrinks from {}x to {}x",
                    num(pid / ct),
                    num(pid_l / ct_l)
                )
            } else {
                format!(
                    "computed torque loses its {}x advantage: its gains, wn^2 M_kk of the model, \
                     are softer than the PID's against a load the model does not know",
                    num(pid / ct)
                )
            };
            let _ = writeln!(
                out,
                "- {name}, the same with a 0.02 kg payload the model does not know (20% of the \
                 pen's mass): {} mm under PID, {} mm under computed torque; {verdict}.",
                num(pid_l),
                num(ct_l),
            );
        }
    }
    // (value swept, path mm) in the order the experiments ran (rising period, rising wn).
    let sweep = |experiment: &str, what: &dyn Fn(&Row) -> String| -> Vec<(String, f64)> {
        rows.iter()
            .filter(|r| r.robot == robot && r.experiment == experiment)
            .filter_map(|r| Some((what(r), path_mm(r)?)))
            .collect()
    };
    let listed = |points: &[(String, f64)]| -> String {
        points
            .iter()
            .map(|(at, mm)| format!("{} mm at {at}", num(*mm)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let rising = |points: &[(String, f64)]| points.windows(2).all(|w| w[1].1 > w[0].1);
    let falling = |points: &[(String, f64)]| points.windows(2).all(|w| w[1].1 < w[0].1);
    let periods = sweep(CIRCLE_PERIOD, &|r| format!("{} ms", ms(r.period_s)));
    let wns = sweep(CIRCLE_WN, &|r| {
        r.label.trim_start_matches("computed torque, ").to_string()
    });
    if periods.len() > 1 {
        let reading = if rising(&periods) {
            " (the error grows with the period: the held torque goes stale between samples)"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "- {name}, computed torque on the circle with the exact model: {}{reading}.",
            listed(&periods)
        );
    }
    if wns.len() > 1 {
        let reading = if falling(&wns) {
            " (stiffer gains, less error)"
        } else if rising(&wns) {
            " (stiffer gains, more error at this period)"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "- {name}, the same at 10 ms against wn: {}{reading}.",
            listed(&wns)
        );
    }
}
