#!/usr/bin/env bash
# Issue 23: replays the review's ground findings on the firmware core as it was before the
# fix (commit 148cf42), with that commit's host harness, to show each test scenario failed
# there: prints the release times (tests/firmware/old_core/findings_148cf42.c).
set -euo pipefail
cd "$(dirname "$0")/.."
OLD=${1:-148cf42}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
for f in recovery.c recovery.h rec_params.c rec_params.def rec_params_x.h rec_rom.h rec_nmea.c \
         rec_nmea.h rec_geo.c rec_console.c rec_console.h rec_params_info.c; do
  git show "$OLD:firmware/core/$f" > "$d/$f"
done
for f in fw_harness.c fw_harness.h; do git show "$OLD:tests/firmware/$f" > "$d/$f"; done
gcc -std=c11 -O1 -I"$d" tests/firmware/old_core/findings_148cf42.c "$d"/fw_harness.c \
  "$d"/recovery.c "$d"/rec_params.c "$d"/rec_nmea.c "$d"/rec_geo.c "$d"/rec_console.c \
  "$d"/rec_params_info.c -lm -o "$d/old"
"$d/old"
