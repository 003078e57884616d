#!/usr/bin/env bash
# The tests that assert equality or correctness, on a busy machine: ROUNDS rounds of the
# live = offline tests, the lab network, the network cut, DDS Security and the README's own
# recording example (ctest -R PATTERN), each round with `stress-ng --cpu 2` at normal priority
# beside it (both of the VM's cores busy). Prints each test's passes out of ROUNDS; exits 1
# unless every test passed every round. Timing is not checked: a test that fails only because
# the machine is busy is a defect.
#
#   bench/loaded_runs.sh BUILD [ROUNDS] [PATTERN]
set -euo pipefail
build="$(cd "$1" && pwd)"
rounds="${2:-10}"
pattern="${3:-Exactly|network.lab|faults.network_cut|security.lab_pki|docs.readme_recording}"
command -v stress-ng >/dev/null || { echo "needs stress-ng (Debian: apt-get install stress-ng)"; exit 2; }
work="$(mktemp -d)"
stress-ng --cpu 2 --timeout 0 >/dev/null 2>&1 &
hog=$!
trap 'kill "$hog" 2>/dev/null || true; wait 2>/dev/null; rm -rf "$work"' EXIT
declare -A passed failed
for r in $(seq "$rounds"); do
  (cd "$build" && ctest -j2 --output-on-failure -R "$pattern" >"$work/round_$r.log" 2>&1) || true
  while read -r name verdict; do
    if [ "$verdict" = Passed ]; then passed[$name]=$((${passed[$name]:-0} + 1))
    else failed[$name]=$((${failed[$name]:-0} + 1)); cp "$work/round_$r.log" "/tmp/loaded_runs_failure_${r}.log"; fi
  done < <(sed -n 's/.*Test *#[0-9]*: \([^ ]*\) \.*\** *\([A-Za-z]*\).*/\1 \2/p' "$work/round_$r.log")
  echo "round $r of $rounds done"
done
bad=0
for name in $(printf '%s\n' "${!passed[@]}" "${!failed[@]}" | sort -u); do
  echo "$name: ${passed[$name]:-0} of $rounds passed"
  [ "${failed[$name]:-0}" -eq 0 ] || bad=1
done
exit "$bad"
