"""``pip install ./python`` into a venv, offline: the installed package imports and steps."""

import os
import shutil
import subprocess
import sys

import pytest

import ffr

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.path.abspath(os.path.join(os.path.dirname(ffr.__file__), "..", ".."))


def test_pip_installs_the_built_binding_into_a_venv(tmp_path):
    pytest.importorskip("venv")
    pytest.importorskip("pip", reason="needs python3-pip (scripts/install-deps.sh installs it)")
    # A copy of what setup.py reads, so that pip's in-tree build leaves the checkout clean.
    repo = tmp_path / "repo"
    shutil.copytree(os.path.join(SOURCE, "python"), repo / "python",
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__", "tests", "examples"))
    shutil.copy(os.path.join(SOURCE, "CMakeLists.txt"), repo / "CMakeLists.txt")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    install = [str(venv / "bin" / "pip"), "install", "-q", "--no-build-isolation", str(repo / "python")]
    unbuilt = subprocess.run(install, env={**env, "FFR_BUILD_DIR": str(tmp_path / "nothing")}, cwd=tmp_path,
                             capture_output=True, text=True)
    assert unbuilt.returncode != 0 and "no ffr._core in" in unbuilt.stdout + unbuilt.stderr
    subprocess.run(install, check=True, env={**env, "FFR_BUILD_DIR": BUILD}, cwd=tmp_path)
    script = ("import ffr, numpy as np; e = ffr.ParallelEnv(modules=6, seed=1); o, _ = e.reset(seed=1); "
              "r = e.step({a: np.zeros(3, dtype=np.float32) for a in e.agents}); print(ffr.__file__, len(r[1]))")
    out = subprocess.run([str(venv / "bin" / "python"), "-c", script], check=True, env=env, cwd=tmp_path,
                         capture_output=True, text=True).stdout.split()
    assert out[0].startswith(str(venv)) and out[1] == "6"
