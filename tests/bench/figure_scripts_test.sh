#!/usr/bin/env bash
# Every figure script that README or BENCHMARKS.md cites still runs to its end and prints its
# figures: tests/bench/figures.sh (which calls tests/load/run_load.sh), each part briefly. Not a
# benchmark: it checks that the scripts work, never how fast anything is.
#
#   tests/bench/figure_scripts_test.sh BIN_DIR
set -euo pipefail
BIN=${1:?usage: figure_scripts_test.sh BIN_DIR}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp)
trap 'rm -f "$out"' EXIT
REPS=1 MIN_TIME=0.01 DURATION=1s SUBSCRIBERS=20 ROUNDS=2 "$SRC/tests/bench/figures.sh" "$BIN" >"$out" 2>&1 ||
  { cat "$out"; echo "figure scripts: tests/bench/figures.sh failed"; exit 1; }
cat "$out"
# One row per figure: 4 inference, 2 store, 2 dds, 1 vision, 2 service.
for want in "paper's whole inference cycle" "8 shelves, 30 items" "20 shelves, 100 items" \
  "50 shelves, 250 items" "1 per flush" "256 per flush" "a DDS move" "over DDS Security" "640x480 camera frame" "GET /api/v1/state vs nginx" \
  "WebSocket subscribers"; do
  grep -q "^| .*$want" "$out" || { echo "figure scripts: no row for '$want'"; exit 1; }
done
# The fleet's makespan (tests/bench/fleet_makespan.py), one robot and two, a short day.
python3 "$SRC/tests/bench/fleet_makespan.py" "$BIN" --robots 1,2 --orders 4 --time-scale 0 >"$out" 2>&1 ||
  { cat "$out"; echo "figure scripts: tests/bench/fleet_makespan.py failed"; exit 1; }
cat "$out"
for n in 1 2; do
  grep -Eq "^\| $n \| [0-9.]+ \| 4 of 4 \| 4 \| 0 \|" "$out" ||
    { echo "figure scripts: no makespan row with 4 orders delivered for $n robots"; exit 1; }
done
echo "figure scripts: every figure printed"
