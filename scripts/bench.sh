#!/usr/bin/env bash
# Runs every benchmark program of a build folder (repetitions, medians reported) and keeps the
# tables in docs/bench/<program>.txt. Usage: scripts/bench.sh BUILD_DIR [benchmark flags...]
set -euo pipefail
build=$1
shift
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mkdir -p "$here/docs/bench"
for exe in "$build"/bench/*_bench; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  [ "$name" = calibrate_bench ] && continue  # a plain program, run below
  echo "== $name"
  # Repetitions interleaved at random across the cases, so that the machine's slow spells
  # spread over all of them instead of landing on one.
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
         --benchmark_enable_random_interleaving=true --benchmark_min_time=0.2 "$@" | tee "$here/docs/bench/$name.txt"
done
# The DIC trade table (a plain program: one pass, about 6 minutes).
if [ -x "$build/bench/dic_resolution" ]; then
  echo "== dic_resolution"
  "$build/bench/dic_resolution" | tee "$here/docs/bench/dic_resolution.txt"
fi
if [ -x "$build/bench/dic_trade" ]; then
  echo "== dic_trade"
  "$build/bench/dic_trade" | tee "$here/docs/bench/dic_trade.txt"
fi
# The DEM trade table (a plain program: 3 seeds a setting, about 10 minutes).
if [ -x "$build/bench/dem_trade" ]; then
  echo "== dem_trade"
  "$build/bench/dem_trade" | tee "$here/docs/bench/dem_trade.txt"
fi
# The whole DEM scene (a plain program: set-up and stepping, 5k and 50k spheres, about 4 minutes).
if [ -x "$build/bench/dem_scene" ]; then
  echo "== dem_scene"
  "$build/bench/dem_scene" | tee "$here/docs/bench/dem_scene.txt"
fi
# The random packing alone (5k and 50k spheres, about 2 minutes; `packing 500k` by hand).
if [ -x "$build/bench/packing" ]; then
  echo "== packing"
  "$build/bench/packing" | tee "$here/docs/bench/packing.txt"
fi
# A calibration with and without its packings reused (about a minute).
if [ -x "$build/bench/calibrate_reuse" ]; then
  echo "== calibrate_reuse"
  "$build/bench/calibrate_reuse" | tee "$here/docs/bench/calibrate_reuse.txt"
fi
# The calibration benchmark (a plain program: three strategies, about 10 minutes).
if [ -x "$build/bench/calibrate_bench" ]; then
  echo "== calibrate_bench"
  "$build/bench/calibrate_bench" | tee "$here/docs/bench/calibrate_bench.txt"
fi
# The Python package against the CLI (about a minute), when the package is built.
if [ -d "$build/python/rocklab" ]; then
  echo "== python_overhead"
  PYTHONPATH="$build/python" /usr/bin/python3 "$here/bench/python_overhead.py" "$build"
fi
