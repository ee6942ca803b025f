#!/usr/bin/env bash
# Processes a folder of bags with process_bag, one results folder per bag (named after it).
#   process_bags.sh [--jobs N] [--config YAML] [--chain] BAG_FOLDER RESULTS_FOLDER
# Independent sessions run in parallel with GNU parallel (Debian package `parallel`), N at a time
# (default: all cores); each process_bag is deterministic (the same bytes for any number of map
# threads, the map YAML's `threads`, and with its bag reader and writer threads), so the results
# are those of one-by-one runs. --chain: the bags, in name order, are sessions of one map months
# apart: each continues the previous one's map.pcd, so they run in order (a session's map needs
# the one before). Exit status: non-zero when any bag failed; each folder's manifest.yaml says
# whether it is complete, and the failed bags are listed. On a cluster, see docs/running.md
# (a Slurm job array runs the same command per bag).
set -euo pipefail
usage() { sed -n '2,3p' "$0" | sed 's/^# //' >&2; exit 2; }
jobs="$(nproc)"; config=(); chain=false
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs="${2:?--jobs needs a value}"; shift 2 ;;
    --config) config=(--config "${2:?--config needs a value}"); shift 2 ;;
    --chain) chain=true; shift ;;
    -h|--help) sed -n '2,3p' "$0" | sed 's/^# //'; exit 0 ;;
    -*) echo "process_bags: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -eq 2 ] || usage
bags_dir="$1"; results="$2"
mapfile -t bags < <(find "$bags_dir" -maxdepth 1 -name '*.bag' -type f | LC_ALL=C sort)
[ ${#bags[@]} -gt 0 ] || { echo "process_bags: no .bag file in $bags_dir" >&2; exit 1; }
mkdir -p "$results"
process_bag="$(rospack find asv_headless >/dev/null 2>&1 && command -v rosrun >/dev/null &&
  echo "rosrun asv_headless process_bag")"
[ -n "$process_bag" ] || { echo "process_bags: source devel/setup.bash first" >&2; exit 1; }

if [ "$chain" = true ]; then
  previous=(); failed=()
  for bag in "${bags[@]}"; do
    out="$results/$(basename "$bag" .bag)"
    echo "process_bags: $bag -> $out ${previous[*]}"
    if ! $process_bag --quiet "${config[@]}" --input "$bag" --output "$out" "${previous[@]}" \
        > "$out.log" 2>&1; then
      failed+=("$bag"); echo "process_bags: $bag failed (see $out.log); the chain stops" >&2; break
    fi
    previous=(--previous-map "$out/map.pcd")
  done
else
  command -v parallel > /dev/null ||
    { echo "process_bags: GNU parallel is missing (apt install parallel)" >&2; exit 1; }
  # --halt never: one bad bag does not stop the others; the joblog says which failed.
  printf '%s\n' "${bags[@]}" | parallel --will-cite --jobs "$jobs" --halt never \
    --joblog "$results/joblog.tsv" \
    "$process_bag --quiet ${config[*]} --input {} --output $results/{/.} > $results/{/.}.log 2>&1" ||
    true
  mapfile -t failed < <(awk -F'\t' 'NR > 1 && $7 != 0 {print $9}' "$results/joblog.tsv" |
    sed -n 's/.*--input \([^ ]*\) .*/\1/p')
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "process_bags: ${#failed[@]} of ${#bags[@]} bags failed: ${failed[*]}" >&2
  exit 1
fi
echo "process_bags: ${#bags[@]} bags processed into $results"
