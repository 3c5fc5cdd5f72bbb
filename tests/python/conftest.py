"""Shared fixtures of the Python tests (run by CTest: tests/python/CMakeLists.txt sets TALUS_SOURCE_DIR,
TALUS_EXE and PYTHONPATH to the build tree's package)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("TALUS_SOURCE_DIR", Path(__file__).resolve().parents[2]))
TALUS_EXE = os.environ.get("TALUS_EXE", str(SOURCE / "build" / "bin" / "talus"))


def case_path(name: str) -> str:
    """Path of a case under cases/."""
    return str(SOURCE / "cases" / name)


def run_cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    """Runs the talus executable; returns the finished process (text output)."""
    return subprocess.run([TALUS_EXE, *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def cli_summary(case: str, out: Path, *sets: str) -> dict:
    """summary.json of `talus run case --threads 1` into `out` (with --set overrides)."""
    args = ["run", case, "--quiet", "--threads", "1", "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    r = run_cli(*args)
    assert r.returncode == 0, r.stderr
    return json.loads((out / "summary.json").read_text())


def comparable(summary: dict) -> dict:
    """A summary without what differs between two runs of the same case: wall times, the command, the
    results folder's checkpoint bookkeeping."""
    s = json.loads(json.dumps(summary))
    for k in ("timing", "command", "checkpoint", "restart"):
        s.pop(k, None)
    if "mechanics" in s:
        s["mechanics"].pop("stage_times", None)
    return s


@pytest.fixture
def out(tmp_path: Path) -> Path:
    """A fresh results folder."""
    return tmp_path / "out"
