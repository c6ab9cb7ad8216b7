"""Avoidance methods written in Python, flown in the loop: the built-in
`conventional` written again in Python gives the built-in's log byte for
byte, alone and under a 2-thread batch; runs are deterministic; errors in a
method end the run and come back as apfsim.MethodError."""

import json

import numpy as np
import pytest

import apfsim
from conftest import read, scenario
from reference_methods import Conventional

S1 = scenario("s1_wall.yaml")
S3 = scenario("s3_cylinders.yaml")
FOREST = scenario("random_forest.yaml")

apfsim.register_method("py_conventional", Conventional, "the conventional APF, written in Python")


@pytest.mark.parametrize("path", [S1, S3])
def test_python_conventional_flies_the_builtin_log_byte_for_byte(tmp_path, cli, path):
    py = apfsim.run(path, method="py_conventional", out=tmp_path / "py")
    cli("run", path, "--method", "conventional", "--out", tmp_path / "cli", "--no-render")
    assert read(tmp_path / "py" / "log.csv") == read(tmp_path / "cli" / "log.csv")
    ref = json.loads(read(tmp_path / "cli" / "summary.json"))
    assert py.summary["method"] == "py_conventional"
    for k in ("status", "final_distance_m", "path_length_m", "apf_active_s", "apf_activations", "min_clearance_m"):
        assert py.summary[k] == ref[k], k


def test_python_method_runs_are_deterministic():
    # The forest adds LiDAR noise from the seed: every run of a seed is the same.
    a = apfsim.run(FOREST, method="py_conventional", seed=5)
    b = apfsim.run(FOREST, method="py_conventional", seed=5)
    assert a.log.tobytes() == b.log.tobytes()
    assert a.log.tobytes() == apfsim.run(FOREST, method="conventional", seed=5).log.tobytes()


def test_register_method_flies_under_batch_with_two_jobs(tmp_path):
    rows = apfsim.batch([S1, FOREST], ["py_conventional", "conventional"], seeds=[1, 2], jobs=2, out=tmp_path,
                        quiet=True)
    assert len(rows) == 8
    for py, builtin in zip(rows[0::2], rows[1::2]):
        assert (py["method"], builtin["method"]) == ("py_conventional", "conventional")
        assert py["status"] == builtin["status"] and py["path_length_m"] == builtin["path_length_m"]
        assert read(tmp_path / py["run_dir"] / "log.csv") == read(tmp_path / builtin["run_dir"] / "log.csv")


class Recorder:
    """Follows the plan; remembers what reset and command saw."""
    seen = []

    def reset(self, scenario):
        Recorder.seen.append(("reset", scenario.name, scenario.apf.k_rt, scenario.uav.start))

    def command(self, o):
        if len(Recorder.seen) < 4:
            Recorder.seen.append((o.t_s, o.p_W_m.copy(), o.goal_W_m.copy(), o.waypoints_W_m.shape,
                                  o.obstacle_centroid_W_m.shape, o.q_WB.copy()))
        return apfsim.Follow()


def test_reset_gets_the_scenario_and_command_the_observation():
    Recorder.seen = []
    apfsim.register_method("py_recorder", Recorder)
    s = apfsim.load_scenario(S3, overrides={"apf.k_rt": 100, "time_limit": 1})
    run = apfsim.run(s, method="py_recorder")
    assert Recorder.seen[0] == ("reset", "s3_cylinders", 100, s.uav.start)
    t, p, goal, wp, obstacles, q = Recorder.seen[1]
    assert t == 0.0 and np.allclose(p, s.uav.start, atol=1e-9)
    assert np.array_equal(goal, s.mission.waypoints[-1]) and wp == (len(s.mission.waypoints), 3)
    assert obstacles[1] == 3 and np.allclose(q, [1, 0, 0, 0], atol=1e-3)
    assert run.status == "timeout" and not run.log["apf_active"].any()  # Follow: the APF never flies


class Steer:
    """Velocity commands with two diagnostics (logged as m_ columns)."""

    def reset(self, scenario):
        self.n = 0

    def command(self, o):
        self.n += 1
        return apfsim.Velocity(o.planned_v_W_mps) if self.n % 2 else apfsim.Follow()

    def diagnostic_names(self):
        return ["tick", "clusters"]

    def diagnostics(self):
        return [self.n, 0.0]


def test_diagnostics_are_log_columns(tmp_path):
    apfsim.register_method("py_steer", Steer)
    run = apfsim.run(apfsim.load_scenario(S1, overrides={"time_limit": 2}), method="py_steer", out=tmp_path)
    assert run.diagnostic_names == ["tick", "clusters"]
    assert list(run.log.dtype.names)[-2:] == ["m_tick", "m_clusters"]
    assert np.array_equal(run.log["m_tick"], np.arange(1, len(run.log) + 1))
    assert read(tmp_path / "log.csv").splitlines()[0].endswith(",plan,m_tick,m_clusters")
    assert run.log["apf_active"][::2].all() and not run.log["apf_active"][1::2].any()


class Raises:
    def reset(self, scenario):
        self.k = 0

    def command(self, o):
        self.k += 1
        if self.k == 50:
            raise ZeroDivisionError("tick 50")
        return apfsim.Follow()


class ReturnsNone(Raises):
    def command(self, o):
        return None


def test_a_method_that_raises_ends_the_run_with_method_error_and_its_traceback(tmp_path):
    apfsim.register_method("py_raises", Raises)
    with pytest.raises(apfsim.MethodError) as e:
        apfsim.run(S1, method="py_raises", out=tmp_path)
    assert "ZeroDivisionError: tick 50" in str(e.value) and "in command" in str(e.value)
    summary = json.loads(read(tmp_path / "summary.json"))  # the run directory is still written
    assert summary["status"] == "diverged" and summary["sim_time_s"] == pytest.approx(0.49)
    assert summary["message"] == "method py_raises failed at t = 0.490000 s: ZeroDivisionError: tick 50"
    rows = apfsim.batch([S1], ["py_raises"], seeds=[1], quiet=True)  # a batch records it and goes on
    assert rows[0]["status"] == "diverged" and "ZeroDivisionError" in rows[0]["message"]


def test_a_command_of_the_wrong_type_ends_the_run():
    apfsim.register_method("py_none", ReturnsNone)
    run = apfsim.run(apfsim.load_scenario(S1, overrides={"time_limit": 1}), method="py_none")
    assert run.status == "diverged" and "command() returned <class 'NoneType'>" in run.summary["message"]


class BadReset:
    def reset(self, scenario):
        raise KeyError("no such thing")

    def command(self, o):
        return apfsim.Follow()


def test_a_reset_that_raises_is_method_error():
    apfsim.register_method("py_bad_reset", BadReset)
    with pytest.raises(apfsim.MethodError, match="KeyError"):
        apfsim.run(S1, method="py_bad_reset")


def test_register_method_refuses_builtin_and_malformed_names_and_replaces_its_own():
    for name in ("modified", "Bad-Name", ""):
        with pytest.raises(ValueError):
            apfsim.register_method(name, Recorder)
    with pytest.raises(TypeError):
        apfsim.register_method("py_not_callable", 3)
    apfsim.register_method("py_again", Raises, "first")
    apfsim.register_method("py_again", ReturnsNone, "second")  # a notebook cell run again
    run = apfsim.run(apfsim.load_scenario(S1, overrides={"time_limit": 1}), method="py_again")
    assert "NoneType" in run.summary["message"]
    assert "py_again" in apfsim.methods()


def test_commands_check_their_vectors():
    assert apfsim.Velocity([1, 2, 3]).kind == "velocity"
    assert np.array_equal(apfsim.GoalPoint((4, 5, 6)).value, [4, 5, 6])
    assert apfsim.Offset([0, 0, 1]).kind == "offset" and apfsim.Follow().kind == "follow"
    with pytest.raises(ValueError, match="3 numbers"):
        apfsim.Velocity([1, 2])
    with pytest.raises(ValueError, match="f_rt"):
        apfsim.Follow(f_rt=[1, 2, 3, 4])
