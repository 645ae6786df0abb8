#!/usr/bin/env bash
# situate-server refuses a domain, task and world that do not fit each other before anything
# starts (no simulator is spawned, no port is opened): at start-up and with --check-config, exit
# code 2 and one line naming the file and the JSON pointer. The shipped runs pass.
set -u
bin="${1:?usage: server_setup_test.sh SITUATE_SERVER SOURCE_DIR}"
src="${2:?usage: server_setup_test.sh SITUATE_SERVER SOURCE_DIR}"
export CYCLONEDDS_URI="file://$src/deploy/cyclonedds-loopback.xml"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

config() {  # config FILE DOMAIN TASK WORLD
  python3 - "$src/deploy/situate.example.json" "$1" "$src/$2" "$src/$3" "$src/$4" "$tmp" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c.update(domain=sys.argv[3], task=sys.argv[4], world=sys.argv[5], db=sys.argv[6] + "/s.db", web_root=sys.argv[6])
json.dump(c, open(sys.argv[2], "w"))
PY
}

sm=inference/domains/supermarket
pd=inference/domains/puddle
config "$tmp/paper.json" $sm/domain.json $sm/task.json robot/sim/worlds/paper.json
config "$tmp/puddle.json" $pd/domain.json $pd/task.json robot/sim/worlds/puddle.json
config "$tmp/mixed.json" $pd/domain.json $sm/task.json robot/sim/worlds/paper.json
config "$tmp/world.json" $pd/domain.json $pd/task.json robot/sim/worlds/paper.json

for c in paper puddle; do
  "$bin" --check-config "$tmp/$c.json" > "$tmp/out" 2>&1 && ok || bad "--check-config $c: $(cat "$tmp/out")"
done

"$bin" --check-config "$tmp/mixed.json" > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && ok || bad "--check-config mixed exited $rc"
grep -q "task.json: at /tasks/1/situations/2/do: domain 'puddle' has no command search/1" "$tmp/out" && ok ||
  bad "--check-config mixed said: $(cat "$tmp/out")"

# Schema-level faults (schemas/config.schema.json, schemas/world.schema.json): the file, the
# pointer and what was wanted.
python3 - "$tmp/paper.json" "$tmp" "$src/robot/sim/worlds/paper.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["limits"]["body_bytes"] = 2000000000
json.dump(c, open(sys.argv[2] + "/range.json", "w"))
w = json.load(open(sys.argv[3]))
w["outcomes"] = "random"
json.dump(w, open(sys.argv[2] + "/random-world.json", "w"))
c = json.load(open(sys.argv[1]))
c["world"] = sys.argv[2] + "/random-world.json"
json.dump(c, open(sys.argv[2] + "/random.json", "w"))
PY
"$bin" --check-config "$tmp/range.json" > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && ok || bad "--check-config range exited $rc"
grep -q "range.json: at /limits/body_bytes: must be at most 1073741824, found 2000000000" "$tmp/out" && ok ||
  bad "--check-config range said: $(cat "$tmp/out")"
"$bin" --check-config "$tmp/random.json" > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && ok || bad "--check-config random exited $rc"
grep -q 'random-world.json: at /outcomes: must be "certain" or "seeded", found "random"' "$tmp/out" && ok ||
  bad "--check-config random said: $(cat "$tmp/out")"

# A primitive whose skill the robot cannot perform: the supermarket with its skill keys missing
# (search would default to a skill `search` no robot has), one misspelt, one undeclared.
python3 - "$tmp/paper.json" "$tmp" "$src/$sm/domain.json" <<'PY'
import json, sys
c0, tmp, domain = sys.argv[1], sys.argv[2], sys.argv[3]
def variant(name, change):
    d = json.load(open(domain))
    change(d["planning"]["primitives"])
    json.dump(d, open(f"{tmp}/{name}-domain.json", "w"))
    c = json.load(open(c0))
    c["domain"] = f"{tmp}/{name}-domain.json"
    json.dump(c, open(f"{tmp}/{name}.json", "w"))
def missing(prims):
    for p in prims:
        del p["skill"]
variant("missing", missing)
variant("misspelt", lambda prims: prims[0].update(skill="navigat(L)"))
variant("undeclared", lambda prims: prims[2].update(skill="pinch(I)"))
PY
skill_refused() {  # skill_refused NAME EXPECTED-LINE
  "$bin" --check-config "$tmp/$1.json" > "$tmp/out" 2>&1
  local rc=$?
  [ $rc -eq 2 ] && ok || bad "--check-config $1 exited $rc"
  grep -qF "$2" "$tmp/out" && ok || bad "--check-config $1 said: $(cat "$tmp/out")"
}
usual="is not a usual robot skill (navigate/1, perceive/0-1, grasp/1, release/1, say/1) and the domain's skills do not declare"
skill_refused missing "missing-domain.json: at /planning/primitives/1/skill: primitive 'search' names no skill, and its default 'search(I)' (its own name over its label) $usual 'search'"
skill_refused misspelt "misspelt-domain.json: at /planning/primitives/0/skill: 'navigat(L)' $usual 'navigat'"
skill_refused undeclared "undeclared-domain.json: at /planning/primitives/2/skill: 'pinch(I)' $usual 'pinch'"
timeout 20 "$bin" --config "$tmp/missing.json" --port 0 > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && ok || bad "start without skill keys exited $rc"
grep -qF "missing-domain.json: at /planning/primitives/1/skill: primitive 'search' names no skill" "$tmp/out" && ok ||
  bad "start without skill keys said: $(cat "$tmp/out")"
grep -q "pid" "$tmp/out" && bad "a simulator was started without skill keys: $(cat "$tmp/out")" || ok

# At start-up: refused at once, before the simulator (a started one would print its pid).
timeout 20 "$bin" --config "$tmp/world.json" --port 0 > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && ok || bad "start with the paper's world on the puddle exited $rc"
grep -q "paper.json: at /robot/at: unknown location 'customer'" "$tmp/out" && ok || bad "start said: $(cat "$tmp/out")"
grep -q "pid" "$tmp/out" && bad "a simulator was started: $(cat "$tmp/out")" || ok

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
