//! The model functions: `DK(q)`, `IK(x, y, z)`, `dynamics(q, qd)`, `jacobian(q)` and
//! `jdot_qd(q, qd)`, computed on the controller's model that the runner binds.

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::algorithm::scara_ik::{Elbow, Scara};
use idlab_core::{all_terms, forward_kinematics, jacobians, tool_acceleration, Robot, Workspace};
use rhai::{Dynamic, Engine, EvalAltResult, Map, INT};

use super::linalg::{fail, number, to_vector};
use crate::linalg::{Matrix, Vector};

/// The controller's model the model functions compute on, bound by the runner.
#[derive(Debug, Default)]
pub(crate) struct ModelContext {
    model: Option<(Robot, Workspace, Option<Scara>)>,
    /// The arm solution `IK(x, y, z)` takes (the reference's).
    pub(crate) elbow: Elbow,
    /// What the current call watched (`watch`, `MatrixToRangeF`).
    pub(crate) watches: super::watch::Watches,
    /// The sheet's cells the current call reads (`RangeToMatrix`, `GetRCValue`).
    pub(crate) sheet: super::sheet::Sheet,
}

impl ModelContext {
    /// Binds `robot` (a no-op when it is already the bound one).
    pub(crate) fn bind(&mut self, robot: &Robot) {
        if self.model.as_ref().is_some_and(|(r, ..)| r == robot) {
            return;
        }
        let ws = Workspace::new(robot);
        self.model = Some((robot.clone(), ws, Scara::from_robot(robot)));
    }
}

type Shared = Rc<RefCell<ModelContext>>;
type Res<T> = Result<T, Box<EvalAltResult>>;

fn joints(d: &Dynamic, what: &str, n: usize) -> Res<Vec<f64>> {
    let v = to_vector(d, what)?;
    if v.len() != n {
        return Err(fail(format!(
            "{what} has {} values; the robot has {n} joints",
            v.len()
        )));
    }
    if let Some(x) = v.0.iter().find(|x| !x.is_finite()) {
        return Err(fail(format!("{what} holds {x}")));
    }
    Ok(v.0)
}

/// Runs `f` on the bound model, or fails when none is bound.
fn with_model<T>(
    ctx: &Shared,
    f: impl FnOnce(&Robot, &mut Workspace, Option<&Scara>) -> Res<T>,
) -> Res<T> {
    let mut ctx = ctx.borrow_mut();
    match ctx.model.as_mut() {
        Some((robot, ws, scara)) => f(robot, ws, scara.as_ref()),
        None => Err(fail(String::from(
            "no robot model is bound to this script (run it through a ScriptRunner)",
        ))),
    }
}

fn ik(ctx: &Shared, x: &Dynamic, y: &Dynamic, z: &Dynamic, elbow: Option<Elbow>) -> Res<Vector> {
    let (x, y, z) = (number(x, "x")?, number(y, "y")?, number(z, "z")?);
    let default = ctx.borrow().elbow;
    with_model(ctx, |robot, _, scara| {
        let scara = scara.ok_or_else(|| {
            fail(format!(
                "IK(x, y, z): the robot {} is not a SCARA",
                robot.name()
            ))
        })?;
        scara
            .inverse(x, y, z, elbow.unwrap_or(default))
            .map(|q| Vector(q.to_vec()))
            .map_err(|e| fail(format!("IK({x}, {y}, {z}): {e}")))
    })
}

/// Registers the model functions over `ctx`.
pub(crate) fn register(engine: &mut Engine, ctx: &Shared) {
    let c = ctx.clone();
    engine.register_fn("DK", move |q: Dynamic| -> Res<Map> {
        with_model(&c, |robot, ws, _| {
            let n = robot.dof();
            forward_kinematics(robot, ws, &joints(&q, "DK(q)'s q", n)?);
            let mut m = Map::new();
            let pen = ws.tool_position();
            m.insert("pen".into(), Dynamic::from(Vector(pen.as_slice().to_vec())));
            m.insert(
                "R03".into(),
                Dynamic::from(Matrix::from_nalgebra(&ws.rot[n])),
            );
            Ok(m)
        })
    });
    let c = ctx.clone();
    engine.register_fn("IK", move |x: Dynamic, y: Dynamic, z: Dynamic| {
        ik(&c, &x, &y, &z, None)
    });
    let c = ctx.clone();
    engine.register_fn(
        "IK",
        move |x: Dynamic, y: Dynamic, z: Dynamic, elbow: INT| -> Res<Vector> {
            let elbow = match elbow {
                1 => Elbow::Positive,
                -1 => Elbow::Negative,
                other => {
                    return Err(fail(format!(
                        "IK(x, y, z, elbow): elbow is 1 (q2 >= 0) or -1 (q2 <= 0), got {other}"
                    )))
                }
            };
            ik(&c, &x, &y, &z, Some(elbow))
        },
    );
    let c = ctx.clone();
    engine.register_fn("dynamics", move |q: Dynamic, qd: Dynamic| -> Res<Map> {
        with_model(&c, |robot, ws, _| {
            let n = robot.dof();
            let q = joints(&q, "dynamics(q, qd)'s q", n)?;
            let qd = joints(&qd, "dynamics(q, qd)'s qd", n)?;
            all_terms(robot, ws, &q, &qd);
            Ok(terms_map(ws))
        })
    });
    let c = ctx.clone();
    engine.register_fn("jacobian", move |q: Dynamic| -> Res<Matrix> {
        with_model(&c, |robot, ws, _| {
            let n = robot.dof();
            forward_kinematics(robot, ws, &joints(&q, "jacobian(q)'s q", n)?);
            jacobians(robot, ws);
            Ok(Matrix::from_nalgebra(&ws.jacobian.fixed_rows::<3>(0)))
        })
    });
    let c = ctx.clone();
    engine.register_fn("jdot_qd", move |q: Dynamic, qd: Dynamic| -> Res<Vector> {
        with_model(&c, |robot, ws, _| {
            let n = robot.dof();
            let q = joints(&q, "jdot_qd(q, qd)'s q", n)?;
            let qd = joints(&qd, "jdot_qd(q, qd)'s qd", n)?;
            forward_kinematics(robot, ws, &q);
            let a = tool_acceleration(robot, ws, &qd, &vec![0.0; n]);
            Ok(Vector(a.as_slice().to_vec()))
        })
    });
}

/// `#{ M, C, B, phi }` of the terms in `ws` (after [`all_terms`]).
pub(crate) fn terms_map(ws: &Workspace) -> Map {
    let mut m = Map::new();
    insert_terms(&mut m, ws);
    m
}

/// Inserts `M`, `C`, `B` and `phi` of `ws` into `m`.
pub(crate) fn insert_terms(m: &mut Map, ws: &Workspace) {
    m.insert("M".into(), Dynamic::from(Matrix::from_nalgebra(&ws.m)));
    m.insert("C".into(), Dynamic::from(Matrix::from_nalgebra(&ws.c)));
    m.insert("B".into(), Dynamic::from(Matrix::from_nalgebra(&ws.b)));
    m.insert(
        "phi".into(),
        Dynamic::from(Vector(ws.phi.as_slice().to_vec())),
    );
}
