"""OpenSim 4.6 reference cases for path wrapping over cylinders, spheres and tori, and for
paths with two PathWraps (refinement, multi-pass iteration, order swap).

Each case is a tiny model built here: ground plus two bodies on FreeJoints ("b1", "b2"), one
PathActuator whose path has points on ground / b1 / b2, and one or two wrap objects on ground or
b1 with random size, pose and quadrant. The bodies are posed and given speeds through their
FreeJoint coordinates; the case records what a path evaluator needs as input (body poses and
spatial velocities in ground, the path definition) and OpenSim's answers: getLength,
getLengtheningSpeed and getCurrentPath (each point's body and location in that body, plus the
wrap length stored on the second wrap point).

Body indices: 0 = ground, 1 = b1, 2 = b2.

usage (from the repository root): ${HANDSIM_PYTHON:-python3} tools/oracle/wrap_cases.py
writes tests/reference/wrap/:
  cylinder.json, sphere.json, torus.json   one wrap object (random + hand-made special cases)
  multi.json, multi_ellipsoid.json         two or three PathWraps (refinement, passes, swap,
                                           conditional/moving points, ranges)
  multi_moment_arm.json                    PinJoint model: OpenSim computeMomentArm
  multi_models_{arms,mobl}.json            every muscle path of the shared ARMS / MoBL models
                                           at 12 postures (skipped if the models are absent;
                                           HANDSIM_SHARED_MODELS, default ../shared/models)
Runtime ≈ 10 s.
"""
import json
import math
import os
import random
import sys

import opensim as osim

# WRAP_CASES_OUT / WRAP_CASES_POSTURES: write elsewhere / use more real-model postures (for a
# larger local check; the committed files use the defaults).
OUT = os.environ.get("WRAP_CASES_OUT", os.path.join("tests", "reference", "wrap"))
MODEL_POSTURES = int(os.environ.get("WRAP_CASES_POSTURES", "12"))
QUADRANTS = ["all", "+x", "-x", "+y", "-y", "+z", "-z"]


def vec(v):
    return [float(v.get(i)) for i in range(3)]


def rand_unit(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if 0.1 < n <= 1:
            return [x / n for x in v]


def rotation_xyz(a):
    """Body-fixed XYZ rotation matrix (rows), R = Rx(a0) Ry(a1) Rz(a2)."""
    r = osim.Rotation()
    r.setRotationToBodyFixedXYZ(osim.Vec3(*a))
    m = r.toMat33()
    return [[m.get(i, j) for j in range(3)] for i in range(3)]


def mat_vec(m, v):
    return [sum(m[i][j] * v[j] for j in range(3)) for i in range(3)]


def mat_t_vec(m, v):
    return [sum(m[j][i] * v[j] for j in range(3)) for i in range(3)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def scale(a, k):
    return [x * k for x in a]


def make_wrap(w):
    kind = w["kind"]
    if kind == "cylinder":
        o = osim.WrapCylinder()
        o.set_radius(w["radius"])
        o.set_length(w["length"])
    elif kind == "sphere":
        o = osim.WrapSphere()
        o.set_radius(w["radius"])
    elif kind == "torus":
        o = osim.WrapTorus()
        o.set_inner_radius(w["inner_radius"])
        o.set_outer_radius(w["outer_radius"])
    elif kind == "ellipsoid":
        o = osim.WrapEllipsoid()
        o.set_dimensions(osim.Vec3(*w["dimensions"]))
    else:
        raise ValueError(kind)
    o.setName(w["name"])
    o.set_xyz_body_rotation(osim.Vec3(*w["xyz_body_rotation"]))
    o.set_translation(osim.Vec3(*w["translation"]))
    o.set_quadrant(w["quadrant"])
    o.set_active(w["active"])
    return o


def run_case(case):
    """Builds the model of `case`, poses it, and adds OpenSim's outputs to `case`."""
    m = osim.Model()
    ground = m.getGround()
    bodies = [ground]
    for name in ("b1", "b2"):
        b = osim.Body(name, 1.0, osim.Vec3(0), osim.Inertia(0.01, 0.01, 0.01))
        m.addBody(b)
        m.addJoint(osim.FreeJoint("j_" + name, ground, b))
        bodies.append(b)
    wrap_objs = []
    for w in case["wrap_objects"]:
        o = make_wrap(w)
        bodies[w["body"]].addWrapObject(o)
        wrap_objs.append(o)
    pa = osim.PathActuator()
    pa.setName("pa")
    m.addForce(pa)
    gp = osim.GeometryPath.safeDownCast(pa.updPath())
    coords = [j.get_coordinates(i) for j in (m.getJointSet().get(0), m.getJointSet().get(1))
              for i in range(6)]
    for k, (lo, hi) in case.get("coordinate_ranges", {}).items():
        coords[int(k)].setRangeMin(lo)
        coords[int(k)].setRangeMax(hi)
    for k, p in enumerate(case["points"]):
        kind = p.get("kind", "fixed")
        if kind == "fixed":
            pa.addNewPathPoint("p%d" % k, bodies[p["body"]], osim.Vec3(*p["location"]))
        elif kind == "conditional":
            cp = osim.ConditionalPathPoint()
            cp.setName("p%d" % k)
            cp.setParentFrame(bodies[p["body"]])
            cp.set_location(osim.Vec3(*p["location"]))
            cp.setCoordinate(coords[p["coordinate"]])
            cp.setRangeMin(p["range"][0])
            cp.setRangeMax(p["range"][1])
            gp.updPathPointSet().adoptAndAppend(cp)
        elif kind == "moving":
            mp = osim.MovingPathPoint()
            mp.setName("p%d" % k)
            mp.setParentFrame(bodies[p["body"]])
            fs = [osim.LinearFunction(a, b) for a, b in p["linear"]]
            mp.set_x_location(fs[0])
            mp.set_y_location(fs[1])
            mp.set_z_location(fs[2])
            c = coords[p["coordinate"]]
            mp.setXCoordinate(c)
            mp.setYCoordinate(c)
            mp.setZCoordinate(c)
            gp.updPathPointSet().adoptAndAppend(mp)
        else:
            raise ValueError(kind)
    for pw in case["path_wraps"]:
        gp.addPathWrap(wrap_objs[pw["wrap_object"]])
    pws = gp.updWrapSet()
    for k, pw in enumerate(case["path_wraps"]):
        w = pws.get(k)
        w.set_range(0, pw["range"][0])
        w.set_range(1, pw["range"][1])
    s = m.initSystem()
    cs = m.getCoordinateSet()
    case["coordinate_ranges_used"] = [[cs.get(k).getRangeMin(), cs.get(k).getRangeMax()]
                                      for k in range(12)]
    # Coordinates: j_b1 (3 rotations, 3 translations), then j_b2.
    for k in range(12):
        cs.get(k).setValue(s, case["q"][k], False)
        cs.get(k).setSpeedValue(s, case["u"][k])
    m.realizeVelocity(s)
    poses, vels = [], []
    for b in bodies:
        X = b.getTransformInGround(s)
        R = X.R().toMat33()
        poses.append({"rotation": [[R.get(i, j) for j in range(3)] for i in range(3)],
                      "translation": vec(X.p())})
        V = b.getVelocityInGround(s)
        vels.append({"angular": vec(V.get(0)), "linear": vec(V.get(1))})
    case["body_poses"] = poses
    case["body_velocities"] = vels
    length = gp.getLength(s)
    cp = gp.getCurrentPath(s)
    pts = []
    for k in range(cp.getSize()):
        p = cp.get(k)
        frame = p.getParentFrame().getName()
        body = {"ground": 0, "b1": 1, "b2": 2}[frame]
        entry = {"body": body, "location": vec(p.getLocation(s)), "name": p.getName()}
        wp = osim.PathWrapPoint.safeDownCast(p)
        if wp is not None:
            entry["wrap_object"] = wp.getWrapObject().getName()
            entry["wrap_length"] = float(wp.getWrapLength(s))
        pts.append(entry)
    case["length"] = float(length)
    case["lengthening_speed"] = float(gp.getLengtheningSpeed(s))
    case["current_path"] = pts
    return case


def free_coords(rng, R_angles, origin):
    return list(R_angles) + list(origin)


def place_body(rng, desired_ground, local):
    """FreeJoint q (3 body-fixed XYZ angles, then origin) so that `local` lands on
    `desired_ground`."""
    ang = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    R = rotation_xyz(ang)
    origin = sub(desired_ground, mat_vec(R, local))
    return ang + origin, R, origin


def random_speeds(rng):
    return [rng.uniform(-2, 2) for _ in range(3)] + [rng.uniform(-0.3, 0.3) for _ in range(3)]


def two_point_case(rng, name, wrap, wrap_on_b1, p1_obj, p2_obj):
    """A path from a ground point to a b2 point passing a wrap object (on ground or b1);
    p1_obj / p2_obj are the end points in the wrap object's own frame."""
    # b1 pose (carries the wrap object if wrap_on_b1).
    b1_ang = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    b1_org = [rng.uniform(-0.05, 0.05) for _ in range(3)]
    Rb1 = rotation_xyz(b1_ang)
    Rw = rotation_xyz(wrap["xyz_body_rotation"])
    tw = wrap["translation"]

    def obj_to_ground(p):
        in_body = add(mat_vec(Rw, p), tw)
        if wrap_on_b1:
            return add(mat_vec(Rb1, in_body), b1_org)
        return in_body

    g1 = obj_to_ground(p1_obj)
    g2 = obj_to_ground(p2_obj)
    local2 = [rng.uniform(-0.03, 0.03) for _ in range(3)]
    q2, _, _ = place_body(rng, g2, local2)
    wrap = dict(wrap)
    wrap["body"] = 1 if wrap_on_b1 else 0
    wrap["name"] = "w0"
    return {
        "name": name,
        "points": [{"body": 0, "location": g1}, {"body": 2, "location": local2}],
        "wrap_objects": [wrap],
        "path_wraps": [{"wrap_object": 0, "method": "hybrid", "range": [-1, -1]}],
        "q": b1_ang + b1_org + q2,
        "u": random_speeds(rng) + random_speeds(rng),
    }


def random_pose(rng):
    return ([rng.uniform(-math.pi, math.pi) for _ in range(3)],
            [rng.uniform(-0.02, 0.02) for _ in range(3)])


def straddling_points(rng, scale_r, axis_z=False):
    """Two end points on roughly opposite sides of the origin, at 1.3–4 radii, with random
    offsets so that some segments miss the object."""
    d = rand_unit(rng)
    if axis_z:
        d[2] *= 0.3
    r1 = rng.uniform(1.3, 4.0) * scale_r
    r2 = rng.uniform(1.3, 4.0) * scale_r
    off = [rng.uniform(-1.2, 1.2) * scale_r for _ in range(3)]
    p1 = add(scale(d, r1), off)
    e = add(scale(d, -1.0), scale(rand_unit(rng), rng.uniform(0.0, 0.8)))
    p2 = add(scale(e, r2), off)
    return p1, p2


def cylinder_cases(rng):
    cases = []
    for k in range(48):
        R = rng.uniform(0.005, 0.03)
        ang, tr = random_pose(rng)
        q = QUADRANTS[k % len(QUADRANTS)]
        wrap = {"kind": "cylinder", "radius": R, "length": rng.uniform(0.02, 0.2),
                "xyz_body_rotation": ang, "translation": tr, "quadrant": q,
                "active": k % 23 != 22}
        p1, p2 = straddling_points(rng, R, axis_z=True)
        if k % 11 == 5:  # an end point inside the radius
            p2 = [0.5 * R, 0.0, p2[2]]
        cases.append(two_point_case(rng, "cylinder_%02d_%s" % (k, q), wrap, k % 3 == 1, p1, p2))
    return cases


def sphere_cases(rng):
    cases = []
    for k in range(36):
        R = rng.uniform(0.005, 0.03)
        ang, tr = random_pose(rng)
        q = QUADRANTS[k % len(QUADRANTS)]
        wrap = {"kind": "sphere", "radius": R, "xyz_body_rotation": ang, "translation": tr,
                "quadrant": q, "active": True}
        p1, p2 = straddling_points(rng, R)
        cases.append(two_point_case(rng, "sphere_%02d_%s" % (k, q), wrap, k % 3 == 1, p1, p2))
    return cases


def torus_cases(rng):
    cases = []
    for k in range(72):
        rin = rng.uniform(0.003, 0.012)
        rout = rng.uniform(0.02, 0.05)
        ang, tr = random_pose(rng)
        q = QUADRANTS[k % len(QUADRANTS)]
        wrap = {"kind": "torus", "inner_radius": rin, "outer_radius": rout,
                "xyz_body_rotation": ang, "translation": tr, "quadrant": q, "active": True}
        # A path through the hole whose chord crosses the plane z = 0 near the tube (mostly
        # through it, so that it must bend round the tube's inner side; sometimes just inside
        # or outside it), in a random direction phi.
        z1 = rng.uniform(0.5, 3.0) * rout
        z2 = -rng.uniform(0.5, 3.0) * rout
        a1 = rng.uniform(-0.5, 0.5) * rout
        x0 = rout + rng.uniform(-2.0, 1.0) * rin
        a2 = a1 + (x0 - a1) * (z1 - z2) / z1
        y1 = rng.uniform(-0.3, 0.3) * rin
        y2 = rng.uniform(-0.3, 0.3) * rin
        if k % 2 == 1:
            z1, z2, a1, a2, y1, y2 = z2, z1, a2, a1, y2, y1
        phi = rng.uniform(-math.pi, math.pi)
        c, sn = math.cos(phi), math.sin(phi)
        p1 = [c * a1 - sn * y1, sn * a1 + c * y1, z1]
        p2 = [c * a2 - sn * y2, sn * a2 + c * y2, z2]
        cases.append(two_point_case(rng, "torus_%02d_%s" % (k, q), wrap, k % 3 == 1, p1, p2))
    return cases


def multi_cases(rng):
    """Two wrap objects (on ground) between a ground point and a b2 point, sometimes with a
    via point on b1 and PathWrap ranges."""
    cases = []
    kinds = [("cylinder", "cylinder"), ("cylinder", "sphere"), ("sphere", "cylinder"),
             ("cylinder", "torus"), ("torus", "cylinder"), ("sphere", "sphere")]
    for k in range(36):
        ka, kb = kinds[k % len(kinds)]
        objs = []
        centres = [[-0.03, 0.0, 0.0], [0.03, rng.uniform(-0.01, 0.01), 0.0]]
        for n, (kind, c) in enumerate(zip((ka, kb), centres)):
            ang = [rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-math.pi, math.pi)]
            tr = add(c, [rng.uniform(-0.005, 0.005) for _ in range(3)])
            w = {"kind": kind, "xyz_body_rotation": ang, "translation": tr, "body": 0,
                 "name": "w%d" % n, "quadrant": rng.choice(["all", "all", "+y", "-y", "+x"]),
                 "active": True}
            if kind == "cylinder":
                w["radius"] = rng.uniform(0.006, 0.015)
                w["length"] = rng.uniform(0.05, 0.2)
            elif kind == "sphere":
                w["radius"] = rng.uniform(0.006, 0.015)
            else:
                w["inner_radius"] = rng.uniform(0.003, 0.008)
                w["outer_radius"] = rng.uniform(0.015, 0.03)
                # Torus axis roughly along the path so the path threads the hole.
                w["xyz_body_rotation"] = [rng.uniform(-0.3, 0.3), math.pi / 2 + rng.uniform(-0.3, 0.3), 0.0]
            objs.append(w)
        sag = rng.uniform(-0.03, 0.03)
        g1 = [-0.09, sag + rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)]
        g2 = [0.09, sag + rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)]
        local2 = [rng.uniform(-0.02, 0.02) for _ in range(3)]
        q2, _, _ = place_body(rng, g2, local2)
        points = [{"body": 0, "location": g1}]
        b1_ang = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
        b1_org = [0.0, 0.0, 0.0]
        path_wraps = [{"wrap_object": 0, "method": "hybrid", "range": [-1, -1]},
                      {"wrap_object": 1, "method": "hybrid", "range": [-1, -1]}]
        if k % 4 == 3:
            # Via point on b1 between the objects; each object limited to its half.
            Rb1 = rotation_xyz(b1_ang)
            via_g = [0.0, sag + rng.uniform(-0.02, 0.02), 0.0]
            points.append({"body": 1, "location": mat_t_vec(Rb1, sub(via_g, b1_org))})
            path_wraps[0]["range"] = [1, 2]
            path_wraps[1]["range"] = [2, 3]
        points.append({"body": 2, "location": local2})
        if k % 6 == 1:
            path_wraps.reverse()  # the second object listed first
        cases.append({
            "name": "multi_%02d_%s_%s" % (k, ka, kb),
            "points": points,
            "wrap_objects": objs,
            "path_wraps": path_wraps,
            "q": b1_ang + b1_org + q2,
            "u": random_speeds(rng) + random_speeds(rng),
        })
    return cases


def ground_case(rng, name, wraps, points, path_wraps=None, b1=None, extra=None):
    """A case with wrap objects on ground (or b1) and end points given in ground; the last
    point is carried by b2 (placed so that its local point lands there)."""
    b1_ang, b1_org = b1 if b1 is not None else ([0.3, -0.2, 0.5], [0.0, 0.0, 0.0])
    local2 = [0.01, -0.005, 0.002]
    q2, _, _ = place_body(rng, points[-1]["location"], local2)
    pts = [dict(p) for p in points]
    pts[-1] = {"body": 2, "location": local2}
    for n, w in enumerate(wraps):
        w.setdefault("name", "w%d" % n)
        w.setdefault("body", 0)
        w.setdefault("active", True)
        w.setdefault("xyz_body_rotation", [0.0, 0.0, 0.0])
        w.setdefault("translation", [0.0, 0.0, 0.0])
        w.setdefault("quadrant", "all")
    if path_wraps is None:
        path_wraps = [{"wrap_object": n, "method": "hybrid", "range": [-1, -1]}
                      for n in range(len(wraps))]
    case = {"name": name, "points": pts, "wrap_objects": wraps, "path_wraps": path_wraps,
            "q": b1_ang + b1_org + q2, "u": random_speeds(rng) + random_speeds(rng)}
    if extra:
        case.update(extra)
    return case


def fixed(p):
    return {"body": 0, "location": p}


def cyl(r=0.02, length=0.1, **kw):
    return dict(kind="cylinder", radius=r, length=length, **kw)


def special_cylinder(rng):
    c = []
    c.append(ground_case(rng, "special_cyl_clear_chord", [cyl()],
                         [fixed([-0.1, 0.05, 0.0]), fixed([0.1, 0.05, 0.0])]))
    c.append(ground_case(rng, "special_cyl_half_round", [cyl()],
                         [fixed([-0.1, 0.0, 0.0]), fixed([0.1, -0.0001, 0.0])]))
    c.append(ground_case(rng, "special_cyl_helix", [cyl()],
                         [fixed([-0.1, 0.01, -0.04]), fixed([0.1, 0.01, 0.04])]))
    for q in ("+y", "-y", "+x", "-x"):
        c.append(ground_case(rng, "special_cyl_inactive_side_%s" % q, [cyl(quadrant=q)],
                             [fixed([-0.1, -0.03, 0.01]), fixed([0.1, -0.03, -0.01])]))
        c.append(ground_case(rng, "special_cyl_crossing_%s" % q, [cyl(quadrant=q)],
                             [fixed([-0.1, -0.01, 0.01]), fixed([0.1, 0.015, -0.01])]))
        c.append(ground_case(rng, "special_cyl_straddle_miss_%s" % q, [cyl(quadrant=q)],
                             [fixed([-0.03, -0.06, 0.0]), fixed([0.06, 0.04, 0.0])]))
    c.append(ground_case(rng, "special_cyl_beyond_length", [cyl(length=0.05)],
                         [fixed([-0.1, 0.01, 0.2]), fixed([0.1, 0.01, 0.2])]))
    c.append(ground_case(rng, "special_cyl_end_beyond_length", [cyl(length=0.05)],
                         [fixed([-0.1, 0.01, 0.02]), fixed([0.1, 0.0, 0.06])]))
    for k, d in enumerate([1e-7, -1e-7, 1e-4, -1e-4]):
        c.append(ground_case(rng, "special_cyl_near_tangent_%d" % k, [cyl()],
                             [fixed([-0.1, 0.02 + d, 0.01]), fixed([0.1, 0.02 + d, -0.01])]))
    # Long wraps whose signed angle was negative: OpenSim's 2*pi - theta exceeds a full turn
    # (found by search).
    over = [("+y", [0.0424337249760317, -0.07520011620751366, 0.02671921482743423],
             [0.00592509333297885, -0.03588848254556245, -0.028753084314455335]),
            ("-x", [0.06344871397491568, 0.02364210298288798, -0.008142131401766664],
             [0.006721512710988212, 0.02892598302387796, -0.013304972916448637]),
            ("+z", [0.04042500286027762, -0.026928959763282984, 0.0055104484530607185],
             [0.05343253003178251, 0.04113259090871502, -0.023958009676298388])]
    for k, (q, a, b) in enumerate(over):
        c.append(ground_case(rng, "special_cyl_over_full_turn_%d_%s" % (k, q), [cyl(quadrant=q)],
                             [fixed(a), fixed(b)]))
    c.append(ground_case(rng, "special_cyl_inside", [cyl()],
                         [fixed([-0.1, 0.0, 0.0]), fixed([0.01, 0.0, 0.0])]))
    c.append(ground_case(rng, "special_cyl_inactive_object", [cyl(active=False)],
                         [fixed([-0.1, 0.0, 0.0]), fixed([0.1, 0.001, 0.0])]))
    # Two segments over the same cylinder: via point on b1, the better segment wins.
    c.append(ground_case(rng, "special_cyl_two_segments", [cyl(quadrant="+y")],
                         [fixed([-0.1, -0.01, 0.0]), fixed([0.0, -0.05, 0.0]),
                          fixed([0.1, -0.012, 0.0])]))
    return c


def special_sphere(rng):
    c = []
    sph = lambda **kw: dict(kind="sphere", radius=0.02, **kw)
    c.append(ground_case(rng, "special_sph_clear", [sph()],
                         [fixed([-0.1, 0.03, 0.0]), fixed([0.1, 0.03, 0.0])]))
    c.append(ground_case(rng, "special_sph_through_centre", [sph()],
                         [fixed([-0.1, 0.0, 0.0]), fixed([0.1, 0.0, 0.0])]))
    c.append(ground_case(rng, "special_sph_arc", [sph()],
                         [fixed([-0.1, 0.005, 0.001]), fixed([0.1, 0.004, -0.002])]))
    for q in ("+y", "-y", "+z", "-z", "+x"):
        c.append(ground_case(rng, "special_sph_quadrant_%s" % q, [sph(quadrant=q)],
                             [fixed([-0.1, -0.005, 0.002]), fixed([0.1, -0.006, 0.001])]))
        c.append(ground_case(rng, "special_sph_quadrant_miss_%s" % q, [sph(quadrant=q)],
                             [fixed([-0.1, -0.03, 0.0]), fixed([0.1, -0.03, 0.0])]))
    # Far-side wraps (found by search): OpenSim's surface length is then -(2*pi - angle)*R.
    far = [("+y", [-0.010003515866041788, -0.016669496192303346, 0.007205040261587289],
            [-0.004545876889778802, -0.001419039426979638, -0.02688763426103793]),
           ("-x", [-0.010277360975585416, -0.02875730963496865, -0.03871150129052942],
            [0.014181505992867688, -0.013117241809781119, 0.006800173333007931]),
           ("+y", [0.00014922870814160216, -0.009450823856494543, -0.020027373706398],
            [0.0219098022146157, -0.0035315376725013523, 0.01242367814036294]),
           ("-x", [0.019097821882614986, 0.00166763608513111, 0.01092071296595447],
            [-0.0038436748722024384, 0.03600750190352166, -0.0076097579274027405])]
    for k, (q, a, b) in enumerate(far):
        c.append(ground_case(rng, "special_sph_far_side_%d_%s" % (k, q), [sph(quadrant=q)],
                             [fixed(a), fixed(b)]))
    c.append(ground_case(rng, "special_sph_inside", [sph()],
                         [fixed([-0.1, 0.0, 0.0]), fixed([0.005, 0.0, 0.0])]))
    return c


def special_torus(rng):
    c = []
    tor = lambda **kw: dict(kind="torus", inner_radius=0.005, outer_radius=0.03, **kw)
    c.append(ground_case(rng, "special_tor_through_tube", [tor()],
                         [fixed([0.0, 0.0, 0.05]), fixed([0.06, 0.0, -0.05])]))
    c.append(ground_case(rng, "special_tor_axis", [tor()],
                         [fixed([0.0, 0.001, 0.05]), fixed([0.002, 0.0, -0.05])]))
    c.append(ground_case(rng, "special_tor_outside", [tor()],
                         [fixed([0.08, 0.0, 0.05]), fixed([0.08, 0.01, -0.05])]))
    for q in ("+x", "-x", "+y", "-y"):
        c.append(ground_case(rng, "special_tor_quadrant_%s" % q, [tor(quadrant=q)],
                             [fixed([0.0, 0.001, 0.05]), fixed([0.058, 0.003, -0.05])]))
    return c


def special_multi(rng):
    c = []
    far = cyl(r=0.01, translation=[0.0, 0.2, 0.0])
    near_end = cyl(r=0.01, translation=[0.1, 0.0, 0.0], xyz_body_rotation=[1.5707963267948966, 0, 0])
    c.append(ground_case(rng, "special_multi_order_swap", [far, near_end],
                         [fixed([-0.1, 0.0, 0.0]), fixed([0.105, 0.0, 0.0])]))
    three = [cyl(r=0.01, translation=[-0.05, 0.0, 0.0]),
             dict(kind="sphere", radius=0.01, translation=[0.0, 0.012, 0.0]),
             cyl(r=0.01, translation=[0.05, 0.0, 0.0], quadrant="-y")]
    c.append(ground_case(rng, "special_multi_three_wraps", three,
                         [fixed([-0.12, -0.004, 0.003]), fixed([0.12, -0.003, -0.002])]))
    two = [cyl(r=0.012, translation=[-0.04, 0.0, 0.0]), cyl(r=0.012, translation=[0.04, 0.0, 0.0])]
    c.append(ground_case(rng, "special_multi_same_side", two,
                         [fixed([-0.12, 0.002, 0.01]), fixed([0.12, 0.001, -0.01])]))
    c.append(ground_case(rng, "special_multi_same_object_twice", [cyl(r=0.012)],
                         [fixed([-0.12, 0.002, 0.01]), fixed([0.12, 0.001, -0.01])],
                         path_wraps=[{"wrap_object": 0, "method": "hybrid", "range": [-1, -1]},
                                     {"wrap_object": 0, "method": "hybrid", "range": [-1, -1]}]))
    # Conditional and moving points between two wraps; coordinate 0 (b1's first rotation)
    # drives them; range of coordinate 0 is [-1, 1] so the moving point clamps at q = 1.3.
    for qv in (0.2, 0.6, 1.3):
        pts = [fixed([-0.12, 0.002, 0.01]),
               {"kind": "conditional", "body": 1, "location": [0.0, -0.03, 0.0],
                "coordinate": 0, "range": [-0.5, 0.5]},
               {"kind": "moving", "body": 1, "coordinate": 0,
                "linear": [[0.01, 0.0], [0.02, 0.03], [-0.005, 0.001]]},
               fixed([0.12, 0.001, -0.01])]
        ranges = [[1, 3], [2, 4]]
        pws = [{"wrap_object": n, "method": "hybrid", "range": ranges[n]} for n in range(2)]
        c.append(ground_case(rng, "special_multi_conditional_moving_q%.1f" % qv,
                             [cyl(r=0.012, translation=[-0.05, 0.0, 0.0]),
                              cyl(r=0.012, translation=[0.05, 0.0, 0.0], quadrant="+y")],
                             pts, path_wraps=pws, b1=([qv, 0.0, 0.0], [0.0, 0.0, 0.0]),
                             extra={"coordinate_ranges": {"0": [-1.0, 1.0]}}))
    return c


def multi_ellipsoid_cases(rng):
    """Paths over an ellipsoid and a cylinder or sphere (the ellipsoid surface itself is
    checked by tools/oracle/wrap_ellipsoid_cases.py; here the path-level passes)."""
    c = []
    for k in range(12):
        dims = [rng.uniform(0.008, 0.02) for _ in range(3)]
        ell = dict(kind="ellipsoid", dimensions=dims, translation=[-0.035, 0.0, 0.0],
                   xyz_body_rotation=[rng.uniform(-1, 1) for _ in range(3)],
                   quadrant=rng.choice(["all", "+y", "-y"]))
        other = (cyl(r=rng.uniform(0.006, 0.012), translation=[0.04, 0.0, 0.0],
                     xyz_body_rotation=[rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), 0.0])
                 if k % 2 == 0 else
                 dict(kind="sphere", radius=rng.uniform(0.006, 0.012), translation=[0.04, 0.0, 0.0]))
        wraps = [ell, other] if k % 3 else [other, ell]
        y1 = rng.uniform(-0.008, 0.008)
        y2 = rng.uniform(-0.008, 0.008)
        c.append(ground_case(rng, "multi_ell_%02d" % k, wraps,
                             [fixed([-0.11, y1, rng.uniform(-0.01, 0.01)]),
                              fixed([0.11, y2, rng.uniform(-0.01, 0.01)])]))
    return c


def json_safe(x):
    """JSON has no NaN/Infinity: write non-finite numbers as the strings "NaN", "Infinity",
    "-Infinity" (OpenSim does return NaN lengths for some real-model postures)."""
    if isinstance(x, float) and not math.isfinite(x):
        return "NaN" if x != x else ("Infinity" if x > 0 else "-Infinity")
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, list):
        return [json_safe(v) for v in x]
    return x


def run_moment_arm_case(case):
    """Ground + body b1 on a PinJoint about ground z through the origin (coordinate q); a path
    from ground to b1 over one wrap object, optionally through a MovingPathPoint on b1 driven
    by q. Records OpenSim's computeMomentArm(q) with the length and current path."""
    m = osim.Model()
    ground = m.getGround()
    b1 = osim.Body("b1", 1.0, osim.Vec3(0), osim.Inertia(0.01, 0.01, 0.01))
    m.addBody(b1)
    pin = osim.PinJoint("pin", ground, osim.Vec3(0), osim.Vec3(0), b1, osim.Vec3(0), osim.Vec3(0))
    m.addJoint(pin)
    coord = pin.get_coordinates(0)
    coord.setRangeMin(-3.0)
    coord.setRangeMax(3.0)
    bodies = [ground, b1]
    wrap_objs = []
    for w in case["wrap_objects"]:
        o = make_wrap(w)
        bodies[w["body"]].addWrapObject(o)
        wrap_objs.append(o)
    pa = osim.PathActuator()
    pa.setName("pa")
    m.addForce(pa)
    gp = osim.GeometryPath.safeDownCast(pa.updPath())
    for k, p in enumerate(case["points"]):
        if p.get("kind", "fixed") == "fixed":
            pa.addNewPathPoint("p%d" % k, bodies[p["body"]], osim.Vec3(*p["location"]))
        else:
            mp = osim.MovingPathPoint()
            mp.setName("p%d" % k)
            mp.setParentFrame(bodies[p["body"]])
            fs = [osim.LinearFunction(a, b) for a, b in p["linear"]]
            mp.set_x_location(fs[0])
            mp.set_y_location(fs[1])
            mp.set_z_location(fs[2])
            mp.setXCoordinate(coord)
            mp.setYCoordinate(coord)
            mp.setZCoordinate(coord)
            gp.updPathPointSet().adoptAndAppend(mp)
    for pw in case["path_wraps"]:
        gp.addPathWrap(wrap_objs[pw["wrap_object"]])
    s = m.initSystem()
    coord.setValue(s, case["q"][0], False)
    m.realizePosition(s)
    case["coordinate_ranges_used"] = [[coord.getRangeMin(), coord.getRangeMax()]]
    poses = []
    for b in bodies:
        X = b.getTransformInGround(s)
        R = X.R().toMat33()
        poses.append({"rotation": [[R.get(i, j) for j in range(3)] for i in range(3)],
                      "translation": vec(X.p())})
    case["body_poses"] = poses
    case["length"] = float(gp.getLength(s))
    case["moment_arm"] = float(gp.computeMomentArm(s, coord))
    cp = gp.getCurrentPath(s)
    case["current_points"] = cp.getSize()
    return case


def moment_arm_cases(rng):
    c = []
    for k in range(24):
        on_b1 = k % 2 == 1
        kind = ["cylinder", "sphere", "torus"][k % 3] if k < 18 else "cylinder"
        w = {"kind": kind, "name": "w0", "body": 1 if on_b1 else 0, "quadrant": "all",
             "active": True, "translation": [0.0, 0.0, 0.0],
             "xyz_body_rotation": [rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 0.0]}
        if kind == "cylinder":
            w.update(radius=rng.uniform(0.008, 0.015), length=0.2)
        elif kind == "sphere":
            w.update(radius=rng.uniform(0.008, 0.015))
        else:
            w.update(inner_radius=0.005, outer_radius=0.03,
                     xyz_body_rotation=[math.pi / 2, 0.0, 0.0])
        pts = [{"body": 0, "location": [-0.08, rng.uniform(0.0, 0.01), rng.uniform(-0.01, 0.01)]}]
        if k >= 12:
            pts.append({"kind": "moving", "body": 1,
                        "linear": [[rng.uniform(-0.02, 0.02), 0.06],
                                   [rng.uniform(-0.02, 0.02), 0.005],
                                   [rng.uniform(-0.01, 0.01), 0.0]]})
        else:
            pts.append({"body": 1, "location": [0.07, rng.uniform(0.0, 0.01), rng.uniform(-0.01, 0.01)]})
        case = {"name": "moment_arm_%02d_%s%s%s" % (k, kind, "_onb1" if on_b1 else "",
                                                   "_moving" if k >= 12 else ""),
                "points": pts, "wrap_objects": [w],
                "path_wraps": [{"wrap_object": 0, "method": "hybrid", "range": [-1, -1]}],
                "q": [rng.uniform(-0.6, 0.6)]}
        c.append(run_moment_arm_case(case))
    return c


def shared_models_dir():
    d = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join("..", "shared", "models"))
    return d if os.path.isdir(d) else None


def is_identity(X):
    R = X.R().toMat33()
    return all(X.p().get(i) == 0.0 for i in range(3)) and all(
        R.get(i, j) == (1.0 if i == j else 0.0) for i in range(3) for j in range(3))


def real_model_paths(model_file, n_postures, rng):
    """Every muscle path of a real model at random postures: the path definitions (points and
    wrap objects expressed in their base bodies), per posture the body poses and velocities,
    q, u, MovingPathPoint locations and dP/dq, and OpenSim's length, speed and current path."""
    m = osim.Model(model_file)
    s = m.initSystem()
    bodies = [m.getGround()] + [m.getBodySet().get(i) for i in range(m.getBodySet().getSize())]
    body_index = {b.getAbsolutePathString(): i for i, b in enumerate(bodies)}
    cs = m.getCoordinateSet()
    coord_index = {cs.get(i).getAbsolutePathString(): i for i in range(cs.getSize())}

    def base(frame):
        b = frame.findBaseFrame()
        return body_index[b.getAbsolutePathString()], frame.findTransformInBaseFrame()

    wrap_objects, wrap_key = [], {}
    paths = []
    movers = []  # (path index, point index, MovingPathPoint)
    for f in m.getForceSet():
        mus = osim.Muscle.safeDownCast(f)
        if mus is None:
            continue
        gp = osim.GeometryPath.safeDownCast(mus.getPath())
        pts = []
        pps = gp.getPathPointSet()
        for k in range(pps.getSize()):
            p = pps.get(k)
            bi, X = base(p.getParentFrame())
            cls = p.getConcreteClassName()
            if cls == "PathPoint":
                pts.append({"kind": "fixed", "body": bi,
                            "location": vec(X.shiftFrameStationToBase(osim.PathPoint.safeDownCast(p).get_location()))})
            elif cls == "ConditionalPathPoint":
                cp = osim.ConditionalPathPoint.safeDownCast(p)
                pts.append({"kind": "conditional", "body": bi,
                            "location": vec(X.shiftFrameStationToBase(cp.get_location())),
                            "coordinate": coord_index[cp.getCoordinate().getAbsolutePathString()],
                            "range": [cp.get_range(0), cp.get_range(1)]})
            elif cls == "MovingPathPoint":
                mp = osim.MovingPathPoint.safeDownCast(p)
                if not is_identity(X):
                    raise ValueError("MovingPathPoint on an offset frame")
                c = mp.getXCoordinate()
                pts.append({"kind": "moving", "body": bi,
                            "coordinate": coord_index[c.getAbsolutePathString()],
                            "range": [c.getRangeMin(), c.getRangeMax()]})
                movers.append((len(paths), k, mp))
            else:
                raise ValueError(cls)
        pws = []
        for k in range(gp.getWrapSet().getSize()):
            pw = gp.getWrapSet().get(k)
            wo = pw.getWrapObject()
            key = wo.getAbsolutePathString()
            if key not in wrap_key:
                bi, X = base(wo.getFrame())
                if not is_identity(X):
                    raise ValueError("wrap object on an offset frame: not handled here")
                w = {"name": key, "body": bi, "translation": vec(wo.get_translation()),
                     "xyz_body_rotation": vec(wo.get_xyz_body_rotation()),
                     "quadrant": wo.get_quadrant(), "active": bool(wo.get_active())}
                cls = wo.getConcreteClassName()
                if cls == "WrapCylinder":
                    o = osim.WrapCylinder.safeDownCast(wo)
                    w.update(kind="cylinder", radius=o.get_radius(), length=o.get_length())
                elif cls == "WrapSphere":
                    o = osim.WrapSphere.safeDownCast(wo)
                    w.update(kind="sphere", radius=o.get_radius())
                elif cls == "WrapTorus":
                    o = osim.WrapTorus.safeDownCast(wo)
                    w.update(kind="torus", inner_radius=o.get_inner_radius(),
                             outer_radius=o.get_outer_radius())
                elif cls == "WrapEllipsoid":
                    o = osim.WrapEllipsoid.safeDownCast(wo)
                    w.update(kind="ellipsoid", dimensions=vec(o.get_dimensions()))
                else:
                    raise ValueError(cls)
                wrap_key[key] = len(wrap_objects)
                wrap_objects.append(w)
            pws.append({"wrap_object": wrap_key[key], "method": pw.get_method(),
                        "range": [pw.get_range(0), pw.get_range(1)]})
        paths.append({"name": mus.getName(), "points": pts, "path_wraps": pws, "gp": gp})

    postures = []
    for n in range(n_postures):
        q, u = [], []
        for i in range(cs.getSize()):
            c = cs.get(i)
            v = c.getDefaultValue() if n == 0 else rng.uniform(c.getRangeMin(), c.getRangeMax())
            c.setValue(s, v, False)
            q.append(c.getValue(s))
            sp = 0.0 if n == 0 else rng.uniform(-1.0, 1.0)
            c.setSpeedValue(s, sp)
            u.append(sp)
        m.realizeVelocity(s)
        poses, vels = [], []
        for b in bodies:
            X = b.getTransformInGround(s)
            R = X.R().toMat33()
            poses.append({"rotation": [[R.get(i, j) for j in range(3)] for i in range(3)],
                          "translation": vec(X.p())})
            V = b.getVelocityInGround(s)
            vels.append({"angular": vec(V.get(0)), "linear": vec(V.get(1))})
        moving = []
        for (pi, k, mp) in movers:
            moving.append({"path": pi, "point": k, "location": vec(mp.getLocation(s)),
                           "d_location_dq": vec(mp.getdPointdQ(s))})
        results = []
        for path in paths:
            gp = path["gp"]
            cur = []
            cp = gp.getCurrentPath(s)
            for k in range(cp.getSize()):
                p = cp.get(k)
                bi, X = base(p.getParentFrame())
                e = {"body": bi, "location": vec(X.shiftFrameStationToBase(p.getLocation(s))),
                     "name": p.getName()}
                wp = osim.PathWrapPoint.safeDownCast(p)
                if wp is not None:
                    e["wrap_object"] = wp.getWrapObject().getAbsolutePathString()
                cur.append(e)
            results.append({"length": float(gp.getLength(s)),
                            "lengthening_speed": float(gp.getLengtheningSpeed(s)),
                            "current_path": cur})
        postures.append({"q": q, "u": u, "body_poses": poses, "body_velocities": vels,
                         "moving_points": moving, "results": results})
    for path in paths:
        del path["gp"]
        path["point_names"] = None
    return {"model": os.path.basename(model_file), "wrap_objects": wrap_objects,
            "paths": paths, "postures": postures}


def write_models():
    d = shared_models_dir()
    if d is None:
        print("SKIPPED real-model path cases: shared models not found "
              "(set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return
    for name, rel, n, seed in (("arms", "arms/Hand_Wrist_Model_for_development.osim", MODEL_POSTURES, 21),
                               ("mobl", "mobl/MOBL_ARMS_41.osim", MODEL_POSTURES, 22)):
        doc = real_model_paths(os.path.join(d, rel), n, random.Random(seed))
        doc["generator"] = "tools/oracle/wrap_cases.py"
        doc["opensim"] = osim.__version__
        path = os.path.join(OUT, "multi_models_%s.json" % name)
        with open(path, "w") as f:
            json.dump(json_safe(doc), f, sort_keys=True, indent=None, separators=(",", ":"),
                      allow_nan=False)
            f.write("\n")
        print("%s: %d paths x %d postures" % (path, len(doc["paths"]), n), file=sys.stderr)


def write(name, cases):
    out = [run_case(c) for c in cases]
    path = os.path.join(OUT, name + ".json")
    with open(path, "w") as f:
        json.dump(json_safe({"generator": "tools/oracle/wrap_cases.py",
                             "opensim": osim.__version__, "cases": out}),
                  f, sort_keys=True, indent=1, allow_nan=False)
        f.write("\n")
    wrapped = sum(1 for c in out if any("wrap_object" in p for p in c["current_path"]))
    print("%s: %d cases, %d wrapped" % (path, len(out), wrapped), file=sys.stderr)


def main():
    os.makedirs(OUT, exist_ok=True)
    write("cylinder", cylinder_cases(random.Random(1)) + special_cylinder(random.Random(11)))
    write("sphere", sphere_cases(random.Random(2)) + special_sphere(random.Random(12)))
    write("torus", torus_cases(random.Random(3)) + special_torus(random.Random(13)))
    write("multi", multi_cases(random.Random(4)) + special_multi(random.Random(14)))
    write("multi_ellipsoid", multi_ellipsoid_cases(random.Random(5)))
    cases = moment_arm_cases(random.Random(6))
    with open(os.path.join(OUT, "multi_moment_arm.json"), "w") as f:
        json.dump(json_safe({"generator": "tools/oracle/wrap_cases.py",
                             "opensim": osim.__version__, "cases": cases}),
                  f, sort_keys=True, indent=1, allow_nan=False)
        f.write("\n")
    write_models()


if __name__ == "__main__":
    main()
