"""A custom avoidance method in Python, flown on the paper's scenario 1 (the
wall) beside the built-in `modified`, with a table and a figure.

The method is a vector-field-histogram steer, much simplified from
Borenstein and Koren's VFH (1991): each control tick the clusters the LiDAR
sees within `window_m` block the sectors of a polar histogram (5 degree
bins) that their bounding boxes cover from the vehicle, widened by the angle
a `margin_m` subtends. With nothing in the window the vehicle follows the
TOPP-RA plan; otherwise it flies at `speed_mps` in the free sector nearest
to the direction of the next waypoint, keeps to the side it chose while the
obstacle stays in view, is pushed away from anything closer than
`margin_m`, and holds the planned altitude.

    PYTHONPATH=build/python python3 examples/python/custom_method.py [--out DIR]

writes DIR/vfh and DIR/modified (run directories as `apfsim run` writes
them) and DIR/custom_method.png.
"""

import argparse
import math
import os
import pathlib

import numpy as np

import apfsim

ROOT = pathlib.Path(__file__).resolve().parents[2]


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class VfhSteer:
    bins = 72  # 5 degrees each

    def __init__(self, window_m=6.0, margin_m=2.0, speed_mps=1.5, k_z=1.0):
        self.window_m, self.margin_m, self.speed_mps, self.k_z = window_m, margin_m, speed_mps, k_z

    def reset(self, scenario):
        self.v_max = np.array(scenario.uav.v_max, dtype=float)
        self.side = 0  # +1 turn left, -1 right, 0 not yet chosen
        self.steer = 0.0
        self.blocked = 0

    def diagnostic_names(self):
        return ["steer_rad", "blocked_bins"]

    def diagnostics(self):
        return [self.steer, self.blocked]

    def histogram(self, q, o):
        blocked = np.zeros(self.bins, dtype=bool)
        near = o.obstacle_nearest_W_m
        for i in range(len(near)):
            if math.hypot(*(near[i, :2] - q[:2])) > self.window_m:
                continue
            lo, hi = o.obstacle_min_W_m[i], o.obstacle_max_W_m[i]
            corners = [(x, y) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])]
            c = 0.5 * (lo[:2] + hi[:2]) - q[:2]
            bearing = math.atan2(c[1], c[0])
            rel = []
            for x, y in corners:
                d = max(math.hypot(x - q[0], y - q[1]), 1e-6)
                widen = math.asin(min(1.0, self.margin_m / d))
                a = wrap(math.atan2(y - q[1], x - q[0]) - bearing)
                rel += [a - widen, a + widen]
            a0, a1 = bearing + min(rel), bearing + max(rel)
            for k in range(self.bins):
                centre = -math.pi + (k + 0.5) * 2.0 * math.pi / self.bins
                if -1e-12 <= wrap(centre - a0) <= wrap(a1 - a0) + 1e-12 or a1 - a0 >= 2.0 * math.pi:
                    blocked[k] = True
        return blocked

    def command(self, o):
        q = o.p_W_m
        blocked = self.histogram(q, o)
        self.blocked = int(blocked.sum())
        if not blocked.any():
            self.side, self.steer = 0, 0.0
            return apfsim.Follow()
        target = o.waypoints_W_m[0]
        goal_dir = math.atan2(target[1] - q[1], target[0] - q[0])
        width = 2.0 * math.pi / self.bins
        free = [k for k in range(self.bins) if not blocked[k]]
        if not free:  # boxed in: back away from the nearest obstacle
            heading = goal_dir + math.pi
        else:
            centres = [-math.pi + (k + 0.5) * width for k in free]
            offsets = [wrap(c - goal_dir) for c in centres]
            goal_free = not blocked[int((wrap(goal_dir) + math.pi) / width) % self.bins]
            if goal_free:
                heading = goal_dir
            else:
                if self.side == 0:
                    self.side = 1 if min(offsets, key=abs) >= 0 else -1
                same_side = [a for a in offsets if a * self.side > 0] or offsets
                heading = goal_dir + min(same_side, key=abs)
        self.steer = wrap(heading - goal_dir)
        v = self.speed_mps * np.array([math.cos(heading), math.sin(heading), 0.0])
        for p in o.obstacle_nearest_W_m:  # keep the margin
            away = q - p
            d = np.linalg.norm(away)
            if 1e-6 < d < self.margin_m:
                v += self.speed_mps * (self.margin_m - d) / self.margin_m * away / d
        v[2] = self.k_z * (o.planned_p_W_m[2] - q[2])
        return apfsim.Velocity(np.clip(v, -self.v_max, self.v_max))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="runs/custom_method", help="output directory")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    apfsim.register_method("vfh", VfhSteer, "a vector-field-histogram steer (examples/python/custom_method.py)")
    s1 = apfsim.load_scenario(ROOT / "scenarios" / "s1_wall.yaml")
    runs = {m: apfsim.run(s1, method=m, out=out / m) for m in ("vfh", "modified")}

    print(f"{'method':<10} {'status':<13} {'time to goal':>12} {'path':>9} {'min clearance':>13} {'APF/steer active':>16}")
    for m, r in runs.items():
        s = r.summary
        t = f"{s['time_to_goal_s']:.2f} s" if s["time_to_goal_s"] is not None else "-"
        c = f"{s['min_clearance_m']:.2f} m" if s["min_clearance_m"] is not None else "-"
        print(f"{m:<10} {r.status:<13} {t:>12} {s['path_length_m']:>7.2f} m {c:>13} {s['apf_active_s']:>14.1f} s")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5))
    for ob in s1.world.obstacles:
        b = ob.box
        ax.add_patch(plt.Rectangle((b.xyz[0] - b.size[0] / 2, b.xyz[1] - b.size[1] / 2), b.size[0], b.size[1],
                                   color="0.6", label="wall"))
    plan = apfsim.plan(s1)
    ax.plot(plan["x_m"], plan["y_m"], "k--", lw=1, label="TOPP-RA plan")
    for (m, r), colour in zip(runs.items(), ("tab:orange", "tab:blue")):
        log = r.log
        ax.plot(log["x_m"], log["y_m"], color=colour, lw=1.5, label=f"{m} ({r.status})")
        active = log["apf_active"]
        ax.plot(log["x_m"][active], log["y_m"][active], ".", color=colour, ms=2)
    ax.set(xlabel="x (m)", ylabel="y (m)", title="S1 wall: a VFH steer in Python vs the paper's modified APF",
           aspect="equal")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "custom_method.png", dpi=120)
    print(f"-> {out}/vfh, {out}/modified, {out}/custom_method.png")
    return 0 if all(r.status in ("reached_goal", "timeout", "collision") for r in runs.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
