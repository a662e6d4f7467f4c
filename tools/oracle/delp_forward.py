#!/usr/bin/env python3
"""OpenSim 4.6 reference for Delp1990Muscle_Deprecated forward dynamics on handsim's own
tests/reference/delp_forward/delp_slider.osim (a block on a slider held by three Delp muscles),
setup tests/reference/delp_forward/delp_slider.setup.json (schema handsim-forward-setup-1, read
with tools/oracle/forward_common.py; its model path is relative to that folder).

initSystem (activation, fibre length and fibre velocity states 0), equilibrateMuscles (SIMM's
computeIsometricForce at activation 0), Manager (RungeKuttaMerson at the setup's accuracy, every
internal step) to the final time; every row re-realized to Acceleration records all state
derivatives. Muscle outputs are not recorded: in OpenSim 4.6 every getter of this class that needs
MuscleLengthInfo throws "calcActiveForce() NOT IMPLEMENTED" (muscles: {} in the output).

Output: tests/reference/delp_forward/delp_slider.json (the layout of muscle_forward.py's
variants, sorted keys, floats by repr).
Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/delp_forward.py   (a few seconds)
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forward_common as fc  # noqa: E402

import opensim as osim  # noqa: E402

REPO = fc.REPO
DIR = os.path.join(REPO, "tests", "reference", "delp_forward")
SETUP = os.path.join(DIR, "delp_slider.setup.json")
OUT = os.path.join(DIR, "delp_slider.json")


def run(setup):
    model = fc.build_model(setup)
    model.finalizeFromProperties()
    state = fc.initial_state(model, setup)
    manager = fc.make_manager(model, setup)
    manager.initialize(state)
    manager.integrate(float(setup["final_time"]))
    table = manager.getStatesTable()
    labels = list(table.getColumnLabels())
    times = list(table.getIndependentColumn())
    rows = [[table.getRowAtIndex(i)[j] for j in range(table.getNumColumns())]
            for i in range(table.getNumRows())]
    traj = osim.StatesTrajectory.createFromStatesTable(model, table)
    sv = model.getStateVariableNames()
    snames = [sv.get(i) for i in range(sv.getSize())]
    derivs = []
    for k in range(traj.getSize()):
        s = traj.get(k)
        model.realizeAcceleration(s)
        derivs.append([model.getStateVariableDerivativeValue(s, n) for n in snames])
    return {"properties": {}, "labels": labels, "times": times, "states": rows,
            "derivative_labels": snames, "derivatives": derivs, "muscles": {},
            "steps": len(times) - 1}


def main():
    fc.MODELS_DIR = DIR
    setup = fc.load_setup(SETUP)
    result = {"generator": fc.generator("tools/oracle/delp_forward.py", SETUP, setup),
              "variants": {"file": run(setup)}}
    fc.write_json(result, OUT)
    print(f"delp_forward.py: {result['variants']['file']['steps']} steps", file=sys.stderr)


if __name__ == "__main__":
    main()
