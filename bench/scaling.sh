#!/bin/sh
# The scaling sweep: bench/scaling on refine 1, 2 and 4 (494k tets: about 5 GB and minutes),
# one process per mesh, into one CSV. Usage:
#   bench/scaling.sh [build dir] [out.csv] [refines] [solvers]
# solvers: "pcg-factor" (the default), "pcg-two-level", or both ("pcg-factor pcg-two-level"); the solver is
# the CSV's last column.
set -e
build="${1:-build}"
out="${2:-scaling.csv}"
refines="${3:-1 2 4}"
solvers="${4:-pcg-factor}"
header=--header
: > "$out"
for s in $solvers; do
  for r in $refines; do
    "$build/bench/scaling" --refine "$r" --solver "$s" $header >> "$out"
    header=
  done
done
cat "$out"
