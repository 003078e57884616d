#!/usr/bin/env bash
# The daemon's threads under ThreadSanitizer, for real: a TSan-built myofemd (reception, step
# loop and publisher threads per muscle, one refresh thread) and two TSan-built myofem-record,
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

"$tsan/server/myofemd/myofemd" run --config "$root/config/myofemd-driven.yaml" --domain-id "$domain" \
  --log-level warn &
daemon=$!
"$tsan/clients/myofem-record" --domain-id "$domain" --out "$work/run.db" --muscle paper \
  --duration "$((seconds + 4))" &
recorder=$!
"$tsan/clients/myofem-record" --domain-id "$domain" --out "$work/all.db" --all \
  --duration "$((seconds + 4))" &
all_recorder=$!
sleep 2
"$release/clients/myofem-replay" --domain-id "$domain" --emg "$root/data/emg/sample_emg.csv" \
  --stream emg0 --duration "$seconds" --wait 10 \
  --motion "$root/data/motion/sample_mtu_length.csv" --muscle paper >/dev/null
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
echo "tsan: no reports; the recording holds $states states and $motion motion frames, the" \
  "--all one $all_states states and $all_emg EMG frames"
[ "$states" -gt 0 ] && [ "$motion" -gt 0 ] && [ "$all_states" -gt 0 ] && [ "$all_emg" -gt 0 ]
