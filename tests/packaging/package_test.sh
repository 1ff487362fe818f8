#!/usr/bin/env bash
# The Debian package as a user gets it: built by CPack from this build tree, unpacked into a
# scratch root (dpkg -x), its programs run from there, its desktop file and the package
# itself checked by Debian's own tools.
#   tests/packaging/package_test.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail

build=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

(cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -G DEB -B "$scratch/out" >cpack.log 2>&1) ||
  { cat "$scratch/cpack.log" >&2; fail "cpack did not build the package"; }
deb=$(ls "$scratch"/out/tankside_*.deb)
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"
root=$scratch/root
dpkg -x "$deb" "$root"

# Every library the programs need is a Debian package the .deb depends on.
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libopencv-core libqt5widgets5 libvtk9.1 libzmq5 libprotobuf; do
  [[ $depends == *"$lib"* ]] || fail "Depends lacks $lib: $depends"
done
for program in tankside tankside-cli; do
  [[ -x $root/usr/bin/$program ]] || fail "/usr/bin/$program is not in the package"
  missing=$(ldd "$root/usr/bin/$program" | grep 'not found' || true)
  [[ -z $missing ]] || fail "$program: $missing"
done

cli=$root/usr/bin/tankside-cli
version=$("$cli" --version)
[[ $version =~ ^tankside-cli\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "tankside-cli --version printed '$version'"
[[ $(dpkg-deb -f "$deb" Version) == "${version#tankside-cli }" ]] || fail "package version is not $version"

# The installed sample mission log opens, with both cameras and the compass in it.
sample=$root/usr/share/tankside/samples/paper-room-sample.mcap
info=$("$cli" info "$sample")
for topic in /forward_camera/image /downward_camera/image /compass/heading; do
  [[ $info == *"\"topic\":\"$topic\""* ]] || fail "info on the sample lacks $topic: ${info:0:400}"
done
[[ $info == *'"problems":[]'* ]] || fail "info finds problems in the sample: ${info:0:600}"

# The installed program looks in its own share/tankside: a preset only the scratch root
# has is found by name.
printf 'laser:\n  threshold: 61\n' >"$root/usr/share/tankside/presets/only-installed.yaml"
"$cli" params --params only-installed | grep -q '"name":"laser.threshold","type":"real","unit":"DN","value":61.0' ||
  fail "the installed tankside-cli does not find presets under its share/tankside"
"$cli" sim --scenario l-tank --duration 0.2 --params small-cameras >/dev/null ||
  fail "the installed tankside-cli cannot run a bundled scenario with a bundled preset"

# The station answers --help without a display.
station_help=$(env -u DISPLAY -u WAYLAND_DISPLAY QT_QPA_PLATFORM=offscreen "$root/usr/bin/tankside" --help)
[[ $station_help == *"--connect"* ]] || fail "tankside --help: $station_help"

# The manual pages are the programs' own --help.
station_man=$(MANWIDTH=200 man -l "$root/usr/share/man/man1/tankside.1.gz" 2>/dev/null)
for option in $(grep -o -- '--[a-z][a-z-]*' <<<"$station_help" | sort -u); do
  [[ $station_man == *"$option"* ]] || fail "tankside(1) does not describe $option"
done
cli_man=$(MANWIDTH=200 man -l "$root/usr/share/man/man1/tankside-cli.1.gz" 2>/dev/null)
for command in $("$cli" --help | sed -n 's/^  \([a-z][a-z-]*\)  .*/\1/p'); do
  usage=$("$cli" "$command" --help | head -1)
  [[ $cli_man == *"$usage"* ]] || fail "tankside-cli(1) lacks '$usage'"
done

# Bash completion from the installed script, against the installed program.
(
  PATH=$root/usr/bin:$PATH
  source "$root/usr/share/bash-completion/completions/tankside-cli"
  COMP_WORDS=(tankside-cli ev)
  COMP_CWORD=1
  _tankside_cli
  [[ "${COMPREPLY[*]}" == "eval" ]] || fail "completing 'tankside-cli ev' gave '${COMPREPLY[*]}'"
  COMP_WORDS=(tankside-cli eval --mer)
  COMP_CWORD=2
  _tankside_cli
  [[ "${COMPREPLY[*]}" == "--merge" ]] || fail "completing 'tankside-cli eval --mer' gave '${COMPREPLY[*]}'"
)

desktop-file-validate "$root/usr/share/applications/tankside.desktop" || fail "desktop-file-validate"
for size in 16 32 48 256; do
  icon=$root/usr/share/icons/hicolor/${size}x${size}/apps/tankside.png
  [[ $(file -b "$icon") == "PNG image data, $size x $size,"* ]] || fail "$icon: $(file -b "$icon")"
done

# lintian: no errors; its warnings are printed for the record.
lintian_out=$(lintian --allow-root "$deb" 2>&1 || true)
grep '^W:' <<<"$lintian_out" || true
if grep -q '^E:' <<<"$lintian_out"; then
  grep '^E:' <<<"$lintian_out" >&2
  fail "lintian reports errors"
fi
echo "package test passed"
