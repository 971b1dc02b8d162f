#!/usr/bin/env python3
"""Reduce a bar record from Python, read the histories as numpy arrays and plot them.

Usage: PYTHONPATH=build/release/python examples/shpb_reduce.py SHPB_TOML [PLOT_PNG]
(for instance the shpb.toml that `rocklab synth shpb data_synthetic/shpb/cylinder/synth.toml
--out OUT` writes). Prints the readings and the stress-strain curve's points at 10 % steps of
the peak; with PLOT_PNG, draws the stress-strain curve and the strain rate against time
(matplotlib)."""
import sys

import numpy as np

import rocklab

r = rocklab.shpb.reduce(sys.argv[1])
res = r["results"]
print(f"peak {res['peak_stress_Pa'] / 1e6:.2f} MPa at strain {res['strain_at_peak']:.4g}, "
      f"strain rate {res['strain_rate_mean_loading_per_s']:.1f} /s")
h = r["history"]
top = int(np.argmax(h["stress"]))
for fraction in np.arange(0.1, 1.01, 0.1):
    k = int(np.argmax(h["stress"][: top + 1] >= fraction * h["stress"][top]))
    print(f"{fraction:4.0%} of the peak: strain {h['strain'][k]:.5f}, "
          f"rate {h['strain_rate'][k]:.1f} /s")
for warning in res.get("warnings", []):
    print("warning:", warning)

if len(sys.argv) > 2:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    left.plot(h["strain"] * 100, h["stress"] / 1e6)
    left.plot(res["strain_at_peak"] * 100, res["peak_stress_Pa"] / 1e6, "o", label="peak")
    left.set(xlabel="strain (%)", ylabel="stress (MPa)", title="stress-strain (2-wave)")
    left.legend()
    right.plot(h["time"] * 1e6, h["strain_rate"])
    right.set(xlabel="time (us)", ylabel="strain rate (1/s)", title="strain rate")
    fig.savefig(sys.argv[2], dpi=120)
    print("plot in", sys.argv[2])
