#!/usr/bin/env bash
# chutesim demo: set-up, then the Slybird case: Phase I design, the 2-DOF opening shock and
# the full mission, outputs under renders/slybird*/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
CS=build/chutesim
echo "== Phase I design (paper 7.2) =="
$CS design
echo
echo "== 2-DOF opening shock =="
$CS run --dynamics 2dof --firmware none --out renders/slybird-2dof --force
if $CS run --help >/dev/null 2>&1 && $CS run --dynamics lumped --firmware none --out renders/slybird --force 2>/dev/null; then
  echo
  echo "== mission summary (renders/slybird/summary.json) =="
  cat renders/slybird/summary.json
fi
echo
echo "outputs: renders/slybird-2dof/ (trajectory.csv, summary.json, plots/), renders/slybird/"
