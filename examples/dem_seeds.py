#!/usr/bin/env python3
"""A DEM study over seeds from Python: one scene, several seeds, a table of the readings.

Usage: PYTHONPATH=build/release/python examples/dem_seeds.py SCENE_TOML [N]
(data_synthetic/dem/bdt_random/scene.toml, a random packing, scatters from seed to seed)
Runs seeds 1..N (default 3) of the scene in process and prints each seed's peak stress, crack
start and bonds broken, then the mean and standard deviation of the peak."""
import statistics
import sys
import tomllib

import rocklab

scene = tomllib.load(open(sys.argv[1], "rb"))
n = int(sys.argv[2]) if len(sys.argv) > 2 else 3
peaks = []
print("seed  peak_MPa  crack_start  broken")
for seed in range(1, n + 1):
    scene["specimen"]["seed"] = seed
    r = rocklab.dem.run(scene)["results"]
    peaks.append(r["peak_stress_Pa"] / 1e6)
    start = r["crack_start_y_over_R"]
    print(f"{seed:4d}  {peaks[-1]:8.3f}  {'-' if start is None else f'{start:.2f}':>11}  "
          f"{r['broken_bonds_tension'] + r['broken_bonds_shear']:6d}")
sd = statistics.stdev(peaks) if n > 1 else 0.0
print(f"peak {statistics.mean(peaks):.3f} +- {sd:.3f} MPa over {n} seeds")
