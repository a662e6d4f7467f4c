//! The task's non-edit parts as typed SI data, checked against the applied model: simulation
//! settings, outputs, free parameters, objective terms and optimiser settings.

use handsim_optim::{AnnealingSettings, CmaesSettings};
use handsim_osim::{ForceKind, FrameRef, Model};
use serde::Serialize;

use crate::controls::{ControlTable, ControlValue};
use crate::error::{ErrorKind, TaskError};
use crate::load::Task;
use crate::quantity::Dimension;
use crate::schema::{Name, TermSpec};
use crate::suggest::suggest;

/// Forward-simulation settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Simulation {
    /// s.
    pub initial_time: f64,
    /// s.
    pub final_time: f64,
    /// Integrator name (e.g. `RungeKuttaMerson`).
    pub integrator: String,
    /// Integrator accuracy.
    pub accuracy: f64,
    /// s, if given.
    pub report_interval: Option<f64>,
}

/// The integrators the simulator offers (names as in OpenSim).
pub const INTEGRATORS: [&str; 6] = [
    "RungeKuttaMerson",
    "RungeKuttaFeldberg",
    "SemiExplicitEuler2",
    "RungeKutta3",
    "RungeKutta2",
    "ExplicitEuler",
];

/// A measured quantity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Output {
    /// Its name.
    pub name: String,
    /// What is measured.
    pub kind: OutputKind,
    /// Named components: unit directions in the kind's frame (already rotated).
    pub components: Vec<(String, [f64; 3])>,
}

/// Output kinds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum OutputKind {
    /// Reaction force of joint `joint` on its child, expressed in `expressed_in`.
    WeldReaction {
        /// Index into `Model::joints`.
        joint: usize,
        /// Frame of the components.
        expressed_in: FrameRef,
    },
    /// Normal force on each of `geometry` against the surface `against`, summed.
    ContactNormal {
        /// Index into `Model::contact_geometry` of the instrumented surface.
        against: usize,
        /// The surfaces summed, each with the contact forces whose records give its load.
        geometry: Vec<ContactSource>,
        /// Named subsets reported separately (indices into `Model::contact_geometry`, each one
        /// of `geometry`).
        groups: Vec<(String, Vec<usize>)>,
    },
    /// Force of constraint `constraint`, expressed in `expressed_in`.
    ConstraintForce {
        /// Index into `Model::constraints`.
        constraint: usize,
        /// Frame of the components.
        expressed_in: FrameRef,
    },
}

/// One surface of a `contact_normal` output and where its load is recorded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactSource {
    /// Index into `Model::contact_geometry`.
    pub geometry: usize,
    /// Indices into `Model::forces` of the contact forces holding both this geometry and the
    /// output's `against` surface: the one force named by `force`, or every member of the
    /// family `force` names (`<force>_<geometry>`, from `add_elastic_foundation` with
    /// `pairs_with`) that holds both. No other geometry of these forces is on this one's body,
    /// so each force's record of the body is the load on this surface alone.
    pub forces: Vec<usize>,
}

/// An output component reference (`output` or `output.component`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OutputRef {
    /// Index into the outputs.
    pub output: usize,
    /// Index into its components (0 when it has one).
    pub component: usize,
}

/// The optimised controls.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FreeParameters {
    /// Indices into [`ControlTable::controls`], in the order of the optimiser's vector.
    pub controls: Vec<usize>,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// `uniform` or `midpoint`.
    pub start: String,
}

/// One objective term (angles in degrees as the authors wrote them).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Term {
    /// `weight · mean(output)`.
    Mean {
        /// The component.
        output: OutputRef,
        /// Weight.
        weight: f64,
    },
    /// `weight · mean|q − q0|`, degrees.
    MeanAbsChange {
        /// Coordinate index.
        coordinate: usize,
        /// q0, rad (the initial posture's value).
        reference: f64,
        /// Weight per degree.
        weight: f64,
    },
    /// `penalty` per off-axis component with |mean| > ratio·|mean axial|.
    OffAxisPenalty {
        /// Axial component.
        axial: OutputRef,
        /// Off-axis components.
        off_axis: Vec<OutputRef>,
        /// Ratio.
        ratio: f64,
        /// Penalty each.
        penalty: f64,
    },
    /// `weight · mean|q − q0|` (degrees) when max|q − q0| ≥ threshold.
    ExcursionPenalty {
        /// Coordinate index.
        coordinate: usize,
        /// q0, rad.
        reference: f64,
        /// rad.
        threshold: f64,
        /// Weight per degree.
        weight: f64,
    },
}

/// Optimiser settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Optimizer {
    /// MATLAB-style simulated annealing.
    SimulatedAnnealing(AnnealingSettings),
    /// CMA-ES.
    Cmaes(CmaesSettings),
}

/// Optimiser settings and run plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OptimizerPlan {
    /// The method and its settings.
    pub method: Optimizer,
    /// Independent runs.
    pub runs: u32,
    /// Runs summarised.
    pub report_best: u32,
    /// Seed of the first run.
    pub seed: u64,
}

fn unknown(task: &Task, file: usize, n: &Name, what: &str, candidates: Vec<&str>) -> TaskError {
    TaskError::at(
        ErrorKind::UnknownName,
        &task.at(file, n),
        format!(
            "no {what} {:?}{}",
            n.get_ref(),
            suggest(n.get_ref(), candidates)
        ),
    )
}

fn rotate(axis: [f64; 3], angle: f64, v: [f64; 3]) -> [f64; 3] {
    // Rodrigues: v cosθ + (k×v) sinθ + k(k·v)(1 − cosθ).
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let k = axis.map(|x| x / n);
    let (s, c) = angle.sin_cos();
    let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    let kx = [
        k[1] * v[2] - k[2] * v[1],
        k[2] * v[0] - k[0] * v[2],
        k[0] * v[1] - k[1] * v[0],
    ];
    std::array::from_fn(|i| v[i] * c + kx[i] * s + k[i] * kv * (1.0 - c))
}

/// `[simulation]`.
pub(crate) fn simulation(task: &Task) -> Result<Simulation, TaskError> {
    let Some(s) = &task.simulation else {
        return Ok(Simulation {
            initial_time: 0.0,
            final_time: 0.0,
            integrator: INTEGRATORS[0].into(),
            accuracy: 1e-5,
            report_interval: None,
        });
    };
    let (f, v) = (s.file, &s.value);
    let integrator = match &v.integrator {
        Some(n) if !INTEGRATORS.contains(&n.get_ref().as_str()) => {
            return Err(unknown(task, f, n, "integrator", INTEGRATORS.to_vec()));
        }
        Some(n) => n.get_ref().clone(),
        None => INTEGRATORS[0].into(),
    };
    let initial_time = v.initial_time.map_or(0.0, |t| t.0);
    let final_time = v.final_time.get_ref().0;
    if final_time.partial_cmp(&initial_time) != Some(std::cmp::Ordering::Greater) {
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &task.at(f, &v.final_time),
            format!("final_time {final_time} s must be after initial_time {initial_time} s"),
        ));
    }
    Ok(Simulation {
        initial_time,
        final_time,
        integrator,
        accuracy: v.accuracy.as_ref().map_or(1e-5, |a| a.get_ref().0),
        report_interval: v.report_interval.as_ref().map(|r| r.get_ref().0),
    })
}

fn frame_named(task: &Task, file: usize, model: &Model, n: &Name) -> Result<FrameRef, TaskError> {
    if n.get_ref() == "ground" {
        return Ok(FrameRef::Ground);
    }
    model
        .body_index(n.get_ref())
        .map(FrameRef::Body)
        .ok_or_else(|| {
            unknown(
                task,
                file,
                n,
                "body",
                model.bodies.iter().map(|b| b.name.as_str()).collect(),
            )
        })
}

fn components(
    map: &std::collections::BTreeMap<Name, [crate::quantity::Number; 3]>,
    axis: [f64; 3],
    angle: f64,
) -> Vec<(String, [f64; 3])> {
    map.iter()
        .map(|(k, d)| (k.get_ref().clone(), rotate(axis, angle, d.map(|x| x.0))))
        .collect()
}

/// `[[outputs]]`.
pub(crate) fn outputs(task: &Task, model: &Model) -> Result<Vec<Output>, TaskError> {
    let mut out = Vec::new();
    for o in &task.outputs {
        let (f, spec) = (o.file, o.value.get_ref());
        let kinds = [
            spec.weld_reaction.is_some(),
            spec.contact_normal.is_some(),
            spec.constraint_force.is_some(),
        ];
        if kinds.iter().filter(|k| **k).count() != 1 {
            return Err(TaskError::at(ErrorKind::Schema, &task.at(f, &o.value), "an output needs exactly one of `weld_reaction`, `contact_normal`, `constraint_force`"));
        }
        let geom = |n: &Name| {
            model
                .contact_geometry
                .iter()
                .position(|g| &g.name == n.get_ref())
                .ok_or_else(|| {
                    unknown(
                        task,
                        f,
                        n,
                        "contact geometry",
                        model
                            .contact_geometry
                            .iter()
                            .map(|g| g.name.as_str())
                            .collect(),
                    )
                })
        };
        let (kind, comps) = if let Some(w) = &spec.weld_reaction {
            let joint = model.joint_index(w.joint.get_ref()).ok_or_else(|| {
                unknown(
                    task,
                    f,
                    &w.joint,
                    "joint",
                    model.joints.iter().map(|j| j.name.as_str()).collect(),
                )
            })?;
            let expressed_in = match &w.expressed_in {
                Some(n) => frame_named(task, f, model, n)?,
                None => model.base_frame(model.joints[joint].parent),
            };
            let angle = match &w.rotation {
                Some(r) => r.get_ref().si(Dimension::AngleDegrees, &task.at(f, r))?,
                None => 0.0,
            };
            let axis = w.rotate_about.map_or([0.0, 0.0, 1.0], |a| a.map(|x| x.0));
            (
                OutputKind::WeldReaction {
                    joint,
                    expressed_in,
                },
                components(&w.components, axis, angle),
            )
        } else if let Some(c) = &spec.contact_normal {
            let against = geom(&c.against)?;
            let mut geometry = Vec::new();
            for n in &c.geometry {
                let g = geom(n)?;
                let forces = contact_forces_of(task, f, model, &c.force, g, against)?;
                for &k in &forces {
                    shares_no_body(task, f, model, n, g, k)?;
                }
                geometry.push(ContactSource {
                    geometry: g,
                    forces,
                });
            }
            let mut groups = Vec::new();
            for (g, members) in &c.groups {
                let mut list = Vec::new();
                for m in members {
                    let i = geom(m)?;
                    if !geometry.iter().any(|s| s.geometry == i) {
                        return Err(TaskError::at(
                            ErrorKind::InvalidValue,
                            &task.at(f, m),
                            format!(
                                "group {:?}: {:?} is not one of this output's `geometry`",
                                g.get_ref(),
                                m.get_ref()
                            ),
                        ));
                    }
                    list.push(i);
                }
                groups.push((g.get_ref().clone(), list));
            }
            (
                OutputKind::ContactNormal {
                    against,
                    geometry,
                    groups,
                },
                vec![("normal".to_string(), [0.0; 3])],
            )
        } else {
            let c = spec
                .constraint_force
                .as_ref()
                .expect("one kind checked above");
            let constraint = model
                .constraints
                .iter()
                .position(|x| &x.name == c.constraint.get_ref())
                .ok_or_else(|| {
                    unknown(
                        task,
                        f,
                        &c.constraint,
                        "constraint",
                        model.constraints.iter().map(|x| x.name.as_str()).collect(),
                    )
                })?;
            let expressed_in = match &c.expressed_in {
                Some(n) => frame_named(task, f, model, n)?,
                None => FrameRef::Ground,
            };
            (
                OutputKind::ConstraintForce {
                    constraint,
                    expressed_in,
                },
                components(&c.components, [0.0, 0.0, 1.0], 0.0),
            )
        };
        out.push(Output {
            name: spec.name.get_ref().clone(),
            kind,
            components: comps,
        });
    }
    Ok(out)
}

/// Whether contact force `k` holds geometry `g`.
fn holds(model: &Model, k: usize, g: usize) -> bool {
    match &model.forces[k].kind {
        ForceKind::ElasticFoundation(c) | ForceKind::HuntCrossley(c) => {
            c.parameters.iter().any(|p| p.geometry.contains(&g))
        }
        _ => false,
    }
}

/// The contact forces `name` gives for surface `g` against `against`: the force of that name,
/// or the members `<name>_*` of the family it names that hold both surfaces.
fn contact_forces_of(
    task: &Task,
    file: usize,
    model: &Model,
    name: &Name,
    g: usize,
    against: usize,
) -> Result<Vec<usize>, TaskError> {
    let n = name.get_ref();
    let is_contact = |k: usize| {
        matches!(
            model.forces[k].kind,
            ForceKind::ElasticFoundation(_) | ForceKind::HuntCrossley(_)
        )
    };
    let gname = &model.contact_geometry[g].name;
    let aname = &model.contact_geometry[against].name;
    if let Some(k) = model.force_index(n) {
        if !is_contact(k) {
            return Err(TaskError::at(
                ErrorKind::InvalidValue,
                &task.at(file, name),
                format!("force {n:?} is not a contact force"),
            ));
        }
        if !(holds(model, k, g) && holds(model, k, against)) {
            return Err(TaskError::at(
                ErrorKind::InvalidValue,
                &task.at(file, name),
                format!("contact force {n:?} does not hold both {gname:?} and {aname:?}"),
            ));
        }
        return Ok(vec![k]);
    }
    let prefix = format!("{n}_");
    let family: Vec<usize> = (0..model.forces.len())
        .filter(|&k| is_contact(k) && model.forces[k].name.starts_with(&prefix))
        .collect();
    if family.is_empty() {
        return Err(unknown(
            task,
            file,
            name,
            "contact force or family of contact forces",
            model
                .forces
                .iter()
                .enumerate()
                .filter(|(k, _)| is_contact(*k))
                .map(|(_, x)| x.name.as_str())
                .collect(),
        ));
    }
    let forces: Vec<usize> = family
        .into_iter()
        .filter(|&k| holds(model, k, g) && holds(model, k, against))
        .collect();
    if forces.is_empty() {
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &task.at(file, name),
            format!("no force of the family {n:?} holds both {gname:?} and {aname:?}"),
        ));
    }
    Ok(forces)
}

/// A contact force records one load per body: refuse a surface that shares its body with
/// another geometry of the same force (its record could not be separated).
fn shares_no_body(
    task: &Task,
    file: usize,
    model: &Model,
    at: &Name,
    g: usize,
    k: usize,
) -> Result<(), TaskError> {
    let body = |i: usize| model.base_frame(model.contact_geometry[i].frame);
    let (ForceKind::ElasticFoundation(c) | ForceKind::HuntCrossley(c)) = &model.forces[k].kind
    else {
        return Ok(());
    };
    let other = c
        .parameters
        .iter()
        .flat_map(|p| p.geometry.iter().copied())
        .find(|&o| o != g && body(o) == body(g));
    match other {
        None => Ok(()),
        Some(o) => Err(TaskError::at(
            ErrorKind::InvalidValue,
            &task.at(file, at),
            format!(
                "{:?} shares its body with {:?} in contact force {:?}: the force's record of that \
                 body mixes both (use add_elastic_foundation with pairs_with, one force per pair)",
                model.contact_geometry[g].name,
                model.contact_geometry[o].name,
                model.forces[k].name
            ),
        )),
    }
}

fn output_ref(
    task: &Task,
    file: usize,
    outputs: &[Output],
    n: &Name,
) -> Result<OutputRef, TaskError> {
    let (o, c) = n.get_ref().split_once('.').unwrap_or((n.get_ref(), ""));
    let output = outputs.iter().position(|x| x.name == o).ok_or_else(|| {
        unknown(
            task,
            file,
            n,
            "output",
            outputs.iter().map(|x| x.name.as_str()).collect(),
        )
    })?;
    let comps = &outputs[output].components;
    let component = if c.is_empty() && comps.len() == 1 {
        0
    } else {
        comps.iter().position(|x| x.0 == c).ok_or_else(|| {
            TaskError::at(
                ErrorKind::UnknownName,
                &task.at(file, n),
                format!(
                    "output {o:?} has no component {c:?} (it has {})",
                    comps
                        .iter()
                        .map(|x| x.0.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?
    };
    Ok(OutputRef { output, component })
}

/// `[parameters]`: marks the listed controls free.
pub(crate) fn parameters(
    task: &Task,
    controls: &mut ControlTable,
) -> Result<FreeParameters, TaskError> {
    let Some(p) = &task.parameters else {
        return Ok(FreeParameters {
            controls: Vec::new(),
            lower: 0.0,
            upper: 1.0,
            start: "uniform".into(),
        });
    };
    let (f, v) = (p.file, &p.value);
    let mut free = Vec::new();
    for n in &v.controls {
        let Some(i) = controls.index(n.get_ref()) else {
            return Err(unknown(
                task,
                f,
                n,
                "control (a remaining muscle or a group)",
                controls.controls.iter().map(|c| c.name.as_str()).collect(),
            ));
        };
        if let ControlValue::Fixed(x) = controls.controls[i].value {
            return Err(TaskError::at(
                ErrorKind::InvalidValue,
                &task.at(f, n),
                format!(
                    "control {:?} is fixed at {x} by fix_controls and cannot also be free",
                    n.get_ref()
                ),
            ));
        }
        controls.controls[i].value = ControlValue::Free;
        free.push(i);
    }
    let lower = v.lower.as_ref().map_or(0.0, |x| x.get_ref().0);
    let upper = v.upper.as_ref().map_or(1.0, |x| x.get_ref().0);
    if lower.partial_cmp(&upper) != Some(std::cmp::Ordering::Less) {
        let at = v
            .upper
            .as_ref()
            .map(|u| task.at(f, u))
            .unwrap_or_else(|| task.at(f, &v.controls[0]));
        return Err(TaskError::at(
            ErrorKind::InvalidValue,
            &at,
            format!("bounds [{lower}, {upper}] are empty"),
        ));
    }
    let start = match &v.start {
        Some(s) if s.get_ref() != "uniform" && s.get_ref() != "midpoint" => {
            return Err(unknown(
                task,
                f,
                s,
                "start rule",
                vec!["uniform", "midpoint"],
            ));
        }
        Some(s) => s.get_ref().clone(),
        None => "uniform".into(),
    };
    Ok(FreeParameters {
        controls: free,
        lower,
        upper,
        start,
    })
}

/// `[objective]`.
pub(crate) fn objective(
    task: &Task,
    model: &Model,
    outputs: &[Output],
) -> Result<Vec<Term>, TaskError> {
    let Some(o) = &task.objective else {
        return Ok(Vec::new());
    };
    let f = o.file;
    let coord = |n: &Name| {
        model.coordinate_index(n.get_ref()).ok_or_else(|| {
            unknown(
                task,
                f,
                n,
                "coordinate",
                model.coordinates.iter().map(|c| c.name.as_str()).collect(),
            )
        })
    };
    let mut terms = Vec::new();
    for t in &o.value.terms {
        terms.push(match t.get_ref() {
            TermSpec::Mean { output, weight } => Term::Mean {
                output: output_ref(task, f, outputs, output)?,
                weight: weight.0,
            },
            TermSpec::MeanAbsChange { coordinate, weight } => {
                let c = coord(coordinate)?;
                Term::MeanAbsChange {
                    coordinate: c,
                    reference: model.coordinates[c].default_value,
                    weight: weight.0,
                }
            }
            TermSpec::OffAxisPenalty {
                axial,
                off_axis,
                ratio,
                penalty,
            } => Term::OffAxisPenalty {
                axial: output_ref(task, f, outputs, axial)?,
                off_axis: off_axis
                    .iter()
                    .map(|n| output_ref(task, f, outputs, n))
                    .collect::<Result<_, _>>()?,
                ratio: ratio.0,
                penalty: penalty.0,
            },
            TermSpec::ExcursionPenalty {
                coordinate,
                threshold,
                weight,
            } => {
                let c = coord(coordinate)?;
                Term::ExcursionPenalty {
                    coordinate: c,
                    reference: model.coordinates[c].default_value,
                    threshold: threshold
                        .get_ref()
                        .si(Dimension::AngleDegrees, &task.at(f, threshold))?,
                    weight: weight.0,
                }
            }
        });
    }
    Ok(terms)
}

/// `[optimizer]`.
pub(crate) fn optimizer(task: &Task) -> Result<Option<OptimizerPlan>, TaskError> {
    let Some(o) = &task.optimizer else {
        return Ok(None);
    };
    let (f, v) = (o.file, &o.value);
    let preset = v.preset.as_ref().map(|p| p.get_ref().as_str());
    let method = match v.method.get_ref().as_str() {
        "simulated_annealing" => {
            let mut s = match preset {
                Some("mcfarland2023") => AnnealingSettings::mcfarland2023(),
                Some("default") | None => AnnealingSettings::default(),
                Some(_) => {
                    return Err(unknown(
                        task,
                        f,
                        v.preset.as_ref().expect("some"),
                        "preset",
                        vec!["mcfarland2023", "default"],
                    ))
                }
            };
            if let Some(x) = v.function_tolerance {
                s.function_tolerance = x.0;
            }
            if let Some(x) = v.stall_iteration_limit {
                s.stall_iteration_limit = Some(x);
            }
            if let Some(x) = v.max_function_evaluations {
                s.max_function_evaluations = Some(x);
            }
            if let Some(x) = v.initial_temperature {
                s.initial_temperature = x.0;
            }
            if let Some(x) = v.reanneal_interval {
                s.reanneal_interval = x;
            }
            Optimizer::SimulatedAnnealing(s)
        }
        "cmaes" => {
            let mut s = CmaesSettings::default();
            if let Some(x) = v.function_tolerance {
                s.tol_fun = x.0;
            }
            if let Some(x) = v.max_function_evaluations {
                s.max_function_evaluations = Some(x);
            }
            if let Some(x) = v.initial_step {
                s.initial_step = x.0;
            }
            if let Some(x) = v.population {
                s.population = Some(x);
            }
            Optimizer::Cmaes(s)
        }
        _ => {
            return Err(unknown(
                task,
                f,
                &v.method,
                "optimizer method",
                vec!["simulated_annealing", "cmaes"],
            ))
        }
    };
    let runs = v.runs.unwrap_or(1);
    Ok(Some(OptimizerPlan {
        method,
        runs,
        report_best: v.report_best.unwrap_or(runs),
        seed: v.seed.unwrap_or(1),
    }))
}
