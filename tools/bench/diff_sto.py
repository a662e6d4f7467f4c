"""Compares two OpenSim .sto/.mot files (or two folders of them) column by column.

usage: diff_sto.py A B [--abs TOL] [--rel TOL] [--columns N]

A and B are files, or folders: then every *.sto in A is compared with the file of the same name
in B (files only in one folder are listed). Columns are matched by label (both files must have
the same rows, matched by index; their times must agree to 1e-12 s). For each file it prints the
worst absolute difference, where (column, time), and the N worst columns. A value passes when
|a - b| <= abs or |a - b| <= rel * |b| (B is taken as the reference). Exit code 1 if any value
fails or the files do not line up, 0 otherwise. Needs only the Python standard library.

Example (handsim vs OpenSim AnalyzeTool):
    handsim analyze --model M.osim --coordinates motion.mot --out out --name run --precision 17
    python3 tools/bench/diff_sto.py out ref_folder --abs 1e-6 --rel 1e-3
"""
import math
import os
import sys


def read_sto(path):
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    except StopIteration:
        raise SystemExit(f"{path}: no 'endheader' line")
    header = lines[:end]
    labels = lines[end + 1].split("\t") if "\t" in lines[end + 1] else lines[end + 1].split()
    rows = []
    for k, l in enumerate(lines[end + 2:]):
        if not l.strip():
            continue
        fields = l.split("\t") if "\t" in l else l.split()
        if len(fields) != len(labels):
            raise SystemExit(f"{path}:{end + 3 + k}: {len(fields)} fields, {len(labels)} labels")
        rows.append([float(x) for x in fields])
    in_degrees = any(h.strip().lower() == "indegrees=yes" for h in header)
    return labels, rows, in_degrees


def compare(a_path, b_path, abs_tol, rel_tol, n_worst):
    la, ra, da = read_sto(a_path)
    lb, rb, db = read_sto(b_path)
    problems = []
    if da != db:
        problems.append(f"inDegrees differs ({da} vs {db})")
    if len(ra) != len(rb):
        problems.append(f"{len(ra)} rows vs {len(rb)} rows")
    only_a = [l for l in la if l not in lb]
    only_b = [l for l in lb if l not in la]
    if only_a or only_b:
        problems.append(f"columns only in A: {only_a}, only in B: {only_b}")
    ia = {l: i for i, l in enumerate(la)}
    worst = []  # (abs diff, label, time, a, b, fails)
    failures = 0
    for j, label in enumerate(lb):
        if label not in ia:
            continue
        i = ia[label]
        col_worst = (0.0, label, float("nan"), 0.0, 0.0)
        for ka, kb in zip(ra, rb):
            if label != lb[0] and abs(ka[0] - kb[0]) > 1e-12:
                problems.append(f"time {ka[0]} vs {kb[0]}")
                break
            a, b = ka[i], kb[j]
            if math.isnan(a) and math.isnan(b):
                continue
            d = abs(a - b)
            if math.isnan(d) or (d > abs_tol and d > rel_tol * abs(b)):
                failures += 1
            if math.isnan(d) or d > col_worst[0]:
                col_worst = (d, label, kb[0], a, b)
        worst.append(col_worst)
    worst.sort(key=lambda w: -w[0] if not math.isnan(w[0]) else -math.inf)
    name = os.path.basename(b_path)
    if worst:
        d, label, t, a, b = worst[0]
        if d == 0:
            print(f"{name}: identical")
        else:
            print(f"{name}: worst |diff| {d:.3e} in {label} at t={t:g} ({a!r} vs {b!r}); "
                  f"{failures} values outside tolerance")
        for d, label, t, a, b in worst[1:n_worst]:
            if d > 0:
                print(f"    {label}: {d:.3e} at t={t:g}")
    for p in problems:
        print(f"{name}: {p}")
    return failures == 0 and not problems


def main():
    args = sys.argv[1:]

    def opt(name, default):
        if name in args:
            k = args.index(name)
            v = args[k + 1]
            del args[k:k + 2]
            return float(v)
        return default

    abs_tol = opt("--abs", 0.0)
    rel_tol = opt("--rel", 0.0)
    n_worst = int(opt("--columns", 3))
    if len(args) != 2:
        raise SystemExit(__doc__)
    a, b = args
    ok = True
    if os.path.isdir(a) and os.path.isdir(b):
        names_a = sorted(f for f in os.listdir(a) if f.endswith(".sto"))
        names_b = set(f for f in os.listdir(b) if f.endswith(".sto"))
        for n in names_a:
            if n in names_b:
                ok &= compare(os.path.join(a, n), os.path.join(b, n), abs_tol, rel_tol, n_worst)
            else:
                print(f"{n}: only in {a}")
        for n in sorted(names_b - set(names_a)):
            print(f"{n}: only in {b}")
    else:
        ok = compare(a, b, abs_tol, rel_tol, n_worst)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
