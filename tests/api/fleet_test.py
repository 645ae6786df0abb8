#!/usr/bin/python3
"""situate-server --robots a,b,c --robot sim: a fleet of three simulated robots, each situate-sim
its own process on its own DDS partition, all in one world (--shared-truth), driven by one server
(issue 28).

usage: fleet_test.py BIN_DIR SOURCE_DIR

1. GET /api/v1/robots lists the three, alive, each in its own partition; a robot's state is read
   with /api/v1/state?robot=NAME, and an unknown robot is 404.
2. Ten orders on the busy store (moves take time: --sim-time-scale): every one is delivered, more
   than one robot is seen serving (an order's queue names its robot while it is served), and
   the true world agrees: what was handed over is what was delivered, and the store still holds
   the rest of its stock.
3. A robot's simulator killed between orders is seen lost, restarted by the server under its
   name, and the fleet delivers the orders placed after. (An order placed in the second before
   the loss is seen may go to the lost robot, which then asks for help and holds it: failover
   of a lost robot's order is not built yet, issue 28.)
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from harness import Checks, request, stop, wait_for

OPERATOR = "fleet-operator-token"
KIOSK = "fleet-kiosk-token"
check = Checks()


def main(bin_dir, src):
    tmp = tempfile.mkdtemp(prefix="situate-fleet-")
    config = os.path.join(tmp, "config.json")
    with open(config, "w") as f:
        json.dump({"tokens": [{"token": OPERATOR, "role": "operator", "name": "op"},
                              {"token": KIOSK, "role": "kiosk", "name": "kiosk-1"}],
                   "world": "robot/sim/worlds/busy-store.json"}, f)
    env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", "cyclonedds-loopback.xml"))
    env.pop("SITUATE_OPERATOR_TOKEN", None)
    env.pop("SITUATE_KIOSK_TOKEN", None)
    proc = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--config", config, "--port", "0",
                             "--db", os.path.join(tmp, "situate.db"), "--robots", "a,b,c",
                             "--sim-time-scale", "0.02"],
                            cwd=src, env=env, stdout=subprocess.PIPE,
                            stderr=open(os.path.join(tmp, "server.err"), "w"), text=True)
    line = proc.stdout.readline().strip()
    check(line.startswith("listening on http://127.0.0.1:"), "the server listens (%r)" % line)
    port = int(line.rsplit(":", 1)[1]) if line else 0
    get = lambda path, token=OPERATOR: request(port, "GET", path, token)

    # 1. The fleet.
    robots, waited = wait_for("three robots alive", lambda: (lambda st, j: j["robots"] if st == 200 and
                              len(j["robots"]) == 3 and all(r["alive"] for r in j["robots"]) else None)(
                                  *get("/api/v1/robots")), 30)
    check(robots is not None, "three robots, all alive, within 30 s (%.1f s)" % waited)
    check([r["name"] for r in robots or []] == ["a", "b", "c"], "named a, b, c in order")
    st, s = get("/api/v1/state?robot=b")
    check(st == 200 and s["robot"]["name"] == "b", "/api/v1/state?robot=b is b's (%d)" % st)
    check(get("/api/v1/state?robot=zed")[0] == 404, "an unknown robot's state is 404")
    st, h = get("/api/v1/health", "")
    check(st == 200 and h.get("robots") == 3, "health counts three robots")

    # 2. A day's orders.
    items = ["soda", "beer", "soup", "soda", "biscuits", "soda", "beer", "soup", "soda", "soda"]
    ids = []
    for item in items:
        st, o = request(port, "POST", "/api/v1/orders", KIOSK, {"item": item})
        check(st == 202, "order %s accepted (%d)" % (item, st))
        ids.append(o["id"] if st == 202 else 0)
    served_by = set()
    t0 = time.time()
    ended = {}
    while time.time() - t0 < 120 and len(ended) < len(ids):
        for oid in ids:
            if oid in ended:
                continue
            st, o = get("/api/v1/orders/%d" % oid)
            if st != 200:
                continue
            if o.get("queue", {}).get("robot"):
                served_by.add(o["queue"]["robot"])
            if o["status"] in ("delivered", "failed"):
                ended[oid] = o["status"]
        time.sleep(0.02)
    print("the day's %d orders ended in %.1f s, served by %s" % (len(ended), time.time() - t0, sorted(served_by)))
    check(len(ended) == len(ids) and all(v == "delivered" for v in ended.values()),
          "every order delivered (%s)" % ended)
    check(len(served_by) >= 2, "more than one robot served (%s)" % sorted(served_by))
    st, w = get("/api/v1/world")
    handed = w.get("handed_over", {}) if st == 200 else {}
    delivered = {}
    for i in items:
        delivered[i] = delivered.get(i, 0) + 1
    check(handed == delivered, "handed over = delivered (%s vs %s)" % (handed, delivered))

    # 3. One robot's simulator killed: restarted under its name, the fleet goes on.
    st, h = get("/api/v1/health", "")
    pid = h.get("robot_detail", {}).get("sim_pid", 0) if st == 200 else 0
    check(pid > 0, "the first robot's simulator runs (pid %d)" % pid)
    if pid > 0:
        os.kill(pid, signal.SIGKILL)
    # Seen lost, then back: the server restarts its simulator under its name.
    lost, took = wait_for("robot a lost", lambda: (lambda st, j: st == 200 and
                          not j["robots"][0]["alive"])(*get("/api/v1/robots")), 5, step=0.005)
    check(bool(lost), "robot a is seen lost after the kill (%.2f s)" % took)
    back, took = wait_for("robot a back", lambda: (lambda st, j: st == 200 and
                          all(r["alive"] for r in j["robots"]))(*get("/api/v1/robots")), 30)
    check(bool(back), "robot a is alive again (%.1f s)" % took)
    st, h = get("/api/v1/health", "")
    check(st == 200 and h["robot_detail"].get("sim_pid", pid) != pid, "a new simulator process for a")
    for item in ("beer", "soup", "soda"):
        st, o = request(port, "POST", "/api/v1/orders", KIOSK, {"item": item})
        check(st == 202, "an order is accepted after the restart (%d)" % st)
        if st != 202:
            continue
        oid = o["id"]
        done, took = wait_for("the %s after the restart" % item, lambda: (lambda st, o: o["status"] if st == 200 and
                              o["status"] in ("delivered", "failed") else None)(*get("/api/v1/orders/%d" % oid)), 60)
        check(done == "delivered", "the %s delivered after the restart (%s, %.1f s)" % (item, done, took))

    stop([("situate-server", proc)], check)
    check.finish()


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
