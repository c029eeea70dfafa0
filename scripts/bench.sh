#!/usr/bin/env bash
# chutesim benchmarks (machine: 2 cores). Prints real-time factors and throughput.
#   scripts/bench.sh [REPEATS]   (default 5; medians reported)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-5}
[ -x build/chutesim ] || scripts/setup.sh >/dev/null
CS=build/chutesim
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
median() { sort -g | awk '{a[NR]=$1} END{print (NR%2)? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
rtf() { # dynamics firmware
  for i in $(seq "$N"); do
    $CS run --dynamics "$1" --firmware "$2" --out "$T/r" --force --json 2>/dev/null \
      | python3 -c 'import json,sys; d=json.load(sys.stdin); print(d["real_time_factor"] or 0)'
  done | median
}
echo "chutesim bench on $(nproc) cores, $N repeats, medians"
echo "2dof      real-time factor: $(rtf 2dof none)x"
if $CS run --dynamics lumped --firmware none --out "$T/p" --force >/dev/null 2>&1; then
  echo "lumped    real-time factor: $(rtf lumped none)x (goal >= 2000x, 1 ms step, logging on)"
fi
if $CS run --dynamics multibody --firmware none --out "$T/p2" --force >/dev/null 2>&1; then
  echo "multibody real-time factor: $(rtf multibody none)x (goal >= 50x)"
fi
if [ -x build/src/render/cs_render_bench ]; then
  build/src/render/cs_render_bench
fi
