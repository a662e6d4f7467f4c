#!/usr/bin/env python3
"""OpenSim 4.6 oracle for Delp1990Muscle_Deprecated (crates/muscle, package handsim-muscle).

Writes tests/reference/muscle_delp/delp1990.json with:

  class_defaults  the properties of a fresh Delp1990Muscle_Deprecated (Object.newInstanceOfType),
                  curves as {type, x, y}.
  models[]        a synthetic slider model written by this script (path length = q; muscles:
                  `defaults` — no curves stated —, `custom` — every property stated, curves in
                  the wrapper form <prop><SimmSpline>…</SimmSpline></prop> —, `named` — curves in
                  the 4.x form <SimmSpline name="prop"> —, `pennated`), each muscle with params
                  (curves as read, with `stated`), equilibrium (computeEquilibrium at activation
                  states: fibre length set, tendon force) and states (activation, fibre length,
                  fibre velocity and excitation set, realized to Acceleration: the outputs of
                  schutte_muscle.py plus the fibre-velocity state and its derivative).

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/delp_muscle.py      (a few seconds)
Output is deterministic: sorted keys, floats by repr.
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import schutte_muscle as sm  # noqa: E402

import opensim as osim  # noqa: E402

REPO = sm.REPO
OUT = os.path.join(REPO, "tests", "reference", "muscle_delp")
f = sm.f

DOUBLES = ["max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
           "pennation_angle_at_optimal", "max_contraction_velocity", "time_scale", "activation1",
           "activation2", "mass"]
CURVES = ["tendon_force_length_curve", "active_force_length_curve", "passive_force_length_curve",
          "force_velocity_curve"]


def muscle_params(mu):
    out = {n: f(osim.PropertyHelper.getValueDouble(mu.getPropertyByName(n))) for n in DOUBLES}
    out.update({n: bool(osim.PropertyHelper.getValueBool(mu.getPropertyByName(n))) for n in sm.BOOLS})
    out.update({n: sm.curve(mu, n) for n in CURVES})
    return out


def record(model, s, mu):
    """What OpenSim 4.6 can report for this class: every getter that needs MuscleLengthInfo
    throws ("Delp1990Muscle_Deprecated::calcActiveForce() NOT IMPLEMENTED"), so only the actuation
    (the tendon force), the states and their derivatives."""
    model.realizeAcceleration(s)
    rec = {"path_length": f(mu.getLength(s)), "lengthening_speed": f(mu.getLengtheningSpeed(s)),
           "excitation": f(mu.getExcitation(s)), "actuation": f(mu.getActuation(s))}
    for n in ("activation", "fiber_length", "fiber_velocity"):
        rec[n + "_state"] = f(mu.getStateVariableValue(s, n))
        rec[n + "_derivative"] = f(mu.getStateVariableDerivativeValue(s, n))
    try:
        mu.getTendonForce(s)
        rec["length_info"] = "ok"
    except RuntimeError as e:
        rec["length_info"] = str(e).strip().split(": ", 1)[-1]
    return rec


def wrapped(name, x, y):
    return (f'<{name}><SimmSpline><x>{" ".join(map(repr, x))}</x>'
            f'<y>{" ".join(map(repr, y))}</y></SimmSpline></{name}>')


TENDON = ([-10, -0.002, -0.001, 0, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 9.2, 20],
          [0, 0, 0, 0, 0.02, 0.06, 0.18, 0.5, 1.0, 2.2, 345, 345])
ACTIVE = ([-5, 0, 0.4, 0.5, 0.7, 0.9, 1.0, 1.1, 1.3, 1.6, 1.8, 5],
          [0, 0, 0.02, 0.15, 0.6, 0.93, 1.0, 0.95, 0.6, 0.1, 0, 0])
PASSIVE = ([-5, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 5], [0, 0, 0, 0.05, 0.15, 0.3, 0.6, 1.2, 2, 2])
FV = ([-1.5, -1.0, -0.5, -0.2, 0.0, 0.2, 0.5, 1.0, 1.5], [0, 0, 0.15, 0.45, 1.0, 1.5, 1.7, 1.8, 1.8])


def curves(form):
    return "\n  ".join(form(n, *c) for n, c in zip(CURVES, (TENDON, ACTIVE, PASSIVE, FV)))


SYNTHETIC = f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="delp_synthetic">
<BodySet><objects><Body name="b"><mass>1</mass><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><SliderJoint name="slider">
  <socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>b_offset</socket_child_frame>
  <coordinates><Coordinate name="q"><range>-1 1</range></Coordinate></coordinates>
  <frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent></PhysicalOffsetFrame>
  <PhysicalOffsetFrame name="b_offset"><socket_parent>/bodyset/b</socket_parent></PhysicalOffsetFrame></frames>
</SliderJoint></objects></JointSet>
<ForceSet><objects>
<Delp1990Muscle_Deprecated name="defaults">{sm.POINTS}
  <max_isometric_force>400</max_isometric_force><optimal_fiber_length>0.05</optimal_fiber_length>
  <tendon_slack_length>0.2</tendon_slack_length><pennation_angle_at_optimal>0.1</pennation_angle_at_optimal>
</Delp1990Muscle_Deprecated>
<Delp1990Muscle_Deprecated name="custom">{sm.POINTS}
  <max_isometric_force>250</max_isometric_force><optimal_fiber_length>0.06</optimal_fiber_length>
  <tendon_slack_length>0.18</tendon_slack_length><max_contraction_velocity>7</max_contraction_velocity>
  <time_scale>0.08</time_scale><activation1>6.5</activation1><activation2>1.8</activation2>
  <mass>0.004</mass>
  {curves(wrapped)}
</Delp1990Muscle_Deprecated>
<Delp1990Muscle_Deprecated name="named">{sm.POINTS}
  <max_isometric_force>250</max_isometric_force><optimal_fiber_length>0.06</optimal_fiber_length>
  <tendon_slack_length>0.18</tendon_slack_length>
  {curves(sm.spline)}
</Delp1990Muscle_Deprecated>
<Delp1990Muscle_Deprecated name="pennated">{sm.POINTS}
  <max_isometric_force>300</max_isometric_force><optimal_fiber_length>0.04</optimal_fiber_length>
  <tendon_slack_length>0.21</tendon_slack_length><pennation_angle_at_optimal>0.5</pennation_angle_at_optimal>
</Delp1990Muscle_Deprecated>
</objects></ForceSet>
</Model></OpenSimDocument>
"""

GRID = {"activation_excitation": [(0.0, 1.0), (0.2, 0.0), (0.5, 0.5), (1.0, 0.4)],
        "norm_fiber_lengths": [0.3, 0.6, 1.0, 1.2, 1.5],
        "fiber_velocities": [0.0, -0.2, 0.15]}


def entry(model):
    s = model.initSystem()
    allm = model.getMuscles()
    muscles = [allm.get(i) for i in range(allm.getSize())]
    out = {"model": "synthetic", "osim": SYNTHETIC,
           "params": {mu.getName(): muscle_params(mu) for mu in muscles},
           "initial_states": {mu.getName(): [f(mu.getStateVariableValue(s, n))
                                             for n in ("activation", "fiber_length", "fiber_velocity")]
                              for mu in muscles},
           "equilibrium": [], "states": []}
    postures = [([0.25], [0.0]), ([0.27], [0.4]), ([0.19], [0.0])]
    for (values, speeds) in postures:
        for a in [0.0, 0.3, 1.0]:
            sm.set_posture(model, s, values, speeds)
            for mu in muscles:
                mu.setStateVariableValue(s, "activation", a)
            model.realizeVelocity(s)
            for mu in muscles:
                rec = {"muscle": mu.getName(), "activation_state": f(a),
                       "path_length": f(mu.getLength(s)),
                       "lengthening_speed": f(mu.getLengtheningSpeed(s))}
                mu.computeEquilibrium(s)
                model.realizeDynamics(s)
                rec["fiber_length"] = f(mu.getStateVariableValue(s, "fiber_length"))
                rec["tendon_force"] = f(mu.getActuation(s))
                out["equilibrium"].append(rec)
        for mu in muscles:
            ofl = mu.getOptimalFiberLength()
            for (a, u) in GRID["activation_excitation"]:
                for n in GRID["norm_fiber_lengths"]:
                    for v in GRID["fiber_velocities"]:
                        sm.set_posture(model, s, values, speeds)
                        mu.setStateVariableValue(s, "activation", a)
                        mu.setStateVariableValue(s, "fiber_length", n * ofl)
                        mu.setStateVariableValue(s, "fiber_velocity", v)
                        sm.set_excitation(model, s, mu, u)
                        rec = record(model, s, mu)
                        rec.update({"muscle": mu.getName(), "posture": values, "speeds": speeds})
                        out["states"].append(rec)
    return out


def main():
    os.makedirs(OUT, exist_ok=True)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "delp_synthetic.osim")
        with open(path, "w") as fh:
            fh.write(SYNTHETIC)
        model = osim.Model(path)
        models = [entry(model)]
    defaults = muscle_params(osim.OpenSimObject.newInstanceOfType("Delp1990Muscle_Deprecated"))
    doc = {"opensim_version": osim.GetVersion(), "class_defaults": defaults, "models": models}
    path = os.path.join(OUT, "delp1990.json")
    with open(path, "w") as fh:
        json.dump(doc, fh, sort_keys=True, indent=0)
        fh.write("\n")
    print("wrote", os.path.relpath(path, REPO))


if __name__ == "__main__":
    main()
