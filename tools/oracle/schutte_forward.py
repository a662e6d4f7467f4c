#!/usr/bin/env python3
"""OpenSim 4.6 reference for Schutte1993Muscle_Deprecated forward dynamics on handsim's own
tests/reference/schutte_forward/schutte_slider.osim (a block on a slider held by three Schutte
muscles), setup tests/reference/schutte_forward/schutte_slider.setup.json (schema
handsim-forward-setup-1, read with tools/oracle/forward_common.py; its model path is relative to
that folder, not to $HANDSIM_SHARED_MODELS).

OpenSim's own wrist model (opensim-models Models/WristModel/wrist.osim, 25 Schutte muscles) cannot
serve: every one of its bodies is massless, so OpenSim's accelerations are NaN there (it is a
kinematic model for moment arms); its muscles are checked state by state by schutte_muscle.py.

Build the model, initSystem (activation and fibre-length states 0), equilibrateMuscles (SIMM's
computeIsometricForce at activation 0), Manager (RungeKuttaMerson at the setup's accuracy, every
internal step) to the final time; every row re-realized to Acceleration records the muscles'
tendon force, active and passive fibre force, fibre length and velocity, activation, path length
and all state derivatives (tools/oracle/muscle_forward.py's run_variant).

Output: tests/reference/schutte_forward/schutte_slider.json (sorted keys, floats by repr).
Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/schutte_forward.py   (a few seconds)
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forward_common as fc  # noqa: E402
import muscle_forward as mf  # noqa: E402

REPO = fc.REPO
DIR = os.path.join(REPO, "tests", "reference", "schutte_forward")
SETUP = os.path.join(DIR, "schutte_slider.setup.json")
OUT = os.path.join(DIR, "schutte_slider.json")


def main():
    # the setup's model is our own file, next to the setup
    fc.MODELS_DIR = DIR
    setup = fc.load_setup(SETUP)
    result = {"generator": fc.generator("tools/oracle/schutte_forward.py", SETUP, setup),
              "variants": {"file": mf.run_variant(setup, {})}}
    fc.write_json(result, OUT)
    for name, v in result["variants"].items():
        print(f"schutte_forward.py: {name}: {v['steps']} steps", file=sys.stderr)


if __name__ == "__main__":
    main()
