"""Times OpenSim 4.6 doing one full path evaluation of a model at one posture: every muscle's path
length, lengthening speed, and moment arm about every unlocked coordinate — the same work as
`handsim bench paths`. Prints one JSON line: {"model", "evaluations", "seconds_per_evaluation", ...}.

usage: opensim_path_eval.py MODEL.osim [--repeat N]
"""
import json
import sys
import time

import opensim as osim


def main():
    path = sys.argv[1]
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 20
    model = osim.Model(path)
    state = model.initSystem()
    coords = [c for c in model.getCoordinateSet() if not c.getLocked(state)]
    muscles = [model.getMuscles().get(i) for i in range(model.getMuscles().getSize())]
    paths = [osim.GeometryPath.safeDownCast(m.getPath()) if hasattr(m, "getPath") else m.getGeometryPath()
             for m in muscles]
    # A mid-range posture with nonzero speeds so lengthening speeds are real work.
    for c in coords:
        lo, hi = c.getRangeMin(), c.getRangeMax()
        c.setValue(state, 0.5 * (lo + hi), False)
        c.setSpeedValue(state, 0.1)
    model.assemble(state)
    model.realizeVelocity(state)

    def evaluate():
        total = 0.0
        for p in paths:
            total += p.getLength(state) + p.getLengtheningSpeed(state)
            for c in coords:
                total += p.computeMomentArm(state, c)
        return total

    evaluate()  # warm-up
    start = time.perf_counter()
    for _ in range(repeat):
        # Invalidate the path cache as a new posture would, so lengths are recomputed.
        model.realizePosition(state)
        state.setTime(state.getTime() + 1e-9)
        for c in coords[:1]:
            c.setValue(state, c.getValue(state), False)
        model.realizeVelocity(state)
        evaluate()
    seconds = (time.perf_counter() - start) / repeat
    print(json.dumps({
        "tool": "opensim", "version": osim.__version__, "model": path,
        "muscles": len(paths), "coordinates": len(coords),
        "evaluations": repeat, "seconds_per_evaluation": seconds,
    }))


if __name__ == "__main__":
    main()
