#!/usr/bin/env bash
# Draws rooms.map once per mixing function, side by side, and prints where each safe set differs from
# the exact one. Writes rooms.png (or the path given) next to this script.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
gdcbf=${GDCBF:-$here/../../build/release/apps/gdcbf}
out=${1:-$here/rooms.png}
"$gdcbf" render "$here/rooms.map" --psi maximum,smooth,additive -o "$out"
"$gdcbf" verify "$here/rooms.map" | awk '$1 == "f1" || NR == 1'
