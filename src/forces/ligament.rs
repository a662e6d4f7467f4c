//! `Ligament`: a passive path force whose tension depends only on the path length
//! (`Simulation/Model/Ligament.cpp`, `getTension`):
//!
//! T(L) = 0 if L ≤ resting_length (slack; the comparison includes equality), else
//! T(L) = force_length_curve(L / resting_length) · pcsa_force (N).
//!
//! The lengthening speed is not used (no damping), and the curve value is not clipped: a curve
//! that goes negative beyond the resting length gives a compressive (negative) tension, as in
//! OpenSim. OpenSim's default curve (when the element has none) is a 13-point SimmSpline rising
//! from 0 at L/L₀ = 1 to 2 at 1.6; the typed reader supplies the curve the model holds. The
//! path, its length and the application of the tension to the bodies stay with the path-force
//! code (a ligament's path is one of [`crate::Model::paths`], like a muscle's).

use handsim_functions::Function;
use handsim_osim::Ligament as OsimLigament;

/// A `Ligament` could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("Ligament '{force}': {message}")]
pub struct LigamentError {
    /// The ligament's name.
    pub force: String,
    /// What is wrong.
    pub message: String,
}

/// A built `Ligament` tension law. Immutable; evaluation does not allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct Ligament {
    name: String,
    resting_length: f64,
    pcsa_force: f64,
    force_length_curve: Function,
}

impl Ligament {
    /// Builds the ligament named `name`. OpenSim asserts `resting_length > 0` at finalize;
    /// here a non-positive or non-finite resting length, or a non-finite `pcsa_force`, is an
    /// error.
    pub fn new(name: &str, osim: &OsimLigament) -> Result<Ligament, LigamentError> {
        let fail = |message: String| LigamentError {
            force: name.to_string(),
            message,
        };
        if !(osim.resting_length > 0.0 && osim.resting_length.is_finite()) {
            return Err(fail(format!(
                "resting_length {} m must be positive (OpenSim asserts resting_length > 0)",
                osim.resting_length
            )));
        }
        if !osim.pcsa_force.is_finite() {
            return Err(fail(format!(
                "pcsa_force is {}; a finite number is required",
                osim.pcsa_force
            )));
        }
        Ok(Ligament {
            name: name.to_string(),
            resting_length: osim.resting_length,
            pcsa_force: osim.pcsa_force,
            force_length_curve: osim.force_length_curve.clone(),
        })
    }

    /// The ligament's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `resting_length` (m).
    pub fn resting_length(&self) -> f64 {
        self.resting_length
    }

    /// `pcsa_force` (N): the force scale of the normalized curve.
    pub fn pcsa_force(&self) -> f64 {
        self.pcsa_force
    }

    /// Tension (N, pulling the path's ends together) at path length `length` (m).
    pub fn tension(&self, length: f64) -> f64 {
        if length <= self.resting_length {
            return 0.0;
        }
        self.force_length_curve.value1(length / self.resting_length) * self.pcsa_force
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsim_osim::{GeometryPath, Ligament as Osim};

    fn element(rest: f64) -> Osim {
        Osim {
            path: GeometryPath {
                points: Vec::new(),
                wraps: Vec::new(),
            },
            resting_length: rest,
            pcsa_force: 500.0,
            force_length_curve: Function::simm_spline(
                vec![0.0, 1.0, 1.1, 1.2, 2.0],
                vec![0.0, 0.0, 0.05, 0.2, 1.0],
            )
            .unwrap(),
        }
    }

    #[test]
    fn slack_at_and_below_rest_then_curve_times_pcsa() {
        let l = Ligament::new("lig", &element(0.04)).unwrap();
        assert_eq!(l.tension(0.03), 0.0);
        assert_eq!(l.tension(0.04), 0.0);
        let len = 0.046;
        let expected = element(0.04).force_length_curve.value1(len / 0.04) * 500.0;
        assert_eq!(l.tension(len), expected);
        assert!(expected > 0.0);
    }

    #[test]
    fn bad_resting_length_is_an_error() {
        let e = Ligament::new("lig", &element(0.0)).unwrap_err();
        assert!(e.to_string().contains("'lig'"));
        assert!(Ligament::new("lig", &element(f64::NAN)).is_err());
    }
}
