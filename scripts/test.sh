#!/usr/bin/env bash
# chutesim test suite: set-up (installs missing Debian packages, builds into build/), then
# every test through CTest.   scripts/test.sh [--asan] [ctest args...]
#   --asan   build into build-asan/ with AddressSanitizer + UBSan and run the suite there
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build; SETUP_ARGS=()
if [ "${1:-}" = "--asan" ]; then BUILD=build-asan; SETUP_ARGS=(--asan); shift; fi
scripts/setup.sh "${SETUP_ARGS[@]}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0}
ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)" "$@"
