"""Shared fixtures of the Python package's tests (run by ctest: test_python).

The environment names the build: PYTHONPATH holds build/python,
ROOTLESS_BIN the command-line program, ROOTLESS_SOURCE_DIR the source tree,
ROOTLESS_LAYOUT the layout program (tests/python/layout.c)."""
import os
import subprocess

import pytest

SRC = os.environ.get("ROOTLESS_SOURCE_DIR",
                     os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("ROOTLESS_BIN", "rootless")


def problem(name):
    return os.path.join(SRC, "problems", name)


def cli(*args, code=0):
    """Run the rootless program; its CompletedProcess (text). Fails unless it exits with code."""
    r = subprocess.run([BIN, *args], capture_output=True, text=True)
    assert r.returncode == code, f"rootless {' '.join(args)}: exit {r.returncode}: {r.stderr}"
    return r


@pytest.fixture
def tmp(tmp_path):
    return tmp_path
