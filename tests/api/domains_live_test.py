#!/usr/bin/python3
"""The three shipped domains live: situate-server --robot sim (situate-sim as its child over
Cyclone DDS on loopback) on each domain's task and world, driven through the HTTP API, the end
state checked through GET /api/v1/world (the simulator's truth: items per place, true facts) and
GET /api/v1/state, and GET /api/v1/domain giving that domain's catalogue.

usage: domains_live_test.py BIN_DIR SOURCE_DIR

- supermarket (the paper's run): the assistant's report through POST /api/v1/reports, then a
  kiosk's order for soda; the soda ends with the customer and the soup on shelf2, after the
  paper's two cycles.
- puddle (inference/domains/puddle/task.json, robot/sim/worlds/puddle.json): no order; the
  robot walks home, finds the puddle, fixes the pipe and sweeps (domain skills over DDS); the
  simulator's true facts end with dry(door), without puddle(door) and leaking(pipe).
- ward (inference/domains/ward/task.json, robot/sim/worlds/ward.json): a kiosk's order for the
  insulin, which the courier swapped with the antibiotics; one inference cycle finds the swap,
  the insulin ends in room101 and the antibiotics in room102, delivered after a knock and a scan.

Every DDS process runs with CYCLONEDDS_URI on deploy/cyclonedds-loopback.xml. Every wait is
bounded; nothing is timed.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile

from harness import Checks, request, wait_for

OPERATOR = "domains-live-operator-token"
KIOSK = "domains-live-kiosk-token"
check = Checks()


class Server:
    """situate-server --robot sim on one domain, task and world, on a free port."""

    def __init__(self, bin_dir, src, tmp, name, domain, task, world):
        self.name = name
        env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", "cyclonedds-loopback.xml"),
                   SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
        self.err_path = os.path.join(tmp, name + ".err")
        self.proc = subprocess.Popen(
            [os.path.join(bin_dir, "situate-server"), "--robot", "sim", "--port", "0",
             "--db", os.path.join(tmp, name + ".db"),
             "--domain", os.path.join(src, domain), "--task", os.path.join(src, task),
             "--world", os.path.join(src, world)],
            cwd=src, env=env, stdout=subprocess.PIPE, stderr=open(self.err_path, "w"), text=True)
        line = self.proc.stdout.readline().strip()
        check(line.startswith("listening on http://127.0.0.1:"), "%s: the server listens (%r)" % (name, line))
        self.port = int(line.rsplit(":", 1)[1]) if line.startswith("listening") else 0

    def get(self, path, token=OPERATOR):
        try:
            st, j = request(self.port, "GET", path, token)
        except OSError:
            return 0, None
        return st, j

    def post(self, path, body, token=OPERATOR):
        return request(self.port, "POST", path, token, body)

    def state(self):
        st, j = self.get("/api/v1/state")
        return j if st == 200 else {}

    def world(self):
        st, j = self.get("/api/v1/world")
        return j if st == 200 else {}

    def cycles(self):
        st, j = self.get("/api/v1/cycles")
        return sorted(j["cycles"], key=lambda c: c["id"]) if st == 200 else []

    def pending_help(self):
        st, j = self.get("/api/v1/help?status=pending")
        return j["help"][0] if st == 200 and j.get("help") else None

    def robot_up(self):
        st, h = self.get("/api/v1/health", token="")
        return st == 200 and h.get("robot_detail", {}).get("link") == "alive"

    def order_ended(self, oid, timeout):
        """Waits until the order is delivered or failed, or the robot asks for help (then the
        order cannot end by itself); the order."""
        def ended():
            st, o = self.get("/api/v1/orders/%d" % oid, token=KIOSK)
            if st == 200 and o.get("status") in ("delivered", "failed"):
                return o
            if self.state().get("status") in ("waiting_for_help", "error", "finished"):
                return o if st == 200 else {"status": None}
            return None
        o, _ = wait_for("%s: order %d to end" % (self.name, oid), ended, timeout, step=0.1)
        return o or {}

    def settled(self, situation, timeout):
        """Waits until the robot waits for input in `situation`, or asks for help; the state."""
        def done():
            s = self.state()
            if s.get("status") == "waiting_for_input" and (s.get("situation") or {}).get("situation") == situation:
                return s
            if s.get("status") in ("waiting_for_help", "error", "finished"):
                return s
            return None
        s, _ = wait_for("%s: the robot back in %s" % (self.name, situation), done, timeout, step=0.1)
        return s or self.state()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                check(self.proc.wait(timeout=30) == 0, "%s: the server stops cleanly on SIGTERM" % self.name)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                check(False, "%s: the server stops on SIGTERM" % self.name)

    def explain(self):
        """What the robot is doing and why, and the last robot commands: for failure messages."""
        s = self.state()
        help_ = s.get("help") or {}
        return json.dumps({"status": s.get("status"), "situation": s.get("situation"),
                           "help": help_.get("reason"), "cycles": s.get("cycles")})


def catalogue_ids(s):
    st, d = s.get("/api/v1/domain", token=KIOSK)
    if st != 200:
        return None, None
    return d.get("name"), [c["id"] for c in d.get("catalogue", [])]


def order_served(s, domain, item, settle_timeout):
    """A kiosk orders `item`: accepted, delivered, and the robot settles back in its wait
    situation; returns the state then."""
    st, o = s.post("/api/v1/orders", {"item": item}, token=KIOSK)
    check(st == 202, "%s: the kiosk's order for the %s is accepted (%d)" % (domain, item, st))
    end = s.order_ended(o["id"], 90) if st == 202 else {}
    check(end.get("status") == "delivered", "%s: the %s is delivered (%s; %s)" % (domain, item, end.get("status"), s.explain()))
    return s.settled("wait", settle_timeout)


def supermarket(s):
    name, cat = catalogue_ids(s)
    check(name == "supermarket" and cat == ["soda", "beer", "soup", "cereal", "biscuits"],
          "supermarket: GET /api/v1/domain gives every item as the catalogue (%r %r)" % (name, cat))
    st, _ = s.post("/api/v1/reports", {"placed": [{"item": "soda", "location": "shelf1"},
                                                  {"item": "beer", "location": "shelf1"},
                                                  {"item": "soup", "location": "shelf2"},
                                                  {"item": "biscuits", "location": "shelf3"}]})
    check(st == 202, "supermarket: the assistant's report is accepted (%d)" % st)
    state = order_served(s, "supermarket", "soda", 30)
    check(state.get("status") == "waiting_for_input" and state["situation"]["situation"] == "wait",
          "supermarket: the robot waits for the next customer (%s)" % s.explain())
    check(state.get("cycles") == 2, "supermarket: the paper's two inference cycles (%r)" % state.get("cycles"))
    cycles = s.cycles()
    if len(cycles) == 2:
        check(cycles[0]["chosen"]["decision"] == ["rearrange(soup,shelf2)", "bring(soda,shelf2)"],
              "supermarket: the paper's first decision (%r)" % cycles[0]["chosen"]["decision"])
        check(cycles[1]["chosen"]["decision"] == ["bring(soda,shelf3)"],
              "supermarket: the second cycle finds the soda on shelf3 (%r)" % cycles[1]["chosen"]["decision"])
    truth = s.world().get("true") or {}
    check(not any("soda" in items for items in truth.values()),
          "supermarket: the soda left the store with the customer (%r)" % truth)
    check(truth.get("shelf2") == ["cereal", "soup"], "supermarket: the soup is on shelf2 (%r)" % truth.get("shelf2"))
    check(truth.get("shelf1") == ["beer"] and truth.get("shelf3") == ["biscuits"],
          "supermarket: the rest stays where it was (%r)" % truth)
    believed = {b["item"]: b["at"] for b in state.get("beliefs", [])} if isinstance(state.get("beliefs"), list) else {}
    check(believed.get("soup") == "shelf2" and "soda" not in believed and state.get("handed_over") == ["soda"],
          "supermarket: the robot believes what is true (%r)" % state.get("beliefs"))


def puddle(s):
    name, cat = catalogue_ids(s)
    check(name == "puddle" and cat == [], "puddle: GET /api/v1/domain gives an empty catalogue (%r %r)" % (name, cat))
    st, o = s.post("/api/v1/orders", {"item": "broom"}, token=KIOSK)
    check(st == 400, "puddle: nothing can be ordered (%d)" % st)
    state = s.settled("rest", 90)
    check(state.get("status") == "waiting_for_input" and state["situation"]["situation"] == "rest",
          "puddle: the robot walks home, fixes what is wrong and goes in (%s)" % s.explain())
    cycles = s.cycles()
    world = s.world()
    check(len(cycles) >= 1 and cycles[0]["chosen"]["diagnosis"] == ["break(pipe)"] and
          cycles[0]["chosen"]["decision"] == ["fix(pipe)"],
          "puddle: on a dry day the pipe is broken, and fixed (cycles %r; the robot believes %r)"
          % ([c["chosen"] for c in cycles[:1]], world.get("believed_facts")))
    facts = world.get("true_facts")
    check(facts is not None, "puddle: GET /api/v1/world carries the simulator's true facts (keys %r)" % sorted(world))
    facts = facts or []
    check("dry(door)" in facts and "puddle(door)" not in facts and "leaking(pipe)" not in facts,
          "puddle: the door is dry, no puddle, no leak in the simulator's truth (%r)" % facts)


def ward(s):
    name, cat = catalogue_ids(s)
    check(name == "ward" and cat == ["insulin", "lab_results", "antibiotics", "ointment"],
          "ward: GET /api/v1/domain gives the ward's catalogue (%r %r)" % (name, cat))
    st, o = s.post("/api/v1/orders", {"item": "gauze"}, token=KIOSK)
    check(st == 400, "ward: the ward's own stock is not in the catalogue (%d)" % st)
    state = order_served(s, "ward", "insulin", 60)
    check(state.get("status") == "waiting_for_input" and state["situation"]["situation"] == "wait",
          "ward: the robot is back at the station waiting for the next order (%s)" % s.explain())
    check(state.get("robot", {}).get("at") == "station", "ward: the robot is at the station (%r)" % state.get("robot"))
    cycles = s.cycles()
    check(len(cycles) == 1, "ward: one inference cycle (%d)" % len(cycles))
    if cycles:
        chosen = cycles[0]["chosen"]
        check("misdrop(insulin)" in chosen["diagnosis"] and "leave(antibiotics)" in chosen["diagnosis"],
              "ward: the courier dropped the insulin in the wrong room and left the antibiotics at the station (%r)"
              % chosen["diagnosis"])
        check(chosen["decision"] == ["deliver(antibiotics,room102)", "deliver(insulin,room101)"],
              "ward: deliver the insulin asked for and the antibiotics astray (%r)" % chosen["decision"])
    world = s.world()
    truth = world.get("true") or {}
    check(truth.get("room101") == ["insulin"], "ward: the insulin is in room101 (%r)" % truth)
    check(truth.get("room102") == ["antibiotics"], "ward: the antibiotics are in room102 (%r)" % truth)
    check(truth.get("station") == ["gauze"] and truth.get("room103") == ["ointment"],
          "ward: the gauze stays at the station, the ointment in room103 (%r)" % truth)
    facts = world.get("true_facts")
    check(facts is not None, "ward: GET /api/v1/world carries the simulator's true facts (keys %r)" % sorted(world))
    facts = facts or []
    for f in ("announced(room101)", "checked(insulin,room101)", "delivered(insulin,room101)",
              "announced(room102)", "checked(antibiotics,room102)", "delivered(antibiotics,room102)"):
        check(f in facts, "ward: %s in the simulator's truth (%r)" % (f, facts))


# name, domain, task, world, the configuration example that runs the same, the checks.
CASES = [
    ("supermarket", "inference/domains/supermarket/domain.json", "inference/domains/supermarket/task.json",
     "robot/sim/worlds/paper.json", "deploy/situate.example.json", supermarket),
    ("puddle", "inference/domains/puddle/domain.json", "inference/domains/puddle/task.json",
     "robot/sim/worlds/puddle.json", "deploy/situate.puddle.example.json", puddle),
    ("ward", "inference/domains/ward/domain.json", "inference/domains/ward/task.json",
     "robot/sim/worlds/ward.json", "deploy/situate.ward.example.json", ward),
]


def config_example(bin_dir, src, name, domain, task, world, path):
    """The domain's configuration example names the same files and passes --check-config."""
    with open(os.path.join(src, path)) as f:
        c = json.load(f)
    check((c.get("domain"), c.get("task"), c.get("world")) == (domain, task, world),
          "%s: %s runs this domain, task and world (%r)" % (name, path, (c.get("domain"), c.get("task"), c.get("world"))))
    r = subprocess.run([os.path.join(bin_dir, "situate-server"), "--check-config", path], cwd=src,
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 0 and r.stdout.startswith("ok: "), "%s: situate-server --check-config %s (%d %s%s)"
          % (name, path, r.returncode, r.stdout.strip(), r.stderr.strip()))


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    only = sys.argv[3:]  # optional: the names of the cases to run
    with tempfile.TemporaryDirectory() as tmp:
        for name, domain, task, world, config, run in CASES:
            if only and name not in only:
                continue
            print("--", name, flush=True)
            config_example(bin_dir, src, name, domain, task, world, config)
            s = Server(bin_dir, src, tmp, name, domain, task, world)
            try:
                if s.port:
                    up, _ = wait_for("%s: the simulator up over DDS" % name, s.robot_up, 20, step=0.1)
                    check(bool(up), "%s: the child simulator is up over DDS" % name)
                    run(s)
            finally:
                s.stop()
            with open(s.err_path) as f:
                err = f.read()
            check(OPERATOR not in err and KIOSK not in err, "%s: no token in the server's log" % name)
    check.finish()


if __name__ == "__main__":
    main()
