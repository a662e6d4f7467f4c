//! The simulator's model: an immutable Simbody system built from a typed OpenSim model, with
//! the muscle paths, and the per-use [`State`] that poses it and computes kinematics, path
//! lengths, lengthening speeds and moment arms as OpenSim 4.6 does.
//!
//! ```
//! use std::sync::Arc;
//! use handsim::model::{Model, State};
//!
//! let file = concat!(env!("CARGO_MANIFEST_DIR"), "/models/finger/finger.osim");
//! let osim = handsim::osim::read(
//!     std::path::Path::new(file),
//!     &handsim::osim::ReadOptions::default(),
//! )?
//! .model;
//! let model = Arc::new(Model::build(&osim)?);
//! let mut st = State::new(model.clone())?;
//! let pip = model.coordinate_index("pip_flexion").expect("coordinate");
//! st.set_q(pip, 0.5);
//! st.assemble()?; // OpenSim's Model::assemble: dip_flexion follows its coupler
//! st.realize()?; // poses, velocities and every path at this q, u
//! let fdp = model.path_index("FDP").expect("muscle");
//! let length = st.path_length(fdp); // m
//! let arm = st.moment_arm(fdp, pip)?; // m, OpenSim's computeMomentArm
//! assert!(length > 0.0 && arm.is_finite());
//! // All paths × all coordinates, reusing one coupling vector per coordinate:
//! let mut ma = vec![0.0; model.paths().len() * model.coordinates().len()];
//! st.moment_arms(&mut ma)?;
//! assert_eq!(ma[fdp * model.coordinates().len() + pip], arm);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Indices: bodies are numbered in Simbody's mobilized-body order (OpenSim's multibody-graph
//! order, [`Model::bodies`]); coordinates in the typed model's order ([`Model::coordinates`],
//! same as `handsim_osim::Model::coordinates`); paths in ForceSet order of the forces that have
//! a GeometryPath ([`Model::paths`]). Paths number bodies as *poses*: pose 0 is Ground and pose
//! `b + 1` is body `b` ([`pose_index`]). Units SI, angles in radians.

mod build;
mod contact_forces;
pub(crate) mod frames;
mod function_adapter;
mod moment_arm;
mod multibody_graph;
pub mod native_mobilizer;
mod paths;
mod state;

use std::collections::HashMap;

use handsim_osim::MotionType;
use handsim_path::PathDefinition;

use crate::simbody::{BodyRef, CoordinateRef, MultibodyDescription, SimbodyError};

pub use function_adapter::OpenSimFunction;
pub use state::{State, PROJECTION_ACCURACY};

/// Why a model could not be built; every variant names the model element at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// The joints do not form a tree handsim can build (loops it cannot close, disconnected or
    /// massless bodies, a joint into ground, ...).
    #[error("joint '{joint}': {message}")]
    Joint {
        /// The joint's name.
        joint: String,
        /// What is wrong.
        message: String,
    },
    /// A body cannot be placed in the tree.
    #[error("body '{body}': {message}")]
    Body {
        /// The body's name.
        body: String,
        /// What is wrong.
        message: String,
    },
    /// A constraint refers to something unusable.
    #[error("constraint '{constraint}': {message}")]
    Constraint {
        /// The constraint's name.
        constraint: String,
        /// What is wrong.
        message: String,
    },
    /// A force's GeometryPath cannot be built.
    #[error("path of force '{force}': {message}")]
    Path {
        /// The force's name.
        force: String,
        /// What is wrong.
        message: String,
    },
    /// A contact force (HuntCrossleyForce, ElasticFoundationForce) cannot be built.
    #[error("contact force '{force}': {message}")]
    Contact {
        /// The force's name.
        force: String,
        /// What is wrong.
        message: String,
    },
    /// A contact geometry cannot be built (a ContactMesh file missing or not a contact mesh).
    #[error("contact geometry '{geometry}': {message}")]
    ContactGeometry {
        /// The geometry's name.
        geometry: String,
        /// What is wrong (the file, every path searched, or the mesh problem).
        message: String,
    },
    /// Simbody refused the system.
    #[error("Simbody: {0}")]
    Simbody(#[from] SimbodyError),
}

/// Errors of [`State`] operations.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StateError {
    /// An index out of range (body, coordinate, path) or an input of the wrong length.
    #[error("{0}")]
    Index(String),
    /// Simbody failed (realize, projection, assembly).
    #[error("Simbody: {0}")]
    Simbody(#[from] SimbodyError),
    /// A path computation failed.
    #[error("path '{path}': {message}")]
    Path {
        /// The path's name.
        path: String,
        /// What failed.
        message: String,
    },
}

/// One body in Simbody order.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInfo {
    /// Its name.
    pub name: String,
    /// Index into `handsim_osim::Model::bodies`.
    pub osim_index: usize,
    /// Its inboard body in the tree.
    pub parent: BodyRef,
    /// Index into `handsim_osim::Model::joints` of the joint that mobilizes it.
    pub joint: usize,
    /// OpenSim's graph maker reversed the joint (the joint's child is this body's parent).
    pub reversed: bool,
}

/// One generalized coordinate (OpenSim Coordinate) and where it sits in the system.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateInfo {
    /// Its name.
    pub name: String,
    /// Index into `handsim_osim::Model::joints`.
    pub joint: usize,
    /// The Simbody coordinate (mobilized body, mobility).
    pub coordinate: CoordinateRef,
    /// Index into the system's q.
    pub q_index: usize,
    /// Index into the system's u.
    pub u_index: usize,
    /// OpenSim's motion type.
    pub motion_type: MotionType,
    /// `[min, max]` (rad or m).
    pub range: [f64; 2],
    /// `default_value` (rad or m).
    pub default_value: f64,
    /// `default_speed_value`.
    pub default_speed: f64,
    /// `clamped` (used by assembly only, as OpenSim).
    pub clamped: bool,
    /// `locked`: held at `default_value` by a constraint.
    pub locked: bool,
    /// Prescribed by a function of time (flag set and a function given, not locked).
    pub prescribed: bool,
    /// "Dependent" in OpenSim's sense: `is_free_to_satisfy_constraints`, or the dependent
    /// coordinate of an enforced CoordinateCouplerConstraint. Assembly does not track it.
    pub dependent: bool,
    /// The system constraint index of its lock, if locked.
    pub lock_constraint: Option<usize>,
    /// The system constraint index of its prescribed motion, if any.
    pub prescribed_constraint: Option<usize>,
}

/// What a system constraint implements.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ConstraintOrigin {
    /// Entry of the osim ConstraintSet (index into `handsim_osim::Model::constraints`).
    ConstraintSet(usize),
    /// A loop-closing joint (WeldJoint → Weld, BallJoint → Ball), OpenSim's `<joint>_Loop`.
    LoopJoint(usize),
    /// The lock of a coordinate (index into [`Model::coordinates`]).
    Lock(usize),
    /// The prescribed motion of a coordinate.
    Prescribed(usize),
}

/// One constraint of the system (index = Simbody constraint index).
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintInfo {
    /// Name (OpenSim's, or `<joint>_Loop`, `<coordinate>_lock`, `<coordinate>_prescribed`).
    pub name: String,
    /// Where it comes from.
    pub origin: ConstraintOrigin,
    /// Enabled in a new state.
    pub enabled: bool,
}

/// One contact force of the model: where its description and records are.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactForceInfo {
    /// The force's name.
    pub name: String,
    /// Index into `handsim_osim::Model::forces`.
    pub force: usize,
    /// Index into `MultibodyDescription::contact_forces` (= the system's contact force index).
    pub contact_index: usize,
    /// One entry per geometry of its parameter blocks, in order: the name of the geometry's
    /// frame (OpenSim's record label uses it) and the Simbody mobilized-body index of its base
    /// body (0 = Ground).
    pub records: Vec<(String, usize)>,
}

/// One force's GeometryPath.
#[derive(Clone, Debug)]
pub struct PathInfo {
    /// The force's name.
    pub name: String,
    /// Index into `handsim_osim::Model::forces`.
    pub force: usize,
    /// The path, bodies numbered as poses ([`pose_index`]), coordinates as
    /// [`Model::coordinates`].
    pub definition: PathDefinition,
}

/// The pose index paths use for a body reference: Ground = 0, body b = b + 1.
pub fn pose_index(body: BodyRef) -> usize {
    match body {
        BodyRef::Ground => 0,
        BodyRef::Body(b) => b + 1,
    }
}

/// The simulator model: a Simbody system built from an OpenSim model, its coordinate table,
/// constraints and paths. Immutable and `Send + Sync`; all per-simulation data lives in
/// [`State`] (which also owns its own Simbody system built from [`Model::description`], since
/// Simbody's coupler constraints keep mutable scratch storage — `CoordinateCoupler` fills a
/// `mutable Vector temp` in every error evaluation — so states of one system cannot be realized
/// from several threads at once; observed in `tests/model_kinematics_threads.rs`).
pub struct Model {
    pub(crate) name: String,
    pub(crate) nq: usize,
    pub(crate) nu: usize,
    pub(crate) description: MultibodyDescription,
    pub(crate) bodies: Vec<BodyInfo>,
    pub(crate) coordinates: Vec<CoordinateInfo>,
    pub(crate) constraints: Vec<ConstraintInfo>,
    pub(crate) paths: Vec<PathInfo>,
    pub(crate) assembly_accuracy: f64,
    pub(crate) has_constraint_set: bool,
    pub(crate) body_of_osim: Vec<usize>,
    pub(crate) contact_forces: Vec<ContactForceInfo>,
    body_names: HashMap<String, usize>,
    coordinate_names: HashMap<String, usize>,
    path_names: HashMap<String, usize>,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("name", &self.name)
            .field("bodies", &self.bodies.len())
            .field("coordinates", &self.coordinates.len())
            .field("constraints", &self.constraints.len())
            .field("paths", &self.paths.len())
            .finish_non_exhaustive()
    }
}

impl Model {
    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of generalized coordinates q of the Simbody system (Ball/Free joints pad q with an
    /// unused slot, so this can exceed the number of OpenSim coordinates).
    pub fn nq(&self) -> usize {
        self.nq
    }
    /// Number of generalized speeds u of the Simbody system.
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// The plain-data description the systems are built from.
    pub fn description(&self) -> &MultibodyDescription {
        &self.description
    }
    /// The contact forces (HuntCrossleyForce, ElasticFoundationForce) in ForceSet order, with
    /// their system contact-force index and record layout.
    pub fn contact_forces(&self) -> &[ContactForceInfo] {
        &self.contact_forces
    }
    /// Bodies in Simbody order.
    pub fn bodies(&self) -> &[BodyInfo] {
        &self.bodies
    }
    /// Coordinates in typed-model order.
    pub fn coordinates(&self) -> &[CoordinateInfo] {
        &self.coordinates
    }
    /// System constraints in Simbody order.
    pub fn constraints(&self) -> &[ConstraintInfo] {
        &self.constraints
    }
    /// Paths (muscles, ligaments) in ForceSet order.
    pub fn paths(&self) -> &[PathInfo] {
        &self.paths
    }
    /// OpenSim's `assembly_accuracy`.
    pub fn assembly_accuracy(&self) -> f64 {
        self.assembly_accuracy
    }
    /// Simbody index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.body_names.get(name).copied()
    }
    /// Simbody index of typed-model body `osim_index`.
    pub fn body_of_osim(&self, osim_index: usize) -> Option<usize> {
        self.body_of_osim.get(osim_index).copied()
    }
    /// Index of the coordinate named `name`.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinate_names.get(name).copied()
    }
    /// Index of the path of the force named `name`.
    pub fn path_index(&self, name: &str) -> Option<usize> {
        self.path_names.get(name).copied()
    }

    pub(crate) fn index_names(&mut self) {
        self.body_names = self
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| (b.name.clone(), i))
            .collect();
        self.coordinate_names = self
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| (c.name.clone(), i))
            .collect();
        self.path_names = self
            .paths
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.clone(), i))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    fn send_sync<T: Send + Sync>() {}

    // `State: Send` is checked in `state.rs` (this file does not use the modules it declares).
    #[test]
    fn model_is_send_sync() {
        send_sync::<super::Model>();
    }
}
