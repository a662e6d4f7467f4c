//! [`GraspReport`]: what the grasp solver did — each closing joint's final value and why it
//! stopped, each segment's penetration into the grasped surface at the solved posture — as a
//! table, as JSON, and as located errors for segments that start too deep.

use handsim_tasks::{AppliedTask, ErrorKind, GraspPlan, Location, TaskError};
use serde::Serialize;

/// Why a closing joint stopped where it did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointStop {
    /// The segments it moves reached the target penetration.
    Touched,
    /// It reached the end of its range without touching.
    RangeEnd,
    /// Its segments penetrate deeper than the target even at the start of its range.
    TooDeepAtRangeStart,
}

/// How a segment meets the grasped surface at the solved posture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentContact {
    /// Penetration within `[−tolerance, max_penetration]`.
    Touching,
    /// Apart (clearance above the tolerance).
    NoContact,
    /// Deeper than `max_penetration`.
    TooDeep,
}

/// One closing joint and the segment it moves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointReport {
    /// Index into the model's coordinates.
    pub coordinate: usize,
    /// The coordinate's name.
    pub coordinate_name: String,
    /// Its solved value (rad).
    pub value: f64,
    /// Why it stopped.
    pub stop: JointStop,
    /// The segment (body) it moves.
    pub body: String,
    /// The segment's surfaces.
    pub geometry: Vec<String>,
    /// The segment's penetration into the grasped surface at the solved posture (m, the
    /// deepest of its surfaces; negative: clearance).
    pub penetration: f64,
    /// Touching, apart or too deep.
    pub contact: SegmentContact,
    /// Where the coordinate was named in the task file.
    #[serde(skip)]
    pub location: Location,
}

/// One finger.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FingerReport {
    /// Its name.
    pub name: String,
    /// Proximal first.
    pub joints: Vec<JointReport>,
}

/// The solved grasp.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspReport {
    /// The grasped surface.
    pub against: String,
    /// Target penetration (m).
    pub target_penetration: f64,
    /// Search tolerance (m).
    pub tolerance: f64,
    /// Deepest penetration accepted (m).
    pub max_penetration: f64,
    /// The fingers.
    pub fingers: Vec<FingerReport>,
    /// Posture evaluations the search took.
    pub evaluations: usize,
}

impl GraspReport {
    /// The solved closing-joint values: `(coordinate index, name, rad)`.
    pub fn posture(&self) -> Vec<(usize, String, f64)> {
        self.joints()
            .map(|j| (j.coordinate, j.coordinate_name.clone(), j.value))
            .collect()
    }

    /// Every joint of every finger.
    pub fn joints(&self) -> impl Iterator<Item = &JointReport> {
        self.fingers.iter().flat_map(|f| f.joints.iter())
    }

    /// Whether every segment touches (none apart, none too deep).
    pub fn all_touching(&self) -> bool {
        self.joints().all(|j| j.contact == SegmentContact::Touching)
    }

    /// A located error for each segment deeper than `max_penetration` at the solved posture
    /// (geometry that starts buried: the elastic foundation would start with a huge force),
    /// the first one returned with the others listed.
    pub fn check(&self) -> Result<(), TaskError> {
        let deep: Vec<&JointReport> = self
            .joints()
            .filter(|j| j.contact == SegmentContact::TooDeep)
            .collect();
        let Some(first) = deep.first() else {
            return Ok(());
        };
        let list: Vec<String> = deep
            .iter()
            .map(|j| {
                format!(
                    "{} ({}) {:.2} mm",
                    j.body,
                    j.coordinate_name,
                    j.penetration * 1e3
                )
            })
            .collect();
        Err(TaskError::at(
            ErrorKind::Geometry,
            &first.location,
            format!(
                "grasp: at the start {} {:?} deeper than max_penetration {:.2} mm even with the finger opened to its range end: {}",
                if deep.len() == 1 {
                    "one segment penetrates"
                } else {
                    "segments penetrate"
                },
                self.against,
                self.max_penetration * 1e3,
                list.join(", ")
            ),
        ))
    }

    /// Writes the solved values into the task: the model's coordinate default values and its
    /// `initial_posture` list (replacing entries of the same coordinates).
    pub fn apply_to(&self, task: &mut AppliedTask) {
        for (c, name, v) in self.posture() {
            if let Some(coord) = task.model.coordinates.get_mut(c) {
                coord.default_value = v;
            }
            match task.initial_posture.iter_mut().find(|p| p.0 == c) {
                Some(p) => p.2 = v,
                None => task.initial_posture.push((c, name, v)),
            }
        }
    }

    /// A text table: one row per segment (finger, coordinate, degrees, stop, body,
    /// penetration in mm, contact).
    pub fn table(&self) -> String {
        let mut out = format!(
            "grasp against {:?}: target {:.3} mm, tolerance {:.3} mm, max {:.3} mm ({} evaluations)\n",
            self.against,
            self.target_penetration * 1e3,
            self.tolerance * 1e3,
            self.max_penetration * 1e3,
            self.evaluations
        );
        out.push_str(&format!(
            "{:<8} {:<18} {:>8} {:<24} {:<20} {:>10} {}\n",
            "finger", "coordinate", "deg", "stop", "segment", "pen. mm", "contact"
        ));
        for f in &self.fingers {
            for j in &f.joints {
                out.push_str(&format!(
                    "{:<8} {:<18} {:>8.2} {:<24} {:<20} {:>10.3} {}\n",
                    f.name,
                    j.coordinate_name,
                    j.value.to_degrees(),
                    format!("{:?}", j.stop),
                    j.body,
                    j.penetration * 1e3,
                    match j.contact {
                        SegmentContact::Touching => "touching",
                        SegmentContact::NoContact => "NO CONTACT",
                        SegmentContact::TooDeep => "TOO DEEP",
                    }
                ));
            }
        }
        out
    }

    /// The report of a plan's joints (helper for the solver).
    pub(crate) fn skeleton(plan: &GraspPlan) -> GraspReport {
        GraspReport {
            against: plan.against_name.clone(),
            target_penetration: plan.target_penetration,
            tolerance: plan.tolerance,
            max_penetration: plan.max_penetration,
            fingers: Vec::new(),
            evaluations: 0,
        }
    }
}
