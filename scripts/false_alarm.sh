#!/usr/bin/env bash
# False-alarm campaign (issue 13 item 5): many hours of nominal flight with the recovery
# firmware in the loop, counting deployments. Every flight is a loiter or a waypoint mission
# (turns, climbs and descents between 60 and 100 m) under L1/TECS guidance, in wind 0-8 m/s
# with light or moderate Dryden turbulence, a (1-cos) gust, sensor noise and GPS dropouts;
# every third flight starts from a hand launch. Nothing fails: any deployment is a false alarm.
# The Slybird's 5 Ah 3S pack lasts ~12 min in a turbulent loiter (~25 A), after which the
# firmware rightly deploys on its battery trigger; the flights therefore carry a full 100 Ah
# pack (an endurance stand-in: what is tested is the flight, turbulence and sensors, not the
# end of the charge; the battery trigger stays live and sees the sag I R under load).
#
#   scripts/false_alarm.sh [--hours H] [--flight-s S] [--firmware sil|pil] [--jobs J]
#                          [--chutesim PATH] [--model FILE] [--out DIR] [--seed N]
# Defaults: 10 h of SIL in flights of 900 s, 1 job. Prints one line per flight and a
# summary; exit status 0 with zero deployments, 1 with any, 2 on a usage or run error.
# Rerun after a firmware change with the same arguments: the flights are reproducible
# (seed per flight = base seed + index).
set -u
hours=10; flight_s=900; fw=sil; jobs=1; seed=1
chutesim=${CHUTESIM:-build/chutesim}; model=models/slybird.ini; out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --hours) hours=$2; shift 2;;
    --flight-s) flight_s=$2; shift 2;;
    --firmware) fw=$2; shift 2;;
    --jobs) jobs=$2; shift 2;;
    --chutesim) chutesim=$2; shift 2;;
    --model) model=$2; shift 2;;
    --out) out=$2; shift 2;;
    --seed) seed=$2; shift 2;;
    -h|--help) sed -n '2,15p' "$0"; exit 0;;
    *) echo "false_alarm.sh: unknown argument $1 (see --help)" >&2; exit 2;;
  esac
done
[ -x "$chutesim" ] || { echo "false_alarm.sh: $chutesim not found (build first or --chutesim)" >&2; exit 2; }
[ -f "$model" ] || { echo "false_alarm.sh: model $model not found" >&2; exit 2; }
case "$fw" in sil|pil) ;; *) echo "false_alarm.sh: --firmware sil|pil" >&2; exit 2;; esac
n=$(awk -v h="$hours" -v s="$flight_s" 'BEGIN { n = int(h * 3600 / s + 0.999); print n < 1 ? 1 : n }')
[ -n "$out" ] || out=$(mktemp -d /tmp/false_alarm.XXXXXX)
mkdir -p "$out"

flight() { # index -> one result line "i kind wind turb deployed trigger status max_r_m"
  local i=$1 kind turb wind dir gust gt start d
  if [ $((i % 2)) -eq 0 ]; then kind=loiter; else kind=mission; fi
  if [ $((i % 3)) -eq 1 ]; then turb=light; else turb=moderate; fi
  if [ $((i % 3)) -eq 2 ]; then start=hand_launch; else start=airborne; fi
  wind=$(( (i * 5) % 9 )); dir=$(( (i * 47) % 360 )); gust=$(( 2 + i % 4 ))
  gt=$(( 60 + (i * 137) % (flight_s > 120 ? flight_s - 100 : 20) ))
  d="$out/f$i"
  "$chutesim" run "$model" --firmware "$fw" --out "$d" --seed $((seed + i)) \
    --set scenario.flight_state=$kind --set scenario.failure=none \
    --set scenario.duration_s="$flight_s" --set scenario.altitude_m=80 \
    --set scenario.deploy_time_s=36000 --set guidance.start=$start \
    --set wind.speed_mps=$wind --set wind.direction_deg=$dir --set wind.turbulence=$turb \
    --set wind.gust_mps=$gust --set wind.gust_start_s=$gt --set wind.gust_duration_s=3 \
    --set sensors.gps_dropout_prob=0.02 --set uav.battery_capacity_Ah=100 --set uav.battery_soc=1 --set sim.log_hz=1 >"$d.log" 2>&1
  local rc=$?
  python3 - "$d" "$i" "$kind" "$wind" "$turb" "$start" "$rc" <<'PY'
import json, sys, csv, math
d, i, kind, wind, turb, start, rc = sys.argv[1:]
try:
    s = json.load(open(d + "/summary.json"))
    rmax = 0.0
    with open(d + "/trajectory.csv") as f:
        r = csv.DictReader(f)
        for row in r:
            rmax = max(rmax, math.hypot(float(row["x_m"]), float(row["y_m"])))
    # a touchdown without a deployment is a crash: not a nominal flight, and its hours do not count
    out = "deployed" if s["deployed"] else "crashed" if s.get("landed") else "quiet"
    print(i, kind, start, wind, turb, out, s["deploy_trigger"], s["status"], "%.0f" % rmax, rc,
          "%.1f" % float(s.get("sim_time_s") or 0))
except Exception as e:
    print(i, kind, start, wind, turb, "error", "-", "error:%s" % e, "-", rc)
PY
  rm -rf "$d" "$d.log"
}
export -f flight
export out fw flight_s seed chutesim model

echo "# false-alarm campaign: $n flights x $flight_s s = $(awk -v n=$n -v s=$flight_s 'BEGIN{printf "%.2f", n*s/3600}') h, firmware $fw, model $model"
echo "# i kind start wind_mps turbulence outcome trigger status max_radius_m rc sim_s"
seq 0 $((n - 1)) | xargs -P "$jobs" -I{} bash -c 'flight {}' | tee "$out/results.txt"
dep=$(grep -c ' deployed ' "$out/results.txt")
err=$(grep -c ' error ' "$out/results.txt")
fence=$(awk '$9 != "-" && $9 + 0 > 300 { c++ } END { print c + 0 }' "$out/results.txt")
crash=$(grep -c ' crashed ' "$out/results.txt")
flown=$(awk '$6 == "quiet" { s += $11 } END { printf "%.2f", s / 3600 }' "$out/results.txt")
echo "# summary: $n flights, $flown h of nominal flight counted (quiet flights), firmware $fw: $dep deployments, $crash crashes, $fence flights beyond 300 m, $err errors"
[ "$err" -eq 0 ] || exit 2
[ "$dep" -eq 0 ] && [ "$fence" -eq 0 ] && [ "$crash" -eq 0 ] || exit 1
exit 0
