//! [`ContactSurface`]: one contact geometry of a model prepared for penetration queries — its
//! shape in its own frame (a mesh with its signed-distance tree, a sphere, a half-space), the
//! body it is fixed to and its pose in that body, and the points that probe other surfaces.

use std::sync::Arc;

use handsim_osim::{ContactShape, FrameRef, Model as OsimModel};

use super::mesh_signed_distance::MeshSignedDistance;
use crate::model::frames::{apply, compose, in_base};
use crate::simbody::{body_xyz_rotation, Transform};
use crate::{Model, State};

/// The shape of a surface in its own frame.
#[derive(Clone, Debug)]
pub enum SurfaceShape {
    /// A closed triangle mesh (`ContactMesh`).
    Mesh(Arc<MeshSignedDistance>),
    /// A sphere of this radius (m) about the origin (`ContactSphere`).
    Sphere(f64),
    /// The half-space x > 0 (`ContactHalfSpace`: outward normal −x).
    HalfSpace,
}

/// A contact geometry of a model, ready for [`super::penetration_depth`].
#[derive(Clone, Debug)]
pub struct ContactSurface {
    /// The geometry's name.
    pub name: String,
    /// Index into `handsim_osim::Model::contact_geometry`.
    pub geometry: usize,
    /// The Simbody body it is fixed to (`None`: ground).
    pub body: Option<usize>,
    /// X_BS: the surface frame in its body (offset frames, `location` and `orientation`).
    pub in_body: Transform,
    /// The shape in the surface frame.
    pub shape: SurfaceShape,
    /// Mesh vertices and face centroids (surface frame, m): the points that probe another
    /// surface. Empty for the analytic shapes.
    pub samples: Vec<[f64; 3]>,
}

/// x_B = X_AB⁻¹ · x_A.
pub(crate) fn apply_inverse(x: &Transform, p: [f64; 3]) -> [f64; 3] {
    let r = &x.rotation;
    let d = [
        p[0] - x.translation[0],
        p[1] - x.translation[1],
        p[2] - x.translation[2],
    ];
    [
        r[0][0] * d[0] + r[1][0] * d[1] + r[2][0] * d[2],
        r[0][1] * d[0] + r[1][1] * d[1] + r[2][1] * d[2],
        r[0][2] * d[0] + r[1][2] * d[1] + r[2][2] * d[2],
    ]
}

impl ContactSurface {
    /// Prepares geometry `geometry` of `osim` (whose simulator model is `model`): reads and
    /// checks its mesh file as OpenSim's `ContactMesh` would.
    pub fn from_model(
        osim: &OsimModel,
        model: &Model,
        geometry: usize,
    ) -> Result<ContactSurface, String> {
        let g = osim
            .contact_geometry
            .get(geometry)
            .ok_or_else(|| format!("no contact geometry #{geometry}"))?;
        let (base, x_bf) = in_base(osim, g.frame);
        let body = match base {
            FrameRef::Body(b) => Some(
                model
                    .body_of_osim(b)
                    .ok_or_else(|| format!("contact geometry {:?}: body not built", g.name))?,
            ),
            _ => None,
        };
        let x_fs = Transform {
            rotation: body_xyz_rotation(g.orientation),
            translation: g.location,
        };
        let (shape, samples) = match &g.shape {
            ContactShape::Sphere { radius } => (SurfaceShape::Sphere(*radius), Vec::new()),
            ContactShape::HalfSpace => (SurfaceShape::HalfSpace, Vec::new()),
            ContactShape::Mesh { resolved, .. } => {
                let mesh = handsim_mesh::load_contact_mesh(resolved)
                    .map_err(|e| format!("contact geometry {:?}: {e}", g.name))?;
                let sd = MeshSignedDistance::new(&mesh);
                let mut samples = sd.vertices().to_vec();
                samples.extend(sd.face_centroids());
                (SurfaceShape::Mesh(Arc::new(sd)), samples)
            }
        };
        Ok(ContactSurface {
            name: g.name.clone(),
            geometry,
            body,
            in_body: compose(&x_bf, &x_fs),
            shape,
            samples,
        })
    }

    /// X_GS at the state's last realized posture.
    pub fn pose(&self, state: &State) -> Transform {
        match self.body {
            Some(b) => compose(&state.body_transform(b), &self.in_body),
            None => self.in_body,
        }
    }

    /// Signed distance (m, negative inside) from `p`, given in the surface frame.
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        match &self.shape {
            SurfaceShape::Mesh(m) => m.signed_distance(p),
            SurfaceShape::Sphere(r) => (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - r,
            SurfaceShape::HalfSpace => -p[0],
        }
    }

    /// Squared distance from `p` (surface frame) to a box around the surface, 0 inside it or
    /// for the analytic shapes: a cheap lower bound on the distance.
    pub(crate) fn box_distance_squared(&self, p: [f64; 3]) -> f64 {
        match &self.shape {
            SurfaceShape::Mesh(m) => m.box_distance_squared(p),
            _ => 0.0,
        }
    }

    /// Maps a point of this surface's frame to ground, given X_GS.
    pub(crate) fn to_ground(x_gs: &Transform, p: [f64; 3]) -> [f64; 3] {
        apply(x_gs, p)
    }
}
