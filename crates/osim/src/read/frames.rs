//! Pass 1: ground, bodies, wrap objects and every `PhysicalOffsetFrame`.

use super::component_path::Comp;
use super::reader::{set_objects, Reader};
use crate::error::ErrorKind;
use crate::model::*;
use crate::node::{Node, Res};

/// An offset frame whose `socket_parent` is resolved after all frames are known.
struct PendingParent<'a> {
    index: usize,
    node: Node<'a>,
}

const WRAP_TYPES: &str = "WrapCylinder, WrapSphere, WrapEllipsoid, WrapTorus";

impl<'a> Reader<'a> {
    pub(super) fn read_frames(&mut self, model: &Node<'a>) -> Res<()> {
        let mut pending = Vec::new();
        // Ground.
        self.register(model, "/ground", Comp::Frame(FrameRef::Ground))?;
        if let Some(g) = model.child("Ground") {
            if !g.name().is_empty() {
                self.m.ground.name = g.name().to_string();
            }
            self.m.ground.meshes = self.meshes(&g);
            self.m.ground.wrap_objects = self.read_wrap_objects(&g, FrameRef::Ground)?;
            self.check_children(&g, &["WrapObjectSet"], "Ground");
            self.collect_offset_frames(&g, "/ground", &mut pending)?;
        }
        // Bodies: register all names first.
        let bodies = set_objects(model, "BodySet");
        for b in &bodies {
            if b.tag() != "Body" {
                self.unsupported(b, "Body (the only body type)");
                continue;
            }
            let name = self.comp_name(b)?;
            let index = self.m.bodies.len();
            self.register(
                b,
                &format!("/bodyset/{name}"),
                Comp::Frame(FrameRef::Body(index)),
            )?;
            let mass_node = b.child("mass").filter(|c| !c.text().is_empty()).ok_or_else(|| {
                b.err(
                    ErrorKind::MissingProperty,
                    format!("Body {name:?} has no <mass>; OpenSim requires one (its default is NaN)"),
                )
            })?;
            let mass = mass_node.as_f64()?;
            if !mass.is_finite() || mass < 0.0 {
                return Err(mass_node.err(
                    ErrorKind::InvalidValue,
                    format!("mass must be a finite number ≥ 0 kg, found {mass}"),
                ));
            }
            let inertia = b.vec_or("inertia", [0.0; 6])?;
            // what OpenSim 4.6 does with it (behaviour 64), said out loud
            let inertia_node = b.child("inertia");
            let at = inertia_node.as_ref().unwrap_or(b);
            if crate::body_inertia::massless_with_inertia(mass, &inertia) {
                self.warn(
                    at,
                    format!(
                        "Body {name:?} is massless but has a nonzero inertia {inertia:?}; \
                         OpenSim 4.6 resets it to zero, and so does handsim"
                    ),
                );
            } else if let Some(problem) = crate::body_inertia::inertia_problem(&inertia) {
                let sphere = crate::body_inertia::sphere_inertia(&inertia);
                self.warn(
                    at,
                    format!(
                        "Body {name:?} has an inertia no rigid body can have: {problem}; the \
                         OpenSim 4.6 release build simulates it as given, but Simbody (with its \
                         checks, as handsim's is) refuses it, so handsim uses OpenSim's own \
                         fallback for that case, a sphere with diagonal {} (|(Ixx, Iyy, Izz)|/√3)",
                        sphere[0]
                    ),
                );
            }
            let body = Body {
                name: name.clone(),
                mass,
                mass_center: b.vec_or("mass_center", [0.0; 3])?,
                inertia,
                meshes: self.meshes(b),
                wrap_objects: Vec::new(),
            };
            self.m.bodies.push(body);
            let wraps = self.read_wrap_objects(b, FrameRef::Body(index))?;
            if let Some(body) = self.m.bodies.get_mut(index) {
                body.wrap_objects = wraps;
            }
            self.check_children(b, &["WrapObjectSet"], "Body");
            self.collect_offset_frames(b, &format!("/bodyset/{name}"), &mut pending)?;
        }
        // Free-standing frames.
        self.collect_offset_frames(model, "", &mut pending)?;
        for c in set_objects(model, "ComponentSet") {
            if c.tag() == "PhysicalOffsetFrame" {
                self.add_offset_frame(&c, "/componentset", &mut pending)?;
            }
        }
        // Frames owned by joints, constraints and forces.
        for (set, set_path) in [
            ("JointSet", "/jointset"),
            ("ConstraintSet", "/constraintset"),
            ("ForceSet", "/forceset"),
        ] {
            for obj in set_objects(model, set) {
                let name = obj.name();
                if name.is_empty() {
                    continue;
                }
                self.collect_offset_frames(&obj, &format!("{set_path}/{name}"), &mut pending)?;
            }
        }
        // Parents.
        for p in pending {
            let own_path = self
                .m
                .offset_frames
                .get(p.index)
                .map(|f| f.path.clone())
                .unwrap_or_default();
            let parent = self.frame_socket(&p.node, &own_path, "socket_parent")?;
            if let Some(f) = self.m.offset_frames.get_mut(p.index) {
                f.parent = parent;
            }
        }
        // Cycles.
        let n = self.m.offset_frames.len();
        for (i, f) in self.m.offset_frames.iter().enumerate() {
            let mut cur = f.parent;
            let mut steps = 0;
            while let FrameRef::Offset(k) = cur {
                steps += 1;
                if k == i || steps > n {
                    return Err(crate::error::OsimError::new(
                        ErrorKind::InvalidValue,
                        self.file,
                        None,
                        f.path.clone(),
                        "offset frames form a cycle through their socket_parent references"
                            .to_string(),
                    ));
                }
                cur = self
                    .m
                    .offset_frames
                    .get(k)
                    .map_or(FrameRef::Ground, |o| o.parent);
            }
        }
        Ok(())
    }

    /// Offset frames in the `frames` and `components` lists of `owner` (whose component path is
    /// `owner_path`; `""` for the model).
    fn collect_offset_frames(
        &mut self,
        owner: &Node<'a>,
        owner_path: &str,
        pending: &mut Vec<PendingParent<'a>>,
    ) -> Res<()> {
        for list in ["frames", "components"] {
            let Some(l) = owner.child(list) else { continue };
            for c in l.children() {
                if c.tag() == "PhysicalOffsetFrame" {
                    self.add_offset_frame(&c, owner_path, pending)?;
                }
            }
        }
        Ok(())
    }

    fn add_offset_frame(
        &mut self,
        node: &Node<'a>,
        owner_path: &str,
        pending: &mut Vec<PendingParent<'a>>,
    ) -> Res<()> {
        let name = self.comp_name(node)?;
        let path = format!("{owner_path}/{name}");
        let index = self.m.offset_frames.len();
        self.register(node, &path, Comp::Frame(FrameRef::Offset(index)))?;
        self.m.offset_frames.push(OffsetFrame {
            name,
            path: path.clone(),
            parent: FrameRef::Ground,
            translation: node.vec_or("translation", [0.0; 3])?,
            orientation: node.vec_or("orientation", [0.0; 3])?,
        });
        let _ = self.meshes(node);
        let _ = self.read_wrap_objects(node, FrameRef::Offset(index))?;
        self.check_children(node, &["WrapObjectSet"], "PhysicalOffsetFrame");
        pending.push(PendingParent {
            index,
            node: node.clone(),
        });
        self.collect_offset_frames(node, &path, pending)
    }

    /// Display mesh file names of a frame (checked for existence: warning only).
    fn meshes(&mut self, frame: &Node<'a>) -> Vec<String> {
        let mut out = Vec::new();
        let Some(ag) = frame.child("attached_geometry") else {
            return out;
        };
        for g in ag.children() {
            if g.tag() == "Mesh" {
                if let Some(f) = g.str_prop("mesh_file") {
                    self.check_display_mesh(&g, f);
                    out.push(f.to_string());
                }
            }
        }
        out
    }

    /// The `WrapObjectSet` of a frame; returns indices into the model's wrap-object table.
    fn read_wrap_objects(&mut self, frame_node: &Node<'a>, frame: FrameRef) -> Res<Vec<usize>> {
        let mut out = Vec::new();
        let Some(list) = frame_node
            .child("WrapObjectSet")
            .and_then(|s| s.child("objects"))
        else {
            return Ok(out);
        };
        for w in list.children() {
            let shape = match w.tag() {
                "WrapCylinder" => WrapShape::Cylinder {
                    radius: w.f64_or("radius", 1.0)?,
                    length: w.f64_or("length", 1.0)?,
                },
                "WrapSphere" => WrapShape::Sphere {
                    radius: w.f64_or("radius", 0.05)?,
                },
                "WrapEllipsoid" => WrapShape::Ellipsoid {
                    dimensions: w.vec_or("dimensions", [0.05; 3])?,
                },
                "WrapTorus" => WrapShape::Torus {
                    inner_radius: w.f64_or("inner_radius", 0.01)?,
                    outer_radius: w.f64_or("outer_radius", 0.05)?,
                },
                _ => {
                    self.unsupported(&w, WRAP_TYPES);
                    self.skipped_wraps.push(w.name().to_string());
                    continue;
                }
            };
            let quadrant = match w.child("quadrant").filter(|q| !q.text().is_empty()) {
                None => Quadrant::All,
                Some(q) => parse_quadrant(q.text()).ok_or_else(|| {
                    q.err(
                        ErrorKind::InvalidValue,
                        format!(
                            "quadrant must be all, x, +x, -x, y, +y, -y, z, +z or -z; found {:?}",
                            q.text()
                        ),
                    )
                })?,
            };
            let wo = WrapObject {
                name: self.comp_name(&w)?,
                frame,
                active: w.bool_or("active", true)?,
                xyz_body_rotation: w.vec_or("xyz_body_rotation", [0.0; 3])?,
                translation: w.vec_or("translation", [0.0; 3])?,
                quadrant,
                shape,
            };
            self.check_children(&w, &[], w.tag());
            out.push(self.m.wrap_objects.len());
            self.m.wrap_objects.push(wo);
        }
        Ok(out)
    }
}

/// OpenSim's quadrant keywords (`all`/`Unassigned`, `x`, `+x`, `-x`, …; case-insensitive).
fn parse_quadrant(s: &str) -> Option<Quadrant> {
    let t = s.trim().to_ascii_lowercase();
    if t == "all" || t == "unassigned" {
        return Some(Quadrant::All);
    }
    let (neg, axis) = match t.as_bytes() {
        [b'-', a] => (true, *a),
        [b'+', a] | [a] => (false, *a),
        _ => return None,
    };
    let i = match axis {
        b'x' => 0,
        b'y' => 1,
        b'z' => 2,
        _ => return None,
    };
    Some(if neg {
        Quadrant::Negative(i)
    } else {
        Quadrant::Positive(i)
    })
}
