#!/usr/bin/env python3
"""OpenSim 4.6 kinematics oracle: postures, body poses, muscle path lengths, lengthening
speeds, moment arms and wrap activity for ARMS and MoBL.

For each model (fixed seed) it builds a list of postures:
  * "default":     every coordinate at its default value;
  * "sweep":       one independent coordinate at 0, 1/4, 1/2, 3/4, 1 of its (sampling) range,
                   the others at default (range ends put couplers at their ends);
  * "wrap_switch": pairs of postures bracketing a point of a sweep where some muscle's set of
                   active wrap objects changes (found on a 17-point sweep, bisected 10 times:
                   the pair is closer than range/16/1024); they sit on both sides of a switch,
                   so a comparison there is sensitive to the switch decision itself;
  * "random":      every independent coordinate uniform in its sampling range.
Independent coordinates are set, then `model.assemble(state)` makes the dependent (coupled)
coordinates follow; the q recorded are the values after assembly. Speeds: independent u
uniform in [-1, 1] (rad/s or m/s); dependent u = scale_factor * f'(q_indep) * u_indep from the
CoordinateCouplerConstraint function, checked by Simbody's velocity constraint error
(`uerr_max` in each posture).
Sampling range = the coordinate's range, clipped to [-pi, pi] (rotational) or [-0.5, 0.5] m
(translational) where the range is wider (MoBL's ground-thorax joint has +-2 pi, +-100 m).

Per posture it records q, u (coordinate-set order), every body's origin in ground and
rotation matrix (row-major, ground <- body), every muscle's path length (m) and lengthening
speed (m/s), every moment arm (m, or dimensionless for translational coordinates) with
|ma| > 1e-12 as [muscle index, coordinate index, value] for every muscle x non-locked
coordinate (dependent coordinates included, as OpenSim returns them), and per muscle the
number of points of getCurrentPath and which of its PathWraps are active.
Per posture, `implausible_lengths` lists muscles whose length exceeds IMPLAUSIBLE_RATIO x its
default-posture length by more than IMPLAUSIBLE_EXCESS m: in MoBL, OpenSim's wrapping fails at
some postures (TMIN up to ~38 m, ECRL 0.85 m at wrist flexion -70 deg); the numbers are
recorded as OpenSim returns them, the flag only helps a comparison to set them aside.
Per muscle, the header's `structural_coordinates` are the coordinates that can change its length
(tree joints between its bodies, Conditional/MovingPathPoint coordinates, closed under couplers);
OpenSim's computeMomentArm also returns nonzero values outside that set (MoBL thorax r_x/r_y/r_z,
dependent coordinates), which a kinematic -dL/dq would not.

Output: tests/reference/kinematics/<model>.json, one posture per line, floats by repr.
The header records the model file's sha256, seed, counts and sampling ranges.

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/kinematics.py [arms|mobl|all] [--check-inputs]
      (--check-inputs: only verify, in about a second, that the committed outputs were made from
      the current model files, seed, posture counts and OpenSim version; exit 1 if not)
Env:  HANDSIM_SHARED_MODELS (default <repo>/../shared/models)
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
OUT = os.path.join(REPO, "tests", "reference", "kinematics")
MODELS_DIR = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models"))

SEED = 20261213
MA_THRESHOLD = 1e-12
SWEEP_FRACTIONS = [0.0, 0.25, 0.5, 0.75, 1.0]
SWITCH_SCAN_POINTS = 17
SWITCH_BISECTIONS = 10
MAX_SWITCH_PAIRS = 30
# advisory flag for OpenSim wrap failures: L > IMPLAUSIBLE_RATIO * L_default and L - L_default > IMPLAUSIBLE_EXCESS
IMPLAUSIBLE_RATIO = 2.5
IMPLAUSIBLE_EXCESS = 0.1

MODELS = {
    "arms": {"file": "arms/Hand_Wrist_Model_for_development.osim", "postures": 300},
    "mobl": {"file": "mobl/MOBL_ARMS_41.osim", "postures": 200},
}

MOTION = {1: "rotational", 2: "translational", 3: "coupled"}


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


class Oracle:
    def __init__(self, key):
        self.key = key
        self.path = os.path.join(MODELS_DIR, MODELS[key]["file"])
        self.model = osim.Model(self.path)
        self.state = self.model.initSystem()
        m = self.model
        cs = m.getCoordinateSet()
        self.coords = [cs.get(i) for i in range(cs.getSize())]
        self.cindex = {c.getName(): i for i, c in enumerate(self.coords)}
        # Couplers: dependent coordinate -> (independent coordinate names, function, scale)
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
        self.dependent = {d for d, _, _, _ in self.couplers}
        self.locked = {c.getName() for c in self.coords if c.getDefaultLocked()}
        self.independent = [
            i for i, c in enumerate(self.coords)
            if c.getName() not in self.dependent and c.getName() not in self.locked
        ]
        self.ranges = []
        for c in self.coords:
            lo, hi = c.getRangeMin(), c.getRangeMax()
            lim = 0.5 if c.getMotionType() == 2 else math.pi
            self.ranges.append((max(lo, -lim), min(hi, lim)))
        bs = m.getBodySet()
        self.bodies = [bs.get(i) for i in range(bs.getSize())]
        ms = m.getMuscles()
        self.muscles = [ms.get(i) for i in range(ms.getSize())]
        self.paths = [mu.getGeometryPath() for mu in self.muscles]
        self.wraps = []
        for p in self.paths:
            ws = p.getWrapSet()
            self.wraps.append([ws.get(k).getWrapObject().getName() for k in range(ws.getSize())])
        self.ma_coords = [i for i, c in enumerate(self.coords) if c.getName() not in self.locked]
        self.only_couplers = all(
            osim.CoordinateCouplerConstraint.safeDownCast(ct.get(i)) is not None
            for i in range(ct.getSize())
        )
        self.structural = [self.structural_coordinates(k) for k in range(len(self.paths))]
        self.model.realizeVelocity(self.state)
        self.default_lengths = [p.getLength(self.state) for p in self.paths]

    # -- which coordinates can move a path ------------------------------------------------
    def structural_coordinates(self, k):
        """Indices of the coordinates that can change the length of path k (recorded in the
        header so that moment arms OpenSim reports outside this set can be told apart).

        A path's length depends only on the relative poses of the bodies its points and wrap
        objects are fixed to, so only the joints of the tree between those bodies matter (a
        joint above their common ancestor moves them all rigidly), plus coordinates that
        Conditional/MovingPathPoints read directly, closed under the coordinate couplers
        (MomentArmSolver moves coupled coordinates together). Other constraint types: every
        coordinate. Moment arms are nevertheless computed for every coordinate."""
        if not self.only_couplers:
            return list(self.ma_coords)
        p = self.paths[k]
        bodies, names = set(), set()
        pps = p.getPathPointSet()
        for i in range(pps.getSize()):
            pt = pps.get(i)
            bodies.add(pt.getParentFrame().findBaseFrame().getAbsolutePathString())
            cpp = osim.ConditionalPathPoint.safeDownCast(pt)
            if cpp is not None:
                names.add(cpp.getCoordinate().getName())
            mpp = osim.MovingPathPoint.safeDownCast(pt)
            if mpp is not None:
                for has, get in ((mpp.hasXCoordinate, mpp.getXCoordinate),
                                 (mpp.hasYCoordinate, mpp.getYCoordinate),
                                 (mpp.hasZCoordinate, mpp.getZCoordinate)):
                    if has():
                        names.add(get().getName())
        ws = p.getWrapSet()
        for i in range(ws.getSize()):
            bodies.add(ws.get(i).getWrapObject().getFrame().findBaseFrame().getAbsolutePathString())
        # chains body -> ground as lists of (body, joint) edges
        parent = self.parent_edges()
        chains = []
        for b in bodies:
            chain, cur = [], b
            while cur in parent:
                pb, j = parent[cur]
                chain.append((cur, j))
                cur = pb
            chains.append(chain)
        # joints below the common ancestor = edges not shared by all chains
        edge_sets = [set(c) for c in chains]
        common = set.intersection(*edge_sets) if edge_sets else set()
        for es in edge_sets:
            for _, j in es - common:
                for ci in range(j.numCoordinates()):
                    names.add(j.get_coordinates(ci).getName())
        # close under couplers
        changed = True
        while changed:
            changed = False
            for dep, ind, _, _ in self.couplers:
                group = {dep, *ind}
                if group & names and not group <= names:
                    names |= group
                    changed = True
        return [i for i in self.ma_coords if self.coords[i].getName() in names]

    def parent_edges(self):
        if not hasattr(self, "_parent"):
            self._parent = {}
            js = self.model.getJointSet()
            for i in range(js.getSize()):
                j = js.get(i)
                child = j.getChildFrame().findBaseFrame().getAbsolutePathString()
                par = j.getParentFrame().findBaseFrame().getAbsolutePathString()
                self._parent[child] = (par, j)
        return self._parent

    # -- setting a posture ------------------------------------------------------------
    def set_posture(self, qind, uind):
        """qind/uind: dict coordinate index -> value for independent coordinates."""
        s = self.state
        for i, c in enumerate(self.coords):
            if i in qind:
                c.setValue(s, qind[i], False)
        self.model.assemble(s)
        for i, c in enumerate(self.coords):
            c.setSpeedValue(s, uind.get(i, 0.0) if i in self.independent else 0.0)
        # dependent speeds from the coupler functions (chain rule)
        for dep, names, fn, scale in self.couplers:
            x = osim.Vector(len(names), 0.0)
            for k, n in enumerate(names):
                x.set(k, self.coords[self.cindex[n]].getValue(s))
            udep = 0.0
            for k, n in enumerate(names):
                order = osim.StdVectorInt()
                order.append(k)
                udep += scale * fn.calcDerivative(order, x) * self.coords[self.cindex[n]].getSpeedValue(s)
            self.coords[self.cindex[dep]].setSpeedValue(s, udep)
        self.model.realizeVelocity(s)

    def wrap_signature(self):
        sig = []
        for k, p in enumerate(self.paths):
            sig.append(self.active_wraps(k, p.getCurrentPath(self.state)))
        return tuple(sig)

    def active_wraps(self, k, cp):
        active = []
        for j in range(cp.getSize()):
            w = osim.PathWrapPoint.safeDownCast(cp.get(j))
            if w is not None:
                wi = self.wraps[k].index(w.getWrapObject().getName())
                if wi not in active:
                    active.append(wi)
        return tuple(active)

    # -- recording --------------------------------------------------------------------
    def record(self, kind):
        s = self.state
        q = [c.getValue(s) for c in self.coords]
        u = [c.getSpeedValue(s) for c in self.coords]
        uerr = s.getUErr()
        uerr_max = max([abs(uerr.get(i)) for i in range(uerr.size())] + [0.0])
        body_p, body_R = [], []
        for b in self.bodies:
            X = b.getTransformInGround(s)
            p = X.p()
            R = X.R().asMat33()
            body_p.append([p.get(i) for i in range(3)])
            body_R.append([R.get(i, j) for i in range(3) for j in range(3)])
        lengths, speeds, path_info, mas = [], [], [], []
        for k, p in enumerate(self.paths):
            lengths.append(p.getLength(s))
            speeds.append(p.getLengtheningSpeed(s))
            cp = p.getCurrentPath(s)
            path_info.append([cp.getSize(), list(self.active_wraps(k, cp))])
        for k, p in enumerate(self.paths):
            for ci in self.ma_coords:
                ma = p.computeMomentArm(s, self.coords[ci])
                if abs(ma) > MA_THRESHOLD:
                    mas.append([k, ci, ma])
        implausible = [
            k for k, L in enumerate(lengths)
            if L > IMPLAUSIBLE_RATIO * self.default_lengths[k]
            and L - self.default_lengths[k] > IMPLAUSIBLE_EXCESS
        ]
        return {
            "kind": kind,
            "implausible_lengths": implausible,
            "q": q,
            "u": u,
            "uerr_max": uerr_max,
            "body_p": body_p,
            "body_R": body_R,
            "length": lengths,
            "lengthening_speed": speeds,
            "moment_arms": mas,
            "path": path_info,
        }

    # -- posture list -----------------------------------------------------------------
    def defaults(self):
        return {i: self.coords[i].getDefaultValue() for i in self.independent}

    def postures(self, rng):
        n_total = MODELS[self.key]["postures"]
        out = [("default", self.defaults())]
        for i in self.independent:
            lo, hi = self.ranges[i]
            for f in SWEEP_FRACTIONS:
                q = self.defaults()
                q[i] = lo + f * (hi - lo)
                out.append(("sweep", q))
        # wrap switches along single-coordinate sweeps
        pairs = []
        zero_u = {}
        for i in self.independent:
            lo, hi = self.ranges[i]
            xs = [lo + (hi - lo) * k / (SWITCH_SCAN_POINTS - 1) for k in range(SWITCH_SCAN_POINTS)]
            sigs = []
            for x in xs:
                q = self.defaults()
                q[i] = x
                self.set_posture(q, zero_u)
                sigs.append(self.wrap_signature())
            for k in range(len(xs) - 1):
                if sigs[k] == sigs[k + 1]:
                    continue
                a, b, sa = xs[k], xs[k + 1], sigs[k]
                for _ in range(SWITCH_BISECTIONS):
                    mid = 0.5 * (a + b)
                    q = self.defaults()
                    q[i] = mid
                    self.set_posture(q, zero_u)
                    if self.wrap_signature() == sa:
                        a = mid
                    else:
                        b = mid
                pairs.append((i, a, b))
        # keep at most MAX_SWITCH_PAIRS, spread over the list deterministically
        if len(pairs) > MAX_SWITCH_PAIRS:
            step = len(pairs) / MAX_SWITCH_PAIRS
            pairs = [pairs[int(k * step)] for k in range(MAX_SWITCH_PAIRS)]
        for i, a, b in pairs:
            for x in (a, b):
                q = self.defaults()
                q[i] = x
                out.append(("wrap_switch", q))
        while len(out) < n_total:
            q = {i: rng.uniform(*self.ranges[i]) for i in self.independent}
            out.append(("random", q))
        return out, len(pairs)


def fmt(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)


def run(key):
    t0 = time.time()
    o = Oracle(key)
    rng = random.Random(f"{SEED}-{key}")
    postures, n_pairs = o.postures(rng)
    t_plan = time.time() - t0
    records = []
    for kind, q in postures:
        u = {i: rng.uniform(-1.0, 1.0) for i in o.independent}
        o.set_posture(q, u)
        records.append(o.record(kind))
    elapsed = time.time() - t0
    counts = {}
    for r in records:
        counts[r["kind"]] = counts.get(r["kind"], 0) + 1
    header = {
        "generator": {
            "script": "tools/oracle/kinematics.py",
            "opensim_version": osim.GetVersion(),
            "model_file": MODELS[key]["file"],
            "model_sha256": sha256(o.path),
            "seed": SEED,
            "counts": counts,
            "moment_arm_threshold": MA_THRESHOLD,
            "sweep_fractions": SWEEP_FRACTIONS,
            "switch_scan_points": SWITCH_SCAN_POINTS,
            "switch_bisections": SWITCH_BISECTIONS,
            "implausible_length_rule": {"ratio": IMPLAUSIBLE_RATIO, "excess_m": IMPLAUSIBLE_EXCESS},
        },
        "coordinates": [
            {
                "name": c.getName(),
                "path": c.getAbsolutePathString(),
                "motion_type": MOTION.get(c.getMotionType(), str(c.getMotionType())),
                "dependent": c.getName() in o.dependent,
                "locked": c.getName() in o.locked,
                "range": [c.getRangeMin(), c.getRangeMax()],
                "sample_range": list(o.ranges[i]),
                "default_value": c.getDefaultValue(),
            }
            for i, c in enumerate(o.coords)
        ],
        "couplers": [
            {"dependent": d, "independent": n, "scale_factor": sc} for d, n, _, sc in o.couplers
        ],
        "bodies": [b.getName() for b in o.bodies],
        "muscles": [
            {
                "name": mu.getName(),
                "path": mu.getAbsolutePathString(),
                "wraps": o.wraps[k],
                "structural_coordinates": o.structural[k],
                "length_at_default": o.default_lengths[k],
            }
            for k, mu in enumerate(o.muscles)
        ],
        "moment_arm_coordinates": o.ma_coords,
    }
    os.makedirs(OUT, exist_ok=True)
    dest = os.path.join(OUT, f"{key}.json")
    tmp = dest + ".tmp"
    with open(tmp, "w") as f:
        f.write("{\n")
        for k in sorted(header):
            f.write(f"{json.dumps(k)}:{fmt(header[k])},\n")
        f.write('"postures":[\n')
        f.write(",\n".join(fmt(r) for r in records))
        f.write("\n]\n}\n")
    os.replace(tmp, dest)
    size = os.path.getsize(dest)
    print(f"kinematics.py: {key}: {len(records)} postures {counts}, {n_pairs} wrap-switch pairs, "
          f"planning {t_plan:.1f} s, total {elapsed:.1f} s, {size / 1e6:.2f} MB -> "
          f"{os.path.relpath(dest, REPO)}", file=sys.stderr)


def check_inputs(key):
    """Cheap check (no OpenSim run): the committed output was made from this model file, seed
    and posture count. Returns a list of mismatches."""
    dest = os.path.join(OUT, f"{key}.json")
    if not os.path.exists(dest):
        return [f"{os.path.relpath(dest, REPO)} missing"]
    with open(dest) as f:
        gen = json.load(f)["generator"]
    path = os.path.join(MODELS_DIR, MODELS[key]["file"])
    bad = []
    if not os.path.exists(path):
        print(f"SKIPPED: {path} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return bad
    if gen["model_sha256"] != sha256(path):
        bad.append(f"{key}: model file changed (sha256 differs from the committed output)")
    if gen["seed"] != SEED:
        bad.append(f"{key}: seed {gen['seed']} in output, {SEED} in script")
    if sum(gen["counts"].values()) != MODELS[key]["postures"]:
        bad.append(f"{key}: {sum(gen['counts'].values())} postures in output, "
                   f"{MODELS[key]['postures']} in script")
    if gen["opensim_version"] != osim.GetVersion():
        bad.append(f"{key}: made with OpenSim {gen['opensim_version']}, this is {osim.GetVersion()}")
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
            print(f"kinematics.py --check-inputs: {b}", file=sys.stderr)
        if bad:
            sys.exit("regenerate with tools/oracle/kinematics.py and commit the result")
        print(f"kinematics.py --check-inputs: {', '.join(keys)} match", file=sys.stderr)
        return
    for k in keys:
        run(k)


if __name__ == "__main__":
    main()
