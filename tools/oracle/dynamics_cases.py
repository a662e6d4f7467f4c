#!/usr/bin/env python3
"""OpenSim 4.6 oracle for forward dynamics through the Simbody bridge (src/simbody/force.rs,
integrator.rs): Manager trajectories of a small double pendulum driven by forces that handsim
computes in Rust.

The model: ground -PinJoint(q1)-> b1 -PinJoint(q2)-> b2 under gravity, joint frames with
nonzero translations and one tilted frame (so b2 swings out of plane), plus
  * a SpringGeneralizedForce on q2: tau = -k (q2 - rest) - c q2dot (a mobility force), and
  * a PrescribedForce on b2: a constant force (ground frame) at a fixed point of b2 (a body
    force: torque (R p) x F about the body origin).
From a fixed initial state (coordinate values and speeds set directly, no assembly needed) each
run calls Manager.initialize and Manager.integrate(1.0) and records every row of the states
table (one per accepted internal step, plus the initial and final states): time, q, u.

Runs (method, accuracy; all other integrator settings at Simbody's defaults, i.e. constraint
tolerance = accuracy/10, no min/max step, no step limit):
  rkm_1e-5   RungeKuttaMerson 1e-5 (ForwardTool's tolerance)
  rkm_1e-3   RungeKuttaMerson, Manager default accuracy (1e-3, not set explicitly)
  rkf_1e-5   RungeKuttaFeldberg 1e-5
  see2_1e-4  SemiExplicitEuler2 1e-4 (a 1st/2nd-order method: ~500 steps)
  rkm_1e-5_activation  RungeKuttaMerson 1e-5 with an ActivationCoordinateActuator on q1
             (excitation from a PrescribedController): its activation is a Z state, recorded
             as "z" (the Rust side makes it a bridge auxiliary state)

The JSON also holds the model description, so the Rust test builds the same system and
implements the same two forces itself.

Output: tests/reference/dynamics/opensim_double_pendulum.json (sorted keys, floats by repr).
Run:    ${HANDSIM_PYTHON:-python3} tools/oracle/dynamics_cases.py   (about 2 s)
"""
import json
import os
import tempfile

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "dynamics", "opensim_double_pendulum.json")

GRAVITY = [0.0, -9.80665, 0.0]
BODIES = [
    # name, mass, mass_center, inertia about COM (Ixx Iyy Izz Ixy Ixz Iyz)
    ("b1", 1.2, [0.0, -0.25, 0.01], [0.012, 0.004, 0.011, 0.0005, 0.0, 0.0002]),
    ("b2", 0.8, [0.02, -0.2, 0.0], [0.008, 0.002, 0.007, 0.0, 0.0003, 0.0]),
]
# name, parent, child, parent frame (translation, XYZ orientation), child frame, coordinate
JOINTS = [
    ("j1", "ground", "b1", ([0.0, 1.0, 0.0], [0.0, 0.0, 0.0]),
     ([0.0, 0.05, 0.0], [0.0, 0.0, 0.0]), "q1"),
    ("j2", "b1", "b2", ([0.0, -0.5, 0.02], [0.3, 0.0, 0.0]),
     ([0.0, 0.04, 0.0], [0.0, 0.0, 0.1]), "q2"),
]
SPRING = {"coordinate": "q2", "stiffness": 5.0, "rest_length": 0.1, "viscosity": 0.3}
PRESCRIBED = {"body": "b2", "force": [1.5, 0.5, -0.8], "point": [0.05, -0.3, 0.02]}
INITIAL = {"q1": (0.8, 0.5), "q2": (-0.4, 0.0)}  # value (rad), speed (rad/s)
FINAL_TIME = 1.0
LOG = None
# An ActivationCoordinateActuator on q1 driven by a PrescribedController with a constant
# excitation: one auxiliary (Z) state a, da/dt = (e - a)/tau, generalized force a * optimal_force.
ACTUATOR = {"coordinate": "q1", "optimal_force": 2.0, "activation_time_constant": 0.05,
            "default_activation": 0.2, "excitation": 0.7}
# name, method, accuracy, with the actuator
RUNS = [
    ("rkm_1e-5", "RungeKuttaMerson", 1e-5, False),
    ("rkm_1e-3", "RungeKuttaMerson", None, False),
    ("rkf_1e-5", "RungeKuttaFeldberg", 1e-5, False),
    ("see2_1e-4", "SemiExplicitEuler2", 1e-4, False),
    ("rkm_1e-5_activation", "RungeKuttaMerson", 1e-5, True),
]


def vec(v):
    return " ".join(repr(float(x)) for x in v)


def model_xml():
    bodies = "".join(
        '<Body name="%s"><mass>%r</mass><mass_center>%s</mass_center><inertia>%s</inertia></Body>'
        % (n, m, vec(c), vec(i)) for n, m, c, i in BODIES)
    joints = []
    for name, parent, child, pf, cf, coord in JOINTS:
        ppath = "/ground" if parent == "ground" else "/bodyset/" + parent
        frames = (
            '<PhysicalOffsetFrame name="%s_offset"><socket_parent>%s</socket_parent>'
            '<translation>%s</translation><orientation>%s</orientation></PhysicalOffsetFrame>'
            % (parent, ppath, vec(pf[0]), vec(pf[1]))
            + '<PhysicalOffsetFrame name="%s_offset"><socket_parent>/bodyset/%s</socket_parent>'
            '<translation>%s</translation><orientation>%s</orientation></PhysicalOffsetFrame>'
            % (child, child, vec(cf[0]), vec(cf[1])))
        joints.append(
            '<PinJoint name="%s"><socket_parent_frame>%s_offset</socket_parent_frame>'
            '<socket_child_frame>%s_offset</socket_child_frame>'
            '<coordinates><Coordinate name="%s"><range>-10 10</range></Coordinate></coordinates>'
            '<frames>%s</frames></PinJoint>' % (name, parent, child, coord, frames))
    return ('<?xml version="1.0" encoding="UTF-8" ?><OpenSimDocument Version="40600">'
            '<Model name="dynamics_cases"><gravity>%s</gravity>'
            '<BodySet name="bodyset"><objects>%s</objects></BodySet>'
            '<JointSet name="jointset"><objects>%s</objects></JointSet>'
            '</Model></OpenSimDocument>' % (vec(GRAVITY), bodies, "".join(joints)))


def build(path, actuated):
    model = osim.Model(path)
    spring = osim.SpringGeneralizedForce(SPRING["coordinate"])
    spring.setName("spring")
    spring.setStiffness(SPRING["stiffness"])
    spring.setRestLength(SPRING["rest_length"])
    spring.setViscosity(SPRING["viscosity"])
    model.addForce(spring)
    pf = osim.PrescribedForce("pushed", model.getBodySet().get(PRESCRIBED["body"]))
    pf.setForceIsInGlobalFrame(True)
    pf.setPointIsInGlobalFrame(False)
    f, p = PRESCRIBED["force"], PRESCRIBED["point"]
    pf.setForceFunctions(osim.Constant(f[0]), osim.Constant(f[1]), osim.Constant(f[2]))
    pf.setPointFunctions(osim.Constant(p[0]), osim.Constant(p[1]), osim.Constant(p[2]))
    model.addForce(pf)
    if actuated:
        act = osim.ActivationCoordinateActuator()
        act.setName("act")
        act.set_coordinate(ACTUATOR["coordinate"])
        act.setOptimalForce(ACTUATOR["optimal_force"])
        act.set_activation_time_constant(ACTUATOR["activation_time_constant"])
        act.set_default_activation(ACTUATOR["default_activation"])
        model.addForce(act)
        controller = osim.PrescribedController()
        controller.setName("controller")
        controller.addActuator(act)
        controller.prescribeControlForActuator("act", osim.Constant(ACTUATOR["excitation"]))
        model.addController(controller)
    model.finalizeConnections()
    return model


def run(model, method, accuracy, actuated):
    state = model.initSystem()
    coords = model.getCoordinateSet()
    for name, (value, speed) in INITIAL.items():
        coords.get(name).setValue(state, value, False)
        coords.get(name).setSpeedValue(state, speed)
    state.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorMethod(getattr(osim.Manager, "IntegratorMethod_" + method))
    if accuracy is not None:
        manager.setIntegratorAccuracy(accuracy)
    manager.initialize(state)
    final = manager.integrate(FINAL_TIME)
    table = manager.getStatesTable()
    labels = list(table.getColumnLabels())
    times = list(table.getIndependentColumn())
    cols = {lab: table.getDependentColumn(lab).to_numpy().tolist() for lab in labels}
    names = [j[5] for j in JOINTS]
    q = [[cols["/jointset/%s/%s/value" % (j[0], j[5])][r] for j in JOINTS]
         for r in range(len(times))]
    u = [[cols["/jointset/%s/%s/speed" % (j[0], j[5])][r] for j in JOINTS]
         for r in range(len(times))]
    z = [[cols["/forceset/act/activation"][r]] if actuated else [] for r in range(len(times))]
    assert labels and len(labels) == 2 * len(names) + (1 if actuated else 0), labels
    assert times[-1] == FINAL_TIME, times[-1]
    # Manager::integrate logs its integrator's counters (the Python binding of getIntegrator
    # returns an unusable handle); read them from the log sink.
    stats = {}
    with open(LOG) as fh:
        for line in fh.read().split("Starting integration")[-1].splitlines():
            if "number of steps taken / attempted:" in line:
                taken, attempted = line.split(":")[-1].split("/")
                stats["steps_taken"], stats["steps_attempted"] = int(taken), int(attempted)
            elif "number of realizations:" in line:
                stats["realizations"] = int(line.split(":")[-1])
    assert len(stats) == 3, stats
    return {
        **stats,
        "method": method,
        "accuracy": accuracy,
        "rows": len(times),
        "time": times,
        "q": q,
        "u": u,
        "z": z,
        "actuated": actuated,
        "final_q": [final.getQ().get(i) for i in range(final.getNQ())],
    }


def main():
    global LOG
    with tempfile.TemporaryDirectory() as tmp:
        LOG = os.path.join(tmp, "opensim.log")
        osim.Logger.addFileSink(LOG)
        path = os.path.join(tmp, "dynamics_cases.osim")
        with open(path, "w") as fh:
            fh.write(model_xml())
        runs = {}
        for name, method, accuracy, actuated in RUNS:
            runs[name] = run(build(path, actuated), method, accuracy, actuated)
    out = {
        "opensim_version": osim.__version__,
        "description": __doc__.strip().splitlines()[0],
        "final_time": FINAL_TIME,
        "model": {
            "gravity": GRAVITY,
            "bodies": [{"name": n, "mass": m, "mass_center": c, "inertia": i}
                       for n, m, c, i in BODIES],
            "joints": [{"name": j[0], "parent": j[1], "child": j[2],
                        "parent_translation": j[3][0], "parent_orientation": j[3][1],
                        "child_translation": j[4][0], "child_orientation": j[4][1],
                        "coordinate": j[5]} for j in JOINTS],
            "spring": SPRING,
            "prescribed_force": PRESCRIBED,
            "actuator": ACTUATOR,
            "initial": {k: {"value": v[0], "speed": v[1]} for k, v in INITIAL.items()},
        },
        "runs": runs,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as fh:
        json.dump(out, fh, indent=1, sort_keys=True)
        fh.write("\n")
    for name, r in runs.items():
        print("%s: %d rows, %d steps taken of %d attempted"
              % (name, r["rows"], r["steps_taken"], r["steps_attempted"]))


if __name__ == "__main__":
    main()
