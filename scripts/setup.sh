#!/usr/bin/env bash
# chutesim set-up: installs the Debian packages that are missing (apt-get update at most
# once, non-interactive), then configures and builds into build/. Idempotent.
#   scripts/setup.sh [--no-build] [--with-video] [--asan]
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD=1; VIDEO=0; ASAN=0
for a in "$@"; do
  case "$a" in
    --no-build) BUILD=0 ;;
    --with-video) VIDEO=1 ;;
    --asan) ASAN=1 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$a'" >&2; exit 2 ;;
  esac
done

PKGS=(build-essential cmake pkg-config
      libode-dev libosmesa6-dev libpng-dev libgsl-dev libcjson-dev
      libplplot-dev plplot-driver-cairo libcmocka-dev libfreetype-dev fonts-dejavu-core
      gcc-avr avr-libc binutils-avr simavr libsimavr-dev libelf-dev
      clang libclang-rt-14-dev gcovr python3)
[ "$VIDEO" = 1 ] && PKGS+=(ffmpeg)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" != 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: all Debian packages present" >&2
fi

if [ "$BUILD" = 1 ]; then
  if [ "$ASAN" = 1 ]; then
    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCHUTESIM_SANITIZE=ON >/dev/null
    cmake --build build-asan -j"$(nproc)"
  else
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build build -j"$(nproc)"
  fi
fi
