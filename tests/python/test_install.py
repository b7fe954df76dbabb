"""`cmake --install` installs the package: importable from the prefix, with
its own shared library, and the same results as the build tree's."""
import os
import subprocess
import sys

import pytest


def test_installed_package(tmp):
    build, where = os.environ.get("ROOTLESS_BUILD_DIR"), os.environ.get("ROOTLESS_PYTHON_INSTALL_DIR")
    if not build or not where:
        pytest.skip("ROOTLESS_BUILD_DIR / ROOTLESS_PYTHON_INSTALL_DIR not set")
    prefix = tmp / "prefix"
    r = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    pkg = prefix / where / "rootless"
    assert (pkg / "librootless.so").is_file() and (pkg / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "ROOTLESS_LIBRARY")}
    env["PYTHONPATH"] = str(prefix / where)
    code = ("import rootless, sys; p = rootless.load(sys.argv[1], set={'simulation.duration': 0.2}); "
            "print(rootless.__file__); print(repr(p.simulate()['x'][-1]))")
    src = os.environ["ROOTLESS_SOURCE_DIR"]
    r = subprocess.run([sys.executable, "-c", code, os.path.join(src, "problems", "turn.yaml")],
                       capture_output=True, text=True, env=env, cwd=tmp)
    assert r.returncode == 0, r.stderr
    where_from, x = r.stdout.split()
    assert where_from.startswith(str(prefix))
    import rootless
    want = rootless.load(os.path.join(src, "problems", "turn.yaml"),
                         set={"simulation.duration": 0.2}).simulate()["x"][-1]
    assert x == repr(want)
