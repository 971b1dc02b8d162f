"""rocklab.dem.run against `rocklab dem run` on the shipped scenes: the same readings."""
import json
import tomllib

import numpy as np
import pytest

import rocklab
from conftest import DATA


def strip(d):
    return {k: v for k, v in d.items() if k != "wall_time_s"}


@pytest.mark.parametrize("scene", ["bdt", "uct"])
def test_run_gives_the_cli_readings(cli, tmp_path, scene):
    path = DATA / "dem" / scene / "scene.toml"
    cli("dem", "run", path, "--out", tmp_path / "cli")
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    r = rocklab.dem.run(path)
    assert strip(r["results"]) == strip(summary["results"])
    history = np.genfromtxt(tmp_path / "cli" / "history.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(history["stress_Pa"], r["history"]["stress"])
    np.testing.assert_array_equal(history["time_s"], r["history"]["time"])
    broken = r["results"]["broken_bonds_tension"] + r["results"]["broken_bonds_shear"]
    assert len(r["cracks"]["time"]) == broken == len(r["cracks"]["mode"])


def test_progress_is_called_and_its_error_raised_after_the_run():
    calls = []
    r = rocklab.dem.run(DATA / "dem" / "bdt" / "scene.toml",
                        progress=lambda label, done, total: calls.append((label, done, total)),
                        interval=0.0)
    assert calls and calls[-1][1] > 0
    assert r["results"]["steps"] > 0

    def fail(label, done, total):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        rocklab.dem.run(DATA / "dem" / "bdt" / "scene.toml", progress=fail, interval=0.0)


def test_a_scene_dict_with_a_bad_key_names_it():
    scene = tomllib.loads((DATA / "dem" / "bdt" / "scene.toml").read_text())
    scene["bond"]["tensile_strength"] = -5.0
    with pytest.raises(rocklab.ConfigError) as info:
        rocklab.dem.run(scene)
    assert [e["key"] for e in info.value.errors] == ["bond.tensile_strength"]
