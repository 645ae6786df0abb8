#!/bin/sh
# The optimality oracle of make test (ctest situate_mip_oracle): situate-mip-check on the
# paper's state and on held-out generated stores, each planned by A*, breadth- and depth-first
# search and the anytime search, each plan's cost against the optimum of the mixed-integer model
# read from the domain (tests/bench/mip/domain_task.hpp) and solved by cbc or glpsol. Every row
# must agree: a disagreement, a solver that is missing, fails or stops at its limit all fail.
#
#   tests/bench/mip/oracle.sh BIN_DIR OUT_DIR
#
# The stores are S/N/K/R/seed (shelves, items, misplaced, requests, seed of situate-generate),
# chosen once among those whose model a solver proves optimal in about a second.
set -u
BIN=${1:?BIN_DIR}
OUT=${2:?OUT_DIR}
HERE=$(cd "$(dirname "$0")/../../.." && pwd)
DOMAIN=$HERE/inference/domains/supermarket
GLPSOL_STORES="3/8/1/1/1 3/8/1/1/2 3/8/1/1/3 3/8/1/1/4 4/12/2/2/1 4/12/2/2/2 4/12/2/2/3
  4/12/2/2/5 4/12/2/2/7 4/12/2/2/8 5/10/0/2/5 5/10/0/2/6 5/10/0/2/7 5/10/0/2/8 5/14/2/2/3
  5/14/2/2/4 6/16/1/1/5 6/16/1/1/6 8/20/1/1/5 8/20/1/1/6"
CBC_STORES="3/8/1/1/5 4/12/2/2/1 6/16/1/1/7 8/20/1/1/7"

for solver in cbc glpsol; do
  command -v "$solver" >/dev/null ||
    { echo "oracle.sh: $solver is not installed (deploy/packages.txt: coinor-cbc glpk-utils)" >&2; exit 1; }
done
for tool in situate-generate situate-mip-check; do
  [ -x "$BIN/$tool" ] || { echo "oracle.sh: $BIN/$tool not found" >&2; exit 1; }
done
rm -rf "$OUT" && mkdir -p "$OUT" || exit 1

status=0
rows=0
header=--header
check() {  # name domain state solver
  "$BIN/situate-mip-check" --domain "$2" --state "$3" --name "$1 ($4)" --solver "$4" \
    --algorithms bfs,dfs --time-limit 60 --work "$OUT/$1/$4" $header ||
    { echo "oracle.sh: $1 ($4) does not agree (exit $?)" >&2; status=1; }
  header=
  rows=$((rows + 1))
}
store() {  # S/N/K/R/seed solver
  IFS=/ read -r S N K R seed <<EOF
$1
EOF
  name="$S-$N-$K-$R-s$seed"
  dir="$OUT/$name"
  "$BIN/situate-generate" --seed "$seed" --shelves "$S" --items "$N" --misplaced "$K" \
    --requests "$R" --out "$dir" >/dev/null ||
    { echo "oracle.sh: cannot generate $1" >&2; status=1; return; }
  check "$name" "$dir/domain.json" "$dir/state.json" "$2"
}
for solver in cbc glpsol; do
  check paper "$DOMAIN/domain.json" "$DOMAIN/paper-state.json" "$solver"
done
for s in $GLPSOL_STORES; do store "$s" glpsol; done
for s in $CBC_STORES; do store "$s" cbc; done
echo "oracle.sh: $rows problems checked, status $status"
exit $status
