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


def test_study_writes_and_reads_what_the_cli_does(cli, tmp_path):
    path = DATA / "dem" / "bdt_random" / "scene.toml"
    cli("dem", "study", path, "-n", "2", "--out", tmp_path / "cli")
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    r = rocklab.dem.study(path, tmp_path / "py", realisations=2)
    assert strip(r["results"]) == strip(summary["results"])
    assert (tmp_path / "py" / "realisations.csv").read_text().splitlines()[0] == \
        (tmp_path / "cli" / "realisations.csv").read_text().splitlines()[0]
    with pytest.raises(rocklab.ConfigError):  # the folder is there: refused without force
        rocklab.dem.study(path, tmp_path / "py", realisations=2)


def test_grains_of_a_scene_without_grains_is_a_config_error(tmp_path):
    with pytest.raises(rocklab.ConfigError) as info:
        rocklab.dem.grains(DATA / "dem" / "bdt" / "scene.toml", tmp_path / "g")
    assert info.value.errors[0]["key"] == "grains.enabled"


def test_the_last_state_comes_back_as_arrays():
    r = rocklab.dem.run(DATA / "dem" / "bdt" / "scene.toml")
    p = r["particles"]
    n = r["results"]["particles"]
    assert p["position"].shape == (n, 3) and p["velocity"].shape == (n, 3)
    assert p["radius"].shape == (n,) and np.all(p["radius"] > 0)
    # Each sphere's damage is its share of lost bonds: the lost bond ends over all bond ends is
    # what summary.json counts (two ends a broken bond).
    broken = r["results"]["broken_bonds_tension"] + r["results"]["broken_bonds_shear"]
    assert 0 < p["damage"].max() <= 1 and broken > 0


def test_a_callback_that_answers_false_stops_the_run():
    full = rocklab.dem.run(DATA / "dem" / "bdt" / "scene.toml")
    calls = []

    def stop_soon(label, done, total):
        calls.append(done)
        return len(calls) < 3  # False on the third call

    r = rocklab.dem.run(DATA / "dem" / "bdt" / "scene.toml", progress=stop_soon, interval=0.0)
    assert r["results"]["stopped_by"] == "stopped by the caller"
    assert r["results"]["steps"] < full["results"]["steps"]
    assert len(r["history"]["time"]) < len(full["history"]["time"])


def test_a_scene_is_checked_when_made_and_runs_as_dem_run_does():
    path = DATA / "dem" / "bdt" / "scene.toml"
    scene = rocklab.dem.Scene(path)
    # The effective config: the file's value, and a default the file leaves out.
    assert scene.config["bond"]["tensile_strength"] == tomllib.loads(path.read_text())["bond"][
        "tensile_strength"]
    assert "model" in scene.config["bond"]
    assert strip(scene.run()["results"]) == strip(rocklab.dem.run(path)["results"])
    bad = tomllib.loads(path.read_text())
    bad["bond"]["tensile_strength"] = -5.0
    with pytest.raises(rocklab.ConfigError):
        rocklab.dem.Scene(bad)
