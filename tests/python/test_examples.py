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


def png(path):
    """True when `path` is a PNG image (its signature)."""
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_shpb_reduce(virtual_tests, tmp_path):
    out = run("shpb_reduce.py", virtual_tests["cylinder"] / "shpb.toml", tmp_path / "shpb.png")
    assert "peak" in out and "100% of the peak" in out
    assert png(tmp_path / "shpb.png")


def test_dem_seeds(tmp_path):
    out = run("dem_seeds.py", DATA / "dem" / "bdt_random" / "scene.toml", 2, tmp_path / "t.csv")
    assert "over 2 seeds" in out
    # The pandas table as written: a header, then one row a seed.
    rows = (tmp_path / "t.csv").read_text().splitlines()
    assert rows[0].startswith("seed,peak_MPa,crack_start_y_over_R,valid_split,broken")
    assert len(rows) == 3


def test_dic_field(cli, tmp_path):
    cli("synth", "speckle", DATA / "dic" / "strain" / "synth.toml", "--out", tmp_path / "synth")
    out = run("dic_field.py", tmp_path / "synth" / "dic.toml", tmp_path / "exx.png")
    # The speckle is stretched by 0.5 % along x by the last frame: Green-Lagrange exx =
    # 0.005 + 0.005^2 / 2, eyy of its -0.15 % = -0.0015 + 0.0015^2 / 2.
    last = out.splitlines()[-2].split()
    assert abs(float(last[2]) - 0.0050125) < 1e-4 and abs(float(last[3]) + 0.0014989) < 1e-4, out
    assert png(tmp_path / "exx.png")


def test_calibrate_model():
    out = run("calibrate_model.py")
    # The search finds the values the "lab" strengths were made with (150 MPa, 20).
    sigma_ci = float(out.split("sigma_ci ")[1].split()[0])
    m = float(out.split(" m ")[1].split()[0])
    assert abs(sigma_ci - 150) < 2 and abs(m - 20) < 0.5, out
