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

# The pole experiment (paper Section 3.2, Fig. 6): thrusters off, rocking in the waves, the
# reflective pole 9-12 m ahead; assemblies with each filter's poses, the 2D baseline (MBCF without
# roll and pitch) and the truth.
pole="$results/pole_experiment"
mkdir -p "$pole"
echo "demo: pole experiment"
rosrun asv_simulation simulate_mission --scenario "$(dirname "$scenario")/pole_drift.yaml" \
  --duration 100 --seed 3 --output "$pole/mission.bag"
rosrun asv_headless process_bag --input "$pole/mission.bag" --output "$pole" --quiet > /dev/null
est="$pole/output.bag"
rosrun asv_laser_assembler pole_experiment --bag "$pole/mission.bag" \
  --config "$(rospack find asv_laser_assembler)/config/assembler.yaml" --min-intensity 7746 \
  --source "baseline_2d=odom:/mbcf/odometry@$est:flat" --source "ic=odom:/ic/odometry@$est" \
  --source "mb3d=odom:/mb3d/odometry@$est" --source "mbcf=odom:/mbcf/odometry@$est" \
  --source ground_truth=odom:/ground_truth/odometry --out-dir "$pole" --plot > "$pole/pole_log.txt"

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
  echo
  echo "## Pole experiment (pole_drift.yaml, 100 s, thrusters off)"
  echo
  echo "Per-sweep line fit of the reflective pole (\`pole_experiment/pole_summary.csv\`,"
  echo "\`pole_experiment/pole_boxplots.png\`): median line RMS [m] and inclination [deg]."
  echo
  echo "| source | median RMS [m] | median inclination [deg] |"
  echo "|---|---|---|"
  awk -F, '$2 == "rms_m" { rms[$1] = $6 } $2 == "inclination_deg" { inc[$1] = $6; order[++n] = $1 }
    END { for (i = 1; i <= n; ++i) printf "| %s | %s | %s |\n", order[i], rms[order[i]], inc[order[i]] }' \
    "$pole/pole_summary.csv"
} > "$tmp"
mv "$tmp" "$summary"
echo "demo: results in $results (summary: $summary)"
