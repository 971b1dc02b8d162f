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
echo "== DEM, heterogeneous rock: Weibull grains and cement, their map and 6 seeds of the disc (data_synthetic/dem/bdt_grains)"
"$rocklab" --force dem grains "$here/data_synthetic/dem/bdt_grains/scene.toml" --out "$out/dem-grains"
"$rocklab" --force dem study "$here/data_synthetic/dem/bdt_grains/scene.toml" -n 6 --out "$out/dem-grain-study"
echo
echo "== calibration: two keys of a grain disc to readings it gave at known values (data_synthetic/calibrate/bdt)"
"$rocklab" --force calibrate "$here/data_synthetic/calibrate/bdt/calibrate.toml" --out "$out/calibration"

if [ -d "$shared" ]; then
  echo
  echo "== real record: LANL Ti-6Al-4V bars, annealed copper, from its self-describing .raw file"
  "$rocklab" --force shpb reduce "$shared/lanl_hoppybar_cu/20061201_1148HE_CuOFE_273K.raw" --out "$out/lanl-copper"
else
  echo
  echo "(../shared/data is absent: the real-record part of the demo is skipped)"
fi

cat <<MSG

Pictures: $out/reduced-cylinder/{signals,stress_strain_rate,stress_strain,forces}.png,
          $out/static-uct/stress_strain.png, $out/dic/eyy_frame_0005.png,
          $out/disc-dic/eyy_frame_000{6,7,9}.png (before, at and after the crack onset),
          $out/dem-bdt-random/damage.png (the split disc; particles.pvd for ParaView),
          $out/dem-grains/grains.png (the grain map), $out/dem-grain-study/cracks/*.png and weibull.png,
          $out/calibration/{objective,targets}.png (best.toml: the calibrated scene)
Not yet in rocklab (their issues are open): the virtual SHPB, the calibration's surrogate stage
and MPI, and the joined pipeline (rocklab experiment).
MSG
