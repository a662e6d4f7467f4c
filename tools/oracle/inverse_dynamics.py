#!/usr/bin/env python3
"""OpenSim 4.6 InverseDynamicsTool oracle, for `handsim inverse-dynamics`.

Writes into tests/reference/inverse_dynamics/:
  arm26_motion.mot        a smooth arm26 motion: 41 frames over 1 s, shoulder elevation
                          5 + 10 (1 - cos 2 pi t)/2 deg, elbow flexion 20 + 70 (1 - cos 2 pi t)/2
                          deg (inDegrees=yes): the arm hangs, so arm26's six muscles can hold it
                          (static optimisation uses the same motion)
  arm26_id.sto            InverseDynamicsTool on it, forces_to_exclude = Muscles, no filter
  arm26_id_lowpass.sto    the same with lowpass_cutoff_frequency_for_coordinates = 6 Hz
                          (OpenSim pads the data by half its length first, and the output covers
                          the padded frames: time_range is unbounded)
  arms_id.sto             ARMS with tools/motions/hand_opening.mot (the coupled wrist_hand_r1/r3
                          and CMC5_r1 have no column: the tool holds them at their default values,
                          speeds 0, and ignores the couplers), Muscles excluded: the bushings,
                          CoordinateLimitForces and gravity act
  info.json               what was run, model sha256s (OpenSim's time per frame is printed)
All outputs at 17 decimals (IO.SetPrecision(17); the tool's default is 8).

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/inverse_dynamics.py
Env:  HANDSIM_SHARED_MODELS (default <repo>/../shared/models)
"""
import hashlib
import json
import math
import os
import shutil
import sys
import tempfile
import time

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "inverse_dynamics")
MODELS_DIR = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models"))
ARM26 = os.path.join(MODELS_DIR, "opensim-models", "arm26.osim")
ARMS = os.path.join(MODELS_DIR, "arms", "Hand_Wrist_Model_for_development.osim")
HAND_OPENING = os.path.join(REPO, "tools", "motions", "hand_opening.mot")
PRECISION = 17


def write_arm26_motion(path, n=41):
    with open(path, "w") as f:
        f.write(f"arm26_motion\nversion=1\nnRows={n}\nnColumns=3\ninDegrees=yes\nendheader\n")
        f.write("time\tr_shoulder_elev\tr_elbow_flex\n")
        for k in range(n):
            t = k / (n - 1)
            s = 0.5 * (1.0 - math.cos(2.0 * math.pi * t))
            f.write(f"{t!r}\t{5.0 + 10.0 * s!r}\t{20.0 + 70.0 * s!r}\n")


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def run_id(model_path, motion, out_name, lowpass):
    work = tempfile.mkdtemp(prefix="handsim-id-")
    try:
        tool = osim.InverseDynamicsTool()
        tool.setName(out_name)
        tool.setModelFileName(model_path)
        tool.setCoordinatesFileName(motion)
        tool.setLowpassCutoffFrequency(lowpass)
        excluded = osim.ArrayStr()
        excluded.append("Muscles")
        tool.setExcludedForces(excluded)
        tool.setResultsDir(work)
        tool.setOutputGenForceFileName(out_name)
        start = time.perf_counter()
        if not tool.run():
            sys.exit(f"inverse_dynamics.py: InverseDynamicsTool failed on {model_path}")
        seconds = time.perf_counter() - start
        shutil.copy(os.path.join(work, out_name), os.path.join(OUT, out_name))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rows = osim.Storage(os.path.join(OUT, out_name)).getSize()
    return {"file": out_name, "frames": rows, "lowpass_cutoff_frequency": lowpass,
            "forces_to_exclude": ["Muscles"], "opensim_seconds": seconds,
            "opensim_seconds_per_frame": seconds / rows}


def main():
    osim.IO.SetPrecision(PRECISION)
    os.makedirs(OUT, exist_ok=True)
    runs = []
    if os.path.exists(ARM26):
        mot = os.path.join(OUT, "arm26_motion.mot")
        write_arm26_motion(mot)
        runs.append(dict(run_id(ARM26, mot, "arm26_id.sto", -1.0), model="opensim-models/arm26.osim",
                         model_sha256=sha256(ARM26), motion="arm26_motion.mot"))
        runs.append(dict(run_id(ARM26, mot, "arm26_id_lowpass.sto", 6.0),
                         model="opensim-models/arm26.osim", model_sha256=sha256(ARM26),
                         motion="arm26_motion.mot"))
    else:
        print(f"SKIPPED: {ARM26} not found", file=sys.stderr)
    if os.path.exists(ARMS):
        runs.append(dict(run_id(ARMS, HAND_OPENING, "arms_id.sto", -1.0),
                         model="arms/Hand_Wrist_Model_for_development.osim",
                         model_sha256=sha256(ARMS), motion="tools/motions/hand_opening.mot"))
    else:
        print(f"SKIPPED: {ARMS} not found", file=sys.stderr)
    # timings vary from run to run: printed, not written (the references must regenerate to
    # the same bits)
    for r in runs:
        print(f"inverse_dynamics.py: {r['file']}: {r['frames']} frames, OpenSim "
              f"{1e3 * r.pop('opensim_seconds_per_frame'):.3f} ms per frame "
              f"({r.pop('opensim_seconds'):.3f} s, tool set-up included)", file=sys.stderr)
    with open(os.path.join(OUT, "info.json"), "w") as f:
        json.dump({"script": "tools/oracle/inverse_dynamics.py", "opensim_version": osim.GetVersion(),
                   "precision": PRECISION, "runs": runs}, f, sort_keys=True, indent=1)
        f.write("\n")
    print(f"inverse_dynamics.py: {len(runs)} runs in {os.path.relpath(OUT, REPO)}", file=sys.stderr)


if __name__ == "__main__":
    main()
