"""The pyproject's wheel: pip builds it (setuptools driving this build tree's CMake), installs it
into a folder of its own, and the package imported from there gives the same numbers as the
package of the build tree."""
import importlib.util
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import DATA, ROOT

if importlib.util.find_spec("pip") is None or importlib.util.find_spec("setuptools") is None:
    pytest.skip("pip and setuptools are needed to build the wheel (python3-pip, python3-setuptools)",
                allow_module_level=True)


def test_the_wheel_installs_a_working_package(cli, tmp_path):
    tree = pathlib.Path(os.environ["ROCKLAB_EXE"]).resolve().parents[1]
    env = dict(os.environ, ROCKLAB_CMAKE_BUILD_DIR=str(tree))
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
    built = subprocess.run([*pip, "wheel", str(ROOT), "--no-build-isolation", "--no-deps", "-w",
                            str(tmp_path / "dist")], capture_output=True, text=True, env=env)
    assert built.returncode == 0, built.stdout + built.stderr
    wheels = list((tmp_path / "dist").glob("rocklab-*.whl"))
    assert len(wheels) == 1
    installed = subprocess.run([*pip, "install", "--no-deps", "--no-index", "--target",
                                str(tmp_path / "site"), str(wheels[0])], capture_output=True,
                               text=True)
    assert installed.returncode == 0, installed.stderr
    cli("synth", "shpb", DATA / "shpb" / "cylinder" / "synth.toml", "--out", tmp_path / "cyl")
    code = ("import json, sys, rocklab; r = rocklab.shpb.reduce(sys.argv[1]); "
            "print(rocklab.__file__); print(json.dumps(r['results']['peak_stress_Pa']))")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(tmp_path / "site")
    done = subprocess.run([sys.executable, "-c", code, str(tmp_path / "cyl" / "shpb.toml")],
                          capture_output=True, text=True, env=env, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    where, peak = done.stdout.split()
    assert pathlib.Path(where).is_relative_to(tmp_path / "site")
    import rocklab  # the build tree's package, for the same numbers
    assert float(peak) == rocklab.shpb.reduce(tmp_path / "cyl" / "shpb.toml")["results"][
        "peak_stress_Pa"]
