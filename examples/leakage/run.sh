#!/usr/bin/env bash
# The reward-leakage example (gen:leakage): the standard reward target against Eq. 12.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
gdcbf=${GDCBF:-$here/../../build/release/apps/gdcbf}
"$gdcbf" leakage gen:leakage --psi smooth
