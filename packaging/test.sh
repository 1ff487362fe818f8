#!/usr/bin/env bash
# Builds everything (installing what is missing) and runs the whole test suite, the GUI tests
# on a virtual display. Exits non-zero on any failure. Extra arguments go to ctest
# (e.g. packaging/test.sh -L core).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

tankside_build release

cd "$tankside_root"
# xvfb-run gives the GUI tests a display of their own, also when one exists already, so a
# test window never lands on the user's desktop; -a picks a free display number.
exec xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp" \
  ctest --preset release --parallel "$(nproc)" "$@"
