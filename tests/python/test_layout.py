"""The structures declared in python/rootless/_ffi.py have the C compiler's
sizes and field offsets (a header change not mirrored there fails here)."""
import os
import subprocess

import pytest

from rootless._ffi import ffi


def layout():
    exe = os.environ.get("ROOTLESS_LAYOUT")
    if not exe:
        pytest.skip("ROOTLESS_LAYOUT does not name the layout program")
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    return [line.split() for line in out.splitlines()]


def test_sizes_and_offsets():
    rows = layout()
    assert len(rows) > 50
    for name, value in rows:
        if "." in name:
            struct, field = name.split(".")
            assert ffi.offsetof(struct, field) == int(value), \
                f"{name}: offset {ffi.offsetof(struct, field)} in _ffi.py, {value} in C"
        else:
            assert ffi.sizeof(name) == int(value), \
                f"{name}: size {ffi.sizeof(name)} in _ffi.py, {value} in C: update the declaration"
