#!/usr/bin/env bash
# tools/process_bags.sh on a folder of bags: two 30 s simulated missions processed in parallel
# give the bytes of one-by-one runs, a truncated third is named as failed without stopping the
# others (exit 1), and --chain continues each session's map from the previous one.
set -euo pipefail
work="${1:?usage: test_process_bags.sh <work-dir>}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "$work" && mkdir -p "$work/bags" "$work/chain_bags"
fail() { echo "FAILED: $*" >&2; exit 1; }
scenario="$root/asv_simulation/config/scenarios/windy_waves.yaml"
for seed in 1 2; do
  rosrun asv_simulation simulate_mission --scenario "$scenario" --duration 30 --seed "$seed" \
    --output "$work/bags/s$seed.bag" > /dev/null
  cp "$work/bags/s$seed.bag" "$work/chain_bags/"
done
head -c 1000000 "$work/bags/s1.bag" > "$work/bags/broken.bag"

status=0
"$root/tools/process_bags.sh" --jobs 2 "$work/bags" "$work/out" 2> "$work/parallel.err" ||
  status=$?
[ "$status" -eq 1 ] || fail "exit status $status with a broken bag, expected 1"
grep -q "1 of 3 bags failed: .*broken.bag" "$work/parallel.err" ||
  fail "the broken bag is not named: $(cat "$work/parallel.err")"
for seed in 1 2; do
  grep -q "^complete: true" "$work/out/s$seed/manifest.yaml" || fail "s$seed incomplete"
  mkdir -p "$work/alone"
  rosrun asv_headless process_bag --quiet --input "$work/bags/s$seed.bag" \
    --output "$work/alone/s$seed" > /dev/null 2>&1 || fail "s$seed alone"
  for f in trajectories/mbcf.csv trajectories/ic.csv map.pcd metrics.csv; do
    cmp -s "$work/out/s$seed/$f" "$work/alone/s$seed/$f" ||
      fail "s$seed/$f differs between the parallel and the one-by-one run"
  done
done
echo "parallel: 2 bags as one by one, broken.bag named"

"$root/tools/process_bags.sh" --chain "$work/chain_bags" "$work/chain" > /dev/null ||
  fail "--chain"
grep -q "continued from \`$work/chain/s1/map.pcd\`" "$work/chain/s2/summary.md" ||
  fail "s2 did not continue s1's map: $(grep -m1 points "$work/chain/s2/summary.md")"
grep -q "new map" "$work/chain/s1/summary.md" || fail "s1 did not start a new map"
echo "chain: s2 continued s1's map"
"$root/tools/process_bags.sh" --help | grep -q "process_bags.sh" || fail "--help"
echo "test_process_bags: ok"
