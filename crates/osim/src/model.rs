//! The typed OpenSim model: pure data, every reference resolved into an index.
//!
//! All quantities are SI (metres, kilograms, seconds, newtons) and angles are radians, exactly as
//! they are stored in a 4.x `.osim` file; doubles are kept bit-for-bit as parsed. Tables are
//! `Vec`s in document order; cross references are indices into those tables (see [`FrameRef`]).

use std::path::PathBuf;

use serde::Serialize;

pub use crate::constraint::*;
pub use crate::contact::*;
pub use crate::controller::*;
pub use crate::force::*;
pub use crate::frame_ref::*;
pub use crate::joint::*;
pub use crate::muscle::*;
pub use crate::path::*;
pub use crate::wrap::*;

/// A whole OpenSim model (the `<Model>` element and everything in it).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Model {
    /// `name` attribute of `<Model>`.
    pub name: String,
    /// `Version` attribute of `<OpenSimDocument>` as found in the file (10500 if there was no
    /// `OpenSimDocument` root). Files older than 40000 were upgraded before typing.
    pub document_version: u32,
    /// `credits` (informational; whitespace condensed as OpenSim reads it; absent ⇒ OpenSim's
    /// default author list).
    pub credits: String,
    /// `publications` (informational; whitespace condensed; absent ⇒ OpenSim's placeholder).
    pub publications: String,
    /// `length_units` (informational, default `meters`).
    pub length_units: String,
    /// `force_units` (informational, default `N`).
    pub force_units: String,
    /// Gravitational acceleration expressed in ground, m/s² (default `[0, -9.80665, 0]`).
    pub gravity: Vec3,
    /// `assembly_accuracy` (default 1e-9).
    pub assembly_accuracy: f64,
    /// The ground frame.
    pub ground: Ground,
    /// Bodies of the `BodySet`, in document order.
    pub bodies: Vec<Body>,
    /// Every `PhysicalOffsetFrame` of the model, in this order: those under ground, under each
    /// body, in the model's `components`, in the `ComponentSet`, then those owned by joints,
    /// constraints and forces (each group in document order).
    pub offset_frames: Vec<OffsetFrame>,
    /// Joints of the `JointSet`, in document order.
    pub joints: Vec<Joint>,
    /// Every coordinate, grouped by joint in joint order; within a joint in mobilizer order.
    pub coordinates: Vec<Coordinate>,
    /// Every wrap object (on ground and on bodies), in document order.
    pub wrap_objects: Vec<WrapObject>,
    /// Constraints of the `ConstraintSet`, in document order.
    pub constraints: Vec<Constraint>,
    /// Forces of the `ForceSet` (muscles, passive forces, actuators, contact), in document order.
    pub forces: Vec<Force>,
    /// Markers of the `MarkerSet`.
    pub markers: Vec<Marker>,
    /// Contact geometry of the `ContactGeometrySet`.
    pub contact_geometry: Vec<ContactGeometry>,
    /// Controllers of the `ControllerSet`.
    pub controllers: Vec<Controller>,
    /// The folder the model was read from (relative files such as contact meshes resolve here);
    /// `None` for models read from a string without a folder.
    pub folder: Option<PathBuf>,
}

/// The ground frame and what is attached to it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ground {
    /// Its name (normally `ground`).
    pub name: String,
    /// Display mesh file names attached to ground (display only).
    pub meshes: Vec<String>,
    /// Indices into [`Model::wrap_objects`] of the wrap objects fixed to ground.
    pub wrap_objects: Vec<usize>,
}

/// A rigid body (`<Body>`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Body {
    /// Unique name within the `BodySet`.
    pub name: String,
    /// Mass, kg (required).
    pub mass: f64,
    /// Mass centre in the body frame, m.
    pub mass_center: Vec3,
    /// Inertia about the mass centre in body axes, kg·m²: `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`.
    pub inertia: [f64; 6],
    /// Display mesh file names (`attached_geometry/Mesh/mesh_file`), display only.
    pub meshes: Vec<String>,
    /// Indices into [`Model::wrap_objects`] of the wrap objects fixed to this body.
    pub wrap_objects: Vec<usize>,
}

/// A `PhysicalOffsetFrame`: a frame fixed to its parent frame by a constant transform.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OffsetFrame {
    /// Its name (unique among its siblings).
    pub name: String,
    /// Its absolute component path, e.g. `/jointset/elbow/humerus_offset`.
    pub path: String,
    /// The frame it is fixed to (`socket_parent`).
    pub parent: FrameRef,
    /// Origin of this frame in the parent frame, m.
    pub translation: Vec3,
    /// Orientation relative to the parent: body-fixed X-Y-Z rotation angles, rad.
    pub orientation: Vec3,
}

/// A `Marker`: a point fixed in a frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Marker {
    /// Its name.
    pub name: String,
    /// The frame it is fixed in (`socket_parent_frame`).
    pub frame: FrameRef,
    /// Location in that frame, m.
    pub location: Vec3,
    /// `fixed` flag (used by marker placement only).
    pub fixed: bool,
}

impl Model {
    /// The name of a frame (`ground`, a body name or an offset-frame name).
    pub fn frame_name(&self, frame: FrameRef) -> &str {
        match frame {
            FrameRef::Ground => &self.ground.name,
            FrameRef::Body(i) => self.bodies.get(i).map_or("", |b| &b.name),
            FrameRef::Offset(i) => self.offset_frames.get(i).map_or("", |f| &f.name),
        }
    }

    /// The absolute component path of a frame (`/ground`, `/bodyset/<b>`, or the offset frame's
    /// path).
    pub fn frame_path(&self, frame: FrameRef) -> String {
        match frame {
            FrameRef::Ground => "/ground".to_string(),
            FrameRef::Body(i) => format!("/bodyset/{}", self.frame_name(FrameRef::Body(i))),
            FrameRef::Offset(i) => self
                .offset_frames
                .get(i)
                .map_or(String::new(), |f| f.path.clone()),
        }
    }

    /// The base frame of `frame` (Ground or a Body), found by following offset-frame parents.
    /// The reader rejects cycles, so this terminates; a malformed hand-built model yields Ground
    /// after as many steps as there are offset frames.
    pub fn base_frame(&self, frame: FrameRef) -> FrameRef {
        let mut f = frame;
        for _ in 0..=self.offset_frames.len() {
            match f {
                FrameRef::Offset(i) => match self.offset_frames.get(i) {
                    Some(o) => f = o.parent,
                    None => return FrameRef::Ground,
                },
                other => return other,
            }
        }
        FrameRef::Ground
    }

    /// Index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the coordinate named `name` (coordinate names are unique model-wide).
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// The absolute component path of coordinate `i`, `/jointset/<joint>/<coordinate>` (the
    /// prefix of its state variables `…/value` and `…/speed` in OpenSim storage files).
    pub fn coordinate_path(&self, i: usize) -> Option<String> {
        let c = self.coordinates.get(i)?;
        let j = self.joints.get(c.joint)?;
        Some(format!("/jointset/{}/{}", j.name, c.name))
    }

    /// Index of the force named `name`.
    pub fn force_index(&self, name: &str) -> Option<usize> {
        self.forces.iter().position(|f| f.name() == name)
    }

    /// Index of the wrap object named `name` (first found, as OpenSim's `PathWrap` does).
    pub fn wrap_object_index(&self, name: &str) -> Option<usize> {
        self.wrap_objects.iter().position(|w| w.name == name)
    }

    /// The muscles (Millard, Thelen, Schutte and Delp) with their force indices.
    pub fn muscles(&self) -> impl Iterator<Item = (usize, &Force)> {
        self.forces
            .iter()
            .enumerate()
            .filter(|(_, f)| f.is_muscle())
    }
}
