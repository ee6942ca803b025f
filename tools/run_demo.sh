#!/usr/bin/env bash
# The main job on the default mission, as `make demo` runs it (inside the devel environment):
# the simulator writes an October and an April session of the default (windy) mission; each is
# processed headless (three estimators, laser assembly, map maintenance; April continues
# October's map) and evaluated against the simulated truth; figures and a summary go to results/.
set -euo pipefail
results="${1:?usage: run_demo.sh <results-dir>}"
mkdir -p "$results"
results="$(cd "$results" && pwd)"
scenario="$(rospack find asv_simulation)/config/scenarios/windy_waves.yaml"
declare -A epoch=([october]=2013-10-10T10:00:00Z [april]=2014-04-16T10:00:00Z)
declare -A seed=([october]=1 [april]=2)
previous_map=()
for session in october april; do
  out="$results/$session"
  mkdir -p "$out/figures"
  echo "demo: simulating the $session session (seed ${seed[$session]})"
  rosrun asv_simulation simulate_mission --scenario "$scenario" --session "$session" \
    --start-epoch "${epoch[$session]}" --seed "${seed[$session]}" --output "$out/mission.bag"
  rosrun asv_simulation plot_mission.py "$out/mission.bag" "$out/figures/mission_truth_and_gps.png"
  echo "demo: processing the $session session"
  rosrun asv_headless process_bag --input "$out/mission.bag" --output "$out" "${previous_map[@]}" \
    > /dev/null
  rosrun asv_evaluation plot_evaluation.py "$out"
  rosrun asv_headless plot_map.py "$out/map.pcd" "$out/figures/map_top_view.png" \
    --trajectory "$out/trajectories/mbcf.tum"
  previous_map=(--previous-map "$out/map.pcd")
done

summary="$results/summary.md"
tmp="$(mktemp "$results/.summary.XXXXXX")"
{
  echo "# ASV demo results"
  echo
  echo "Produced by \`make demo\`: the default mission (\`windy_waves.yaml\`) simulated for an"
  echo "October and an April session, each processed by \`process_bag\` (IC, MB3D, MBCF, laser"
  echo "assembly with MBCF poses, ICP map maintenance; April continues October's map)."
  for session in october april; do
    echo
    sed 's/^## /### /; s/^# Session/## Session/' "$results/$session/summary.md"
    echo
    echo "Figures: \`$session/figures/\` (top_view.png, metrics_boxplot.png, map_top_view.png,"
    echo "mission_truth_and_gps.png); trajectories: \`$session/trajectories/\`."
  done
} > "$tmp"
mv "$tmp" "$summary"
echo "demo: results in $results (summary: $summary)"
