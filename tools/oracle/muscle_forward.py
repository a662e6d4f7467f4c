#!/usr/bin/env python3
"""OpenSim 4.6 reference for Millard2012EquilibriumMuscle forward dynamics on a small model:
Tug_of_War_Millard (a block on a slider between two muscles), setup
tests/reference/muscle_forward/tug_of_war.setup.json (schema handsim-forward-setup-1, read with
tools/oracle/forward_common.py), in four muscle variants made by property setters on both muscles:

  damped            the file as is (fiber_damping 0.1: the damped compliant-tendon model)
  undamped          fiber_damping 0 (classic Hill model: velocity from the inverse FV curve)
  rigid             ignore_tendon_compliance true (no fibre-length state)
  no_activation     ignore_activation_dynamics true (activation = excitation)

Each variant: build the setup's model, apply the variant, initSystem, equilibrateMuscles, Manager
(RungeKuttaMerson at the setup's accuracy, every internal step), integrate to the final time. For
every row of the states table the script re-realizes the state to Dynamics and records each
muscle's tendon force, active and passive fibre force, fibre length and velocity, activation and
path length, and the derivatives of every state variable (getStateVariableDerivativeValue after
realizeAcceleration: q̇, u̇, activation and fibre-length rates) — these compare handsim's
equations at identical states, independent of the integrator's step sequence.

Output: tests/reference/muscle_forward/tug_of_war.json (sorted keys, floats by repr):
  generator (script, OpenSim version, model sha256, setup sha256),
  variants.<name>.properties (what was changed), .labels (states-table column labels),
  .times, .states (rows), .muscles.<muscle>.<quantity> (per row), .derivative_labels (state
  variable names), .derivatives (per row), .steps (rows − 1).
Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/muscle_forward.py   (about 2 s)
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forward_common as fc  # noqa: E402
import opensim as osim  # noqa: E402

REPO = fc.REPO
SETUP = os.path.join(REPO, "tests", "reference", "muscle_forward", "tug_of_war.setup.json")
OUT = os.path.join(REPO, "tests", "reference", "muscle_forward", "tug_of_war.json")

VARIANTS = {
    "damped": {},
    "undamped": {"fiber_damping": 0.0},
    "rigid": {"ignore_tendon_compliance": True},
    "no_activation": {"ignore_activation_dynamics": True},
}


def apply_variant(model, props):
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        m = osim.Millard2012EquilibriumMuscle.safeDownCast(muscles.get(i))
        for k, v in props.items():
            getattr(m, "set_" + k)(v)


def run_variant(setup, props):
    model = fc.build_model(setup)
    apply_variant(model, props)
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
    muscles = model.getMuscles()
    names = [muscles.get(i).getName() for i in range(muscles.getSize())]
    out = {n: {k: [] for k in ("tendon_force", "active_fiber_force", "passive_fiber_force",
                                "fiber_length", "fiber_velocity", "activation", "length")}
           for n in names}
    sv = model.getStateVariableNames()
    snames = [sv.get(i) for i in range(sv.getSize())]
    derivs = []
    for k in range(traj.getSize()):
        s = traj.get(k)
        model.realizeAcceleration(s)
        derivs.append([model.getStateVariableDerivativeValue(s, n) for n in snames])
        for n in names:
            m = muscles.get(n)
            o = out[n]
            o["tendon_force"].append(m.getTendonForce(s))
            o["active_fiber_force"].append(m.getActiveFiberForce(s))
            o["passive_fiber_force"].append(m.getPassiveFiberForce(s))
            o["fiber_length"].append(m.getFiberLength(s))
            o["fiber_velocity"].append(m.getFiberVelocity(s))
            o["activation"].append(m.getActivation(s))
            o["length"].append(m.getLength(s))
    return {"properties": props, "labels": labels, "times": times, "states": rows,
            "derivative_labels": snames, "derivatives": derivs,
            "muscles": out, "steps": len(times) - 1}


def main():
    setup = fc.load_setup(SETUP)
    mp = fc.model_path(setup)
    if not os.path.exists(mp):
        print(f"SKIPPED: {mp} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return
    result = {"generator": fc.generator("tools/oracle/muscle_forward.py", SETUP, setup),
              "variants": {name: run_variant(setup, props) for name, props in VARIANTS.items()}}
    fc.write_json(result, OUT)
    for name, v in result["variants"].items():
        print(f"muscle_forward.py: {name}: {v['steps']} steps", file=sys.stderr)


if __name__ == "__main__":
    main()
