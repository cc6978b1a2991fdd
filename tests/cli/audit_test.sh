#!/usr/bin/env bash
# The audit agrees with proofs/README.md. full: the 5000-model audit reproduces the README's table and
# the counterexample files byte for byte. quick (sanitizer builds): a 400-model audit finds no failure
# in a cell the README marks as holding.
set -euo pipefail
gdcbf=$1 source_dir=$2 mode=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
readme="$source_dir/proofs/README.md"
sed -n '/<!-- audit:begin -->/,/<!-- audit:end -->/p' "$readme" | sed '1d;$d' >"$work/expected.md"
[[ -s "$work/expected.md" ]] || { echo "FAIL: no audit table between the markers in $readme"; exit 1; }

if [[ $mode == full ]]; then
  "$gdcbf" audit --cases 5000 --markdown "$work/audit.md" --counterexamples "$work/ce" >"$work/out.txt"
  if ! diff -u "$work/expected.md" "$work/audit.md"; then
    echo "FAIL: gdcbf audit --cases 5000 no longer gives the table of proofs/README.md (diff above)"
    exit 1
  fi
  if ! diff -r "$work/ce" "$source_dir/proofs/counterexamples" >/dev/null; then
    diff -rq "$work/ce" "$source_dir/proofs/counterexamples" || true
    echo "FAIL: the audit's smallest counterexamples differ from proofs/counterexamples"
    exit 1
  fi
  echo "audit table and counterexamples agree with proofs/"
  exit 0
fi

"$gdcbf" audit --cases 400 --markdown "$work/audit.md" --counterexamples "$work/ce" >"$work/out.txt"
# Table rows start with "| id |"; columns 5-7 are maximum, smooth, additive.
awk -F'|' '
  NR == FNR { if ($2 ~ /^ [a-z][0-9]? $/) for (k = 5; k <= 7; ++k) expected[$2, k] = $k; next }
  $2 ~ /^ [a-z][0-9]? $/ {
    for (k = 5; k <= 7; ++k)
      if (expected[$2, k] ~ /^ holds/ && $k ~ /^ fails/) { print "FAIL: statement" $2 "column " k - 4 ":" $k; bad = 1 }
  }
  END { exit bad }' "$work/expected.md" "$work/audit.md"
echo "no failure in a cell proofs/README.md marks as holding (400 models)"
