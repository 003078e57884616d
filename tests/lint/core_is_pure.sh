#!/bin/sh
# The simulation core must not include transport, logging, threads, files or clocks
# (docs/design.md, Layout). Prints the offending lines and fails if any.
dir="$1"
bad=$(grep -rnE '#include *[<"](dds/|spdlog/|thread>|fstream>|chrono>|mutex>|iostream>)' "$dir")
if [ -n "$bad" ]; then
  echo "core includes that break its purity:"
  echo "$bad"
  exit 1
fi
echo "core is pure: no dds/, spdlog/, <thread>, <fstream>, <chrono>, <mutex>, <iostream>"
