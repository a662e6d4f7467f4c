//! `PathActuator`: a tension `control × optimal_force` along a GeometryPath.

/// One PathActuator of the force set.
#[derive(Clone, Debug, PartialEq)]
pub struct PathActuatorForce {
    /// Its name.
    pub name: String,
    /// `appliesForce`.
    pub applies_force: bool,
    /// Index of its path in [`crate::Model::paths`].
    pub path: usize,
    /// Its control slot.
    pub control: usize,
    /// `optimal_force` (N per unit control).
    pub optimal_force: f64,
}

impl PathActuatorForce {
    /// Tension (N) for a control value (no clamping: OpenSim applies no control bounds in
    /// forward dynamics).
    pub fn tension(&self, control: f64) -> f64 {
        control * self.optimal_force
    }
}
