#!/usr/bin/env bash
# Mutation testing of the recovery firmware core (firmware/core): applies each mutant of a
# table (scripts/mutants.txt) to a private copy of the project, rebuilds the firmware tests
# and runs them; a mutant is killed when a test fails (or it does not compile).
# docs/MUTATION.md explains the categories, the table format and how to add a mutant.
#
#   scripts/mutate.sh [options]
#     --check          only verify that every mutant's search text occurs exactly once in the
#                      current sources (no copy, no build); exit 0 / 2
#     --list           print the mutants (id, file, description) without running
#     --only ID[,ID]   run (or check, list) only these mutants
#     --tests REGEX    CTest names to run (default '^(fw_|fwl_)')
#     --exclude REGEX  CTest names not to run (default 'fuzz|arduino_core_fresh')
#     --require PCT    exit 1 when fewer than PCT % of the mutants are killed
#     --table FILE     mutant table (default scripts/mutants.txt)
#     --rev REV        use the files of commit REV (git archive) instead of the working tree
#                      (a tree mid-edit that does not build; --check --rev REV checks REV)
#     --all-tests      run every test against every mutant (default: the quick host tests
#                      first, the PIL / long ones only for a mutant that survives them)
#     --keep           keep the temporary copy (its path is printed)
#     -h, --help
# Exit: 0 after a complete run (with --require: when the kill rate >= PCT), 1 when below
# --require, 2 on a usage error, a mutant that no longer applies (search text not found or
# ambiguous), or a run that cannot be made (the unmutated copy fails to build or its tests
# fail); 130 / 143 when interrupted (the copy is removed).
set -uo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
TABLE=$ROOT/scripts/mutants.txt
TESTS_RE='^(fw_|fwl_)'
EXCL_RE='fuzz|arduino_core_fresh'
MODE=run ONLY= REQUIRE= KEEP=0 REV= ONESTAGE=0

usage() { sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; }
die2() { echo "mutate.sh: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case $1 in
    --check) MODE=check ;;
    --list) MODE=list ;;
    --only) [ $# -ge 2 ] || die2 "--only needs ID[,ID]"; ONLY=$2; shift ;;
    --only=*) ONLY=${1#*=} ;;
    --tests) [ $# -ge 2 ] || die2 "--tests needs a REGEX"; TESTS_RE=$2; shift ;;
    --tests=*) TESTS_RE=${1#*=} ;;
    --exclude) [ $# -ge 2 ] || die2 "--exclude needs a REGEX"; EXCL_RE=$2; shift ;;
    --exclude=*) EXCL_RE=${1#*=} ;;
    --require) [ $# -ge 2 ] || die2 "--require needs PCT"; REQUIRE=$2; shift ;;
    --require=*) REQUIRE=${1#*=} ;;
    --table) [ $# -ge 2 ] || die2 "--table needs a FILE"; TABLE=$2; shift ;;
    --table=*) TABLE=${1#*=} ;;
    --rev) [ $# -ge 2 ] || die2 "--rev needs a commit"; REV=$2; shift ;;
    --rev=*) REV=${1#*=} ;;
    --keep) KEEP=1 ;;
    --all-tests) ONESTAGE=1 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "mutate.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done
if [ -n "$REQUIRE" ] && ! [[ $REQUIRE =~ ^[0-9]+([.][0-9]+)?$ ]]; then
  die2 "--require takes a percentage (0-100), not '$REQUIRE'"
fi
[ -f "$TABLE" ] || die2 "no mutant table $TABLE"
if [ -n "$REV" ]; then
  git -C "$ROOT" rev-parse --verify -q "$REV^{commit}" >/dev/null || die2 "--rev: no commit '$REV' in $ROOT"
fi

# --- the table ------------------------------------------------------------------------
# ID | FILE | DESCRIPTION | `SEARCH` | `REPLACEMENT`   (FILE relative to firmware/core/;
# inside the backquotes \n is a newline and \\ a backslash; '#' lines and blank lines skipped)
IDS=() FILES=() DESCS=() FINDS=() REPLS=()
unescape() { # $1 -> REPLY
  local s=$1
  s=${s//'\\'/$'\x01'}
  s=${s//'\n'/$'\n'}
  REPLY=${s//$'\x01'/'\'}
}
trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; REPLY=${s%"${s##*[![:space:]]}"}; }

load_table() {
  local line n=0 id file desc rest bad=0 re='^[[:space:]]*`([^`]*)`[[:space:]]*\|[[:space:]]*`([^`]*)`[[:space:]]*$'
  declare -A seen=()
  while IFS= read -r line || [ -n "$line" ]; do
    n=$((n + 1))
    trim "$line"; [ -z "$REPLY" ] && continue
    case $REPLY in \#*) continue ;; esac
    IFS='|' read -r id file desc rest <<< "$line"
    trim "$id"; id=$REPLY; trim "$file"; file=$REPLY; trim "$desc"; desc=$REPLY
    if [ -z "$id" ] || [ -z "$file" ] || [ -z "$desc" ] || ! [[ $rest =~ $re ]]; then
      echo "mutate.sh: $TABLE:$n: not 'ID | FILE | DESCRIPTION | \`SEARCH\` | \`REPLACEMENT\`'" >&2
      bad=1; continue
    fi
    if [ -n "${seen[$id]:-}" ]; then
      echo "mutate.sh: $TABLE:$n: duplicate id $id (line ${seen[$id]})" >&2; bad=1; continue
    fi
    seen[$id]=$n
    IDS+=("$id"); FILES+=("$file"); DESCS+=("$desc")
    unescape "${BASH_REMATCH[1]}"; FINDS+=("$REPLY")
    unescape "${BASH_REMATCH[2]}"; REPLS+=("$REPLY")
  done < "$TABLE"
  [ $bad = 0 ] || exit 2
}
load_table

# the selection (--only)
SEL=()
if [ -n "$ONLY" ]; then
  IFS=',' read -r -a want <<< "$ONLY"
  for w in "${want[@]}"; do
    trim "$w"; w=$REPLY; [ -z "$w" ] && continue
    found=
    for i in "${!IDS[@]}"; do [ "${IDS[$i]}" = "$w" ] && found=$i; done
    [ -n "$found" ] || die2 "--only: no mutant '$w' in $TABLE"
    SEL+=("$found")
  done
else
  SEL=("${!IDS[@]}")
fi
[ ${#SEL[@]} -gt 0 ] || die2 "no mutants selected"

if [ $MODE = list ]; then
  for i in "${SEL[@]}"; do printf '%-5s %-14s %s\n' "${IDS[$i]}" "${FILES[$i]}" "${DESCS[$i]}"; done
  echo "${#SEL[@]} mutants"
  exit 0
fi

# --- applying a mutant ------------------------------------------------------------------
# count_in FILE TEXT -> REPLY = number of (non-overlapping) occurrences
count_in() {
  local content rest
  IFS= read -r -d '' content < "$1"
  rest=${content//"$2"/}
  REPLY=$(( (${#content} - ${#rest}) / ${#2} ))
}
# check_one TREE I: 0 when mutant I applies exactly once in TREE, else prints why
check_one() {
  local f=$1/firmware/core/${FILES[$2]} id=${IDS[$2]}
  if [ ! -f "$f" ]; then
    echo "mutant $id no longer applies: no file firmware/core/${FILES[$2]}"; return 1
  fi
  if [ -z "${FINDS[$2]}" ] || [ "${FINDS[$2]}" = "${REPLS[$2]}" ]; then
    echo "mutant $id is empty: its search text is empty or equals its replacement"; return 1
  fi
  count_in "$f" "${FINDS[$2]}"
  local show=${FINDS[$2]//'\'/'\\'}
  show=${show//$'\n'/'\n'}
  case $REPLY in
    1) return 0 ;;
    0) echo "mutant $id no longer applies: snippet not found in ${FILES[$2]}: \`$show\`" ;;
    *) echo "mutant $id no longer applies: snippet ambiguous ($REPLY matches) in ${FILES[$2]}: \`$show\`" ;;
  esac
  return 1
}
check_all() { # TREE: every selected mutant; 0 when all apply
  local bad=0 i
  for i in "${SEL[@]}"; do check_one "$1" "$i" >&2 || bad=1; done
  return $bad
}
apply_one() { # TREE I
  local f=$1/firmware/core/${FILES[$2]} content
  IFS= read -r -d '' content < "$f"
  printf '%s' "${content/"${FINDS[$2]}"/"${REPLS[$2]}"}" > "$f"
}

if [ $MODE = check ]; then
  CHK=$ROOT
  if [ -n "$REV" ]; then
    CHK=$(mktemp -d "${TMPDIR:-/tmp}/chutesim-mutate-check.XXXXXX") || die2 "mktemp failed"
    trap 'rm -rf "$CHK"' EXIT
    git -C "$ROOT" archive "$REV" firmware/core | tar -C "$CHK" -xf - || die2 "git archive $REV failed"
  fi
  if check_all "$CHK"; then
    echo "mutate.sh --check: all ${#SEL[@]} mutants of $(basename "$TABLE") apply exactly once to firmware/core"
    exit 0
  fi
  echo "mutate.sh --check: the table is out of step with firmware/core (fix the anchors in $TABLE)" >&2
  exit 2
fi

# --- the run ----------------------------------------------------------------------------
command -v cmake >/dev/null && command -v ctest >/dev/null || die2 "cmake and ctest are needed"

T0=$SECONDS
WORK=
CHILD=
cleanup() {
  if [ -n "$CHILD" ]; then kill -TERM "$CHILD" 2>/dev/null; wait "$CHILD" 2>/dev/null; CHILD=; fi
  if [ -n "$WORK" ] && [ -d "$WORK" ]; then
    if [ $KEEP = 1 ]; then echo "mutate.sh: copy kept in $WORK" >&2; else rm -rf "$WORK"; fi
  fi
}
trap cleanup EXIT
trap 'echo; echo "mutate.sh: interrupted" >&2; exit 130' INT
trap 'echo "mutate.sh: terminated" >&2; exit 143' TERM
# run_bg SECONDS LOG CMD...: the command under timeout(1) (its own process group, killed
# whole at the limit), in the background so that a signal is handled at once; status 124
# on the time limit
run_bg() {
  local limit=$1 log=$2 rc; shift 2
  timeout -k 10 "$limit" "$@" > "$log" 2>&1 &
  CHILD=$!
  wait "$CHILD"; rc=$?
  CHILD=
  return $rc
}
mmss() { printf '%d:%02d' $(($1 / 60)) $(($1 % 60)); }
elapsed() { mmss $((SECONDS - T0)); }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/chutesim-mutate.XXXXXX") || die2 "mktemp failed"
SRC=$WORK/src B=$WORK/src/build LOGS=$WORK/logs
mkdir -p "$SRC" "$LOGS"

# the working tree as it is (tracked files and untracked ones not ignored, uncommitted
# changes included), without build*/ and renders/
echo "mutate.sh: copying $ROOT${REV:+ at $REV} to $SRC"
if [ -n "$REV" ]; then
  git -C "$ROOT" archive "$REV" | tar -C "$SRC" -xf - || die2 "git archive $REV failed"
  rm -rf "$SRC/renders"
elif git -C "$ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  (cd "$ROOT" && git ls-files -z -co --exclude-standard |
     while IFS= read -r -d '' f; do
       case $f in build*/*|renders/*) continue ;; esac
       [ -f "$f" ] || [ -L "$f" ] && printf '%s\0' "$f"
     done | tar --null -T - -cf -) | tar -C "$SRC" -xf - || die2 "copying the tree failed"
else
  (cd "$ROOT" && tar --exclude='./build*' --exclude=./renders --exclude=./.git -cf - .) |
    tar -C "$SRC" -xf - || die2 "copying the tree failed"
fi
# the mutants are applied to the copy: check them there too (the tree may have moved)
check_all "$SRC" || die2 "the table is out of step with firmware/core (see above; --check)"
for i in "${SEL[@]}"; do
  f=${FILES[$i]}
  [ -f "$WORK/orig/$f" ] || { mkdir -p "$(dirname "$WORK/orig/$f")"; cp "$SRC/firmware/core/$f" "$WORK/orig/$f"; }
done

echo "mutate.sh: configure ($(elapsed))"
run_bg 600 "$LOGS/configure.log" cmake -S "$SRC" -B "$B" -DCMAKE_BUILD_TYPE=Release \
  || { tail -20 "$LOGS/configure.log" >&2; die2 "cmake configure of the copy failed"; }

# the tests to run and the targets that build them: each test's executable (its first
# argument under the build tree) and the firmware images it reads
TNAMES=()
while IFS= read -r t; do TNAMES+=("$t"); done < <(
  cd "$B" && ctest -N -R "$TESTS_RE" ${EXCL_RE:+-E "$EXCL_RE"} 2>/dev/null |
    sed -n 's/^ *Test *#[0-9]*: *\([^ ]*\).*/\1/p')
[ ${#TNAMES[@]} -gt 0 ] || die2 "no CTest matches --tests '$TESTS_RE' --exclude '$EXCL_RE'"
make_help=$(cmake --build "$B" --target help 2>/dev/null | sed -n 's/^\.\.\. \([^ ]*\).*/\1/p')
TESTFILES=$(find "$B" -name CTestTestfile.cmake)
declare -A TGT_OF=()  # test -> its targets
for t in "${TNAMES[@]}"; do
  # add_test and set_tests_properties (ENVIRONMENT CHUTESIM_FW_ELF=...) of that test
  tg=
  while IFS= read -r a; do
    case $a in
      *recovery.ino.elf) x=recovery_arduino ;;
      *recovery.elf) x=recovery_avr ;;
      "$B"/*) x=$(basename "$a") ;;
      *) continue ;;
    esac
    grep -qx -- "$x" <<< "$make_help" && [[ " $tg " != *" $x "* ]] && tg+="${tg:+ }$x"
  done < <(grep -h -F "[=[$t]=]" $TESTFILES | grep -o '"[^"]*"' | tr -d '"')
  TGT_OF[$t]=$tg
done
targets_of() { # TEST... -> REPLY: their targets, each once
  local t x r=
  for t in "$@"; do for x in ${TGT_OF[$t]}; do [[ " $r " != *" $x "* ]] && r+="${r:+ }$x"; done; done
  REPLY=$r
}
targets_of "${TNAMES[@]}"; ALL_TARGETS=$REPLY
[ -n "$ALL_TARGETS" ] || die2 "no build targets found for the tests ${TNAMES[*]}"
echo "mutate.sh: tests: ${TNAMES[*]}"
echo "mutate.sh: targets: $ALL_TARGETS"

build() { # LOG TARGET...
  local log=$1; shift
  run_bg 1200 "$log" cmake --build "$B" -j2 --target "$@"
}
TEST_LIMIT=1800
# run_tests LOG TEST...: 0 all passed; else FAILED_TESTS holds "name(case,case)" of each failure
FAILED_TESTS=
run_tests() {
  local rc log=$1 re; shift
  re="^($(IFS='|'; echo "$*"))\$"
  rm -f "$B/Testing/Temporary/LastTestsFailed.log"
  run_bg "$TEST_LIMIT" "$log" ctest --test-dir "$B" -j2 --timeout "$TEST_LIMIT" -R "$re" \
    --output-on-failure; rc=$?
  FAILED_TESTS=
  [ $rc = 0 ] && return 0
  if [ $rc = 124 ] || [ $rc = 137 ]; then FAILED_TESTS="timeout"; return 1; fi
  local names n cases
  names=$(sed -n 's/^[0-9]*://p' "$B/Testing/Temporary/LastTestsFailed.log" 2>/dev/null)
  for n in $names; do
    # the failing cmocka cases of that test, from its output in the log
    cases=$(awk -v t="$n" '
      /^[0-9]+\/[0-9]+ Testing: / { cur = $3 }
      cur == t && /\[  FAILED  \] [A-Za-z_]/ && !/test\(s\)/ { sub(/.*\[  FAILED  \] /, ""); print }
    ' "$B/Testing/Temporary/LastTest.log" 2>/dev/null | sort -u | head -3 | paste -sd, -)
    FAILED_TESTS+="${FAILED_TESTS:+ }$n${cases:+($cases)}"
  done
  [ -n "$FAILED_TESTS" ] || FAILED_TESTS="ctest exit $rc"
  return 1
}

echo "mutate.sh: build of the unmutated copy ($(elapsed))"
build "$LOGS/build-base.log" $ALL_TARGETS ||
  { grep -m5 -i 'error' "$LOGS/build-base.log" >&2; die2 "the unmutated copy does not build"; }
tb=$SECONDS
if ! run_tests "$LOGS/test-base.log" "${TNAMES[@]}"; then
  die2 "the tests fail on the unmutated copy: $FAILED_TESTS (nothing to measure)"
fi
base_s=$((SECONDS - tb))
TEST_LIMIT=$((base_s * 10 + 120)) # a mutant that loops forever is killed (timeout)
echo "mutate.sh: unmutated tests pass in ${base_s} s (limit per mutant ${TEST_LIMIT} s) ($(elapsed))"

# two stages: the quick host tests first (no AVR image, < 2 s unmutated); the others (PIL,
# the Arduino image, long runs) only for a mutant that survives them (--all-tests: one stage)
S1=() S2=()
for t in "${TNAMES[@]}"; do
  secs=$(sed -n "s/^.*Test *#[0-9]*: $t \.* *Passed *\([0-9.]*\) sec.*/\1/p" "$LOGS/test-base.log" | head -1)
  if [ $ONESTAGE = 0 ] && [[ " ${TGT_OF[$t]} " != *" recovery_avr "* ]] &&
     [[ " ${TGT_OF[$t]} " != *" recovery_arduino "* ]] && awk -v s="${secs:-99}" 'BEGIN { exit !(s < 2) }'; then
    S1+=("$t")
  else
    S2+=("$t")
  fi
done
if [ ${#S1[@]} -eq 0 ]; then S1=("${S2[@]}"); S2=(); fi
targets_of "${S1[@]}"; T1=$REPLY
T2=; [ ${#S2[@]} -gt 0 ] && { targets_of "${S2[@]}"; T2=$REPLY; }
echo "mutate.sh: stage 1: ${S1[*]}"
[ ${#S2[@]} -gt 0 ] && echo "mutate.sh: stage 2 (a mutant that survives stage 1): ${S2[*]}"

N=0 K=0 SURV=()
total=${#SEL[@]}
for i in "${SEL[@]}"; do
  N=$((N + 1))
  id=${IDS[$i]} f=${FILES[$i]}
  tm=$SECONDS
  apply_one "$SRC" "$i"
  if cmp -s "$SRC/firmware/core/$f" "$WORK/orig/$f"; then die2 "mutant $id changed nothing"; fi
  verdict= why=
  if ! build "$LOGS/build-$id.log" $T1; then
    verdict="KILLED (compile)"; why=$(grep -m1 'error' "$LOGS/build-$id.log")
  elif ! run_tests "$LOGS/test-$id.log" "${S1[@]}"; then
    verdict="KILLED by $FAILED_TESTS"
  elif [ ${#S2[@]} -gt 0 ]; then
    if ! build "$LOGS/build2-$id.log" $T2; then
      verdict="KILLED (compile)"; why=$(grep -m1 'error' "$LOGS/build2-$id.log")
    elif ! run_tests "$LOGS/test2-$id.log" "${S2[@]}"; then
      verdict="KILLED by $FAILED_TESTS"
    fi
  fi
  [ "$verdict" = "KILLED by timeout" ] && verdict="KILLED (timeout)"
  if [ -z "$verdict" ]; then
    verdict=SURVIVED; SURV+=("$i")
  else
    K=$((K + 1))
  fi
  cp "$WORK/orig/$f" "$SRC/firmware/core/$f" # a new mtime: rebuilt by the next build
  printf '[%2d/%d %s] %-5s %-13s %s: %s (%ds)\n' "$N" "$total" "$(elapsed)" "$id" "$f" \
    "${DESCS[$i]}" "$verdict" $((SECONDS - tm))
  [ -n "$why" ] && echo "            ${why:0:200}"
done

echo
echo "run time $(elapsed) for $N mutants (unmutated tests ${base_s} s)"
echo "$K of $N mutants killed"
if [ ${#SURV[@]} -eq 0 ]; then
  echo "survivors: none"
else
  echo "survivors:"
  for i in "${SURV[@]}"; do echo "  ${IDS[$i]} ${FILES[$i]}: ${DESCS[$i]}"; done
fi
if [ -n "$REQUIRE" ]; then
  if awk -v k=$K -v n=$N -v p="$REQUIRE" 'BEGIN { exit !(k * 100 >= p * n) }'; then
    echo "kill rate $(awk -v k=$K -v n=$N 'BEGIN { printf "%.1f", 100 * k / n }') % >= $REQUIRE %"
    exit 0
  fi
  echo "kill rate $(awk -v k=$K -v n=$N 'BEGIN { printf "%.1f", 100 * k / n }') % < required $REQUIRE %"
  exit 1
fi
exit 0
