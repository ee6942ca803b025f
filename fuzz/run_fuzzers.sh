#!/usr/bin/env bash
# Builds the libFuzzer targets into $FUZZ_BUILD_DIR (default: build/fuzz in the workspace) and runs
# each for N seconds (default 60).
#   fuzz/run_fuzzers.sh [seconds] [target...]
# The seeds in fuzz/corpus/<target>/ are copied to a scratch corpus under the build folder, so the
# repository's seed folders stay small. Crash inputs land in <build>/artifacts/<target>/.
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${FUZZ_BUILD_DIR:-$here/../build/fuzz}"
mkdir -p "$build"
build="$(cd "$build" && pwd)"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_map_io fuzz_config fuzz_laser_assembler)

CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"$(nproc)"

status=0
for t in "${targets[@]}"; do
  work="$build/corpus/$t"
  art="$build/artifacts/$t"
  mkdir -p "$work" "$art"
  cp -n "$here/corpus/$t/"* "$work/" 2>/dev/null || true
  echo "=== $t for ${seconds}s ==="
  if ! "$build/$t" -max_total_time="$seconds" -max_len=16384 -rss_limit_mb=2048 -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$art/" "$work" 2>&1 | tee "$build/$t.log" |
      grep -E '^(#[0-9]+ +DONE|Done|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)'; then
    :
  fi
  if grep -qE '==[0-9]+==ERROR|deadly signal|uncaught exception|runtime error' "$build/$t.log"; then
    echo "!!! $t found a problem: see $build/$t.log and $art/"
    status=1
  fi
done
exit $status
