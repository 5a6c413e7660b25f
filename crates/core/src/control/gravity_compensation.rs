//! Gravity compensation only: u = phi(q) (the guide's step 4).

use super::{Command, CommandKind, ControlInput};
use crate::model::Robot;
use crate::model::Workspace;

/// u = phi(q) from the controller's model: the arm floats where it is left.
#[derive(Debug, Clone, Default)]
pub struct GravityCompensation;

impl GravityCompensation {
    pub(crate) fn update(
        &mut self,
        model: &Robot,
        ws: &mut Workspace,
        input: &ControlInput,
        out: &mut Command,
    ) {
        // The whole sheet set (M, C, B, phi) so that the page shows them in this mode too.
        crate::algorithm::all_terms(model, ws, input.q, input.qd);
        out.kind = CommandKind::Torque;
        out.values.copy_from_slice(ws.phi.as_slice());
    }
}
