#!/usr/bin/env python3
"""OpenSim 4.6 reference for bodies with invalid inertias (behaviour 64): handsim's own
tests/reference/invalid_inertia/invalid_inertia.osim (a body on a universal joint with inertia 8.5 50 8.5 —
triangle inequality violated —, a massless body with inertia 1 1 1 welded to it, a pendulum whose
product of inertia 0.9 exceeds Ixx/2), setup invalid_inertia.setup.json in the same folder (schema
handsim-forward-setup-1; model path relative to that folder).

Records the inertias OpenSim's Body::getInertia gives after initSystem: the release wheel's
Simbody does not check inertias, so the unphysical ones are kept as written; the massless one is
zeroed with a warning. handsim's Simbody checks (inside realizeTopology), so handsim takes
OpenSim's own fallback for a refused inertia, a sphere with |(Ixx, Iyy, Izz)|/sqrt(3) on the
diagonal (what a debug-built OpenSim does). The run is therefore made with those spheres set on
the OpenSim model (Body::setInertia): a Manager (RungeKuttaMerson, every internal step) records
every state and its derivatives (tools/oracle/muscle_forward.py's run_variant; no muscles).

Output: tests/reference/invalid_inertia/invalid_inertia.json (sorted keys, floats by repr).
Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/invalid_inertia.py   (about a second)
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forward_common as fc  # noqa: E402
import muscle_forward as mf  # noqa: E402

import math  # noqa: E402

import opensim as osim  # noqa: E402

REPO = fc.REPO
DIR = os.path.join(REPO, "tests", "reference", "invalid_inertia")
SETUP = os.path.join(DIR, "invalid_inertia.setup.json")
OUT = os.path.join(DIR, "invalid_inertia.json")


def inertias(model):
    out = {}
    bodies = model.getBodySet()
    for i in range(bodies.getSize()):
        b = bodies.get(i)
        inertia = b.getInertia()
        m, p = inertia.getMoments(), inertia.getProducts()
        out[b.getName()] = [float(m.get(k)) for k in range(3)] + [float(p.get(k)) for k in range(3)]
    return out


# bodies whose inertia Simbody's debug check refuses, and OpenSim's fallback diagonal for them
# (Body::getInertia: Ivec.getSubVec<3>(0).norm()/sqrt(3.0))
REFUSED = {"b": (8.5, 50.0, 8.5), "d": (1.0, 1.0, 1.0)}


def sphere(moments):
    x, y, z = moments
    return math.sqrt(x * x + y * y + z * z) / math.sqrt(3.0)


def with_fallback_spheres(build):
    def wrapped(setup):
        model = build(setup)
        for name, moments in REFUSED.items():
            model.updBodySet().get(name).setInertia(osim.Inertia(sphere(moments)))
        return model
    return wrapped


def main():
    fc.MODELS_DIR = DIR
    setup = fc.load_setup(SETUP)
    model = fc.build_model(setup)
    model.initSystem()
    release = inertias(model)
    fc.build_model = with_fallback_spheres(fc.build_model)
    fallback = fc.build_model(setup)
    fallback.initSystem()
    result = {"generator": fc.generator("tools/oracle/invalid_inertia.py", SETUP, setup),
              "inertias": release, "fallback_inertias": inertias(fallback),
              "variants": {"spheres": mf.run_variant(setup, {})}}
    fc.write_json(result, OUT)
    print(f"invalid_inertia.py: {result['variants']['spheres']['steps']} steps", file=sys.stderr)


if __name__ == "__main__":
    main()
