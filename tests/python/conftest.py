"""The rocklab package under test (BUILD/python on PYTHONPATH, set by ctest) and the CLI beside
it (ROCKLAB_EXE), so that the package's numbers can be checked against the executable's."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data_synthetic"


@pytest.fixture(scope="session")
def cli():
    exe = os.environ.get("ROCKLAB_EXE")
    if not exe:
        pytest.skip("ROCKLAB_EXE is not set (ctest sets it to the build's rocklab)")

    def run(*args):
        done = subprocess.run([exe, "--quiet", "--force", *map(str, args)], capture_output=True,
                              text=True)
        assert done.returncode == 0, done.stderr
        return done

    return run


@pytest.fixture(scope="session")
def virtual_tests(cli, tmp_path_factory):
    """The shipped virtual SHPB tests, written by `rocklab synth shpb` (folder per case)."""
    top = tmp_path_factory.mktemp("synth")
    out = {}
    for case in ("cylinder", "disc", "shaped"):
        cli("synth", "shpb", DATA / "shpb" / case / "synth.toml", "--out", top / case)
        out[case] = top / case
    return out
