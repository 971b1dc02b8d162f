#!/usr/bin/env bash
# Runs the agreed clang-tidy checks (.clang-tidy) on every translation unit of the project and the
# size rule on every tracked source file (at most 600 lines); fails naming each finding.
# Usage: scripts/check_tidy.sh BUILD_DIR [CLANG_TIDY]   (BUILD_DIR holds compile_commands.json)
# The compile commands are GCC's: clang's own diagnostics of them (GCC-only warning options,
# -Werror of the ci preset, captures clang finds unneeded) are not this check's business.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:?usage: scripts/check_tidy.sh BUILD_DIR [CLANG_TIDY]}
tidy=${2:-clang-tidy}
[ -f "$build/compile_commands.json" ] || { echo "check_tidy: no $build/compile_commands.json (configure first)" >&2; exit 2; }

status=0
long=$(git ls-files '*.cpp' '*.hpp' '*.h' | xargs wc -l | awk '$2 != "total" && $1 > 600 {print "  " $2 ": " $1 " lines"}')
if [ -n "$long" ]; then
  echo "source files over 600 lines:" >&2
  echo "$long" >&2
  status=1
fi

mapfile -t units < <(git ls-files '*.cpp' | grep -v '^tests/fuzz/corpus/')
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! printf '%s\n' "${units[@]}" |
  xargs -P "$(nproc 2>/dev/null || echo 2)" -n 4 "$tidy" -p "$build" --quiet \
    --extra-arg=-Wno-error --extra-arg=-Wno-unknown-warning-option \
    --extra-arg=-Wno-unused-lambda-capture >"$log" 2>/dev/null; then
  grep -E 'warning:|error:' "$log" | sort -u >&2 || cat "$log" >&2
  echo "clang-tidy ($("$tidy" --version | grep -o 'version [0-9.]*')) found the above" >&2
  status=1
fi
[ $status -eq 0 ] && echo "${#units[@]} translation units pass clang-tidy; no file over 600 lines"
exit $status
