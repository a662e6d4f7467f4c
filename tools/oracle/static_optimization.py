#!/usr/bin/env python3
"""OpenSim 4.6 StaticOptimization (run by AnalyzeTool) oracle, for `handsim static-opt`.

Writes into tests/reference/static_optimization/:
  arm26_so_setup.xml, arm26_so_StaticOptimization_activation.sto, ..._force.sto
      arm26 (six Thelen muscles, no reserves) on ../inverse_dynamics/arm26_motion.mot
      (41 frames over 1 s), use_muscle_physiology = true, activation_exponent 2
  arm26_so_nophys_*  the same with use_muscle_physiology = false
  *_tight_*   the same with optimizer_convergence_criterion 1e-10 instead of OpenSim's 1e-4
  arm26_so_lowpass_*  with lowpass_cutoff_frequency_for_coordinates 6 Hz, criterion 1e-10
  arm26_so_locked_*  arm26 with r_shoulder_elev locked (model `arm26.osim#lock=r_shoulder_elev`:
      edited in a scratch copy, no setup kept), criterion 1e-10, with a MuscleAnalysis:
      arm26_so_locked_MuscleAnalysis_Length.sto (the shoulder stays at its lock value 0 although
      the motion moves it)
  arm26_so_reserves_*  with arm26_reserves.xml appended (force_set_files, replace_force_set =
      false): a CoordinateActuator on each coordinate, optimal force 10, controls unbounded
  info.json   what was run, model sha256s, the control bounds OpenSim used per actuator
With the argument `arms` (expensive, ~1 s per frame in OpenSim): ARMS on
tools/motions/hand_opening.mot with arms_reserves.xml appended (0.1 N·m reserves of
reference/tasks.md section 3), default criterion (arms_so_*) and 1e-10 (arms_so_tight_*),
arms_info.json.
`--check-inputs` only verifies that the info file matches the current inputs (sha256).
AnalyzeTool: no filtering, no equilibrium solve, output precision 17. The optimizer is
OpenSim's (IPOPT, 100 iterations): at its default optimizer_convergence_criterion 1e-4 its
results are the exact optimum only to that tolerance (controls on a bound are left up to
~1e-3 inside it), hence the tight variants. OpenSim's time per frame is printed.

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/static_optimization.py
Env:  HANDSIM_SHARED_MODELS (default <repo>/../shared/models)
"""
import hashlib
import json
import os
import shutil
import sys
import tempfile
import time

import opensim as osim

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "reference", "static_optimization")
MODELS_DIR = os.environ.get("HANDSIM_SHARED_MODELS", os.path.join(REPO, "..", "shared", "models"))
PRECISION = 17
ARM26_MOTION = "tests/reference/inverse_dynamics/arm26_motion.mot"
CASES = [
    # name, model (in MODELS_DIR), motion (repo-relative), reserves (in OUT), physiology,
    # optimizer_convergence_criterion (OpenSim's default 1e-4; 1e-10 lets IPOPT reach the
    # optimum, so the comparison is not limited by where it stops)
    ("arm26_so", "opensim-models/arm26.osim", ARM26_MOTION, None, True, 1e-4),
    ("arm26_so_tight", "opensim-models/arm26.osim", ARM26_MOTION, None, True, 1e-10),
    ("arm26_so_nophys", "opensim-models/arm26.osim", ARM26_MOTION, None, False, 1e-4),
    ("arm26_so_nophys_tight", "opensim-models/arm26.osim", ARM26_MOTION, None, False, 1e-10),
    # reserves at the default criterion leave IPOPT ~5e-3 from the optimum: tight only
    ("arm26_so_reserves", "opensim-models/arm26.osim", ARM26_MOTION, "arm26_reserves.xml", True,
     1e-10),
    # r_shoulder_elev locked (at its default 0): AnalyzeTool's assembly holds it there, and the
    # shoulder is no row of the problem (isConstrained)
    ("arm26_so_locked", "opensim-models/arm26.osim#lock=r_shoulder_elev", ARM26_MOTION, None,
     True, 1e-10),
]
# cases that also record MuscleAnalysis lengths
WITH_MUSCLE_ANALYSIS = {"arm26_so_locked"}
# low-pass filtered coordinates (6 Hz; AnalyzeTool pads first and splines the padded states)
LOWPASS = {"arm26_so_lowpass": 6.0}
CASES.append(("arm26_so_lowpass", "opensim-models/arm26.osim", ARM26_MOTION, None, True, 1e-10))
# `static_optimization.py arms` (expensive: OpenSim takes ~1 s per ARMS frame)
ARMS_CASES = [
    ("arms_so", "arms/Hand_Wrist_Model_for_development.osim", "tools/motions/hand_opening.mot",
     "arms_reserves.xml", True, 1e-4),
    ("arms_so_tight", "arms/Hand_Wrist_Model_for_development.osim",
     "tools/motions/hand_opening.mot", "arms_reserves.xml", True, 1e-10),
]


def finite_or_name(x):
    """JSON has no infinities: the repository writes them as strings."""
    if x == float("inf"):
        return "Infinity"
    if x == float("-inf"):
        return "-Infinity"
    return x


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def edited_model(model_rel, folder):
    """`file#lock=coord`: the shared model with that coordinate locked, printed into `folder`
    (not committed; the Rust test makes the same edit in memory). Returns (path, file)."""
    file, _, edit = model_rel.partition("#")
    path = os.path.join(MODELS_DIR, file)
    if not edit:
        return path, file
    key, _, coordinate = edit.partition("=")
    assert key == "lock", model_rel
    m = osim.Model(path)
    m.getCoordinateSet().get(coordinate).set_locked(True)
    out = os.path.join(folder, os.path.basename(file))
    m.printToXML(out)
    return out, file


def run_case(name, model_rel, motion_rel, reserves, physiology, criterion):
    scratch = tempfile.mkdtemp(prefix="handsim-so-model-")
    model, model_file = edited_model(model_rel, scratch)
    motion = os.path.join(REPO, motion_rel)
    storage = osim.Storage(motion)
    t0, t1 = storage.getFirstTime(), storage.getLastTime()
    setup = os.path.join(OUT, f"{name}_setup.xml")
    tool = osim.AnalyzeTool()
    tool.setName(name)
    # an edited model lives in a scratch folder: its setup names it by absolute path and is
    # not kept
    tool.setModelFilename(os.path.relpath(model, OUT) if model_file == model_rel else model)
    tool.setCoordinatesFileName(os.path.relpath(motion, OUT))
    tool.setResultsDir("results")
    tool.setLowpassCutoffFrequency(LOWPASS.get(name, -1.0))
    tool.setInitialTime(t0)
    tool.setFinalTime(t1)
    tool.setSolveForEquilibrium(False)
    tool.setOutputPrecision(PRECISION)
    if reserves:
        files = osim.ArrayStr()
        files.append(reserves)
        tool.setForceSetFiles(files)
        tool.setReplaceForceSet(False)
    so = osim.StaticOptimization()
    so.setName("StaticOptimization")
    so.setStepInterval(1)
    so.setUseModelForceSet(True)
    so.setActivationExponent(2.0)
    so.setUseMusclePhysiology(physiology)
    so.setConvergenceCriterion(criterion)
    so.setMaxIterations(100)
    tool.getAnalysisSet().cloneAndAppend(so)
    if name in WITH_MUSCLE_ANALYSIS:
        # what AnalyzeTool poses: the muscle lengths (a locked coordinate ignores its column)
        ma = osim.MuscleAnalysis()
        ma.setName("MuscleAnalysis")
        ma.setStepInterval(1)
        every = osim.ArrayStr()
        every.append("all")
        ma.setMuscles(every)
        ma.setComputeMoments(False)
        tool.getAnalysisSet().cloneAndAppend(ma)
    tool.printToXML(setup)

    work = tempfile.mkdtemp(prefix="handsim-so-")
    cwd = os.getcwd()
    try:
        os.chdir(OUT)
        run_tool = osim.AnalyzeTool(os.path.basename(setup))
        run_tool.setResultsDir(work)
        # the control bounds OpenSim uses (the working model's actuators)
        m = run_tool.getModel()
        m.initSystem()
        acts = m.getActuators()
        bounds = {}
        for i in range(acts.getSize()):
            a = osim.ScalarActuator.safeDownCast(acts.get(i))
            bounds[a.getName()] = [finite_or_name(a.getMinControl()),
                                   finite_or_name(a.getMaxControl())]
        start = time.perf_counter()
        ok = run_tool.run()
        seconds = time.perf_counter() - start
        if not ok:
            sys.exit(f"static_optimization.py: AnalyzeTool.run() failed for {name}")
        keep = [f"{name}_StaticOptimization_activation.sto", f"{name}_StaticOptimization_force.sto"]
        if name in WITH_MUSCLE_ANALYSIS:
            keep.append(f"{name}_MuscleAnalysis_Length.sto")
        for f in keep:
            shutil.copy(os.path.join(work, f), os.path.join(OUT, f))
    finally:
        os.chdir(cwd)
        shutil.rmtree(work, ignore_errors=True)
        shutil.rmtree(scratch, ignore_errors=True)
    if model_file != model_rel:
        os.remove(setup)
        setup = None
    frames = osim.Storage(os.path.join(OUT, keep[0])).getSize()
    print(f"static_optimization.py: {name}: {frames} frames, OpenSim {1e3 * seconds / frames:.2f} ms "
          f"per frame ({seconds:.3f} s, AnalyzeTool set-up included)", file=sys.stderr)
    return {"name": name, "model": model_rel,
            "model_sha256": sha256(os.path.join(MODELS_DIR, model_file)), "motion": motion_rel,
            "motion_sha256": sha256(motion),
            "reserves_sha256": sha256(os.path.join(OUT, reserves)) if reserves else None,
            "reserves": reserves, "use_muscle_physiology": physiology, "frames": frames,
            "outputs": keep, "setup": setup and os.path.basename(setup), "bounds": bounds,
            "activation_exponent": 2.0, "optimizer_convergence_criterion": criterion,
            "lowpass_cutoff_frequency": LOWPASS.get(name, -1.0),
            "optimizer_max_iterations": 100}


def check_inputs(cases, info_path):
    """Exit 1 unless info_path was made from the current models, motions and reserves."""
    with open(info_path) as f:
        runs = {r["name"]: r for r in json.load(f)["runs"]}
    for name, model_rel, motion_rel, reserves, _, _ in cases:
        model = os.path.join(MODELS_DIR, model_rel.partition("#")[0])
        if not os.path.exists(model):
            print(f"SKIPPED: {model_rel} not found in {MODELS_DIR}", file=sys.stderr)
            continue
        r = runs.get(name)
        now = (sha256(model), sha256(os.path.join(REPO, motion_rel)),
               sha256(os.path.join(OUT, reserves)) if reserves else None)
        if r is None or (r["model_sha256"], r["motion_sha256"], r["reserves_sha256"]) != now:
            sys.exit(f"static_optimization.py: {name} in {info_path} is stale; rerun the script")
    print(f"static_optimization.py: inputs of {os.path.basename(info_path)} unchanged",
          file=sys.stderr)


def main():
    arms = "arms" in sys.argv[1:]
    cases = ARMS_CASES if arms else CASES
    info_path = os.path.join(OUT, "arms_info.json" if arms else "info.json")
    if "--check-inputs" in sys.argv[1:]:
        check_inputs(cases, info_path)
        return
    os.makedirs(OUT, exist_ok=True)
    runs = []
    for case in cases:
        if not os.path.exists(os.path.join(MODELS_DIR, case[1].partition("#")[0])):
            print(f"SKIPPED: {case[1]} not found in {MODELS_DIR}", file=sys.stderr)
            continue
        runs.append(run_case(*case))
    with open(info_path, "w") as f:
        json.dump({"script": "tools/oracle/static_optimization.py",
                   "opensim_version": osim.GetVersion(), "precision": PRECISION, "runs": runs},
                  f, sort_keys=True, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
