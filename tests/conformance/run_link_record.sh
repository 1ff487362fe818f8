#!/usr/bin/env bash
# The live-link recording check, run by ctest (labels conformance, net):
#   run_link_record.sh SOURCE_DIR WORK_DIR TANKSIDE_CLI PORT [--set key=value]...
# Starts a simulated vehicle (tankside-cli vehicle --sim) and records 6 s of it with
# tankside-cli record, stopped by SIGINT; then the independent
# reader (@mcap/core, protobufjs; `npm ci` from the committed lock file, a failure fails the test) reads the log
# whole and requires both cameras over at least 6 s at 25 Hz or more.
set -euo pipefail
source_dir=$1
work_dir=$2
cli=$3
port=$4
shift 4

mkdir -p "$work_dir"
cp "$source_dir/package.json" "$source_dir/package-lock.json" "$source_dir/conformance.mjs" "$work_dir/"
cd "$work_dir"
if ! npm ci --no-audit --no-fund --loglevel=error; then
  echo "link record: npm ci failed; cannot run the independent MCAP reader" >&2
  exit 1
fi
rm -f live.mcap vehicle.err record.err
"$cli" vehicle --sim --bind "127.0.0.1:$port" --exit-after 120 "$@" > vehicle.out 2> vehicle.err &
vehicle=$!
trap 'kill -TERM $vehicle 2>/dev/null || true' EXIT
"$cli" record --connect "127.0.0.1:$port" --out live.mcap --wait 30 > record.out 2> record.err &
recorder=$!
for _ in $(seq 1 300); do
  grep -q recording record.err 2>/dev/null && break
  sleep 0.1
done
grep -q recording record.err || { echo "link record: the recorder never started" >&2; cat record.err >&2; exit 1; }
# 6 s of trial, and 2 s of margin for a loaded machine that starts the simulator late.
sleep 8
kill -INT $recorder
wait $recorder
cat record.out
node conformance.mjs summary live.mcap --min-span 6 --min-rate /forward_camera/image=25 --min-rate /downward_camera/image=25
echo "link record: passed"
