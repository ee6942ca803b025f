#!/usr/bin/env bash
# The main job on the default mission, as `make demo` runs it (inside the devel environment):
# the simulator writes three sessions months apart of the default (windy) mission (October 2013,
# April 2014, October 2014; independent GPS offsets); each is processed headless (three
# estimators, laser assembly, map maintenance; each session continues the previous map),
# evaluated against the simulated truth, and passed to asv_map_anchoring's anchor_session, which
# estimates the GPS offsets and refines the map's anchor; figures and a summary go to results/.
set -euo pipefail
results="${1:?usage: run_demo.sh <results-dir>}"
mkdir -p "$results"
results="$(cd "$results" && pwd)"
scenario="$(rospack find asv_simulation)/config/scenarios/windy_waves.yaml"
sessions=(october april october2014)
declare -A epoch=([october]=2013-10-10T10:00:00Z [april]=2014-04-16T10:00:00Z
  [october2014]=2014-10-09T10:00:00Z)
declare -A seed=([october]=1 [april]=2 [october2014]=3)
declare -A scene=([october]=october [april]=april [october2014]=october)
previous_map=()
previous_anchor=()
scenes_seen=()
for session in "${sessions[@]}"; do
  out="$results/$session"
  mkdir -p "$out/figures"
  echo "demo: simulating the $session session (seed ${seed[$session]})"
  rosrun asv_simulation simulate_mission --scenario "$scenario" --session "${scene[$session]}" \
    --start-epoch "${epoch[$session]}" --seed "${seed[$session]}" --output "$out/mission.bag"
  rosrun asv_simulation plot_mission.py "$out/mission.bag" "$out/figures/mission_truth_and_gps.png"
  echo "demo: processing the $session session"
  rosrun asv_headless process_bag --input "$out/mission.bag" --output "$out" "${previous_map[@]}" \
    > /dev/null
  rosrun asv_evaluation plot_evaluation.py "$out"
  rosrun asv_headless plot_map.py "$out/map.pcd" "$out/figures/map_top_view.png" \
    --trajectory "$out/trajectories/mbcf.tum"
  # The map against the scene truth of every session it has seen (SA, DA, unknown, per object).
  scenes_seen+=("${scene[$session]}")
  rosrun asv_headless score_map --map "$out/map.pcd" --sessions "$(IFS=,; echo "${scenes_seen[*]}")" \
    --registrations "$out/registrations.csv" --truth "$out/trajectories/ground_truth.tum" \
    --yaml "$out/map_score.yaml" > "$out/map_score.md"
  previous_map=(--previous-map "$out/map.pcd")
  # Beyond the paper: the GPS offsets and the map's anchor from this session's registrations.
  echo "demo: anchoring the map with the $session session"
  start=()
  if [ ${#previous_anchor[@]} -eq 0 ]; then start=(--map-started-at "$(cat "$out/map_started_at.txt")"); fi
  rosrun asv_map_anchoring anchor_session --estimator "$out/trajectories/mbcf.tum" \
    --gps "$out/trajectories/gps.tum" --registrations "$out/registrations.csv" \
    --session-id "$session" "${previous_anchor[@]}" "${start[@]}" --map-file map.pcd \
    --anchor-out "$out/map.pcd.anchor.yaml" --states-out "$out/anchoring_states.csv" \
    --trajectory-out "$out/trajectories/anchored.tum" --summary-out "$out/anchoring.md" > /dev/null
  rosrun asv_map_anchoring plot_offsets.py "$out/anchoring_states.csv" \
    --gps "$out/trajectories/gps.tum" --truth "$out/trajectories/ground_truth.tum" \
    --out "$out/figures/gps_offsets.png"
  previous_anchor=(--anchor-in "$out/map.pcd.anchor.yaml")
done

# Beyond the paper: the third session again with the accepted registrations fused online by MB3D
# and MBCF (map.feedback), against the April map and its anchor; "<filter>_own" are the same
# filters without the fixes (the results of the run above, byte for byte).
fed="$results/october2014_map_fed"
mkdir -p "$fed/figures"
sed '0,/^  feedback: false/s//  feedback: true/' "$(rospack find launch_files)/config/headless.yaml" \
  > "$fed/headless.yaml"
grep -q '^  feedback: true' "$fed/headless.yaml"
echo "demo: the October 2014 session with the map fed back into the estimators"
rosrun asv_headless process_bag --config "$fed/headless.yaml" --input "$results/october2014/mission.bag" \
  --output "$fed" --previous-map "$results/april/map.pcd" --quiet > /dev/null
rosrun asv_map_anchoring plot_offsets.py "$fed/online_offsets_mbcf.csv" \
  --gps "$fed/trajectories/gps.tum" --truth "$fed/trajectories/ground_truth.tum" \
  --title "GPS offset: estimated online by MBCF with map fixes vs true" \
  --out "$fed/figures/online_gps_offsets.png"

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
  --prism-topic /ground_truth/prism \
  --source "baseline_2d=odom:/mbcf/odometry@$est:flat" --source "ic=odom:/ic/odometry@$est" \
  --source "mb3d=odom:/mb3d/odometry@$est" --source "mbcf=odom:/mbcf/odometry@$est" \
  --source ground_truth=odom:/ground_truth/odometry --out-dir "$pole" --plot > "$pole/pole_log.txt"

summary="$results/summary.md"
tmp="$(mktemp "$results/.summary.XXXXXX")"
{
  echo "# ASV demo results"
  echo
  echo "Produced by \`make demo\`: the default mission (\`windy_waves.yaml\`) simulated for three"
  echo "sessions months apart (October 2013, April 2014, October 2014), each processed by"
  echo "\`process_bag\` (IC, MB3D, MBCF, laser assembly with MBCF poses, ICP map maintenance; each"
  echo "session continues the previous map) and by \`anchor_session\` (GPS offsets and map anchor)."
  for session in "${sessions[@]}"; do
    echo
    sed 's/^## /### /; s/^# Session/## Session/' "$results/$session/summary.md"
    echo
    echo "### The map against the scene truth (\`score_map\`)"
    echo
    cat "$results/$session/map_score.md"
    echo
    echo "### Anchoring (asv_map_anchoring): median position error against the truth"
    echo
    rosrun asv_map_anchoring anchoring_errors.py --truth "$results/$session/trajectories/ground_truth.tum" \
      "gps=$results/$session/trajectories/gps.tum" "ic=$results/$session/trajectories/ic.tum" \
      "mb3d=$results/$session/trajectories/mb3d.tum" "mbcf=$results/$session/trajectories/mbcf.tum" \
      "anchored=$results/$session/trajectories/anchored.tum"
    echo
    grep -E '^anchor a = ' "$results/$session/anchoring.md" || true
    echo
    echo "Figures: \`$session/figures/\` (top_view.png, metrics_boxplot.png, map_top_view.png,"
    echo "mission_truth_and_gps.png, gps_offsets.png); trajectories: \`$session/trajectories/\`."
  done
  echo
  echo "## October 2014 with the map fed back online (map.feedback)"
  echo
  grep -E '^Map fixes' "$fed/summary.md" || true
  echo
  rosrun asv_map_anchoring anchoring_errors.py --truth "$fed/trajectories/ground_truth.tum" \
    "gps=$fed/trajectories/gps.tum" "mb3d_own=$fed/trajectories/mb3d_own.tum" \
    "mbcf_own=$fed/trajectories/mbcf_own.tum" "mb3d=$fed/trajectories/mb3d.tum" \
    "mbcf=$fed/trajectories/mbcf.tum"
  echo
  echo "Figure: \`october2014_map_fed/figures/online_gps_offsets.png\`."
  echo
  echo "### The best anchor the sessions' GPS allows (asv_map_anchoring/scripts/anchor_bound.py)"
  echo
  rosrun asv_map_anchoring anchor_bound.py "${sessions[@]/#/$results/}"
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
