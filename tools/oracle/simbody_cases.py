#!/usr/bin/env python3
"""OpenSim 4.6 oracle for the Simbody bridge (src/simbody): kinematics and Jacobian-transpose
of a small model that uses every mobilizer the bridge supports.

The model (written here as an .osim document, loaded with opensim.Model) is a chain
ground -CustomJoint-> b1 -PinJoint-> b2 -BallJoint-> b3 -SliderJoint-> b4 -UniversalJoint-> b5
plus ground -FreeJoint-> b6. Joint frames are PhysicalOffsetFrames with nonzero translation and
orientation (body-fixed XYZ angles). The CustomJoint has two coordinates and non-orthogonal,
unnormalized axes with Linear, Polynomial and Constant functions (a coordinate drives both a
rotation and a translation).

For each of a few postures (q, u fixed by a seeded generator) it records, after realizing to
Velocity: every body's transform in ground (rotation matrix row-major, origin), its spatial
velocity in ground (angular, then linear velocity of the body origin), the generalized forces
Jᵀ·F of a fixed set of spatial body forces (torque, force in ground, at the body origin), and
the mass matrix (checks mass properties and the COM-to-origin inertia shift).

The JSON also holds the model description (masses, frames, axes, functions) so the Rust test
builds the same system from one source of truth.

Output: tests/reference/simbody/opensim_cases.json (sorted keys, floats by repr).
Run:    ${HANDSIM_PYTHON:-python3} tools/oracle/simbody_cases.py   (about 1 s)
"""
import json
import os
import random
import tempfile

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "simbody", "opensim_cases.json")
SEED = 20261213

GRAVITY = [0.0, -9.80665, 0.0]
BODIES = [
    # name, mass, mass_center, inertia about COM (Ixx Iyy Izz Ixy Ixz Iyz)
    ("b1", 1.3, [0.1, 0.2, 0.05], [0.011, 0.021, 0.031, 0.001, 0.002, 0.003]),
    ("b2", 0.7, [-0.05, 0.12, 0.02], [0.004, 0.005, 0.006, -0.0005, 0.0001, 0.0002]),
    ("b3", 0.5, [0.0, -0.1, 0.03], [0.003, 0.002, 0.0025, 0.0, 0.0003, -0.0001]),
    ("b4", 0.9, [0.02, 0.0, -0.04], [0.006, 0.007, 0.004, 0.0002, 0.0, 0.0004]),
    ("b5", 0.3, [0.01, 0.03, 0.0], [0.001, 0.0012, 0.0009, 0.0, 0.0, 0.0]),
    ("b6", 2.0, [0.0, 0.05, -0.02], [0.02, 0.03, 0.025, 0.001, -0.002, 0.0015]),
]
# name, type, parent, child, parent frame (translation, XYZ orientation), child frame, coords
JOINTS = [
    ("j1", "CustomJoint", "ground", "b1", ([0.1, 0.2, 0.3], [0.3, -0.2, 0.5]),
     ([0.02, -0.1, 0.05], [0.1, 0.2, -0.3]), ["q1", "q2"]),
    ("j2", "PinJoint", "b1", "b2", ([0.0, 0.3, 0.01], [0.0, 0.4, 0.1]),
     ([0.01, -0.2, 0.0], [-0.2, 0.0, 0.3]), ["q3"]),
    ("j3", "BallJoint", "b2", "b3", ([0.05, 0.25, -0.02], [0.2, 0.1, 0.0]),
     ([0.0, -0.15, 0.01], [0.0, -0.3, 0.2]), ["q4", "q5", "q6"]),
    ("j4", "SliderJoint", "b3", "b4", ([0.0, -0.2, 0.05], [0.5, 0.0, 0.2]),
     ([0.03, 0.0, 0.0], [0.0, 0.1, -0.1]), ["q7"]),
    ("j5", "UniversalJoint", "b4", "b5", ([0.1, 0.0, 0.0], [-0.1, 0.3, 0.0]),
     ([0.0, 0.05, 0.02], [0.2, 0.0, 0.1]), ["q8", "q9"]),
    ("j6", "FreeJoint", "ground", "b6", ([0.5, 1.0, -0.3], [0.1, 0.2, 0.3]),
     ([0.01, 0.02, 0.03], [-0.3, 0.1, 0.0]), ["q10", "q11", "q12", "q13", "q14", "q15"]),
]
# CustomJoint j1: (axis name, coordinates, axis, function)
CUSTOM_AXES = [
    ("rotation1", ["q1"], [1.0, 0.2, 0.1], {"type": "linear", "slope": 1.0, "intercept": 0.0}),
    ("rotation2", ["q2"], [0.3, 2.0, 0.0], {"type": "linear", "slope": 0.7, "intercept": 0.1}),
    ("rotation3", ["q1"], [0.0, 0.2, 1.5],
     {"type": "polynomial", "coefficients": [0.5, -0.2, 0.1]}),
    ("translation1", ["q2"], [1.0, 0.0, 0.0], {"type": "linear", "slope": 0.01, "intercept": 0.0}),
    ("translation2", ["q1"], [0.2, 1.0, 0.1],
     {"type": "polynomial", "coefficients": [0.02, 0.0]}),
    ("translation3", [], [0.0, 0.3, 1.0], {"type": "constant", "value": 0.03}),
]
# Fixed spatial forces per body for J^T (torque, force; ground frame, at body origin).
BODY_FORCES = [
    [0.1, -0.2, 0.3, 1.0, 2.0, -0.5],
    [0.0, 0.05, -0.1, -0.3, 0.4, 0.2],
    [0.2, 0.0, 0.0, 0.0, -1.0, 0.3],
    [-0.1, 0.1, 0.05, 0.5, 0.0, 0.0],
    [0.0, 0.0, 0.2, 0.1, 0.1, 0.1],
    [0.3, -0.1, 0.0, -2.0, 1.0, 0.5],
]


def vec(v):
    return " ".join(repr(float(x)) for x in v)


def function_xml(f):
    if f["type"] == "linear":
        return ('<LinearFunction name="function"><coefficients>%s</coefficients></LinearFunction>'
                % vec([f["slope"], f["intercept"]]))
    if f["type"] == "polynomial":
        return ('<PolynomialFunction name="function"><coefficients>%s</coefficients>'
                '</PolynomialFunction>' % vec(f["coefficients"]))
    return '<Constant name="function"><value>%r</value></Constant>' % f["value"]


def model_xml():
    bodies = "".join(
        '<Body name="%s"><mass>%r</mass><mass_center>%s</mass_center><inertia>%s</inertia></Body>'
        % (n, m, vec(c), vec(i)) for n, m, c, i in BODIES)
    joints = []
    for name, typ, parent, child, pf, cf, coords in JOINTS:
        ppath = "/ground" if parent == "ground" else "/bodyset/" + parent
        frames = (
            '<PhysicalOffsetFrame name="%s_offset"><socket_parent>%s</socket_parent>'
            '<translation>%s</translation><orientation>%s</orientation></PhysicalOffsetFrame>'
            % (parent, ppath, vec(pf[0]), vec(pf[1]))
            + '<PhysicalOffsetFrame name="%s_offset"><socket_parent>/bodyset/%s</socket_parent>'
            '<translation>%s</translation><orientation>%s</orientation></PhysicalOffsetFrame>'
            % (child, child, vec(cf[0]), vec(cf[1])))
        cxml = "".join('<Coordinate name="%s"><range>-10 10</range></Coordinate>' % c
                       for c in coords)
        extra = ""
        if typ == "CustomJoint":
            extra = "<SpatialTransform>%s</SpatialTransform>" % "".join(
                '<TransformAxis name="%s"><coordinates>%s</coordinates><axis>%s</axis>%s'
                '</TransformAxis>' % (an, " ".join(ac), vec(ax), function_xml(f))
                for an, ac, ax, f in CUSTOM_AXES)
        joints.append(
            '<%s name="%s"><socket_parent_frame>%s_offset</socket_parent_frame>'
            '<socket_child_frame>%s_offset</socket_child_frame><coordinates>%s</coordinates>'
            '<frames>%s</frames>%s</%s>' % (typ, name, parent, child, cxml, frames, extra, typ))
    return ('<?xml version="1.0" encoding="UTF-8" ?><OpenSimDocument Version="40600">'
            '<Model name="simbody_cases"><gravity>%s</gravity>'
            '<BodySet name="bodyset"><objects>%s</objects></BodySet>'
            '<JointSet name="jointset"><objects>%s</objects></JointSet>'
            '</Model></OpenSimDocument>' % (vec(GRAVITY), bodies, "".join(joints)))


def main():
    rng = random.Random(SEED)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "simbody_cases.osim")
        with open(path, "w") as f:
            f.write(model_xml())
        model = osim.Model(path)
        state = model.initSystem()
        matter = model.getMatterSubsystem()
        coords = model.getCoordinateSet()
        names = [coords.get(i).getName() for i in range(coords.getSize())]
        bodies = [model.getBodySet().get(n) for n, *_ in BODIES]
        postures = [[0.0] * len(names)]
        for _ in range(4):
            postures.append([rng.uniform(-1.2, 1.2) for _ in names])
        cases = []
        for q in postures:
            u = [rng.uniform(-1.0, 1.0) for _ in names]
            for i, n in enumerate(names):
                coords.get(n).setValue(state, q[i], False)
                coords.get(n).setSpeedValue(state, u[i])
            model.realizeVelocity(state)
            transforms, velocities = [], []
            for b in bodies:
                X = b.getTransformInGround(state)
                R = X.R().toMat33()
                transforms.append([R.get(i, j) for i in range(3) for j in range(3)]
                                  + [X.p().get(i) for i in range(3)])
                V = b.getVelocityInGround(state)
                velocities.append([V.get(0).get(i) for i in range(3)]
                                  + [V.get(1).get(i) for i in range(3)])
            F = osim.VectorOfSpatialVec(len(bodies) + 1,
                                        osim.SpatialVec(osim.Vec3(0), osim.Vec3(0)))
            for k, b in enumerate(bodies):
                f = BODY_FORCES[k]
                F.set(b.getMobilizedBodyIndex(),
                      osim.SpatialVec(osim.Vec3(*f[:3]), osim.Vec3(*f[3:])))
            g = osim.Vector()
            matter.multiplyBySystemJacobianTranspose(state, F, g)
            M = osim.Matrix()
            matter.calcM(state, M)
            nu = state.getNU()
            cases.append({
                "q_state": [state.getQ().get(i) for i in range(state.getNQ())],
                "u_state": [state.getU().get(i) for i in range(nu)],
                "transforms": transforms,
                "velocities": velocities,
                "jacobian_transpose": [g.get(i) for i in range(g.size())],
                "mass_matrix": [[M.get(i, j) for j in range(nu)] for i in range(nu)],
            })
        out = {
            "opensim_version": osim.__version__,
            "description": __doc__.strip().splitlines()[0],
            "model": {
                "gravity": GRAVITY,
                "bodies": [{"name": n, "mass": m, "mass_center": c, "inertia": i}
                           for n, m, c, i in BODIES],
                "joints": [{"name": j[0], "type": j[1], "parent": j[2], "child": j[3],
                            "parent_translation": j[4][0], "parent_orientation": j[4][1],
                            "child_translation": j[5][0], "child_orientation": j[5][1],
                            "coordinates": j[6]} for j in JOINTS],
                "custom_axes": [{"name": a[0], "coordinates": a[1], "axis": a[2],
                                 "function": a[3]} for a in CUSTOM_AXES],
                "body_forces": BODY_FORCES,
                "mobilized_body_index": [b.getMobilizedBodyIndex() for b in bodies],
                "coordinate_names": names,
            },
            "cases": cases,
        }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(out, f, sort_keys=True, indent=1)
        f.write("\n")
    print("wrote", os.path.relpath(OUT, REPO), "(%d cases)" % len(cases))


if __name__ == "__main__":
    main()
    # OpenSim's Python objects sometimes crash while the interpreter tears down; the output is
    # complete and flushed at this point.
    os._exit(0)
