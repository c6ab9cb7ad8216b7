#!/usr/bin/env python3
"""The cost of an avoidance method written in Python: S1 flown with the
built-in `conventional` and with the same method written in Python
(tests/python/reference_methods.py, whose log is the built-in's byte for
byte), in memory, rendering off, each REPS times on one thread; medians.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench_python.py [REPS]

Prints the real-time factor of each, their ratio, and the overhead of the
Python method per control tick in microseconds: (wall_python - wall_builtin)
/ ticks, which includes taking the GIL, building the observation's arrays,
the method's own arithmetic and reading its command back.
"""

import pathlib
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

import apfsim  # noqa: E402
from reference_methods import Conventional  # noqa: E402


def wall(scenario, method):
    t0 = time.perf_counter()
    run = apfsim.run(scenario, method=method)
    return time.perf_counter() - t0, run


def main():
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    apfsim.register_method("py_conventional", Conventional)
    s1 = apfsim.load_scenario(ROOT / "scenarios" / "s1_wall.yaml")
    # Interleaved (built-in, Python, built-in, ...) so that drift in the
    # machine's speed falls on both alike; the overhead is the median of the
    # pairs' differences.
    pairs = []
    for _ in range(reps):
        wb, base = wall(s1, "conventional")
        wp, run = wall(s1, "py_conventional")
        if run.log.tobytes() != base.log.tobytes():
            sys.exit("bench_python: the Python conventional flew another flight than the built-in")
        pairs.append((wb, wp))
    ticks = len(base.log)
    sim_s = base.summary["sim_time_s"]
    wb = statistics.median(p[0] for p in pairs)
    wp = statistics.median(p[1] for p in pairs)
    overhead = statistics.median(p[1] - p[0] for p in pairs) / ticks
    print(f"S1, {sim_s:.2f} s simulated, {ticks} control ticks, {reps} interleaved pairs, medians")
    print(f"{'method':<24} {'wall (s)':>9} {'real time':>10} {'vs built-in':>12} {'overhead/tick':>14}")
    print(f"{'conventional (C++)':<24} {wb:>9.3f} {sim_s / wb:>9.1f}x {1.0:>11.2f}x {'-':>14}")
    print(f"{'conventional (Python)':<24} {wp:>9.3f} {sim_s / wp:>9.1f}x {wb / wp:>11.2f}x {1e6 * overhead:>11.1f} us")


if __name__ == "__main__":
    main()
