#!/usr/bin/env python3
"""OpenSim 4.6 oracle for handsim's WrapEllipsoid port.

Run with ``${HANDSIM_PYTHON:-python3} tools/oracle/wrap_ellipsoid_cases.py`` from the
repository root. Writes ``tests/reference/wrap/ellipsoid_cases.json`` (synthetic models) and
``tests/reference/wrap/ellipsoid_models.json`` (the real ARMS and MoBL muscles' ellipsoid wraps
at seeded poses; models from ``HANDSIM_SHARED_MODELS``, default ``../shared/models``; skipped
with a message if absent). Optional arguments
``OUT SEED PLACEMENTS`` write a larger sweep elsewhere (the Rust test reads it from
``HANDSIM_ELLIPSOID_CASES``).

For every (dimensions, quadrant) configuration a tiny model is built: ground carries one
WrapEllipsoid (seeded translation and xyz_body_rotation); two bodies hang from ground on
FreeJoints; three PathActuators (methods hybrid, midpoint, axial) each run from the origin of
body A to the origin of body B and wrap over the ellipsoid. Each end point is placed by setting
the FreeJoint translations, so the path points are known exactly in ground. For each placement
we record, per method, OpenSim's total path length and the PathWrapPoint locations, plus the
two path end points, all converted into the ellipsoid's own frame with the wrap object's own
SimTK transform (the same ``shiftBaseStationToFrame`` OpenSim's ``wrapPathSegment`` uses).

Placements (in units of the semi-axes, before the pose is applied; seeded, deterministic):
  * "through": a chord through an interior point (mandatory wrap),
  * "graze": a chord through a point just inside/outside the surface (near-tangent),
  * "clear": a chord whose closest point is well outside (no wrap),
  * "inside": one end point inside the ellipsoid (insideRadius),
  * "axis": chords lying in coordinate planes (exercises the special-case branches),
  * "radial": both end points on one ray from the centre (collinear, no wrap),
  * "onsurface": p1 on the surface (within OpenSim's 1e-4 tolerance), chord through the body.
"""

import json
import math
import os
import random
import sys

import opensim as osim

DIMENSIONS = [
    ("sphere", (0.02, 0.02, 0.02)),
    ("FDS", (0.025, 0.013, 0.012)),
    ("EDM", (0.018, 0.014, 0.008)),
    ("Elbow_BIC_BRD", (0.015, 0.015, 0.1)),
    ("Thorax", (0.1, 0.135, 0.08)),
    ("5thmcp", (0.005, 0.005, 0.0065)),
    ("DELT1hh", (0.03, 0.1, 0.05)),
]
QUADRANTS = ["all", "+x", "-x", "+y", "-y", "+z", "-z"]
METHODS = ["hybrid", "midpoint", "axial"]
PLACEMENTS_PER_CONFIG = 24


def fmt(x):
    """Float with 17 significant digits (round-trips exactly)."""
    return float("%.17g" % x)


def vec(v):
    return [fmt(v[0]), fmt(v[1]), fmt(v[2])]


def unit(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in v))
        if 0.1 < n <= 1.0:
            return [c / n for c in v]


def placement(rng, kind, dims):
    """Two end points in the ellipsoid frame for one placement kind."""
    a = dims
    amax = max(a)
    d = unit(rng)
    if kind == "axis":
        axis = rng.randrange(3)
        d[axis] = 0.0
        n = math.sqrt(sum(c * c for c in d))
        d = [c / n for c in d]
    if kind in ("through", "axis"):
        s = rng.uniform(0.0, 0.85)
    elif kind == "graze":
        s = rng.uniform(0.97, 1.03)
    elif kind == "clear":
        s = rng.uniform(1.15, 2.0)
    else:
        s = rng.uniform(0.0, 0.6)
    # centre point q: a random direction scaled onto the ellipsoid surface, times s
    u = unit(rng)
    if kind == "axis":
        u[axis] = 0.0 if rng.random() < 0.5 else rng.uniform(-0.5, 0.5)
    # make q = s * surface point in direction u
    k = 1.0 / math.sqrt(sum((u[i] / a[i]) ** 2 for i in range(3)) or 1.0)
    q = [s * k * u[i] for i in range(3)]
    if kind == "graze":
        # move the chord off the surface point along a tangent direction
        nrm = [q[i] / a[i] ** 2 for i in range(3)]
        dot = sum(nrm[i] * d[i] for i in range(3)) / sum(c * c for c in nrm)
        d = [d[i] - dot * nrm[i] for i in range(3)]
        n = math.sqrt(sum(c * c for c in d))
        d = [c / n for c in d]
    s1 = rng.uniform(1.3, 4.0) * amax
    s2 = rng.uniform(1.3, 4.0) * amax
    if kind == "radial":
        p1 = [q[i] * 0.0 + u[i] * k * rng.uniform(1.2, 2.0) for i in range(3)]
        p2 = [u[i] * k * rng.uniform(2.2, 4.0) for i in range(3)]
        return p1, p2
    p1 = [q[i] - s1 * d[i] for i in range(3)]
    p2 = [q[i] + s2 * d[i] for i in range(3)]
    if kind == "inside":
        p1 = [q[i] + 0.3 * s * d[i] * min(a) for i in range(3)]
    if kind == "onsurface":
        # p1 on the surface (|residual| < 1e-4 after scaling), the chord through the interior
        w = unit(rng)
        kw = 1.0 / math.sqrt(sum((w[i] / a[i]) ** 2 for i in range(3)))
        p1 = [w[i] * kw * (1.0 + rng.uniform(-2e-5, 2e-5)) for i in range(3)]
        p2 = [-p1[i] * rng.uniform(1.5, 3.0) + q[i] for i in range(3)]
    return p1, p2


KINDS = ["through", "through", "through", "through", "graze", "graze", "graze",
         "clear", "inside", "axis", "axis", "radial", "through", "through", "through",
         "through", "graze", "graze", "graze", "onsurface", "axis", "axis", "through",
         "graze"]


def build_model(name, dims, quadrant, trans, rot):
    """Ground carrying the ellipsoid (pose trans, rot), two free bodies, one PathActuator per
    method from body A's origin to body B's origin over the ellipsoid."""
    model = osim.Model()
    model.setName("ell_" + name)
    model.setGravity(osim.Vec3(0, 0, 0))
    ground = model.updGround()
    ell = osim.WrapEllipsoid()
    ell.setName("ell")
    ell.set_dimensions(osim.Vec3(*dims))
    ell.set_translation(osim.Vec3(*trans))
    ell.set_xyz_body_rotation(osim.Vec3(*rot))
    ell.set_quadrant(quadrant)
    ground.addWrapObject(ell)
    bodies = []
    for bname in ("A", "B"):
        b = osim.Body(bname, 1.0, osim.Vec3(0), osim.Inertia(1, 1, 1))
        j = osim.FreeJoint("j" + bname, ground, b)
        model.addBody(b)
        model.addJoint(j)
        bodies.append(b)
    acts = []
    for method in METHODS:
        act = osim.PathActuator()
        act.setName("act_" + method)
        act.addNewPathPoint("p1", bodies[0], osim.Vec3(0))
        act.addNewPathPoint("p2", bodies[1], osim.Vec3(0))
        model.addForce(act)
        path = act.updGeometryPath()
        path.addPathWrap(ell)
        path.updWrapSet().get(0).set_method(method)
        acts.append(act)
    state = model.initSystem()
    return model, state, acts


def evaluate(model, state, acts, pe1, pe2):
    """Places the two end points (ellipsoid frame) and returns, per method, OpenSim's results:
    (method, end points as wrapPathSegment sees them, length, wrap points, surface length)."""
    ell = model.getGround().getWrapObject("ell")
    pose = ell.getTransform()
    coords = model.getCoordinateSet()
    pg = [pose.shiftFrameStationToBase(osim.Vec3(*p)) for p in (pe1, pe2)]
    for bname, g in zip(("A", "B"), pg):
        for k in range(3):
            coords.get("j%s_coord_%d" % (bname, k + 3)).setValue(state, g[k], False)
    model.realizePosition(state)
    # end points as OpenSim's wrapPathSegment sees them
    pw = [pose.shiftBaseStationToFrame(g) for g in pg]
    out = []
    for method, act in zip(METHODS, acts):
        path = act.getGeometryPath()
        length = act.getLength(state)
        cur = path.getCurrentPath(state)
        wraps = []
        wrap_len = None
        for i in range(cur.getSize()):
            wp = osim.PathWrapPoint.safeDownCast(cur.get(i))
            if wp is not None:
                wraps.append(vec(pose.shiftBaseStationToFrame(wp.getLocation(state))))
                if len(wraps) == 2:
                    wrap_len = wp.getWrapLength(state)
        out.append((method, pw, length, wraps, wrap_len))
    return out


def record(config, dims, quadrant, kind, trans, rot, result):
    method, pw, length, wraps, wrap_len = result
    case = {
        "config": config,
        "dimensions": [fmt(x) for x in dims],
        "quadrant": quadrant,
        "method": method,
        "kind": kind,
        "translation": [fmt(x) for x in trans],
        "xyz_body_rotation": [fmt(x) for x in rot],
        "p1": vec(pw[0]),
        "p2": vec(pw[1]),
        "length": fmt(length),
        "wrapped": len(wraps) == 2,
    }
    if len(wraps) == 2:
        case["r1"] = wraps[0]
        case["r2"] = wraps[1]
        case["wrap_length"] = fmt(wrap_len)
    return case


def write_cases(out_path, cases):
    """One case per line: small diffs, modest size."""
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    with open(out_path, "w") as f:
        head = {
            "generator": "tools/oracle/wrap_ellipsoid_cases.py",
            "opensim_version": osim.__version__,
            "units": "metres; p1, p2, r1, r2 in the ellipsoid's own frame",
        }
        f.write(json.dumps(head, sort_keys=True)[:-1] + ', "cases": [\n')
        for i, c in enumerate(cases):
            sep = ",\n" if i + 1 < len(cases) else "\n"
            f.write(json.dumps(c, sort_keys=True, separators=(",", ":")) + sep)
        f.write("]}\n")
    print("wrote %d cases to %s" % (len(cases), out_path))


def main():
    # optional: output path, seed, placements per configuration (for larger local sweeps)
    out_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        "tests", "reference", "wrap", "ellipsoid_cases.json")
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 20260613
    per_config = int(sys.argv[3]) if len(sys.argv) > 3 else PLACEMENTS_PER_CONFIG
    rng = random.Random(seed)
    cases = []
    for dname, dims in DIMENSIONS:
        for quadrant in QUADRANTS:
            amax = max(dims)
            trans = [rng.uniform(-0.5, 0.5) * amax for _ in range(3)]
            rot = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
            model, state, acts = build_model(dname, dims, quadrant, trans, rot)
            for n in range(per_config):
                kind = KINDS[n % len(KINDS)]
                pe1, pe2 = placement(rng, kind, dims)
                for result in evaluate(model, state, acts, pe1, pe2):
                    cases.append(record(dname, dims, quadrant, kind, trans, rot, result))
    write_cases(out_path, cases)


MODEL_FILES = [
    ("ARMS", os.path.join("arms", "Hand_Wrist_Model_for_development.osim")),
    ("MoBL", os.path.join("mobl", "MOBL_ARMS_41.osim")),
]
POSES_PER_MODEL = 40
SEGMENTS_PER_OBJECT = 40


def model_cases(out_path):
    """Realistic segments: the real ARMS and MoBL muscles over their WrapEllipsoids.

    At seeded random poses (coordinates uniform in their ranges, constraints not enforced), every
    consecutive pair of ordinary (non-wrap) points of a muscle that has a PathWrap over a
    WrapEllipsoid is expressed in that ellipsoid's frame (the SimTK calls wrapPathSegment uses);
    segments passing within 1.3 max semi-axes of the centre are kept (at most SEGMENTS_PER_OBJECT
    per object). Each is then evaluated, for all three methods, in a tiny model holding a copy
    of that ellipsoid (dimensions, quadrant) at the identity pose, like the synthetic cases.
    """
    root = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join("..", "shared", "models"))
    rng = random.Random(4242)
    groups = {}  # (model, object) -> (dims, quadrant, [(muscle, pose, p1, p2)])
    for mname, rel in MODEL_FILES:
        fpath = os.path.join(root, rel)
        if not os.path.exists(fpath):
            print("SKIPPED: %s not found (set HANDSIM_SHARED_MODELS)" % fpath)
            return
        model = osim.Model(fpath)
        state = model.initSystem()
        coords = model.getCoordinateSet()
        muscles = model.getMuscles()
        for pose in range(POSES_PER_MODEL):
            for i in range(coords.getSize()):
                c = coords.get(i)
                if c.getDefaultLocked():
                    continue
                lo, hi = c.getRangeMin(), c.getRangeMax()
                c.setValue(state, lo + (hi - lo) * rng.random(), False)
            model.realizePosition(state)
            for k in range(muscles.getSize()):
                mus = muscles.get(k)
                path = mus.getGeometryPath()
                wset = path.getWrapSet()
                cur = path.getCurrentPath(state)
                pts = [cur.get(i) for i in range(cur.getSize())
                       if osim.PathWrapPoint.safeDownCast(cur.get(i)) is None]
                for j in range(wset.getSize()):
                    ell = osim.WrapEllipsoid.safeDownCast(wset.get(j).getWrapObject())
                    if ell is None:
                        continue
                    key = (mname, ell.getName())
                    d = ell.get_dimensions()
                    dims = (d[0], d[1], d[2])
                    if key not in groups:
                        groups[key] = (dims, ell.get_quadrant(), [])
                    segs = groups[key][2]
                    pose_t = ell.getTransform()
                    frame = ell.getFrame()
                    ends = []
                    for pt in pts:
                        g = pt.getParentFrame().findStationLocationInAnotherFrame(
                            state, pt.getLocation(state), frame)
                        e = pose_t.shiftBaseStationToFrame(g)
                        ends.append([e[0], e[1], e[2]])
                    for a_, b_ in zip(ends[:-1], ends[1:]):
                        if len(segs) >= SEGMENTS_PER_OBJECT:
                            break
                        if segment_distance(a_, b_) < 1.3 * max(dims):
                            segs.append((mus.getName(), pose, a_, b_))
    cases = []
    for (mname, oname), (dims, quadrant, segs) in sorted(groups.items()):
        model, state, acts = build_model(oname, dims, quadrant, (0, 0, 0), (0, 0, 0))
        for muscle, pose, p1, p2 in segs:
            for result in evaluate(model, state, acts, p1, p2):
                cases.append(record("%s:%s" % (mname, oname), dims, quadrant,
                                    "%s@pose%d" % (muscle, pose), (0, 0, 0), (0, 0, 0),
                                    result))
    write_cases(out_path, cases)


def segment_distance(p, q):
    """Distance from the origin to the segment p-q."""
    d = [q[i] - p[i] for i in range(3)]
    dd = sum(c * c for c in d)
    t = 0.0 if dd == 0 else max(0.0, min(1.0, -sum(p[i] * d[i] for i in range(3)) / dd))
    return math.sqrt(sum((p[i] + t * d[i]) ** 2 for i in range(3)))


if __name__ == "__main__":
    main()
    if len(sys.argv) <= 1:
        model_cases(os.path.join("tests", "reference", "wrap", "ellipsoid_models.json"))
