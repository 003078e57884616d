#!/usr/bin/env bash
# A lab network, set up as docs/install.md tells a lab: the daemon on one host; the acquisition
# (myofem-replay), a recorder and a monitor on another; two network namespaces joined by a
# veth pair and nothing else (no loopback between them). Each side uses a shipped lab DDS
# config, chosen by dds.config in the daemon's myofemd.yaml and by --dds-config in the clients,
# with its interface named by MYOFEM_DDS_INTERFACE (and, without multicast, the daemon's address
# by MYOFEM_DDS_PEER on the lab host). Both configs: config/cyclonedds-lab.xml (unicast
# discovery) and config/cyclonedds-lab-multicast.xml. Checks, for each: the EMG crosses to the
# daemon and the muscle runs, the states cross back and the recorder keeps them.
#
#   tests/network/lab_network_test.sh BUILD      (root: it makes namespaces; exits 77 without)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$1"
domain="${MYOFEM_TEST_DOMAIN:-78}"
source "$root/tests/support/two_hosts.sh"
source "$root/tests/support/checks.sh"

two_hosts_start "ml$$"

replay_s=8
for xml in cyclonedds-lab.xml cyclonedds-lab-multicast.xml; do
  echo "== $xml"
  cat >"$work/myofemd.yaml" <<YAML
dds:
  domain_id: $domain
  config: $root/config/$xml
muscles:
  - name: paper
    simulation: $root/config/paper.yaml
    emg_stream: emg0
    step_s: 0.002
    mvc_calibration: $root/data/emg/sample_emg.csv
YAML
  lab_env=(env MYOFEM_DDS_INTERFACE="$lab_if")
  [ "$xml" = cyclonedds-lab.xml ] && lab_env+=(MYOFEM_DDS_PEER="$daemon_ip")
  lab=(ip netns exec "$lab_ns" "${lab_env[@]}")
  lab_args=(--domain-id "$domain" --dds-config "$root/config/$xml")

  ip netns exec "$daemon_ns" env MYOFEM_DDS_INTERFACE="$daemon_if" \
    "$build/server/myofemd/myofemd" run --config "$work/myofemd.yaml" >"$work/daemon.log" 2>&1 &
  daemon=$!
  "${lab[@]}" "$build/clients/myofem-replay" "${lab_args[@]}" --emg "$root/data/emg/sample_emg.csv" \
    --duration "$replay_s" --wait 20 >"$work/replay.log" 2>&1 &
  replay=$!
  # The recorder runs until the replay is done (on a busy machine the daemon may take seconds
  # to start stepping: a fixed duration from now could end before its first state).
  "${lab[@]}" "$build/clients/myofem-record" "${lab_args[@]}" --muscle paper --emg emg0 \
    --overwrite --out "$work/rec.db" >"$work/record.log" 2>&1 &
  recorder=$!
  sleep 4
  status="$("${lab[@]}" timeout 30 "$build/clients/myofem-monitor" "${lab_args[@]}" --once \
    --wait 10 2>/dev/null | awk '$1 == "paper" { print $2 }')"
  check "the lab host sees the daemon's muscle running on the EMG it sent ($status)" \
    test "$status" = running
  check "myofem-replay exits 0" wait "$replay"
  sleep 1  # the last states cross
  kill -INT "$recorder"
  check "myofem-record exits 0 on SIGINT" wait "$recorder"
  states="$(sqlite3 "$work/rec.db" "SELECT count(*) FROM muscle_state")"
  frames="$(sqlite3 "$work/rec.db" "SELECT count(*) FROM emg_frame")"
  check "the recorder on the lab host keeps the states ($states) and the EMG ($frames frames)" \
    test "${states:-0}" -gt 1000 -a "${frames:-0}" -gt 300
  kill -TERM "$daemon"
  check "myofemd exits 0 on SIGTERM" wait "$daemon"
  check "the daemon took the DDS config its myofemd.yaml names" \
    grep -q "on DDS domain $domain with $root/config/$xml" "$work/daemon.log"
done
[ "$failures" -eq 0 ] || { echo "daemon log:"; grep -v "^$" "$work/daemon.log" | tail -20; exit 1; }
echo "all checks passed"
