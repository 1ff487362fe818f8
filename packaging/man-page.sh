#!/usr/bin/env bash
# Writes a program's manual page from its own --help (so the two cannot disagree), gzipped:
#   packaging/man-page.sh PROGRAM SUMMARY OUT.1.gz
# For tankside-cli every subcommand's --help becomes a section of its own.
set -euo pipefail

program=$1
summary=$2
out=$3
name=$(basename "$program")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# help2man's include format: "[SECTION]" lines followed by roff text.
{
  if [[ $name == tankside-cli ]]; then
    echo "[COMMANDS]"
    "$program" --help | sed -n 's/^  \([a-z][a-z-]*\)  .*/\1/p' | while read -r command; do
      echo ".SS $command"
      echo ".nf"
      # Lines starting with . or ' would be read as roff requests; \ is roff's escape.
      "$program" "$command" --help | sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/"
      echo ".fi"
    done
    echo "[FILES]"
    echo ".TP"
    echo ".I /usr/share/tankside/scenarios"
    echo "The scenarios named by --scenario (paper-room, l-tank, pool, cistern)."
    echo ".TP"
    echo ".I /usr/share/tankside/presets"
    echo "The parameter presets named by --params without a path."
    echo ".TP"
    echo ".I /usr/share/tankside/samples/paper-room-sample.mcap"
    echo "A short simulated mission log, e.g. for 'tankside-cli info'."
    echo "[SEE ALSO]"
    echo ".BR tankside (1)"
  else
    echo "[FILES]"
    echo ".TP"
    echo ".I ~/.config/Tankside/"
    echo "The window layout and the recently opened logs."
    echo ".TP"
    echo ".I /usr/share/tankside"
    echo "Scenarios, parameter presets and a sample mission log."
    echo "[SEE ALSO]"
    echo ".BR tankside-cli (1)"
  fi
} > "$work/include.h2m"

help2man --no-info --no-discard-stderr --name "$summary" --include "$work/include.h2m" \
  --output "$work/$name.1" "$program"
gzip -9 -n -c "$work/$name.1" > "$out"
