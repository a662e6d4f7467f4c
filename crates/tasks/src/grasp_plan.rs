//! `[initial_posture] grasp = { ... }` typed against the applied model: the surface the
//! fingers close onto, each finger's closing coordinates and the skin geometry each one moves.
//! This crate only checks and types it; the simulator (`handsim::grasp::solve_grasp`) closes
//! the fingers and writes the result into the task's initial posture.

use handsim_osim::{FrameRef, Model};
use serde::Serialize;
use toml::Spanned;

use crate::error::{ErrorKind, Location, TaskError};
use crate::load::Task;
use crate::quantity::{Dimension, Quantity};
use crate::schema::{GraspSpec, Name};
use crate::suggest::suggest;

/// Default penetration each closing joint stops at (m): 0.5 mm.
pub const DEFAULT_TARGET_PENETRATION: f64 = 0.0005;
/// Default search tolerance on the penetration (m): 0.05 mm.
pub const DEFAULT_GRASP_TOLERANCE: f64 = 0.00005;

/// A grasp to solve, typed against the applied model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspPlan {
    /// Index into `Model::contact_geometry` of the surface the fingers close onto.
    pub against: usize,
    /// Its name.
    pub against_name: String,
    /// Penetration each closing joint stops at, m.
    pub target_penetration: f64,
    /// The search stops within this of the target, m.
    pub tolerance: f64,
    /// Deepest penetration accepted at the start, m.
    pub max_penetration: f64,
    /// The fingers, in file order.
    pub fingers: Vec<GraspFinger>,
    /// Where `grasp` was written (for errors about the solved posture).
    pub location: Location,
}

/// One finger: its closing joints, proximal to distal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspFinger {
    /// Its name (`index`, ...).
    pub name: String,
    /// Proximal first.
    pub joints: Vec<GraspJoint>,
    /// Where the finger was written.
    pub location: Location,
}

/// One closing coordinate and the segment it moves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspJoint {
    /// Index into `Model::coordinates`.
    pub coordinate: usize,
    /// Its name.
    pub coordinate_name: String,
    /// The body its joint moves (the segment).
    pub body: String,
    /// Indices into `Model::contact_geometry` of the segment's surfaces (those on `body`).
    pub geometry: Vec<usize>,
    /// Where the coordinate was named.
    pub location: Location,
}

fn length(
    task: &Task,
    file: usize,
    q: &Option<Spanned<Quantity>>,
) -> Result<Option<f64>, TaskError> {
    match q {
        None => Ok(None),
        Some(q) => {
            let at = task.at(file, q);
            let v = q.get_ref().si(Dimension::Length, &at)?;
            if !(v.is_finite() && v >= 0.0) {
                return Err(TaskError::at(
                    ErrorKind::InvalidValue,
                    &at,
                    format!("grasp: a length >= 0 is needed, got {v} m"),
                ));
            }
            Ok(Some(v))
        }
    }
}

/// The base body of a frame.
fn body_of(model: &Model, frame: FrameRef) -> Option<usize> {
    match model.base_frame(frame) {
        FrameRef::Body(b) => Some(b),
        _ => None,
    }
}

fn joint(
    task: &Task,
    file: usize,
    model: &Model,
    against: usize,
    name: &Name,
) -> Result<GraspJoint, TaskError> {
    let at = task.at(file, name);
    let err = |kind, m: String| TaskError::at(kind, &at, m);
    let c = model.coordinate_index(name.get_ref()).ok_or_else(|| {
        err(
            ErrorKind::UnknownName,
            format!(
                "grasp: model {:?} has no coordinate {:?}{}",
                model.name,
                name.get_ref(),
                suggest(
                    name.get_ref(),
                    model.coordinates.iter().map(|c| c.name.as_str())
                )
            ),
        )
    })?;
    let coord = &model.coordinates[c];
    if coord.locked || coord.is_prescribed() {
        return Err(err(
            ErrorKind::InvalidValue,
            format!(
                "grasp: coordinate {:?} is {}: a closing joint must be free",
                coord.name,
                if coord.locked { "locked" } else { "prescribed" }
            ),
        ));
    }
    let j = &model.joints[coord.joint];
    let body = body_of(model, j.child).ok_or_else(|| {
        err(
            ErrorKind::InvalidValue,
            format!(
                "grasp: joint {:?} of {:?} moves no body",
                j.name, coord.name
            ),
        )
    })?;
    let geometry: Vec<usize> = model
        .contact_geometry
        .iter()
        .enumerate()
        .filter(|&(i, g)| i != against && body_of(model, g.frame) == Some(body))
        .map(|(i, _)| i)
        .collect();
    if geometry.is_empty() {
        return Err(err(
            ErrorKind::InvalidValue,
            format!(
                "grasp: coordinate {:?} moves body {:?}, which has no contact geometry (add its skin first)",
                coord.name, model.bodies[body].name
            ),
        ));
    }
    Ok(GraspJoint {
        coordinate: c,
        coordinate_name: coord.name.clone(),
        body: model.bodies[body].name.clone(),
        geometry,
        location: at.clone(),
    })
}

/// Types the task's `grasp` against the applied model (`None` when the task has none).
pub(crate) fn grasp_plan(task: &Task, model: &Model) -> Result<Option<GraspPlan>, TaskError> {
    let Some(g) = &task.grasp else {
        return Ok(None);
    };
    let file = g.file;
    let spec: &GraspSpec = g.value.get_ref();
    let location = task.at(file, &g.value);
    let against = model
        .contact_geometry
        .iter()
        .position(|c| &c.name == spec.against.get_ref())
        .ok_or_else(|| {
            TaskError::at(
                ErrorKind::UnknownName,
                &task.at(file, &spec.against),
                format!(
                    "grasp: model {:?} has no contact geometry {:?}{}",
                    model.name,
                    spec.against.get_ref(),
                    suggest(
                        spec.against.get_ref(),
                        model.contact_geometry.iter().map(|c| c.name.as_str())
                    )
                ),
            )
        })?;
    let target =
        length(task, file, &spec.target_penetration)?.unwrap_or(DEFAULT_TARGET_PENETRATION);
    let tolerance = length(task, file, &spec.tolerance)?.unwrap_or(DEFAULT_GRASP_TOLERANCE);
    let max_penetration = length(task, file, &spec.max_penetration)?.unwrap_or(2.0 * target);
    if tolerance <= 0.0 || tolerance >= target.max(f64::MIN_POSITIVE) {
        let at = spec
            .tolerance
            .as_ref()
            .map_or(location.clone(), |t| task.at(file, t));
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &at,
            format!("grasp: tolerance {tolerance} m must be > 0 and below target_penetration {target} m"),
        ));
    }
    if max_penetration < target + tolerance {
        let at = spec
            .max_penetration
            .as_ref()
            .map_or(location.clone(), |t| task.at(file, t));
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &at,
            format!("grasp: max_penetration {max_penetration} m must be at least target_penetration + tolerance ({} m)", target + tolerance),
        ));
    }
    let mut fingers = Vec::new();
    let mut seen: Vec<usize> = Vec::new();
    for f in &spec.fingers {
        let fs = f.get_ref();
        let at = task.at(file, f);
        if fs.coordinates.is_empty() {
            return Err(TaskError::at(
                ErrorKind::InvalidValue,
                &at,
                format!("grasp: finger {:?} lists no coordinates", fs.name.get_ref()),
            ));
        }
        let mut joints = Vec::new();
        for n in &fs.coordinates {
            let j = joint(task, file, model, against, n)?;
            if seen.contains(&j.coordinate) {
                return Err(TaskError::at(
                    ErrorKind::DuplicateName,
                    &j.location,
                    format!("grasp: coordinate {:?} is listed twice", j.coordinate_name),
                ));
            }
            seen.push(j.coordinate);
            joints.push(j);
        }
        fingers.push(GraspFinger {
            name: fs.name.get_ref().clone(),
            joints,
            location: at,
        });
    }
    if fingers.is_empty() {
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &location,
            "grasp: `fingers` is empty",
        ));
    }
    Ok(Some(GraspPlan {
        against,
        against_name: spec.against.get_ref().clone(),
        target_penetration: target,
        tolerance,
        max_penetration,
        fingers,
        location,
    }))
}
