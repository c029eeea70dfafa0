#!/usr/bin/env bash
# chutesim benchmarks, machine: 2 cores. Medians over REPEATS runs of whole commands.
#   scripts/bench.sh [REPEATS]   (default 5)
# Prints real-time factors (simulated seconds per wall second of the simulation loop, logging
# on, 1 ms step; whole missions, and the multibody model under canopy), PIL speed (simulated
# MCU seconds per wall second) and rendering throughput.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-5}
[ -x build/chutesim ] || scripts/setup.sh >/dev/null
CS=build/chutesim
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
median() { sort -g | awk '{a[NR]=$1} END{if (NR==0) print "n/a"; else print (NR%2)? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
rtf() { # dynamics firmware [--set ...]
  local dyn=$1 fw=$2; shift 2
  for i in $(seq "$N"); do
    # the JSON is parsed after the run ends: a parser started alongside would compete for a core
    rm -f "$T/j"; $CS run --dynamics "$dyn" --firmware "$fw" --out "$T/r" --force --json "$@" >"$T/j" 2>/dev/null || true
    python3 -c 'import json,sys; d=json.load(sys.stdin); print(round(d["real_time_factor"] or 0, 1))' <"$T/j" || true
  done | median
}
echo "chutesim bench: $(nproc) cores, $(uname -m), $N repeats, medians; Slybird mission (models/slybird.ini)"
printf "%-44s %s\n" "2-DOF real-time factor" "$(rtf 2dof none)x"
printf "%-44s %s\n" "lumped real-time factor, whole mission" "$(rtf lumped none)x"
printf "%-44s %s\n" "multibody 16 x 4, whole mission" "$(rtf multibody none --set multibody.segments=4)x"
printf "%-44s %s\n" "multibody 16 x 8 (default), whole mission" "$(rtf multibody none --set multibody.segments=8)x"
# Under canopy (issue 17): door open at 1.5 s at 150 m in calm air, about 37 s of descent
# (96 % of the simulated time is under canopy, so the run's factor is the under-canopy one).
UC="--set scenario.altitude_m=150 --set scenario.failure_time_s=1 --set scenario.deploy_time_s=1.5"
# Lumped under canopy (issue 16): door open at 1.5 s at 300 m in calm air, about 74 s of
# descent (97 % of the simulated time under canopy), logging on as above.
UC300="--set scenario.altitude_m=300 --set scenario.failure_time_s=1 --set scenario.deploy_time_s=1.5 --set scenario.duration_s=120"
# shellcheck disable=SC2086
printf "%-44s %s\n" "lumped under canopy, 300 m (goal >= 2000x)" "$(rtf lumped none $UC300)x"
# shellcheck disable=SC2086
printf "%-44s %s\n" "multibody under canopy 16 x 4 (goal >= 50x)" "$(rtf multibody none $UC --set multibody.segments=4)x"
# shellcheck disable=SC2086
printf "%-44s %s\n" "multibody under canopy 16 x 8 (goal >= 25x)" "$(rtf multibody none $UC --set multibody.segments=8)x"
# shellcheck disable=SC2086
printf "%-44s %s\n" "  16 x 4, full effort (quiet_rate 0)" "$(rtf multibody none $UC --set multibody.segments=4 --set multibody.quiet_rate=0)x"
# shellcheck disable=SC2086
printf "%-44s %s\n" "  16 x 8, full effort (quiet_rate 0)" "$(rtf multibody none $UC --set multibody.segments=8 --set multibody.quiet_rate=0)x"
# shellcheck disable=SC2086
printf "%-44s %s\n" "  16 x 8, QuickStep contact joints (before)" "$(rtf multibody none $UC --set multibody.segments=8 --set multibody.solver=quick --set multibody.quiet_rate=0)x"
if $CS run --dynamics lumped --firmware sil --out "$T/s" --force >/dev/null 2>&1; then
  printf "%-44s %s\n" "lumped + SIL firmware real-time factor" "$(rtf lumped sil)x"
fi
if [ -x build/src/fwlink/cs_pil_bench ]; then
  # 20 s of MCU time (5 Hz GPS, 50 Hz RC, on the ground); wall time, so a loaded machine reads low
  for i in $(seq "$N"); do build/src/fwlink/cs_pil_bench 2>/dev/null | sed -n 's/.*= \([0-9.]*\) x real time.*/\1/p'; done \
    | median | xargs printf "%-44s %sx real time (goal >= 300x; 62x before issue 23)\n" "PIL: MCU seconds per wall second"
fi
if $CS run --dynamics lumped --firmware pil --out "$T/p" --force >/dev/null 2>&1; then
  printf "%-44s %s\n" "lumped + PIL firmware real-time factor" "$(rtf lumped pil)x"
fi
if [ -x build/src/render/cs_render_bench ]; then
  for i in $(seq "$N"); do build/src/render/cs_render_bench 2>/dev/null | sed -n 's/.*= \([0-9.]*\) frames\/s.*/\1/p'; done \
    | median | xargs printf "%-44s %s frames/s (goal >= 30, PNG included)\n" "render 1280x720, 30 fps"
fi

# ---- Monte Carlo: lumped + SIL Slybird missions per minute under the model's default
# [dispersion], the pool at 1 and 2 jobs and MPI at 2 ranks; parallel efficiency =
# (missions/min at 2) / (2 x missions/min at 1). MC_SAMPLES (default 200) per run.
MC=${MC_SAMPLES:-200}
mc_rpm() { # key  command...
  local key=$1; shift
  for i in $(seq "$N"); do
    # parsed after the run: python3 starting alongside took a core from the workers (87 % -> 99 %)
    rm -f "$T/j"; "$@" --samples "$MC" --out "$T/mc" --force --json >"$T/j" 2>/dev/null || true
    python3 -c 'import json,sys; d=json.load(sys.stdin); print(round(d["'"$key"'"] or 0))' <"$T/j" || true
  done | median
}
if $CS montecarlo --samples 2 --jobs 1 --out "$T/mc" --force >/dev/null 2>&1; then
  r1=$(mc_rpm runs_per_min $CS montecarlo --jobs 1)
  r2=$(mc_rpm runs_per_min $CS montecarlo --jobs 2)
  c1=$(mc_rpm runs_per_cpu_min $CS montecarlo --jobs 1)
  printf "%-44s %s\n" "montecarlo lumped+SIL, --jobs 1 (missions/min)" "$r1"
  printf "%-44s %s (goal >= 5000 on 2 cores)\n" "montecarlo lumped+SIL, --jobs 2 (missions/min)" "$r2"
  printf "%-44s %s\n" "montecarlo per CPU minute (--jobs 1)" "$c1"
  printf "%-44s %s %% (goal >= 90 %%)\n" "parallel efficiency, 2 jobs" \
    "$(python3 -c "print(round(100*$r2/(2*$r1)) if $r1 else 'n/a')")"
  # the same missions with the AVR image in simavr (PIL), 2 jobs
  if [ -f build/firmware/recovery.elf ]; then
    rp=$(MC=${MC_PIL_SAMPLES:-60}; mc_rpm runs_per_min $CS montecarlo --firmware pil --jobs 2)
    printf "%-44s %s (goal >= 1000; 262 before issue 23)\n" "montecarlo lumped+PIL, --jobs 2 (missions/min)" "$rp"
  fi
  if [ -x build/chutesim-mpi ] && command -v mpirun >/dev/null; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    rm=$(mc_rpm runs_per_min mpirun --oversubscribe -np 2 build/chutesim-mpi montecarlo)
    printf "%-44s %s\n" "montecarlo, MPI 2 ranks (missions/min)" "$rm"
    printf "%-44s %s %% (goal >= 90 %%)\n" "parallel efficiency, 2 MPI ranks" \
      "$(python3 -c "print(round(100*$rm/(2*$r1)) if $r1 else 'n/a')")"
  fi
fi
