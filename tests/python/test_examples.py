"""The examples/ scripts run as a user runs them (each must exit 0 and print its readings)."""
import os
import subprocess
import sys

from conftest import DATA, ROOT

EXAMPLES = ROOT / "examples"


def run(script, *args):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)],
                          capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_shpb_reduce(virtual_tests):
    out = run("shpb_reduce.py", virtual_tests["cylinder"] / "shpb.toml")
    assert "peak" in out and "100% of the peak" in out


def test_dem_seeds():
    out = run("dem_seeds.py", DATA / "dem" / "bdt_random" / "scene.toml", 2)
    assert "over 2 seeds" in out


def test_calibrate_model():
    out = run("calibrate_model.py")
    # The search finds the values the "lab" strengths were made with (150 MPa, 20).
    sigma_ci = float(out.split("sigma_ci ")[1].split()[0])
    m = float(out.split(" m ")[1].split()[0])
    assert abs(sigma_ci - 150) < 2 and abs(m - 20) < 0.5, out
