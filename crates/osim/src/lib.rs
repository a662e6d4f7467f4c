//! Reads OpenSim `.osim` documents (3.x and 4.x) into a typed, validated model.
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
//! [`ReadOptions::allow_unsupported`] they are skipped and listed in [`ReadReport::unsupported`].
#![warn(missing_docs)]

mod constraint;
mod contact;
mod controller;
mod error;
mod force;
mod joint;
pub mod model;
mod muscle;
mod node;
mod path;
mod read;
pub mod upgrade;
mod wrap;
pub mod xml;

pub use error::{ErrorKind, OsimError};
/// The function type used throughout the model (re-exported from `handsim-functions`).
pub use handsim_functions::Function;
pub use model::*;
pub use read::{read, read_str, ReadOptions, ReadReport, Unsupported, Warning};
