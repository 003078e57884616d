#!/usr/bin/env bash
# The limb's step live: myofemd hosting config/myofemd-limb.yaml (two paper muscles of 7128
# tets, 61 fibres each) at STEP_S, fed by myofem-replay of the bundled 15 s two-channel EMG at
# its own pace, recorded by myofem-record; then, from the recording, the median and the 99th
# percentile of the step's compute time (MuscleState_.step_compute_us: the whole limb's step,
# both muscles), the arrival-to-publish latency, the deadline misses, and whether the run kept
# up (the states' count against the stream's steps). One run per thread count (limbs[].threads:
# 1, both muscles on the step thread; 2, one muscle per core).
#
#   bench/limb_live.sh BUILD [STEP_S] [DOMAIN]
set -euo pipefail
build="$(cd "$1" && pwd)"
step="${2:-0.005}"
domain="${3:-70}"
root="$(cd "$(dirname "$0")/.." && pwd)"
command -v sqlite3 >/dev/null || { echo "needs sqlite3 (Debian: apt-get install sqlite3)"; exit 2; }
work="$(mktemp -d)"
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
sed "s|simulation: paper.yaml|simulation: $root/config/paper.yaml|" "$root/config/limb-paper.yaml" \
  >"$work/limb.yaml"
for threads in 1 2; do
  sed -e "s|domain_id: 0|domain_id: $domain|" \
      -e "s|config: cyclonedds-loopback.xml|config: $root/config/cyclonedds-loopback.xml|" \
      -e "s|limb: limb-paper.yaml|limb: $work/limb.yaml|" -e "s|\.\./data/|$root/data/|" \
      -e "s|step_s: [0-9.]*|step_s: $step\n    threads: $threads|" \
      "$root/config/myofemd-limb.yaml" >"$work/myofemd.yaml"
  "$build/server/myofemd/myofemd" run --config "$work/myofemd.yaml" >"$work/myofemd.log" 2>&1 &
  daemon=$!
  rm -f "$work/run.db"
  "$build/clients/myofem-record" --out "$work/run.db" --muscle flexor --limb paper_pair \
    --emg emg0 --domain-id "$domain" >"$work/record.log" 2>&1 &
  recorder=$!
  "$build/clients/myofem-replay" --emg "$root/data/emg/agonist_antagonist.csv" --stream emg0 \
    --frame-samples 20 --domain-id "$domain" --readers 2 --wait 60 >"$work/replay.log"
  sleep 1
  kill -TERM "$recorder"; wait "$recorder" || true
  kill -TERM "$daemon"; wait "$daemon" || true
  # The stream's steps alone (the daemon steps on the wall clock once it is over).
  last=$(awk -v h="$step" 'BEGIN { printf "%.0f", 15 / h * 1e9 * h }')
  q() { sqlite3 "$work/run.db" "$1"; }
  states="SELECT step_compute_us, latency_us FROM muscle_state WHERE sim_time_ns <= $last"
  n=$(q "SELECT COUNT(*) FROM ($states)")
  pct() { q "SELECT $1 FROM ($states) ORDER BY $1 LIMIT 1 OFFSET CAST($2 * ($n - 1) AS INTEGER)"; }
  misses=$(q "SELECT MAX(deadline_misses) FROM server_status")
  printf 'threads %s, step %s s: %s steps recorded of %s; step compute median %.0f us, p99 %.0f us; latency median %.0f us, p99 %.0f us; deadline misses %s\n' \
    "$threads" "$step" "$n" "$(awk -v h="$step" 'BEGIN { printf "%d", 15 / h }')" \
    "$(pct step_compute_us 0.5)" "$(pct step_compute_us 0.99)" "$(pct latency_us 0.5)" \
    "$(pct latency_us 0.99)" "${misses:-0}"
done
