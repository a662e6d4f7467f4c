//! Errors of the muscle crate: invalid parameters (at construction) and failed solves (at
//! evaluation). None of them panics; the caller adds the muscle's name and the time.

/// An error building a curve or muscle, or evaluating a muscle state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MuscleError {
    /// A curve parameter is outside the range OpenSim's curve factory accepts.
    #[error("{curve}: invalid parameter: {message}")]
    InvalidCurveParameter {
        /// The curve class, e.g. `TendonForceLengthCurve`.
        curve: &'static str,
        /// What is wrong and what range is allowed.
        message: String,
    },
    /// A muscle property is outside the range OpenSim accepts at finalize.
    #[error("invalid property `{property}` = {value}: {message}")]
    InvalidProperty {
        /// The OpenSim property name, e.g. `minimum_activation`.
        property: &'static str,
        /// The offending value.
        value: f64,
        /// What is wrong and what range is allowed.
        message: String,
    },
    /// The damped-model fibre-velocity Newton solve did not reach its tolerance in 20 iterations
    /// (OpenSim: "Fiber velocity Newton method did not converge").
    #[error(
        "fiber velocity Newton method did not converge: residual {residual} N exceeds {tolerance} N"
    )]
    FiberVelocityNotConverged {
        /// Last force residual (N).
        residual: f64,
        /// Tolerance (N).
        tolerance: f64,
    },
    /// The state is singular for the model variant (OpenSim throws the same condition).
    #[error("singular muscle state: {0}")]
    Singular(&'static str),
}

impl MuscleError {
    /// [`MuscleError::InvalidProperty`] for OpenSim property `property` holding `value`.
    pub(crate) fn invalid_property(property: &'static str, value: f64, message: &str) -> Self {
        MuscleError::InvalidProperty {
            property,
            value,
            message: message.into(),
        }
    }
}

/// Failure of the static fibre-length equilibrium (OpenSim's `MuscleCannotEquilibrate`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// Newton iterations reached their limit with the fibre above its minimum length.
    #[error(
        "failed to compute muscle equilibrium: solution error {residual} N exceeds tolerance \
         {tolerance} N after {iterations} Newton iterations (activation {activation}, fiber \
         length {fiber_length} m)"
    )]
    NotConverged {
        /// |F_fibre·cosφ − F_tendon| at the last iterate (N).
        residual: f64,
        /// Tolerance (N).
        tolerance: f64,
        /// Iterations taken.
        iterations: usize,
        /// Activation used (clamped).
        activation: f64,
        /// Last fibre length (m).
        fiber_length: f64,
    },
}
