# The shell tests' shared preamble, sourced (bash) by tests/test_cli.sh, test_cli_robust.sh
# and tests/batch/test_batch_cli.sh right after their header comment:
#   . "$(dirname "$0")/lib.sh" "$@"      (tests/batch: "$(dirname "$0")/../lib.sh")
# Sets CS (the chutesim under test: the test's first argument, default build/chutesim) and T
# (a scratch directory, removed on exit); counts checks with ok / bad (bad prints FAIL: and
# its message); expect_rc RC WHAT COMMAND... runs COMMAND with stdout in $T/out and stderr in
# $T/err and counts whether it exited RC (a failure quotes the first $CS_ERR_CHARS
# characters of stderr, 300 unless the test sets it first); finish [NAME] prints the counts
# and is the test's last command (its status: 0 only with no failure).
set -u
CS=${1:-build/chutesim}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
CS_ERR_CHARS=${CS_ERR_CHARS:-300}
ok() { pass=$((pass+1)); }
bad() { echo "FAIL: $*"; fail=$((fail+1)); }
expect_rc() { # rc description command...
  local want=$1 what=$2; shift 2
  "$@" >"$T/out" 2>"$T/err"; local rc=$?
  if [ $rc -eq "$want" ]; then ok; else bad "$what: rc=$rc want $want; stderr: $(head -c "$CS_ERR_CHARS" "$T/err")"; fi
}
finish() { # [name]
  echo "${1:+$1: }$pass passed, $fail failed"
  [ $fail -eq 0 ]
}
