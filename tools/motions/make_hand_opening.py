#!/usr/bin/env python3
"""A smooth synthetic hand opening and closing for the ARMS hand model (no OpenSim needed).

Writes tools/motions/hand_opening.mot (or the path given as the only argument): 51 frames over
1 s (50 Hz). Every finger and thumb flexion coordinate moves from a closed posture at t = 0 to
an open one at t = 0.5 s and back, q(t) = closed + (open - closed) * (1 - cos(2 pi t)) / 2, so
speeds and accelerations are smooth and small. Wrist, abduction and the ring/little CMC stay at
0; dependent (coupled) coordinates are left out (AnalyzeTool assembles them; InverseDynamicsTool
holds them at their defaults). Angles are in degrees (inDegrees=yes); every column written is a
Rotational coordinate, so OpenSim converts all of them (behaviour 11 concerns only Coupled
columns such as `flexion` and `deviation`, which are not written).

Run:  python3 tools/motions/make_hand_opening.py [OUT.mot]
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
N_FRAMES = 51
DURATION = 1.0

# (closed, open) in degrees, inside the ARMS coordinate ranges
POSTURES = {
    "cmc_flexion": (-15.0, 0.0),
    "mp_flexion": (30.0, 0.0),
    "ip_flexion": (40.0, 0.0),
    "2mcp_flexion": (45.0, 0.0),
    "2pm_flexion": (45.0, 5.0),
    "2md_flexion": (30.0, 5.0),
    "3mcp_flexion": (45.0, 0.0),
    "3pm_flexion": (45.0, 5.0),
    "3md_flexion": (30.0, 5.0),
    "4mcp_flexion": (45.0, 0.0),
    "4pm_flexion": (45.0, 5.0),
    "4md_flexion": (30.0, 5.0),
    "5mcp_flexion": (45.0, 0.0),
    "5pm_flexion": (45.0, 5.0),
    "5md_flexion": (30.0, 5.0),
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "hand_opening.mot")
    names = list(POSTURES)
    times = [DURATION * k / (N_FRAMES - 1) for k in range(N_FRAMES)]
    with open(out, "w") as f:
        f.write("hand_opening\nversion=1\n")
        f.write(f"nRows={N_FRAMES}\nnColumns={len(names) + 1}\ninDegrees=yes\nendheader\n")
        f.write("\t".join(["time"] + names) + "\n")
        for t in times:
            s = 0.5 * (1.0 - math.cos(2.0 * math.pi * t / DURATION))
            row = [repr(t)]
            for n in names:
                closed, opened = POSTURES[n]
                row.append(repr(closed + (opened - closed) * s))
            f.write("\t".join(row) + "\n")
    print(f"wrote {out}: {N_FRAMES} frames, {len(names)} coordinates", file=sys.stderr)


if __name__ == "__main__":
    main()
