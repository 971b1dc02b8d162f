#!/usr/bin/env python3
"""A DEM study over seeds from Python: one scene, several seeds, a pandas table of the readings.

Usage: PYTHONPATH=build/release/python examples/dem_seeds.py SCENE_TOML [N] [TABLE_CSV]
(data_synthetic/dem/bdt_random/scene.toml, a random packing, scatters from seed to seed)
Runs seeds 1..N (default 3) of the scene in process, one row a seed (peak stress, crack start,
whether the split is a valid Brazilian test, bonds broken), prints the table and the peak's
mean and standard deviation, and with TABLE_CSV writes the table."""
import sys
import tomllib

import pandas as pd

import rocklab

scene = tomllib.load(open(sys.argv[1], "rb"))
n = int(sys.argv[2]) if len(sys.argv) > 2 else 3
rows = []
for seed in range(1, n + 1):
    scene["specimen"]["seed"] = seed
    r = rocklab.dem.run(scene)["results"]
    rows.append({"seed": seed, "peak_MPa": r["peak_stress_Pa"] / 1e6,
                 "crack_start_y_over_R": r["crack_start_y_over_R"],
                 "valid_split": r.get("valid_tensile_test"),
                 "broken": r["broken_bonds_tension"] + r["broken_bonds_shear"]})
table = pd.DataFrame(rows).set_index("seed")
print(table.to_string(float_format=lambda v: f"{v:.3f}"))
peak = table["peak_MPa"]
sd = peak.std() if n > 1 else 0.0  # pandas: the sample standard deviation (n - 1)
print(f"peak {peak.mean():.3f} +- {sd:.3f} MPa over {n} seeds")
if len(sys.argv) > 3:
    table.to_csv(sys.argv[3])
