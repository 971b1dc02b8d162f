#!/usr/bin/env bash
# The demonstration behind `./run demo`. Usage: scripts/demo.sh PATH/TO/rocklab
set -euo pipefail
rocklab=$1
echo "rocklab demo"
"$rocklab" --version
cat <<'MSG'
What exists today is the foundation: the build, the command line and the core library
(typed TOML configs with errors that name file, line and key; CSV and HDF5 with units;
atomic result folders; progress; plots; seeded random streams). Its tests run with
`./run test`.

The modules that do the science have not landed yet, so there is nothing more to show:
  rocklab shpb / static   Split-Hopkinson bar and static test reduction   (issue 3)
  rocklab dic             digital image correlation of high-speed frames (issue 4)
  rocklab dem             heterogeneous bonded-particle DEM               (issues 5, 6, 9)
  rocklab calibrate       DEM calibration with NLopt and Ceres            (issue 7)
  rocklab experiment      the joined lab pipeline and the full demo       (issue 8)
MSG
