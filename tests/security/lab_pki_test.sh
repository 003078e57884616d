#!/usr/bin/env bash
# DDS Security with real certificates and real processes: a lab PKI from scripts/make-lab-pki
# (and a rogue one, with its own CAs), the daemon as 'daemon', the Release clients in each role.
# Checks: a participant without an identity, and one whose identity another CA signed, sees no
# muscle and cannot feed it EMG; a viewer reads the muscle but may not write EMG (its writer is
# refused); the acquisition role's EMG drives the muscle.
#
#   tests/security/lab_pki_test.sh BUILD
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$1"
domain="${MYOFEM_TEST_DOMAIN:-74}"
work="$(mktemp -d)"
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null; rm -rf "$work"' EXIT
"$root/scripts/make-lab-pki" "$work/lab" >/dev/null
"$root/scripts/make-lab-pki" "$work/rogue" viewer:viewer acquisition:acquisition >/dev/null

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
replay() {  # CONFIG SECONDS: the bundled recording as that participant
  local cfg=()
  [ -z "$1" ] || cfg=(--dds-config "$1")
  timeout 30 "$build/clients/myofem-replay" --domain-id "$domain" "${cfg[@]}" \
    --emg "$root/data/emg/sample_emg.csv" --stream emg0 --duration "$2" --wait 3 >/dev/null 2>&1
}
sees_no_muscle() { ! monitor "$1" >/dev/null 2>&1; }
writer_refused() {  # CONFIG: myofem-replay exits 1 naming security
  local out
  out="$(timeout 30 "$build/clients/myofem-replay" --domain-id "$domain" --dds-config "$1" \
    --emg "$root/data/emg/sample_emg.csv" --stream emg0 --duration 1 --wait 1 2>&1)" && return 1
  [[ "$out" == *"Not Allowed By Security"* ]]
}

"$build/server/myofemd/myofemd" run --config "$root/config/myofemd.yaml" --domain-id "$domain" \
  --dds-config "$work/lab/daemon/cyclonedds.xml" --log-level warn 2>"$work/daemon.log" &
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

replay "$work/lab/acquisition/cyclonedds.xml" 6 &
sleep 4
check "the lab's acquisition drives the muscle" test "$(state_of_paper)" = running
wait $! || true

kill -TERM "$daemon"
check "myofemd exits 0 on SIGTERM" wait "$daemon"
[ "$failures" -eq 0 ] || { echo "daemon log:"; tail -20 "$work/daemon.log"; exit 1; }
echo "all checks passed"
