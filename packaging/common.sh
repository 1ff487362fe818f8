# Shared by the station and test scripts: locate the source tree, install what is missing,
# configure and build one preset.
set -euo pipefail

tankside_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

# tankside_build PRESET [TARGET...]
tankside_build() {
  local preset=$1
  shift
  bash "$tankside_root/packaging/install-deps.sh"
  (
    cd "$tankside_root"
    if [[ ! -f "build/$preset/build.ninja" ]]; then
      cmake --preset "$preset" >/dev/null
    fi
    if (($# > 0)); then
      cmake --build --preset "$preset" --parallel "$(nproc)" --target "$@"
    else
      cmake --build --preset "$preset" --parallel "$(nproc)"
    fi
  )
}
