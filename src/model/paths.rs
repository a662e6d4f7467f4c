//! GeometryPaths of the typed model as [`handsim_path::PathDefinition`]s.
//!
//! Bodies are numbered as poses (Ground 0, Simbody body b → b + 1); points and wrap objects on
//! offset frames are re-expressed in their base body. Coordinates keep the typed model's
//! indices (the [`super::State`] hands the path crate coordinate values in that order).

use std::sync::Arc;

use handsim_osim::{
    FrameRef, Model as OsimModel, PathPointKind, Quadrant as OQuadrant, WrapMethod as OMethod,
    WrapShape,
};
use handsim_path::{
    ConstantLocation, MovingCoordinate, PathDefinition, PathPoint, PathWrap, Quadrant,
    SharedFunction, WrapMethod, WrapObject, WrapSurface,
};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::frames::{apply, in_base};
use super::{BuildError, PathInfo};
use crate::simbody::Transform;

fn isometry(x: &Transform) -> Isometry3<f64> {
    let m = Matrix3::from_fn(|i, j| x.rotation[i][j]);
    Isometry3::from_parts(
        Translation3::from(Vector3::from(x.translation)),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
    )
}

fn is_identity(x: &Transform) -> bool {
    *x == Transform::IDENTITY
}

/// Builds one definition per force with a GeometryPath, in ForceSet order.
pub(crate) fn build_paths(
    osim: &OsimModel,
    body_of_osim: &[usize],
) -> Result<Vec<PathInfo>, BuildError> {
    let pose = |base: FrameRef| -> usize {
        match base {
            FrameRef::Body(i) => body_of_osim[i] + 1,
            _ => 0,
        }
    };
    let mut out = Vec::new();
    for (fi, f) in osim.forces.iter().enumerate() {
        let Some(gp) = f.path() else { continue };
        let err = |message: String| BuildError::Path {
            force: f.name.clone(),
            message,
        };
        let mut points = Vec::with_capacity(gp.points.len());
        for p in &gp.points {
            let (base, x) = in_base(osim, p.frame);
            let body = pose(base);
            let point = match &p.kind {
                PathPointKind::Fixed { location } => PathPoint::Fixed {
                    body,
                    location: Vector3::from(apply(&x, *location)),
                },
                PathPointKind::Conditional {
                    location,
                    coordinate,
                    range,
                } => PathPoint::Conditional {
                    body,
                    location: Vector3::from(apply(&x, *location)),
                    coordinate: *coordinate,
                    range: *range,
                },
                PathPointKind::Moving {
                    functions,
                    coordinates,
                } => {
                    if !is_identity(&x) {
                        return Err(err(format!(
                            "MovingPathPoint '{}' is on an offset frame; only points fixed \
                             directly to a body or ground are supported",
                            p.name
                        )));
                    }
                    let first = coordinates.iter().flatten().next().copied();
                    if coordinates.iter().flatten().any(|&c| Some(c) != first) {
                        return Err(err(format!(
                            "MovingPathPoint '{}' follows different coordinates on its axes",
                            p.name
                        )));
                    }
                    let comp = |k: usize| -> SharedFunction {
                        if coordinates[k].is_none() && first.is_some() {
                            // No coordinate on this axis: OpenSim evaluates f(0).
                            SharedFunction(Arc::new(ConstantLocation(functions[k].value1(0.0))))
                        } else {
                            SharedFunction::from_function(functions[k].clone())
                        }
                    };
                    let coordinate = match first {
                        Some(c) => {
                            let co = osim.coordinates.get(c).ok_or_else(|| {
                                err(format!("MovingPathPoint '{}': bad coordinate", p.name))
                            })?;
                            Some(MovingCoordinate {
                                index: c,
                                range_min: co.range[0],
                                range_max: co.range[1],
                            })
                        }
                        None => None,
                    };
                    PathPoint::Moving {
                        body,
                        functions: [comp(0), comp(1), comp(2)],
                        coordinate,
                    }
                }
            };
            points.push(point);
        }
        let mut objects = Vec::with_capacity(gp.wraps.len());
        let mut wraps = Vec::with_capacity(gp.wraps.len());
        for w in &gp.wraps {
            let o = osim
                .wrap_objects
                .get(w.wrap_object)
                .ok_or_else(|| err(format!("PathWrap '{}': unknown wrap object", w.name)))?;
            let (base, x) = in_base(osim, o.frame);
            let surface = match o.shape {
                WrapShape::Cylinder { radius, length } => WrapSurface::Cylinder { radius, length },
                WrapShape::Sphere { radius } => WrapSurface::Sphere { radius },
                WrapShape::Ellipsoid { dimensions } => WrapSurface::Ellipsoid {
                    dimensions: Vector3::from(dimensions),
                },
                WrapShape::Torus {
                    inner_radius,
                    outer_radius,
                } => WrapSurface::Torus {
                    inner_radius,
                    outer_radius,
                },
            };
            let quadrant = match o.quadrant {
                OQuadrant::All => Quadrant::All,
                OQuadrant::Positive(a) => Quadrant::Positive(a),
                OQuadrant::Negative(a) => Quadrant::Negative(a),
            };
            let mut obj = WrapObject::new(
                surface,
                pose(base),
                Vector3::from(o.xyz_body_rotation),
                Vector3::from(o.translation),
                quadrant,
                o.active,
            )
            .map_err(|e| err(format!("wrap object '{}': {e}", o.name)))?;
            if !is_identity(&x) {
                obj.transform = isometry(&x) * obj.transform;
            }
            wraps.push(PathWrap {
                wrap_object: objects.len(),
                method: match w.method {
                    OMethod::Hybrid => WrapMethod::Hybrid,
                    OMethod::Midpoint => WrapMethod::Midpoint,
                    OMethod::Axial => WrapMethod::Axial,
                },
                range: w.range,
            });
            objects.push(obj);
        }
        let definition =
            PathDefinition::new(points, objects, wraps).map_err(|e| err(e.to_string()))?;
        out.push(PathInfo {
            name: f.name.clone(),
            force: fi,
            definition,
        });
    }
    Ok(out)
}
