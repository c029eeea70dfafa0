#!/usr/bin/env bash
# Re-derive a vehicle's recovery wind limit ([matrix] wind_limit_mps of its .scenarios file,
# docs/FAILURES.md "The wind policy"): the max-mass deploy rows of the matrix (every failure
# kind; turbulence rows and rows with their own fixed wind=V excluded) are flown with a mean
# wind of W m/s for each W of the list (calm rows too: each row's WIND column becomes "wind"),
# judged as recoveries (the wind limit of the copy is lifted). The limit found is the largest
# W up to which every such row passes (deployed, inflated, impact energy within the model's
# [safety] impact_energy_max_J, descent within descent_max_mps); the declared limit is that
# minus the margin.
#
#   scripts/wind_limit.sh [--model FILE] [--matrix FILE] [--firmware sil|pil]
#                         [--margin M] [--chutesim PATH] [--keep DIR] [W ...]
# Defaults: models/slybird.ini, the matrix beside it, SIL, margin 0.25 m/s,
# winds 2.0 2.25 2.5 2.75 3.0. Prints the impact energy (J) of each row at each wind (a * marks
# a row that does not pass), the worst row per wind and the limits; exit 0, 2 on a usage or
# run error. The runs are deterministic: rerun with the same arguments for the same table.
set -u
model=models/slybird.ini; matrix=""; fw=sil; margin=0.25
chutesim=${CHUTESIM:-build/chutesim}; keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --model) model=$2; shift 2;;
    --matrix) matrix=$2; shift 2;;
    --firmware) fw=$2; shift 2;;
    --margin) margin=$2; shift 2;;
    --chutesim) chutesim=$2; shift 2;;
    --keep) keep=$2; shift 2;;
    -h|--help) sed -n '2,17p' "$0"; exit 0;;
    -*) echo "wind_limit.sh: unknown option $1" >&2; exit 2;;
    *) break;;
  esac
done
winds=("$@")
[ ${#winds[@]} -gt 0 ] || winds=(2.0 2.25 2.5 2.75 3.0)
[ -n "$matrix" ] || matrix=${model%.ini}.scenarios
[ -f "$matrix" ] || { echo "wind_limit.sh: no matrix file $matrix" >&2; exit 2; }
command -v jq >/dev/null || { echo "wind_limit.sh: needs jq" >&2; exit 2; }
tmp=${keep:-$(mktemp -d)}
mkdir -p "$tmp"
[ -n "$keep" ] || trap 'rm -rf "$tmp"' EXIT

# one matrix per wind: [matrix] with wind_mps = W and no wind limit, then the selected rows
for w in "${winds[@]}"; do
  awk -v W="$w" '
    /^\[/ { sec = $0; print; next }
    sec == "[matrix]" && $1 == "wind_mps" { print "wind_mps = " W; next }
    sec == "[matrix]" && $1 == "wind_limit_mps" { print "wind_limit_mps = 60"; next }
    sec == "[rows]" && NF >= 8 && $1 !~ /^#/ {
      if ($4 != "max" || $8 != "deploy" || ($5 != "calm" && $5 != "wind")) next
      $5 = "wind"; print; next
    }
    sec == "[rows]" { next }
    { print }' "$matrix" > "$tmp/wind_$w.scenarios"
  if ! "$chutesim" scenarios "$model" --matrix "$tmp/wind_$w.scenarios" --firmware "$fw" \
       --out "$tmp/out_$w" --force --json > "$tmp/wind_$w.json" 2> "$tmp/wind_$w.err"; then
    # exit 1 = some row failed: still a result; anything else is a run error
    [ -s "$tmp/wind_$w.json" ] || { cat "$tmp/wind_$w.err" >&2; exit 2; }
  fi
done

limit_J=$(jq '.impact_limit_J' "$tmp/wind_${winds[0]}.json")
echo "$model, $fw, max-mass deploy rows, impact energy J (* = does not pass; limit ${limit_J} J)"
printf '%-28s' row; for w in "${winds[@]}"; do printf '%9s' "$w"; done; echo
for name in $(jq -r '.rows[].name' "$tmp/wind_${winds[0]}.json"); do
  printf '%-28s' "$name"
  for w in "${winds[@]}"; do
    jq -r --arg n "$name" '.rows[] | select(.name == $n) |
      "\(.impact_energy_J * 10 | round / 10)\(if .pass then " " else "*" end)"' \
      "$tmp/wind_$w.json" | awk '{ printf "%9s", $0 }'
  done
  echo
done
printf '%-28s' "worst (J)"
for w in "${winds[@]}"; do
  jq -r '[.rows[].impact_energy_J] | max * 10 | round / 10' "$tmp/wind_$w.json" |
    awk '{ printf "%9s", $0 }'
done
echo
printf '%-28s' "passed / rows"
for w in "${winds[@]}"; do
  jq -r '"\(.passed)/\(.rows | length)"' "$tmp/wind_$w.json" | awk '{ printf "%9s", $0 }'
done
echo
found=""
for w in "${winds[@]}"; do
  if [ "$(jq '.passed == (.rows | length)' "$tmp/wind_$w.json")" = true ]; then found=$w
  else break; fi
done
if [ -z "$found" ]; then
  echo "largest wind with every max-mass recovery passing: none of the list (below ${winds[0]} m/s)"
else
  echo "largest wind with every max-mass recovery passing: $found m/s"
  echo "declared with $margin m/s margin: wind_limit_mps = $(awk -v a="$found" -v m="$margin" \
    'BEGIN { printf "%g", a - m }')"
fi
