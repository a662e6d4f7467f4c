//! The `contact_normal` output: the normal force each listed surface receives from the
//! instrumented `against` surface, per surface, per group and in total.
//!
//! Rule (general: any contact force, any shapes). A contact force's ForceReporter record of a
//! body is the resultant force F and moment T about the body's origin O, in ground; the tasks
//! crate guarantees no other geometry of that force is on the surface's body, so the record is
//! this surface's contact alone (the records of several forces holding it are summed). The
//! resultant acts along the line p(s) = O + (F × T)/|F|² + s·F/|F|; the contact point is taken
//! as the point of that line closest to the surface's centroid (area-weighted for a mesh). The
//! normal there is the outward normal of the `against` surface nearest that point — of the mesh
//! triangle nearest to it, the sphere's radial direction, the half-space's −x — and the output
//! is F · n: positive when the surface presses on `against`, tangential (friction) load left
//! out. No force gives 0.

use handsim_osim::{ContactShape, FrameRef, Model as OsimModel};

use super::vector::{add, apply, apply_back, cross, dot, norm, rotate, scale, sub, V3};
use crate::facade::{Error, Result};
use crate::model::frames::{compose, in_base};
use crate::simbody::{body_xyz_rotation, Transform};

/// A mesh triangle in its body's frame, with its outward unit normal and a bounding sphere.
#[derive(Clone, Debug)]
struct Triangle {
    v: [V3; 3],
    normal: V3,
    center: V3,
    radius: f64,
}

/// The shape of the instrumented surface, in its body's frame.
#[derive(Clone, Debug)]
enum AgainstShape {
    Mesh(Vec<Triangle>),
    Sphere { center: V3 },
    HalfSpace { normal: V3 },
}

/// One surface summed by the output.
#[derive(Clone, Debug)]
pub(crate) struct SurfacePlan {
    /// Geometry name.
    pub name: String,
    /// Simbody body index (`None` = ground).
    pub body: Option<usize>,
    /// Centroid in the body frame (m).
    centroid: V3,
    /// Index in the ForceReporter row of each record's `force.X` (force XYZ, torque XYZ follow).
    records: Vec<usize>,
}

/// A `contact_normal` output resolved against the simulator's model.
#[derive(Clone, Debug)]
pub(crate) struct ContactNormalPlan {
    pub surfaces: Vec<SurfacePlan>,
    /// Simbody body of the `against` surface (`None` = ground).
    pub against_body: Option<usize>,
    against: AgainstShape,
    /// Group names and the positions in `surfaces` of their members.
    pub groups: Vec<(String, Vec<usize>)>,
}

/// X_B,geom of contact geometry `g` in its base body and that body (typed-model index).
fn geometry_in_body(osim: &OsimModel, g: usize) -> (FrameRef, Transform) {
    let geom = &osim.contact_geometry[g];
    let (base, x_bf) = in_base(osim, geom.frame);
    let x_fg = Transform {
        rotation: body_xyz_rotation(geom.orientation),
        translation: geom.location,
    };
    (base, compose(&x_bf, &x_fg))
}

fn mesh_of(osim: &OsimModel, g: usize) -> Result<Option<handsim_mesh::TriangleMesh>> {
    let geom = &osim.contact_geometry[g];
    match &geom.shape {
        ContactShape::Mesh { resolved, .. } => handsim_mesh::load_contact_mesh(resolved)
            .map(Some)
            .map_err(|e| Error::Input(format!("contact geometry {:?}: {e}", geom.name))),
        _ => Ok(None),
    }
}

impl ContactNormalPlan {
    /// Resolves the output: bodies, centroids, record columns (`labels`: the ForceReporter
    /// labels of the simulator), the `against` shape.
    pub(crate) fn new(
        osim: &OsimModel,
        body_of: &dyn Fn(FrameRef) -> Option<usize>,
        labels: &[String],
        against: usize,
        geometry: &[handsim_tasks::ContactSource],
        groups: &[(String, Vec<usize>)],
    ) -> Result<ContactNormalPlan> {
        let mut surfaces = Vec::new();
        for s in geometry {
            let geom = &osim.contact_geometry[s.geometry];
            let (base, x_bg) = geometry_in_body(osim, s.geometry);
            let local = match (&geom.shape, mesh_of(osim, s.geometry)?) {
                (_, Some(m)) => surface_centroid(&m),
                _ => [0.0; 3],
            };
            let frame = osim.frame_name(geom.frame);
            let mut records = Vec::new();
            for &f in &s.forces {
                let label = format!("{}.{frame}.force.X", osim.forces[f].name);
                let j = labels.iter().position(|l| *l == label).ok_or_else(|| {
                    Error::Input(format!(
                        "contact output: the simulator records no {label:?} (is force {:?} enabled?)",
                        osim.forces[f].name
                    ))
                })?;
                records.push(j);
            }
            surfaces.push(SurfacePlan {
                name: geom.name.clone(),
                body: body_of(base),
                centroid: apply(&x_bg, local),
                records,
            });
        }
        let (base, x_bg) = geometry_in_body(osim, against);
        let shape = match (
            &osim.contact_geometry[against].shape,
            mesh_of(osim, against)?,
        ) {
            (_, Some(m)) => AgainstShape::Mesh(triangles(&m, &x_bg)),
            (ContactShape::Sphere { .. }, None) => AgainstShape::Sphere {
                center: x_bg.translation,
            },
            _ => AgainstShape::HalfSpace {
                normal: rotate(&x_bg, [-1.0, 0.0, 0.0]),
            },
        };
        let groups = groups
            .iter()
            .map(|(name, members)| {
                let pos = members
                    .iter()
                    .filter_map(|g| geometry.iter().position(|s| s.geometry == *g))
                    .collect();
                (name.clone(), pos)
            })
            .collect();
        Ok(ContactNormalPlan {
            surfaces,
            against_body: body_of(base),
            against: shape,
            groups,
        })
    }

    /// The normal force of every surface (N) at one row: `forces` the ForceReporter values,
    /// `pose` the ground pose of a Simbody body (`None` = ground).
    pub(crate) fn normals(
        &self,
        forces: &[f64],
        pose: &dyn Fn(Option<usize>) -> Transform,
    ) -> Vec<f64> {
        let x_ga = pose(self.against_body);
        self.surfaces
            .iter()
            .map(|s| {
                let mut f = [0.0; 3];
                let mut t = [0.0; 3];
                for &j in &s.records {
                    let r = |k: usize| forces.get(j + k).copied().unwrap_or(0.0);
                    f = add(f, [r(0), r(1), r(2)]);
                    t = add(t, [r(3), r(4), r(5)]);
                }
                let f2 = dot(f, f);
                if !(f2 > 0.0 && f2.is_finite()) {
                    return 0.0;
                }
                let x_gb = pose(s.body);
                let origin = x_gb.translation;
                let on_line = add(origin, scale(cross(f, t), 1.0 / f2));
                let unit = scale(f, 1.0 / f2.sqrt());
                let c = apply(&x_gb, s.centroid);
                let point = add(on_line, scale(unit, dot(sub(c, on_line), unit)));
                let n = rotate(&x_ga, self.normal_at(apply_back(&x_ga, point)));
                dot(f, n)
            })
            .collect()
    }

    /// Outward unit normal of the `against` surface nearest `p` (its body frame).
    fn normal_at(&self, p: V3) -> V3 {
        match &self.against {
            AgainstShape::HalfSpace { normal } => *normal,
            AgainstShape::Sphere { center } => {
                let d = sub(p, *center);
                let n = norm(d);
                if n > 0.0 {
                    scale(d, 1.0 / n)
                } else {
                    [0.0; 3]
                }
            }
            AgainstShape::Mesh(tris) => {
                let mut best = (f64::INFINITY, [0.0; 3]);
                for t in tris {
                    // The bounding sphere gives a lower bound: skip triangles that cannot win.
                    let lower = norm(sub(p, t.center)) - t.radius;
                    if lower * lower.abs() >= best.0 {
                        continue;
                    }
                    let d2 = distance2_to_triangle(p, &t.v);
                    if d2 < best.0 {
                        best = (d2, t.normal);
                    }
                }
                best.1
            }
        }
    }
}

/// Area-weighted centroid of a mesh surface (m, mesh frame).
fn surface_centroid(m: &handsim_mesh::TriangleMesh) -> V3 {
    let mut sum = [0.0; 3];
    let mut area = 0.0;
    for (t, tri) in m.triangles.iter().enumerate() {
        let a = m.face_area(t);
        let c = tri.iter().fold([0.0; 3], |s, &i| add(s, m.vertices[i]));
        sum = add(sum, scale(c, a / 3.0));
        area += a;
    }
    if area > 0.0 {
        scale(sum, 1.0 / area)
    } else {
        [0.0; 3]
    }
}

/// The mesh's triangles in the body frame (`x_bg`: mesh frame in the body).
fn triangles(m: &handsim_mesh::TriangleMesh, x_bg: &Transform) -> Vec<Triangle> {
    m.triangles
        .iter()
        .enumerate()
        .filter_map(|(t, tri)| {
            let v = tri.map(|i| apply(x_bg, m.vertices[i]));
            let n = rotate(x_bg, m.face_cross(t));
            let len = norm(n);
            (len > 0.0).then(|| {
                let center = scale(add(add(v[0], v[1]), v[2]), 1.0 / 3.0);
                let radius = v.iter().map(|&x| norm(sub(x, center))).fold(0.0, f64::max);
                Triangle {
                    v,
                    normal: scale(n, 1.0 / len),
                    center,
                    radius,
                }
            })
        })
        .collect()
}

/// Squared distance from `p` to triangle `v` (closest point by Voronoi regions, Ericson 2005
/// §5.1.5).
fn distance2_to_triangle(p: V3, v: &[V3; 3]) -> f64 {
    let [a, b, c] = *v;
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    let closest = if d1 <= 0.0 && d2 <= 0.0 {
        a
    } else {
        let bp = sub(p, b);
        let (d3, d4) = (dot(ab, bp), dot(ac, bp));
        let cp = sub(p, c);
        let (d5, d6) = (dot(ab, cp), dot(ac, cp));
        let vc = d1 * d4 - d3 * d2;
        let vb = d5 * d2 - d1 * d6;
        let va = d3 * d6 - d5 * d4;
        if d3 >= 0.0 && d4 <= d3 {
            b
        } else if d6 >= 0.0 && d5 <= d6 {
            c
        } else if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            add(a, scale(ab, d1 / (d1 - d3)))
        } else if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            add(a, scale(ac, d2 / (d2 - d6)))
        } else if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
            add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))))
        } else {
            let denom = 1.0 / (va + vb + vc);
            add(a, add(scale(ab, vb * denom), scale(ac, vc * denom)))
        }
    };
    let d = sub(p, closest);
    dot(d, d)
}

#[cfg(test)]
mod tests {
    use super::distance2_to_triangle;

    #[test]
    fn distance_to_a_triangle_by_region() {
        let t = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        assert!((distance2_to_triangle([0.2, 0.2, 0.5], &t) - 0.25).abs() < 1e-15);
        assert!((distance2_to_triangle([-1.0, -1.0, 0.0], &t) - 2.0).abs() < 1e-15);
        assert!((distance2_to_triangle([0.5, -2.0, 0.0], &t) - 4.0).abs() < 1e-15);
        assert!((distance2_to_triangle([1.0, 1.0, 0.0], &t) - 0.5).abs() < 1e-15);
    }
}
