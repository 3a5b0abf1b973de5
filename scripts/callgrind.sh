#!/usr/bin/env bash
# Instructions per call of every peer case (benches/support/peers.rs) under
# callgrind: exact and repeatable, unlike wall-clock time.
#
#   scripts/callgrind.sh [FILTER]      e.g. scripts/callgrind.sh ur5e/
#
# For each case, two runs of `callgrind run ID N` collect instructions only
# inside `measured_loop` (--toggle-collect); per call = (Ir(2N) - Ir(N)) / N,
# which cancels the warm-up and loop entry exactly. The `overhead/loop` case
# (input cycling and black_box, no work) is listed too: subtract it to get the
# function alone (scripts/bench_table.py does). Output: TSV on stdout and in
# benches/results/callgrind.tsv (id, instructions per call).
set -euo pipefail
cd "$(dirname "$0")/.."
filter="${1:-}"
N="${CALLGRIND_ITERS:-500}"
bin=$(cargo bench -p symdyn-benches --bench callgrind --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "callgrind" and m.get("executable"):
        print(m["executable"])')
[ -x "$bin" ] || { echo "no callgrind bench binary" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=benches/results/callgrind.tsv
[ -n "$filter" ] || { printf 'case\tinstructions_per_call\n' > "$out"; }
"$bin" list 2>/dev/null | grep -v '^$' | grep -F -- "$filter" | while read -r id; do
  ir() {
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" \
      --toggle-collect='*measured_loop*' "$bin" run "$id" "$1" >/dev/null 2>&1
    awk '/^totals:/ {print $2}' "$tmp/cg"
  }
  a=$(ir "$N")
  b=$(ir $((2 * N)))
  per=$(python3 -c "print(f'{($b - $a) / $N:.1f}')")
  printf '%s\t%s\n' "$id" "$per"
  if [ -z "$filter" ]; then printf '%s\t%s\n' "$id" "$per" >> "$out"; fi
done
