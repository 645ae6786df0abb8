#!/bin/sh
# Issue 15's plan-quality table: situate-mip-check on the paper's state and on generated stores,
# one Markdown row per instance and solver (tests/bench/mip/README.md).
#
#   tests/bench/mip/run.sh [BIN_DIR] [OUT_DIR]
#
# BIN_DIR holds situate-generate and situate-mip-check (default build/bin); the stores and the
# models go under OUT_DIR (default /tmp/situate-mip). Environment: SOLVERS (default
# "glpsol cbc"), STORES (S/N/K/R, default "4/12/2/2 6/20/4/2 8/30/8/3"), SEEDS (default
# "1 2 3"), TIME_LIMIT (seconds per solve, default 120). Needs cbc and/or glpsol
# (apt-get install coinor-cbc glpk-utils). Exit code: 0 when every solved row agrees, 1 when
# some row disagrees (a row the solver could not finish in time is not a disagreement).
set -u
BIN=${1:-build/bin}
OUT=${2:-/tmp/situate-mip}
SOLVERS=${SOLVERS:-glpsol cbc}
STORES=${STORES:-4/12/2/2 6/20/4/2 8/30/8/3}
SEEDS=${SEEDS:-1 2 3}
TIME_LIMIT=${TIME_LIMIT:-120}
HERE=$(cd "$(dirname "$0")/../../.." && pwd)
DOMAIN=$HERE/inference/domains/supermarket

for tool in situate-generate situate-mip-check; do
  [ -x "$BIN/$tool" ] || { echo "run.sh: $BIN/$tool not found (build it first)" >&2; exit 2; }
done
for s in $SOLVERS; do
  command -v "$s" >/dev/null || { echo "run.sh: $s not installed (apt-get install coinor-cbc glpk-utils)" >&2; exit 2; }
done
mkdir -p "$OUT" || exit 2

echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'); load: $(uptime | sed 's/.*load average: //')"
status=0
header=--header
row() {  # name domain state solver
  "$BIN/situate-mip-check" --domain "$2" --state "$3" --name "$1 ($4)" --solver "$4" \
    --time-limit "$TIME_LIMIT" --work "$OUT/$1/$4" $header
  rc=$?
  header=
  # 4: the solver did not finish in time (the row says so); 1 or 2 or 3: a failure.
  [ $rc -eq 0 ] || [ $rc -eq 4 ] || status=1
}
for solver in $SOLVERS; do
  row paper "$DOMAIN/domain.json" "$DOMAIN/paper-state.json" "$solver"
done
for store in $STORES; do
  IFS=/ read -r S N K R <<EOF
$store
EOF
  for seed in $SEEDS; do
    name="$S/$N/$K/$R s$seed"
    dir="$OUT/$S-$N-$K-$R-s$seed"
    "$BIN/situate-generate" --seed "$seed" --shelves "$S" --items "$N" --misplaced "$K" \
      --requests "$R" --out "$dir" >/dev/null || { status=1; continue; }
    for solver in $SOLVERS; do
      row "$S-$N-$K-$R-s$seed" "$dir/domain.json" "$dir/state.json" "$solver"
    done
  done
done
echo "load at the end: $(uptime | sed 's/.*load average: //')"
exit $status
