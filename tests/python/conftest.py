"""Shared fixtures of the Python tests (run by ctest as python_pytest, PYTHONPATH set)."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "examples" / "scenarios"


@pytest.fixture
def cli():
    """Runs the slung command-line tool built beside the module."""
    exe = os.environ.get("SLUNG_CLI")
    if not exe:
        pytest.skip("SLUNG_CLI not set (ctest sets it)")

    def run(*args):
        return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, cwd=ROOT)

    return run
