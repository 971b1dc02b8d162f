#!/usr/bin/env bash
# The demonstration behind `./run demo`. Usage: scripts/demo.sh PATH/TO/rocklab
set -euo pipefail
rocklab=$1
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${ROCKLAB_DEMO_OUT:-$here/out/demo}
shared=$here/../shared/data
mkdir -p "$out"
echo "rocklab demo: results in $out"
"$rocklab" --version

exp=$here/data_synthetic/experiment
echo
echo "== 1. a dynamic Brazilian disc test, bars and camera on one clock (data_synthetic/experiment/disc)"
"$rocklab" --force experiment "$exp/disc/virtual/experiment.toml" --out "$out/experiment-disc"
echo
echo "== and a dynamic compression test of a cylinder (data_synthetic/experiment/cylinder)"
"$rocklab" --force experiment "$exp/cylinder/virtual/experiment.toml" --out "$out/experiment-cylinder"

echo
echo "== 2. a heterogeneous Brazilian disc in the DEM: Weibull grains and cement (data_synthetic/dem/bdt_grains)"
"$rocklab" --force dem run "$here/data_synthetic/dem/bdt_grains/scene.toml" --out "$out/dem-grains-run"

echo
echo "== 3. calibration of three keys of a grain disc to the disc experiment's peak and crack-damage stress"
cal=$out/calibration-to-experiment
mkdir -p "$cal"
cat > "$cal/calibrate.toml" <<TOML
# Written by scripts/demo.sh: the DEM grain disc of data_synthetic/calibrate/bdt tuned to what
# rocklab experiment read from the virtual disc test (uncertainty: 5 % of each).
[calibration]
realisations = 2
seed = 7
budget = 30

[[parameter]]
key = "weibull.tensile_strength.scale"
min = 10e6
max = 80e6
scaling = "log"

[[parameter]]
key = "grains.cement_factor"
min = 0.2
max = 1.0

[[parameter]]
key = "weibull.tensile_strength.shape"
min = 2
max = 40
scaling = "log"

[[target]]
name = "peak"
scene = "$here/data_synthetic/calibrate/bdt/scene.toml"
field = "peak_stress_Pa"
summary = "$out/experiment-disc/summary.json"
uncertainty = 1.0e6

[[target]]
name = "crack damage"
scene = "$here/data_synthetic/calibrate/bdt/scene.toml"
field = "crack_damage_stress_Pa"
summary = "$out/experiment-disc/summary.json"
uncertainty = 0.9e6
TOML
"$rocklab" --force calibrate "$cal/calibrate.toml" --out "$cal/result"

for case in cylinder disc; do
  echo
  echo "== virtual SHPB test, $case (data_synthetic/shpb/$case/synth.toml)"
  "$rocklab" --force synth shpb "$here/data_synthetic/shpb/$case/synth.toml" --out "$out/virtual-$case"
  "$rocklab" --force shpb reduce "$out/virtual-$case/shpb.toml" --out "$out/reduced-$case"
done

for kind in uct bdt; do
  echo
  echo "== static $kind (data_synthetic/static/$kind/synth.toml)"
  "$rocklab" --force synth static "$here/data_synthetic/static/$kind/synth.toml" --out "$out/static-$kind-record"
  "$rocklab" --force static "$kind" "$out/static-$kind-record/static.toml" --out "$out/static-$kind"
done

echo
echo "== DIC: synthetic 12-bit speckle sequence, exx 0.5 %, eyy -0.15 % (data_synthetic/dic/strain)"
"$rocklab" --force synth speckle "$here/data_synthetic/dic/strain/synth.toml" --out "$out/speckle"
"$rocklab" --force dic track "$out/speckle/dic.toml" --out "$out/dic"
echo
echo "== DIC: a Brazilian disc that splits along its loaded diameter at frame 7 (data_synthetic/dic/disc)"
"$rocklab" --force synth speckle "$here/data_synthetic/dic/disc/synth.toml" --out "$out/disc-frames"
"$rocklab" --force dic track "$out/disc-frames/dic.toml" --out "$out/disc-dic"

echo
echo "== DEM: a one-layer Brazilian disc of bonded spheres to its post-peak drop (data_synthetic/dem/bdt)"
"$rocklab" --force dem run "$here/data_synthetic/dem/bdt/scene.toml" --out "$out/dem-bdt"
echo
echo "== DEM: a random disc between curved jaws, a compression cylinder (data_synthetic/dem/bdt_random, uct)"
"$rocklab" --force dem run "$here/data_synthetic/dem/bdt_random/scene.toml" --out "$out/dem-bdt-random"
"$rocklab" --force dem run "$here/data_synthetic/dem/uct/scene.toml" --out "$out/dem-uct"
echo
echo "== DEM between virtual Hopkinson bars: the cylinder at 2 m/s, its gauges reduced by rocklab shpb (data_synthetic/dem/shpb_uct)"
"$rocklab" --force dem run "$here/data_synthetic/dem/shpb_uct/scene.toml" --out "$out/dem-shpb"
"$rocklab" --force shpb reduce "$out/dem-shpb/shpb.toml" --out "$out/dem-shpb-reduced"
echo
echo "== DEM, heterogeneous rock: Weibull grains and cement, their map and 6 seeds of the disc (data_synthetic/dem/bdt_grains)"
"$rocklab" --force dem grains "$here/data_synthetic/dem/bdt_grains/scene.toml" --out "$out/dem-grains"
"$rocklab" --force dem study "$here/data_synthetic/dem/bdt_grains/scene.toml" -n 6 --out "$out/dem-grain-study"
echo
echo "== more: the calibration of two keys of a grain disc to readings it gave at known values (data_synthetic/calibrate/bdt)"
"$rocklab" --force calibrate "$here/data_synthetic/calibrate/bdt/calibrate.toml" --out "$out/calibration"

if [ -d "$shared" ]; then
  echo
  echo "== real record: LANL Ti-6Al-4V bars, annealed copper, from its self-describing .raw file"
  "$rocklab" --force shpb reduce "$shared/lanl_hoppybar_cu/20061201_1148HE_CuOFE_273K.raw" --out "$out/lanl-copper"
else
  echo
  echo "(../shared/data is absent: the real-record part of the demo is skipped)"
fi

python3 - "$exp" "$out" <<'PY'
import json, sys
exp, out = sys.argv[1], sys.argv[2]
def results(path):
    with open(path) as f:
        return json.load(f)["results"]
print("\nWhat came out against the truth")
print(f"{'':48} {'rocklab':>10} {'truth':>10}")
def row(label, got, want, extra=""):
    print(f"{label:48} {got:10.2f} {want:10.2f}{extra}")
for case in ("disc", "cylinder"):
    t = results(f"{exp}/{case}/virtual/summary.json")
    r = results(f"{out}/experiment-{case}/summary.json")
    row(f"{case} experiment: peak stress (MPa)", r["peak_stress_Pa"] / 1e6, t["peak_stress_Pa"] / 1e6)
    row(f"{case} experiment: crack-damage stress (MPa)", r["crack_damage_stress_Pa"] / 1e6, t["crack_damage_stress_Pa"] / 1e6)
    row(f"{case} experiment: crack time (us)", r["crack_time_s"] * 1e6, t["crack_time_s"] * 1e6,
        f"   (frames {r['frame_interval_s'] * 1e6:.2f} us apart)")
c = results(f"{out}/calibration-to-experiment/result/summary.json")
for target in c["targets"]:
    row(f"calibrated DEM: {target['name']} (MPa)", target["achieved"] / 1e6, target["measured"] / 1e6, "   (the experiment's)")
print(f"calibration: {c['evaluations']} evaluations, {c['dem_runs']} DEM runs, {c['wall_time_s']:.1f} s, {c['stopped_by']}")
for key, value in c["best_parameters"].items():
    print(f"  {key} = {value:.4g}")
PY
cat <<MSG

Pictures: $out/experiment-{disc,cylinder}/report.png (stress and strain rate with the crack, stress
          against DIC strain, the strain field before and after the crack),
          $out/dem-grains-run/damage.png, $out/calibration-to-experiment/result/{objective,targets}.png,
          $out/reduced-cylinder/{signals,stress_strain_rate,stress_strain,forces}.png,
          $out/static-uct/stress_strain.png, $out/dic/eyy_frame_0005.png,
          $out/disc-dic/eyy_frame_000{6,7,9}.png (before, at and after the crack onset),
          $out/dem-bdt-random/damage.png (the split disc; particles.pvd for ParaView),
          $out/dem-grains/grains.png (the grain map), $out/dem-grain-study/cracks/*.png and weibull.png,
          $out/calibration/{objective,targets}.png (best.toml: the calibrated scene)
          $out/dem-shpb-reduced/stress_strain_rate.png (the DEM cylinder's test reduced from its bars)
MSG
