#!/bin/sh
# Every C++ source is formatted with the repository's .clang-format.
cf="$1"; root="$2"
cd "$root" || exit 1
files=$(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null)
[ -n "$files" ] || files=$(find server tests bench clients msgs -name '*.cpp' -o -name '*.hpp' 2>/dev/null)
status=0
for f in $files; do
  if ! "$cf" --dry-run -Werror "$f" >/dev/null 2>&1; then echo "not formatted: $f"; status=1; fi
done
[ $status -eq 0 ] && echo "all sources formatted"
exit $status
