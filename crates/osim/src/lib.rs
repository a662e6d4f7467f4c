//! Reads OpenSim `.osim` documents (3.x and 4.x) into a typed, validated model, and writes a
//! typed model back as a 4.x document ([`write_model`], [`to_xml_string`]; see [`mod@write`]).
//!
//! The pipeline is: bytes → [`xml`] element tree (located, tolerant of `::` tags) → version
//! check (`<OpenSimDocument Version>`, none ⇒ 10500) → [`upgrade`] of pre-40000 layouts →
//! typed [`Model`] with OpenSim's property defaults applied and every reference (socket paths,
//! name references) resolved into indices.
//!
//! The [`Model`] is pure data (`Clone + PartialEq + Send + Sync + Serialize`); a 3.x file and
//! its 4.x rewrite compare equal when they describe the same model.
//!
//! ```no_run
//! use handsim_osim::{read, ReadOptions, ForceKind};
//!
//! let report = read("arm26.osim", &ReadOptions::default())?;
//! let model = &report.model;
//! println!("{}: {} bodies, {} coordinates", model.name, model.bodies.len(), model.coordinates.len());
//! for force in &model.forces {
//!     if let ForceKind::Thelen2003(m) = &force.kind {
//!         println!("{} Fmax = {} N", force.name, m.muscle.max_isometric_force);
//!     }
//! }
//! for w in &report.warnings {
//!     eprintln!("warning: {}", w.message);
//! }
//! # Ok::<(), handsim_osim::OsimError>(())
//! ```
//!
//! Errors are [`OsimError`]s whose message reads
//! `file:line:col: Model/ForceSet/objects/Millard2012EquilibriumMuscle[FDS2]/max_isometric_force: expected a number …`.
//! Component types the reader does not know are never skipped silently: by default they are an
//! [`ErrorKind::Unsupported`] error listing all of them; with
//! [`ReadOptions::allow_unsupported`] they are skipped and listed in [`ReadReport::unsupported`]
//! (a `PathWrap` onto a skipped wrap object is dropped with a warning; any other reference to a
//! skipped component is still a dangling-reference error). An unknown *function* type inside a
//! component cannot be skipped and is always an error.
//!
//! Policies worth knowing:
//! * Property defaults are OpenSim 4.6's constructed defaults (e.g. an absent TransformAxis
//!   function is `Constant(0)`, a Millard `default_fiber_length` is 0.1 m). Values are kept as
//!   written; OpenSim's load-time fix-ups of muscle curves are the muscle model's business.
//! * Duplicate names among siblings, and duplicate coordinate names anywhere, are errors
//!   (OpenSim renames the second one, making name references ambiguous).
//! * Missing display meshes are warnings; a missing `ContactMesh` file is an error.
//! * Property elements nothing reads (e.g. a misspelt `<max_isometric_forc>`) are warnings;
//!   OpenSim ignores them silently.
//! * `file="x.xml"` on an object element reads that object from `x.xml` in the model's folder.
//! * Coordinates are numbered model-wide in joint order and, within a CustomJoint, in order of
//!   first appearance in the SpatialTransform (OpenSim's CoordinateSet order).
#![warn(missing_docs)]

pub mod body_inertia;
mod constraint;
mod contact;
mod controller;
mod error;
mod force;
mod frame_ref;
mod joint;
pub mod model;
mod muscle;
mod node;
mod path;
mod read;
pub mod upgrade;
mod wrap;
pub mod write;
pub mod xml;

pub use error::{ErrorKind, OsimError, Unsupported};
/// The function type used throughout the model (re-exported from `handsim-functions`).
pub use handsim_functions::Function;
pub use model::*;
pub use read::{read, read_str, ReadOptions, ReadReport, Warning};
pub use write::{to_xml_string, with_reader_frame_order, write_model, WRITTEN_DOCUMENT_VERSION};
