"""Fixtures of the Python suite. ctest runs it with PYTHONPATH=build/python
and APFSIM_BIN=build/apfsim (tests/python/CMakeLists.txt); by hand:
  PYTHONPATH=build/python:tests/python APFSIM_BIN=build/apfsim python3 -m pytest tests/python
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def scenario(name):
    return str(ROOT / "scenarios" / name)


@pytest.fixture
def cli():
    """Runs the apfsim executable: cli("run", path, "--out", d) -> CompletedProcess."""
    exe = os.environ.get("APFSIM_BIN", str(ROOT / "build" / "apfsim"))

    def run(*args, check=True):
        return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, check=check)

    return run


def read(path):
    return pathlib.Path(path).read_text()
