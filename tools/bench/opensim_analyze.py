"""Runs OpenSim 4.6's AnalyzeTool (MuscleAnalysis + BodyKinematics) the way `handsim analyze`
does its work, so the two output folders can be compared with diff_sto.py.

usage: opensim_analyze.py --model M.osim --coordinates MOTION.mot --out DIR
                          [--name NAME] [--moment-arm-coordinates "all"|"a b c"]
                          [--lowpass HZ] [--precision N] [--time]

Writes DIR/<NAME>_MuscleAnalysis_Length.sto, ..._MomentArm_<coord>.sto and
DIR/<NAME>_BodyKinematics_pos_global.sto (other MuscleAnalysis outputs, which need the muscle
model, are deleted). NAME defaults to the model's name, as `handsim analyze` does. With --time
it prints the AnalyzeTool run time (s) as one JSON line. Run with ${HANDSIM_PYTHON:-python3}.

Example (both tools, then the diff):
    handsim analyze --model M.osim --coordinates m.mot --out out/handsim --precision 17
    $HANDSIM_PYTHON tools/bench/opensim_analyze.py --model M.osim --coordinates m.mot \
        --out out/opensim --precision 17
    python3 tools/bench/diff_sto.py out/handsim out/opensim --abs 1e-6 --rel 1e-3
"""
import json
import os
import sys
import time

import opensim as osim


def arg(name, default=None):
    if name in sys.argv:
        return sys.argv[sys.argv.index(name) + 1]
    return default


def main():
    model_path = arg("--model")
    motion = arg("--coordinates")
    out = arg("--out")
    if not (model_path and motion and out):
        raise SystemExit(__doc__)
    model = osim.Model(os.path.abspath(model_path))
    name = arg("--name", model.getName())
    coords = arg("--moment-arm-coordinates", "all")
    lowpass = float(arg("--lowpass", "-1"))
    precision = int(arg("--precision", "8"))
    os.makedirs(out, exist_ok=True)

    storage = osim.Storage(os.path.abspath(motion))
    tool = osim.AnalyzeTool()
    tool.setName(name)
    tool.setModelFilename(os.path.abspath(model_path))
    tool.setCoordinatesFileName(os.path.abspath(motion))
    tool.setLowpassCutoffFrequency(lowpass)
    tool.setInitialTime(storage.getFirstTime())
    tool.setFinalTime(storage.getLastTime())
    tool.setResultsDir(os.path.abspath(out))
    tool.setOutputPrecision(precision)
    tool.setSolveForEquilibrium(False)
    ma = osim.MuscleAnalysis()
    ma.setName("MuscleAnalysis")
    names = osim.ArrayStr()
    for c in coords.replace(",", " ").split():
        names.append(c)
    ma.setCoordinates(names)
    muscles = osim.ArrayStr()
    muscles.append("all")
    ma.setMuscles(muscles)
    ma.setComputeMoments(True)
    tool.getAnalysisSet().cloneAndAppend(ma)
    bk = osim.BodyKinematics()
    bk.setName("BodyKinematics")
    bk.setInDegrees(True)
    bk.setExpressResultsInLocalFrame(False)
    tool.getAnalysisSet().cloneAndAppend(bk)
    setup = os.path.join(os.path.abspath(out), f"{name}_opensim_setup.xml")
    tool.printToXML(setup)

    # run the written setup (as opensim-cmd would), timing only the run
    run_tool = osim.AnalyzeTool(setup)
    start = time.perf_counter()
    if not run_tool.run():
        raise SystemExit("AnalyzeTool.run() returned false")
    seconds = time.perf_counter() - start

    keep_prefixes = (f"{name}_MuscleAnalysis_Length.sto", f"{name}_MuscleAnalysis_MomentArm_",
                     f"{name}_BodyKinematics_pos_global.sto")
    for f in os.listdir(out):
        if f.startswith(name + "_") and f.endswith(".sto") and not f.startswith(keep_prefixes):
            os.remove(os.path.join(out, f))
    if "--time" in sys.argv:
        print(json.dumps({"tool": "opensim", "version": osim.__version__, "seconds": seconds,
                          "frames": storage.getSize()}))


if __name__ == "__main__":
    main()
