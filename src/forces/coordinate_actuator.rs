//! `CoordinateActuator`: a generalized force `control · optimal_force` on one coordinate's
//! mobility (`Actuators/CoordinateActuator.cpp`, `computeActuation`).
//!
//! `min_control`/`max_control` are recorded but **not applied** in forward simulation (OpenSim
//! does not clamp controls since document version 30513; only static optimization uses them as
//! bounds). The default control is 0.

use handsim_osim::CoordinateActuator as OsimCoordinateActuator;

use crate::model::CoordinateInfo;

/// A `CoordinateActuator` could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("CoordinateActuator '{force}': {message}")]
pub struct CoordinateActuatorError {
    /// The actuator's name.
    pub force: String,
    /// What is wrong.
    pub message: String,
}

/// A built `CoordinateActuator`. Immutable; evaluation does not allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateActuator {
    name: String,
    q_index: usize,
    u_index: usize,
    optimal_force: f64,
    min_control: f64,
    max_control: f64,
}

impl CoordinateActuator {
    /// Builds the actuator named `name` on `coordinate`. A non-finite `optimal_force` or
    /// `min_control > max_control` (or a NaN bound) is an error.
    pub fn new(
        name: &str,
        osim: &OsimCoordinateActuator,
        coordinate: &CoordinateInfo,
    ) -> Result<CoordinateActuator, CoordinateActuatorError> {
        let a = &osim.actuator;
        let fail = |message: String| CoordinateActuatorError {
            force: name.to_string(),
            message,
        };
        if !a.optimal_force.is_finite() {
            return Err(fail(format!(
                "optimal_force is {}; a finite number is required",
                a.optimal_force
            )));
        }
        if a.min_control.is_nan() || a.max_control.is_nan() || a.min_control > a.max_control {
            return Err(fail(format!(
                "control bounds [{}, {}] are not an interval",
                a.min_control, a.max_control
            )));
        }
        Ok(CoordinateActuator {
            name: name.to_string(),
            q_index: coordinate.q_index,
            u_index: coordinate.u_index,
            optimal_force: a.optimal_force,
            min_control: a.min_control,
            max_control: a.max_control,
        })
    }

    /// The actuator's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Index into the system's u (the mobility the force acts on).
    pub fn u_index(&self) -> usize {
        self.u_index
    }

    /// Index into the system's q of the coordinate.
    pub fn q_index(&self) -> usize {
        self.q_index
    }

    /// `optimal_force` (N·m or N per unit control).
    pub fn optimal_force(&self) -> f64 {
        self.optimal_force
    }

    /// `min_control` (default −∞); recorded, not applied in forward simulation.
    pub fn min_control(&self) -> f64 {
        self.min_control
    }

    /// `max_control` (default +∞); recorded, not applied in forward simulation.
    pub fn max_control(&self) -> f64 {
        self.max_control
    }

    /// The generalized force (N·m or N) for `control`: `control · optimal_force`, unclamped.
    pub fn generalized_force(&self, control: f64) -> f64 {
        control * self.optimal_force
    }

    /// Mechanical power (W) delivered at coordinate speed `qdot`: actuation × speed
    /// (OpenSim's `getPower`).
    pub fn power(&self, control: f64, qdot: f64) -> f64 {
        self.generalized_force(control) * qdot
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simbody::CoordinateRef;
    use handsim_osim::{ActuatorCommon, MotionType};

    fn coordinate() -> CoordinateInfo {
        CoordinateInfo {
            name: "c".into(),
            joint: 0,
            coordinate: CoordinateRef {
                body: 0,
                mobility: 0,
            },
            q_index: 1,
            u_index: 1,
            motion_type: MotionType::Rotational,
            range: [-1.0, 1.0],
            default_value: 0.0,
            default_speed: 0.0,
            clamped: false,
            locked: false,
            prescribed: false,
            dependent: false,
            lock_constraint: None,
            prescribed_constraint: None,
        }
    }

    fn element(optimal_force: f64, min: f64, max: f64) -> OsimCoordinateActuator {
        OsimCoordinateActuator {
            actuator: ActuatorCommon {
                optimal_force,
                min_control: min,
                max_control: max,
            },
            coordinate: 0,
        }
    }

    #[test]
    fn force_is_control_times_optimal_force_unclamped() {
        let a = CoordinateActuator::new("act", &element(7.5, -1.0, 1.0), &coordinate()).unwrap();
        assert_eq!(a.generalized_force(0.4), 0.4 * 7.5);
        // Controls beyond the bounds are not clamped in forward simulation.
        assert_eq!(a.generalized_force(3.0), 22.5);
        assert_eq!((a.min_control(), a.max_control()), (-1.0, 1.0));
        assert_eq!(a.power(2.0, 0.5), 7.5);
    }

    #[test]
    fn bad_values_are_errors() {
        let c = coordinate();
        let e = CoordinateActuator::new("act", &element(f64::NAN, 0.0, 1.0), &c).unwrap_err();
        assert!(e.to_string().contains("'act'"));
        assert!(CoordinateActuator::new("act", &element(1.0, 2.0, 1.0), &c).is_err());
    }
}
