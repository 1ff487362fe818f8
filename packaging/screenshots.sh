#!/usr/bin/env bash
# The README's screenshots of the station, taken on a virtual screen:
#   packaging/screenshots.sh [BUILD_DIR]        (default: build/release)
# Writes in resources/screenshots: station-demo.png (the simulated trial), station-review.png
# (a recorded trial opened for review), station-frozen-frame.png and station-frozen-pair.png
# (the tuning views), station-compare.png (the Compare dock after EKF against FastSLAM) and
# station-live.png (a simulated vehicle over the link: the pilot dock and the link's health) and
# station-loop-closure.png (the paper's room trial at its end, after the loop closed).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/release}
out=$root/resources/screenshots
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

# shot NAME DELAY_MS [station arguments...]: the window, DELAY_MS after it opened.
shot() {
  local name=$1 delay=$2
  shift 2
  xvfb-run -a -s "-screen 0 1400x900x24 -nolisten tcp" \
    "$build/gui/tankside" --settings "$work/$name.ini" --screenshot "$work/$name.png" \
    --screenshot-delay "$delay" "$@" >"$work/$name.log" 2>&1 ||
    { cat "$work/$name.log" >&2; exit 1; }
  # 8-bit palette PNGs: a quarter of the size, no visible loss on these flat colours.
  convert "$work/$name.png" -colors 256 "PNG8:$out/$name.png"
  echo "$out/$name.png"
}

shot station-demo 25000
"$build/core/tankside-cli" sim --scenario l-tank --duration 90 --seed 4 --out "$work/trial.mcap" >/dev/null
shot station-review 40000 "$work/trial.mcap"

# The views that need the window driven: tests/gui/screenshot_tour.cpp.
xvfb-run -a -s "-screen 0 1400x900x24 -nolisten tcp" "$build/tests/gui/station_screenshot_tour" \
  "$work/trial.mcap" "$work" >"$work/tour.log" 2>&1 || { cat "$work/tour.log" >&2; exit 1; }
for name in station-frozen-frame station-frozen-pair station-compare; do
  convert "$work/$name.png" -colors 256 "PNG8:$out/$name.png"
  echo "$out/$name.png"
done

# The paper's room trial to its end, seed 20: its dead reckoning's largest error (0.347 m in
# eval) is near the median of seeds 1-20 (0.333 m), so the drift shows at map scale.
"$build/core/tankside-cli" sim --scenario paper-room --seed 20 --out "$work/room.mcap" >/dev/null
xvfb-run -a -s "-screen 0 1400x900x24 -nolisten tcp" "$build/tests/gui/station_screenshot_tour" \
  --end "$work/room.mcap" "$work" >"$work/tour-end.log" 2>&1 || { cat "$work/tour-end.log" >&2; exit 1; }
convert "$work/station-loop-closure.png" -colors 256 "PNG8:$out/station-loop-closure.png"
echo "$out/station-loop-closure.png"

# A vehicle over the link (a second process), watched from the station.
port=5710
"$build/core/tankside-cli" vehicle --sim --bind "127.0.0.1:$port" --exit-after 90 >"$work/vehicle.log" 2>&1 &
vehicle=$!
shot station-live 25000 --connect "127.0.0.1:$port"
kill "$vehicle" 2>/dev/null || true
wait "$vehicle" 2>/dev/null || true
