#!/usr/bin/env bash
# Fails, naming the files, when a C++ file of the project does not follow .clang-format.
# Usage: scripts/check_format.sh [CLANG_FORMAT]   (fix with: clang-format -i FILE...)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
format=${1:-clang-format}
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
else
  mapfile -t files < <(find core shpb dic dem calibrate experiment apps tests bench -name '*.cpp' -o -name '*.hpp' -o -name '*.h')
fi
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  "$format" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "${#bad[@]} of ${#files[@]} files do not follow .clang-format ($("$format" --version)):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "fix with: $format -i ${bad[*]}" >&2
  exit 1
fi
echo "${#files[@]} files follow .clang-format"
