"""The Python API against the command line it wraps: the same scenario
values, plans, logs, run directories, scans and batch rows."""

import csv
import json
import math

import numpy as np
import pytest

import apfsim
from conftest import read, scenario

S1 = scenario("s1_wall.yaml")
S3 = scenario("s3_cylinders.yaml")
FOREST = scenario("random_forest.yaml")

# summary.json fields that measure the machine, not the flight.
TIMING = {"wall_time_s", "real_time_factor", "perception_ms_per_scan", "perception_ms_per_scan_median"}


def test_load_scenario_gives_every_resolved_key_by_attribute_and_dotted_name(tmp_path, cli):
    s = apfsim.load_scenario(S1, overrides={"apf.k_rr": 0, "uav.v_max": [1.5, 1.5, 1]})
    assert s.name == "s1_wall"
    assert s.apf.k_rr == 0 and s.apf.k_rt == 153 and s["apf.d0"] == 15
    assert s.uav.v_max == [1.5, 1.5, 1] and s.uav.start == [0, 0, 2]
    assert s.world.obstacles[0].box.size == s["world.obstacles.0.box.size"] == [1, 20, 8]
    assert s.apf.command == "velocity_correction" and s.sensor.enabled is True
    with pytest.raises(AttributeError, match="no key 'k_xx'"):
        s.apf.k_xx
    with pytest.raises(AttributeError, match="read-only"):
        s.apf.k_rr = 3
    # to_yaml() is the resolved scenario `apfsim generate` writes with the same overrides.
    cli("generate", S1, "--out", tmp_path / "g.yaml", "--set", "apf.k_rr=0", "--set", "uav.v_max=[1.5, 1.5, 1]")
    assert s.to_yaml() == read(tmp_path / "g.yaml")


def test_bad_input_raises_scenario_error_with_the_cli_message(tmp_path, cli):
    bad = tmp_path / "bad.yaml"
    bad.write_text(read(S1).replace("k_rr: 1720", "k_rr: .nan"))
    with pytest.raises(apfsim.ScenarioError) as e:
        apfsim.load_scenario(bad)
    p = cli("plan", bad, "--out", tmp_path / "p", check=False)
    assert p.returncode == 2
    assert str(e.value) == p.stderr.strip() and "apf.k_rr" in str(e.value)
    with pytest.raises(apfsim.ScenarioError, match="apf.k_rr"):
        apfsim.load_scenario(S1, overrides={"apf.k_rr": "lots"})
    with pytest.raises(apfsim.ScenarioError, match="missing.yaml"):
        apfsim.load_scenario(tmp_path / "missing.yaml")
    assert issubclass(apfsim.ScenarioError, ValueError)


def test_plan_has_the_trajectory_csv_columns_and_values(tmp_path, cli):
    t = apfsim.plan(apfsim.load_scenario(S3))
    cli("plan", S3, "--out", tmp_path)
    rows = list(csv.reader(open(tmp_path / "trajectory.csv")))
    assert list(t.dtype.names) == rows[0]
    assert len(t) == len(rows) - 1
    ref = np.array(rows[1:], dtype=float)
    for j, name in enumerate(rows[0]):
        assert np.allclose(t[name], ref[:, j], rtol=0, atol=5e-6 if j else 5e-3), name


def test_run_in_memory_has_the_summary_fields_and_log_columns():
    run = apfsim.run(S1, method="modified")
    assert run.status == "reached_goal" and run.summary["reached_goal"] is True and run.out is None
    assert list(run.summary) == apfsim._apfsim.summary_keys()
    assert list(run.log.dtype.names) == apfsim._apfsim.log_csv_header([]).strip().split(",")
    assert len(run.log) == round(run.summary["sim_time_s"] * 100) + 1
    assert run.log["apf_active"].dtype == bool and run.log["clusters"].dtype == np.int32
    assert run.log["apf_active"].any() and np.isfinite(run.log["x_m"]).all()
    # The path length of the summary is the log's own.
    p = np.stack([run.log["x_m"], run.log["y_m"], run.log["z_m"]], axis=1)
    assert math.isclose(np.linalg.norm(np.diff(p, axis=0), axis=1).sum(), run.summary["path_length_m"], rel_tol=1e-9)


def test_run_with_out_writes_the_run_directory_the_cli_writes(tmp_path, cli):
    run = apfsim.run(S3, method="conventional", out=tmp_path / "py")
    cli("run", S3, "--method", "conventional", "--out", tmp_path / "cli", "--no-render")
    for f in ("log.csv", "scenario.resolved.yaml"):
        assert read(tmp_path / "py" / f) == read(tmp_path / "cli" / f), f
    a = json.loads(read(tmp_path / "py" / "summary.json"))
    b = json.loads(read(tmp_path / "cli" / "summary.json"))
    assert {k: v for k, v in a.items() if k not in TIMING} == {k: v for k, v in b.items() if k not in TIMING}
    assert run.summary == a
    # The in-memory log is the file's, to the digits the file keeps.
    rows = list(csv.reader(open(tmp_path / "cli" / "log.csv")))
    ref = np.array(rows[1:], dtype=float)
    for j, name in enumerate(rows[0]):
        col = run.log[name].astype(float)
        assert np.allclose(col, ref[:, j], rtol=1e-5, atol=1e-5), name


def test_run_with_render_draws_the_images_and_a_log_rate_thins_the_log(tmp_path):
    run = apfsim.run(S1, method="modified", out=tmp_path, render=True, log_rate=10)
    for f in ("scene.png", "xy.png", "forces.png"):
        assert (tmp_path / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f
    lines = read(tmp_path / "log.csv").splitlines()
    assert len(lines) - 1 == len(run.log[::10]) + (0 if (len(run.log) - 1) % 10 == 0 else 1)
    with pytest.raises(ValueError, match="log_rate"):
        apfsim.run(S1, log_rate=7)


def test_view_writes_the_page_the_cli_writes(tmp_path, cli):
    apfsim.run(S1, out=tmp_path / "run")  # render=False: no replay.html yet
    assert not (tmp_path / "run" / "replay.html").exists()
    page = apfsim.view(tmp_path / "run")
    assert page == str(tmp_path / "run" / "replay.html")
    first = (tmp_path / "run" / "replay.html").read_bytes()
    cli("view", tmp_path / "run")
    assert (tmp_path / "run" / "replay.html").read_bytes() == first
    assert b'id="apfsim-data"' in first
    with pytest.raises(ValueError, match="not a run, compare or batch directory"):
        apfsim.view(tmp_path)


def test_seed_loads_the_scenario_again_with_that_seed():
    a = apfsim.load_scenario(FOREST, overrides={"seed": 3})
    b = apfsim.load_scenario(FOREST).with_overrides({"seed": 3})
    assert a.to_yaml() == b.to_yaml()
    assert a.to_yaml() != apfsim.load_scenario(FOREST, overrides={"seed": 4}).to_yaml()
    r3 = apfsim.run(FOREST, method="modified", seed=3)
    assert r3.summary["seed"] == 3
    assert r3.summary == {**apfsim.run(a, method="modified").summary,
                          **{k: r3.summary[k] for k in TIMING}}


def test_scan_is_the_cli_scan(tmp_path, cli):
    points, clusters = apfsim.scan(S3, at=(2.0, 1.0, 2.0), yaw=0.3)
    cli("scan", S3, "--at", "2,1,2", "--yaw", "0.3", "--out", tmp_path)
    ref = json.loads(read(tmp_path / "clusters.json"))
    assert points.shape == (ref["hits"], 3) and points.dtype == np.float64
    assert len(clusters) == len(ref["clusters"]) > 0
    for c, r in zip(clusters, ref["clusters"]):
        assert c["points"] == r["points"]
        for k in ("centroid", "nearest", "min", "max"):
            assert np.allclose(c[k], r[k], rtol=1e-8, atol=1e-8), k
    with pytest.raises(ValueError):
        apfsim.scan(S3, at=(0, float("nan"), 2))


def test_batch_rows_are_the_results_csv_rows(tmp_path):
    rows = apfsim.batch([S1, S3], ["modified", "conventional"], seeds=[1], jobs=2, out=tmp_path, quiet=True)
    assert [(r["scenario"], r["method"]) for r in rows] == [
        ("s1_wall", "modified"), ("s1_wall", "conventional"), ("s3_cylinders", "modified"),
        ("s3_cylinders", "conventional")]
    table = {r["run_dir"]: r for r in csv.DictReader(open(tmp_path / "results.csv"))}
    for r in rows:
        assert all(not isinstance(v, (dict, list)) for v in r.values())  # flat: pandas.DataFrame(rows)
        ref = table[r["run_dir"]]
        assert list(r) == list(ref)
        assert r["status"] == ref["status"] and r["seed"] == int(ref["seed"])
        assert math.isclose(r["path_length_m"], float(ref["path_length_m"]), rel_tol=1e-6)
    assert (tmp_path / "report.md").exists()
    # Without out, a temporary directory holds the runs and the rows come back the same.
    again = apfsim.batch(S1, "modified,conventional", seeds="1", jobs=1, quiet=True)
    assert [{k: v for k, v in r.items() if k not in TIMING} for r in again] == [
        {k: v for k, v in r.items() if k not in TIMING} for r in rows[:2]]


def test_batch_checks_its_input_first():
    with pytest.raises(apfsim.ScenarioError, match="apf.k_rr"):
        apfsim.batch([S1], ["modified"], seeds=[1], overrides={"apf.k_rr": -1}, quiet=True)
    with pytest.raises(ValueError, match="no_such_method"):
        apfsim.batch([S1], ["no_such_method"], seeds=[1], quiet=True)


def test_methods_lists_the_builtins_with_their_descriptions(cli):
    m = apfsim.methods()
    assert list(m)[:3] == ["modified", "conventional", "khatib"]
    for name in ("modified", "conventional", "khatib"):
        assert m[name] in cli("methods").stdout
    with pytest.raises(ValueError, match="method nope: expected modified, conventional"):
        apfsim.run(S1, method="nope")
