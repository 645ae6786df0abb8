#!/usr/bin/env bash
# situate-infer end to end: the paper's answers from the command line, every output format,
# and exit code 2 with a one-line error naming the file and JSON pointer on bad input.
set -u
bin="${1:?usage: infer_cli_test.sh SITUATE_INFER SOURCE_DIR}"
src="${2:?usage: infer_cli_test.sh SITUATE_INFER SOURCE_DIR}"
sm="$src/inference/domains/supermarket"
pd="$src/inference/domains/puddle"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# check NAME EXPECTED_JSON_LIST KEY FILE
check_key() {
  local got
  got=$(python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1]))[sys.argv[2]]))' "$4" "$3")
  if [ "$got" = "$2" ]; then ok; else bad "$1: $3 was $got, expected $2"; fi
}

paper_dx='["move(shelf3)", "place(biscuits)", "move(shelf2)", "misplace(soda)", "move(shelf1)", "place(beer)", "misplace(soup)"]'
paper_dm='["rearrange(soup,shelf2)", "bring(soda,shelf2)"]'
paper_plan='["move(shelf1)", "search(soup)", "grasp(soup)", "move(shelf2)", "release(soup)", "search(soda)", "grasp(soda)", "move(customer)", "release(soda)"]'

for alg in astar bfs dfs exhaustive anytime; do
  "$bin" --domain "$sm/domain.json" --state "$sm/paper-state.json" --json --algorithm $alg > "$tmp/out.json"
  rc=$?
  [ $rc -eq 0 ] && ok || bad "paper --json --algorithm $alg exited $rc"
  check_key "paper $alg" "$paper_dx" diagnosis "$tmp/out.json"
  check_key "paper $alg" "$paper_dm" decision "$tmp/out.json"
  check_key "paper $alg" "$paper_plan" plan "$tmp/out.json"
done
python3 - "$tmp/out.json" <<'PY' && ok || bad "paper --json lacks the contract's keys"
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("diagnosis", "decision", "plan", "scores", "emotions", "stats"):
    assert k in j, k
for stage in ("diagnosis", "decision", "planning"):
    s = j["stats"][stage]
    assert s["nodes_expanded"] > 0 and s["microseconds"] >= 0, stage
assert [e["emotion"] for e in j["emotions"]][:2] == ["surprise", "sad"]
PY

# Human-readable output: the trees drawn, chosen paths marked.
"$bin" --domain "$sm/domain.json" --state "$sm/paper-state.json" > "$tmp/out.txt"
grep -q '^  diagnosis, in time order: move(shelf3), place(biscuits), move(shelf2), misplace(soda), move(shelf1), place(beer), misplace(soup)$' "$tmp/out.txt" && ok || bad "text output lacks the diagnosis line"
grep -q '^  decision: rearrange(soup,shelf2), bring(soda,shelf2)' "$tmp/out.txt" && ok || bad "text output lacks the decision line"
grep -q '^    \* misplace(soup)' "$tmp/out.txt" && ok || bad "text output does not mark the chosen diagnosis path"

# Graphviz.
"$bin" --domain "$sm/domain.json" --state "$sm/paper-state.json" --dot > "$tmp/out.dot"
head -1 "$tmp/out.dot" | grep -q '^digraph cycle {' && ok || bad "--dot does not print a digraph"
grep -q 'cluster_planning' "$tmp/out.dot" && ok || bad "--dot lacks the planning tree"
if command -v dot >/dev/null 2>&1; then dot -Tsvg "$tmp/out.dot" > /dev/null && ok || bad "dot rejects the --dot output"; fi

# The puddle at the door: the state decides the diagnosis.
"$bin" --domain "$pd/domain.json" --state "$pd/rainy-state.json" --json > "$tmp/rain.json" && ok || bad "puddle rainy"
check_key "rainy" '["rain"]' diagnosis "$tmp/rain.json"
check_key "rainy" '["clean(door)"]' decision "$tmp/rain.json"
check_key "rainy" '["move(closet)", "take(broom)", "move(door)", "sweep(door)"]' plan "$tmp/rain.json"
"$bin" --domain "$pd/domain.json" --state "$pd/sunny-state.json" --json > "$tmp/sun.json" && ok || bad "puddle sunny"
check_key "sunny" '["break(pipe)"]' diagnosis "$tmp/sun.json"
check_key "sunny" '["fix(pipe)"]' decision "$tmp/sun.json"

# Bad input: exit 2, one line on stderr that names the file (and the pointer where there is one).
expect_bad() {  # NAME DOMAIN STATE MUST_CONTAIN...
  local name=$1 d=$2 s=$3
  shift 3
  "$bin" --domain "$d" --state "$s" --json > "$tmp/o" 2> "$tmp/e"
  local rc=$?
  [ $rc -eq 2 ] && ok || bad "$name: exit $rc, expected 2"
  [ "$(wc -l < "$tmp/e")" -eq 1 ] && ok || bad "$name: stderr is not one line: $(cat "$tmp/e")"
  [ -s "$tmp/o" ] && bad "$name: printed something on stdout" || ok
  for needle in "$@"; do
    grep -qF -- "$needle" "$tmp/e" && ok || bad "$name: stderr lacks '$needle': $(cat "$tmp/e")"
  done
}
: > "$tmp/empty.json"
printf '{"robot": {"at": "shelf1",\n  "holding": {}\n' > "$tmp/truncated.json"
python3 - "$sm/paper-state.json" "$tmp/unknown-item.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j["requests"] = ["caviar"]; json.dump(j, open(sys.argv[2], "w"))
PY
python3 - "$sm/paper-state.json" "$tmp/wrong-type.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j["robot"]["at"] = 7; json.dump(j, open(sys.argv[2], "w"))
PY
python3 - "$sm/domain.json" "$tmp/bad-domain.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j["items"][2]["category"] = "toys"; json.dump(j, open(sys.argv[2], "w"))
PY
expect_bad "missing file" "$tmp/nope.json" "$sm/paper-state.json" "$tmp/nope.json"
expect_bad "empty state" "$sm/domain.json" "$tmp/empty.json" "$tmp/empty.json" "empty"
expect_bad "truncated state" "$sm/domain.json" "$tmp/truncated.json" "$tmp/truncated.json" "line"
expect_bad "unknown item" "$sm/domain.json" "$tmp/unknown-item.json" "$tmp/unknown-item.json" "/requests/0"
expect_bad "wrong type" "$sm/domain.json" "$tmp/wrong-type.json" "$tmp/wrong-type.json" "/robot/at"
expect_bad "unknown category" "$tmp/bad-domain.json" "$sm/paper-state.json" "$tmp/bad-domain.json" "/items/2/category"

# The cycle's deadline (generous: the same answers) and the planner's memory limit on a
# generated store too big for 1 MiB: A* stops without a plan and says why (exit 3); anytime
# answers its best plan so far, and says why it may not be the best.
"$bin" --domain "$sm/domain.json" --state "$sm/paper-state.json" --json --deadline-ms 600000 > "$tmp/out.json"
[ $? -eq 0 ] && ok || bad "paper --deadline-ms exited non-zero"
check_key "paper --deadline-ms" "$paper_plan" plan "$tmp/out.json"
"$(dirname "$bin")/situate-generate" --seed 1 --shelves 20 --items 100 --misplaced 20 --requests 5 --out "$tmp/g20" > /dev/null \
  || bad "situate-generate 20/100/20/5"
"$bin" --domain "$tmp/g20/domain.json" --state "$tmp/g20/state.json" --json --max-memory-mb 1 --algorithm astar > "$tmp/mem.json" 2> /dev/null
[ $? -eq 3 ] && ok || bad "astar under 1 MiB should exit 3"
python3 - "$tmp/mem.json" <<'PY' && ok || bad "astar under 1 MiB: the problem names the memory limit"
import json, sys
j = json.load(open(sys.argv[1]))
p = j["stats"]["planning"]
assert p["out_of_memory"] is True, p
assert p["memory_bytes"] <= 1 << 20, p["memory_bytes"]
assert "memory" in j["detail"]["planning"]["problem"], j["detail"]["planning"]
PY
"$bin" --domain "$tmp/g20/domain.json" --state "$tmp/g20/state.json" --json --max-memory-mb 1 --algorithm anytime > "$tmp/mem.json" 2> /dev/null
[ $? -eq 0 ] && ok || bad "anytime under 1 MiB should answer"
python3 - "$tmp/mem.json" <<'PY' && ok || bad "anytime under 1 MiB: a plan with its bound"
import json, sys
j = json.load(open(sys.argv[1]))
p = j["stats"]["planning"]
assert p["out_of_memory"] is True and p["memory_bytes"] <= 1 << 20, p
assert j["plan"] and p["bound"] > 1.0, p
assert "memory" in j["detail"]["planning"]["problem"], j["detail"]["planning"]
PY
# The default is the server's search (anytime): on a 50-shelf store with a second it answers a
# plan with its bound, as the server does, where A* is cut short with none.
"$(dirname "$bin")/situate-generate" --seed 1 --shelves 50 --items 250 --misplaced 50 --requests 10 --out "$tmp/g50" > /dev/null \
  || bad "situate-generate 50/250/50/10"
"$bin" --domain "$tmp/g50/domain.json" --state "$tmp/g50/state.json" --json --deadline-ms 1000 > "$tmp/g50.json" 2> /dev/null
rc=$?
[ $rc -eq 0 ] && ok || bad "50 shelves, 1 s, the default algorithm exited $rc, expected a plan"
python3 - "$tmp/g50.json" <<'PY' && ok || bad "50 shelves, 1 s, the default algorithm: a plan with its bound"
import json, sys
j = json.load(open(sys.argv[1]))
p = j["stats"]["planning"]
assert j["plan"] and p["bound"] >= 1.0, p
PY
"$bin" --domain "$tmp/g50/domain.json" --state "$tmp/g50/state.json" --json --deadline-ms 1000 --algorithm astar > /dev/null 2> /dev/null
rc=$?
[ $rc -eq 3 ] && ok || bad "50 shelves, 1 s, astar exited $rc, expected 3 (cut short: no plan)"
"$bin" --help | grep -q -- '--algorithm .*=anytime' && ok || bad "--help does not show anytime as the default"

"$bin" --domain "$sm/domain.json" --state "$sm/paper-state.json" --max-memory-mb -1 > /dev/null 2> "$tmp/e"
[ $? -eq 2 ] && ok || bad "a negative memory limit should exit 2"

"$bin" --domain "$sm/domain.json" --state "$sm/paper-state.json" --algorithm quantum > /dev/null 2> "$tmp/e"
[ $? -eq 2 ] && ok || bad "unknown algorithm should exit 2"
"$bin" --help | grep -qi 'usage: situate-infer' && ok || bad "--help"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
