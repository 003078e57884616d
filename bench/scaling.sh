#!/bin/sh
# The scaling sweep: bench/scaling on refine 1, 2 and 4 (494k tets: about 5 GB and minutes),
# one process per mesh, into one CSV. Usage: bench/scaling.sh [build dir] [out.csv] [refines]
set -e
build="${1:-build}"
out="${2:-scaling.csv}"
refines="${3:-1 2 4}"
header=--header
: > "$out"
for r in $refines; do
  "$build/bench/scaling" --refine "$r" $header >> "$out"
  header=
done
cat "$out"
