#!/usr/bin/env python3
"""Reduce a bar record from Python and read the histories as numpy arrays.

Usage: PYTHONPATH=build/release/python examples/shpb_reduce.py SHPB_TOML
(for instance the shpb.toml that `rocklab synth shpb data_synthetic/shpb/cylinder/synth.toml
--out OUT` writes). Prints the readings and the stress-strain curve's points at 10 % steps of
the peak."""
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
