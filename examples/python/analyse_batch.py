"""A batch of random forests analysed in Python: 20 seeds of
scenarios/random_forest.yaml flown with the paper's modified APF and the
conventional baseline, turned into a success-rate table (95% Wilson
intervals, as report.md) and a figure.

    PYTHONPATH=build/python python3 examples/python/analyse_batch.py [--out DIR] [--seeds 1-20] [--jobs 2]

writes the batch under DIR (runs/, results.csv, report.md) and
DIR/analyse_batch.png. The rows are plain dicts, so pandas.DataFrame(rows)
works where pandas is installed; this script needs only NumPy and matplotlib.
"""

import argparse
import math
import pathlib

import numpy as np

import apfsim

ROOT = pathlib.Path(__file__).resolve().parents[2]


def wilson(k, n, z=1.959963984540054):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="runs/analyse_batch")
    ap.add_argument("--seeds", default="1-20")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    methods = ["modified", "conventional"]
    rows = apfsim.batch([ROOT / "scenarios" / "random_forest.yaml"], methods, seeds=args.seeds, jobs=args.jobs,
                        out=out, log_rate=10)

    table = {}
    print(f"{'method':<13} {'runs':>4} {'reached':>7} {'rate':>6} {'95% interval':>15} {'collisions':>10} "
          f"{'timeouts':>8} {'median time':>11}")
    for m in methods:
        mine = [r for r in rows if r["method"] == m]
        n = len(mine)
        k = sum(r["status"] == "reached_goal" for r in mine)
        lo, hi = wilson(k, n)
        times = [r["time_to_goal_s"] for r in mine if r["time_to_goal_s"] is not None]
        table[m] = dict(n=n, k=k, lo=lo, hi=hi, times=times,
                        collisions=sum(r["status"] == "collision" for r in mine),
                        timeouts=sum(r["status"] == "timeout" for r in mine))
        med = f"{np.median(times):.1f} s" if times else "-"
        print(f"{m:<13} {n:>4} {k:>7} {k / n:>6.0%} {f'[{lo:.0%}, {hi:.0%}]':>15} {table[m]['collisions']:>10} "
              f"{table[m]['timeouts']:>8} {med:>11}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    x = np.arange(len(methods))
    rate = np.array([table[m]["k"] / table[m]["n"] for m in methods])
    err = np.array([[rate[i] - table[m]["lo"], table[m]["hi"] - rate[i]] for i, m in enumerate(methods)]).T
    a.bar(x, rate, yerr=err, capsize=6, color=["tab:blue", "tab:orange"])
    a.set(xticks=x, xticklabels=methods, ylim=(0, 1), ylabel="reached the goal",
          title=f"random_forest, {table[methods[0]]['n']} seeds (95% Wilson)")
    for m, colour in zip(methods, ("tab:blue", "tab:orange")):
        if table[m]["times"]:
            b.hist(table[m]["times"], bins=10, alpha=0.6, color=colour, label=m)
    b.set(xlabel="time to goal (s)", ylabel="runs", title="time to goal of the runs that reached it")
    b.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    b.legend()
    fig.tight_layout()
    fig.savefig(out / "analyse_batch.png", dpi=110)
    print(f"-> {out}/results.csv, {out}/report.md, {out}/analyse_batch.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
