#!/usr/bin/env bash
# Issue 18: one regression check for each numbered case of bad input, lost input and shared
# folders, through the rocklab executable as a user runs it. Usage: reliability.sh ROCKLAB SRC WORK
# Each check names its case; the script stops at the first that fails and prints what was seen.
set -uo pipefail
R=$1
SRC=$2
W=$3
rm -rf "$W"
mkdir -p "$W"
cd "$W" || exit 1
failures=0

# expect CODE REGEX -- ARGS...: the exit code and a line of stdout+stderr matching REGEX.
expect() {
  local code=$1 regex=$2
  shift 3
  local out
  out=$("$R" "$@" 2>&1)
  local got=$?
  if [ "$got" != "$code" ] || ! grep -Eq -- "$regex" <<<"$out"; then
    echo "FAILED: rocklab $*"
    echo "  exit $got (expected $code), output (expected /$regex/):"
    sed 's/^/    /' <<<"$out"
    failures=$((failures + 1))
  fi
}
exists() {
  for f in "$@"; do
    if [ ! -e "$f" ]; then
      echo "FAILED: $f is gone"
      failures=$((failures + 1))
    fi
  done
}
# scene NAME SED-EXPR: the one-layer disc of data_synthetic/dem/bdt with one edit.
scene() { sed "$2" "$SRC/data_synthetic/dem/bdt/scene.toml" >"$1"; }

"$R" -q synth shpb "$SRC/data_synthetic/shpb/cylinder/synth.toml" --out bar || exit 1
"$R" -q synth static "$SRC/data_synthetic/static/bdt/synth.toml" --out bdt || exit 1
"$R" -q synth speckle "$SRC/data_synthetic/dic/strain/synth.toml" --out speckle || exit 1

echo "case 1: --force never replaces the folder that holds the inputs"
expect 2 "holds the input .*signals.csv" -- --force shpb reduce bar/shpb.toml --out bar
expect 2 "holds the input" -- --force static bdt bdt/static.toml --out bdt
expect 2 "holds the input|is the input" -- --force dic track speckle/dic.toml --out speckle
expect 2 "lies inside the input folder" -- dic track speckle/dic.toml --out speckle/frames/result
mkdir -p demdir && cp "$SRC/data_synthetic/dem/bdt/scene.toml" demdir/
expect 2 "holds the input .*scene.toml" -- --force dem run demdir/scene.toml --out demdir
mkdir -p cal && cp "$SRC"/data_synthetic/calibrate/bdt/*.toml cal/
expect 2 "holds the input" -- --force calibrate cal/calibrate.toml --out cal
exists demdir/scene.toml bar/shpb.toml bar/signals.csv bdt/static.toml bdt/data.csv speckle/dic.toml cal/calibrate.toml cal/scene.toml
expect 0 "results in bar/reduced" -- shpb reduce bar/shpb.toml --out bar/reduced

echo "case 2: runs that would not finish are refused before they start, naming the key"
scene huge.toml 's/^thickness = .*/thickness = 1_000/'
expect 2 "huge.toml:[0-9]+: the run needs about .* GB, more than" -- -q dem run huge.toml --out o
scene tiny.toml 's/^particle_radius = .*/particle_radius = 1e-6/'
expect 2 "tiny.toml:[0-9]+: the run needs about" -- -q dem run tiny.toml --out o
scene stiff.toml '/^\[contact\]/,/^\[bond\]/s/^normal_stiffness = .*/normal_stiffness = 1e20/'
expect 2 "stiff.toml:[0-9]+: a stress wave would run .* m/s" -- -q dem run stiff.toml --out o
scene safety.toml 's/^\[loading\]/[time]\nsafety_factor = 1e-6\n\n[loading]/'
expect 2 "safety.toml:[0-9]+: the run would take .* steps: .*time.safety_factor = 1e-06.*--allow-long" -- -q dem run safety.toml --out o
scene slow.toml 's/^platen_velocity = .*/platen_velocity = 1e-9/'
expect 2 "slow.toml:[0-9]+: the run would take .* steps: the loading lasts .* days" -- -q dem run slow.toml --out o
expect 2 "more than the .* this machine can give.*history rows" -- -q --allow-long dem run slow.toml --out o
scene light.toml 's/^particle_radius = .*/&\ndensity = 1e-20/'
expect 2 "light.toml:[0-9]+: a stress wave would run" -- -q dem run light.toml --out o
sed 's/^width = 256/width = 2000000000/' "$SRC/data_synthetic/dic/strain/synth.toml" >wide.toml
expect 2 "wide.toml:[0-9]+: camera.width = 2000000000: must be <= 16384" -- synth speckle wide.toml --out o
sed 's/^duration = .*/duration = 1e3/' "$SRC/data_synthetic/shpb/cylinder/synth.toml" >long.toml
expect 2 "long.toml:[0-9]+: recorder.duration = 1000 s .*1e\+10 samples" -- synth shpb long.toml --out o
sed 's/^frames = .*/frames = 10000/; s/^width = 256/width = 16384/; s/^height = 256/height = 16384/' \
  "$SRC/data_synthetic/dic/strain/synth.toml" >many.toml
expect 2 "many.toml:[0-9]+: 10000 frames of 16384 x 16384 px: their true fields need .* GB" -- synth speckle many.toml --out o
sed 's/^budget = .*/budget = 10000000/' "$SRC/data_synthetic/calibrate/bdt/calibrate.toml" >cal/huge_budget.toml
expect 2 "huge_budget.toml:[0-9]+: calibration.budget = 10000000 evaluations .* days in all" -- calibrate cal/huge_budget.toml --out o
mkdir -p big/frames && cp speckle/frames/* big/frames/ && sed 's/^folder = .*/folder = "frames"/' speckle/dic.toml >big/dic.toml
python3 - big/frames <<'EOF'
import sys, os, struct
d = sys.argv[1]
f = os.path.join(d, sorted(os.listdir(d))[1])
b = bytearray(open(f, 'rb').read())
b[16:24] = struct.pack('>II', 60000, 60000)
open(f, 'wb').write(b)
EOF
expect 2 "frame_0001.png: the image header claims 60000 x 60000 px" -- dic track big/dic.toml --out o
[ ! -e o ] || { echo "FAILED: o was written"; failures=$((failures + 1)); }

echo "case 3: a loading too short to be a test is refused, not read as a strength"
scene fast.toml 's/^platen_velocity = .*/platen_velocity = 1e4/'
expect 2 "fast.toml:[0-9]+: loading.platen_velocity = 1e\+04 m/s: .*an impact, not a quasi-static test" -- dem run fast.toml --out o
scene heavy.toml 's/^particle_radius = .*/&\ndensity = 1e20/'
expect 2 "heavy.toml:[0-9]+: a stress wave would run" -- dem run heavy.toml --out o

echo "case 4: input errors, not internal checks"
expect 2 "--out is empty" -- shpb reduce bar/shpb.toml --out ""
sed -e 's/^length = .*/length = 0.001/' "$SRC/data_synthetic/dem/uct/scene.toml" >short.toml
expect 2 "short.toml:[0-9]+: the random packing cannot place .* spheres" -- dem run short.toml --out o
mkdir -p broken && echo '{"config": "x", "config_te' >broken/resume.json
expect 2 "broken/resume.json: resume.json is damaged" -- calibrate --resume broken

echo "case 5, 6: calibration folders locked; the journal's torn and bad lines"
"$R" -q calibrate cal/calibrate.toml --out calrun || { echo "FAILED: the example calibration"; exit 1; }
records=$(wc -l <calrun/journal.jsonl)
flock .calrun.lock sleep 4 &
sleep 0.5
expect 2 "the folder is being written by" -- calibrate --resume calrun
wait
printf '{"index": 99, "stage": "des' >>calrun/journal.jsonl
expect 0 "journal.jsonl:$((records + 1)): a record torn by a kill was dropped" -- calibrate --resume calrun
python3 -c "import json,sys; [json.loads(l) for l in open('calrun/journal.jsonl')]" || {
  echo "FAILED: the journal holds an unreadable line after the resume"; failures=$((failures + 1)); }
grep -q "\"reused_from_journal\": $records" calrun/summary.json || { echo "FAILED: not every record reused"; failures=$((failures + 1)); }
{ echo 'garbage'; cat calrun/journal.jsonl; } >j && mv j calrun/journal.jsonl
expect 0 "journal.jsonl:1: not a journal record, skipped" -- calibrate --resume calrun
grep -q "\"reused_from_journal\": $records" calrun/summary.json || { echo "FAILED: a garbage first line lost records"; failures=$((failures + 1)); }

echo "case 7: keys that contradict each other or the data"
python3 - speckle/frames mask.png <<'EOF'
import sys, zlib, struct
w = h = 64
raw = b''.join(b'\x00' + b'\xff' * w for _ in range(h))
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[2], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) +
                              chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
EOF
sed -e "s|^folder = .*|folder = \"$W/speckle/frames\"|" -e '/^\[roi\]/,/^\[/{s/^shape = .*/shape = "mask"\nmask = "mask.png"/}' speckle/dic.toml >masked.toml
expect 2 "masked.toml:[0-9]+: the mask .* is 64 x 64 px, the frames 256 x 256 px" -- dic track masked.toml --out o
sed 's/^gauge_half_length = .*/gauge_half_length = 5/' bdt/static.toml >bdt/long_gauge.toml
expect 2 "long_gauge.toml:[0-9]+: gauge_half_length = 5 m on a disc" -- static bdt bdt/long_gauge.toml --out o
{ sed "s|^folder = .*|folder = \"$W/speckle/frames\"|" speckle/dic.toml
  printf '\n[[gauge]]\nname = "far"\nkind = "line"\npoints = [[10, 10], [5000, 10]]\n'; } >gauged.toml
expect 2 "gauged.toml:[0-9]+: gauge 'far' has the point \[5000.0, 10.0\] px outside" -- dic track gauged.toml --out o

echo "case 8: a second run to a folder being written is refused, the first keeps its results"
flock .busy.lock sleep 3 &
sleep 0.5
expect 2 "busy: the folder is being written by" -- dem run "$SRC/data_synthetic/dem/bdt/scene.toml" --out busy
wait
ls -a | grep -q "^\.busy\.partial" && { echo "FAILED: a staging folder was left"; failures=$((failures + 1)); }

echo "case 9: messages that point at the cause"
mkdir -p folder.toml
expect 2 "folder.toml: the config file is a folder" -- shpb reduce folder.toml --out o
: >empty.raw
expect 2 "empty.raw: the .raw file is empty" -- shpb reduce empty.raw --out o
sed -e "s|^folder = .*|folder = \"$W/speckle/frames\"|" -e 's/^step = .*/step = 100000/' speckle/dic.toml >step.toml
grep -q "^step" step.toml || sed -i 's/^\[correlation\]/&\nstep = 100000/' step.toml
expect 2 "step.toml:[0-9]+: correlation.step = 100000 px puts no grid point inside the ROI" -- dic track step.toml --out o
"$R" -q synth static "$SRC/data_synthetic/static/uct/synth.toml" --out uct || exit 1
awk -F, 'NR == 1 || NR < 30' uct/data.csv >uct/short.csv
sed 's/^file = .*/file = "short.csv"/' uct/static.toml >uct/short.toml
expect 2 "^rocklab: error: uct/short.toml: only 2 samples .* for the tangent modulus" -- static uct uct/short.toml --out o
sed -e '1s/.*/force (N),horizontal_strain/' bdt/data.csv >bdt/headed.csv
sed 's/^file = .*/file = "headed.csv"/' bdt/static.toml >bdt/headed.toml
expect 0 "tensile strength" -- static bdt bdt/headed.toml --out headed
line=$(grep -n "^stiffness_ratio" cal/scene.toml | cut -d: -f1)
sed -i 's/^stiffness_ratio = .*/stiffness_ratio = 1e9/' cal/scene.toml
expect 2 "cal/scene.toml:$line: contact.stiffness_ratio = 1000000000" -- calibrate cal/calibrate.toml --out o
cp "$SRC/data_synthetic/calibrate/bdt/scene.toml" cal/scene.toml
sed -i 's/^min = 4e6/min = -4e6/; s/^max = 25e6/max = -1e6/; s/^scaling = "log"/scaling = "linear"/' cal/calibrate.toml
expect 2 "cal/scene.toml.*the calibration set weibull.tensile_strength.scale = -2.5e\+06" -- calibrate cal/calibrate.toml --out o

echo "reliability: $failures check(s) failed"
[ "$failures" -eq 0 ]
