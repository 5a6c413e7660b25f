//! `idlab dynamics`: every matrix of the equations of motion at one state.

use clap::Args;
use idlab_core::{all_terms, motor_inverse_dynamics, Workspace};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::{args, InputError};

/// Arguments of `idlab dynamics`.
#[derive(Args)]
pub struct DynamicsArgs {
    /// A preset (scara-horizontal, scara-vertical, planar-2r, puma560, ur5, stanford), a robot
    /// JSON file or a URDF file (.urdf, converted to DH and checked; ideal torque actuators).
    #[arg(long)]
    robot: String,
    /// Joint positions, comma-separated (rad or m).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Joint velocities, comma-separated (rad/s or m/s).
    #[arg(long, allow_hyphen_values = true)]
    qd: String,
    /// Joint accelerations; adds tau = M qdd + C qd + B qd + phi to the output.
    #[arg(long, allow_hyphen_values = true)]
    qdd: Option<String>,
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct Output {
    robot: String,
    q: Vec<f64>,
    qd: Vec<f64>,
    M: Vec<Vec<f64>>,
    D: Vec<Vec<f64>>,
    C: Vec<Vec<f64>>,
    phi: Vec<f64>,
    B: Vec<Vec<f64>>,
    Cqd: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    qdd: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tau: Option<Vec<f64>>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// Runs the command and returns its JSON.
pub fn run(a: &DynamicsArgs) -> Result<String, InputError> {
    let robot = args::robot(&a.robot)?;
    let n = robot.dof();
    let q = args::vector("--q", &a.q, n)?;
    let qd = args::vector("--qd", &a.qd, n)?;
    let qdd = a
        .qdd
        .as_deref()
        .map(|s| args::vector("--qdd", s, n))
        .transpose()?;
    let mut ws = Workspace::new(&robot);
    all_terms(&robot, &mut ws, &q, &qd);
    let tau = qdd.as_ref().map(|qdd| {
        // u = M qdd + C qd + B qd + phi, the kinematics of q already in ws.
        motor_inverse_dynamics(&robot, &mut ws, &qd, qdd);
        ws.tau.iter().copied().collect::<Vec<f64>>()
    });
    // JSON has no infinity or NaN: an overflowed result is refused (never printed as null).
    let results: [(&str, &[f64]); 7] = [
        ("M", ws.m.as_slice()),
        ("D", ws.d.as_slice()),
        ("C", ws.c.as_slice()),
        ("phi", ws.phi.as_slice()),
        ("B", ws.b.as_slice()),
        ("Cqd", ws.cqd.as_slice()),
        ("tau", tau.as_deref().unwrap_or(&[])),
    ];
    for (name, values) in results {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(InputError(format!(
                "{name} is {v} for these inputs (--q {}, --qd {}{}): the numbers overflow",
                a.q,
                a.qd,
                a.qdd
                    .as_deref()
                    .map(|s| format!(", --qdd {s}"))
                    .unwrap_or_default()
            )));
        }
    }
    let out = Output {
        robot: robot.name().to_string(),
        q,
        qd,
        M: rows(&ws.m),
        D: rows(&ws.d),
        C: rows(&ws.c),
        phi: ws.phi.iter().copied().collect(),
        B: rows(&ws.b),
        Cqd: ws.cqd.iter().copied().collect(),
        qdd,
        tau,
    };
    serde_json::to_string(&out).map_err(|e| InputError(format!("cannot write JSON: {e}")))
}
