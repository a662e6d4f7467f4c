"""Writes flexion_sweep.mot: a 1 s grasp-like sweep of our finger model (plain Python, no OpenSim).

MCP flexion 0 -> 80 deg, PIP 0 -> 90 deg on a smooth (cosine) profile, MCP abduction 0;
DIP is left out: it is the dependent coordinate of the PIP-DIP coupler, so assembly sets it.
Degrees, as motions from the OpenSim GUI usually are (inDegrees=yes).
"""
import math
import os

FRAMES = 51
here = os.path.dirname(os.path.abspath(__file__))
rows = []
for i in range(FRAMES):
    t = i / (FRAMES - 1)
    s = 0.5 - 0.5 * math.cos(math.pi * t)
    rows.append((t, 0.0, 80.0 * s, 90.0 * s))
labels = ["time", "mcp_abduction", "mcp_flexion", "pip_flexion"]
with open(os.path.join(here, "flexion_sweep.mot"), "w") as f:
    f.write("flexion_sweep\nversion=1\n")
    f.write(f"nRows={len(rows)}\nnColumns={len(labels)}\ninDegrees=yes\nendheader\n")
    f.write("\t".join(labels) + "\n")
    for r in rows:
        f.write("\t".join(repr(round(v, 12)) for v in r) + "\n")
