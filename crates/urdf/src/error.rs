//! Why a URDF file is refused: every variant names the joint or link (by its URDF name) and
//! says what idlab's model needs instead.

use idlab_core::ModelError;

/// A URDF that idlab cannot turn into its DH model, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The text is larger than [`idlab_core::bounds::MAX_INPUT_BYTES`].
    #[error("the URDF is {bytes} bytes, more than the {max} a robot file may have")]
    TooLarge {
        /// Its size.
        bytes: usize,
        /// The bound.
        max: u64,
    },
    /// Elements nest deeper than a URDF ever needs.
    #[error("elements nest deeper than {max} levels at line {line}: not a URDF")]
    TooDeep {
        /// Where the limit was passed.
        line: usize,
        /// [`crate::MAX_NESTING`].
        max: usize,
    },
    /// The XML does not parse as a URDF (the parser's message).
    #[error("not a readable URDF: {message}")]
    Parse {
        /// What the parser said.
        message: String,
    },
    /// Two links or two joints share a name.
    #[error("two {what}s are named '{name}': names must be unique")]
    DuplicateName {
        /// "link" or "joint".
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a link that the file does not define.
    #[error("joint '{joint}' names the {role} link '{link}', which the file does not define")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints: the joints close a loop.
    #[error(
        "link '{link}' is the child of two joints ('{first}' and '{second}'): a closed loop; \
         idlab models serial chains only"
    )]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint that has it as its child.
        first: String,
        /// The second.
        second: String,
    },
    /// Every link has a parent, or some links are not reached from the root: a loop.
    #[error("the joints form a closed loop through link '{link}' (no path from the root reaches it); idlab models serial chains only")]
    Loop {
        /// A link on the loop.
        link: String,
    },
    /// Several links have no parent: the file holds more than one tree.
    #[error("links '{first}' and '{second}' both have no parent joint: the file holds two separate robots")]
    SeveralRoots {
        /// One root.
        first: String,
        /// Another.
        second: String,
    },
    /// A link carries two moving branches.
    #[error(
        "link '{link}' branches: moving joints '{first}' and '{second}' both hang from it (or \
         from links fixed to it); idlab models serial chains only (fixed branches are merged)"
    )]
    Branch {
        /// The link where the tree branches.
        link: String,
        /// One branch's first joint.
        first: String,
        /// The other's.
        second: String,
    },
    /// A joint type the DH model has no place for.
    #[error(
        "joint '{joint}' is {kind}: idlab's DH model takes revolute, continuous, prismatic and \
         fixed joints only"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// "floating", "planar" or "spherical".
        kind: &'static str,
    },
    /// A joint that mimics another (a coupled joint).
    #[error("joint '{joint}' mimics '{of}': coupled joints are not modelled")]
    Mimic {
        /// The joint.
        joint: String,
        /// The joint it follows.
        of: String,
    },
    /// A moving joint whose axis is zero or not finite.
    #[error("joint '{joint}' has the axis {axis:?}: an axis must be a finite non-zero vector")]
    BadAxis {
        /// The joint.
        joint: String,
        /// Its axis.
        axis: [f64; 3],
    },
    /// No revolute, continuous or prismatic joint at all.
    #[error("the URDF has no moving joint (revolute, continuous or prismatic)")]
    NoMovingJoint,
    /// A moving link (with what is fixed to it) has no mass.
    #[error(
        "link '{link}' (moved by joint '{joint}') has no mass: give it an <inertial> with its \
         mass and inertia (idlab's model needs a mass on every moving link)"
    )]
    Massless {
        /// The link the joint moves.
        link: String,
        /// The joint.
        joint: String,
    },
    /// A negative or non-finite mass.
    #[error("link '{link}' has the mass {mass}: a mass must be a finite number >= 0")]
    BadMass {
        /// The link.
        link: String,
        /// Its mass.
        mass: f64,
    },
    /// The DH model built from the chain failed a check of the robot model.
    #[error("{source} (DH link k is what joint k moves: {legend})")]
    Model {
        /// The model's own error (it numbers links from 1).
        source: ModelError,
        /// Link k = joint 'name', for every k.
        legend: String,
    },
    /// The DH model's forward kinematics does not reproduce the URDF's.
    #[error(
        "the DH model of joint '{joint}' does not reproduce the URDF's kinematics: link '{link}' \
         is {error_m:e} m, {error_rad:e} rad off at q = {q:?} (the check allows {tol:e})"
    )]
    KinematicsMismatch {
        /// The joint whose link is off.
        joint: String,
        /// The URDF link whose frame is off.
        link: String,
        /// Position error, m.
        error_m: f64,
        /// Orientation error (largest entry of the rotation matrices' difference).
        error_rad: f64,
        /// The configuration.
        q: Vec<f64>,
        /// The tolerance.
        tol: f64,
    },
}
