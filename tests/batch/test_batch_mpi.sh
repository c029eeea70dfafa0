#!/usr/bin/env bash
# jobs 1 = jobs 2 = MPI 2 ranks: samples.csv byte for byte (and the same statistics).
set -u
CS=${1:-build/chutesim}
MPI_CS=${2:-build/chutesim-mpi}
MPIEXEC=${3:-mpirun}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
"$CS" montecarlo --samples 12 --jobs 1 --out "$T/j1" > /dev/null || { echo "FAIL: jobs 1"; fail=1; }
"$CS" montecarlo --samples 12 --jobs 2 --out "$T/j2" > /dev/null || { echo "FAIL: jobs 2"; fail=1; }
"$MPIEXEC" --oversubscribe -np 2 "$MPI_CS" montecarlo --samples 12 --out "$T/mpi" > "$T/mpi.out" 2>&1 ||
  { echo "FAIL: mpirun -np 2: $(tail -c 600 "$T/mpi.out")"; fail=1; }
cmp "$T/j1/samples.csv" "$T/j2/samples.csv" || { echo "FAIL: jobs 1 != jobs 2"; fail=1; }
cmp "$T/j1/samples.csv" "$T/mpi/samples.csv" || { echo "FAIL: jobs 1 != MPI 2 ranks"; fail=1; }
python3 - "$T/j1/montecarlo.json" "$T/mpi/montecarlo.json" <<'PY' || { echo "FAIL: statistics differ"; fail=1; }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("samples", "safe_fraction", "safe_ci95", "landing_ellipses", "impact_energy_J", "sensitivity"):
    assert a[k] == b[k], k
assert b["ranks"] == 2
PY
# the sweep under MPI: the same rows
"$CS" sweep --firmware none --grid scenario.altitude_m=10:20:10 --grid wind.speed_mps=0:4:4 --jobs 1 --out "$T/s1" > /dev/null || fail=1
"$MPIEXEC" --oversubscribe -np 2 "$MPI_CS" sweep --firmware none --grid scenario.altitude_m=10:20:10 --grid wind.speed_mps=0:4:4 --out "$T/s2" > /dev/null 2>&1 || fail=1
python3 - "$T/s1/sweep.json" "$T/s2/sweep.json" <<'PY' || { echo "FAIL: sweep rows differ"; fail=1; }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["rows"] == b["rows"] and len(a["rows"]) == 4
PY
[ $fail -eq 0 ] && echo "test_batch_mpi: jobs 1 = jobs 2 = MPI 2 ranks"
exit $fail
