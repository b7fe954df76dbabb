"""examples/paper_turn.py runs as a script and draws its PNG."""
import os
import struct
import subprocess
import sys

import pytest

from conftest import SRC


def test_paper_turn(tmp):
    pytest.importorskip("matplotlib")
    png = tmp / "turn.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(SRC, "examples", "paper_turn.py"), str(png)],
                       capture_output=True, text=True, env=env, cwd=tmp)
    assert r.returncode == 0, r.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    assert w >= 600 and h >= 400
    assert "reached" in r.stdout
