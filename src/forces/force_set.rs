//! [`ForceSet`]: every force of a typed model that forward dynamics applies, in ForceSet order,
//! with the control vector layout and the auxiliary (Z) state layout.

use handsim_muscle::Millard2012Muscle;
use handsim_osim::{ForceKind, Model as OsimModel};

use super::muscle::{millard_parameters, MuscleForce};
use super::path_actuator::PathActuatorForce;
use crate::Model;

/// Why a force set could not be built.
#[derive(Debug, thiserror::Error)]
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
         Millard2012EquilibriumMuscle, PathActuator{}",
        list.join(", "),
        extra_supported()
    )]
    Unsupported {
        /// `name (Type)` of each unsupported force.
        list: Vec<String>,
    },
}

fn extra_supported() -> &'static str {
    ""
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

/// Options of [`ForceSet::build`].
#[derive(Clone, Debug, Default)]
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
    pub(crate) actuators: Vec<ActuatorSlot>,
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
            actuators: vec![],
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
                ForceKind::Millard2012(m) => {
                    let params = millard_parameters(m);
                    let model_m =
                        Millard2012Muscle::new(params).map_err(|e| invalid(e.to_string()))?;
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
                    set.muscles.push(MuscleForce {
                        name: f.name.clone(),
                        force: fi,
                        applies_force: f.applies_force,
                        path: path_of()?,
                        control,
                        model: model_m,
                        activation_state,
                        fiber_length_state,
                    });
                }
                ForceKind::PathActuator(a) => {
                    set.path_actuators.push(PathActuatorForce {
                        name: f.name.clone(),
                        applies_force: f.applies_force,
                        path: path_of()?,
                        control,
                        optimal_force: a.actuator.optimal_force,
                    });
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
    /// Warnings found while building (e.g. suspicious units).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}
