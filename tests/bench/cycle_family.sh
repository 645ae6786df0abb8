#!/bin/bash
# One inference cycle on each store of a family, as the issue tables give them: for every
# S/N/K/R (shelves, items, misplaced, requests) and seed, situate-generate makes the store and
# situate-infer runs the cycle; one row per run with the stages' times, the diagnosis's nodes and
# whether it was exact, the goal actions decided, the plan's cost, its proven bound and lower
# bound, and the wall time and peak memory of the run. "paper" stands for the paper's store.
#
#   tests/bench/cycle_family.sh BIN_DIR "paper 20/100/20/5 50/250/50/10" "1 2 3 4" [LABEL]
#
# BIN_DIR holds situate-generate and situate-infer (build/bin); the stores are made once into
# ${FAMILY_DIR:-/tmp/situate-family} and reused, so two builds can be compared on the same stores.
# Each run is stopped after ${TIMEOUT:-60} s. ALGORITHM (default astar) is the planner's search,
# DEADLINE_MS (default none) the cycle's deadline, MEMORY_MB (default the domain's) the planner's
# memory limit; with FAMILY_CSV set, each row is also appended to that file as CSV (for
# tests/bench/plot_family.py).
set -u
bin=$1 sizes=$2 seeds=$3 label=${4:-run}
dir=${FAMILY_DIR:-/tmp/situate-family}
src=$(cd "$(dirname "$0")/../.." && pwd)
flags=(--algorithm "${ALGORITHM:-astar}")
[ -n "${DEADLINE_MS:-}" ] && flags+=(--deadline-ms "$DEADLINE_MS")
[ -n "${MEMORY_MB:-}" ] && flags+=(--max-memory-mb "$MEMORY_MB")
for size in $sizes; do
  for seed in $seeds; do
    if [ "$size" = paper ]; then
      [ "$seed" = "${seeds%% *}" ] || continue  # one store: run it once
      d=$dir/paper
      mkdir -p "$d"
      domain=$src/inference/domains/supermarket/domain.json
      state=$src/inference/domains/supermarket/paper-state.json
    else
      IFS=/ read -r S N K R <<< "$size"
      d=$dir/$S-$N-$K-$R-$seed
      mkdir -p "$d"
      [ -f "$d/domain.json" ] || "$bin/situate-generate" --seed "$seed" --shelves "$S" --items "$N" \
        --misplaced "$K" --requests "$R" --out "$d" > /dev/null || exit 2
      domain=$d/domain.json
      state=$d/state.json
    fi
    /usr/bin/time -f "%e %M" -o "$d/time.$label" timeout "${TIMEOUT:-60}" "$bin/situate-infer" \
      --domain "$domain" --state "$state" --json "${flags[@]}" > "$d/cycle.$label.json" 2> /dev/null
    rc=$?
    /usr/bin/python3 - "$d" "$label" "$size" "$seed" "$rc" "${FAMILY_CSV:-}" <<'PY'
import json, sys
d, label, size, seed, rc, csv = sys.argv[1:]
time = open(f"{d}/time.{label}").read().split()
wall, kb = (time[-2], int(time[-1])) if len(time) >= 2 and time[-1].isdigit() else ("?", 0)
head = f"{label} {size} seed {seed} exit {rc}"
shelves = 3 if size == "paper" else int(size.split("/")[0])
try:
    o = json.load(open(f"{d}/cycle.{label}.json"))
except ValueError:
    print(f"{head} | no answer | wall {wall} s, {kb // 1024} MB")
    if csv:
        with open(csv, "a") as f:
            f.write(f"{label},{size},{shelves},{seed},{rc},,,,,,,,,,{wall},{kb // 1024}\n")
    sys.exit(0)
s = o["stats"]
dg, pl = s["diagnosis"], s["planning"]
cost = o["scores"]["plan"]["cost"] if o["plan"] else None
bound = pl["bound"]
lower = max(pl["lower_bound"], pl["heuristic_at_start"])
goals = len(o["scores"]["decision"]["candidates"])
print(f"{head} | diagnosis {dg['microseconds'] / 1000:.1f} ms, "
      f"{'exact' if dg['exhausted'] else 'NOT exact'}, {dg['nodes_expanded']} nodes | "
      f"{goals} goal actions | "
      f"plan {pl['microseconds'] / 1000:.1f} ms ({pl['algorithm']}, cost {cost}, bound {bound}, "
      f"lower {lower:.3f}, {pl['nodes_expanded']} nodes"
      f"{', out of memory' if pl.get('out_of_memory') else ''}) | "
      f"cycle {s['total_microseconds'] / 1000:.1f} ms | wall {wall} s, {kb // 1024} MB")
if csv:
    with open(csv, "a") as f:
        f.write(",".join(str(x) for x in [
            label, size, shelves, seed, rc, dg["microseconds"] / 1000, int(dg["exhausted"]),
            dg["nodes_expanded"], goals, pl["microseconds"] / 1000, pl["nodes_expanded"],
            "" if cost is None else cost, "" if bound is None else bound,
            s["total_microseconds"] / 1000, wall, kb // 1024]) + "\n")
PY
  done
done
