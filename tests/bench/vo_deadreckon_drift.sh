#!/usr/bin/env bash
# Dead-reckoning drift of the visual odometry + compass on the simulator's paper-room trial
# (issue #6): for each seed, simulate the trial, run `deadreckon` with the refined and the
# paper method, and print final error / distance travelled; then the median over the seeds.
#
#   tests/bench/vo_deadreckon_drift.sh path/to/tankside-cli [FIRST_SEED] [LAST_SEED]
#
# Each trial's log (~360 MB) is written to a temporary directory and removed afterwards.
set -euo pipefail
cli=${1:?usage: vo_deadreckon_drift.sh TANKSIDE_CLI [FIRST_SEED] [LAST_SEED]}
first=${2:-1}
last=${3:-10}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-6s %-11s %-10s %-12s %-12s %-10s\n' seed method distance_m final_error_m final_percent ate_m
for seed in $(seq "$first" "$last"); do
  "$cli" sim --scenario paper-room --seed "$seed" --set sim.forward.enabled=false --out "$work/trial.mcap" >/dev/null
  for method in refined paper; do
    "$cli" deadreckon "$work/trial.mcap" --init-from-truth --set vo.method="$method" |
      python3 -c 'import json,sys; r=json.load(sys.stdin); print("%-6s %-11s %-10.3f %-12.4f %-12.3f %-10.4f" % (sys.argv[1], sys.argv[2], r["distance_m"], r["final_error_m"], 100*r["final_error_fraction"], r["ate_rmse_m"]))' "$seed" "$method"
  done
  rm -f "$work"/trial*.mcap
done | tee "$work/rows.txt"
python3 - "$work/rows.txt" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
for method in ("refined", "paper"):
    values = [float(r[4]) for r in rows if r[1] == method]
    print("median final error, %s: %.3f %% of the distance travelled over %d seeds" % (method, statistics.median(values), len(values)))
PY
