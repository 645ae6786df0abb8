#!/usr/bin/env bash
# The figures that open BENCHMARKS.md, measured now, printed as the rows of its table (what,
# figure, the command that gives it). Not a test: it asserts nothing about speed.
#
#   tests/bench/figures.sh BIN_DIR [what...]    what: inference store dds vision service
#                                                (default: all)
#
# inference: situate-bench-inference on the paper's state and a generated 8-shelf store (CPU
#            time), situate-infer with the server's defaults on generated 20- and 50-shelf
#            stores under a 1 s deadline (wall time, the plan's proven bound).
# store:     situate-bench-storage, cycles written per second.
# dds:       situate-bench-dds, a command and its result to situate-sim in another process,
#            plain and over DDS Security.
# vision:    situate-bench-vision, the ORB recognizer on a rendered camera frame.
# service:   tests/load/run_load.sh: GET /api/v1/state under wrk beside nginx, and the
#            WebSocket fan-out to 500 subscribers.
# Every DDS process runs on deploy/cyclonedds-loopback.xml. REPS (3) repetitions of each
# Google Benchmark, MIN_TIME (1) seconds of the storage benchmark; DURATION, SUBSCRIBERS and
# ROUNDS go to run_load.sh (tests/bench/figure_scripts_test.sh runs everything briefly).
set -euo pipefail
BIN=$(cd "${1:?usage: figures.sh BIN_DIR [inference store dds vision service]}" && pwd)
shift
WHAT=${*:-inference store dds vision service}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$SRC/deploy/cyclonedds-loopback.xml}
REPS=${REPS:-3}
MIN_TIME=${MIN_TIME:-1}
TMP=$(mktemp -d /tmp/situate-figures.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
row() { printf '| %s | %s | `%s` |\n' "$1" "$2" "$3"; }

# One Google Benchmark's figure from its JSON output: NAME FIELD (cpu_time or real_time), in the
# benchmark's unit.
bench_figure() {
  python3 - "$1" "$2" "$3" <<'EOF'
import json, sys
path, name, field = sys.argv[1:]
runs = json.load(open(path))["benchmarks"]
# The median over the repetitions, or the one run when there is one.
for want in (name + "_median", name):
    found = [b for b in runs if b["name"] == want]
    if found:
        print(f'{found[0][field]:.3g} {found[0]["time_unit"]}')
        break
else:
    sys.exit(f"figures: {name} not in {path}")
EOF
}

inference() {
  local filter='^(paper/cycle/astar|generated/cycle/S:8/N:30/K:8/U:3/R:3/iterations:1)$'
  "$BIN/situate-bench-inference" --benchmark_filter="$filter" --benchmark_repetitions="$REPS" \
    --benchmark_report_aggregates_only=true --benchmark_out="$TMP/inference.json" \
    --benchmark_out_format=json >/dev/null
  row "the paper's whole inference cycle (A*), CPU, median of $REPS" \
    "$(bench_figure "$TMP/inference.json" paper/cycle/astar cpu_time)" \
    "situate-bench-inference --benchmark_filter='^paper/cycle/astar\$' --benchmark_repetitions=3"
  row "a cycle on 8 shelves, 30 items, 8 misplaced, 3 requests (A*), CPU, median of $REPS" \
    "$(bench_figure "$TMP/inference.json" generated/cycle/S:8/N:30/K:8/U:3/R:3/iterations:1 cpu_time)" \
    "situate-bench-inference --benchmark_filter='^generated/cycle/S:8/N:30' --benchmark_repetitions=3"
  local spec
  for spec in "20 100 20 5" "50 250 50 10"; do
    set -- $spec
    "$BIN/situate-generate" --shelves "$1" --items "$2" --misplaced "$3" --requests "$4" --seed 1 \
      --out "$TMP/g$1" >/dev/null
    local start end
    start=$(date +%s%N)
    "$BIN/situate-infer" --domain "$TMP/g$1/domain.json" --state "$TMP/g$1/state.json" --json \
      --algorithm anytime --deadline-ms 1000 >"$TMP/g$1.json" 2>/dev/null || true
    end=$(date +%s%N)
    row "a cycle on $1 shelves, $2 items, $3 misplaced, $4 requests, seed 1, 1 s deadline (anytime)" \
      "$(python3 -c "
import json, sys
d = json.load(open('$TMP/g$1.json'))
s = d['stats']
plan = s['planning']
print(f\"{($end - $start) / 1e6:.0f} ms wall in all (diagnosis {s['diagnosis']['microseconds'] / 1000:.0f} ms), \"
      f\"{('a plan with proven bound ' + format(plan['bound'], '.3f')) if d['ok'] else 'no plan'}\")")" \
      "situate-generate --shelves $1 --items $2 --misplaced $3 --requests $4 --seed 1 --out D; situate-infer --domain D/domain.json --state D/state.json --json --algorithm anytime --deadline-ms 1000"
  done
}

store() {
  "$BIN/situate-bench-storage" --benchmark_filter='^BM_CyclesWritten/(1|256)/real_time$' --benchmark_min_time="$MIN_TIME" \
    --benchmark_out="$TMP/store.json" --benchmark_out_format=json >/dev/null
  python3 - "$TMP/store.json" <<'EOF' | while IFS='|' read -r what fig; do row "$what" "$fig" "situate-bench-storage --benchmark_filter='^BM_CyclesWritten/(1|256)/real_time\$' --benchmark_min_time=1"; done
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    n = b["name"].split("/")[1]
    per_s = float(n) / (b["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1}[b["time_unit"]])
    print(f"cycles written to SQLite per second, {n} per flush|{per_s:.0f}")
EOF
}

dds() {
  "$BIN/situate-bench-dds" --benchmark_filter='^BM_TwoProcess(Secure)?_Move' --benchmark_repetitions="$REPS" \
    --benchmark_report_aggregates_only=true --benchmark_out="$TMP/dds.json" \
    --benchmark_out_format=json >/dev/null
  row "a DDS move and its result, server side to situate-sim in another process, median of $REPS" \
    "$(bench_figure "$TMP/dds.json" BM_TwoProcess_Move/real_time real_time)" \
    "situate-bench-dds --benchmark_filter='^BM_TwoProcess_Move' --benchmark_repetitions=3"
  row "the same over DDS Security (authenticated, encrypted), median of $REPS" \
    "$(bench_figure "$TMP/dds.json" BM_TwoProcessSecure_Move/real_time real_time)" \
    "situate-bench-dds --benchmark_filter='^BM_TwoProcessSecure_Move' --benchmark_repetitions=3"
}

vision() {
  "$BIN/situate-bench-vision" --benchmark_filter='^recognize/orb$' --benchmark_repetitions="$REPS" \
    --benchmark_report_aggregates_only=true --benchmark_out="$TMP/vision.json" \
    --benchmark_out_format=json >/dev/null
  row "recognizing the items in a 640x480 camera frame (ORB, 2 threads), median of $REPS" \
    "$(bench_figure "$TMP/vision.json" recognize/orb real_time)" \
    "situate-bench-vision --benchmark_filter='^recognize/orb\$' --benchmark_repetitions=3"
}

service() {
  "$SRC/tests/load/run_load.sh" "$BIN" state nginx fanout >"$TMP/load.txt" 2>&1 ||
    { cat "$TMP/load.txt" >&2; echo "figures: run_load.sh failed" >&2; return 1; }
  python3 - "$TMP/load.txt" "${DURATION:-10s}" "${SUBSCRIBERS:-500}" "${ROUNDS:-5}" <<'EOF' | while IFS='|' read -r what fig; do row "$what" "$fig" "tests/load/run_load.sh BIN_DIR state nginx fanout"; done
import re, sys
text = open(sys.argv[1]).read()
duration, subscribers, rounds = sys.argv[2:5]
rates = re.findall(r"Requests/sec:\s+([\d.]+)", text)
p99s = re.findall(r"^\s+99%\s+(\S+)", text, re.M)
if len(rates) >= 2 and len(p99s) >= 2:
    print(f"GET /api/v1/state vs nginx serving the same bytes (wrk -t2 -c50 -d{duration})|"
          f"{float(rates[0]):,.0f} vs {float(rates[1]):,.0f} req/s, p99 {p99s[0]} vs {p99s[1]}")
m = re.search(r"latency ms: p50 ([\d.]+), p90 [\d.]+, p99 ([\d.]+), max ([\d.]+)", text)
d = re.search(r"deliveries measured: (\d+)", text)
if m and d:
    print(f"events to {subscribers} WebSocket subscribers ({rounds} paper runs, {int(d.group(1)):,} deliveries)|"
          f"p50 {m.group(1)} ms, p99 {m.group(2)} ms, max {m.group(3)} ms")
EOF
}

echo "| what | figure | command (in BIN_DIR, from the checkout) |"
echo "|---|---|---|"
for w in $WHAT; do "$w"; done
