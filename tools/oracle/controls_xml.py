#!/usr/bin/env python3
"""OpenSim 4.6 reference for ControlSet XML controls files (`<ControlSet>` of `ControlLinear`,
as CMC and ForwardTool's `controls_file` use): OpenSim itself writes a ControlSet with four
ControlLinear controls covering both `use_steps` settings and both `extrapolate` settings (nodes at
uneven times), then evaluates each with `ControlLinear.getControlValue(t)` on a time grid that
reaches before the first and after the last node, and at the nodes themselves.

Output: tests/reference/controls/controls.xml (written by OpenSim's `ControlSet.print`) and
tests/reference/controls/controls.json (sorted keys, floats by repr): per control its name,
use_steps, extrapolate, nodes, and the values at `times`.
Run:    ${HANDSIM_PYTHON:-python3} tools/oracle/controls_xml.py   (well under a second)
"""
import json
import os

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "controls")

CONTROLS = [
    ("FDS.excitation", False, True, [(0.0, 0.1), (0.05, 0.6), (0.12, 0.3), (0.2, 0.9)]),
    ("FDP.excitation", False, False, [(0.01, 0.2), (0.07, 0.8), (0.15, 0.4)]),
    ("EDC.excitation", True, True, [(0.0, 0.05), (0.04, 0.5), (0.1, 0.25), (0.18, 0.7)]),
    ("LUM.excitation", True, False, [(0.02, 0.3), (0.09, 0.1), (0.16, 0.6)]),
]


def main():
    os.makedirs(OUT, exist_ok=True)
    cs = osim.ControlSet()
    cs.setName("handsim_controls_reference")
    for name, steps, extrap, nodes in CONTROLS:
        c = osim.ControlLinear()
        c.setName(name)
        c.setUseSteps(steps)
        c.setExtrapolate(extrap)
        for t, v in nodes:
            c.setControlValue(t, v)
        cs.cloneAndAppend(c)
    xml = os.path.join(OUT, "controls.xml")
    cs.printToXML(xml)
    back = osim.ControlSet(xml)
    times = [round(-0.03 + 0.0025 * k, 10) for k in range(110)]
    times += sorted({t for _, _, _, nodes in CONTROLS for t, _ in nodes})
    out = {"times": times, "controls": []}
    for i in range(back.getSize()):
        c = osim.ControlLinear.safeDownCast(back.get(i))
        name, steps, extrap, nodes = CONTROLS[i]
        out["controls"].append({
            "name": c.getName(), "use_steps": c.getUseSteps(), "extrapolate": c.getExtrapolate(),
            "nodes": [[t, v] for t, v in nodes],
            "values": [c.getControlValue(t) for t in times],
        })
    with open(os.path.join(OUT, "controls.json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    main()
