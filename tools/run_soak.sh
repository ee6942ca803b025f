#!/usr/bin/env bash
# Soak run (issue 9): hours of the default mission at full sensor rates through the headless
# pipeline (three estimators, laser assembly, map maintenance, evaluation), with the processor's
# resident memory sampled every second. Run inside the devel environment (`make soak`).
#   run_soak.sh <output-dir> [hours]
# Writes <output-dir>/soak_memory.csv (wall time [s], VmRSS [MiB]) and soak_summary.md.
set -euo pipefail
out="${1:?usage: run_soak.sh <output-dir> [hours]}"
hours="${2:-2}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
base="$(rospack find asv_simulation)/config/scenarios/windy_waves.yaml"
scenario="$out/soak_scenario.yaml"
# The default mission, its segments repeated until the duration is covered (a segment name may
# appear once, hence the suffixes); everything else exactly as windy_waves.yaml.
/usr/bin/python3 - "$base" "$scenario" "$hours" <<'PY'
import math, sys, yaml
base, target, hours = sys.argv[1], sys.argv[2], float(sys.argv[3])
s = yaml.safe_load(open(base))
duration = 3600.0 * hours
laps = int(math.ceil(duration / float(s["scenario"]["duration"]))) + 1
s["scenario"]["duration"] = duration
s["mission"] = {f"{name}_{lap}": seg for lap in range(laps) for name, seg in s["mission"].items()}
with open(target + ".tmp", "w") as f:
    yaml.safe_dump(s, f, sort_keys=False)
import os; os.replace(target + ".tmp", target)
PY
echo "soak: simulating ${hours} h"
start=$(date +%s)
rosrun asv_simulation simulate_mission --scenario "$scenario" --seed 11 --output "$out/mission.bag"
echo "soak: simulated in $(( $(date +%s) - start )) s; $(du -h "$out/mission.bag" | cut -f1) of bag"
echo "soak: processing"
start=$(date +%s)
rosrun asv_headless process_bag --input "$out/mission.bag" --output "$out" --quiet > "$out/process_bag.log" 2>&1 &
pid=$!
# rosrun finds the binary with helper processes (whose command lines name it too), then execs it:
# follow the process named process_bag (the rosrun pid once exec'd, or a child), waiting for it on
# a slow machine.
child=""
for _ in $(seq 1 300); do
  if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = process_bag ]; then
    child=$pid
  else
    child=$(pgrep -P "$pid" -x process_bag || true)
  fi
  [ -n "$child" ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
if [ -z "$child" ]; then
  echo "soak: process_bag did not start under rosrun (pid $pid)" >&2
  wait "$pid" || true
  exit 1
fi
echo "wall_s,rss_mib" > "$out/soak_memory.csv"
hwm_kib=0
while kill -0 "$child" 2>/dev/null; do
  rss_kib=$(awk '/^VmRSS/ {print $2}' "/proc/$child/status" 2>/dev/null || echo "")
  h=$(awk '/^VmHWM/ {print $2}' "/proc/$child/status" 2>/dev/null || echo "")
  [ -n "$h" ] && hwm_kib=$h
  [ -n "$rss_kib" ] && echo "$(( $(date +%s) - start )),$(( rss_kib / 1024 ))" >> "$out/soak_memory.csv"
  sleep 1
done
if ! wait "$pid"; then
  echo "soak: process_bag failed (see $out/process_bag.log):" >&2
  tail -n 20 "$out/process_bag.log" >&2
  exit 1
fi
wall=$(( $(date +%s) - start ))
# Peak resident memory over the first and the last tenth of the run.
/usr/bin/python3 - "$out" "$hours" "$wall" "$hwm_kib" <<'PY'
import csv, os, sys
out, hours, wall, hwm = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rows = [(int(r["wall_s"]), int(r["rss_mib"])) for r in csv.DictReader(open(out + "/soak_memory.csv"))]
n = max(1, len(rows) // 10)
first, last = max(r for _, r in rows[:n]), max(r for _, r in rows[-n:])
text = (f"# Soak: {hours:g} simulated hours through process_bag\n\n"
        f"- processing wall time: {wall} s ({3600 * hours / max(wall, 1):.1f}x real time)\n"
        f"- peak resident memory, first tenth of the run: {first} MiB\n"
        f"- peak resident memory, last tenth of the run: {last} MiB\n"
        f"- peak resident memory overall (VmHWM): {hwm // 1024} MiB\n"
        f"- samples: {len(rows)} (soak_memory.csv)\n")
open(out + "/soak_summary.md.tmp", "w").write(text)
os.replace(out + "/soak_summary.md.tmp", out + "/soak_summary.md")
print(text)
PY
