#!/usr/bin/env python3
"""OpenSim 4.6 reference for a passive tenodesis-style forward simulation of ARMS
(tests/reference/forward/tenodesis_passive.setup.json; after tasks.md section 4, shortened:
hold until 0.3 s, smooth StepFunction to -60 deg at 2 s).

EXPENSIVE: the run is stiffness-limited (RungeKuttaMerson takes ~30,000 steps per simulated second
whatever the accuracy), ≈60,000 steps, ≈12 min CPU on this machine.

Writes into tests/reference/forward/:
  tenodesis_passive.states.sto   the state (every state variable, Manager's column order) every 2 ms
                                 of simulated time, from ONE Manager integrating to each grid time in
                                 turn (forward_common.run_on_grid: the integrator continues, only the
                                 steps crossing a grid time are shortened to end on it; Manager's own
                                 table is off because it copies itself at every append), written by
                                 STOFileAdapter and read back with TimeSeriesTable
  tenodesis_passive.summary.json generator (script, OpenSim version, model/setup sha256), steps taken
                                 / attempted, realizations, rows, wall/CPU time, OpenSim log warnings

Run:  ${HANDSIM_PYTHON:-python3} tools/oracle/forward_tenodesis.py [--check-inputs]
      [--final-time T --out DIR]   (a shorter trial run written elsewhere)
--check-inputs: only verify (in about a second) that the committed outputs exist and were made from
the current model file, setup file and OpenSim version; exit 1 otherwise.
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forward_common as fc  # noqa: E402

SCRIPT = "tools/oracle/forward_tenodesis.py"
NAME = "tenodesis_passive"
GRID_S = 0.002  # states recorded every 2 ms (see forward_common.run_on_grid)


def arg(name, default=None):
    if name in sys.argv:
        return sys.argv[sys.argv.index(name) + 1]
    return default


def step_stats(times):
    h = sorted(b - a for a, b in zip(times, times[1:]) if b > a)
    if not h:
        return {}
    return {"min": h[0], "max": h[-1], "median": h[len(h) // 2], "count": len(h)}


def main():
    setup_path = os.path.join(fc.FORWARD_DIR, NAME + ".setup.json")
    out_dir = arg("--out", fc.FORWARD_DIR)
    summary_path = os.path.join(out_dir, NAME + ".summary.json")
    states_path = os.path.join(out_dir, NAME + ".states.sto")
    if "--check-inputs" in sys.argv:
        bad = fc.check_inputs(SCRIPT, summary_path, [states_path])
        for b in bad:
            print(f"forward_tenodesis.py --check-inputs: {b}", file=sys.stderr)
        if bad:
            sys.exit("regenerate with tools/oracle/forward_tenodesis.py and commit the result")
        print("forward_tenodesis.py --check-inputs: match", file=sys.stderr)
        return
    setup = fc.load_setup(setup_path)
    if not os.path.exists(fc.model_path(setup)):
        print(f"SKIPPED: {fc.model_path(setup)} not found (set HANDSIM_SHARED_MODELS)",
              file=sys.stderr)
        return
    tf = arg("--final-time")
    if tf is not None and out_dir == fc.FORWARD_DIR:
        sys.exit("--final-time needs --out DIR (a trial run must not overwrite the reference)")
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        log = fc.LogCounters(os.path.join(tmp, "opensim.log"))
        if tf is not None:
            setup["final_time"] = float(tf)
        model, table, info = fc.run_on_grid(setup, GRID_S, log)
        times = list(table.getIndependentColumn())
        fc.write_sto(table, states_path)
        warnings = log.warnings()
    summary = {
        "generator": fc.generator(SCRIPT, setup_path, setup),
        "run": {
            **{k: v for k, v in info.items() if k not in ("wall_time_s", "cpu_time_s",
                                                         "setup_time_s")},
            "rows_written": len(times),
            "columns": list(table.getColumnLabels()),
        },
        "timing_not_reproducible": {
            "wall_time_s": info["wall_time_s"],
            "cpu_time_s": info["cpu_time_s"],
            "setup_time_s": info["setup_time_s"],
            "steps_per_cpu_s": info.get("steps_taken", 0) / max(info["cpu_time_s"], 1e-9),
        },
        "opensim_log_warnings": warnings[:50],
    }
    fc.write_json(summary, summary_path)
    print(f"forward_tenodesis.py: {info.get('steps_taken')} steps, {len(times)} rows, sim {info['simulated_time']} s, wall {info['wall_time_s']:.0f} s, "
          f"CPU {info['cpu_time_s']:.0f} s -> {os.path.relpath(states_path)}", file=sys.stderr)


if __name__ == "__main__":
    main()
