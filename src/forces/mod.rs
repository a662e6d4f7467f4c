//! Force elements of the `ForceSet` as pure models (no Simbody calls): muscles, passive and
//! coordinate forces, actuators and ligaments. Each model is immutable and `Send + Sync`; the
//! [`ForceSet`] lists them with the control and auxiliary-state layouts, and forward dynamics
//! ([`crate::dynamics`]) evaluates them from the system's force callback.
//!
//! | concept | module |
//! |---|---|
//! | the set, control and state layout | `force_set` |
//! | Millard2012EquilibriumMuscle / Thelen2003Muscle binding (typed `.osim` → muscle model) | `muscle` |
//! | the muscle models behind one interface, initial fibre length and equilibrium | `muscle_model` |
//! | PathActuator | `path_actuator` |
//! | CoordinateLimitForce | [`coordinate_limit`] |
//! | FunctionBasedBushingForce | [`bushing`] |
//! | ExpressionBasedCoordinateForce (Lepton expressions, [`handsim_functions::expression`]) | [`expression_coordinate_force`] |
//! | CoordinateActuator | [`coordinate_actuator`] |
//! | Ligament | [`ligament`] |

pub mod bushing;
pub mod coordinate_actuator;
pub mod coordinate_limit;
pub mod expression_coordinate_force;
pub(crate) mod force_set;
pub mod ligament;
pub(crate) mod muscle;
pub(crate) mod muscle_model;
pub(crate) mod path_actuator;

pub use force_set::{ActuatorSlot, Element, ForceRef, ForceSet, ForceSetError, ForceSetOptions};
pub use muscle::{
    delp_parameters, millard_parameters, schutte_parameters, thelen_parameters, MuscleForce,
};
pub use muscle_model::{MuscleDefaults, MuscleModel};
