#!/usr/bin/env python3
"""A DIC strain field from Python: track a frame sequence, take the fields as numpy arrays, plot one.

Usage: PYTHONPATH=build/release/python examples/dic_field.py DIC_TOML [PLOT_PNG]
(for instance the dic.toml that `rocklab synth speckle data_synthetic/dic/strain/synth.toml
--out OUT` writes: a speckle stretched 0.5 % along x). Prints, frame by frame, the mean strains
over the valid points; with PLOT_PNG, draws the last frame's exx over the grid (matplotlib)."""
import sys

import numpy as np

import rocklab

r = rocklab.dic.track(sys.argv[1])
f = r["fields"]
valid = f["valid"].astype(bool)
print(f"valid fraction {r['results']['valid_fraction']:.3f}")
print("frame  time_us   exx_mean   eyy_mean   exy_mean")
for k, t in enumerate(r["times"]):
    ok = valid[k]
    print(f"{k:5d}  {t * 1e6:7.2f}  {f['exx'][k][ok].mean():9.6f}  {f['eyy'][k][ok].mean():9.6f}"
          f"  {f['exy'][k][ok].mean():9.6f}")

if len(sys.argv) > 2:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    exx = np.where(valid[-1], f["exx"][-1], np.nan)
    fig, ax = plt.subplots(figsize=(5, 4), layout="constrained")
    image = ax.pcolormesh(f["x"], f["y"], exx * 100, shading="nearest")
    ax.set(xlabel="x (px)", ylabel="y (px)", title=f"exx, frame {len(r['times']) - 1}", aspect="equal")
    ax.invert_yaxis()
    fig.colorbar(image, label="exx (%)")
    fig.savefig(sys.argv[2], dpi=120)
    print("plot in", sys.argv[2])
