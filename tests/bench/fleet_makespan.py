#!/usr/bin/python3
"""The fleet's makespan: one day's orders served by 1, 2, 3 ... robots, the same orders posted the
same way (issue 28). Not a test: it prints figures and asserts nothing about speed.

usage: tests/bench/fleet_makespan.py BIN_DIR [--robots 1,2,3] [--time-scale X] [--orders N]

Each run starts situate-server --robot sim --robots r1,..,rN on the busy store
(robot/sim/worlds/busy-store.json) with moves taking the domain's travel time x X seconds,
posts the day's orders at once (a fixed list cycling through soda, beer, soup, biscuits), and
waits until every order has ended. Printed per fleet size: the makespan (first order posted to
last order ended), the orders accepted (the rest refused as out of stock), delivered and failed,
throughput, the speed-up over one robot and its share of the ideal (N x), and the server's CPU
seconds (user + system, from /proc) over the day. tests/bench/figure_scripts_test.sh runs it
briefly so that it keeps working.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "api"))
from harness import request, stop, Checks  # noqa: E402

OPERATOR = "makespan-operator-token"
KIOSK = "makespan-kiosk-token"
DAY = ["soda", "beer", "soup", "biscuits", "soda", "soup", "beer", "soda", "soup", "soda",
       "biscuits", "beer", "soda", "soup", "soda", "beer"]


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def day(bin_dir, src, robots, scale, orders):
    tmp = tempfile.mkdtemp(prefix="situate-makespan-")
    config = os.path.join(tmp, "config.json")
    with open(config, "w") as f:
        json.dump({"tokens": [{"token": OPERATOR, "role": "operator", "name": "op"},
                              {"token": KIOSK, "role": "kiosk", "name": "kiosk-1"}],
                   "world": "robot/sim/worlds/busy-store.json"}, f)
    env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", "cyclonedds-loopback.xml"))
    env.pop("SITUATE_OPERATOR_TOKEN", None)
    env.pop("SITUATE_KIOSK_TOKEN", None)
    names = ",".join("r%d" % (i + 1) for i in range(robots))
    proc = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--config", config, "--port", "0",
                             "--db", os.path.join(tmp, "situate.db"), "--robots", names,
                             "--sim-time-scale", str(scale), "--log-level", "warn"],
                            cwd=src, env=env, stdout=subprocess.PIPE,
                            stderr=open(os.path.join(tmp, "server.err"), "w"), text=True)
    line = proc.stdout.readline().strip()
    port = int(line.rsplit(":", 1)[1])
    t_end = time.time() + 30
    while time.time() < t_end:
        st, j = request(port, "GET", "/api/v1/robots", OPERATOR)
        if st == 200 and len(j["robots"]) == robots and all(r["alive"] for r in j["robots"]):
            break
        time.sleep(0.05)
    cpu0 = cpu_seconds(proc.pid)
    t0 = time.time()
    ids = []
    for item in orders:
        st, o = request(port, "POST", "/api/v1/orders", KIOSK, {"item": item})
        if st == 202:
            ids.append(o["id"])
    ended = {}
    while len(ended) < len(ids) and time.time() - t0 < 1800:
        for oid in ids:
            if oid not in ended:
                st, o = request(port, "GET", "/api/v1/orders/%d" % oid, OPERATOR)
                if st == 200 and o["status"] in ("delivered", "failed"):
                    ended[oid] = o["status"]
        time.sleep(0.05)
    makespan = time.time() - t0
    cpu = cpu_seconds(proc.pid) - cpu0
    stop([("situate-server", proc)], Checks(), clean_exit=False)
    delivered = sum(1 for v in ended.values() if v == "delivered")
    return {"robots": robots, "makespan_s": makespan, "posted": len(orders), "orders": len(ids),
            "delivered": delivered,
            "failed": len(ended) - delivered, "unended": len(ids) - len(ended), "cpu_s": cpu}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin_dir")
    ap.add_argument("--robots", default="1,2,3")
    ap.add_argument("--time-scale", type=float, default=0.25)
    ap.add_argument("--orders", type=int, default=len(DAY))
    a = ap.parse_args()
    src = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    orders = [DAY[i % len(DAY)] for i in range(a.orders)]
    print("| robots | makespan s | accepted of posted | delivered | failed | orders/min | speed-up | of ideal | server CPU s |")
    print("|---|---|---|---|---|---|---|---|---|")
    one = None
    for n in [int(x) for x in a.robots.split(",")]:
        r = day(a.bin_dir, src, n, a.time_scale, orders)
        one = one or (r["makespan_s"] if n == 1 else None)
        speed = one / r["makespan_s"] if one else float("nan")
        print("| %d | %.1f | %d of %d | %d | %d | %.1f | %.2f | %.0f %% | %.1f |" % (
            n, r["makespan_s"], r["orders"], r["posted"], r["delivered"], r["failed"] + r["unended"],
            60.0 * r["delivered"] / r["makespan_s"], speed, 100.0 * speed / n, r["cpu_s"]), flush=True)


if __name__ == "__main__":
    main()
