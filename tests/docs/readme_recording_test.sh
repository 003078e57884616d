#!/usr/bin/env bash
# The README's "drive it with your own recording" example, run as written: its three command
# lines are read from README.md and run from the checkout (only a test domain added to the two
# DDS programs, and the offline run's --out moved to a temporary folder). A recorder keeps the
# live states; every one must equal the offline run's row, value for value, and no frame may be
# rejected. The recording is 64 s of real EMG at 1000 Hz in ADC counts, replayed in real time.
#
#   tests/docs/readme_recording_test.sh BUILD
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "$1" && pwd)"
domain="${MYOFEM_TEST_DOMAIN:-84}"
source "$root/tests/support/checks.sh"
work="$(mktemp -d /tmp/myofem_readme_recording.XXXXXX)"
cd "$root"

# The fenced block after "To drive it with your own recording", one command per line.
mapfile -t lines < <(awk '/^To drive it with your own recording/ { found = 1 }
  found && /^```sh/ { inside = 1; next } inside && /^```/ { exit } inside { print }' README.md)
[ "${#lines[@]}" -eq 3 ] || { echo "README.md: expected 3 command lines, found ${#lines[@]}"; exit 1; }
as_run() { # the README's line, with the build folder this test was given
  local line="${1% &}"
  echo "${line//build\//$build/}"
}
daemon_cmd="$(as_run "${lines[0]}") --domain-id $domain"
replay_cmd="$(as_run "${lines[1]}") --domain-id $domain"
offline_cmd="$(as_run "${lines[2]}")"
offline_cmd="${offline_cmd/--out out\/sim/--out $work/sim}"
printf 'live:    %s\n         %s\noffline: %s\n' "$daemon_cmd" "$replay_cmd" "$offline_cmd"

cleanup() {
  kill -TERM "${daemon:-}" "${recorder:-}" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT
$daemon_cmd >"$work/daemon.log" 2>&1 &
daemon=$!
"$build/clients/myofem-record" --muscle paper --domain-id "$domain" --out "$work/run.db" \
  >"$work/record.log" 2>&1 &
recorder=$!
# The recorder has matched the daemon's writers once it holds the daemon's (transient-local)
# status: only then may the EMG go, or the first states would pass it by.
# Read-only, and only once the recorder made the file: a sqlite3 that opened it first would
# create it, and the recorder refuses a file that exists (seen on a busy machine).
recorded() { # SQL: its answer from the recording, 0 before there is one
  [ -f "$work/run.db" ] && sqlite3 -readonly "$work/run.db" "$1" 2>/dev/null || echo 0
}
for _ in $(seq 600); do
  rows="$(recorded "SELECT count(*) FROM server_status")"
  [ "${rows:-0}" -gt 0 ] && break
  sleep 0.1
done
check "the recorder sees the daemon" test "${rows:-0}" -gt 0
check "the README's replay exits 0" $replay_cmd >"$work/replay.log" 2>&1
steps=31500 # 63 s at 1000 Hz, two samples a 2 ms step
for _ in $(seq 1200); do
  rows="$(recorded "SELECT count(*) FROM muscle_state")"
  [ "${rows:-0}" -ge "$steps" ] && break
  sleep 0.1
done
kill -INT "$recorder" 2>/dev/null || true
check "the recorder exits 0" wait "$recorder"
recorder=
check "the README's offline run exits 0" $offline_cmd >"$work/simulate.log" 2>&1

check "every live state equals the offline row, and no frame was rejected" \
  python3 - "$work/run.db" "$work/sim/state.csv" "$steps" <<'PY'
import csv, sqlite3, sys
db, state_csv, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
con = sqlite3.connect(db)
live = con.execute("SELECT sim_time_ns, excitation, activation, force_n, ce_strain_mean, "
                   "volume_ratio, contractile_force_n FROM muscle_state ORDER BY seq").fetchall()
rows = list(csv.DictReader(open(state_csv)))
print(f"{len(live)} live states, {len(rows)} offline rows")
assert len(rows) == steps and len(live) >= steps, "the step counts differ"
# After the recording the stream goes stale and the daemon steps on the wall clock with zero
# excitation (the time model) until the recorder stops: those states are no offline row's.
assert all(l[1] == 0.0 for l in live[steps:]), "a state after the recording's end was driven"
live = live[:steps]
names = ["excitation", "activation", "force_N", "ce_strain_mean", "volume_ratio",
         "contractile_force_N"]
for k, (l, r) in enumerate(zip(live, rows)):
    assert l[0] == round(float(r["time_s"]) * 1e9), f"step {k}: time {l[0]} vs {r['time_s']}"
    for i, n in enumerate(names):
        assert l[i + 1] == float(r[n]), f"step {k} {n}: live {l[i + 1]!r}, offline {r[n]}"
assert max(float(r["force_N"]) for r in rows) > 100, "the recording drives the muscle"
status = con.execute("SELECT rejected_non_finite + rejected_channel_count + rejected_sample_rate "
                     "+ rejected_too_large + rejected_empty + rejected_seq + rejected_time + "
                     "rejected_queue_full + rejected_out_of_range, deadline_misses "
                     "FROM server_status ORDER BY seq DESC LIMIT 1").fetchone()
print(f"last status: {status[0]} frames rejected, {status[1]} deadline misses")
assert status == (0, 0), status
PY
[ "$failures" -eq 0 ] || {
  for f in daemon replay record simulate; do echo "== $f.log"; tail -5 "$work/$f.log"; done
  exit 1
}
rm -rf "$work"
echo "all checks passed"
