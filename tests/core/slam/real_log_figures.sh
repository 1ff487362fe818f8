#!/usr/bin/env bash
# Re-runs the real-log validation figures of the SLAM core: every MRCLAM dataset-7 robot with
# and without known ids, and the CARMEN Intel log, for both filters, started at the first
# truth pose. Prints one Markdown row per run (ATE, max, final, mean NEES, filter runtime).
#
#   tests/core/slam/real_log_figures.sh CLI DATASETS_DIR [extra slam arguments...]
#   e.g. tests/core/slam/real_log_figures.sh build/release/core/tankside-cli ../shared/datasets
set -euo pipefail
cli=${1:?tankside-cli path}
data=${2:?datasets directory}
shift 2
command -v python3 >/dev/null || { echo "python3 is needed to format the table" >&2; exit 2; }

row() {  # log label, then slam arguments
  local label=$1
  shift
  "$cli" slam "$@" --init-from-truth 2>/dev/null | python3 -c '
import json, sys
r = json.loads(sys.stdin.read())
def f(key, digits=3):
    return "null" if r[key] is None else "%.*f" % (digits, r[key])
print("| %s | %s | %s | %s | %s | %s | %d |" % (sys.argv[1], f("ate_rmse_m"), f("max_error_m"),
      f("final_error_m"), f("nees_mean", 1), f("runtime_s", 2), r["landmarks"]))' "$label"
}

echo "| run | ATE m | max m | final m | NEES | runtime s | landmarks |"
echo "|---|---|---|---|---|---|---|"
for filter in ekf fastslam; do
  for mode in known own; do
    for r in 1 2 3 4 5; do
      ids=()
      [[ $mode == known ]] && ids=(--known-ids)
      row "r$r $filter $mode" "$data/mrclam7/mrclam_ds7_r$r.rblog" --filter "$filter" "${ids[@]}" "$@"
    done
  done
  row "carmen $filter own" "$data/carmen/carmen_intel.rblog" --filter "$filter" "$@"
done
