#!/usr/bin/env bash
# Fuzz the firmware NMEA parser and GPS byte feed (+ rec_update) with libFuzzer for a
# bounded time. Builds with clang -fsanitize=fuzzer,address,undefined into build/fuzz/.
#   scripts/fuzz.sh [SECONDS]      (default 60)
# Corpus: build/fuzz/corpus (grows across runs), seeds: tests/firmware/fuzz_seeds.
# Crash inputs are written to build/fuzz/ as crash-* and the script exits non-zero.
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_MAX=${1:-60}
case "$SECONDS_MAX" in
  -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
  ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a positive integer" >&2; exit 2 ;;
esac
CLANG=$(command -v clang || command -v clang-14 || true)
if [ -z "$CLANG" ]; then
  echo "fuzz.sh: clang not found (install clang libclang-rt-14-dev)" >&2; exit 2
fi

OUT=build/fuzz
mkdir -p "$OUT/corpus"
CORE=(firmware/core/recovery.c firmware/core/rec_params.c firmware/core/rec_geo.c firmware/core/rec_nmea.c)
"$CLANG" -std=c11 -g -O1 -Wall -Wextra -Werror -Wmissing-prototypes \
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -Ifirmware/core tests/firmware/fuzz_nmea.c "${CORE[@]}" -lm -o "$OUT/fw_fuzz_nmea"

echo "fuzz.sh: running for ${SECONDS_MAX} s" >&2
"$OUT/fw_fuzz_nmea" -max_total_time="$SECONDS_MAX" -timeout=5 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$OUT/" "$OUT/corpus" tests/firmware/fuzz_seeds
