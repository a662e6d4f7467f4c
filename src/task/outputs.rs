//! The task's outputs at every recorded row of a run: the weld reaction on the dynamometer,
//! the contact normal force per surface and group, a constraint's force — each projected on
//! the task's unit directions in its frame.
//!
//! Sign conventions. `weld_reaction` is the load the joint applies to its child (the
//! dynamometer): the fingers push the massless dynamometer, the weld holds it, so the weld's
//! load on it is opposite to the fingers' push — with the task's palmar (−z) squeeze direction
//! a firmer grip reads larger and positive. `constraint_force` is the load the constraint
//! applies to its second frame's body. Both are expressed in `expressed_in` (ground or a body,
//! at each row's posture).

use handsim_osim::{ConstraintKind, FrameRef};
use handsim_tasks::{AppliedTask, OutputKind};
use serde::Serialize;

use super::contact_normal::ContactNormalPlan;
use super::vector::{dot, rotate, rotate_back, V3};
use crate::dynamics::ForwardRow;
use crate::facade::{Error, Result, Simulator, Trajectory};
use crate::simbody::{BodyRef, Transform};
use crate::State;

/// Values of one output at every recorded row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputSeries {
    /// The output's name.
    pub name: String,
    /// `weld_reaction`, `contact_normal` or `constraint_force`.
    pub kind: &'static str,
    /// Named columns, one value per row: the task's components first, in the task's order
    /// (`contact_normal`: `normal`, the total), then for `contact_normal` each group and each
    /// surface (N).
    pub columns: Vec<(String, Vec<f64>)>,
    /// The names of the columns that are groups (`contact_normal`; e.g. one per digit).
    pub groups: Vec<String>,
}

impl OutputSeries {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.0 == name)
            .map(|c| c.1.as_slice())
    }
}

/// One output resolved against the simulator's model.
#[derive(Clone, Debug)]
pub(crate) enum OutputPlan {
    Weld {
        /// Simbody body the joint mobilizes.
        body: usize,
        /// The joint is reversed: its child is the mobilized body's parent (load negated).
        reversed: bool,
        expressed_in: Option<usize>,
    },
    Constraint {
        /// Index into the system's constraints.
        constraint: usize,
        /// The second frame's body.
        body: BodyRef,
        expressed_in: Option<usize>,
    },
    Contact(ContactNormalPlan),
}

/// The Simbody body of a typed-model base frame (`None` = ground).
pub(crate) fn simbody_body(sim: &Simulator, frame: FrameRef) -> Option<usize> {
    let osim = sim.osim();
    match osim.base_frame(frame) {
        FrameRef::Body(b) => sim.model().body_of_osim(b),
        _ => None,
    }
}

/// Resolves every output of `applied` against `sim` (built from `applied.model`).
pub(crate) fn plan_outputs(sim: &Simulator, applied: &AppliedTask) -> Result<Vec<OutputPlan>> {
    let osim = sim.osim();
    let model = sim.model();
    let labels = sim.forces()?.report_labels(osim);
    let body_of = |f: FrameRef| simbody_body(sim, f);
    applied
        .outputs
        .iter()
        .map(|o| {
            Ok(match &o.kind {
                OutputKind::WeldReaction {
                    joint,
                    expressed_in,
                } => {
                    let body = model
                        .bodies()
                        .iter()
                        .position(|b| b.joint == *joint)
                        .ok_or_else(|| {
                            Error::Input(format!(
                                "output {:?}: joint {:?} mobilizes no body",
                                o.name, osim.joints[*joint].name
                            ))
                        })?;
                    OutputPlan::Weld {
                        body,
                        reversed: model.bodies()[body].reversed,
                        expressed_in: body_of(*expressed_in),
                    }
                }
                OutputKind::ConstraintForce {
                    constraint,
                    expressed_in,
                } => {
                    let name = &osim.constraints[*constraint].name;
                    let k = model
                        .constraints()
                        .iter()
                        .position(|c| &c.name == name)
                        .ok_or_else(|| sim_unknown(sim, "constraint", name, &o.name))?;
                    let frame2 = match &osim.constraints[*constraint].kind {
                        ConstraintKind::Weld { frame2, .. } => *frame2,
                        _ => {
                            return Err(Error::Input(format!(
                                "output {:?}: constraint {name:?} is not a WeldConstraint",
                                o.name
                            )))
                        }
                    };
                    OutputPlan::Constraint {
                        constraint: k,
                        body: body_of(frame2).map_or(BodyRef::Ground, BodyRef::Body),
                        expressed_in: body_of(*expressed_in),
                    }
                }
                OutputKind::ContactNormal {
                    against,
                    geometry,
                    groups,
                } => OutputPlan::Contact(ContactNormalPlan::new(
                    osim, &body_of, &labels, *against, geometry, groups,
                )?),
            })
        })
        .collect()
}

fn sim_unknown(sim: &Simulator, what: &str, name: &str, output: &str) -> Error {
    Error::Input(format!(
        "output {output:?}: the simulator of {} has no {what} {name:?}",
        sim.label()
    ))
}

/// Body poses of one row, from a state of the simulator's model.
pub(crate) struct RowPoses {
    state: State,
}

impl RowPoses {
    pub(crate) fn new(sim: &Simulator) -> Result<RowPoses> {
        let state =
            State::new(std::sync::Arc::clone(sim.model())).map_err(|e| sim.state_error(e))?;
        Ok(RowPoses { state })
    }

    /// Poses the model at `row`'s coordinates.
    fn set(&mut self, sim: &Simulator, row: &ForwardRow) -> Result<()> {
        self.state
            .set_all_q(&row.q)
            .and_then(|_| self.state.set_all_u(&row.u))
            .and_then(|_| self.state.realize())
            .map_err(|e| sim.state_error(e))
    }

    /// X_G,body (`None` = ground).
    fn pose(&self, body: Option<usize>) -> Transform {
        body.map_or(Transform::IDENTITY, |b| self.state.body_transform(b))
    }
}

/// Every output of the task at every row of `trajectory` (which must have its reactions
/// recorded when a weld or constraint output is asked for).
pub(crate) fn evaluate(
    sim: &Simulator,
    applied: &AppliedTask,
    plans: &[OutputPlan],
    trajectory: &Trajectory,
) -> Result<Vec<OutputSeries>> {
    let rows = trajectory.rows();
    let mut series: Vec<OutputSeries> = applied
        .outputs
        .iter()
        .zip(plans)
        .map(|(o, p)| {
            let mut names: Vec<String> = o.components.iter().map(|c| c.0.clone()).collect();
            let mut groups = Vec::new();
            let kind = match p {
                OutputPlan::Weld { .. } => "weld_reaction",
                OutputPlan::Constraint { .. } => "constraint_force",
                OutputPlan::Contact(c) => {
                    groups = c.groups.iter().map(|g| g.0.clone()).collect();
                    names.extend(groups.iter().cloned());
                    names.extend(c.surfaces.iter().map(|s| s.name.clone()));
                    "contact_normal"
                }
            };
            OutputSeries {
                name: o.name.clone(),
                kind,
                columns: names
                    .into_iter()
                    .map(|n| (n, Vec::with_capacity(rows.len())))
                    .collect(),
                groups,
            }
        })
        .collect();
    let mut poses = RowPoses::new(sim)?;
    for (i, row) in rows.iter().enumerate() {
        poses.set(sim, row)?;
        let pose = |b: Option<usize>| poses.pose(b);
        for ((o, plan), out) in applied.outputs.iter().zip(plans).zip(&mut series) {
            let project = |force_g: V3, frame: Option<usize>, out: &mut OutputSeries| {
                let f = rotate_back(&pose(frame), force_g);
                for (k, (_, dir)) in o.components.iter().enumerate() {
                    out.columns[k].1.push(dot(f, *dir));
                }
            };
            match plan {
                OutputPlan::Weld {
                    body,
                    reversed,
                    expressed_in,
                } => {
                    let load = trajectory.reactions(i)?.mobilizers[*body];
                    let s = if *reversed { -1.0 } else { 1.0 };
                    project([s * load[3], s * load[4], s * load[5]], *expressed_in, out);
                }
                OutputPlan::Constraint {
                    constraint,
                    body,
                    expressed_in,
                } => {
                    let c = &trajectory.reactions(i)?.constraints[*constraint];
                    let k = c
                        .bodies
                        .iter()
                        .position(|b| b == body)
                        .unwrap_or(c.bodies.len().saturating_sub(1));
                    let f = c
                        .body_forces
                        .get(k)
                        .map_or([0.0; 3], |l| [l[3], l[4], l[5]]);
                    let ancestor = match c.ancestor {
                        BodyRef::Ground => None,
                        BodyRef::Body(b) => Some(b),
                    };
                    project(rotate(&pose(ancestor), f), *expressed_in, out);
                }
                OutputPlan::Contact(c) => {
                    let normals = c.normals(&row.forces, &pose);
                    let total: f64 = normals.iter().sum();
                    out.columns[0].1.push(total);
                    let ng = c.groups.len();
                    for (k, (_, members)) in c.groups.iter().enumerate() {
                        out.columns[1 + k]
                            .1
                            .push(members.iter().map(|&m| normals[m]).sum());
                    }
                    for (k, n) in normals.iter().enumerate() {
                        out.columns[1 + ng + k].1.push(*n);
                    }
                }
            }
        }
    }
    Ok(series)
}
