#!/usr/bin/env bash
# The 2-hour loiter of issue 13: Slybird circling home (guidance.loiter_radius_m) at 80 m in an
# 8 m/s wind with moderate turbulence, firmware in the loop; reports the largest distance from
# home (geofence 300 m), the altitude error and whether anything deployed.
#   scripts/loiter_2h.sh [--firmware sil|pil|none] [--seconds S] [--chutesim PATH]
# exit 0: inside the geofence and no deployment; 1 otherwise; 2 on a run error.
# The Slybird's 5 Ah pack lasts ~15 min in this loiter: the run gives it a 100 Ah full pack
# (an endurance stand-in) so that the guidance, not the battery, is what is measured.
set -u
fw=sil; secs=7200; chutesim=${CHUTESIM:-build/chutesim}
while [ $# -gt 0 ]; do
  case "$1" in
    --firmware) fw=$2; shift 2;;
    --seconds) secs=$2; shift 2;;
    --chutesim) chutesim=$2; shift 2;;
    *) echo "loiter_2h.sh: unknown argument $1" >&2; exit 2;;
  esac
done
out=$(mktemp -d /tmp/loiter_2h.XXXXXX)
"$chutesim" run models/slybird.ini --firmware "$fw" --out "$out" --force \
  --set scenario.flight_state=loiter --set scenario.failure=none --set scenario.altitude_m=80 \
  --set scenario.duration_s="$secs" --set scenario.deploy_time_s=36000 \
  --set wind.speed_mps=8 --set wind.direction_deg=250 --set wind.turbulence=moderate \
  --set uav.battery_capacity_Ah=100 --set uav.battery_soc=1 --set sim.log_hz=5 >"$out/log.txt" 2>&1 || { cat "$out/log.txt" >&2; exit 2; }
python3 - "$out" "$secs" "$fw" <<'PY'
import csv, json, math, sys
d, secs, fw = sys.argv[1], float(sys.argv[2]), sys.argv[3]
s = json.load(open(d + "/summary.json"))
rmax = emax = es = 0.0; n = 0
for row in csv.DictReader(open(d + "/trajectory.csv")):
    t = float(row["t_s"]); r = math.hypot(float(row["x_m"]), float(row["y_m"]))
    rmax = max(rmax, r)
    if t > 60:
        e = float(row["z_m"]) - 80; emax = max(emax, abs(e)); es += e * e; n += 1
print("loiter %.0f s (firmware %s), 8 m/s wind, moderate turbulence: max radius %.1f m (fence 300), "
      "altitude error max %.1f m rms %.2f m, deployed %s (%s), status %s" %
      (secs, fw, rmax, emax, math.sqrt(es / max(n, 1)), s["deployed"], s["deploy_trigger"], s["status"]))
sys.exit(0 if rmax < 300 and not s["deployed"] and s["status"] == "ok" else 1)
PY
rc=$?
rm -rf "$out"
exit $rc
