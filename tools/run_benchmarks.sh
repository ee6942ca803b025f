#!/usr/bin/env bash
# Runs every benchmark executable of the workspace (devel/lib/<pkg>/bench_*) and prints its figures.
# Benchmarks are not tests: they never fail on a slow machine. Called by `make bench`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
shopt -s nullglob
benches=("$root"/devel/lib/*/bench_*)
if [ ${#benches[@]} -eq 0 ]; then
  echo "bench: no benchmark executables found under $root/devel/lib (run make build first)"
  exit 1
fi
for b in "${benches[@]}"; do
  [ -x "$b" ] || continue
  echo "=== $(basename "$(dirname "$b")")/$(basename "$b") ==="
  # One core, as the figures in docs/benchmarks.md are quoted.
  taskset -c 0 "$b" "$@" || echo "bench: $(basename "$b") exited with $?"
  echo
done
