#!/usr/bin/env bash
# The MCAP conformance test, run by ctest (label conformance):
#   run_conformance.sh SOURCE_DIR WORK_DIR CONFORMANCE_TOOL
# Installs @mcap/core and protobufjs from the committed lock file with `npm ci` (a failure
# there fails the test: it is never skipped), then checks logs in both directions.
set -euo pipefail
source_dir=$1
work_dir=$2
tool=$3

mkdir -p "$work_dir"
cp "$source_dir/package.json" "$source_dir/package-lock.json" "$source_dir/conformance.mjs" "$work_dir/"
cd "$work_dir"
if ! npm ci --no-audit --no-fund --loglevel=error; then
  echo "conformance: npm ci failed; cannot run the independent MCAP reader" >&2
  exit 1
fi
rm -rf logs
mkdir -p logs

# Tankside writes, @mcap/core and protobufjs read.
"$tool" write logs
node conformance.mjs check logs

# @mcap/core writes, Tankside reads.
node conformance.mjs write logs/js_chunked.mcap --chunked logs/tankside_zstd.mcap
node conformance.mjs write logs/js_unchunked.mcap --unchunked logs/tankside_zstd.mcap
"$tool" read logs/js_chunked.mcap
"$tool" read logs/js_unchunked.mcap
echo "conformance: passed"
