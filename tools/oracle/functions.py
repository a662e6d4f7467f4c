#!/usr/bin/env python3
"""Reference values of OpenSim 4.6 function types, for crates/functions conformance tests.

Writes (deterministically: sorted keys, floats as Python repr = shortest round-trip, NaN and
infinities as the strings "NaN", "Infinity", "-Infinity"):

  tests/reference/functions/synthetic.json
      synthetic cases of every supported type (Constant, LinearFunction, PolynomialFunction,
      MultiplierFunction, PiecewiseLinearFunction, PiecewiseConstantFunction, SimmSpline,
      GCVSpline, Sine, StepFunction), built from XML exactly as the .osim reader meets them;
  tests/reference/functions/<model>.json
      every such function inside the real models (joint axes, coupler constraints, bushings,
      moving path points, ligament curves, prescribed functions...), named by owner path.

Each record holds the function as OpenSim holds it (type and its numeric properties, nested
functions for MultiplierFunction) and samples {x, value, d1, d2} from calcValue and
calcDerivative([0]) / calcDerivative([0, 0]) at knots, knots +-1e-14, interval interiors, both
sides of the 2e-13 end-knot tolerance, and beyond both ends.

Usage (from the repository root):
    ${HANDSIM_PYTHON:-python3} tools/oracle/functions.py [--models DIR] [--out DIR]
"""

import argparse
import json
import math
import os
import sys
import tempfile

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# Types the Rust crate implements; functions of other types (muscle curves) are skipped.
SUPPORTED = {
    "Constant",
    "LinearFunction",
    "PolynomialFunction",
    "MultiplierFunction",
    "PiecewiseLinearFunction",
    "PiecewiseConstantFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "GCVSpline",
    "Sine",
    "StepFunction",
}

MODELS = [
    "arms/Hand_Wrist_Model_for_development.osim",
    "mobl/MOBL_ARMS_41.osim",
]


# --------------------------------------------------------------------------------------------
# number formatting


def num(v):
    """A float as JSON: finite floats as themselves (json writes repr), others as strings."""
    v = float(v)
    if math.isnan(v):
        return "NaN"
    if math.isinf(v):
        return "Infinity" if v > 0 else "-Infinity"
    return v


def fmt(v):
    """repr for XML text (17 significant digits round-trip)."""
    return repr(float(v))


# --------------------------------------------------------------------------------------------
# building functions from XML, as the model reader does (updateFromXMLNode builds coefficients)

_TMP = tempfile.mkdtemp(prefix="handsim_functions_oracle_")


def from_xml(body):
    path = os.path.join(_TMP, "f.xml")
    with open(path, "w") as fh:
        fh.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        fh.write('<OpenSimDocument Version="40600">' + body + "</OpenSimDocument>\n")
    obj = osim.OpenSimObject.makeObjectFromFile(path)
    f = osim.Function.safeDownCast(obj)
    if f is None:
        raise RuntimeError("not a Function: " + body[:80])
    return f


def xy_xml(tag, x, y, extra=""):
    return "<%s>%s<x>%s</x><y>%s</y></%s>" % (
        tag,
        extra,
        " ".join(fmt(v) for v in x),
        " ".join(fmt(v) for v in y),
        tag,
    )


# --------------------------------------------------------------------------------------------
# describing a function as OpenSim holds it


def describe(f):
    """{type, <numeric properties>, function: nested} of an OpenSim Function."""
    out = {"type": f.getConcreteClassName()}
    for i in range(f.getNumProperties()):
        p = f.getPropertyByIndex(i)
        name = p.getName()
        if p.isObjectProperty():
            if p.size() > 0:
                inner = osim.Function.safeDownCast(p.getValueAsObject(0))
                if inner is not None:
                    out[name] = describe(inner)
            continue
        tname = p.getTypeName()
        if tname == "double":
            vals = [num(osim.PropertyHelper.getValueDouble(p, k)) for k in range(p.size())]
            out[name] = vals
        elif tname == "int":
            out[name] = [osim.PropertyHelper.getValueInt(p, k) for k in range(p.size())]
        elif tname == "Vector" and out["type"] == "PolynomialFunction" and name == "coefficients":
            vec = osim.PolynomialFunction.safeDownCast(f).getCoefficients()
            out[name] = [num(vec.get(k)) for k in range(vec.size())]
        else:
            raise RuntimeError("unhandled property %s of type %s in %s" % (name, tname, out["type"]))
    return out


def knots_of(desc):
    """Abscissae of a tabulated description (innermost for MultiplierFunction), or None."""
    while desc.get("type") == "MultiplierFunction" and "function" in desc:
        desc = desc["function"]
    x = desc.get("x")
    if x:
        return [float(v) for v in x]
    if desc.get("type") == "StepFunction":
        return [
            float(desc["transition_start_time"][0]),
            float(desc["transition_end_time"][0]),
        ]
    return None


def sample_points(desc):
    """Deterministic sample abscissae for one function."""
    x = knots_of(desc)
    pts = set()
    if not x:
        for v in (-3.0, -1.5, -0.5, -1e-14, 0.0, 1e-14, 0.25, 0.7853981633974483, 1.0, 2.2, 3.0):
            pts.add(v)
        return sorted(pts)
    x = sorted(x)
    lo, hi = x[0], x[-1]
    span = hi - lo if hi > lo else 1.0
    for xi in x:
        pts.add(xi)
        pts.add(xi - 1e-14)
        pts.add(xi + 1e-14)
    for a, b in zip(x[:-1], x[1:]):
        for frac in (0.25, 0.5, 0.75):
            pts.add(a + frac * (b - a))
    # both sides of the 2e-13 end-knot tolerance
    for e in (lo, hi):
        for d in (-3e-13, -1e-13, 1e-13, 3e-13):
            pts.add(e + d)
    # beyond the ends
    for frac in (0.01, 0.3, 1.0):
        pts.add(lo - frac * span)
        pts.add(hi + frac * span)
    return sorted(pts)


def evaluate(f, xs):
    d1 = osim.StdVectorInt([0])
    d2 = osim.StdVectorInt([0, 0])
    out = []
    for x in xs:
        v = osim.Vector(1, x)
        rec = {"x": num(x), "value": num(f.calcValue(v))}
        for key, comp in (("d1", d1), ("d2", d2)):
            try:
                rec[key] = num(f.calcDerivative(comp, v))
            except Exception:  # OpenSim throws for unavailable orders
                rec[key] = "error"
        out.append(rec)
    return out


# --------------------------------------------------------------------------------------------
# synthetic cases


def lin(a, b, n):
    return [a + (b - a) * i / (n - 1) for i in range(n)]


def synthetic_cases():
    """(name, xml, note) of every synthetic case."""
    cases = []

    def add(name, xml, note=""):
        cases.append((name, xml, note))

    # Constant, LinearFunction, PolynomialFunction
    add("constant", "<Constant><value>-0.7</value></Constant>")
    add("linear", "<LinearFunction><coefficients>1.7 -0.3</coefficients></LinearFunction>")
    add("linear_identity", "<LinearFunction><coefficients>1 0</coefficients></LinearFunction>")
    add("polynomial_deg0", "<PolynomialFunction><coefficients>2.5</coefficients></PolynomialFunction>")
    add(
        "polynomial_deg3",
        "<PolynomialFunction><coefficients>0.5 -1.25 2 0.125</coefficients></PolynomialFunction>",
    )
    add(
        "polynomial_deg5",
        "<PolynomialFunction><coefficients>0.01 -0.2 0.3 1.1 -0.7 0.9</coefficients></PolynomialFunction>",
    )
    add("sine", "<Sine><amplitude>0.8</amplitude><omega>2.5</omega><phase>0.3</phase><offset>-0.1</offset></Sine>")
    add(
        "step_up",
        "<StepFunction><transition_start_time>-0.5</transition_start_time>"
        "<transition_end_time>1.5</transition_end_time><start_value>0.2</start_value>"
        "<end_value>1.7</end_value></StepFunction>",
    )
    add(
        "step_reversed_time",
        "<StepFunction><transition_start_time>1</transition_start_time>"
        "<transition_end_time>-1</transition_end_time><start_value>2</start_value>"
        "<end_value>-1</end_value></StepFunction>",
    )

    # SimmSpline
    add("simm_n2", xy_xml("SimmSpline", [-0.3, 0.9], [0.1, -0.5]))
    add("simm_n3_parabola", xy_xml("SimmSpline", [0, 1, 2], [0, 1, 4]), "x^2 exactly")
    add("simm_n3_uneven", xy_xml("SimmSpline", [-1.0, 0.2, 2.5], [0.3, -0.4, 1.9]))
    xc = [-1.0, -0.2, 0.7, 1.9]
    add("simm_n4_cubic", xy_xml("SimmSpline", xc, [v ** 3 - 2 * v + 0.5 for v in xc]), "cubic exactly")
    xu = [0.0, 0.05, 0.3, 0.31, 0.9, 1.6, 1.65, 2.4, 3.3, 3.35, 4.0, 5.2]
    add("simm_n12_uneven", xy_xml("SimmSpline", xu, [math.sin(1.3 * v) + 0.1 * v for v in xu]))
    xm = lin(-1.5707963267948966, 1.5707963267948966, 31)
    add("simm_n31_sin", xy_xml("SimmSpline", xm, [math.sin(v) for v in xm]))
    xt = [0.0, 1e-9, 0.5, 1.0, 1.0 + 3e-8, 2.0]
    add("simm_tiny_spacing", xy_xml("SimmSpline", xt, [0.0, 1e-9, 0.4, 0.9, 0.9, 1.5]), "widths floored at 1e-7")
    xd = [0.0, 0.5, 0.5, 1.0, 1.5]
    add("simm_repeated_x", xy_xml("SimmSpline", xd, [0.0, 0.2, 0.25, 0.6, 0.3]), "repeated abscissa")
    xl = [95.0, 100.0, 104.5, 110.0, 120.0]
    add("simm_large_x", xy_xml("SimmSpline", xl, [0.001, 0.004, 0.002, -0.003, 0.0]))
    add("simm_n1_opensim_nan", xy_xml("SimmSpline", [0.5], [2.0]), "OpenSim: NaN everywhere; handsim rejects")

    # PiecewiseLinearFunction
    add("pwl_n2", xy_xml("PiecewiseLinearFunction", [-1.5708, 0.349066], [0.03804, 0.0]))
    xp = [-2.0, -0.5, 0.1, 0.15, 1.0, 3.0]
    add("pwl_n6_uneven", xy_xml("PiecewiseLinearFunction", xp, [1.0, -0.5, 0.2, 0.9, 0.9, -2.0]))
    add(
        "pwl_repeated_x",
        xy_xml("PiecewiseLinearFunction", [0.0, 1.0, 1.0, 2.0], [0.0, 1.0, 3.0, 2.0]),
        "repeated abscissa: width floored at 1e-7",
    )
    add("pwl_tiny_spacing", xy_xml("PiecewiseLinearFunction", [0.0, 1e-8, 1.0], [0.0, 1.0, 2.0]))

    # PiecewiseConstantFunction
    add("pwc_n1", xy_xml("PiecewiseConstantFunction", [0.3], [1.25]))
    add("pwc_n2", xy_xml("PiecewiseConstantFunction", [0.0, 1.0], [2.0, 3.0]))
    add(
        "pwc_n6",
        xy_xml("PiecewiseConstantFunction", [0.0, 0.5, 1.0, 1.5, 2.0, 2.5], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
        "interior knots: the bisection decides",
    )

    # GCVSpline
    def gcv(name, m, var, x, y, note=""):
        extra = "<half_order>%d</half_order><error_variance>%s</error_variance>" % (m, fmt(var))
        add(name, xy_xml("GCVSpline", x, y, extra), note)

    gcv("gcv_m1_n2", 1, 0.0, [0.0, 1.0], [0.5, 1.5], "linear; constant hold outside")
    x5 = [0.0, 0.3, 1.1, 1.5, 2.6]
    gcv("gcv_m1_n5", 1, 0.0, x5, [0.2, 0.9, -0.4, 0.1, 0.7])
    gcv("gcv_m2_n4", 2, 0.0, [0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 4.0, 9.0])
    gcv("gcv_m2_n5_squares", 2, 0.0, [0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 4.0, 9.0, 16.0])
    xg = [0.0, 0.1, 0.35, 0.4, 1.0, 1.7, 1.75, 2.5, 3.1, 4.0]
    yg = [math.cos(1.7 * v) + 0.2 * v for v in xg]
    gcv("gcv_m2_n10_uneven", 2, 0.0, xg, yg)
    x6 = [0.0, 0.4, 0.9, 1.3, 2.0, 2.2]
    gcv("gcv_m3_n6", 3, 0.0, x6, [math.exp(-v) for v in x6])
    x15 = lin(-1.0, 2.0, 15)
    gcv("gcv_m3_n15", 3, 0.0, x15, [math.sin(2.0 * v) for v in x15])
    gcv("gcv_m4_n10", 4, 0.0, lin(0.0, 1.0, 10), [v ** 4 - v for v in lin(0.0, 1.0, 10)])
    x20 = lin(0.0, 2.0, 20)
    noise = [0.03 * math.sin(37.0 * i + 0.5) for i in range(20)]
    y20 = [math.sin(2.0 * v) + e for v, e in zip(x20, noise)]
    gcv("gcv_m2_n20_smooth", 2, 1e-3, x20, y20, "smoothing, error variance 1e-3")
    gcv("gcv_m3_n20_smooth", 3, 1e-4, x20, y20, "smoothing, error variance 1e-4")
    gcv("gcv_m2_n20_gcv", 2, -1.0, x20, y20, "negative variance: GCV criterion")
    gcv("gcv_m2_n20_heavy", 2, 10.0, x20, y20, "variance far above the data: p at its upper clamp")
    gcv("gcv_m1_n20_smooth", 1, 1e-2, x20, y20, "linear smoothing spline")
    gcv("gcv_m3_n20_gcv", 3, -1.0, x20, y20, "quintic, GCV criterion")
    gcv("gcv_m4_n20_smooth", 4, 1e-4, x20, y20, "heptic smoothing")

    # MultiplierFunction
    add(
        "multiplier_simm",
        "<MultiplierFunction><function>"
        + xy_xml("SimmSpline", [0.0, 0.5, 1.2, 2.0], [0.01, 0.02, 0.0, -0.01])
        + "</function><scale>1.3</scale></MultiplierFunction>",
    )
    add(
        "multiplier_nested_linear",
        "<MultiplierFunction><function><MultiplierFunction><function>"
        "<LinearFunction><coefficients>2 1</coefficients></LinearFunction>"
        "</function><scale>0.5</scale></MultiplierFunction></function><scale>-3</scale>"
        "</MultiplierFunction>",
    )
    return cases


# --------------------------------------------------------------------------------------------
# real models


def model_functions(path):
    """(owner, function) of every supported function inside the model, in property order."""
    model = osim.Model(path)
    found = []
    skipped = {}

    def walk(obj, owner):
        comp = osim.Component.safeDownCast(obj)
        if comp is not None:
            owner = comp.getAbsolutePathString()
        for i in range(obj.getNumProperties()):
            p = obj.getPropertyByIndex(i)
            if not p.isObjectProperty():
                continue
            for k in range(p.size()):
                child = p.getValueAsObject(k)
                label = p.getName() if p.size() == 1 else "%s[%d]" % (p.getName(), k)
                f = osim.Function.safeDownCast(child)
                if f is not None:
                    t = f.getConcreteClassName()
                    if t in SUPPORTED:
                        found.append((owner + ":" + label, f))
                    else:
                        skipped[t] = skipped.get(t, 0) + 1
                    continue
                sub = osim.Component.safeDownCast(child)
                walk(child, owner if sub is not None else owner + ":" + label)

    walk(model, "")
    # the functions live inside the model: return it too so that it outlives them
    return model, found, skipped


# --------------------------------------------------------------------------------------------


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as fh:
        json.dump(data, fh, sort_keys=True, indent=1, allow_nan=False)
        fh.write("\n")
    print("wrote", os.path.relpath(path, REPO))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--models",
        default=os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models")),
    )
    ap.add_argument("--out", default=os.path.join(REPO, "tests", "reference", "functions"))
    args = ap.parse_args()

    header = {
        "generator": "tools/oracle/functions.py",
        "opensim_version": osim.GetVersion(),
    }

    # synthetic
    cases = []
    for name, xml, note in synthetic_cases():
        f = from_xml(xml)
        samples = evaluate(f, sample_points(describe(f)))
        # described after evaluation: GCVSpline's coefficients are then the fitted ones
        cases.append({"name": name, "note": note, "function": describe(f), "samples": samples})
    write(os.path.join(args.out, "synthetic.json"), dict(header, cases=cases))

    # models
    for rel in MODELS:
        path = os.path.join(args.models, rel)
        if not os.path.exists(path):
            print("SKIPPED: model not found:", path, file=sys.stderr)
            continue
        model, found, skipped = model_functions(path)
        recs = []
        for owner, f in found:
            samples = evaluate(f, sample_points(describe(f)))
            recs.append({"owner": owner, "function": describe(f), "samples": samples})
        name = os.path.splitext(os.path.basename(rel))[0]
        write(
            os.path.join(args.out, name + ".json"),
            dict(header, model=rel, functions=recs, skipped_types=skipped),
        )
        del model


if __name__ == "__main__":
    main()
