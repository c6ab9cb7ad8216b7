#!/usr/bin/env python3
"""The table tools/bench.sh prints (run that, not this: it builds first).

    /usr/bin/python3 tools/bench_table.py BUILD_DIR

Stages (Google Benchmark, each beside its library anchor in the same
process): one VLP-16 scan (28,800 rays, 32 obstacles and the ground) with
Embree packets vs Bullet's rayTest; clustering that scan with the fast
clusterer vs PCL's EuclideanClusterExtraction; TOPP-RA at N = 100 and 1000;
an MPC tick; a PID cascade step; a Bullet physics step. Then `apfsim run`
(rendering off, one thread each) on S1-S4 with modified and conventional:
real-time factor and perception ms per scan (the median, the target's
measure, and the mean) from summary.json against the issue's targets (100x,
0.8 ms), and S4 again at the vector levels below the CPU's (APFSIM_SIMD,
core/simd.hpp), its log.csv compared with the first run's; `apfsim batch` of 8 random forests with
--jobs 1 and 2 (runs per hour and their ratio, target 1.8x on 2 cores); the
peak resident memory of a 10,000 s obstacle-free mission (target 200 MB).
"""

import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
# Runs argv[1:] and prints its peak resident set size (KiB).
MAXRSS = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, capture_output=True); "
          "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")


def gbench(exe, flt):
    out = subprocess.run([str(exe), f"--benchmark_filter={flt}", "--benchmark_format=json",
                          "--benchmark_min_time=0.5"], capture_output=True, text=True, check=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        res[b["name"]] = b["real_time"] * unit
    return res


def fmt_t(s):
    return f"{s * 1e3:.3f} ms" if s >= 1e-4 else f"{s * 1e6:.2f} µs"


def run_cli(apfsim, *args, env=None):
    return subprocess.run([str(apfsim), *map(str, args)], capture_output=True, text=True, check=True, env=env)


def long_mission(path):
    # 20 legs of 1 km between x = 0 and 1000 m, then off the line to the goal: ~10,200 s planned.
    wps = [[1000, 0, 2] if i % 2 == 0 else [0, 0, 2] for i in range(20)] + [[0, 30, 2]]
    path.write_text("name: long_mission\nuav:\n  start: [0, 0, 2]\n  v_max: [2.0, 2.0, 2.0]\n"
                    f"  a_max: [1.0, 1.0, 1.0]\nmission:\n  waypoints: {wps}\nworld:\n  ground: true\n"
                    "  obstacles: []\nsensor:\n  enabled: false\n")


def vector_level():
    """The level core/simd.hpp's simd_supported() picks on this CPU."""
    try:
        flags = set(next(l for l in open("/proc/cpuinfo") if l.startswith("flags")).split(":")[1].split())
    except (OSError, StopIteration):
        return "unknown"
    if "popcnt" not in flags:
        return "baseline (SSE2)"
    if "avx512f" in flags:
        return "avx512"
    return "avx2" if "avx2" in flags else "baseline (SSE2)"


def main():
    build = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build").resolve()
    apfsim = build / "apfsim"
    rows = []
    print(f"apfsim benchmark table ({os.cpu_count()} cores, {time.strftime('%Y-%m-%d')}; tools/bench.sh)\n")
    print("Vector level of apfsim's own hot loops (LiDAR, Embree packets, point filter): "
          f"{vector_level()} (core/simd.hpp picks it by cpuid; every level "
          "gives the same results bit for bit).\n")

    p = gbench(build / "tests/perception/bench_perception", "BM_ScanBullet/1|BM_ScanEmbree/2|BM_Cluster(Pcl|Fast)/0")
    rows.append(("one scan, 28,800 rays", "Embree packets of 16", fmt_t(p["BM_ScanEmbree/2"]),
                 "Bullet rayTest", fmt_t(p["BM_ScanBullet/1"]),
                 f"{p['BM_ScanBullet/1'] / p['BM_ScanEmbree/2']:.0f}x"))
    rows.append(("clustering that scan", "fast (voxel union-find)", fmt_t(p["BM_ClusterFast/0"]),
                 "PCL EuclideanClusterExtraction", fmt_t(p["BM_ClusterPcl/0"]),
                 f"{p['BM_ClusterPcl/0'] / p['BM_ClusterFast/0']:.0f}x"))
    t = gbench(build / "tests/planning/bench_planning", "BM_Toppra")
    for n in (100, 1000):
        rows.append((f"TOPP-RA, N = {n}", "ours", fmt_t(t[f"BM_Toppra/{n}"]), "(no packaged TOPP-RA)", "", ""))
    c = gbench(build / "tests/control/bench_control", "BM_MpcTick$|BM_PidCascadeStep")
    rows.append(("MPC tick (40 steps, QP)", "ours", fmt_t(c["BM_MpcTick"]), "(no packaged QP)", "", ""))
    rows.append(("PID cascade step", "ours", fmt_t(c["BM_PidCascadeStep"]), "", "", ""))
    f = gbench(build / "tests/app/bench_flight", "BM_PhysicsStep")
    rows.append(("physics step (1 kHz)", "Bullet", fmt_t(f["BM_PhysicsStep"]), "", "", ""))

    print("| stage | apfsim | time | anchor | time | anchor / apfsim |")
    print("|---|---|---:|---|---:|---:|")
    for r in rows:
        print("| " + " | ".join(r) + " |")

    print("\n| whole loop (apfsim run, rendering off) | status | real time | target 100x "
          "| perception ms/scan, median | target 0.8 ms | mean |")
    print("|---|---|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory(prefix="apfsim-bench-") as tmp:
        tmp = pathlib.Path(tmp)
        for sc in ("s1_wall", "s2_small_obstacles", "s3_cylinders", "s4_maze"):
            for m in ("modified", "conventional"):
                d = tmp / f"{sc}-{m}"
                run_cli(apfsim, "run", ROOT / "scenarios" / f"{sc}.yaml", "--method", m, "--out", d, "--no-render")
                s = json.loads((d / "summary.json").read_text())
                rtf, pms, med = s["real_time_factor"], s["perception_ms_per_scan"], s["perception_ms_per_scan_median"]
                print(f"| {sc} {m} | {s['status']} | {rtf:.0f}x | {rtf / 100:.2f} | {med:.2f} | {0.8 / med:.2f} "
                      f"| {pms:.2f} |")

        # The same S4 runs at the lower vector levels (APFSIM_SIMD), as on a
        # CPU without AVX-512: same log.csv, other speed.
        levels = {"avx512": ["baseline", "avx2"], "avx2": ["baseline"]}.get(vector_level(), [])
        if levels:
            print("\n| s4_maze at a lower vector level (APFSIM_SIMD) | real time | perception ms/scan, median "
                  "| log.csv as at the CPU's level |")
            print("|---|---:|---:|---|")
        for level in levels:
            for m in ("modified", "conventional"):
                d = tmp / f"s4_maze-{m}-{level}"
                run_cli(apfsim, "run", ROOT / "scenarios" / "s4_maze.yaml", "--method", m, "--out", d, "--no-render",
                        env=dict(os.environ, APFSIM_SIMD=level))
                s = json.loads((d / "summary.json").read_text())
                same = (d / "log.csv").read_bytes() == (tmp / f"s4_maze-{m}" / "log.csv").read_bytes()
                print(f"| {m}, {level} | {s['real_time_factor']:.0f}x | {s['perception_ms_per_scan_median']:.2f} "
                      f"| {'identical' if same else 'DIFFERS'} |")

        print("\n| batch, random_forest seeds 1-8, modified and conventional (16 runs, --log-rate 10) | wall | runs per hour | vs --jobs 1 |")
        print("|---|---:|---:|---:|")
        base = None
        for jobs in (1, 2):
            t0 = time.perf_counter()
            run_cli(apfsim, "batch", ROOT / "scenarios" / "random_forest.yaml", "--methods", "modified,conventional",
                    "--seeds", "1-8", "--jobs", jobs, "--log-rate", "10", "--quiet", "--out", tmp / f"batch{jobs}")
            wall = time.perf_counter() - t0
            base = base or wall
            print(f"| --jobs {jobs} | {wall:.1f} s | {16 * 3600 / wall:.0f} | {base / wall:.2f}x |")

        long_mission(tmp / "long.yaml")
        # A child of its own, so that its peak is not another run's.
        t0 = time.perf_counter()
        peak = int(subprocess.run([sys.executable, "-c", MAXRSS, str(apfsim), "run", str(tmp / "long.yaml"), "--out",
                                   str(tmp / "long"), "--no-render"], capture_output=True, text=True,
                                  check=True).stdout)
        wall = time.perf_counter() - t0
        s = json.loads((tmp / "long" / "summary.json").read_text())
        print("\n| long mission (sensor off) | simulated | wall | peak resident | target |")
        print("|---|---:|---:|---:|---:|")
        print(f"| 20 x 1 km legs, {s['status']} | {s['sim_time_s']:.0f} s | {wall:.0f} s | "
              f"{peak / 1024:.0f} MB | 200 MB |")


if __name__ == "__main__":
    main()
