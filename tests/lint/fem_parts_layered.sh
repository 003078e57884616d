#!/bin/sh
# The FEM's parts (server/core/fem/README.md) are layered: a part includes its own headers and
# those of the parts before it, never a later one, so each can be read, tested and replaced
# without what is built on it. Prints the offending lines and fails if any.
dir="$1"
# Each part and the parts it may include besides itself.
allowed() {
  case "$1" in
    parallel) echo "" ;;
    sparse) echo "parallel" ;;
    element) echo "" ;;
    model) echo "parallel sparse element" ;;
    assembly) echo "parallel sparse element model" ;;
    solve) echo "parallel sparse element model" ;;
    integrate) echo "parallel sparse element model assembly solve" ;;
    *) echo "?" ;;
  esac
}
bad=""
for part_dir in "$dir"/*/; do
  part=$(basename "$part_dir")
  ok=$(allowed "$part")
  if [ "$ok" = "?" ]; then
    bad="$bad
$part_dir: a part this check does not know (add it to tests/lint/fem_parts_layered.sh)"
    continue
  fi
  for line in $(grep -rnoE '#include "fem/[a-z_]+/' "$part_dir" | sed 's/#include "fem\///; s/\/$//'); do
    used=${line##*:}
    [ "$used" = "$part" ] && continue
    case " $ok " in *" $used "*) continue ;; esac
    bad="$bad
${line%:*}: $part includes $used"
  done
done
flat=$(find "$dir" -maxdepth 1 -name '*.?pp')
[ -n "$flat" ] && bad="$bad
files outside the parts: $flat"
if [ -n "$bad" ]; then
  echo "fem parts out of their layers:$bad"
  exit 1
fi
echo "fem: parallel, sparse < element < model < assembly, solve < integrate"
