#!/usr/bin/env bash
# Issue 24: the second hardening pass, end to end. Every bad input exits 2 with a message
# and writes nothing; --force never deletes a file, a symlink's target or an input's
# directory; the option parser is one for every command (flags take no value, --opt=value
# and --opt value alike, a missing value named, no argument limit, extra words refused).
. "$(dirname "$0")/lib.sh" "$@"
# expect_msg RC NEEDLE WHAT COMMAND...: exit RC and NEEDLE in stderr
expect_msg() {
  local want=$1 needle=$2 what=$3; shift 3
  "$@" >"$T/out" 2>"$T/err"; local rc=$?
  if [ $rc -eq "$want" ] && grep -qF -- "$needle" "$T/err"; then ok
  else bad "$what: rc=$rc want $want, wanted '$needle' in: $(head -c 400 "$T/err")"; fi
}
RUN2="run --dynamics 2dof --firmware none"

# ---- item 3: flags take no value; --opt=value for every option
mkdir -p "$T/keep" && echo precious > "$T/keep/notes.txt"
for f in "--force=no" "--force=0" "--force=" "--json=0" "--render=1" "--video=no"; do
  # shellcheck disable=SC2086
  expect_msg 2 "takes no value" "run $f" "$CS" $RUN2 --out "$T/keep" "$f"
done
expect_msg 2 "option --force takes no value" "montecarlo --force=no" "$CS" montecarlo --samples 1 --out "$T/keep" --force=no
expect_msg 2 "option --force takes no value" "sweep --force=0" "$CS" sweep --grid wind.speed_mps=0:1:1 --out "$T/keep" --force=0
expect_msg 2 "option --json takes no value" "params --json" "$CS" scenarios --json=0 --out "$T/keep"
[ -f "$T/keep/notes.txt" ] && ok || bad "a --force=x deleted the user's directory"

# ---- item 15: loose numbers refused like the model reader refuses them
for v in 0x10 " 5" "5 " 5. 1e3 "" nan -1 2147483648 ; do
  expect_msg 2 "--seed" "--seed '$v'" "$CS" $RUN2 --out "$T/n" --seed "$v"
done
for v in 0x40 " 64" 64.0 15 8193 1e2; do
  expect_msg 2 "--width" "--width '$v'" "$CS" $RUN2 --render --out "$T/n" --width "$v"
done
expect_msg 2 "hexadecimal" "--samples 0x10" "$CS" montecarlo --samples 0x10 --out "$T/n"
expect_msg 2 "--jobs" "--jobs ' 2'" "$CS" montecarlo --jobs " 2" --out "$T/n"
expect_msg 2 "--fps" "--fps 0x1e" "$CS" render "$T/n" --fps 0x1e
[ ! -e "$T/n" ] && ok || bad "a refused number wrote $T/n"

# ---- item 16: render options: --camera=ground, missing values, no argument limit
expect_msg 2 "option --camera needs a value" "render --camera" "$CS" render "$T/none" --camera
expect_msg 2 "option --width needs a value" "render --width" "$CS" render "$T/none" --width
expect_msg 2 "option --width needs a value (got the option '--force'" "render --width --force" "$CS" render "$T/none" --width --force
expect_msg 2 "--camera top: unknown (allowed: chase|ground)" "render --camera=top" "$CS" render "$T/none" --camera=top
expect_msg 2 "No such file" "render --camera=ground parses" "$CS" render "$T/none" --camera=ground
grep -q "unknown option" "$T/err" && bad "--camera=ground unknown" || ok
args=(); for i in $(seq 130); do args+=(--force); done
expect_msg 2 "--width 0" "130 x --force then --width 0" "$CS" render "$T/none" "${args[@]}" --width 0
expect_msg 2 "option --out needs a value" "run --out" "$CS" $RUN2 --out

# ---- item 17: render options without --render; --version extra
expect_msg 2 "--width needs --render" "run --width" "$CS" $RUN2 --out "$T/n" --width 320
expect_msg 2 "--fps needs --render" "run --fps" "$CS" $RUN2 --out "$T/n" --fps 10
expect_msg 2 "--video needs --render" "compare --video" "$CS" compare --out "$T/n" --video
expect_msg 2 "takes no argument" "--version extra" "$CS" --version extra
expect_msg 2 "takes no argument" "--help extra" "$CS" --help extra
expect_rc 0 "--version" "$CS" --version
[ ! -e "$T/n" ] && ok || bad "a refused option wrote $T/n"

# ---- item 6 and 20: a matrix that is not a regular file never blocks
mkfifo "$T/fifo"
expect_msg 2 "is a FIFO" "scenarios --matrix FIFO" timeout 20 "$CS" scenarios --matrix "$T/fifo" --out "$T/s"
expect_msg 2 "is a character device" "scenarios --matrix /dev/zero" timeout 20 "$CS" scenarios --matrix /dev/zero --out "$T/s"
expect_msg 2 "is a directory" "scenarios --matrix DIR" "$CS" scenarios --matrix "$T" --out "$T/s"
[ ! -e "$T/s" ] && ok || bad "a refused matrix wrote $T/s"

# ---- item 13: montecarlo and sweep apply every --set together, as run does
TBL="--set parachute.alpha_deg=0,90 --set parachute.cd_table=1,0.25 --set parachute.cm_table=0,-0.2
  --set parachute.ct_table=0.8,0 --set parachute.cn_table=0,0.3"
# shellcheck disable=SC2086
expect_rc 0 "run with resized tables" "$CS" $RUN2 $TBL --out "$T/t13r"
# shellcheck disable=SC2086
expect_rc 0 "montecarlo with resized tables" "$CS" montecarlo --samples 2 --jobs 1 --firmware none $TBL --out "$T/t13m"
# shellcheck disable=SC2086
expect_rc 0 "sweep with resized tables" "$CS" sweep --grid wind.speed_mps=0:1:1 --jobs 1 --firmware none $TBL --out "$T/t13s"
finish test_hostile
