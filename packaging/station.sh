#!/usr/bin/env bash
# Builds the station (installing what is missing) and starts it. Arguments go to the station
# (see 'packaging/station.sh --help').
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

if [[ -z "${DISPLAY:-}" && -z "${WAYLAND_DISPLAY:-}" && -z "${QT_QPA_PLATFORM:-}" ]] &&
   [[ " $* " != *" --help "* && " $* " != *" --version "* ]]; then
  cat >&2 <<'MSG'
tankside: no display (DISPLAY is not set), so the station window cannot open.
  - on a desktop, run this from a terminal inside the graphical session;
  - over ssh, connect with 'ssh -X';
  - on a machine without a screen, give it a virtual one, e.g.
      xvfb-run -a -s '-screen 0 1600x1000x24' packaging/station.sh --screenshot station.png
The headless tools need no display: build/release/core/tankside-cli --help
MSG
  exit 2
fi

tankside_build release tankside tankside-cli
exec "$tankside_root/build/release/gui/tankside" "$@"
