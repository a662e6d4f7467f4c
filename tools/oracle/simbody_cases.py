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

A second model exercises constraints: ground -Pin(q1)-> c1 -Pin(q2)-> c2 -Slider(q3, locked)-> c3,
a CoordinateCouplerConstraint q2 = 0.5·(0.8·q1 + 0.05), an object c4 on a FreeJoint (its
coordinates free to satisfy constraints) welded to a frame on c2, and a PathActuator whose
straight-line path runs ground → c1 → c2 → c3 (zero control, so it applies no force). From a
posture off the constraint manifold it records the q after `Model::assemble`, the path length
and `computeMomentArm` for q1, q2, q3 (OpenSim's MomentArmSolver: coupling vector by projectU,
unit tension, Jᵀ), and after realizing Acceleration under gravity u̇ and the weld's
`getRecordValues` (reaction loads in the ancestor frame, force then moment, per body).

Output: tests/reference/simbody/opensim_cases.json and opensim_constraints.json (sorted keys,
floats by repr).
Run:    ${HANDSIM_PYTHON:-python3} tools/oracle/simbody_cases.py   (about 2 s)
"""
import json
import os
import random
import tempfile

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "simbody", "opensim_cases.json")
OUT_CONSTRAINTS = os.path.join(REPO, "tests", "reference", "simbody", "opensim_constraints.json")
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
                "coordinate_values": [coords.get(n).getValue(state) for n in names],
                "coordinate_speeds": [coords.get(n).getSpeedValue(state) for n in names],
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


# ---- constraint model ----------------------------------------------------------------------
C_BODIES = [
    ("c1", 1.1, [0.15, 0.02, 0.0], [0.002, 0.01, 0.011, 0.0, 0.0, 0.0]),
    ("c2", 0.6, [0.1, -0.01, 0.01], [0.001, 0.004, 0.005, 0.0001, 0.0, 0.0]),
    ("c3", 0.2, [0.02, 0.0, 0.0], [0.0002, 0.0003, 0.0003, 0.0, 0.0, 0.0]),
    ("c4", 0.1, [0.0, 0.01, 0.0], [0.0001, 0.0001, 0.0001, 0.0, 0.0, 0.0]),
]
# name, type, parent, child, parent frame, child frame, coordinates (name, default, locked, free)
C_JOINTS = [
    ("k1", "PinJoint", "ground", "c1", ([0.0, 0.5, 0.0], [0.0, 0.0, 0.2]),
     ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]), [("q1", 0.0, False, False)]),
    ("k2", "PinJoint", "c1", "c2", ([0.3, 0.0, 0.0], [0.1, 0.0, 0.0]),
     ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]), [("q2", 0.0, False, False)]),
    ("k3", "SliderJoint", "c2", "c3", ([0.2, 0.0, 0.0], [0.0, 0.0, 0.3]),
     ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]), [("q3", 0.02, True, False)]),
    ("k4", "FreeJoint", "ground", "c4", ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
     ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
     [("q%d" % i, 0.0, False, True) for i in range(4, 10)]),
]
C_COUPLER = {"independent": "q1", "dependent": "q2", "slope": 0.8, "intercept": 0.05,
             "scale": 0.5}
# Weld: frame on c2 (translation, orientation), frame on c4
C_WELD = {"body1": "c2", "frame1": ([0.25, 0.03, -0.01], [0.1, -0.2, 0.3]),
          "body2": "c4", "frame2": ([0.01, 0.0, 0.02], [0.0, 0.0, 0.0])}
C_PATH = [("ground", [0.05, 0.6, 0.01]), ("c1", [0.2, 0.03, 0.0]), ("c2", [0.15, 0.02, 0.01]),
          ("c3", [0.01, 0.02, 0.0])]
C_START_Q = {"q1": 0.7, "q2": -0.1}  # q3 is locked at its default


def frame_xml(name, parent_path, f):
    return ('<PhysicalOffsetFrame name="%s"><socket_parent>%s</socket_parent>'
            '<translation>%s</translation><orientation>%s</orientation></PhysicalOffsetFrame>'
            % (name, parent_path, vec(f[0]), vec(f[1])))


def body_path(name):
    return "/ground" if name == "ground" else "/bodyset/" + name


def constraint_model_xml():
    bodies = "".join(
        '<Body name="%s"><mass>%r</mass><mass_center>%s</mass_center><inertia>%s</inertia></Body>'
        % (n, m, vec(c), vec(i)) for n, m, c, i in C_BODIES)
    joints = []
    for name, typ, parent, child, pf, cf, coords in C_JOINTS:
        cxml = "".join(
            '<Coordinate name="%s"><default_value>%r</default_value><range>-10 10</range>'
            '<locked>%s</locked><is_free_to_satisfy_constraints>%s'
            '</is_free_to_satisfy_constraints></Coordinate>'
            % (c, d, str(lk).lower(), str(fr).lower()) for c, d, lk, fr in coords)
        frames = (frame_xml(parent + "_offset", body_path(parent), pf)
                  + frame_xml(child + "_offset", body_path(child), cf))
        joints.append(
            '<%s name="%s"><socket_parent_frame>%s_offset</socket_parent_frame>'
            '<socket_child_frame>%s_offset</socket_child_frame><coordinates>%s</coordinates>'
            '<frames>%s</frames></%s>' % (typ, name, parent, child, cxml, frames, typ))
    cc = C_COUPLER
    coupler = (
        '<CoordinateCouplerConstraint name="coupler"><isEnforced>true</isEnforced>'
        '<coupled_coordinates_function><LinearFunction><coefficients>%s</coefficients>'
        '</LinearFunction></coupled_coordinates_function>'
        '<independent_coordinate_names>%s</independent_coordinate_names>'
        '<dependent_coordinate_name>%s</dependent_coordinate_name>'
        '<scale_factor>%r</scale_factor></CoordinateCouplerConstraint>'
        % (vec([cc["slope"], cc["intercept"]]), cc["independent"], cc["dependent"], cc["scale"]))
    w = C_WELD
    weld = ('<WeldConstraint name="weld"><isEnforced>true</isEnforced>'
            '<socket_frame1>w1</socket_frame1><socket_frame2>w2</socket_frame2>'
            '<frames>%s%s</frames></WeldConstraint>'
            % (frame_xml("w1", body_path(w["body1"]), w["frame1"]),
               frame_xml("w2", body_path(w["body2"]), w["frame2"])))
    points = "".join(
        '<PathPoint name="p%d"><socket_parent_frame>%s</socket_parent_frame>'
        '<location>%s</location></PathPoint>' % (i, body_path(b), vec(p))
        for i, (b, p) in enumerate(C_PATH))
    actuator = ('<PathActuator name="act"><optimal_force>1</optimal_force>'
                '<GeometryPath name="path"><PathPointSet><objects>%s</objects></PathPointSet>'
                '</GeometryPath></PathActuator>' % points)
    return ('<?xml version="1.0" encoding="UTF-8" ?><OpenSimDocument Version="40600">'
            '<Model name="simbody_constraints"><gravity>%s</gravity>'
            '<BodySet name="bodyset"><objects>%s</objects></BodySet>'
            '<JointSet name="jointset"><objects>%s</objects></JointSet>'
            '<ConstraintSet name="constraintset"><objects>%s%s</objects></ConstraintSet>'
            '<ForceSet name="forceset"><objects>%s</objects></ForceSet>'
            '</Model></OpenSimDocument>'
            % (vec(GRAVITY), bodies, "".join(joints), coupler, weld, actuator))


def constraint_case():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "simbody_constraints.osim")
        with open(path, "w") as f:
            f.write(constraint_model_xml())
        model = osim.Model(path)
        state = model.initSystem()
        coords = model.getCoordinateSet()
        names = [coords.get(i).getName() for i in range(coords.getSize())]
        bodies = [model.getBodySet().get(n) for n, *_ in C_BODIES]
        for n, v in C_START_Q.items():
            coords.get(n).setValue(state, v, False)
        q_start = [state.getQ().get(i) for i in range(state.getNQ())]
        model.assemble(state)
        model.realizeVelocity(state)
        q_assembled = [state.getQ().get(i) for i in range(state.getNQ())]
        gp = osim.PathActuator.safeDownCast(model.getForceSet().get("act")).getGeometryPath()
        length = gp.getLength(state)
        moment_arms = {n: gp.computeMomentArm(state, coords.get(n)) for n in ["q1", "q2", "q3"]}
        transforms = []
        for b in bodies:
            X = b.getTransformInGround(state)
            R = X.R().toMat33()
            transforms.append([R.get(i, j) for i in range(3) for j in range(3)]
                              + [X.p().get(i) for i in range(3)])
        model.realizeAcceleration(state)
        udot = [state.getUDot().get(i) for i in range(state.getNU())]
        weld = model.getConstraintSet().get("weld")
        la = weld.getRecordLabels()
        labels = [la.get(i) for i in range(la.getSize())]
        values = weld.getRecordValues(state)
        reactions = {labels[i]: values.get(i) for i in range(values.size())}
        return {
            "opensim_version": osim.__version__,
            "model": {
                "gravity": GRAVITY,
                "bodies": [{"name": n, "mass": m, "mass_center": c, "inertia": i}
                           for n, m, c, i in C_BODIES],
                "joints": [{"name": j[0], "type": j[1], "parent": j[2], "child": j[3],
                            "parent_translation": j[4][0], "parent_orientation": j[4][1],
                            "child_translation": j[5][0], "child_orientation": j[5][1],
                            "coordinates": [{"name": c[0], "default_value": c[1],
                                             "locked": c[2], "free_to_satisfy": c[3]}
                                            for c in j[6]]} for j in C_JOINTS],
                "coupler": C_COUPLER,
                "weld": {"body1": C_WELD["body1"], "translation1": C_WELD["frame1"][0],
                         "orientation1": C_WELD["frame1"][1], "body2": C_WELD["body2"],
                         "translation2": C_WELD["frame2"][0],
                         "orientation2": C_WELD["frame2"][1]},
                "path": [{"body": b, "location": p} for b, p in C_PATH],
                "start_q": C_START_Q,
                "mobilized_body_index": [b.getMobilizedBodyIndex() for b in bodies],
                "coordinate_names": names,
            },
            "q_start": q_start,
            "q_assembled": q_assembled,
            "transforms": transforms,
            "path_length": length,
            "moment_arms": moment_arms,
            "udot": udot,
            "weld_reactions": reactions,
        }


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(data, f, sort_keys=True, indent=1)
        f.write("\n")
    print("wrote", os.path.relpath(path, REPO))


if __name__ == "__main__":
    main()
    write(OUT_CONSTRAINTS, constraint_case())
    # OpenSim's Python objects sometimes crash while the interpreter tears down; the output is
    # complete and flushed at this point.
    os._exit(0)
