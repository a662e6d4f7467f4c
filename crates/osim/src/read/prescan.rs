//! Before typing: find every unsupported component type in the model's sets, so that the
//! unsupported-components error lists all of them even if typing stops at an earlier error.

use super::reader::{set_objects, Reader};
use crate::node::Node;

/// Set tag, the element types it may hold, and how to say so.
const SETS: &[(&str, &[&str])] = &[
    ("BodySet", &["Body"]),
    (
        "JointSet",
        &[
            "CustomJoint",
            "WeldJoint",
            "PinJoint",
            "SliderJoint",
            "UniversalJoint",
            "BallJoint",
            "FreeJoint",
        ],
    ),
    (
        "ConstraintSet",
        &[
            "CoordinateCouplerConstraint",
            "WeldConstraint",
            "PointConstraint",
        ],
    ),
    (
        "ForceSet",
        &[
            "Millard2012EquilibriumMuscle",
            "Thelen2003Muscle",
            "Schutte1993Muscle_Deprecated",
            "Delp1990Muscle_Deprecated",
            "CoordinateLimitForce",
            "FunctionBasedBushingForce",
            "ExpressionBasedCoordinateForce",
            "CoordinateActuator",
            "PointActuator",
            "TorqueActuator",
            "Ligament",
            "PathActuator",
            "HuntCrossleyForce",
            "ElasticFoundationForce",
        ],
    ),
    ("MarkerSet", &["Marker"]),
    (
        "ContactGeometrySet",
        &["ContactSphere", "ContactHalfSpace", "ContactMesh"],
    ),
    ("ControllerSet", &["PrescribedController"]),
    ("ComponentSet", &["PhysicalOffsetFrame"]),
];

const WRAPS: &[&str] = &["WrapCylinder", "WrapSphere", "WrapEllipsoid", "WrapTorus"];
const POINTS: &[&str] = &["PathPoint", "ConditionalPathPoint", "MovingPathPoint"];

impl<'a> Reader<'a> {
    pub(super) fn prescan_unsupported(&mut self, model: &Node<'a>) {
        for (set, allowed) in SETS {
            for obj in set_objects(model, set) {
                if !allowed.contains(&obj.tag()) {
                    self.unsupported(&obj, &allowed.join(", "));
                }
            }
        }
        for p in set_objects(model, "ProbeSet") {
            self.unsupported(&p, "no probes (probes are not supported)");
        }
        let mut frames: Vec<Node<'a>> = model.child("Ground").into_iter().collect();
        frames.extend(set_objects(model, "BodySet"));
        for f in frames {
            let wraps: Vec<Node> =
                f.el.child("WrapObjectSet")
                    .and_then(|s| s.child("objects"))
                    .map(|o| o.children.iter().map(|c| f.sub(c)).collect())
                    .unwrap_or_default();
            for w in wraps {
                if !WRAPS.contains(&w.tag()) {
                    self.unsupported(&w, &WRAPS.join(", "));
                }
            }
        }
        for force in set_objects(model, "ForceSet") {
            let Some(gp) = force.el.child("GeometryPath") else {
                continue;
            };
            let gp = force.sub(gp);
            for (set, allowed) in [("PathPointSet", POINTS), ("PathWrapSet", &["PathWrap"][..])] {
                let items: Vec<Node> = gp
                    .el
                    .child(set)
                    .and_then(|s| s.child("objects"))
                    .map(|o| o.children.iter().map(|c| gp.sub(c)).collect())
                    .unwrap_or_default();
                for it in items {
                    if !allowed.contains(&it.tag()) {
                        self.unsupported(&it, &allowed.join(", "));
                    }
                }
            }
        }
    }
}
