#!/usr/bin/python3
"""The emergency stop against the real server and its simulator (issue 4: the autonomous
reactive systems below the dialogue manager).

usage: estop_test.py BIN_DIR SOURCE_DIR

situate-server --robot sim --sim-time-scale 2: situate-sim is the server's child (its log goes
to the server's stderr), and its moves take twice the domain's travel time in seconds.
1. The paper's soda order. Once the robot is under way (the simulator logs each move's start
   and end), POST /api/v1/emergency-stop: the robot stops by itself, the move ends stopped by
   the emergency stop with the robot where it came from, and it never arrives, even after the
   move's whole travel time has passed; the order is still being served, the state shows the
   stop.
2. POST /api/v1/emergency-stop {"engaged": false}: the dialogue manager performs the stopped
   move again, the robot arrives, and the order is delivered (the simulator's true world: the
   soda at the customer).
Every wait is bounded; the measured times are printed.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

from harness import Checks, request, wait_for

OPERATOR = "estop-operator-token"
KIOSK = "estop-kiosk-token"
SCALE = 2.0
check = Checks()


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    with open(os.path.join(src, "inference", "domains", "supermarket", "domain.json")) as f:
        d = json.load(f)
    position = {l["id"]: l["position"] for l in d["locations"]}
    tpd = d["planning"].get("time_per_distance", 1.0)

    with tempfile.TemporaryDirectory() as tmp:
        config = os.path.join(tmp, "config.json")
        with open(config, "w") as f:
            json.dump({"tokens": [{"token": OPERATOR, "role": "operator", "name": "op"},
                                  {"token": KIOSK, "role": "kiosk", "name": "kiosk-1"}]}, f)
        env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", "cyclonedds-loopback.xml"))
        env.pop("SITUATE_OPERATOR_TOKEN", None)
        env.pop("SITUATE_KIOSK_TOKEN", None)
        proc = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--config", config, "--port", "0",
                                 "--db", os.path.join(tmp, "estop.db"), "--sim-time-scale", str(SCALE)],
                                cwd=src, env=env, stdout=subprocess.PIPE,
                                stderr=open(os.path.join(tmp, "server.err"), "w"), text=True)
        try:
            line = proc.stdout.readline().strip()
            check(line.startswith("listening on http://127.0.0.1:"), "the server listens (%r)" % line)
            port = int(line.rsplit(":", 1)[1]) if line else 0

            def get(path, token=OPERATOR):
                try:
                    return request(port, "GET", path, token)
                except OSError:
                    return 0, None

            def order(oid):
                st, o = get("/api/v1/orders/%d" % oid)
                return o if st == 200 else {}

            def log():
                with open(os.path.join(tmp, "server.err")) as f:
                    return f.read()

            def health_link():
                st, h = get("/api/v1/health", token="")
                return st == 200 and h.get("robot_detail", {}).get("link") == "alive"

            up, _ = wait_for("the simulator", health_link, 20)
            check(up, "the child simulator is up")

            # 1. Under way, stopped.
            st, o = request(port, "POST", "/api/v1/orders", KIOSK, {"item": "soda"})
            check(st == 202, "the order is accepted (%d)" % st)
            oid = o["id"] if st == 202 else 0
            moving, _ = wait_for("a move under way",
                                 lambda: re.search(r"situate-sim: move (\w+) -> (\w+): under way, ([0-9.]+) s", log()), 60)
            check(moving is not None, "the robot is under way")
            t0 = time.time()
            origin, dest, seconds = (moving.group(1), moving.group(2), float(moving.group(3))) if moving else ("", "", 0.0)
            check(origin in position and dest in position and
                  abs(seconds - math.dist(position[origin], position[dest]) * tpd * SCALE) < 0.01,
                  "the move takes the domain's travel time x the scale (%s -> %s, %.2f s)" % (origin, dest, seconds))
            st, j = request(port, "POST", "/api/v1/emergency-stop", OPERATOR, {"engaged": True})
            check(st == 200 and j.get("emergency_stop") is True, "the emergency stop is engaged (%d %r)" % (st, j))
            line = "situate-sim: move %s -> %s: stopped (emergency_stop)" % (origin, dest)
            stopped, t = wait_for("the move stopped", lambda: line in log(), 10)
            print("moving %s -> %s (%.2f s): stopped %.3f s after the request" % (origin, dest, seconds, t), flush=True)
            check(stopped, "the move is stopped by the emergency stop")
            check("the robot is at %s" % origin in log(), "the robot is where it came from")
            # It never arrives: wait out the whole move, and more.
            time.sleep(max(0.0, seconds - (time.time() - t0)) + 0.5)
            arrived = "situate-sim: move %s -> %s: arrived" % (origin, dest)
            check(arrived not in log(), "after the move's whole travel time the robot has not arrived at %s" % dest)
            st, s = get("/api/v1/state")
            check(st == 200 and s.get("emergency_stop") is True, "the state shows the emergency stop")
            held, _ = wait_for("state.robot.reactive", lambda: get("/api/v1/state")[1].get("robot", {}).get("reactive")
                               == "emergency_stop", 5)
            check(held, "the state shows what holds the robot: robot.reactive = emergency_stop")
            check(order(oid).get("status") == "in_progress", "the order is still being served (%r)" % order(oid))

            # 2. Released: the stopped move is performed again and the order completes.
            st, j = request(port, "POST", "/api/v1/emergency-stop", OPERATOR, {"engaged": False})
            check(st == 200 and j.get("emergency_stop") is False, "the emergency stop is released (%d %r)" % (st, j))
            done, t = wait_for("the order delivered", lambda: order(oid).get("status") in ("delivered", "failed"), 120)
            print("released: the order ended %.1f s later: %r" % (t, order(oid).get("status")), flush=True)
            check(order(oid).get("status") == "delivered", "the order is delivered after the release (%r)" % order(oid))
            check(arrived in log(), "the stopped move was performed again and arrived")
            st, s = get("/api/v1/state")
            check(st == 200 and s.get("robot", {}).get("reactive") == "", "nothing holds the robot after the release (%r)"
                  % s.get("robot", {}).get("reactive"))
            st, w = get("/api/v1/world")
            truth = w.get("true", {}) if st == 200 else {}
            check(st == 200 and truth.get("shelf2") == ["cereal", "soup"] and
                  not any("soda" in items for items in truth.values()),
                  "the simulator's truth: the soup on shelf2, the soda gone with the customer (%r)" % truth)
        finally:
            if proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
    check.finish()


if __name__ == "__main__":
    main()
