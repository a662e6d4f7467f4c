//! Path points: fixed (`PathPoint`), conditional (`ConditionalPathPoint`) and moving
//! (`MovingPathPoint`), and what a path needs from each at one configuration.

use nalgebra::Vector3;
use std::fmt;
use std::sync::Arc;

/// A function of one coordinate giving one component of a MovingPathPoint's location (m) and
/// its first derivative (m per rad or m per m). Implemented for `handsim_functions::Function`
/// and for [`ConstantLocation`]; implement it to plug in any other function type.
pub trait LocationFunction: Send + Sync {
    /// f(x).
    fn value(&self, x: f64) -> f64;
    /// df/dx at x.
    fn derivative(&self, x: f64) -> f64;
}

/// A constant location component (OpenSim's default `Constant(0)` for a MovingPathPoint axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantLocation(pub f64);

impl LocationFunction for ConstantLocation {
    fn value(&self, _x: f64) -> f64 {
        self.0
    }
    fn derivative(&self, _x: f64) -> f64 {
        0.0
    }
}

impl LocationFunction for handsim_functions::Function {
    fn value(&self, x: f64) -> f64 {
        self.value1(x)
    }
    fn derivative(&self, x: f64) -> f64 {
        self.d1(x)
    }
}

impl SharedFunction {
    /// Wraps an OpenSim function read from a model.
    pub fn from_function(f: handsim_functions::Function) -> SharedFunction {
        SharedFunction(Arc::new(f))
    }
}

/// A shared, thread-safe location function.
#[derive(Clone)]
pub struct SharedFunction(pub Arc<dyn LocationFunction>);

impl fmt::Debug for SharedFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("LocationFunction")
    }
}

/// The coordinate a MovingPathPoint follows, with the range its location is clamped to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingCoordinate {
    /// Index into the coordinate values/speeds.
    pub index: usize,
    /// Coordinate `range` minimum (rad or m).
    pub range_min: f64,
    /// Coordinate `range` maximum (rad or m).
    pub range_max: f64,
}

/// One entry of a path's PathPointSet.
#[derive(Clone, Debug)]
pub enum PathPoint {
    /// `PathPoint`: fixed in a body.
    Fixed {
        /// Body index.
        body: usize,
        /// Location in the body frame, m.
        location: Vector3<f64>,
    },
    /// `ConditionalPathPoint`: fixed in a body, in the path only while
    /// `range[0] − 1e-5 ≤ q ≤ range[1] + 1e-5` (q in rad or m). Without a coordinate it is
    /// never active.
    Conditional {
        /// Body index.
        body: usize,
        /// Location in the body frame, m.
        location: Vector3<f64>,
        /// Index of the coordinate, if connected.
        coordinate: Option<usize>,
        /// Active range `[min, max]`.
        range: [f64; 2],
    },
    /// `MovingPathPoint`: location component i = fᵢ(clamp(q, range_min, range_max)) in the
    /// body frame (fᵢ(0) without a coordinate); velocity and ∂P/∂q use the *unclamped* q:
    /// vᵢ = fᵢ′(q)·q̇. OpenSim requires the three components to follow the same coordinate.
    Moving {
        /// Body index.
        body: usize,
        /// x, y, z location functions.
        functions: [SharedFunction; 3],
        /// The coordinate, if any.
        coordinate: Option<MovingCoordinate>,
    },
}

/// Tolerance of the ConditionalPathPoint range test (rad or m).
pub const CONDITIONAL_RANGE_TOLERANCE: f64 = 1e-5;

impl PathPoint {
    /// Body the point is fixed to (or moves in).
    pub fn body(&self) -> usize {
        match self {
            PathPoint::Fixed { body, .. }
            | PathPoint::Conditional { body, .. }
            | PathPoint::Moving { body, .. } => *body,
        }
    }

    /// Largest coordinate index the point reads, if any.
    pub fn coordinate(&self) -> Option<usize> {
        match self {
            PathPoint::Fixed { .. } => None,
            PathPoint::Conditional { coordinate, .. } => *coordinate,
            PathPoint::Moving { coordinate, .. } => coordinate.map(|c| c.index),
        }
    }

    /// Whether the point is in the path for coordinate values `q`.
    pub fn is_active(&self, q: &[f64]) -> bool {
        match self {
            PathPoint::Conditional {
                coordinate: Some(c),
                range,
                ..
            } => {
                let v = q[*c];
                v >= range[0] - CONDITIONAL_RANGE_TOLERANCE
                    && v <= range[1] + CONDITIONAL_RANGE_TOLERANCE
            }
            PathPoint::Conditional {
                coordinate: None, ..
            } => false,
            _ => true,
        }
    }

    /// Location in the body frame (m) for coordinate values `q`.
    pub fn location(&self, q: &[f64]) -> Vector3<f64> {
        match self {
            PathPoint::Fixed { location, .. } | PathPoint::Conditional { location, .. } => {
                *location
            }
            PathPoint::Moving {
                functions,
                coordinate,
                ..
            } => {
                let x = match coordinate {
                    // SimTK::clamp(low, v, high).
                    Some(c) => {
                        let v = q[c.index];
                        if v < c.range_min {
                            c.range_min
                        } else if v > c.range_max {
                            c.range_max
                        } else {
                            v
                        }
                    }
                    None => 0.0,
                };
                Vector3::new(
                    functions[0].0.value(x),
                    functions[1].0.value(x),
                    functions[2].0.value(x),
                )
            }
        }
    }

    /// ∂P/∂q in the body frame (m per coordinate unit), at the unclamped q; zero for points
    /// that do not move in their body.
    pub fn d_location_dq(&self, q: &[f64]) -> Vector3<f64> {
        match self {
            PathPoint::Moving {
                functions,
                coordinate: Some(c),
                ..
            } => {
                let x = q[c.index];
                Vector3::new(
                    functions[0].0.derivative(x),
                    functions[1].0.derivative(x),
                    functions[2].0.derivative(x),
                )
            }
            _ => Vector3::zeros(),
        }
    }

    /// Velocity relative to the body, in the body frame (m/s): ∂P/∂q·q̇.
    pub fn velocity_in_body(&self, q: &[f64], u: &[f64]) -> Vector3<f64> {
        match self {
            PathPoint::Moving {
                coordinate: Some(c),
                ..
            } => self.d_location_dq(q) * u[c.index],
            _ => Vector3::zeros(),
        }
    }
}
