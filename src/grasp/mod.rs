//! The initial grasp posture: how deep contact surfaces overlap at a posture, and a solver that
//! closes each finger onto a surface (a dynamometer) until its segments touch without deep
//! penetration — what a task file's `[initial_posture] grasp = { ... }` asks for.
//!
//! | concept | module |
//! |---|---|
//! | a point's nearest triangle feature | `closest_point_on_triangle` |
//! | signed distance to a closed triangle mesh (tree + pseudonormals) | [`mesh_signed_distance`] |
//! | a model's contact geometry prepared for queries | [`contact_surface`] |
//! | penetration depth of two surfaces at poses | [`penetration`] |
//! | the grasp solver | [`grasp_solver`] |
//! | its report (table, JSON, located errors) | [`grasp_report`] |
//!
//! ```no_run
//! let task = handsim_tasks::load_task("tasks/hand-grip.toml".as_ref())?;
//! let options = handsim_tasks::ApplyOptions { mesh_folder: "out/meshes".into(), kinematics: None };
//! let mut applied = handsim_tasks::apply_task(&task, &options)?;
//! if let Some(report) = handsim::grasp::solve_grasp(&mut applied)? {
//!     print!("{}", report.table());
//!     report.check()?; // a located error if a segment starts buried in the surface
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod closest_point_on_triangle;
pub mod contact_surface;
pub mod grasp_report;
pub mod grasp_solver;
pub mod mesh_signed_distance;
pub mod penetration;

pub use contact_surface::{ContactSurface, SurfaceShape};
pub use grasp_report::{FingerReport, GraspReport, JointReport, JointStop, SegmentContact};
pub use grasp_solver::{solve_grasp, solve_grasp_with};
pub use mesh_signed_distance::MeshSignedDistance;
pub use penetration::{penetration_depth, EXACT_CLEARANCE};
