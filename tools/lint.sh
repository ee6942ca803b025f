#!/usr/bin/env bash
# Static gates of the test command: catkin_lint on every package, clang-format on every C++ file.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
echo "lint: catkin_lint"
# -W2: all warnings; --strict turns warnings into errors. rosdep is not packaged on Debian 12,
# so system dependency keys cannot be resolved here (--resolve-env off is catkin_lint's default);
# the CTest test rosdep_keys (tools/check_rosdep_keys.py) checks them against tools/rosdep_keys.txt.
catkin_lint --strict -W2 --ignore missing_rosdep_key "$root"
echo "lint: clang-format"
# Files deleted in the work tree but still in the index are skipped.
mapfile -t files < <({ git ls-files --cached --others --exclude-standard '*.cpp' '*.h' 2>/dev/null ||
  find . -name '*.cpp' -o -name '*.h'; } | while read -r f; do [ -f "$f" ] && echo "$f"; done)
if [ ${#files[@]} -gt 0 ]; then
  clang-format --dry-run --Werror "${files[@]}"
fi
echo "lint: ok (${#files[@]} C++ files)"
