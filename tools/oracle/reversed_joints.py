#!/usr/bin/env python3
"""OpenSim 4.6 oracle for joints the multibody graph reverses, and for the graph's body order
(src/model/build.rs, src/model/multibody_graph.rs).

Two small models are built with OpenSim's API and printed as .osim documents (our own models):

* `chain_reversed`: a 3-body chain declared from the hand towards ground, every joint with its
  parent/child swapped, so OpenSim's MultibodyGraphMaker must reverse all three (in Simbody:
  `Direction::Reverse`, frames swapped). Bodies and joints are listed hand first:
      hand  --CustomJoint(parent=hand,  child=mid)-->     mid
      mid   --SliderJoint(parent=mid,   child=base)-->    base
      base  --PinJoint   (parent=base,  child=forearm)--> forearm
      ground --WeldJoint (forward)--> forearm
  The CustomJoint has a rotation driven by one coordinate through a LinearFunction, a rotation
  driven by a second coordinate and a translation driven by the first through a SimmSpline. All
  joint frames are PhysicalOffsetFrames with non-zero translation and orientation. A
  Millard2012EquilibriumMuscles run from `hand` to `base` and to `forearm` (2 path points
  each, across two and three reversed joints).
* `ground_child`: the same chain without `forearm`: the PinJoint's child is ground itself
  (OpenSim accepts this and reverses the joint; one muscle, hand → base).
* `branch_order`: a branched tree whose bodies are listed in non-tree order and whose joints
  mix forward and reversed declarations (pins the body/mobilizer order):
      bodies listed: d, c, b, a
      j_c: b -> c (Pin, forward)        j_d: d -> a (Pin, reversed: a is the inboard body)
      j_a: ground -> a (Slider)         j_b: a -> b (CustomJoint, 1 rotation + 1 translation)
  and a Millard2012EquilibriumMuscle from c to d (across j_c, j_b, j_d) and a 3-point
  PathActuator from a to d (across the reversed j_d only).

For each model at several postures (coordinate values and speeds from a seeded generator,
`setValue(..., False)`, realize Velocity) it records every body's transform in ground (rotation
row-major, origin), its velocity in ground (angular, then linear velocity of the body origin),
and for each muscle and PathActuator (`paths`) its length and `computeMomentArm` about every
coordinate. Per model it also
records each body's Simbody mobilized-body index (`getMobilizedBodyIndex`), each coordinate's
(mobilized body, q index within the mobilizer), the coordinates in multibody-tree order (what
`getCoordinatesInMultibodyTreeOrder` returns: sorted by that pair; the vector itself is not
wrapped by SWIG) and which joints are reversed
(`Joint::isReversed` is not exposed; inferred as "the joint's child is the inboard body").

Output: tests/reference/reversed/<name>.osim and <name>.json (sorted keys, floats by repr).
Run:    ${HANDSIM_PYTHON:-python3} tools/oracle/reversed_joints.py   (about 1 s)
"""
import json
import os
import random

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT_DIR = os.path.join(REPO, "tests", "reference", "reversed")
SEED = 20261213
N_POSTURES = 5


def v3(x):
    return osim.Vec3(x[0], x[1], x[2])


def add_body(model, name, mass, com, inertia):
    b = osim.Body(name, mass, v3(com), osim.Inertia(*inertia))
    model.addBody(b)
    return b


def offset(name, frame, t, r):
    return name, frame, v3(t), v3(r)


def make_pin(name, parent, pt, pr, child, ct, cr, coord):
    j = osim.PinJoint(name, parent, v3(pt), v3(pr), child, v3(ct), v3(cr))
    j.upd_coordinates(0).setName(coord)
    return j


def make_slider(name, parent, pt, pr, child, ct, cr, coord):
    j = osim.SliderJoint(name, parent, v3(pt), v3(pr), child, v3(ct), v3(cr))
    j.upd_coordinates(0).setName(coord)
    return j


def make_custom(name, parent, pt, pr, child, ct, cr, coords, axes):
    """axes: list of (slot 0..5, axis, coordinate names, function)."""
    st = osim.SpatialTransform()
    for slot, axis, cnames, fn in axes:
        ta = st.updTransformAxis(slot)
        names = osim.ArrayStr()
        for c in cnames:
            names.append(c)
        ta.setCoordinateNames(names)
        ta.setAxis(v3(axis))
        ta.set_function(fn)
    # CustomJoint creates its coordinates from the transform axes' names, in first-use order.
    j = osim.CustomJoint(name, parent, v3(pt), v3(pr), child, v3(ct), v3(cr), st)
    j.finalizeFromProperties()
    got = [j.get_coordinates(k).getName() for k in range(j.numCoordinates())]
    assert got == coords, (got, coords)
    return j


def spline(xs, ys):
    s = osim.SimmSpline()
    for x, y in zip(xs, ys):
        s.addPoint(x, y)
    return s


def add_muscle(model, name, a_body, a_loc, b_body, b_loc):
    m = osim.Millard2012EquilibriumMuscle(name, 100.0, 0.05, 0.1, 0.0)
    m.addNewPathPoint(name + "-P1", a_body, v3(a_loc))
    m.addNewPathPoint(name + "-P2", b_body, v3(b_loc))
    model.addForce(m)


def chain(name, ground_is_child):
    """The reversed chain; `ground_is_child`: the last pin's child is ground itself, else a
    welded `forearm` body (ground -WeldJoint-> forearm, forward) takes that place."""
    model = osim.Model()
    model.setName(name)
    model.setGravity(osim.Vec3(0, -9.80665, 0))
    ground = model.getGround()
    hand = add_body(model, "hand", 0.4, [0.01, 0.03, 0.0], [0.001, 0.0012, 0.0009, 0.0, 0.0, 0.0])
    mid = add_body(model, "mid", 0.9, [0.02, 0.0, -0.04],
                   [0.006, 0.007, 0.004, 0.0002, 0.0, 0.0004])
    base = add_body(model, "base", 1.3, [0.1, 0.2, 0.05],
                    [0.011, 0.021, 0.031, 0.001, 0.002, 0.003])
    root = ground
    if not ground_is_child:
        root = add_body(model, "forearm", 1.7, [0.0, -0.1, 0.02],
                        [0.012, 0.01, 0.011, 0.0, 0.001, 0.0])
    jc = make_custom(
        "j_hand", hand, [0.02, -0.15, 0.01], [0.2, -0.1, 0.4], mid, [0.05, 0.2, -0.02],
        [-0.3, 0.25, 0.1], ["c_flex", "c_dev"],
        [
            (0, [0.0, 0.0, 1.0], ["c_flex"], osim.LinearFunction(0.8, 0.05)),
            (1, [1.0, 0.2, 0.0], ["c_dev"], osim.LinearFunction(1.0, 0.0)),
            # unused third rotation axis: independent of the first two (OpenSim checks)
            (2, [-0.2, 1.0, 0.0], [], osim.Constant(0.0)),
            (4, [0.0, 1.0, 0.2], ["c_flex"],
             spline([-1.5, -0.5, 0.0, 0.7, 1.5], [-0.02, -0.004, 0.0, 0.01, 0.03])),
        ])
    js = make_slider("j_mid", mid, [0.0, 0.3, 0.01], [0.0, 0.4, 0.1], base,
                     [0.03, -0.05, 0.02], [0.1, 0.0, -0.2], "s_mid")
    jp = make_pin("j_base", base, [0.1, 0.05, -0.2], [0.3, -0.2, 0.5], root,
                  [0.02, -0.1, 0.05], [0.1, 0.2, -0.3], "p_base")
    for j in (jc, js, jp):
        model.addJoint(j)
    if not ground_is_child:
        model.addJoint(osim.WeldJoint("j_forearm", ground, v3([0.0, 0.8, 0.1]),
                                      v3([0.0, 0.2, 0.0]), root, v3([0.0, 0.1, 0.0]),
                                      v3([0.1, 0.0, 0.0])))
        add_muscle(model, "m_hand_forearm", hand, [0.01, -0.2, 0.02], root, [0.03, -0.2, 0.01])
    add_muscle(model, "m_hand_base", hand, [0.01, -0.2, 0.02], base, [0.05, 0.1, -0.03])
    ranges = {"c_flex": (-1.2, 1.2), "c_dev": (-0.5, 0.5), "s_mid": (-0.05, 0.05),
              "p_base": (-1.5, 1.5)}
    return model, ranges


def chain_reversed():
    return chain("chain_reversed", False)


def ground_child():
    return chain("ground_child", True)


def branch_order():
    model = osim.Model()
    model.setName("branch_order")
    model.setGravity(osim.Vec3(0, -9.80665, 0))
    ground = model.getGround()
    d = add_body(model, "d", 0.3, [0.0, -0.05, 0.01], [0.001, 0.001, 0.001, 0.0, 0.0, 0.0])
    c = add_body(model, "c", 0.5, [0.0, -0.1, 0.03], [0.003, 0.002, 0.0025, 0.0, 0.0003, -0.0001])
    b = add_body(model, "b", 0.7, [-0.05, 0.12, 0.02],
                 [0.004, 0.005, 0.006, -0.0005, 0.0001, 0.0002])
    a = add_body(model, "a", 2.0, [0.0, 0.05, -0.02], [0.02, 0.03, 0.025, 0.001, -0.002, 0.0015])
    joints = [
        make_pin("j_c", b, [0.0, -0.2, 0.01], [0.1, 0.0, 0.3], c, [0.01, 0.1, 0.0],
                 [0.0, -0.2, 0.0], "q_c"),
        make_pin("j_d", d, [0.02, 0.1, -0.01], [0.0, 0.3, -0.1], a, [-0.1, -0.05, 0.04],
                 [0.2, 0.1, 0.0], "q_d"),
        make_slider("j_a", ground, [0.0, 1.0, 0.0], [0.0, 0.0, 0.3], a, [0.0, 0.0, 0.0],
                    [0.1, -0.1, 0.0], "q_a"),
        make_custom("j_b", a, [0.05, -0.1, 0.02], [0.1, 0.2, -0.3], b, [0.0, 0.15, -0.01],
                    [-0.2, 0.0, 0.1], ["q_b"],
                    [
                        (0, [0.3, 0.0, 1.0], ["q_b"], osim.LinearFunction(1.0, 0.0)),
                        (4, [0.0, 1.0, 0.0], ["q_b"], osim.LinearFunction(0.02, -0.01)),
                    ]),
    ]
    for j in joints:
        model.addJoint(j)
    add_muscle(model, "m_c_d", c, [0.02, -0.15, 0.0], d, [0.0, 0.08, 0.02])
    # A PathActuator across the reversed j_d only (a -> d), 3 points (one on a).
    pa = osim.PathActuator()
    pa.setName("pa_a_d")
    pa.set_optimal_force(10.0)
    pa.addNewPathPoint("pa-P1", a, v3([0.04, 0.02, -0.03]))
    pa.addNewPathPoint("pa-P2", a, v3([-0.08, -0.02, 0.05]))
    pa.addNewPathPoint("pa-P3", d, v3([0.03, -0.06, 0.01]))
    model.addForce(pa)
    ranges = {"q_a": (-0.1, 0.1), "q_b": (-1.0, 1.0), "q_c": (-1.5, 1.5), "q_d": (-1.5, 1.5)}
    return model, ranges


def transform_rows(x):
    r, p = x.R(), x.p()
    return [r.get(i, k) for i in range(3) for k in range(3)] + [p.get(i) for i in range(3)]


def record(model, ranges, rng):
    name = model.getName()
    os.makedirs(OUT_DIR, exist_ok=True)
    osim_path = os.path.join(OUT_DIR, name + ".osim")
    model.finalizeConnections()
    model.printToXML(osim_path)
    # Reload the printed document so the recorded numbers are those of the committed file.
    model = osim.Model(osim_path)
    state = model.initSystem()
    bodies = [model.getBodySet().get(i) for i in range(model.getBodySet().getSize())]
    coords = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
    # getCoordinatesInMultibodyTreeOrder returns a vector SWIG does not wrap; it orders the
    # coordinates by (mobilized-body index, mobilizer q index), which are exposed.
    tree_names = [c.getName() for c in
                  sorted(coords, key=lambda c: (int(c.getBodyIndex()), c.getMobilizerQIndex()))]
    mobilizer_q = {c.getName(): [int(c.getBodyIndex()), c.getMobilizerQIndex()] for c in coords}
    muscles = [model.getMuscles().get(i) for i in range(model.getMuscles().getSize())]
    actuators = []
    for i in range(model.getForceSet().getSize()):
        f = model.getForceSet().get(i)
        if f.getConcreteClassName() == "PathActuator":
            actuators.append(osim.PathActuator.safeDownCast(f))
    mobod = {b.getName(): int(b.getMobilizedBodyIndex()) for b in bodies}
    # A joint is reversed when its child body is mobilized before (inboard of) its parent.
    reversed_joints = {}
    for i in range(model.getJointSet().getSize()):
        j = model.getJointSet().get(i)
        pb = j.getParentFrame().findBaseFrame().getName()
        cb = j.getChildFrame().findBaseFrame().getName()
        pi = 0 if pb == "ground" else mobod[pb]
        ci = 0 if cb == "ground" else mobod[cb]
        reversed_joints[j.getName()] = ci < pi
    postures = []
    for k in range(N_POSTURES):
        values, speeds = {}, {}
        for c in coords:
            lo, hi = ranges[c.getName()]
            values[c.getName()] = 0.0 if k == 0 else rng.uniform(lo, hi)
            speeds[c.getName()] = rng.uniform(-2.0, 2.0)
        for c in coords:
            c.setValue(state, values[c.getName()], False)
            c.setSpeedValue(state, speeds[c.getName()])
        model.realizeVelocity(state)
        bod = {}
        for b in bodies:
            v = b.getVelocityInGround(state)
            bod[b.getName()] = {
                "transform": transform_rows(b.getTransformInGround(state)),
                "velocity": [v.get(0).get(i) for i in range(3)] + [v.get(1).get(i) for i in range(3)],
            }
        paths = {}
        for m in muscles:
            paths[m.getName()] = {
                "length": m.getGeometryPath().getLength(state),
                "moment_arms": {c.getName(): m.computeMomentArm(state, c) for c in coords},
            }
        for a in actuators:
            paths[a.getName()] = {
                "length": a.getLength(state),
                "moment_arms": {c.getName(): a.computeMomentArm(state, c) for c in coords},
            }
        postures.append({"values": values, "speeds": speeds, "bodies": bod, "paths": paths})
    out = {
        "model": name,
        "osim": os.path.relpath(osim_path, REPO),
        "mobilized_body_index": mobod,
        "coordinates_in_multibody_tree_order": tree_names,
        "coordinate_mobilizer": mobilizer_q,
        "joint_reversed": reversed_joints,
        "postures": postures,
    }
    with open(os.path.join(OUT_DIR, name + ".json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")


def main():
    rng = random.Random(SEED)
    for make in (chain_reversed, ground_child, branch_order):
        model, ranges = make()
        record(model, ranges, rng)
    print("wrote", OUT_DIR)


if __name__ == "__main__":
    main()
