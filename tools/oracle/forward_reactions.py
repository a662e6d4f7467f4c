#!/usr/bin/env python3
"""OpenSim 4.6 reference for reaction loads on the ARMS model patched with
tests/reference/forward/dynamometer_snippet.xml (grip dynamometer weld, pinch thumb-tip weld
held to ground by a WeldConstraint, a massive probe welded to 3proxph).

The patch is applied by TEXT insertion into a temporary copy of the model (rule in the snippet's
header comment; `patch_model_text` below); the patched model is never written into the repository.

At STATES states (seeded) — wrist and thumb at the pinch posture with zero speeds (the weld holds
them), the other independent coordinates random in their ranges (then `model.assemble`, so the
couplers and the weld hold exactly), their speeds random in [-1, 1] rad/s (coupler-dependent speeds
from the coupler function's slope), every activation random in [0.05, 1], fibre lengths at the static
equilibrium (`equilibrateMuscles`) times (1 + 0.01·r), r in [-1, 1] (so fibre velocities are not
zero), no controls — the state is realized to Acceleration and the script records:
  state        every state variable by name (`getStateVariableNames` order, values as held), time
  q, u, udot   per coordinate (value, speed, `getAccelerationValue`)
  joints       for dynamometer_weld, pinch_weld, probe_weld:
               `calcReactionOnChildExpressedInGround` / `...OnParent...`: {"moment", "force"}
               (SpatialVec: moment about the child / parent joint frame's origin, then force; both
               in ground), plus those frame origins in ground (`child_frame_origin`, ...)
  joint_reaction_analysis  what the JointReaction analysis reports for the same joints
               (apply_on child, express in ground: Fx Fy Fz Mx My Mz Px Py Pz — force, moment, and
               the point = child joint frame origin, in ground)
  constraint   pinch_hold `getRecordLabels` / `getRecordValues`
  tendon_force per muscle (N)

Output: tests/reference/forward/reactions.json (sorted keys, floats by repr).
Run:    ${HANDSIM_PYTHON:-python3} tools/oracle/forward_reactions.py   (a few seconds)
"""
import json
import os
import random
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forward_common as fc  # noqa: E402

import opensim as osim  # noqa: E402

MODEL = "arms/Hand_Wrist_Model_for_development.osim"
SNIPPET = os.path.join(fc.FORWARD_DIR, "dynamometer_snippet.xml")
OUT = os.path.join(fc.FORWARD_DIR, "reactions.json")
SEED = 20261213
STATES = 10
SECTIONS = ["BodySet", "JointSet", "ConstraintSet"]
# held by the pinch weld (with the dependent wrist_hand_r1/_r3): at the posture the snippet's
# ground frame was computed for, zero speed
PINCH_POSTURE = {
    "deviation": 0.0,
    "flexion": 0.0,
    "cmc_flexion": -0.2617993877991494,
    "cmc_abduction": -0.3490658503988659,
    "mp_flexion": 0.3490658503988659,
    "ip_flexion": 0.6981317007977318,
}
JOINTS = ["dynamometer_weld", "pinch_weld", "probe_weld"]
CONSTRAINT = "pinch_hold"


def patch_model_text(model_text, snippet_text):
    """Insert each section's inner text of the snippet before the closing </objects> of the same
    section of the model (see the snippet's header comment)."""
    for sec in SECTIONS:
        m = re.search("<%s>(.*?)</%s>" % (sec, sec), snippet_text, re.S)
        if m is None:
            raise ValueError(f"snippet has no <{sec}> section")
        end = model_text.find("</%s>" % sec)
        if end < 0:
            raise ValueError(f"model has no </{sec}>")
        pos = model_text.rfind("</objects>", 0, end)
        if pos < 0:
            raise ValueError(f"model's {sec} has no </objects>")
        model_text = model_text[:pos] + m.group(1) + model_text[pos:]
    return model_text


def spatial(sv):
    return {"moment": [sv.get(0)[i] for i in range(3)], "force": [sv.get(1)[i] for i in range(3)]}


def vec3(v):
    return [v[0], v[1], v[2]]


def joint_reaction_analysis(model, state):
    """Run OpenSim's JointReaction analysis (begin = one record) at one state."""
    jr = osim.JointReaction()
    jr.setModel(model)
    names = osim.ArrayStr()
    for j in JOINTS:
        names.append(j)
    jr.setJointNames(names)
    on = osim.ArrayStr()
    on.append("child")
    jr.setOnBody(on)
    frame = osim.ArrayStr()
    frame.append("ground")
    jr.setInFrame(frame)
    jr.begin(state)
    # the analysis keeps its table privately; printResults writes it (Storage's default 8
    # significant digits), parsed here: labels after endheader, one row. It reports every joint
    # of the model whatever joint_names says; keep ours.
    with tempfile.TemporaryDirectory() as tmp:
        jr.printResults("jr", tmp, -1.0, ".sto")
        files = os.listdir(tmp)
        if len(files) != 1:
            raise RuntimeError(f"JointReaction wrote {files}")
        with open(os.path.join(tmp, files[0])) as f:
            lines = f.read().split("endheader\n", 1)[1].splitlines()
    labels = lines[0].split("\t")
    values = [float(x) for x in lines[1].split("\t")]
    if len(labels) != len(values) or labels[0] != "time":
        raise RuntimeError("unexpected JointReaction file layout")
    return {lab: v for lab, v in zip(labels, values)
            if any(lab.startswith(j + "_on_") for j in JOINTS)}


def make_states(model, rng):
    cs = model.getCoordinateSet()
    # initSystem assembles: start it at the posture the weld was made for
    for name, v in PINCH_POSTURE.items():
        cs.get(name).setDefaultValue(v)
    base = model.initSystem()
    coords = [cs.get(i) for i in range(cs.getSize())]
    couplers = {}
    constraints = model.getConstraintSet()
    for i in range(constraints.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(constraints.get(i))
        if c is not None:
            ind = c.getIndependentCoordinateNames()
            couplers[c.getDependentCoordinateName()] = (ind.get(0), c.getFunction(),
                                                        float(c.getPropertyByName("scale_factor").toString()))
    free = [c for c in coords if c.getName() not in PINCH_POSTURE and c.getName() not in couplers]
    muscles = model.getMuscles()
    states = []
    for k in range(STATES):
        s = osim.State(base)
        for name, v in PINCH_POSTURE.items():
            cs.get(name).setValue(s, v, False)
        for c in free:
            lo, hi = c.getRangeMin(), c.getRangeMax()
            v = c.getDefaultValue() if k == 0 else lo + (hi - lo) * (0.1 + 0.8 * rng.random())
            c.setValue(s, v, False)
        model.assemble(s)
        for c in coords:
            c.setSpeedValue(s, 0.0)
        for c in free:
            c.setSpeedValue(s, rng.uniform(-1.0, 1.0))
        for dep, (ind, fn, scale) in couplers.items():
            q = cs.get(ind).getValue(s)
            slope = fn.calcDerivative(osim.StdVectorInt([0]), osim.Vector(1, q))
            cs.get(dep).setSpeedValue(s, scale * slope * cs.get(ind).getSpeedValue(s))
        for i in range(muscles.getSize()):
            muscles.get(i).setActivation(s, rng.uniform(0.05, 1.0))
        model.equilibrateMuscles(s)
        for i in range(muscles.getSize()):
            mu = osim.Millard2012EquilibriumMuscle.safeDownCast(muscles.get(i))
            r = rng.uniform(-1.0, 1.0)
            if not mu.get_ignore_tendon_compliance():
                mu.setFiberLength(s, mu.getFiberLength(s) * (1.0 + 0.01 * r))
        states.append(s)
    return states


def record(model, s):
    model.realizeAcceleration(s)
    cs = model.getCoordinateSet()
    names = model.getStateVariableNames()
    names = [names.get(i) for i in range(names.getSize())]
    vals = model.getStateVariableValues(s)
    joints = {}
    for jn in JOINTS:
        j = model.getJointSet().get(jn)
        joints[jn] = {
            "reaction_on_child_in_ground": spatial(j.calcReactionOnChildExpressedInGround(s)),
            "reaction_on_parent_in_ground": spatial(j.calcReactionOnParentExpressedInGround(s)),
            "child_frame_origin": vec3(j.getChildFrame().getPositionInGround(s)),
            "parent_frame_origin": vec3(j.getParentFrame().getPositionInGround(s)),
        }
    con = model.getConstraintSet().get(CONSTRAINT)
    labels = con.getRecordLabels()
    values = con.getRecordValues(s)
    muscles = model.getMuscles()
    out = {
        "time": s.getTime(),
        "state": dict(zip(names, [vals.get(i) for i in range(vals.size())])),
        "q": {cs.get(i).getName(): cs.get(i).getValue(s) for i in range(cs.getSize())},
        "u": {cs.get(i).getName(): cs.get(i).getSpeedValue(s) for i in range(cs.getSize())},
        "udot": {cs.get(i).getName(): cs.get(i).getAccelerationValue(s)
                 for i in range(cs.getSize())},
        "joints": joints,
        "constraint": {
            "name": CONSTRAINT,
            "labels": [labels.get(i) for i in range(labels.getSize())],
            "values": [values.get(i) for i in range(values.getSize())],
        },
        "tendon_force": {muscles.get(i).getName(): muscles.get(i).getTendonForce(s)
                         for i in range(muscles.getSize())},
        "joint_reaction_analysis": joint_reaction_analysis(model, s),
    }
    check_analysis(out)
    return out


def check_analysis(rec):
    """JointReaction (8 digits) must agree with calcReactionOnChildExpressedInGround."""
    body = {"dynamometer_weld": "dynamometer", "pinch_weld": "pinch_body", "probe_weld": "probe"}
    for jn, b in body.items():
        r = rec["joints"][jn]
        ours = (r["reaction_on_child_in_ground"]["force"] + r["reaction_on_child_in_ground"]["moment"]
                + r["child_frame_origin"])
        theirs = [rec["joint_reaction_analysis"][f"{jn}_on_{b}_in_ground_{c}"]
                  for c in ("fx", "fy", "fz", "mx", "my", "mz", "px", "py", "pz")]
        for a, t in zip(ours, theirs):
            if abs(a - t) > 1e-7 * max(1.0, abs(a)):
                raise RuntimeError(f"{jn}: JointReaction {t} vs calcReaction {a}")


def main():
    path = os.path.join(fc.MODELS_DIR, MODEL)
    if not os.path.exists(path):
        print(f"SKIPPED: {path} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return
    with open(path) as f:
        text = f.read()
    with open(SNIPPET) as f:
        snippet = f.read()
    patched = patch_model_text(text, snippet)
    rng = random.Random(SEED)
    with tempfile.TemporaryDirectory() as tmp:
        # meshes are looked up next to the original (only to silence missing-file warnings)
        osim.ModelVisualizer.addDirToGeometrySearchPaths(os.path.join(os.path.dirname(path),
                                                                      "Geometry"))
        tpath = os.path.join(tmp, "patched.osim")
        with open(tpath, "w") as f:
            f.write(patched)
        model = osim.Model(tpath)
        states = make_states(model, rng)
        records = [record(model, s) for s in states]
        body_names = [model.getBodySet().get(i).getName()
                      for i in range(model.getBodySet().getSize())]
    out = {
        "generator": {
            "script": "tools/oracle/forward_reactions.py",
            "opensim_version": osim.GetVersion(),
            "model_file": MODEL,
            "model_sha256": fc.sha256(path),
            "snippet_file": os.path.relpath(SNIPPET, fc.REPO),
            "snippet_sha256": fc.sha256(SNIPPET),
            "seed": SEED,
        },
        "pinch_posture": PINCH_POSTURE,
        "bodies": body_names,
        "joints": JOINTS,
        "states": records,
    }
    fc.write_json(out, OUT)
    worst = max(abs(x) for r in records for x in
                r["joints"]["dynamometer_weld"]["reaction_on_child_in_ground"]["force"])
    print(f"forward_reactions.py: {len(records)} states -> {os.path.relpath(OUT, fc.REPO)} "
          f"(massless dynamometer weld: largest force component {worst:.3g} N)", file=sys.stderr)


if __name__ == "__main__":
    main()
