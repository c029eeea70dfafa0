#!/bin/sh
# Copies the portable core into the Arduino sketch (the IDE compiles only files inside the
# sketch folder; src/ is compiled recursively). Run after every change of firmware/core.
#   firmware/arduino/sync_core.sh
set -eu
here=$(cd "$(dirname "$0")" && pwd)
dst="$here/recovery/src/core"
mkdir -p "$dst"
for f in recovery.h rec_nmea.h rec_rom.h rec_console.h rec_params_x.h rec_ee.h recovery.c rec_params.c rec_geo.c rec_nmea.c rec_console.c rec_ee.c; do
  cp "$here/../core/$f" "$dst/$f"
done
# the Arduino builder copies only .c/.cpp/.h files of a sketch
cp "$here/../core/rec_params.def" "$dst/rec_params_def.h"
echo "copied firmware/core into $dst"
