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
  # The scaling series writes a CSV and a plot: run below with its own arguments.
  [ "$(basename "$b")" = bench_asv_map_maintenance_scaling ] && continue
  echo "=== $(basename "$(dirname "$b")")/$(basename "$b") ==="
  # One core, as the figures in docs/benchmarks.md are quoted.
  taskset -c 0 "$b" "$@" || echo "bench: $(basename "$b") exited with $?"
  echo
done
# Map scaling series 10k -> 10M points (registration, dynamic update, peak memory per size in a
# fresh process): table on stdout, CSV and PNG under build/bench/.
scaling="$root/devel/lib/asv_map_maintenance/bench_asv_map_maintenance_scaling"
if [ -x "$scaling" ]; then
  echo "=== asv_map_maintenance/bench_asv_map_maintenance_scaling ==="
  mkdir -p "$root/build/bench"
  taskset -c 0 "$scaling" --csv "$root/build/bench/map_scaling.csv" ||
    echo "bench: scaling exited with $?"
  /usr/bin/python3 "$root/asv_map_maintenance/scripts/plot_scaling.py" \
    "$root/build/bench/map_scaling.csv" "$root/build/bench/map_scaling.png" ||
    echo "bench: plot_scaling failed"
fi
