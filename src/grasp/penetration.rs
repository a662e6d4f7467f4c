//! [`penetration_depth`]: how deep two contact surfaces overlap at given poses — the deepest
//! probe point of either surface inside the other (mesh vertices and face centroids; a
//! sphere's centre less its radius). Positive is penetration, negative the clearance.

use super::contact_surface::{apply_inverse, ContactSurface, SurfaceShape};
use crate::simbody::Transform;

/// Probe points farther than this from a mesh's bounding box are not measured exactly: they
/// report the (smaller) distance to the box, so clearances above it are lower bounds (m).
pub const EXACT_CLEARANCE: f64 = 0.005;

/// Deepest point of `src` inside `dst` (m, negative: clearance), surfaces at X_G,src and
/// X_G,dst.
fn deepest_into(
    src: &ContactSurface,
    x_src: &Transform,
    dst: &ContactSurface,
    x_dst: &Transform,
) -> f64 {
    let into_dst = |p: [f64; 3]| apply_inverse(x_dst, ContactSurface::to_ground(x_src, p));
    match &src.shape {
        SurfaceShape::Sphere(r) => r - dst.signed_distance(into_dst([0.0; 3])),
        SurfaceShape::HalfSpace => f64::NEG_INFINITY,
        SurfaceShape::Mesh(_) => {
            let far = EXACT_CLEARANCE * EXACT_CLEARANCE;
            src.samples.iter().fold(f64::NEG_INFINITY, |deepest, &p| {
                let q = into_dst(p);
                let box_d2 = dst.box_distance_squared(q);
                let depth = if box_d2 > far {
                    -box_d2.sqrt()
                } else {
                    -dst.signed_distance(q)
                };
                deepest.max(depth)
            })
        }
    }
}

/// Penetration depth of surfaces `a` and `b` at poses X_GA, X_GB (m): the deepest point of
/// either inside the other; negative is the clearance between them (exact up to
/// [`EXACT_CLEARANCE`], a lower bound beyond). Two half-spaces give −∞. The probe points are
/// mesh vertices and face centroids, so a mesh's depth is sampled at its triangles' size.
pub fn penetration_depth(
    a: &ContactSurface,
    x_a: &Transform,
    b: &ContactSurface,
    x_b: &Transform,
) -> f64 {
    deepest_into(a, x_a, b, x_b).max(deepest_into(b, x_b, a, x_a))
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use handsim_mesh::{Axis, Cuboid, Cylinder, Icosphere};

    use super::super::mesh_signed_distance::MeshSignedDistance;
    use super::*;

    fn mesh_surface(mesh: &handsim_mesh::TriangleMesh) -> ContactSurface {
        let sd = MeshSignedDistance::new(mesh);
        let mut samples = sd.vertices().to_vec();
        samples.extend(sd.face_centroids());
        ContactSurface {
            name: "m".into(),
            geometry: 0,
            body: None,
            in_body: Transform::IDENTITY,
            shape: SurfaceShape::Mesh(Arc::new(sd)),
            samples,
        }
    }

    fn at(p: [f64; 3]) -> Transform {
        Transform::from_translation(p)
    }

    #[test]
    fn sphere_mesh_on_a_plate_mesh_at_known_heights() {
        // A 10 mm sphere (1 mm edges) above a 100 x 100 x 10 mm plate whose top is z = 0.
        let sphere = mesh_surface(&Icosphere { radius: 0.01 }.mesh(0.001).unwrap());
        let plate = mesh_surface(
            &Cuboid {
                size: [0.1, 0.1, 0.01],
            }
            .mesh(0.005)
            .unwrap(),
        );
        let plate_at = at([0.0, 0.0, -0.005]);
        for h in [0.003, 0.001, 0.0, -0.0005, -0.002] {
            // Sphere centre at r + h: the gap is h (penetration −h).
            let d = penetration_depth(&sphere, &at([0.0, 0.0, 0.01 + h]), &plate, &plate_at);
            // The sphere mesh's lowest probe is within the chord sag of 1 mm edges (0.02 mm)
            // of the exact sphere.
            assert!((d + h).abs() < 3e-5, "h = {h}: depth {d}");
        }
    }

    #[test]
    fn sphere_mesh_beside_a_cylinder_mesh_and_analytic_sphere_agree() {
        let cyl = mesh_surface(
            &Cylinder {
                radius: 0.02,
                length: 0.1,
                axis: Axis::Z,
            }
            .mesh(0.001)
            .unwrap(),
        );
        let ball_mesh = mesh_surface(&Icosphere { radius: 0.005 }.mesh(0.0005).unwrap());
        let ball = ContactSurface {
            shape: SurfaceShape::Sphere(0.005),
            samples: Vec::new(),
            ..ball_mesh.clone()
        };
        for gap in [0.002, 0.0005, -0.0005, -0.001] {
            let x = at([0.02 + 0.005 + gap, 0.0, 0.01]);
            let analytic = penetration_depth(&ball, &x, &cyl, &Transform::IDENTITY);
            let meshed = penetration_depth(&ball_mesh, &x, &cyl, &Transform::IDENTITY);
            // Cylinder chords (1 mm edges on 20 mm radius): sag 6 µm; sphere 0.5 mm edges: 6 µm.
            assert!(
                (analytic + gap).abs() < 1e-5,
                "gap {gap}: analytic {analytic}"
            );
            assert!((meshed + gap).abs() < 1.5e-5, "gap {gap}: meshed {meshed}");
        }
    }

    #[test]
    fn half_space_and_sphere_are_exact() {
        let plane = ContactSurface {
            name: "ground".into(),
            geometry: 0,
            body: None,
            in_body: Transform::IDENTITY,
            shape: SurfaceShape::HalfSpace,
            samples: Vec::new(),
        };
        let ball = ContactSurface {
            shape: SurfaceShape::Sphere(0.01),
            ..plane.clone()
        };
        // Half-space occupies x > 0; a ball centred at x = −0.008 dips 2 mm in.
        let d = penetration_depth(&ball, &at([-0.008, 0.3, 0.0]), &plane, &Transform::IDENTITY);
        assert!((d - 0.002).abs() < 1e-15, "{d}");
        assert_eq!(
            penetration_depth(&plane, &Transform::IDENTITY, &plane, &Transform::IDENTITY),
            f64::NEG_INFINITY
        );
    }
}
