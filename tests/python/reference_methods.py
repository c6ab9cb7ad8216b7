"""apfsim's built-in `conventional` method written again in Python, on the
method interface, operation for operation as the C++ does it
(planning/apf/apf_forces.cpp repulsive_force_single, compute_repulsive_forces;
planning/apf/supervisor.cpp ApfSwitch::decide, saturate_velocity,
floor_velocity), so that its runs equal the built-in's digit for digit.

Only the readings the paper's scenarios and the random worlds use are
written: apf.command velocity_correction or velocity, velocity_saturation per_axis, obstacle_point nearest,
lookahead_s 0. With k_rr = 0 the rotational field is +-0, so theta (Eq. 7)
is not needed: F_t = F_rt + 0.
"""

import math

import apfsim


class Conventional:
    def reset(self, scenario):
        a = scenario.apf
        if a.command not in ("velocity_correction", "velocity") or (
                a.velocity_saturation, a.obstacle_point, a.lookahead_s) != ("per_axis", "nearest", 0):
            raise ValueError("this reference writes only velocity(_correction), per_axis, nearest, no lookahead")
        self.correction = a.command == "velocity_correction"
        self.k_rt = float(a.k_rt)
        self.d0 = float(a.d0)
        self.d_min = float(a.d_min) if a.d_min > 0 else 1e-9
        self.f_on = float(a.f_threshold)
        self.f_off = float(a.f_threshold_off)
        self.gain = float(a.velocity_gain)
        self.v_max = [float(v) for v in scenario.uav.v_max]
        self.min_altitude = float(a.min_altitude)
        self.floor = bool(scenario.world.ground) and self.min_altitude > 0.0
        self.at_sensor = a.evaluate_at == "sensor"
        self.was_active = False

    def forces(self, o):
        """F_rt summed over the clusters (Eq. 3 as printed, with 1/d^3)."""
        qx, qy, qz = (o.p_sensor_W_m if self.at_sensor else o.p_W_m).tolist()
        fx = fy = fz = 0.0
        for nx, ny, nz in o.obstacle_nearest_W_m.tolist():
            ex, ey, ez = qx - nx, qy - ny, qz - nz
            d_raw = math.sqrt(ex * ex + ey * ey + ez * ez)
            if d_raw > self.d0:
                continue
            d = d_raw
            if d < self.d_min:
                d = self.d_min
                if d_raw > 0.0:
                    s = self.d_min / d_raw
                    ex, ey, ez = ex * s, ey * s, ez * s
                else:  # contact: push backwards
                    ex, ey, ez = (-self.d_min * math.cos(o.phi_rad), -self.d_min * math.sin(o.phi_rad),
                                  -self.d_min * 0.0)
            if d > self.d0:
                continue
            scale = (1.0 / d - 1.0 / self.d0) / (d * d * d)
            k = self.k_rt * scale
            fx, fy, fz = fx + k * ex, fy + k * ey, fz + k * ez
        return fx, fy, fz

    def command(self, o):
        f_rt = self.forces(o)
        f_t = (f_rt[0] + 0.0, f_rt[1] + 0.0, f_rt[2] + 0.0)
        norm = math.sqrt(f_t[0] * f_t[0] + f_t[1] * f_t[1] + f_t[2] * f_t[2])
        active = all(math.isfinite(f) for f in f_t) and norm >= (self.f_off if self.was_active else self.f_on)
        self.was_active = active
        if not active:
            return apfsim.Follow(f_rt=f_rt, f_t=f_t)
        if self.correction:  # v = sat(v_plan(t) + gain F_t)
            v = [p + self.gain * f for p, f in zip(o.planned_v_W_mps.tolist(), f_t)]
        else:  # v = sat(gain F_t)
            v = [self.gain * f for f in f_t]
        v = [min(max(vi, -m), m) for vi, m in zip(v, self.v_max)]
        if self.floor and v[2] < 0.0:
            room = max(0.0, float(o.p_virtual_W_m[2]) - self.min_altitude)
            v[2] = max(v[2], -room / 1.0)
        return apfsim.Velocity(v, f_rt=f_rt, f_t=f_t)
