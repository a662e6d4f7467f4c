//! Wrap objects: the shared result types and one file per surface.
//!
//! CONTRACT (shared by the files of this module): every `wrap_*` function takes the two path
//! points `p1`, `p2` of one path segment **expressed in the wrap object's own frame** (metres) and
//! returns a [`WrapOutcome`]. Tangent points in the result are in the same frame.

use nalgebra::Vector3;

/// Which side of a wrap object a path may wrap over (OpenSim `quadrant`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quadrant {
    /// `all` (also OpenSim's "Unassigned"): no restriction.
    All,
    /// `+x`, `+y` or `+z`: axis index 0, 1 or 2, positive side.
    Positive(usize),
    /// `-x`, `-y` or `-z`: axis index 0, 1 or 2, negative side.
    Negative(usize),
}

impl Quadrant {
    /// Parses OpenSim's `quadrant` property as `WrapObject::extendFinalizeFromProperties` does:
    /// `x`/`+x`/`X`/`+X`, `-x`/`-X` (same for y, z), `all`/`ALL`/`All`, and `Unassigned` (the
    /// default) as [`Quadrant::All`]; anything else is an error (OpenSim refuses the model).
    pub fn from_opensim(name: &str) -> Result<Quadrant, crate::PathError> {
        Ok(match name {
            "-x" | "-X" => Quadrant::Negative(0),
            "x" | "+x" | "X" | "+X" => Quadrant::Positive(0),
            "-y" | "-Y" => Quadrant::Negative(1),
            "y" | "+y" | "Y" | "+Y" => Quadrant::Positive(1),
            "-z" | "-Z" => Quadrant::Negative(2),
            "z" | "+z" | "Z" | "+Z" => Quadrant::Positive(2),
            "all" | "ALL" | "All" | "Unassigned" => Quadrant::All,
            other => {
                return Err(crate::PathError::BadName {
                    what: "wrap quadrant",
                    name: other.to_string(),
                })
            }
        })
    }
}

impl WrapMethod {
    /// Parses OpenSim's `PathWrap` `method` as `PathWrap::extendConnectToModel` does: `hybrid`,
    /// `midpoint`, `axial` (each also Capitalised or UPPER case), `Unassigned` = hybrid.
    pub fn from_opensim(name: &str) -> Result<WrapMethod, crate::PathError> {
        Ok(match name {
            "hybrid" | "Hybrid" | "HYBRID" | "Unassigned" => WrapMethod::Hybrid,
            "midpoint" | "Midpoint" | "MIDPOINT" => WrapMethod::Midpoint,
            "axial" | "Axial" | "AXIAL" => WrapMethod::Axial,
            other => {
                return Err(crate::PathError::BadName {
                    what: "wrap method",
                    name: other.to_string(),
                })
            }
        })
    }
}

/// How an ellipsoid wrap chooses its wrapping plane (OpenSim `PathWrap.method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMethod {
    /// `hybrid` (default): blend of the Frans and fan methods.
    Hybrid,
    /// `midpoint`: plane through the chord midpoint.
    Midpoint,
    /// `axial`: Frans method only.
    Axial,
}

/// Where a segment wraps over a surface.
#[derive(Clone, Debug, PartialEq)]
pub struct WrapResult {
    /// First tangent point (on the `p1` side), wrap frame, m.
    pub r1: Vector3<f64>,
    /// Second tangent point (on the `p2` side), wrap frame, m.
    pub r2: Vector3<f64>,
    /// Length of the path over the surface between `r1` and `r2`, m.
    pub surface_length: f64,
    /// Points along the surface path from `r1` to `r2` (for display and checks; may be empty).
    pub surface_points: Vec<Vector3<f64>>,
}

/// OpenSim's wrap return codes, with the wrap geometry where there is one.
#[derive(Clone, Debug, PartialEq)]
pub enum WrapOutcome {
    /// An end point lies inside the object: no wrap.
    InsideRadius,
    /// The segment does not wrap.
    NoWrap,
    /// The segment wraps although the straight line does not intersect the object (quadrant case).
    Wrapped(WrapResult),
    /// The straight segment intersects the object: it must wrap.
    Mandatory(WrapResult),
}

pub mod cylinder;
pub mod ellipsoid;
pub mod lm_root_1d;
pub mod math;
pub mod object;
pub mod sphere;
pub mod torus;

pub use object::{WrapAction, WrapObject, WrapSurface};
