//! [`ForceSet`]: every force of a typed model that forward dynamics applies, in ForceSet order,
//! with the control vector layout and the auxiliary (Z) state layout.

use handsim_muscle::{Delp1990Muscle, Millard2012Muscle, Schutte1993Muscle, Thelen2003Muscle};
use handsim_osim::{ForceKind, Model as OsimModel};

use super::bushing::FunctionBasedBushing;
use super::coordinate_actuator::CoordinateActuator;
use super::coordinate_limit::CoordinateLimit;
use super::expression_coordinate_force::ExpressionCoordinateForce;
use super::ligament::Ligament;
use super::muscle::{
    delp_parameters, millard_parameters, schutte_parameters, thelen_parameters, MuscleForce,
};
use super::muscle_model::MuscleModel;
use super::path_actuator::PathActuatorForce;
use crate::model::ContactForceInfo;
use crate::Model;

/// Why a force set could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ForceSetError {
    /// A force's parameters are invalid (the message names the force).
    #[error("force '{force}': {message}")]
    Invalid {
        /// The force's name.
        force: String,
        /// What is wrong.
        message: String,
    },
    /// Forces of types forward dynamics does not apply yet; every one is listed.
    #[error(
        "forward dynamics does not support these forces yet: {}; supported: \
         Millard2012EquilibriumMuscle, Thelen2003Muscle, Schutte1993Muscle_Deprecated, \
         Delp1990Muscle_Deprecated, PathActuator{}",
        list.join(", "),
        extra_supported()
    )]
    Unsupported {
        /// `name (Type)` of each unsupported force.
        list: Vec<String>,
    },
}

fn extra_supported() -> &'static str {
    ", CoordinateLimitForce, FunctionBasedBushingForce, ExpressionBasedCoordinateForce, \
     CoordinateActuator, Ligament"
}

/// A force with its `appliesForce` flag and its slot (control or auxiliary state) if any.
#[derive(Debug)]
pub struct Element<T> {
    /// The element model.
    pub model: T,
    /// `appliesForce`.
    pub applies_force: bool,
    /// Control slot (actuators) or auxiliary-state slot (a limit force's dissipated energy).
    pub slot: Option<usize>,
    /// Path index (ligaments).
    pub path: Option<usize>,
}

/// One actuator's slot in the control vector (OpenSim's order: actuators in ForceSet order,
/// one control each).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActuatorSlot {
    /// The actuator's name.
    pub name: String,
    /// Index into `handsim_osim::Model::forces`.
    pub force: usize,
    /// OpenSim type name.
    pub type_name: &'static str,
}

/// Where a force of the set lives (its kind and index in that kind's list), in ForceSet order:
/// the order of OpenSim's ForceReporter columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceRef {
    /// [`ForceSet::muscles`] index.
    Muscle(usize),
    /// Path actuator index.
    PathActuator(usize),
    /// [`ForceSet::coordinate_limits`] index.
    CoordinateLimit(usize),
    /// [`ForceSet::bushings`] index.
    Bushing(usize),
    /// Expression-based coordinate force index.
    Expression(usize),
    /// Coordinate actuator index.
    CoordinateActuator(usize),
    /// [`ForceSet::ligaments`] index.
    Ligament(usize),
    /// Contact force (HuntCrossleyForce, ElasticFoundationForce) index into
    /// [`crate::Model::contact_forces`]; Simbody computes its forces.
    Contact(usize),
}

/// Options of [`ForceSet::build`].
#[derive(Clone, Debug, Default)]
#[non_exhaustive]
pub struct ForceSetOptions {
    /// Leave out forces forward dynamics does not support (each is listed in
    /// [`ForceSet::skipped`]) instead of failing.
    pub allow_unsupported: bool,
}

/// The forces forward dynamics applies. Immutable and `Send + Sync`; built once per model and
/// shared by every simulation.
#[derive(Debug)]
pub struct ForceSet {
    pub(crate) muscles: Vec<MuscleForce>,
    pub(crate) path_actuators: Vec<PathActuatorForce>,
    pub(crate) limits: Vec<Element<CoordinateLimit>>,
    pub(crate) bushings: Vec<Element<FunctionBasedBushing>>,
    pub(crate) expressions: Vec<Element<ExpressionCoordinateForce>>,
    pub(crate) expression_names: Vec<String>,
    pub(crate) coordinate_actuators: Vec<Element<CoordinateActuator>>,
    pub(crate) ligaments: Vec<Element<Ligament>>,
    pub(crate) contacts: Vec<ContactForceInfo>,
    pub(crate) actuators: Vec<ActuatorSlot>,
    pub(crate) order: Vec<ForceRef>,
    pub(crate) state_names: Vec<String>,
    pub(crate) skipped: Vec<String>,
    pub(crate) warnings: Vec<String>,
}

impl ForceSet {
    /// Builds the force set of `osim` for `model` (which must have been built from `osim`).
    pub fn build(
        osim: &OsimModel,
        model: &Model,
        options: &ForceSetOptions,
    ) -> Result<ForceSet, ForceSetError> {
        let mut set = ForceSet {
            muscles: vec![],
            path_actuators: vec![],
            limits: vec![],
            bushings: vec![],
            expressions: vec![],
            expression_names: vec![],
            coordinate_actuators: vec![],
            ligaments: vec![],
            contacts: vec![],
            actuators: vec![],
            order: vec![],
            state_names: vec![],
            skipped: vec![],
            warnings: vec![],
        };
        let mut unsupported = vec![];
        for (fi, f) in osim.forces.iter().enumerate() {
            let invalid = |message: String| ForceSetError::Invalid {
                force: f.name.clone(),
                message,
            };
            let path_of = || {
                model
                    .path_index(&f.name)
                    .ok_or_else(|| ForceSetError::Invalid {
                        force: f.name.clone(),
                        message: "its path was not built".into(),
                    })
            };
            let control = set.actuators.len();
            match &f.kind {
                ForceKind::Millard2012(_)
                | ForceKind::Thelen2003(_)
                | ForceKind::Schutte1993(_)
                | ForceKind::Delp1990(_) => {
                    let model_m = match &f.kind {
                        ForceKind::Millard2012(m) => MuscleModel::Millard2012(Box::new(
                            Millard2012Muscle::new(millard_parameters(m))
                                .map_err(|e| invalid(e.to_string()))?,
                        )),
                        ForceKind::Thelen2003(m) => MuscleModel::Thelen2003(Box::new(
                            Thelen2003Muscle::new(thelen_parameters(m))
                                .map_err(|e| invalid(e.to_string()))?,
                        )),
                        ForceKind::Schutte1993(m) => MuscleModel::Schutte1993(Box::new(
                            Schutte1993Muscle::new(schutte_parameters(m))
                                .map_err(|e| invalid(e.to_string()))?,
                        )),
                        ForceKind::Delp1990(m) => MuscleModel::Delp1990(Box::new(
                            Delp1990Muscle::new(delp_parameters(m))
                                .map_err(|e| invalid(e.to_string()))?,
                        )),
                        _ => unreachable!("matched above"),
                    };
                    let params = model_m.parameters();
                    let activation_state = (!params.ignore_activation_dynamics).then(|| {
                        set.state_names
                            .push(format!("/forceset/{}/activation", f.name));
                        set.state_names.len() - 1
                    });
                    let fiber_length_state = (!params.ignore_tendon_compliance).then(|| {
                        set.state_names
                            .push(format!("/forceset/{}/fiber_length", f.name));
                        set.state_names.len() - 1
                    });
                    // Delp1990's third state, after the two of its base class
                    let fiber_velocity_state = model_m.has_fiber_velocity_state().then(|| {
                        set.state_names
                            .push(format!("/forceset/{}/fiber_velocity", f.name));
                        set.state_names.len() - 1
                    });
                    set.order.push(ForceRef::Muscle(set.muscles.len()));
                    set.muscles.push(MuscleForce {
                        name: f.name.clone(),
                        force: fi,
                        applies_force: f.applies_force,
                        path: path_of()?,
                        control,
                        model: model_m,
                        activation_state,
                        fiber_length_state,
                        fiber_velocity_state,
                    });
                }
                ForceKind::PathActuator(a) => {
                    set.order
                        .push(ForceRef::PathActuator(set.path_actuators.len()));
                    set.path_actuators.push(PathActuatorForce {
                        name: f.name.clone(),
                        applies_force: f.applies_force,
                        path: path_of()?,
                        control,
                        optimal_force: a.actuator.optimal_force,
                    });
                }
                ForceKind::CoordinateActuator(a) => {
                    let c = &model.coordinates()[a.coordinate];
                    set.order
                        .push(ForceRef::CoordinateActuator(set.coordinate_actuators.len()));
                    set.coordinate_actuators.push(Element {
                        model: CoordinateActuator::new(&f.name, a, c)
                            .map_err(|e| invalid(e.to_string()))?,
                        applies_force: f.applies_force,
                        slot: Some(control),
                        path: None,
                    });
                }
                ForceKind::CoordinateLimit(l) => {
                    let c = &model.coordinates()[l.coordinate];
                    let (m, warnings) =
                        CoordinateLimit::new(&f.name, l, c).map_err(|e| invalid(e.to_string()))?;
                    set.warnings.extend(warnings);
                    let slot = m.computes_dissipation_energy().then(|| {
                        set.state_names
                            .push(format!("/forceset/{}/dissipatedEnergy", f.name));
                        set.state_names.len() - 1
                    });
                    set.order.push(ForceRef::CoordinateLimit(set.limits.len()));
                    set.limits.push(Element {
                        model: m,
                        applies_force: f.applies_force,
                        slot,
                        path: None,
                    });
                    continue;
                }
                ForceKind::FunctionBasedBushing(b) => {
                    set.order.push(ForceRef::Bushing(set.bushings.len()));
                    set.bushings.push(Element {
                        model: FunctionBasedBushing::new(&f.name, b, osim, model)
                            .map_err(|e| invalid(e.to_string()))?,
                        applies_force: f.applies_force,
                        slot: None,
                        path: None,
                    });
                    continue;
                }
                ForceKind::ExpressionBasedCoordinate(x) => {
                    let c = &model.coordinates()[x.coordinate];
                    set.order.push(ForceRef::Expression(set.expressions.len()));
                    set.expression_names.push(f.name.clone());
                    set.expressions.push(Element {
                        model: ExpressionCoordinateForce::new(&f.name, x, c)
                            .map_err(|e| invalid(e.to_string()))?,
                        applies_force: f.applies_force,
                        slot: None,
                        path: None,
                    });
                    continue;
                }
                ForceKind::Ligament(l) => {
                    set.order.push(ForceRef::Ligament(set.ligaments.len()));
                    set.ligaments.push(Element {
                        model: Ligament::new(&f.name, l).map_err(|e| invalid(e.to_string()))?,
                        applies_force: f.applies_force,
                        slot: None,
                        path: Some(path_of()?),
                    });
                    continue;
                }
                ForceKind::HuntCrossley(_) | ForceKind::ElasticFoundation(_) => {
                    let info = model
                        .contact_forces()
                        .iter()
                        .find(|c| c.force == fi)
                        .ok_or_else(|| invalid("its contact force was not built".into()))?;
                    set.order.push(ForceRef::Contact(set.contacts.len()));
                    set.contacts.push(info.clone());
                    continue;
                }
                _ => {
                    unsupported.push(format!("{} ({})", f.name, f.type_name()));
                    continue;
                }
            }
            set.actuators.push(ActuatorSlot {
                name: f.name.clone(),
                force: fi,
                type_name: f.type_name(),
            });
        }
        if !unsupported.is_empty() {
            if !options.allow_unsupported {
                return Err(ForceSetError::Unsupported { list: unsupported });
            }
            set.skipped = unsupported;
        }
        Ok(set)
    }

    /// The muscles, in ForceSet order.
    pub fn muscles(&self) -> &[MuscleForce] {
        &self.muscles
    }
    /// The control vector layout.
    pub fn actuators(&self) -> &[ActuatorSlot] {
        &self.actuators
    }
    /// Number of controls.
    pub fn num_controls(&self) -> usize {
        self.actuators.len()
    }
    /// Control slot of the actuator named `name`.
    pub fn control_index(&self, name: &str) -> Option<usize> {
        self.actuators.iter().position(|a| a.name == name)
    }
    /// Index of the muscle named `name` in [`ForceSet::muscles`].
    pub fn muscle_index(&self, name: &str) -> Option<usize> {
        self.muscles.iter().position(|m| m.name == name)
    }
    /// OpenSim's names of the auxiliary states, in Z order
    /// (`/forceset/<muscle>/activation`, `/forceset/<muscle>/fiber_length`, ...).
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }
    /// Number of auxiliary (Z) states.
    pub fn num_states(&self) -> usize {
        self.state_names.len()
    }
    /// Forces left out (with `allow_unsupported`), as `name (Type)`.
    pub fn skipped(&self) -> &[String] {
        &self.skipped
    }
    /// Every force, in ForceSet order.
    pub fn order(&self) -> &[ForceRef] {
        &self.order
    }

    /// OpenSim's ForceReporter column labels, in ForceSet order: a muscle, path actuator,
    /// ligament, coordinate actuator or expression force its name; a limit force its name and
    /// `<name>.PotentialEnergy`; a bushing its 12 record labels; a contact force
    /// `<name>.<frame>.force.X/Y/Z`, `<name>.<frame>.torque.X/Y/Z` per geometry.
    pub fn report_labels(&self, osim: &OsimModel) -> Vec<String> {
        let mut out = Vec::new();
        let name_of = |force: usize| osim.forces[force].name.clone();
        for r in &self.order {
            match *r {
                ForceRef::Muscle(k) => out.push(self.muscles[k].name.clone()),
                ForceRef::PathActuator(k) => out.push(self.path_actuators[k].name.clone()),
                ForceRef::CoordinateLimit(k) => {
                    let n = self.limits[k].model.name().to_string();
                    out.push(format!("{n}.PotentialEnergy"));
                    out.insert(out.len() - 1, n);
                }
                ForceRef::Bushing(k) => out.extend(self.bushings[k].model.record_labels()),
                ForceRef::Ligament(k) => out.push(self.ligaments[k].model.name().to_string()),
                ForceRef::CoordinateActuator(k) => {
                    out.push(self.coordinate_actuators[k].model.name().to_string())
                }
                ForceRef::Expression(k) => {
                    let _ = name_of;
                    out.push(self.expression_names[k].clone())
                }
                ForceRef::Contact(k) => out.extend(self.contacts[k].record_labels()),
            }
        }
        out
    }

    /// The CoordinateLimitForces.
    pub fn coordinate_limits(&self) -> &[Element<CoordinateLimit>] {
        &self.limits
    }
    /// The FunctionBasedBushingForces.
    pub fn bushings(&self) -> &[Element<FunctionBasedBushing>] {
        &self.bushings
    }
    /// The Ligaments.
    pub fn ligaments(&self) -> &[Element<Ligament>] {
        &self.ligaments
    }
    /// The contact forces, in ForceSet order.
    pub fn contact_forces(&self) -> &[ContactForceInfo] {
        &self.contacts
    }
    /// Warnings found while building (e.g. suspicious units).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}
