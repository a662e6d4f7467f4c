#!/usr/bin/env python3
"""OpenSim 4.6 oracle: Millard2012EquilibriumMuscle outputs of every muscle of ARMS and MoBL in
static fibre equilibrium (what ForwardTool starts from), at many postures and activations.

For each model (fixed seed) 100 postures: the default posture, then 99 with every independent
coordinate uniform in its sampling range (the coordinate range clipped to +-pi rad / +-0.5 m, as
tools/oracle/kinematics.py). Independent coordinates are set, then `model.assemble(state)` makes
the coupled ones follow; the q recorded are the values after assembly. Each posture is used
twice:
  * set "static":  u = 0 (every coordinate);
  * set "moving":  independent u uniform in [-U_MAX, U_MAX] rad/s (m/s), dependent
                   u = scale_factor * f'(q_indep) * u_indep from the coupler function (the
                   chain rule; Simbody's velocity constraint error is recorded as `uerr_max`);
                   after the equilibrium every compliant fibre-length state is moved by
                   eps * l_opt, eps uniform in [-LCE_OFFSET, LCE_OFFSET] (seeded, one per muscle
                   and posture), so the damped velocity Newton has a force imbalance to resolve
                   (at equilibrium it returns ~0 whatever the path speed; only a rigid tendon's
                   fibre velocity follows the path speed directly).
For each activation in ACTIVATIONS, starting from a copy of the initSystem() state (fibre
lengths at their defaults, as ForwardTool's), every muscle's activation state is set
(`setActivation`), then `model.equilibrateMuscles(state)` (path speed taken as 0 by OpenSim's
static solve, so the "moving" fibre lengths equal the "static" ones), and the state is realized
to Dynamics. If equilibrateMuscles throws (it equilibrates every other muscle first, then
throws for the first failure), each muscle's `computeEquilibrium` is retried alone to name the
failures, which are recorded in `equilibrium_failed` as [muscle index, first line of the error].
`fiber_length_equilibrium` is the fibre-length state equilibrateMuscles left (null for rigid
tendons), `fiber_length_state` the one the outputs were computed from (moved in "moving").

Per posture: `q`, `u` (coordinate-set order), `length` and `lengthening_speed` of every muscle
(getLength / getLengtheningSpeed, m and m/s). Per posture and activation, per muscle:
`fiber_length_equilibrium`, `fiber_length_state` (m, above),
`fiber_length` (getFiberLength, m), `normalized_fiber_length`, `pennation_angle` (rad),
`tendon_length` (m), `fiber_velocity`, `tendon_velocity` (m/s), `force_velocity_multiplier`,
`active_fiber_force`, `passive_fiber_force`, `tendon_force` (N).
Non-finite doubles (MoBL's wrapping returns NaN lengths at some postures) are the strings
"NaN", "Infinity", "-Infinity".

Output: tests/reference/muscle_equilibrium/<model>.json, one posture record per line, sorted
keys, floats by repr. The header (`generator`) records the model sha256, seed, counts and OpenSim
version; `muscles[]` the parameters OpenSim holds after initSystem (to check the .osim ->
parameter conversion before comparing outputs).

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/muscle_equilibrium.py [arms|mobl|all] [--check-inputs]
      (about 11-12 s CPU for both models, 16-34 s wall on the shared 2-core machine; output
      ~14 MB, byte-identical between runs. --check-inputs: only verify that the committed
      outputs were made from the current model files, seed, counts and OpenSim version; exit 1
      if not)
Env:  HANDSIM_SHARED_MODELS (default <repo>/../shared/models); a missing model is skipped with a
      loud SKIPPED line.
"""
import hashlib
import json
import math
import os
import random
import sys
import time

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "muscle_equilibrium")
MODELS_DIR = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models"))

SEED = 20261214
N_POSTURES = 100
# 0.01 = ARMS's minimum_activation (MoBL's is 0); 0.5; full activation
ACTIVATIONS = [0.01, 0.5, 1.0]
# moving set: independent speeds uniform in [-U_MAX, U_MAX] (rad/s or m/s)
U_MAX = 4.0
# moving set: fibre-length state = equilibrium + uniform [-LCE_OFFSET, LCE_OFFSET] * l_opt
LCE_OFFSET = 0.01

MODELS = {
    "arms": "arms/Hand_Wrist_Model_for_development.osim",
    "mobl": "mobl/MOBL_ARMS_41.osim",
}

OUTPUTS = [
    ("normalized_fiber_length", "getNormalizedFiberLength"),
    ("fiber_length", "getFiberLength"),
    ("pennation_angle", "getPennationAngle"),
    ("tendon_length", "getTendonLength"),
    ("fiber_velocity", "getFiberVelocity"),
    ("tendon_velocity", "getTendonVelocity"),
    ("force_velocity_multiplier", "getForceVelocityMultiplier"),
    ("active_fiber_force", "getActiveFiberForce"),
    ("passive_fiber_force", "getPassiveFiberForce"),
    ("tendon_force", "getTendonForce"),
]


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        h.update(fh.read())
    return h.hexdigest()


def num(x):
    """A double for JSON: repr-exact, non-finite values as strings."""
    x = float(x)
    if math.isfinite(x):
        return x
    return "NaN" if math.isnan(x) else ("Infinity" if x > 0 else "-Infinity")


def first_line(e):
    lines = [ln.strip() for ln in str(e).splitlines() if ln.strip()]
    return lines[0] if lines else type(e).__name__


class Oracle:
    def __init__(self, key):
        self.key = key
        self.path = os.path.join(MODELS_DIR, MODELS[key])
        m = self.model = osim.Model(self.path)
        self.state0 = m.initSystem()
        cs = m.getCoordinateSet()
        self.coords = [cs.get(i) for i in range(cs.getSize())]
        self.cindex = {c.getName(): i for i, c in enumerate(self.coords)}
        self.couplers = []
        ct = m.getConstraintSet()
        for i in range(ct.getSize()):
            cc = osim.CoordinateCouplerConstraint.safeDownCast(ct.get(i))
            if cc is None:
                continue
            ind = cc.getIndependentCoordinateNames()
            names = [ind.get(k) for k in range(ind.getSize())]
            scale = float(cc.getPropertyByName("scale_factor").toString())
            self.couplers.append((cc.getDependentCoordinateName(), names, cc.getFunction(), scale))
        dependent = {d for d, _, _, _ in self.couplers}
        locked = {c.getName() for c in self.coords if c.getDefaultLocked()}
        self.independent = [i for i, c in enumerate(self.coords)
                            if c.getName() not in dependent and c.getName() not in locked]
        self.ranges = []
        for c in self.coords:
            lim = 0.5 if c.getMotionType() == 2 else math.pi
            self.ranges.append((max(c.getRangeMin(), -lim), min(c.getRangeMax(), lim)))
        ms = m.getMuscles()
        self.muscles = []
        for i in range(ms.getSize()):
            mu = osim.Millard2012EquilibriumMuscle.safeDownCast(ms.get(i))
            if mu is None:
                sys.exit(f"{key}: muscle {ms.get(i).getName()} is not a Millard2012EquilibriumMuscle")
            self.muscles.append(mu)
        self.rigid = [bool(mu.get_ignore_tendon_compliance()) for mu in self.muscles]
        self.getters = [[getattr(mu, g) for _, g in OUTPUTS] for mu in self.muscles]

    def muscle_header(self):
        out = []
        for mu in self.muscles:
            out.append({
                "name": mu.getName(),
                "ignore_tendon_compliance": bool(mu.get_ignore_tendon_compliance()),
                "max_isometric_force": num(mu.getMaxIsometricForce()),
                "optimal_fiber_length": num(mu.getOptimalFiberLength()),
                "tendon_slack_length": num(mu.getTendonSlackLength()),
                "pennation_angle_at_optimal": num(mu.getPennationAngleAtOptimalFiberLength()),
                "max_contraction_velocity": num(mu.getMaxContractionVelocity()),
                "fiber_damping": num(mu.getFiberDamping()),
                "minimum_activation": num(mu.getMinimumActivation()),
                "minimum_fiber_length": num(mu.getMinimumFiberLength()),
                "applies_force": bool(mu.get_appliesForce()),
            })
        return out

    def set_speeds(self, s, u_ind):
        """u_ind: independent speeds (dict); dependent ones from the couplers."""
        q = [c.getValue(s) for c in self.coords]
        for i, c in enumerate(self.coords):
            c.setSpeedValue(s, u_ind.get(i, 0.0))
        for dep, names, fn, scale in self.couplers:
            x = osim.Vector(len(names), 0.0)
            for k, n in enumerate(names):
                x.set(k, q[self.cindex[n]])
            udep = 0.0
            for k, n in enumerate(names):
                order = osim.StdVectorInt()
                order.append(k)
                udep += scale * fn.calcDerivative(order, x) * u_ind.get(self.cindex[n], 0.0)
            self.coords[self.cindex[dep]].setSpeedValue(s, udep)
        self.model.realizeVelocity(s)

    def assembled(self, q_ind):
        """A copy of the initSystem state (muscle states at their defaults) at the posture."""
        s = osim.State(self.state0)
        for i, c in enumerate(self.coords):
            if i in q_ind:
                c.setValue(s, q_ind[i], False)
        self.model.assemble(s)
        return s

    def record(self, kind, set_name, posed, u_ind, eps):
        m = self.model
        s = osim.State(posed)
        self.set_speeds(s, u_ind)
        uerr = s.getUErr()
        rec = {
            "kind": kind,
            "set": set_name,
            "q": [num(c.getValue(s)) for c in self.coords],
            "u": [num(c.getSpeedValue(s)) for c in self.coords],
            "uerr_max": max([abs(uerr.get(i)) for i in range(uerr.size())] + [0.0]),
            "length": [num(mu.getLength(s)) for mu in self.muscles],
            "lengthening_speed": [num(mu.getLengtheningSpeed(s)) for mu in self.muscles],
            "by_activation": [],
        }
        for a in ACTIVATIONS:
            s = osim.State(posed)
            self.set_speeds(s, u_ind)
            for mu in self.muscles:
                mu.setActivation(s, a)
            failed = []
            try:
                m.equilibrateMuscles(s)
            except Exception:  # noqa: BLE001  (recorded per muscle below, not hidden)
                for k, mu in enumerate(self.muscles):
                    try:
                        mu.computeEquilibrium(s)
                    except Exception as e:  # noqa: BLE001
                        failed.append([k, first_line(e)])
            equilibrium = [None if self.rigid[k] else mu.getStateVariableValue(s, "fiber_length")
                           for k, mu in enumerate(self.muscles)]
            if eps is not None:
                # off equilibrium, so that the velocity solve has a force imbalance to resolve
                for k, mu in enumerate(self.muscles):
                    if not self.rigid[k]:
                        mu.setFiberLength(s, equilibrium[k] + eps[k] * mu.getOptimalFiberLength())
            m.realizeDynamics(s)
            out = {"activation": a, "equilibrium_failed": failed,
                   "fiber_length_equilibrium": [None if x is None else num(x) for x in equilibrium],
                   "fiber_length_state": [None if self.rigid[k] else
                                          num(mu.getStateVariableValue(s, "fiber_length"))
                                          for k, mu in enumerate(self.muscles)]}
            cols = [[] for _ in OUTPUTS]
            for getters in self.getters:
                for j, g in enumerate(getters):
                    cols[j].append(num(g(s)))
            for j, (name, _) in enumerate(OUTPUTS):
                out[name] = cols[j]
            rec["by_activation"].append(out)
        return rec


def fmt(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)


def run(key):
    path = os.path.join(MODELS_DIR, MODELS[key])
    if not os.path.exists(path):
        print(f"SKIPPED: {path} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return
    t0 = time.time()
    o = Oracle(key)
    rng = random.Random(f"{SEED}-{key}")
    plans = [("default", {i: o.coords[i].getDefaultValue() for i in o.independent})]
    while len(plans) < N_POSTURES:
        plans.append(("random", {i: rng.uniform(*o.ranges[i]) for i in o.independent}))
    records = []
    failures = 0
    for kind, q_ind in plans:
        posed = o.assembled(q_ind)
        u_ind = {i: rng.uniform(-U_MAX, U_MAX) for i in o.independent}
        eps = [rng.uniform(-LCE_OFFSET, LCE_OFFSET) for _ in o.muscles]
        for set_name, u, e in (("static", {}, None), ("moving", u_ind, eps)):
            r = o.record(kind, set_name, posed, u, e)
            failures += sum(len(b["equilibrium_failed"]) for b in r["by_activation"])
            records.append(r)
    elapsed = time.time() - t0
    header = {
        "generator": {
            "script": "tools/oracle/muscle_equilibrium.py",
            "opensim_version": osim.GetVersion(),
            "model_file": MODELS[key],
            "model_sha256": sha256(path),
            "seed": SEED,
            "postures": N_POSTURES,
            "records": len(records),
            "activations": ACTIVATIONS,
            "moving_speed_max": U_MAX,
            "moving_fiber_length_offset": LCE_OFFSET,
            "equilibrium_failures": failures,
        },
        "coordinates": [c.getName() for c in o.coords],
        "muscles": o.muscle_header(),
        "outputs": [name for name, _ in OUTPUTS],
    }
    os.makedirs(OUT, exist_ok=True)
    dest = os.path.join(OUT, f"{key}.json")
    tmp = dest + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("{\n")
        for k in sorted(header):
            fh.write(f"{json.dumps(k)}:{fmt(header[k])},\n")
        fh.write('"postures":[\n')
        fh.write(",\n".join(fmt(r) for r in records))
        fh.write("\n]\n}\n")
    os.replace(tmp, dest)
    print(f"muscle_equilibrium.py: {key}: {len(records)} records ({N_POSTURES} postures x "
          f"static/moving) x {len(ACTIVATIONS)} activations x {len(o.muscles)} muscles, "
          f"{failures} equilibrium failures, {elapsed:.1f} s, "
          f"{os.path.getsize(dest) / 1e6:.2f} MB -> {os.path.relpath(dest, REPO)}", file=sys.stderr)


def check_inputs(key):
    """Cheap check (no OpenSim run): the committed output was made from this model file, seed,
    counts and OpenSim version. Returns a list of mismatches."""
    dest = os.path.join(OUT, f"{key}.json")
    path = os.path.join(MODELS_DIR, MODELS[key])
    if not os.path.exists(path):
        print(f"SKIPPED: {path} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return []
    if not os.path.exists(dest):
        return [f"{os.path.relpath(dest, REPO)} missing"]
    with open(dest) as fh:
        gen = json.load(fh)["generator"]
    bad = []
    if gen["model_sha256"] != sha256(path):
        bad.append(f"{key}: model file changed (sha256 differs from the committed output)")
    for k, want in (("seed", SEED), ("postures", N_POSTURES), ("activations", ACTIVATIONS),
                    ("moving_speed_max", U_MAX), ("moving_fiber_length_offset", LCE_OFFSET),
                    ("opensim_version", osim.GetVersion())):
        if gen[k] != want:
            bad.append(f"{key}: {k} {gen[k]!r} in output, {want!r} here")
    return bad


def main():
    args = sys.argv[1:]
    checking = "--check-inputs" in args
    args = [a for a in args if a != "--check-inputs"]
    which = args[0] if args else "all"
    keys = list(MODELS) if which == "all" else [which]
    for k in keys:
        if k not in MODELS:
            sys.exit(f"unknown model {k!r}; use one of {list(MODELS)} or all")
    if checking:
        bad = [b for k in keys for b in check_inputs(k)]
        for b in bad:
            print(f"muscle_equilibrium.py --check-inputs: {b}", file=sys.stderr)
        if bad:
            sys.exit("regenerate with tools/oracle/muscle_equilibrium.py and commit the result")
        print(f"muscle_equilibrium.py --check-inputs: {', '.join(keys)} match", file=sys.stderr)
        return
    for k in keys:
        run(k)


if __name__ == "__main__":
    main()
