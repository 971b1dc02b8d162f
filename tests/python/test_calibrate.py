"""rocklab.calibrate.search with a Python model whose answer is known."""
import math

import rocklab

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
