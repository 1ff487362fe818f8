#!/usr/bin/env bash
# Installs the Debian 12 packages Tankside needs to build, run and test.
# Idempotent and quiet: when everything is present it only asks dpkg and returns.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  qtbase5-dev libqt5opengl5-dev libqt5gamepad5-dev
  libvtk9-dev libvtk9-qt-dev
  libopencv-dev libeigen3-dev
  libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler
  libyaml-cpp-dev nlohmann-json3-dev
  libzstd-dev liblz4-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libxcb1-dev
  xvfb xauth libgl1-mesa-dri mesa-utils
  imagemagick
  help2man librsvg2-bin lintian desktop-file-utils
  nodejs
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
# The MCAP conformance test needs npm. Debian ships it as its own package; some Node.js
# builds bundle it (and conflict with Debian's), so ask for it only when the command is absent.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(npm)
fi

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "tankside: installing ${#missing[@]} missing package(s): ${missing[*]}" >&2
if [[ $(id -u) -ne 0 ]]; then
  sudo_cmd=(sudo)
else
  sudo_cmd=()
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "tankside: dependencies installed" >&2
