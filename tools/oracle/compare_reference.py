"""Compares two reference trees (committed vs regenerated) and fails on drift.

Text is compared exactly, except that numbers may differ by a relative 1e-12 (scaled by
max(|a|, 1e-300)); that absorbs last-bit differences between CPUs running the same OpenSim wheel
while catching any real change. Files present in one tree only are drift too.

usage: compare_reference.py COMMITTED_DIR REGENERATED_DIR
"""
import os
import re
import sys

NUM = re.compile(r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf|nan)", re.I)
REL = 1e-12
# Logs OpenSim writes into its working folder (gitignored), not reference data.
IGNORED = {"opensim.log"}


def files(root):
    out = set()
    for d, _, fs in os.walk(root):
        for f in fs:
            if f in IGNORED:
                continue
            out.add(os.path.relpath(os.path.join(d, f), root))
    return out


def same(a, b):
    if a == b:
        return None
    ta, tb = NUM.split(a), NUM.split(b)
    na, nb = NUM.findall(a), NUM.findall(b)
    if ta != tb or len(na) != len(nb):
        return "text differs"
    worst = 0.0
    for x, y in zip(na, nb):
        if x == y:
            continue
        fx, fy = float(x), float(y)
        if fx != fx and fy != fy:
            continue
        rel = abs(fx - fy) / max(abs(fx), abs(fy), 1e-300)
        worst = max(worst, rel)
    return None if worst <= REL else f"numbers differ (worst relative {worst:.3g})"


def main():
    old, new = sys.argv[1], sys.argv[2]
    fo, fn = files(old), files(new)
    bad = []
    for f in sorted(fo ^ fn):
        bad.append(f"{f}: only in {'committed' if f in fo else 'regenerated'} tree")
    for f in sorted(fo & fn):
        with open(os.path.join(old, f), "rb") as h:
            a = h.read().decode("utf-8", "replace")
        with open(os.path.join(new, f), "rb") as h:
            b = h.read().decode("utf-8", "replace")
        why = same(a, b)
        if why:
            bad.append(f"{f}: {why}")
    if bad:
        print("reference files drifted from what OpenSim produces now:")
        for b in bad:
            print("  " + b)
        print("regenerate with tools/oracle/regenerate.sh and review the diff")
        sys.exit(1)
    print(f"reference files match ({len(fo)} files)")


if __name__ == "__main__":
    main()
