#!/usr/bin/env python3
"""OpenSim 4.6 oracle for Schutte1993Muscle_Deprecated (crates/muscle, package handsim-muscle).

Writes tests/reference/muscle_schutte/schutte1993.json with:

  class_defaults  the properties of a fresh Schutte1993Muscle_Deprecated (Object.newInstanceOfType:
                  the Python bindings do not wrap the class), curves as {type, x, y}.
  models[]        a synthetic slider model this script writes as .osim text (path length = q; three
                  muscles: class defaults with no curves stated — the exponential passive curve —,
                  every property and curve stated, and a strongly pennated one that reaches 90°)
                  and, if present, OpenSim's own wrist model (opensim-models
                  Models/WristModel/wrist.osim, 25 Schutte muscles), each with
                  * params: every property after initSystem, curves as {type, x, y, stated} —
                    stated = the property appeared in the file (getValueIsDefault false);
                  * equilibrium: posture x activation state, per muscle mu.computeEquilibrium(s)
                    (computeIsometricForce): path length (input), the fibre length it sets and the
                    tendon force at that state (realized to Dynamics);
                  * states: activation state, fibre-length state and excitation set, realized to
                    Acceleration: path length and speed (inputs), pennation, tendon length, fibre
                    velocity, force multipliers, forces and both state derivatives.

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/schutte_muscle.py      (a few seconds)
Env:  HANDSIM_OPENSIM_MODELS: a checkout of github.com/opensim-org/opensim-models (the folder holding
      Models/; default <repo>/../opensim-models); if wrist.osim is missing a loud SKIPPED line is
      printed and the committed wrist entry is kept as it is.
Output is deterministic: sorted keys, floats by repr.
"""
import json
import os
import sys
import tempfile

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "muscle_schutte")
OPENSIM_MODELS = os.environ.get("HANDSIM_OPENSIM_MODELS", os.path.join(REPO, "..", "opensim-models"))
WRIST = os.path.join(OPENSIM_MODELS, "Models", "WristModel", "wrist.osim")

DOUBLES = ["max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
           "pennation_angle_at_optimal", "max_contraction_velocity", "time_scale", "activation1",
           "activation2", "damping"]
BOOLS = ["ignore_tendon_compliance", "ignore_activation_dynamics"]
CURVES = ["tendon_force_length_curve", "active_force_length_curve", "passive_force_length_curve"]


def f(x):
    """A double for the JSON: non-finite values as the strings "NaN", "Infinity", "-Infinity"."""
    x = float(x)
    if x != x:
        return "NaN"
    if x in (float("inf"), float("-inf")):
        return "Infinity" if x > 0 else "-Infinity"
    return x


def curve(mu, name):
    p = mu.getPropertyByName(name)
    fn = p.getValueAsObject()
    s = osim.SimmSpline.safeDownCast(fn)
    if s is None:
        raise ValueError(f"{mu.getName()}: {name} is a {fn.getConcreteClassName()}, not a SimmSpline")
    return {"type": "SimmSpline", "x": [f(s.getX(i)) for i in range(s.getSize())],
            "y": [f(s.getY(i)) for i in range(s.getSize())], "stated": not p.getValueIsDefault()}


def muscle_params(mu):
    out = {n: f(osim.PropertyHelper.getValueDouble(mu.getPropertyByName(n))) for n in DOUBLES}
    out.update({n: bool(osim.PropertyHelper.getValueBool(mu.getPropertyByName(n))) for n in BOOLS})
    out.update({n: curve(mu, n) for n in CURVES})
    out["min_control"] = f(osim.PropertyHelper.getValueDouble(mu.getPropertyByName("min_control")))
    out["max_control"] = f(osim.PropertyHelper.getValueDouble(mu.getPropertyByName("max_control")))
    return out


def set_posture(model, s, values, speeds):
    cs = model.getCoordinateSet()
    for i in range(cs.getSize()):
        c = cs.get(i)
        c.setValue(s, values[i] if i < len(values) else c.getDefaultValue(), False)
        c.setSpeedValue(s, speeds[i] if i < len(speeds) else 0.0)
    model.assemble(s)


def set_excitation(model, s, mu, u):
    model.realizeVelocity(s)
    ctrls = model.updControls(s)
    mu.setControls(osim.Vector(1, u), ctrls)
    model.setControls(s, ctrls)


def record_state(model, s, mu):
    model.realizeAcceleration(s)
    return {
        "path_length": f(mu.getLength(s)), "lengthening_speed": f(mu.getLengtheningSpeed(s)),
        "excitation": f(mu.getExcitation(s)),
        "activation_state": f(mu.getStateVariableValue(s, "activation")),
        "fiber_length_state": f(mu.getStateVariableValue(s, "fiber_length")),
        "activation": f(mu.getActivation(s)),
        "fiber_length": f(mu.getFiberLength(s)), "pennation_angle": f(mu.getPennationAngle(s)),
        "tendon_length": f(mu.getTendonLength(s)),
        "normalized_fiber_velocity": f(mu.getNormalizedFiberVelocity(s)),
        "fiber_velocity": f(mu.getFiberVelocity(s)),
        "active_force_length_multiplier": f(mu.getActiveForceLengthMultiplier(s)),
        "passive_force_multiplier": f(mu.getPassiveForceMultiplier(s)),
        "active_fiber_force": f(mu.getActiveFiberForce(s)),
        "passive_fiber_force": f(mu.getPassiveFiberForce(s)),
        # Muscle::getFiberForce reads MuscleDynamicsInfo::fiberForce, which this class never
        # sets: NaN (getActiveFiberForce is the class's own, actuation/cos φ − passive force)
        "fiber_force": f(mu.getFiberForce(s)),
        "tendon_force": f(mu.getTendonForce(s)), "actuation": f(mu.getActuation(s)),
        "activation_derivative": f(mu.getStateVariableDerivativeValue(s, "activation")),
        "fiber_length_derivative": f(mu.getStateVariableDerivativeValue(s, "fiber_length")),
    }


def model_entry(label, model, postures, activations, grid, only=None):
    s = model.initSystem()
    allm = model.getMuscles()
    muscles = [allm.get(i) for i in range(allm.getSize())]
    if only is not None:
        muscles = [m for m in muscles if m.getName() in only]
    entry = {"model": label, "params": {mu.getName(): muscle_params(mu) for mu in muscles},
             "initial_states": {mu.getName(): [f(mu.getStateVariableValue(s, "activation")),
                                               f(mu.getStateVariableValue(s, "fiber_length"))]
                                for mu in muscles},
             "equilibrium": [], "states": []}
    for (values, speeds) in postures:
        near = {}
        for a in activations:
            set_posture(model, s, values, speeds)
            for mu in muscles:
                mu.setStateVariableValue(s, "activation", a)
                mu.setStateVariableValue(s, "fiber_length", mu.getOptimalFiberLength())
            model.realizeVelocity(s)
            for mu in muscles:
                rec = {"muscle": mu.getName(), "posture": [f(v) for v in values],
                       "speeds": [f(v) for v in speeds], "activation_state": f(a),
                       "path_length": f(mu.getLength(s)),
                       "lengthening_speed": f(mu.getLengtheningSpeed(s))}
                mu.computeEquilibrium(s)
                model.realizeDynamics(s)
                rec["fiber_length"] = f(mu.getStateVariableValue(s, "fiber_length"))
                rec["tendon_force"] = f(mu.getTendonForce(s))
                near[(mu.getName(), a)] = rec["fiber_length"]
                entry["equilibrium"].append(rec)
        for mu in muscles:
            ofl = mu.getOptimalFiberLength()
            cases = [(a, u, n * ofl) for (a, u) in grid["activation_excitation"]
                     for n in grid["norm_fiber_lengths"]]
            cases += [(a, 0.5, near[(mu.getName(), a)] * k) for a in activations
                      for k in (0.999, 1.0, 1.001)]
            for (a, u, lce) in cases:
                set_posture(model, s, values, speeds)
                mu.setStateVariableValue(s, "activation", a)
                mu.setStateVariableValue(s, "fiber_length", lce)
                set_excitation(model, s, mu, u)
                rec = record_state(model, s, mu)
                rec.update({"muscle": mu.getName(), "posture": [f(v) for v in values],
                            "speeds": [f(v) for v in speeds], "set_activation": f(a),
                            "set_fiber_length": f(lce), "set_excitation": f(u)})
                entry["states"].append(rec)
    return entry


GRID = {"activation_excitation": [(0.0, 1.0), (0.2, 0.0), (0.5, 0.5), (1.0, 0.4), (0.3, 0.9)],
        "norm_fiber_lengths": [0.0, 0.3, 0.6, 1.0, 1.2, 1.5]}

POINTS = """<GeometryPath><PathPointSet><objects>
  <PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0 0 0</location></PathPoint>
  <PathPoint name="i"><socket_parent_frame>/bodyset/b</socket_parent_frame><location>0 0 0</location></PathPoint>
</objects></PathPointSet></GeometryPath>"""


def spline(name, x, y):
    return (f'<SimmSpline name="{name}"><x>{" ".join(map(repr, x))}</x>'
            f'<y>{" ".join(map(repr, y))}</y></SimmSpline>')


SYNTHETIC = f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="schutte_synthetic">
<BodySet><objects><Body name="b"><mass>1</mass><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><SliderJoint name="slider">
  <socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>b_offset</socket_child_frame>
  <coordinates><Coordinate name="q"><range>-1 1</range></Coordinate></coordinates>
  <frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent></PhysicalOffsetFrame>
  <PhysicalOffsetFrame name="b_offset"><socket_parent>/bodyset/b</socket_parent></PhysicalOffsetFrame></frames>
</SliderJoint></objects></JointSet>
<ForceSet><objects>
<Schutte1993Muscle_Deprecated name="defaults">{POINTS}
  <max_isometric_force>400</max_isometric_force><optimal_fiber_length>0.05</optimal_fiber_length>
  <tendon_slack_length>0.2</tendon_slack_length><pennation_angle_at_optimal>0.1</pennation_angle_at_optimal>
</Schutte1993Muscle_Deprecated>
<Schutte1993Muscle_Deprecated name="custom">{POINTS}
  <min_control>0.02</min_control>
  <max_isometric_force>250</max_isometric_force><optimal_fiber_length>0.06</optimal_fiber_length>
  <tendon_slack_length>0.18</tendon_slack_length><pennation_angle_at_optimal>0</pennation_angle_at_optimal>
  <max_contraction_velocity>7</max_contraction_velocity>
  <time_scale>0.08</time_scale><activation1>6.5</activation1><activation2>1.8</activation2>
  <damping>0.05</damping>
  {spline("tendon_force_length_curve", [-10, -0.002, -0.001, 0, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 9.2, 20],
          [0, 0, 0, 0, 0.02, 0.06, 0.18, 0.5, 1.0, 2.2, 345, 345])}
  {spline("active_force_length_curve", [-5, 0, 0.4, 0.5, 0.7, 0.9, 1.0, 1.1, 1.3, 1.6, 1.8, 5],
          [0, 0, 0.02, 0.15, 0.6, 0.93, 1.0, 0.95, 0.6, 0.1, 0, 0])}
  {spline("passive_force_length_curve", [-5, 0.998, 0.999, 1, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5],
          [0, 0, 0, 0, 0.035, 0.12, 0.26, 0.55, 1.17, 2, 2, 2, 2])}
</Schutte1993Muscle_Deprecated>
<Schutte1993Muscle_Deprecated name="pennated">{POINTS}
  <max_isometric_force>300</max_isometric_force><optimal_fiber_length>0.04</optimal_fiber_length>
  <tendon_slack_length>0.21</tendon_slack_length><pennation_angle_at_optimal>0.5</pennation_angle_at_optimal>
</Schutte1993Muscle_Deprecated>
</objects></ForceSet>
</Model></OpenSimDocument>
"""


def synthetic_entry():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "schutte_synthetic.osim")
        with open(path, "w") as fh:
            fh.write(SYNTHETIC)
        model = osim.Model(path)
        postures = [([0.25], [0.0]), ([0.27], [0.4]), ([0.23], [-0.6]), ([0.19], [0.0])]
        entry = model_entry("synthetic", model, postures, [0.0, 0.3, 1.0], GRID)
    entry["osim"] = SYNTHETIC
    return entry


def committed_entry(label):
    """The entry `label` of the committed reference, if any (kept when its model is absent, so a
    regeneration without opensim-models does not drop it)."""
    path = os.path.join(OUT, "schutte1993.json")
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        doc = json.load(fh)
    return next((m for m in doc.get("models", []) if m.get("model") == label), None)


WRIST_LABEL = "opensim-models/Models/WristModel/wrist.osim"


def wrist_entry():
    if not os.path.exists(WRIST):
        kept = committed_entry(WRIST_LABEL)
        print(f"SKIPPED: wrist model not found at {WRIST} (set HANDSIM_OPENSIM_MODELS); "
              f"{'kept the committed entry' if kept else 'no wrist entry'}", file=sys.stderr)
        return kept
    model = osim.Model(WRIST)
    # default posture, then flexion/deviation with speeds (coordinates in the model's order)
    cs = model.getCoordinateSet()
    names = [cs.get(i).getName() for i in range(cs.getSize())]
    defaults = [cs.get(i).getDefaultValue() for i in range(cs.getSize())]
    bent = list(defaults)
    speeds = [0.0] * len(names)
    bent[names.index("flexion")] = 0.6
    bent[names.index("deviation")] = -0.2
    speeds[names.index("flexion")] = 1.5
    speeds[names.index("deviation")] = -0.5
    postures = [(defaults, [0.0] * len(names)), (bent, speeds)]
    grid = {"activation_excitation": [(0.0, 1.0), (0.2, 0.0), (1.0, 0.4)],
            "norm_fiber_lengths": [0.3, 0.8, 1.0, 1.4]}
    return model_entry(WRIST_LABEL, model, postures, [0.0, 0.5], grid)


def class_defaults():
    mu = osim.OpenSimObject.newInstanceOfType("Schutte1993Muscle_Deprecated")
    return muscle_params(mu)


def main():
    os.makedirs(OUT, exist_ok=True)
    models = [e for e in [synthetic_entry(), wrist_entry()] if e is not None]
    doc = {"opensim_version": osim.GetVersion(), "class_defaults": class_defaults(),
           "models": models}
    path = os.path.join(OUT, "schutte1993.json")
    with open(path, "w") as fh:
        json.dump(doc, fh, sort_keys=True, indent=0)
        fh.write("\n")
    print("wrote", os.path.relpath(path, REPO))


if __name__ == "__main__":
    main()
