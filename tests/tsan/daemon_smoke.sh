#!/usr/bin/env bash
# The daemon's threads under ThreadSanitizer, for real: a TSan-built myofemd (reception, step
# loop and publisher threads per host, one refresh thread) hosting a driven muscle and a limb of
# two muscles stepped one per thread (config/limb-paper.yaml on its own two-channel stream, the
# joint's state beside each muscle's), and two TSan-built myofem-record,
# one of --muscle and one of --all (whose reader thread subscribes as daemons announce
# muscles, while the main thread commits), driven by the
# bundled recording and length cycle from the Release myofem-replay over loopback DDS (the
# paper muscle with its insertion driven, config/myofemd-driven.yaml: the EMG and the motion
# queues both cross threads). Passes when both exit cleanly with no TSan report and the
# recordings hold the muscle's states and motion frames. TSan makes a step ~10x slower, so the
# daemon falls behind real time (deterministic, it skips nothing and catches up after the replay;
# frames past its queue are refused, counted): what is checked here is the threads'
# synchronisation, not the timing.
#
#   tests/tsan/daemon_smoke.sh TSAN_BUILD RELEASE_BUILD [SECONDS]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
tsan="$1" release="$2" seconds="${3:-15}"
domain="${MYOFEM_TEST_DOMAIN:-61}"
work="$(mktemp -d)"
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export TSAN_OPTIONS="halt_on_error=0 exitcode=66 report_signal_unsafe=0 \
suppressions=$root/tests/tsan/suppressions.txt log_path=$work/tsan"

# config/myofemd-driven.yaml's muscle, and the paper pair as a limb on stream "pair".
sed "s|simulation: paper.yaml|simulation: $root/config/paper.yaml|" "$root/config/limb-paper.yaml" \
  >"$work/limb.yaml"
sed -e "s|simulation: paper-driven.yaml|simulation: $root/config/paper-driven.yaml|" \
    -e "s|config: cyclonedds-loopback.xml|config: $root/config/cyclonedds-loopback.xml|" \
    -e "s|\.\./data/|$root/data/|" "$root/config/myofemd-driven.yaml" >"$work/myofemd.yaml"
printf '%s\n' "limbs:" "  - limb: $work/limb.yaml" "    emg_stream: pair" \
  "    channels: [emg1, emg2]" "    step_s: 0.005" "    threads: 2" \
  "    mvc_calibration: $root/data/emg/agonist_antagonist.csv" >>"$work/myofemd.yaml"
"$tsan/server/myofemd/myofemd" run --config "$work/myofemd.yaml" --domain-id "$domain" \
  --log-level warn &
daemon=$!
"$tsan/clients/myofem-record" --domain-id "$domain" --out "$work/run.db" --muscle paper \
  --duration "$((seconds + 4))" &
recorder=$!
"$tsan/clients/myofem-record" --domain-id "$domain" --out "$work/all.db" --all \
  --duration "$((seconds + 4))" &
all_recorder=$!
sleep 2
"$release/clients/myofem-replay" --domain-id "$domain" \
  --emg "$root/data/emg/agonist_antagonist.csv" --stream pair --duration "$seconds" --wait 10 \
  >/dev/null &
pair=$!
"$release/clients/myofem-replay" --domain-id "$domain" --emg "$root/data/emg/sample_emg.csv" \
  --stream emg0 --duration "$seconds" --wait 10 \
  --motion "$root/data/motion/sample_mtu_length.csv" --muscle paper >/dev/null
wait "$pair"
wait "$recorder" || { echo "tsan: myofem-record exited $?"; cat "$work"/tsan* 2>/dev/null; exit 1; }
wait "$all_recorder" || {
  echo "tsan: myofem-record --all exited $?"
  cat "$work"/tsan* 2>/dev/null
  exit 1
}
kill -TERM "$daemon"
status=0
wait "$daemon" || status=$?
if ls "$work"/tsan* >/dev/null 2>&1; then
  echo "tsan: ThreadSanitizer reports:"
  cat "$work"/tsan*
  exit 1
fi
[ "$status" -eq 0 ] || { echo "tsan: myofemd exited $status"; exit 1; }
states=$(sqlite3 "$work/run.db" "select count(*) from muscle_state;")
motion=$(sqlite3 "$work/run.db" "select count(*) from motion_frame;")
all_states=$(sqlite3 "$work/all.db" "select count(*) from muscle_state;")
all_emg=$(sqlite3 "$work/all.db" "select count(*) from emg_frame;")
all_joint=$(sqlite3 "$work/all.db" "select count(*) from joint_state;")
echo "tsan: no reports; the recording holds $states states and $motion motion frames, the" \
  "--all one $all_states states, $all_emg EMG frames and $all_joint joint states"
[ "$states" -gt 0 ] && [ "$motion" -gt 0 ] && [ "$all_states" -gt 0 ] && [ "$all_emg" -gt 0 ] &&
  [ "$all_joint" -gt 0 ]
