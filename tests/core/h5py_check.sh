#!/usr/bin/env bash
# Writes a sample with core's HDF5 writer, then opens it with Debian's h5py.
# Exit 77 (CTest: skipped) when /usr/bin/python3 has no h5py (python3-h5py, from scripts/deps.sh).
set -euo pipefail
writer=$1 script=$2 out=$3
if ! /usr/bin/python3 -c "import h5py" 2>/dev/null; then
  echo "h5py is not installed for /usr/bin/python3: skipped"
  exit 77
fi
rm -f "$out"
"$writer" "$out"
/usr/bin/python3 "$script" "$out"
