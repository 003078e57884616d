#!/usr/bin/env bash
# DDS Security with real certificates and real processes: a lab PKI from scripts/make-lab-pki
# (and a rogue one, with its own CAs), the daemon as 'daemon', the Release clients in each role.
# Checks: a participant without an identity, and one whose identity another CA signed, sees no
# muscle and cannot feed it EMG or command it; a viewer reads the muscle but may not write EMG
# or commands (its writers are refused, and the muscle neither pauses nor resets); an operator's
# commands reach it; the acquisition role's EMG drives the muscle; and on the loopback wire
# (a raw-socket capture) the EMG samples are in clear without security and nowhere with it.
#
#   tests/security/lab_pki_test.sh BUILD
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$1"
domain="${MYOFEM_TEST_DOMAIN:-74}"
work="$(mktemp -d)"
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null; rm -rf "$work"' EXIT
"$root/scripts/make-lab-pki" "$work/lab" >/dev/null
"$root/scripts/make-lab-pki" "$work/rogue" viewer:viewer acquisition:acquisition \
  operator:operator >/dev/null
wire="$root/tests/security/wire_capture.py"
python3 "$wire" write-emg "$work/pattern.csv" 10 2000

failures=0
check() {  # WHAT COMMAND...: passes when COMMAND succeeds
  local what="$1"
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
monitor() {  # CONFIG: one snapshot of the domain as that participant (exit 1: no muscle)
  local cfg=()
  [ -z "$1" ] || cfg=(--dds-config "$1")
  timeout 30 "$build/clients/myofem-monitor" --domain-id "$domain" "${cfg[@]}" --once --wait 5
}
state_of_paper() {  # the muscle's state as the lab's viewer sees it
  monitor "$work/lab/viewer/cyclonedds.xml" 2>/dev/null | awk '$1 == "paper" { print $2 }'
}
replay() {  # CONFIG SECONDS [CSV]: the bundled recording (or CSV) as that participant
  local cfg=()
  [ -z "$1" ] || cfg=(--dds-config "$1")
  timeout 30 "$build/clients/myofem-replay" --domain-id "$domain" "${cfg[@]}" \
    --emg "${3:-$root/data/emg/sample_emg.csv}" --stream emg0 --duration "$2" --wait 3 \
    >/dev/null 2>&1
}
command() {  # CONFIG CLIENT COMMAND: myofem-command to the paper muscle as that participant
  timeout 30 "$build/clients/myofem-command" --domain-id "$domain" --dds-config "$1" \
    --client "$2" --wait 3 paper "$3" 2>&1
}
refused_by_security() {  # CONFIG CLIENT COMMAND: its writer refused, exit 1
  local out rc=0
  out="$(command "$@")" || rc=$?
  [ "$rc" -eq 1 ] && [[ "$out" == *"Not Allowed By Security"* ]]
}
unanswered() {  # CONFIG CLIENT COMMAND: no daemon in sight, exit 2
  local rc=0
  command "$@" >/dev/null || rc=$?
  [ "$rc" -eq 2 ]
}
daemon_never_heard() {  # CLIENT: no command of CLIENT's in the daemon's log
  ! grep -q "from '$1'" "$work/daemon.log"
}
pattern_runs_on_wire() {  # CAPTURE: the pattern's float32 runs the capture holds in clear
  python3 "$wire" count "$1" "$work/pattern.csv"
}
sees_no_muscle() { ! monitor "$1" >/dev/null 2>&1; }
writer_refused() {  # CONFIG: myofem-replay exits 1 naming security
  local out
  out="$(timeout 30 "$build/clients/myofem-replay" --domain-id "$domain" --dds-config "$1" \
    --emg "$root/data/emg/sample_emg.csv" --stream emg0 --duration 1 --wait 1 2>&1)" && return 1
  [[ "$out" == *"Not Allowed By Security"* ]]
}

# Without security, the EMG samples travel in clear: a recorder reads the pattern's stream.
capture_domain=$((domain + 1))
timeout 30 "$build/clients/myofem-record" --domain-id "$capture_domain" --out "$work/clear.db" \
  --emg emg0 --duration 7 >/dev/null 2>&1 &
sleep 1
python3 "$wire" capture "$work/clear.cap" 4 "$capture_domain" >/dev/null &
capture=$!
timeout 30 "$build/clients/myofem-replay" --domain-id "$capture_domain" \
  --emg "$work/pattern.csv" --stream emg0 --duration 5 --wait 3 >/dev/null 2>&1 || true
can_capture=1
wait "$capture" || can_capture=0  # 77: no raw socket (not root)
if [ "$can_capture" -eq 1 ]; then
  clear_runs="$(pattern_runs_on_wire "$work/clear.cap")"
  check "without security the capture holds the EMG in clear ($clear_runs runs of 4 samples)" \
    test "$clear_runs" -gt 100
else
  echo "SKIP the wire captures: a raw socket needs root or CAP_NET_RAW"
fi
wait

"$build/server/myofemd/myofemd" run --config "$root/config/myofemd.yaml" --domain-id "$domain" \
  --dds-config "$work/lab/daemon/cyclonedds.xml" --log-level info >"$work/daemon.log" 2>&1 &
daemon=$!
sleep 2

check "the lab's viewer sees the muscle" test -n "$(state_of_paper)"
check "a participant without an identity sees no muscle" sees_no_muscle ""
check "a viewer of another CA sees no muscle" sees_no_muscle "$work/rogue/viewer/cyclonedds.xml"

replay "" 3 || true
check "EMG without an identity does not reach the muscle" test "$(state_of_paper)" != running
replay "$work/rogue/acquisition/cyclonedds.xml" 3 || true
check "EMG from another CA's acquisition does not reach the muscle" \
  test "$(state_of_paper)" != running
check "the lab's viewer may not write EMG (its writer is refused)" \
  writer_refused "$work/lab/viewer/cyclonedds.xml"

check "another CA's operator gets no answer" \
  unanswered "$work/rogue/operator/cyclonedds.xml" rogue-operator reset
check "a command without an identity gets no answer" unanswered "" anonymous reset

python3 "$wire" capture "$work/secure.cap" 5 "$domain" >/dev/null &
capture=$!
replay "$work/lab/acquisition/cyclonedds.xml" 8 "$work/pattern.csv" &
emg=$!
sleep 4
check "the lab's acquisition drives the muscle" test "$(state_of_paper)" = running
check "the lab's viewer may not RESET (its writer is refused)" \
  refused_by_security "$work/lab/viewer/cyclonedds.xml" lab-viewer reset
check "the lab's viewer may not PAUSE" \
  refused_by_security "$work/lab/viewer/cyclonedds.xml" lab-viewer pause
check "and the muscle runs on" test "$(state_of_paper)" = running
if wait "$capture"; then
  secure_runs="$(pattern_runs_on_wire "$work/secure.cap")"
  secure_bytes="$(stat -c %s "$work/secure.cap")"
  check "the secure capture holds the domain's traffic ($secure_bytes bytes)" \
    test "$secure_bytes" -gt 100000
  check "with security the capture holds none of the EMG ($secure_runs runs)" \
    test "$secure_runs" -eq 0
fi
check "the lab's operator may PAUSE" \
  command "$work/lab/operator/cyclonedds.xml" lab-operator pause
check "and the muscle pauses" test "$(state_of_paper)" = paused
check "the lab's operator may RESUME" \
  command "$work/lab/operator/cyclonedds.xml" lab-operator resume
wait "$emg" || true
check "the lab's operator may RESET" \
  command "$work/lab/operator/cyclonedds.xml" lab-operator reset
check "the daemon's log names the operator's commands" \
  test "$(grep -c "from 'lab-operator'" "$work/daemon.log")" -eq 3
for client in lab-viewer rogue-operator anonymous; do
  check "no command of $client's reached the daemon" daemon_never_heard "$client"
done

kill -TERM "$daemon"
check "myofemd exits 0 on SIGTERM" wait "$daemon"

# A driven muscle under security: the acquisition role writes its motion, the daemon reads it;
# a viewer may not write it.
"$build/server/myofemd/myofemd" run --config "$root/config/myofemd-driven.yaml" \
  --domain-id "$domain" --dds-config "$work/lab/daemon/cyclonedds.xml" --log-level info \
  >"$work/driven.log" 2>&1 &
daemon=$!
sleep 2
motion_replay() {  # CONFIG: 3 s of the bundled EMG and its length cycle as that participant
  timeout 30 "$build/clients/myofem-replay" --domain-id "$domain" --dds-config "$1" \
    --emg "$root/data/emg/sample_emg.csv" --stream emg0 --duration 3 --wait 5 \
    --motion "$root/data/motion/sample_mtu_length.csv" --muscle paper 2>&1
}
motion_refused() {  # CONFIG: its motion writer refused, exit 1
  local out
  out="$(motion_replay "$1")" && return 1
  [[ "$out" == *"Not Allowed By Security"* ]]
}
motion_frames() {  # the driven muscle's motion frames accepted, as the lab's viewer sees them
  monitor "$work/lab/viewer/cyclonedds.xml" 2>/dev/null |
    sed -n 's/.*motion frames \([0-9]*\), rejected: none, steps held \([0-9]*\).*/\1 \2/p'
}
check "the lab's viewer may not write motion (its writer is refused)" \
  motion_refused "$work/lab/viewer/cyclonedds.xml"
check "the lab's acquisition replays EMG and motion" motion_replay "$work/lab/acquisition/cyclonedds.xml"
read -r frames held <<<"$(motion_frames) "
check "the daemon read its motion (${frames:-no} frames, ${held:-?} steps held)" \
  test "${frames:-0}" -ge 290 -a "${held:-1}" -eq 0
kill -TERM "$daemon"
check "myofemd exits 0 on SIGTERM" wait "$daemon"
[ "$failures" -eq 0 ] || { echo "daemon log:"; tail -20 "$work/daemon.log"; exit 1; }
echo "all checks passed"
