#!/usr/bin/env bash
# Regenerates the model-file reference in README.md from the parameter table
# (src/model/params.def via `chutesim params --markdown`). tests/test_cli.sh fails when stale.
set -euo pipefail
cd "$(dirname "$0")/.."
CS=${CS:-build/chutesim}
ref=$(mktemp)
"$CS" params --markdown > "$ref"
awk -v ref="$ref" '
  /<!-- params:begin -->/ {print; while ((getline l < ref) > 0) print l; skip=1; next}
  /<!-- params:end -->/ {skip=0}
  !skip {print}' README.md > README.md.tmp
mv README.md.tmp README.md
rm -f "$ref"
echo "README.md model-file reference updated"
