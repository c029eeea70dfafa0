#!/usr/bin/env bash
# chutesim demo: set-up (installs missing Debian packages, builds into build/), then the
# Slybird case end to end:
#   1. Phase I design (the paper's figures beside corrected ones)
#   2. the 2-DOF opening shock                      -> renders/slybird-2dof/
#   3. the mission with the firmware in the loop (lumped 6-DOF, SIL), rendered
#                                                   -> renders/slybird/ (frames/, plots/, CSV, summary)
#   4. lumped vs multibody on the same mission      -> renders/slybird-compare/
# and prints the mission summary. Re-running replaces those directories.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
CS=build/chutesim
FW=sil
if ! $CS run --dynamics lumped --firmware sil --out "$(mktemp -u)" >/dev/null 2>&1; then
  echo "demo: firmware-in-the-loop unavailable, using the timer deployment (--firmware none)" >&2
  FW=none
fi
echo "== 1. Phase I design (paper section 7.2) =="
$CS design
echo
echo "== 2. 2-DOF opening shock =="
$CS run --dynamics 2dof --firmware none --out renders/slybird-2dof --force
echo
echo "== 3. the Slybird mission: failure -> firmware ($FW) -> deployment -> descent, rendered =="
$CS run --dynamics lumped --firmware "$FW" --render --out renders/slybird --force
echo
echo "== 4. lumped vs multibody =="
$CS compare --firmware "$FW" --out renders/slybird-compare --force
echo
echo "== mission summary (renders/slybird/summary.json) =="
cat renders/slybird/summary.json
echo
echo "outputs: renders/slybird/ (frames/, plots/, trajectory.csv, events.csv, summary.json),"
echo "         renders/slybird-2dof/, renders/slybird-compare/ (compare.json, plots/)"
