#!/usr/bin/env bash
# Fuzz with libFuzzer for a bounded time, one harness after the other:
#   nmea   the firmware NMEA parser and GPS byte feed + rec_update (tests/firmware/fuzz_nmea.c)
#   model  the strict model reader and --set (tests/fuzz/fuzz_model.c)
#   csv    the CSV reader of the run files (tests/fuzz/fuzz_csv.c)
#   matrix the scenario-matrix reader (tests/fuzz/fuzz_matrix.c)
#   disp   the [dispersion] reader and --disperse specs (tests/fuzz/fuzz_disp.c)
#   scripts/fuzz.sh [SECONDS] [HARNESS...]   (SECONDS per harness, default 60; default all)
# Builds with clang -fsanitize=fuzzer,address,undefined into build/fuzz/. Corpora grow
# across runs in build/fuzz/<harness>-corpus; seeds come from the source tree. Crash inputs
# are written as build/fuzz/<harness>-crash-*; the script exits non-zero if any harness
# failed, after printing the executions of each.
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_MAX=${1:-60}
case "$SECONDS_MAX" in
  -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
  ''|*[!0-9]*|0) echo "fuzz.sh: SECONDS must be a positive integer" >&2; exit 2 ;;
esac
shift || true
HARNESSES=("$@")
[ ${#HARNESSES[@]} -eq 0 ] && HARNESSES=(nmea model csv matrix disp)
for h in "${HARNESSES[@]}"; do
  case "$h" in nmea|model|csv|matrix|disp) ;; *) echo "fuzz.sh: unknown harness '$h' (allowed: nmea model csv matrix disp)" >&2; exit 2 ;; esac
done
CLANG=$(command -v clang || command -v clang-14 || true)
if [ -z "$CLANG" ]; then
  echo "fuzz.sh: clang not found (install clang libclang-rt-14-dev)" >&2; exit 2
fi

OUT=build/fuzz
mkdir -p "$OUT"
FLAGS=(-std=c11 -D_DEFAULT_SOURCE -g -O1 -Wall -Wextra -Werror -Wmissing-prototypes
       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
build() {
  case "$1" in
    nmea)  "$CLANG" "${FLAGS[@]}" -Ifirmware/core tests/firmware/fuzz_nmea.c \
             firmware/core/recovery.c firmware/core/rec_params.c firmware/core/rec_geo.c \
             firmware/core/rec_nmea.c -lm -o "$OUT/fw_fuzz_nmea" ;;
    model) "$CLANG" "${FLAGS[@]}" -Isrc/model tests/fuzz/fuzz_model.c src/model/model.c src/model/strict.c \
             -lm -o "$OUT/cs_fuzz_model" ;;
    csv)   "$CLANG" "${FLAGS[@]}" -Isrc/output tests/fuzz/fuzz_csv.c src/output/csvread.c \
             -lm -o "$OUT/cs_fuzz_csv" ;;
    matrix) "$CLANG" "${FLAGS[@]}" -Isrc/vehicle -Isrc/model tests/fuzz/fuzz_matrix.c \
             src/vehicle/scenario_table.c src/model/model.c src/model/strict.c -lm -o "$OUT/cs_fuzz_matrix" ;;
    disp)  "$CLANG" "${FLAGS[@]}" -Isrc/batch -Isrc/model tests/fuzz/fuzz_disp.c \
             src/batch/disperse.c src/model/model.c src/model/strict.c -lgsl -lgslcblas -lm \
             -o "$OUT/cs_fuzz_disp" ;;
  esac
}
bin()   { case "$1" in nmea) echo "$OUT/fw_fuzz_nmea" ;; *) echo "$OUT/cs_fuzz_$1" ;; esac; }
seeds() { case "$1" in nmea) echo tests/firmware/fuzz_seeds ;; *) echo "tests/fuzz/$1_seeds" ;; esac; }

declare -A EXECS RESULT
rc=0
for h in "${HARNESSES[@]}"; do
  build "$h"
  mkdir -p "$OUT/$h-corpus"
  echo "fuzz.sh: $h for ${SECONDS_MAX} s" >&2
  log="$OUT/$h.log"
  if "$(bin "$h")" -max_total_time="$SECONDS_MAX" -timeout=5 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$OUT/$h-" "$OUT/$h-corpus" "$(seeds "$h")" \
       >"$log" 2>&1; then
    RESULT[$h]=clean
  else
    RESULT[$h]="FAILED (see $log and $OUT/$h-crash-*)"
    rc=1
  fi
  EXECS[$h]=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
done
echo "harness  executions  seconds  result"
for h in "${HARNESSES[@]}"; do
  printf '%-8s %10s  %7s  %s\n' "$h" "${EXECS[$h]:-?}" "$SECONDS_MAX" "${RESULT[$h]}"
done
exit $rc
