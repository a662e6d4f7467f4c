#!/usr/bin/env python3
"""OpenSim 4.6 runs an exported task (`handsim task export`) by itself: the ForwardTool setup of
the export folder, for a short piece (default 0.02 s), with no script of ours in the loop.

EXPENSIVE on ARMS grip (the ForwardTool run takes OpenSim minutes; see the summary's
timing_not_reproducible and tools/oracle/README.md).

Input: an export folder (`--export DIR`), or, by default, the export of the frozen task
tests/reference/task_export/arms_grip.toml with the free controls of
tests/reference/task_export/arms_grip_controls.json, written by the Rust test
`frozen_grip_export_is_the_file_opensim_ran` (crates/tasks/tests/task_export_analytic.rs) into
$HANDSIM_TASK_EXPORT_OUT: the same files `handsim task export TASK --controls CONTROLS` writes.

The folder is first copied to a second temporary place (an export must be movable: its contact
meshes are referenced by relative file name), then `opensim.ForwardTool(<setup>)` loads the
model from there, `setFinalTime(T)`, `setResultsDir(<temporary>)` and `run()`. Its result files
are what any user of the export gets:
  <name>_states.sto                   Manager's states, every integrator step
  <name>_ForceReporter_forces.sto     every force's record values (contact forces, constraint
                                      forces included) at every step
  <name>_JointReaction_ReactionLoads.sto  reaction of the task's weld_reaction joints on the
                                      child, in the output's frame (fx fy fz mx my mz px py pz)
They are read as text (a ForceReporter file repeats the bare label `PotentialEnergy` of every
CoordinateLimitForce: it is prefixed with that force's name, as handsim labels it) and written,
decimated (rows 0, k, 2k, ... and the last; k = `decimate_every`), into
tests/reference/task_export/:
  arms_grip.states.sto, arms_grip.forces.sto, arms_grip.reactions.sto, arms_grip.summary.json
The summary records the generator (script, OpenSim version, sha256 of the task file, the
controls file and the base model, and the FNV-1a 64 hash of the exported .osim OpenSim ran —
the Rust test re-exports and must produce the same bytes), the run (rows, steps, reached time)
and the wall time.

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/task_export.py [--check-inputs]
      [--export DIR] [--final-time T] [--out DIR]
"""
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = "tools/oracle/task_export.py"
REF = os.path.join(REPO, "tests", "reference", "task_export")
NAME = "arms_grip"
TASK = os.path.join(REF, "arms_grip.toml")
CONTROLS = os.path.join(REF, "arms_grip_controls.json")
BASE_MODEL = "arms/Hand_Wrist_Model_for_development.osim"
DECIMATE_EVERY = 10
FINAL_TIME = 0.02


def arg(name, default=None):
    if name in sys.argv:
        return sys.argv[sys.argv.index(name) + 1]
    return default


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h ^= b
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def shared_models():
    return os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models"))


def read_storage(path):
    """(header lines, labels, rows) of an OpenSim Storage / .sto text file."""
    with open(path) as f:
        lines = f.read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    labels = lines[end + 1].split("\t")
    rows = [[float(x) for x in l.split("\t") if x.strip() != ""] for l in lines[end + 2:] if l.strip()]
    for r in rows:
        if len(r) != len(labels):
            raise RuntimeError(f"{path}: a row has {len(r)} values for {len(labels)} labels")
    return lines[:end], labels, rows


def unique_labels(labels):
    out = []
    for i, l in enumerate(labels):
        if l == "PotentialEnergy":
            l = out[i - 1] + ".PotentialEnergy"
        out.append(l)
    if len(set(out)) != len(out):
        raise RuntimeError("labels are not unique")
    return out


def write_storage(path, name, labels, rows, in_degrees):
    """A version-1 Storage text file, numbers as repr (exact), atomically."""
    text = [name, "version=1", f"nRows={len(rows)}", f"nColumns={len(labels)}",
            f"inDegrees={'yes' if in_degrees else 'no'}", "endheader", "\t".join(labels)]
    text += ["\t".join(repr(x) for x in r) for r in rows]
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(text) + "\n")
    os.replace(path + ".tmp", path)
    back = osim.Storage(path)
    if back.getSize() != len(rows):
        raise RuntimeError(f"{path}: OpenSim read back {back.getSize()} rows, wrote {len(rows)}")


def decimate(rows, every):
    keep = list(range(0, len(rows), every))
    if keep[-1] != len(rows) - 1:
        keep.append(len(rows) - 1)
    return [rows[i] for i in keep]


def write_json(obj, path):
    with open(path + ".tmp", "w") as f:
        json.dump(obj, f, indent=1, sort_keys=True, allow_nan=False)
        f.write("\n")
    os.replace(path + ".tmp", path)


def export_with_rust(out):
    """The export the Rust test checks (crates/tasks/tests/task_export_analytic.rs writes it to
    $HANDSIM_TASK_EXPORT_OUT); the same as `handsim task export TASK --controls CONTROLS`."""
    cmd = ["cargo", "test", "-q", "-p", "handsim-tasks", "--test", "task_export_analytic",
           "frozen_grip_export_is_the_file_opensim_ran", "--", "--exact"]
    print("running:", " ".join(cmd), file=sys.stderr)
    env = dict(os.environ, HANDSIM_TASK_EXPORT_OUT=out)
    subprocess.run(cmd, check=True, cwd=REPO, env=env)


def check_inputs(out_dir):
    summary = os.path.join(out_dir, f"{NAME}.summary.json")
    outputs = [os.path.join(out_dir, f"{NAME}.{k}.sto") for k in ("states", "forces", "reactions")]
    if not os.path.exists(summary):
        return [f"{os.path.relpath(summary, REPO)} missing"]
    with open(summary) as f:
        gen = json.load(f)["generator"]
    bad = [f"{os.path.relpath(p, REPO)} missing" for p in outputs if not os.path.exists(p)]
    if sha256(TASK) != gen["task_sha256"]:
        bad.append(f"{os.path.relpath(TASK, REPO)} changed since the reference was made")
    if sha256(CONTROLS) != gen["controls_sha256"]:
        bad.append(f"{os.path.relpath(CONTROLS, REPO)} changed since the reference was made")
    mp = os.path.join(shared_models(), BASE_MODEL)
    if not os.path.exists(mp):
        print(f"SKIPPED: {mp} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
    elif sha256(mp) != gen["base_model_sha256"]:
        bad.append(f"{BASE_MODEL}: model file changed (sha256 differs)")
    if gen["opensim_version"] != osim.GetVersion():
        bad.append(f"made with OpenSim {gen['opensim_version']}, this is {osim.GetVersion()}")
    if gen["script"] != SCRIPT:
        bad.append(f"made by {gen['script']}, expected {SCRIPT}")
    return bad


def main():
    out_dir = os.path.abspath(arg("--out", REF))
    if "--check-inputs" in sys.argv:
        bad = check_inputs(out_dir)
        for b in bad:
            print("error:", b, file=sys.stderr)
        sys.exit(1 if bad else 0)
    mp = os.path.join(shared_models(), BASE_MODEL)
    if not os.path.exists(mp):
        print(f"SKIPPED: {mp} not found (set HANDSIM_SHARED_MODELS)", file=sys.stderr)
        return
    final_time = float(arg("--final-time", FINAL_TIME))
    work = tempfile.mkdtemp(prefix="task_export_oracle_")
    try:
        export = arg("--export")
        if export is None:
            export = os.path.join(work, "export")
            export_with_rust(export)
        # The export must be movable: run it from a copy elsewhere.
        moved = os.path.join(work, "moved", "copy")
        shutil.copytree(export, moved)
        setups = [f for f in os.listdir(moved) if f.endswith("_forward_setup.xml")]
        if len(setups) != 1:
            raise RuntimeError(f"{export}: expected one *_forward_setup.xml, found {setups}")
        setup = os.path.join(moved, setups[0])
        osim_files = [f for f in os.listdir(moved) if f.endswith(".osim")]
        with open(os.path.join(moved, osim_files[0]), "rb") as f:
            model_hash = fnv1a64(f.read())
        results = os.path.join(work, "results")
        tool = osim.ForwardTool(setup)
        tool.setFinalTime(final_time)
        tool.setResultsDir(results)
        name = tool.getName()
        wall, cpu = time.time(), time.process_time()
        ok = tool.run()
        wall, cpu = time.time() - wall, time.process_time() - cpu
        if not ok:
            raise RuntimeError("ForwardTool.run() reported failure")
        files = {
            "states": (f"{name}_states.sto", False),
            "forces": (f"{name}_ForceReporter_forces.sto", None),
            "reactions": (f"{name}_JointReaction_ReactionLoads.sto", None),
        }
        os.makedirs(out_dir, exist_ok=True)
        run = {}
        for key, (fname, _) in files.items():
            header, labels, rows = read_storage(os.path.join(results, fname))
            in_degrees = any(h.strip().lower() == "indegrees=yes" for h in header)
            labels = unique_labels(labels)
            kept = decimate(rows, DECIMATE_EVERY)
            write_storage(os.path.join(out_dir, f"{NAME}.{key}.sto"), f"{name} {key}", labels,
                          kept, in_degrees)
            run[key] = {"rows_recorded": len(rows), "rows_written": len(kept),
                        "columns": len(labels) - 1, "in_degrees": in_degrees,
                        "reached_time": rows[-1][0]}
        run["steps_taken"] = run["states"]["rows_recorded"] - 1
        run["final_time"] = final_time
        with open(os.path.join(moved, "controls.json")) as f:
            controls = json.load(f)
        summary = {
            "generator": {
                "script": SCRIPT,
                "opensim_version": osim.GetVersion(),
                "task_file": os.path.relpath(TASK, REPO),
                "task_sha256": sha256(TASK),
                "controls_file": os.path.relpath(CONTROLS, REPO),
                "controls_sha256": sha256(CONTROLS),
                "base_model": BASE_MODEL,
                "base_model_sha256": sha256(mp),
                "exported_model": osim_files[0],
                "exported_model_fnv1a64": model_hash,
                "setup_file": setups[0],
                "decimate_every": DECIMATE_EVERY,
            },
            "controls": controls,
            "run": run,
            "timing_not_reproducible": {"wall_time_s": round(wall, 1), "cpu_time_s": round(cpu, 1)},
        }
        write_json(summary, os.path.join(out_dir, f"{NAME}.summary.json"))
        print(f"{name}: {run['steps_taken']} steps to t = {run['states']['reached_time']} s, "
              f"{wall:.1f} s wall, {cpu:.1f} s CPU", file=sys.stderr)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
