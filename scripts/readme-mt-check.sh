#!/usr/bin/env bash
# Reruns the README's three Möller–Trumbore pipes (`cases --tests barycentric
# --count 1000` through examples/moller_trumbore, judged) and fails when the
# README's table ("What the textbook Möller–Trumbore gets wrong") no longer
# says what they print: claims, false hits, false misses and group holes.
#
#   scripts/readme-mt-check.sh RAYPROOF MOLLER_TRUMBORE
#
# RAYPROOF is the binary (e.g. target/release/rayproof), MOLLER_TRUMBORE the
# example (e.g. target/debug/examples/moller_trumbore).
set -euo pipefail
if [ $# -ne 2 ]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
rayproof=$1
mt=$2
cd "$(dirname "$0")/.."

# The summary's figures as the README's row writes them.
row() {
  local summary=$1
  python3 - "$summary" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"judged (\d+) claims .*?, (\d+) false_hit, (\d+) false_miss", text)
g = re.search(r"groups (\d+): holes (\d+) \((\d+) cracks, (\d+) grazes", text)
n, fh, fm = (int(x) for x in m.groups())
groups, holes, cracks, grazes = (int(x) for x in g.groups())
holes_cell = f"{holes:,} ({cracks:,} / {grazes:,}) of {groups:,}" if holes else f"0 of {groups:,}"
print(f"| {n:,} | {fh:,} | {fm:,} | {holes_cell} |")
EOF
}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$rayproof" cases --tests barycentric --count 1000 2>/dev/null | "$mt" |
  "$rayproof" judge - --no-fail > /dev/null 2> "$tmp/f32.txt"
"$rayproof" cases --tests barycentric --count 1000 2>/dev/null | "$mt" --f64 |
  "$rayproof" judge - --no-fail > /dev/null 2> "$tmp/f32-f64.txt"
"$rayproof" cases --tests barycentric --count 1000 --arith f64 2>/dev/null | "$mt" |
  "$rayproof" judge - --no-fail > /dev/null 2> "$tmp/f64.txt"

failed=0
for pair in "f32 cases, f32 arithmetic|f32.txt" \
            "f32 cases, f64 arithmetic (\`moller_trumbore --f64\`)|f32-f64.txt" \
            "f64 cases (\`cases --arith f64\`), f64 arithmetic|f64.txt"; do
  label=${pair%%|*}
  want="| $label $(row "$tmp/${pair##*|}")"
  if grep -qxF -- "$want" README.md; then
    echo "README: $want"
  else
    echo "README.md is stale: the pipe now prints" >&2
    echo "  $want" >&2
    echo "but README.md has" >&2
    grep -F -- "| $label |" README.md >&2 || echo "  (no row)" >&2
    failed=1
  fi
done
exit $failed
