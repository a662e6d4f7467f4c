#!/usr/bin/env python3
"""OpenSim 4.6 oracle for the passive and coordinate forces (src/forces/: coordinate_limit.rs,
bushing.rs, expression.rs, coordinate_actuator.rs, ligament.rs).

Writes into tests/reference/passive/:

  coordinate_limit.json  every CoordinateLimitForce of ARMS and MoBL: the properties OpenSim
                         holds, the coordinate's motion type and range, and samples
                         [q, qdot, force, potential_energy, dissipated_power] at q inside both
                         transition zones (0, 5, 25, 50, 75, 95, 100 % of each), beyond both
                         limits, between them, at the range ends and at seeded random points,
                         each with qdot in {0, 0.9, -2.3}. The coordinate is set alone
                         (setValue without assembly); force and energy are getRecordValues,
                         the power getPowerDissipation (realized to Dynamics, every other
                         force disabled so that is cheap).
  bushing_arms.json      all 16 FunctionBasedBushingForce of ARMS at 50 seeded postures:
                         independent coordinates uniform in their range, model.assemble,
                         independent speeds uniform in [-1, 1], dependent speeds from the
                         coupler functions (chain rule); realized to Velocity. Per posture the
                         full q and u in coordinate-set order (what a Rust test sets verbatim),
                         and per bushing getRecordValues (force on frame1, moment on frame1,
                         force on frame2, moment on frame2; ground), computeDeflection,
                         computeDeflectionRate, the frames' origins in ground, and
                         computeForce's body spatial forces [body name, torque xyz, force xyz]
                         (torque about the body origin, ground) for every body it loads.
  ligament_mobl.json     MoBL's 4 Ligaments at 50 seeded postures (as above): q, u, and per
                         ligament the path length and getTension (getRecordValues).
  expression.json        ExpressionBasedCoordinateForce and CoordinateActuator on a model built
                         here (pendulum.osim): ground -Pin(q)-> b1 -Slider(x)-> b2. 16
                         expressions covering the grammar (precedence, right-associative ^,
                         unary minus, every function, sub-expressions, constant forms,
                         whitespace) alternately on q and x, two CoordinateActuators, at 24
                         (value, speed, control) points: each force's getRecordValues, each
                         actuator's getActuation, and the total mobility forces of all these
                         forces (each one's computeForce summed; gravity off). Also `bad_expressions`:
                         what OpenSim does with malformed expressions (parse error at
                         initSystem, error at the first evaluation, or a value).
  pendulum.osim          that model as OpenSim prints it, expressions put back as written
                         (with their whitespace).

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/passive_forces.py      (about 3 s CPU, 6 s wall)
Env:  HANDSIM_SHARED_MODELS (default <repo>/../shared/models); a missing model skips its
      section with a loud SKIPPED line (the section is then null).
Output is deterministic: sorted keys, floats by repr, seed 20261213.
"""
import hashlib
import json
import math
import os
import random
import sys

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "passive")
MODELS_DIR = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models"))
ARMS = "arms/Hand_Wrist_Model_for_development.osim"
MOBL = "mobl/MOBL_ARMS_41.osim"
SEED = 20261213
MOTION = {1: "Rotational", 2: "Translational", 3: "Coupled"}


def num(x):
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    return x


def vec3(v):
    return [num(v.get(k)) for k in range(3)]


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        h.update(fh.read())
    return h.hexdigest()


def model_path(rel):
    p = os.path.join(MODELS_DIR, rel)
    if not os.path.isfile(p):
        print(f"SKIPPED: {p} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return None
    return p


# ---- postures with consistent coupled coordinates ------------------------------------------
class Postures:
    """Seeded in-range postures: independent q uniform, assemble, dependent u by chain rule."""

    def __init__(self, model, state, rng):
        self.m, self.s, self.rng = model, state, rng
        cs = model.getCoordinateSet()
        self.coords = [cs.get(i) for i in range(cs.getSize())]
        self.index = {c.getName(): i for i, c in enumerate(self.coords)}
        self.couplers = []
        ct = model.getConstraintSet()
        for i in range(ct.getSize()):
            cc = osim.CoordinateCouplerConstraint.safeDownCast(ct.get(i))
            if cc is None or not cc.get_isEnforced():
                continue
            ind = cc.getIndependentCoordinateNames()
            names = [ind.get(k) for k in range(ind.getSize())]
            scale = float(cc.getPropertyByName("scale_factor").toString())
            self.couplers.append((cc.getDependentCoordinateName(), names, cc.getFunction(), scale))
        dependent = {d for d, _, _, _ in self.couplers}
        self.independent = [i for i, c in enumerate(self.coords)
                            if c.getName() not in dependent and not c.getDefaultLocked()]

    def next(self):
        s = self.s
        for i in self.independent:
            c = self.coords[i]
            lim = 0.5 if c.getMotionType() == 2 else math.pi
            lo, hi = max(c.getRangeMin(), -lim), min(c.getRangeMax(), lim)
            c.setValue(s, self.rng.uniform(lo, hi), False)
        self.m.assemble(s)
        for i, c in enumerate(self.coords):
            c.setSpeedValue(s, self.rng.uniform(-1.0, 1.0) if i in self.independent else 0.0)
        for dep, names, fn, scale in self.couplers:
            x = osim.Vector(len(names), 0.0)
            for k, n in enumerate(names):
                x.set(k, self.coords[self.index[n]].getValue(s))
            udep = 0.0
            for k, n in enumerate(names):
                order = osim.StdVectorInt()
                order.append(k)
                udep += scale * fn.calcDerivative(order, x) * self.coords[self.index[n]].getSpeedValue(s)
            self.coords[self.index[dep]].setSpeedValue(s, udep)
        self.m.realizeVelocity(s)
        return ([num(c.getValue(s)) for c in self.coords],
                [num(c.getSpeedValue(s)) for c in self.coords])


# ---- CoordinateLimitForce -----------------------------------------------------------------
def clf_model(rel):
    path = model_path(rel)
    if path is None:
        return None
    m = osim.Model(path)
    fs = m.getForceSet()
    for i in range(fs.getSize()):
        if fs.get(i).getConcreteClassName() != "CoordinateLimitForce":
            fs.get(i).set_appliesForce(False)
    s = m.initSystem()
    rng = random.Random(f"{SEED}-clf-{rel}")
    cs = m.getCoordinateSet()
    forces = []
    for i in range(fs.getSize()):
        clf = osim.CoordinateLimitForce.safeDownCast(fs.get(i))
        if clf is None:
            continue
        c = cs.get(clf.get_coordinate())
        mt = c.getMotionType()
        w = math.pi / 180.0 if mt == 1 else 1.0
        up, lo, d = w * clf.getUpperLimit(), w * clf.getLowerLimit(), w * clf.getTransition()
        fr = [0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0]
        qs = [lo - 3 * d, lo - 1.5 * d] + [lo - d + f * d for f in fr] + [0.5 * (lo + up)]
        qs += [up + f * d for f in fr] + [up + 1.5 * d, up + 3 * d, c.getRangeMin(), c.getRangeMax()]
        a, b = min(lo - 2 * d, c.getRangeMin()), max(up + 2 * d, c.getRangeMax())
        qs += [rng.uniform(a, b) for _ in range(6)]
        samples = []
        for q in qs:
            for qd in (0.0, 0.9, -2.3):
                c.setValue(s, q, False)
                c.setSpeedValue(s, qd)
                m.realizeDynamics(s)
                rv = clf.getRecordValues(s)
                samples.append([num(q), num(qd), num(rv.get(0)), num(rv.get(1)),
                                num(clf.getPowerDissipation(s))])
        forces.append({
            "name": clf.getName(),
            "coordinate": c.getName(),
            "motion_type": MOTION[mt],
            "range": [num(c.getRangeMin()), num(c.getRangeMax())],
            "properties": {
                "upper_stiffness": num(clf.getUpperStiffness()),
                "upper_limit": num(clf.getUpperLimit()),
                "lower_stiffness": num(clf.getLowerStiffness()),
                "lower_limit": num(clf.getLowerLimit()),
                "damping": num(clf.getDamping()),
                "transition": num(clf.getTransition()),
                "compute_dissipation_energy": bool(clf.isComputingDissipationEnergy()),
            },
            "samples": samples,
        })
    return {"model": rel, "sha256": sha256(path), "forces": forces}


# ---- FunctionBasedBushingForce --------------------------------------------------------------
def bushings_section():
    path = model_path(ARMS)
    if path is None:
        return None
    m = osim.Model(path)
    s = m.initSystem()
    fs = m.getForceSet()
    bushings = [osim.FunctionBasedBushingForce.safeDownCast(fs.get(i)) for i in range(fs.getSize())
                if fs.get(i).getConcreteClassName() == "FunctionBasedBushingForce"]
    names_by_mobod = {}
    bs = m.getBodySet()
    for i in range(bs.getSize()):
        names_by_mobod[bs.get(i).getMobilizedBodyIndex()] = bs.get(i).getName()
    names_by_mobod[0] = m.getGround().getName()
    nb = bs.getSize() + 1
    post = Postures(m, s, random.Random(f"{SEED}-bushing"))
    postures = []
    for _ in range(50):
        q, u = post.next()
        per = []
        for b in bushings:
            rv = b.getRecordValues(s)
            bf = osim.VectorOfSpatialVec(nb, osim.SpatialVec(osim.Vec3(0), osim.Vec3(0)))
            gf = osim.Vector(s.getNU(), 0.0)
            b.computeForce(s, bf, gf)
            loads = []
            for k in range(nb):
                sv = bf.get(k)
                vals = vec3(sv.get(0)) + vec3(sv.get(1))
                if any(v != 0.0 for v in vals):
                    loads.append([names_by_mobod[k]] + vals)
            dq = b.computeDeflection(s)
            dqd = b.computeDeflectionRate(s)
            per.append({
                "record": [num(rv.get(k)) for k in range(rv.getSize())],
                "deflection": [num(dq.get(k)) for k in range(6)],
                "deflection_rate": [num(dqd.get(k)) for k in range(6)],
                "frame1_origin": vec3(b.getFrame1().getPositionInGround(s)),
                "frame2_origin": vec3(b.getFrame2().getPositionInGround(s)),
                "body_forces": loads,
                "generalized_forces_max_abs": num(max(abs(gf.get(k)) for k in range(gf.size()))),
            })
        postures.append({"q": q, "u": u, "bushings": per})
    info = []
    for b in bushings:
        labels = b.getRecordLabels()
        info.append({
            "name": b.getName(),
            "frame1": b.getFrame1().getAbsolutePathString(),
            "frame2": b.getFrame2().getAbsolutePathString(),
            "frame1_base": b.getFrame1().findBaseFrame().getName(),
            "frame2_base": b.getFrame2().findBaseFrame().getName(),
            "labels": [labels.get(k) for k in range(labels.getSize())],
        })
    return {"model": ARMS, "sha256": sha256(path),
            "coordinates": [c.getName() for c in post.coords],
            "bushings": info, "postures": postures}


# ---- Ligament -------------------------------------------------------------------------------
def ligaments_section():
    path = model_path(MOBL)
    if path is None:
        return None
    m = osim.Model(path)
    s = m.initSystem()
    fs = m.getForceSet()
    ligs = [osim.Ligament.safeDownCast(fs.get(i)) for i in range(fs.getSize())
            if fs.get(i).getConcreteClassName() == "Ligament"]
    post = Postures(m, s, random.Random(f"{SEED}-ligament"))
    postures = []
    for _ in range(50):
        q, u = post.next()
        postures.append({"q": q, "u": u,
                         "ligaments": [[num(l.getLength(s)), num(l.getRecordValues(s).get(0))]
                                       for l in ligs]})
    return {"model": MOBL, "sha256": sha256(path),
            "coordinates": [c.getName() for c in post.coords],
            "ligaments": [{"name": l.getName(), "resting_length": num(l.get_resting_length()),
                           "pcsa_force": num(l.get_pcsa_force())} for l in ligs],
            "postures": postures}


# ---- ExpressionBasedCoordinateForce, CoordinateActuator ------------------------------------
EXPRESSIONS = [
    "-10*q - 0.5*qdot",
    "2^3^2*q - 2^-1*qdot",
    "-q^2 + 3*q*qdot - -q",
    "q/3 - qdot/7 + 1/(1+q^2) + 7/qdot/(2+q)",
    "sqrt(abs(q)) + exp(-q) + log(1.5+cos(q))",
    "sin(q)*cos(qdot) + tan(q/4) + sec(q) - csc(q+2) + cot(q+1.5)",
    "asin(q/4) + acos(qdot/5) + atan(q*qdot)",
    "sinh(q) - cosh(qdot/2) + tanh(3*q)",
    "erf(q) + erfc(qdot) - erf(-2*qdot)",
    "step(q)*2 - delta(qdot) + step(-qdot)*q + delta(q - q)",
    "square(q) + cube(qdot) - recip(2+q) + min(q, qdot) * max(q, -qdot)",
    "k*dq + c*qdot; dq = q - q0; q0 = 0.25; k = -12.5; c = -0.3",
    "q^5 - (q+3)^-3 + abs(q)^2.5 + q^1 + q^0 + 2^q + q^7/3",
    "- - q * (2 - -qdot) / -4 + -(q*qdot)*-2",
    "(q - q) + 0*qdot + 1e-3*q + 2.5E+1*qdot + .5 + 3. + 4*(q*5)*6/7",
    "  q  d o t * -2 + q * 1 0 - 1 / 3 * q",
]
BAD_EXPRESSIONS = ["q+", "sin(q", "foo(q)", "min(q)", "2(q)", "+q", "q;=q", "", "q*)",
                   "q,2", "x*q", "q q", "1e", "."]


def pendulum(expressions):
    m = osim.Model()
    m.setName("passive_pendulum")
    m.setGravity(osim.Vec3(0))
    b1 = osim.Body("b1", 1.3, osim.Vec3(0.1, -0.2, 0.0), osim.Inertia(0.02, 0.03, 0.04))
    b2 = osim.Body("b2", 0.7, osim.Vec3(0.0, 0.05, 0.0), osim.Inertia(0.01, 0.01, 0.02))
    m.addBody(b1)
    m.addBody(b2)
    pin = osim.PinJoint("pin", m.getGround(), osim.Vec3(0), osim.Vec3(0),
                        b1, osim.Vec3(0, 0.5, 0), osim.Vec3(0))
    pin.updCoordinate().setName("q")
    slider = osim.SliderJoint("slider", b1, osim.Vec3(0.2, 0, 0), osim.Vec3(0, 0, 0.3),
                              b2, osim.Vec3(0), osim.Vec3(0))
    slider.updCoordinate().setName("x")
    slider.updCoordinate().setRangeMin(-1.0)
    slider.updCoordinate().setRangeMax(1.0)
    m.addJoint(pin)
    m.addJoint(slider)
    for k, e in enumerate(expressions):
        f = osim.ExpressionBasedCoordinateForce("q" if k % 2 == 0 else "x", e)
        f.setName(f"expr{k:02d}")
        m.addForce(f)
    return m


def expressions_section():
    m = pendulum(EXPRESSIONS)
    a1 = osim.CoordinateActuator("q")
    a1.setName("act_q")
    a1.setOptimalForce(7.5)
    a2 = osim.CoordinateActuator("x")
    a2.setName("act_x")
    a2.setOptimalForce(2.0)
    a2.setMinControl(-3.0)
    a2.setMaxControl(4.0)
    m.addForce(a1)
    m.addForce(a2)
    m.finalizeConnections()
    printed = os.path.join(OUT, "pendulum.osim")
    m.printToXML(printed)
    # finalizeConnections already stripped the whitespace from the expression properties;
    # put the expressions back as written so the Rust reader sees the whitespace too.
    with open(printed) as fh:
        text = fh.read()
    for e in EXPRESSIONS:
        stripped = "".join(e.split())
        text = text.replace(f"<expression>{stripped}</expression>", f"<expression>{e}</expression>", 1)
    with open(printed, "w") as fh:
        fh.write(text)
    s = m.initSystem()
    cs = m.getCoordinateSet()
    cq, cx = cs.get("q"), cs.get("x")
    fs = m.getForceSet()
    exprs = [osim.ExpressionBasedCoordinateForce.safeDownCast(fs.get(f"expr{k:02d}"))
             for k in range(len(EXPRESSIONS))]
    acts = [osim.CoordinateActuator.safeDownCast(fs.get(n)) for n in ("act_q", "act_x")]
    rng = random.Random(f"{SEED}-expression")
    qs = [-0.9, -0.3, 0.0, 0.2, 0.77, 1.3]
    qds = [-1.7, 0.0, 0.45, 2.2]
    points = []
    for q in qs:
        for qd in qds:
            x = rng.uniform(-0.8, 0.8)
            xd = rng.choice([0.0, rng.uniform(-2.0, 2.0)])
            controls = [rng.uniform(-1.5, 1.5), rng.uniform(-5.0, 5.0)]
            cq.setValue(s, q, False)
            cq.setSpeedValue(s, qd)
            cx.setValue(s, x, False)
            cx.setSpeedValue(s, xd)
            m.realizeVelocity(s)
            ctrl = m.updControls(s)
            ctrl.set(0, controls[0])
            ctrl.set(1, controls[1])
            m.setControls(s, ctrl)
            m.realizeDynamics(s)
            nb = m.getBodySet().getSize() + 1
            bf = osim.VectorOfSpatialVec(nb, osim.SpatialVec(osim.Vec3(0), osim.Vec3(0)))
            mob = osim.Vector(s.getNU(), 0.0)
            for f in exprs + acts:
                f.computeForce(s, bf, mob)
            points.append({
                "q": num(q), "qdot": num(qd), "x": num(x), "xdot": num(xd),
                "controls": [num(c) for c in controls],
                "forces": [num(f.getRecordValues(s).get(0)) for f in exprs],
                "actuation": [num(a.getActuation(s)) for a in acts],
                "mobility_forces": [num(mob.get(k)) for k in range(mob.size())],
            })
    bad = []
    for e in BAD_EXPRESSIONS:
        entry = {"expression": e}
        try:
            mm = pendulum([e])
            ss = mm.initSystem()
        except Exception as ex:  # parse error at initSystem
            entry["opensim"] = "parse_error"
            entry["message"] = str(ex).strip().splitlines()[-1].split("': ", 1)[-1]
            bad.append(entry)
            continue
        try:
            mm.getCoordinateSet().get("q").setValue(ss, 0.3, False)
            mm.realizeVelocity(ss)
            entry["value"] = num(mm.getForceSet().get(0).getRecordValues(ss).get(0))
            entry["opensim"] = "value"
        except Exception as ex:
            entry["opensim"] = "evaluation_error"
            entry["message"] = str(ex).strip().splitlines()[-1].split("': ", 1)[-1]
        bad.append(entry)
    return {
        "expressions": [{"name": f"expr{k:02d}", "coordinate": "q" if k % 2 == 0 else "x",
                         "expression": e} for k, e in enumerate(EXPRESSIONS)],
        "actuators": [{"name": a.getName(), "coordinate": a.get_coordinate(),
                       "optimal_force": num(a.getOptimalForce()),
                       "min_control": num(a.getMinControl()),
                       "max_control": num(a.getMaxControl())} for a in acts],
        "mobility_order": [c.getName() for c in (cq, cx)],
        "points": points,
        "bad_expressions": bad,
    }


def write(name, doc):
    doc["generator"] = {"script": "tools/oracle/passive_forces.py", "seed": SEED,
                        "opensim_version": osim.GetVersion()}
    with open(os.path.join(OUT, name), "w") as fh:
        json.dump(doc, fh, sort_keys=True, indent=0)
        fh.write("\n")


def main():
    os.makedirs(OUT, exist_ok=True)
    osim.Logger.setLevelString("error")
    write("coordinate_limit.json", {"arms": clf_model(ARMS), "mobl": clf_model(MOBL)})
    write("bushing_arms.json", {"arms": bushings_section()})
    write("ligament_mobl.json", {"mobl": ligaments_section()})
    write("expression.json", expressions_section())


if __name__ == "__main__":
    main()
