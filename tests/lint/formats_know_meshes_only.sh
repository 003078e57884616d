#!/bin/sh
# The file formats (server/formats) know the mesh's types and nothing of the model: their
# project includes are formats/ and mesh/ only (docs/design.md, Layout), so a client that reads
# a recording links nothing of the simulation. The synthetic EMG generator also takes the EMG
# stage's filter design. Prints the offending lines and fails if any.
dir="$1"
bad=$(grep -rnE '#include *"' "$dir" | grep -vE '#include *"(formats|mesh)/' |
  grep -vE '^[^:]*synthetic_emg\.(c|h)pp:[0-9]+:#include *"emg/filter_design\.hpp"')
if [ -n "$bad" ]; then
  echo "formats includes beyond the mesh's types:"
  echo "$bad"
  exit 1
fi
echo "the formats include formats/ and mesh/ only"
