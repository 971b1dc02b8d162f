#!/usr/bin/env python3
"""Calibrate a model of your own with rocklab's search: a Hoek-Brown-like strength model
sigma_1 = sigma_3 + sigma_ci sqrt(m sigma_3 / sigma_ci + 1) matched to two triaxial strengths.

Usage: PYTHONPATH=build/release/python examples/calibrate_model.py
The "lab" strengths are the model's own at sigma_ci = 150 MPa, m = 20, so the search must find
those two values; it prints the evaluations it needed and what it found."""
import math

import rocklab


def strength(sigma_ci, m, sigma_3):
    return sigma_3 + sigma_ci * math.sqrt(m * sigma_3 / sigma_ci + 1)


def simulate(values, realisations, seed):
    return {f"sigma_1 at {s3:g} MPa": strength(values["sigma_ci"], values["m"], s3)
            for s3 in (0.0, 20.0)}


targets = [{"name": f"sigma_1 at {s3:g} MPa", "value": strength(150.0, 20.0, s3),
            "uncertainty": 1.0} for s3 in (0.0, 20.0)]
parameters = [{"key": "sigma_ci", "min": 50.0, "max": 300.0, "scaling": "log"},
              {"key": "m", "min": 5.0, "max": 40.0}]
r = rocklab.calibrate.search(parameters, targets, simulate, budget=40)
best = r["best_values"]
print(f"{len(r['evaluations'])} evaluations ({r['stopped_by']}): sigma_ci {best['sigma_ci']:.1f} "
      f"MPa, m {best['m']:.2f} (truth 150, 20)")
