#!/bin/bash
# One inference cycle on each store of a family, as the issue tables give them: for every
# S/N/K/R (shelves, items, misplaced, requests) and seed, situate-generate makes the store and
# situate-infer runs the cycle; one row per run with the stages' times, the diagnosis's nodes and
# whether it was exact, the goal actions decided, and the wall time and peak memory of the run.
#
#   tests/bench/cycle_family.sh BIN_DIR "20/100/20/5 50/250/50/10" "1 2 3 4" [LABEL]
#
# BIN_DIR holds situate-generate and situate-infer (build/bin); the stores are made once into
# ${FAMILY_DIR:-/tmp/situate-family} and reused, so two builds can be compared on the same stores.
# Each run is stopped after ${TIMEOUT:-60} s.
set -u
bin=$1 sizes=$2 seeds=$3 label=${4:-run}
dir=${FAMILY_DIR:-/tmp/situate-family}
for size in $sizes; do
  IFS=/ read -r S N K R <<< "$size"
  for seed in $seeds; do
    d=$dir/$S-$N-$K-$R-$seed
    mkdir -p "$d"
    [ -f "$d/domain.json" ] || "$bin/situate-generate" --seed "$seed" --shelves "$S" --items "$N" \
      --misplaced "$K" --requests "$R" --out "$d" > /dev/null || exit 2
    /usr/bin/time -f "%e %M" -o "$d/time.$label" timeout "${TIMEOUT:-60}" "$bin/situate-infer" \
      --domain "$d/domain.json" --state "$d/state.json" --json > "$d/cycle.$label.json" 2> /dev/null
    rc=$?
    /usr/bin/python3 - "$d" "$label" "$size" "$seed" "$rc" <<'PY'
import json, sys
d, label, size, seed, rc = sys.argv[1:]
time = open(f"{d}/time.{label}").read().split()
wall, kb = (time[-2], int(time[-1])) if len(time) >= 2 and time[-1].isdigit() else ("?", 0)
head = f"{label} {size} seed {seed} exit {rc}"
try:
    o = json.load(open(f"{d}/cycle.{label}.json"))
except ValueError:
    print(f"{head} | no answer | wall {wall} s, {kb // 1024} MB")
    sys.exit(0)
s = o["stats"]
dg, pl = s["diagnosis"], s["planning"]
print(f"{head} | diagnosis {dg['microseconds'] / 1000:.1f} ms, "
      f"{'exact' if dg['exhausted'] else 'NOT exact'}, {dg['nodes_expanded']} nodes | "
      f"{len(o['scores']['decision']['candidates'])} goal actions | "
      f"plan {pl['microseconds'] / 1000:.1f} ms ({pl['algorithm']}, bound {pl['bound']}) | "
      f"cycle {s['total_microseconds'] / 1000:.1f} ms | wall {wall} s, {kb // 1024} MB")
PY
  done
done
