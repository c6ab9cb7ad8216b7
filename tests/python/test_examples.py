"""examples/python/ runs as a user runs it, and what it prints is what it flew."""

import csv
import json
import os
import pathlib
import subprocess
import sys

from conftest import ROOT

PNG = b"\x89PNG\r\n\x1a\n"


def example(name, *args):
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / name), *map(str, args)],
                       capture_output=True, text=True, env=os.environ.copy(), cwd=ROOT)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_custom_method_flies_the_vfh_steer_beside_modified_on_s1(tmp_path):
    out = example("custom_method.py", "--out", tmp_path)
    assert (tmp_path / "custom_method.png").read_bytes()[:8] == PNG
    for m in ("vfh", "modified"):
        s = json.loads((tmp_path / m / "summary.json").read_text())
        assert s["method"] == m and s["scenario"] == "s1_wall"
        line = next(l for l in out.splitlines() if l.startswith(m + " "))
        assert s["status"] in line and f"{s['path_length_m']:.2f} m" in line
    header = (tmp_path / "vfh" / "log.csv").read_text().splitlines()[0]
    assert header.endswith(",m_steer_rad,m_blocked_bins")


def test_analyse_batch_tabulates_the_batch_it_ran(tmp_path):
    out = example("analyse_batch.py", "--out", tmp_path, "--seeds", "1-20", "--jobs", "2")
    assert (tmp_path / "analyse_batch.png").read_bytes()[:8] == PNG
    rows = list(csv.DictReader(open(tmp_path / "results.csv")))
    assert len(rows) == 40
    for m in ("modified", "conventional"):
        k = sum(r["status"] == "reached_goal" for r in rows if r["method"] == m)
        line = next(l for l in out.splitlines() if l.startswith(m + " "))
        assert line.split()[1:3] == ["20", str(k)], line
