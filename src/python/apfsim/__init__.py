"""apfsim from Python: scenarios, plans, runs, scans and batches as Python
objects with NumPy arrays, and avoidance methods written in Python that fly
in the loop like the built-in ones.

    import apfsim
    s = apfsim.load_scenario("scenarios/s1_wall.yaml", overrides={"apf.k_rr": 0})
    run = apfsim.run(s, method="modified")
    run.status, run.summary["time_to_goal_s"], run.log["x_m"]

Make it importable with PYTHONPATH=build/python (the CMake build writes the
package there). Every call runs the same C++ as the `apfsim` command line:
a run directory written with out= is the one `apfsim run` writes.
"""

import json
import os
import tempfile

import numpy as np

from . import _apfsim
from ._apfsim import Command, Follow, GoalPoint, Observation, Offset, Velocity

__all__ = [
    "Scenario", "Run", "ScenarioError", "MethodError", "Command", "Follow", "Velocity", "GoalPoint", "Offset",
    "Observation", "load_scenario", "plan", "run", "scan", "batch", "view", "register_method", "methods",
]


class ScenarioError(ValueError):
    """A scenario that cannot be loaded or flown; str() is the one-line
    message the command line prints ("<file>: <key>: <problem>")."""


class MethodError(RuntimeError):
    """A Python method raised during a run; the message ends with its traceback."""


_apfsim._set_errors(ScenarioError, MethodError)


def _yaml_text(value):
    """A Python value as the YAML text of a --set override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, float, np.integer, np.floating)):
        return repr(float(value)) if isinstance(value, (float, np.floating)) else str(int(value))
    if isinstance(value, str):
        return value
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_yaml_text(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    raise TypeError(f"override value {value!r}: expected a number, bool, str, list or dict")


def _override_list(overrides):
    if overrides is None:
        return []
    items = overrides.items() if isinstance(overrides, dict) else overrides
    return [(str(k), _yaml_text(v)) for k, v in items]


class Section:
    """Attribute access to one mapping of a scenario: s.apf.k_rr, s.uav.start,
    s.world.obstacles[0].radius. Read-only; change a scenario with overrides."""

    __slots__ = ("_data", "_key")

    def __init__(self, data, key):
        object.__setattr__(self, "_data", data)
        object.__setattr__(self, "_key", key)

    def __getattr__(self, name):
        try:
            return _wrap(self._data[name], f"{self._key}.{name}" if self._key else name)
        except KeyError:
            raise AttributeError(f"{self._key or 'scenario'} has no key {name!r} "
                                 f"(keys: {', '.join(self._data)})") from None

    def __getitem__(self, dotted):
        node = self
        for part in str(dotted).split("."):
            node = node[int(part)] if isinstance(node, list) else getattr(node, part)
        return node

    def __setattr__(self, name, value):
        raise AttributeError("a scenario is read-only: load it again with overrides={...}")

    def __dir__(self):
        return list(self._data)

    def __iter__(self):
        return iter(self._data)

    def __contains__(self, name):
        return name in self._data

    def to_dict(self):
        """The mapping as plain dicts and lists (a deep copy)."""
        return json.loads(json.dumps(self._data))

    def __repr__(self):
        return f"<apfsim section {self._key or '(top)'}: {', '.join(self._data)}>"


def _wrap(value, key):
    if isinstance(value, dict):
        return Section(value, key)
    if isinstance(value, list):
        return [_wrap(v, f"{key}.{i}") for i, v in enumerate(value)]
    return value


class Scenario(Section):
    """A loaded and validated scenario: every key of the resolved scenario
    (defaults filled in) by attribute (s.apf.k_rt) or dotted name
    (s["apf.k_rt"]); to_yaml() is scenario.resolved.yaml."""

    __slots__ = ("_native", "_yaml", "_path", "_overrides")

    def __init__(self, native, yaml_text, path, overrides):
        Section.__init__(self, _apfsim.yaml_data(yaml_text), "")
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_yaml", yaml_text)
        object.__setattr__(self, "_path", path)
        object.__setattr__(self, "_overrides", overrides)

    @property
    def path(self):
        """The file it was loaded from."""
        return self._path

    @property
    def overrides(self):
        """The overrides it was loaded with, as (key, YAML text) pairs."""
        return list(self._overrides)

    def to_yaml(self):
        return self._yaml

    def _flyable(self):
        if self._native is None:  # made from a run's resolved YAML (a method's reset)
            native = _apfsim.load_string(self._yaml, self._path or "scenario.resolved.yaml", [])
            object.__setattr__(self, "_native", native)
        return self._native

    def with_overrides(self, overrides):
        """The same file loaded again with more overrides."""
        return load_scenario(self._path, overrides=self._overrides + _override_list(overrides))

    def __repr__(self):
        return f"<apfsim.Scenario {self._data.get('name')!r} from {self._path}>"


def _scenario_from_yaml(text):
    """The Scenario a Python method's reset() receives: the run's resolved scenario."""
    data = _apfsim.yaml_data(text)
    s = Scenario.__new__(Scenario)
    Section.__init__(s, data, "")
    for k, v in (("_native", None), ("_yaml", text), ("_path", ""), ("_overrides", [])):
        object.__setattr__(s, k, v)
    return s


def load_scenario(path, overrides=None):
    """Loads and validates a scenario file. overrides: {"apf.k_rr": 0, ...}
    (or (key, value) pairs), applied like `--set key=value`. Bad input raises
    ScenarioError with the command line's one-line message."""
    path = os.fspath(path)
    kv = _override_list(overrides)
    native = _apfsim.load(path, kv)
    return Scenario(native, native.to_yaml(), path, kv)


def _structured(columns):
    dtype = [(name, a.dtype) for name, a in columns]
    n = len(columns[0][1]) if columns else 0
    out = np.empty(n, dtype=dtype)
    for name, a in columns:
        out[name] = a
    return out


def plan(scenario):
    """The TOPP-RA trajectory through the scenario's waypoints at the control
    rate: a structured array with the trajectory.csv columns (t_s, x_m, ...)."""
    return _structured(_apfsim.plan(_as_scenario(scenario)._flyable()))


class Run:
    """One flight: .status, .summary (the summary.json fields), .log (a
    structured array with the log.csv columns), .out (the run directory or None)."""

    def __init__(self, summary, log, diagnostic_names, out):
        self.summary = summary
        self.log = log
        self.diagnostic_names = list(diagnostic_names)
        self.out = out

    @property
    def status(self):
        return self.summary["status"]

    def __repr__(self):
        return f"<apfsim.Run {self.summary['scenario']} [{self.summary['method']}]: {self.status}>"


def _as_scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return load_scenario(scenario)
    raise TypeError(f"expected an apfsim.Scenario or a path, not {type(scenario).__name__}")


def run(scenario, method="modified", out=None, render=False, seed=None, save_clouds=False, log_rate=None):
    """Flies the scenario in the loop. method: any registered name
    (apfsim.methods()). out: a directory to write as `apfsim run --out`
    does (render=True adds the images, log_rate thins log.csv as --log-rate).
    seed: the scenario loaded again with seed=N (random worlds, noise)."""
    s = _as_scenario(scenario)
    if seed is not None:
        s = s.with_overrides({"seed": int(seed)})
    native = s._flyable()
    stride = 1
    if log_rate is not None:
        stride = _apfsim.log_stride_for(float(log_rate), float(s.sim.control_rate_hz))
    summary, columns, names = _apfsim.run(native, str(method), os.fspath(out) if out else "", bool(render),
                                          bool(save_clouds), stride)
    return Run(json.loads(summary), _structured(columns), names, os.fspath(out) if out else None)


def scan(scenario, at, yaw=0.0):
    """One LiDAR scan from a level sensor at `at` (m) with heading yaw (rad),
    against the world at t = 0, as `apfsim scan`: (points, an n x 3 array in
    the world frame; clusters, a list of dicts with centroid, nearest,
    points, min and max)."""
    at = np.asarray(at, dtype=float).reshape(3)
    return _apfsim.scan(_as_scenario(scenario)._flyable(), at, float(yaw))


def view(directory):
    """Writes the directory's page for the browser, as `apfsim view`:
    replay.html for a run or compare directory, report.html for a batch
    directory. Returns the page's path. A directory that is none of these,
    or whose files cannot be read, raises ValueError; a page that cannot be
    written, OSError."""
    page, message, code = _apfsim.view(os.fspath(directory))
    if code == 2:
        raise ValueError(message)
    if code != 0:
        raise OSError(message)
    return page


def _seed_list(seeds):
    if isinstance(seeds, int):
        return [seeds]
    if isinstance(seeds, range):
        return list(seeds)
    if isinstance(seeds, str):
        out = []
        for part in seeds.split(","):
            lo, _, hi = part.partition("-")
            out.extend(range(int(lo), int(hi or lo) + 1))
        return out
    return [int(s) for s in seeds]


def batch(scenarios, methods, seeds, jobs=None, out=None, quiet=False, overrides=None, render=False, log_rate=None):
    """The cross product of scenarios (paths or Scenarios loaded with the same
    overrides), methods and seeds (a list, a range or "1-20"), run as
    `apfsim batch` runs it (jobs threads; every run's directory, results.csv
    and report.md under out, a temporary directory when None). Returns one
    dict per run with the results.csv columns: pandas.DataFrame(rows) works."""
    if isinstance(scenarios, (str, os.PathLike, Scenario)):
        scenarios = [scenarios]
    if isinstance(methods, str):
        methods = [m.strip() for m in methods.split(",")]
    loaded = [_as_scenario(s) if not isinstance(s, (str, os.PathLike)) else None for s in scenarios]
    kv = _override_list(overrides)
    given = {tuple(s.overrides) for s in loaded if s is not None}
    if len(given) > 1:
        raise ValueError("batch: the scenarios were loaded with different overrides; give the paths and overrides=")
    if given and not kv:
        kv = list(next(iter(given)))
    paths = [s.path if s is not None else os.fspath(p) for s, p in zip(loaded, scenarios)]
    names = [load_scenario(p, kv).name for p in paths]  # validates every file first: ScenarioError
    seed_list = _seed_list(seeds)
    with tempfile.TemporaryDirectory(prefix="apfsim-batch-") as tmp:
        out_dir = os.fspath(out) if out else tmp
        rc = _apfsim.batch(paths, kv, list(methods), seed_list, int(jobs or 0), out_dir, bool(quiet), bool(render),
                           float(log_rate or 0.0))
        if rc == 2:
            raise ScenarioError(f"apfsim batch: bad input (exit 2); the message is on stderr")
        if rc != 0:
            raise RuntimeError(f"apfsim batch failed with exit code {rc} (see stderr)")
        rows, missing = [], []
        for seed in seed_list:
            for name in names:
                for m in methods:
                    run_dir = f"runs/{name}/{m}/seed_{seed}"
                    try:
                        with open(os.path.join(out_dir, run_dir, "summary.json")) as f:
                            summary = json.load(f)
                    except FileNotFoundError:
                        missing.append(run_dir)
                        continue
                    row = {k: summary[k] for k in ("scenario", "method", "seed", "status")}
                    row["run_dir"] = run_dir  # relative to out, as in results.csv
                    row.update((k, v) for k, v in summary.items() if k not in row)
                    rows.append(row)
        if missing:
            raise RuntimeError(f"apfsim batch: {len(missing)} of {len(missing) + len(rows)} runs could not be "
                               f"flown (the first: {missing[0]}); their messages are on stderr")
    return rows


def register_method(name, factory, description=""):
    """Registers a Python avoidance method: factory() makes an object with
    reset(scenario) and command(observation) -> Follow(), Velocity(v),
    GoalPoint(p) or Offset(o); optionally diagnostic_names() and
    diagnostics() (logged as m_<name> columns). Every verb of this process
    (run, batch) then flies it by name. Registering a Python method's name
    again replaces it."""
    _apfsim.register_method(str(name), factory, str(description))


def methods():
    """The registered methods: {name: one-line description}."""
    return dict(_apfsim.methods())
