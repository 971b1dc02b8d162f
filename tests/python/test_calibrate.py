"""rocklab.calibrate.search with a Python model whose answer is known, and rocklab.calibrate.run,
the DEM calibration, against the CLI's."""
import json
import math

import pytest

import rocklab
from conftest import DATA

PARAMETERS = [{"key": "x", "min": 0.5, "max": 4.0, "scaling": "log"},
              {"key": "y", "min": 0.0, "max": 2.0}]
# a = x^2 + 1 and b = 3 y: the targets a = 5, b = 1.5 are met at x = 2, y = 0.5 alone.
TARGETS = [{"name": "a", "value": 5.0, "uncertainty": 0.01},
           {"name": "b", "value": 1.5, "uncertainty": 0.01}]


def model(values, realisations, seed):
    return {"a": values["x"] ** 2 + 1, "b": 3 * values["y"]}


def test_the_search_finds_the_known_answer_within_the_uncertainties():
    r = rocklab.calibrate.search(PARAMETERS, TARGETS, model, budget=60)
    best = r["evaluations"][r["best"]]
    assert best["ok"]
    # Within the targets' uncertainty: |a - 5| <= 0.01 means |x - 2| <= 0.01 / (2 x) = 0.0025.
    assert abs(best["mean"][0] - 5.0) <= 0.01 and abs(best["mean"][1] - 1.5) <= 0.01
    assert math.isclose(r["best_values"]["x"], 2.0, abs_tol=0.0025)
    assert math.isclose(r["best_values"]["y"], 0.5, abs_tol=0.01 / 3)
    assert len(r["evaluations"]) <= 60


def test_a_failing_model_fails_its_evaluation_not_the_search():
    def flaky(values, realisations, seed):
        if values["x"] > 3:
            raise ValueError("x out of the model's range")
        return model(values, realisations, seed)

    r = rocklab.calibrate.search(PARAMETERS, TARGETS, flaky, budget=30)
    failed = [e for e in r["evaluations"] if not e["ok"]]
    assert failed and all("x out of the model's range" in e["failure"] for e in failed)
    assert r["evaluations"][r["best"]]["ok"]


def test_per_realisation_readings_are_averaged():
    def noisy(values, realisations, seed):
        base = model(values, realisations, seed)
        return {k: [v + 0.001 * (i - (realisations - 1) / 2) for i in range(realisations)]
                for k, v in base.items()}

    r = rocklab.calibrate.search(PARAMETERS, TARGETS, noisy, budget=60, realisations=3)
    best = r["evaluations"][r["best"]]
    assert len(best["spread"]) == 2 and best["spread"][0] > 0


def _small_calibration(tmp_path):
    """The shipped disc calibration (data_synthetic/calibrate/bdt) cut to 6 evaluations."""
    case = DATA / "calibrate" / "bdt"
    (tmp_path / "scene.toml").write_text((case / "scene.toml").read_text())
    text = (case / "calibrate.toml").read_text().replace("budget = 24", "budget = 6")
    assert "budget = 6" in text
    config = tmp_path / "calibrate.toml"
    config.write_text(text)
    return config


def test_the_dem_calibration_gives_the_clis_numbers(cli, tmp_path):
    config = _small_calibration(tmp_path)
    cli("calibrate", config, "--out", tmp_path / "cli")
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())["results"]
    r = rocklab.calibrate.run(config, tmp_path / "py")
    got = r["results"]
    # The same search over the same DEM runs (here in Python worker processes): the same numbers.
    assert got["best_scene_values"] == expected["best_scene_values"]
    assert got["targets"] == expected["targets"]
    assert got["evaluations"] == expected["evaluations"] == len(r["evaluations"]) == 6
    for name in ("best.toml", "history.csv", "history.h5", "journal.jsonl", "summary.json"):
        assert (tmp_path / "py" / name).is_file(), name
    # Resumed, it takes every evaluation from the journal and ends at the same point.
    again = rocklab.calibrate.run(None, tmp_path / "py", resume=True)["results"]
    assert again["reused_from_journal"] == 6 and again["resumed"]
    assert again["best_scene_values"] == expected["best_scene_values"]


def test_a_bad_calibration_config_raises_before_anything_is_written(tmp_path):
    config = _small_calibration(tmp_path)
    config.write_text(config.read_text().replace("budget = 6", "budget = 0"))
    with pytest.raises(rocklab.ConfigError) as raised:
        rocklab.calibrate.run(config, tmp_path / "out")
    assert "calibration.budget" in str(raised.value)
    assert not (tmp_path / "out").exists()
    with pytest.raises(ValueError):
        rocklab.calibrate.run(config, tmp_path / "out", resume=True)
