//! The order in which bodies become Simbody mobilized bodies, as OpenSim decides it.
//!
//! OpenSim (`Model::createMultibodyTree` / `extendConnectToModel`) hands Ground, then every body
//! (BodySet order, with its mass), then every joint (JointSet order, between the *base* bodies of
//! its two frames) to Simbody's `MultibodyGraphMaker`, and adds one mobilized body per mobilizer
//! of the resulting graph, in mobilizer order. This module reproduces that ordering rule in its
//! own code:
//!
//! * The tree grows breadth first from Ground, one level at a time. At level `h` every joint is
//!   visited in JointSet order; a joint with exactly one of its bodies in the tree, and that
//!   body at level `h − 1`, becomes the next mobilizer. If the body in the tree is the joint's
//!   child, the mobilizer is **reversed** (its outboard body is the joint's parent).
//! * A massless body reached through a joint with mobilities would end a branch with a
//!   singular mass matrix, so the branch is extended at once towards its heaviest unassigned
//!   neighbour (forward joints preferred, then reverse ones; massless neighbours only if no
//!   massive one exists). A massless free-floating body, a massless body whose only joint has
//!   mobilities, and a branch that still ends in a massless mobile body are errors.
//! * Joints left over connect two bodies already in the tree: they close loops.
//!
//! Where OpenSim would invent structure (a `FreeJoint` for a body no joint reaches, a slave
//! body for a non-weld loop joint) handsim reports an error instead; the caller turns loop
//! joints of type Weld/Ball into constraints as OpenSim does.

/// One body of the graph (index 0 is Ground).
#[derive(Clone, Debug)]
pub(crate) struct GraphBody {
    /// Mass (kg); Ground's is +∞.
    pub mass: f64,
    /// Name for messages.
    pub name: String,
    level: Option<usize>,
    as_parent: Vec<usize>,
    as_child: Vec<usize>,
}

/// One joint: parent and child graph-body indices and its number of mobilities.
#[derive(Clone, Debug)]
pub(crate) struct GraphJoint {
    /// Graph index of the parent frame's base body.
    pub parent: usize,
    /// Graph index of the child frame's base body.
    pub child: usize,
    /// Number of mobilities (0 for a weld).
    pub mobilities: usize,
    /// Name for messages.
    pub name: String,
}

/// A mobilizer of the tree, in Simbody mobilized-body order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct GraphMobilizer {
    /// Joint index.
    pub joint: usize,
    /// Graph index of the inboard body.
    pub inboard: usize,
    /// Graph index of the outboard (mobilized) body.
    pub outboard: usize,
    /// The joint's child is the inboard body.
    pub reversed: bool,
}

/// The tree and the loop-closing joints.
#[derive(Clone, Debug)]
pub(crate) struct Graph {
    /// Mobilizers in Simbody order (mobilized body k + 1 is `mobilizers[k].outboard`).
    pub mobilizers: Vec<GraphMobilizer>,
    /// Joints that are not mobilizers (each closes a loop), in JointSet order.
    pub loop_joints: Vec<usize>,
}

struct Builder<'a> {
    bodies: Vec<GraphBody>,
    joints: &'a [GraphJoint],
    joint_mob: Vec<Option<usize>>,
    mobilizers: Vec<(GraphMobilizer, usize)>,
}

impl Builder<'_> {
    fn in_tree(&self, b: usize) -> bool {
        self.bodies[b].level.is_some()
    }

    fn add(&mut self, j: usize) -> usize {
        let GraphJoint { parent, child, .. } = self.joints[j];
        let (inboard, outboard, reversed) = if self.in_tree(parent) {
            (parent, child, false)
        } else {
            (child, parent, true)
        };
        let level = self.bodies[inboard].level.unwrap_or(0) + 1;
        self.bodies[outboard].level = Some(level);
        let k = self.mobilizers.len();
        self.mobilizers.push((
            GraphMobilizer {
                joint: j,
                inboard,
                outboard,
                reversed,
            },
            level,
        ));
        self.joint_mob[j] = Some(k);
        k
    }

    /// The unassigned joint from `b` to the heaviest body not yet in the tree, looking at joints
    /// where `b` is the parent (`forward`) or the child.
    fn heaviest(&self, b: usize, forward: bool) -> Option<usize> {
        let list = if forward {
            &self.bodies[b].as_parent
        } else {
            &self.bodies[b].as_child
        };
        let mut best = None;
        let mut best_mass = 0.0;
        for &j in list {
            if self.joint_mob[j].is_some() {
                continue;
            }
            let other = if forward {
                self.joints[j].child
            } else {
                self.joints[j].parent
            };
            if self.in_tree(other) {
                continue;
            }
            // Strictly heavier than the best so far (and than 0): massless bodies never win.
            if self.bodies[other].mass > best_mass {
                best = Some(j);
                best_mass = self.bodies[other].mass;
            }
        }
        best
    }

    /// The first unassigned joint from `b` to a body outside the tree (massless allowed).
    fn any_unassigned(&self, b: usize, forward: bool) -> Option<usize> {
        let list = if forward {
            &self.bodies[b].as_parent
        } else {
            &self.bodies[b].as_child
        };
        list.iter().copied().find(|&j| {
            let other = if forward {
                self.joints[j].child
            } else {
                self.joints[j].parent
            };
            self.joint_mob[j].is_none() && !self.in_tree(other)
        })
    }

    /// After a mobile joint reached a massless body: keep extending that branch until it ends
    /// in a body with mass.
    fn extend_massless(&mut self) -> Result<(), String> {
        loop {
            let b = self.mobilizers.last().map(|m| m.0.outboard).unwrap_or(0);
            if let Some(j) = self.heaviest(b, true) {
                self.add(j);
                return Ok(());
            }
            if let Some(j) = self.heaviest(b, false) {
                self.add(j);
                return Ok(());
            }
            if let Some(j) = self.any_unassigned(b, true) {
                self.add(j);
                continue;
            }
            if let Some(j) = self.any_unassigned(b, false) {
                self.add(j);
                continue;
            }
            return Err(format!(
                "body '{}' is massless and ends a branch of the multibody tree behind a joint \
                 with mobilities (singular mass matrix); give it mass or weld it",
                self.bodies[b].name
            ));
        }
    }
}

/// Builds the tree. `bodies[0]` is Ground. Errors name the offending body.
pub(crate) fn build_graph(bodies: Vec<GraphBody>, joints: &[GraphJoint]) -> Result<Graph, String> {
    let mut bodies = bodies;
    for (j, joint) in joints.iter().enumerate() {
        bodies[joint.parent].as_parent.push(j);
        bodies[joint.child].as_child.push(j);
    }
    if let Some(g) = bodies.first_mut() {
        g.level = Some(0);
    }
    for b in bodies.iter().skip(1) {
        let n = b.as_parent.len() + b.as_child.len();
        if b.mass == 0.0 {
            if n == 0 {
                return Err(format!("body '{}' is massless and has no joint", b.name));
            }
            if n == 1 {
                let j = b.as_child.first().or(b.as_parent.first()).copied();
                if let Some(j) = j {
                    if joints[j].mobilities > 0 {
                        return Err(format!(
                            "body '{}' is massless, has only joint '{}' and that joint has \
                             mobilities: the mass matrix is singular (OpenSim 4.6 loads such a \
                             model but its accelerations are NaN); give it mass or weld it",
                            b.name, joints[j].name
                        ));
                    }
                }
            }
        }
        if n == 0 {
            return Err(format!(
                "body '{}' is not connected to anything by a joint (OpenSim would add a \
                 FreeJoint 'free_{}'; handsim requires the joint to be in the model)",
                b.name, b.name
            ));
        }
    }
    let mut g = Builder {
        bodies,
        joints,
        joint_mob: vec![None; joints.len()],
        mobilizers: Vec::new(),
    };
    let mut level = 1;
    loop {
        let mut any = false;
        for (j, joint) in joints.iter().enumerate() {
            if let Some(k) = g.joint_mob[j] {
                if g.mobilizers[k].1 == level {
                    any = true;
                }
                continue;
            }
            let (parent, child) = (joint.parent, joint.child);
            let (pin, cin) = (g.in_tree(parent), g.in_tree(child));
            if pin == cin {
                continue;
            }
            let inner = if pin { parent } else { child };
            if g.bodies[inner].level != Some(level - 1) {
                continue;
            }
            let k = g.add(j);
            any = true;
            let out = g.mobilizers[k].0.outboard;
            if joint.mobilities == 0 || g.bodies[out].mass > 0.0 {
                continue;
            }
            g.extend_massless()?;
        }
        if !any {
            break;
        }
        level += 1;
    }
    if let Some(b) = g.bodies.iter().skip(1).find(|b| b.level.is_none()) {
        return Err(format!(
            "body '{}' has no chain of joints to ground (OpenSim would add a FreeJoint to \
             ground for one body of its group; handsim requires the joint to be in the model)",
            b.name
        ));
    }
    let loop_joints = (0..joints.len())
        .filter(|&j| g.joint_mob[j].is_none())
        .collect();
    Ok(Graph {
        mobilizers: g.mobilizers.into_iter().map(|m| m.0).collect(),
        loop_joints,
    })
}

/// A graph body (helper for the builder).
pub(crate) fn graph_body(name: &str, mass: f64) -> GraphBody {
    GraphBody {
        mass,
        name: name.to_string(),
        level: None,
        as_parent: Vec::new(),
        as_child: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(parent: usize, child: usize, mobilities: usize) -> GraphJoint {
        GraphJoint {
            parent,
            child,
            mobilities,
            name: format!("j{parent}_{child}"),
        }
    }

    #[test]
    fn breadth_first_with_reversal() {
        // ground(0); bodies 1..4. Joints in file order: 2→3, 0→1, 1→2, 4→1 (reversed: 1 is in
        // the tree when 4 is reached).
        let bodies = vec![
            graph_body("ground", f64::INFINITY),
            graph_body("a", 1.0),
            graph_body("b", 1.0),
            graph_body("c", 1.0),
            graph_body("d", 1.0),
        ];
        let joints = [
            joint(2, 3, 1),
            joint(0, 1, 1),
            joint(1, 2, 1),
            joint(4, 1, 1),
        ];
        let g = build_graph(bodies, &joints).unwrap();
        let order: Vec<(usize, bool)> = g
            .mobilizers
            .iter()
            .map(|m| (m.outboard, m.reversed))
            .collect();
        // level 1: a (joint 1); level 2: b (joint 2), d (joint 3, reversed); level 3: c.
        assert_eq!(order, vec![(1, false), (2, false), (4, true), (3, false)]);
        assert!(g.loop_joints.is_empty());
    }

    #[test]
    fn massless_branch_is_extended_at_once() {
        // ground→m (massless, pin) → x (heavy); ground→y. BFS alone would add y before x.
        let bodies = vec![
            graph_body("ground", f64::INFINITY),
            graph_body("m", 0.0),
            graph_body("x", 2.0),
            graph_body("y", 1.0),
        ];
        let joints = [joint(0, 1, 1), joint(0, 3, 1), joint(1, 2, 1)];
        let g = build_graph(bodies, &joints).unwrap();
        let order: Vec<usize> = g.mobilizers.iter().map(|m| m.outboard).collect();
        assert_eq!(order, vec![1, 2, 3]);
    }

    #[test]
    fn loops_and_disconnected_bodies() {
        let bodies = vec![
            graph_body("ground", f64::INFINITY),
            graph_body("a", 1.0),
            graph_body("b", 1.0),
        ];
        // ground→a, a→b, ground→b (weld): the weld reaches b at level 1, so the pin a→b is
        // the joint left over (breadth first, as OpenSim's graph maker).
        let joints = [joint(0, 1, 1), joint(1, 2, 1), joint(0, 2, 0)];
        let g = build_graph(bodies.clone(), &joints).unwrap();
        assert_eq!(g.loop_joints, vec![1]);
        let e = build_graph(bodies, &[joint(0, 1, 1)]).unwrap_err();
        assert!(e.contains("'b'"), "{e}");
    }
}
