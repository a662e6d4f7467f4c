//! Errors of path construction and evaluation.

/// What went wrong, with enough context to find it in the model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// A wrap object's dimensions are negative or not finite.
    #[error(
        "wrap object dimensions must be finite and non-negative (ellipsoid semi-axes > 0): {0}"
    )]
    BadWrapDimensions(String),
    /// A quadrant axis index above 2.
    #[error("wrap quadrant axis index {0} is not 0 (x), 1 (y) or 2 (z)")]
    BadQuadrant(usize),
    /// An OpenSim keyword that OpenSim itself would reject.
    #[error("{what} {name:?} is not one OpenSim accepts")]
    BadName {
        /// Which property.
        what: &'static str,
        /// The value given.
        name: String,
    },
    /// A non-finite number in the definition.
    #[error("non-finite value in {0}")]
    NonFinite(String),
    /// A PathWrap names a wrap object index that does not exist.
    #[error("path wrap {path_wrap} refers to wrap object {wrap_object}, but only {count} exist")]
    UnknownWrapObject {
        /// Index of the PathWrap.
        path_wrap: usize,
        /// The wrap object index it names.
        wrap_object: usize,
        /// Number of wrap objects in the definition.
        count: usize,
    },
    /// A PathWrap range names a point beyond the PathPointSet.
    #[error(
        "path wrap {path_wrap} range [{start}, {end}] names a point beyond the {count} path points \
         (1-based; -1 or < 1 means first/last)"
    )]
    BadRange {
        /// Index of the PathWrap.
        path_wrap: usize,
        /// Range start as given.
        start: i32,
        /// Range end as given.
        end: i32,
        /// Number of path points.
        count: usize,
    },
    /// A path needs at least two points.
    #[error("a path needs at least 2 points, got {0}")]
    TooFewPoints(usize),
    /// A ConditionalPathPoint range with min > max or non-finite bounds.
    #[error("path point {point}: conditional range [{min}, {max}] is not a finite interval")]
    BadConditionalRange {
        /// Index of the point in the PathPointSet.
        point: usize,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// The evaluation input is shorter than the definition needs.
    #[error("{what}: the path needs index {needed} but the input has only {given} entries")]
    InputTooShort {
        /// Which input (body poses, body velocities, coordinate values, coordinate speeds).
        what: &'static str,
        /// Largest index used.
        needed: usize,
        /// Length given.
        given: usize,
    },
    /// Fewer than two points are active at this configuration.
    #[error("only {0} path point(s) are active at this configuration; a path needs 2")]
    TooFewActivePoints(usize),
}
