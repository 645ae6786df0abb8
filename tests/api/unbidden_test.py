#!/usr/bin/python3
"""A robot commanded by someone else is noticed (issue 17, item 1): two situate-servers
--robot dds on one situate-sim. Server B serves a kiosk's soda; server A, which commanded
nothing, sees the robot go from place to place in its status, its beliefs follow (its state's
robot.at), and its event log has the robot events "unbidden" saying so, while A itself commanded no move.

usage: unbidden_test.py BIN_DIR SOURCE_DIR

Every process runs with CYCLONEDDS_URI on deploy/cyclonedds-loopback.xml, on a DDS domain and
a partition of its own. Every wait is bounded.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from harness import Checks, request, stop, wait_for

OPERATOR = "unbidden-test-operator-token"
KIOSK = "unbidden-test-kiosk-token"
check = Checks()


def start_server(bin_dir, src, env, domain, partition, world, db):
    p = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--robot", "dds", "--dds-domain", domain,
                          "--dds-partition", partition, "--world", world, "--port", "0", "--db", db],
                         cwd=src, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = p.stdout.readline().strip()
    check(line.startswith("listening on http://127.0.0.1:"), "a server listens (%r)" % line)
    return p, int(line.rsplit(":", 1)[1]) if ":" in line else 0


def robot_events(bin_dir, db):
    r = subprocess.run([os.path.join(bin_dir, "situate-server"), "--db", db, "--export-run", "1"],
                       capture_output=True, text=True, timeout=30)
    run = json.loads(r.stdout) if r.returncode == 0 else {"events": []}
    return [e["payload"] for e in run["events"] if e.get("type") == "robot"]


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    domain = str(100 + (os.getpid() + 37) % 100)
    partition = "unbidden-%d" % os.getpid()
    env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", "cyclonedds-loopback.xml"),
               SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
    world = os.path.join(src, "robot", "sim", "worlds", "paper.json")
    procs = []
    with tempfile.TemporaryDirectory() as tmp:
        try:
            sim = subprocess.Popen([os.path.join(bin_dir, "situate-sim"), "--world", world, "--dds-domain", domain,
                                    "--partition", partition, "--time-scale", "0.2"],
                                   env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            procs.append(("situate-sim", sim))
            a, port_a = start_server(bin_dir, src, env, domain, partition, world, os.path.join(tmp, "a.db"))
            procs.append(("server A", a))
            b, port_b = start_server(bin_dir, src, env, domain, partition, world, os.path.join(tmp, "b.db"))
            procs.append(("server B", b))

            def a_at():
                st, j = request(port_a, "GET", "/api/v1/state", OPERATOR)
                return j["robot"].get("at") if st == 200 else None

            deadline = time.time() + 20
            while time.time() < deadline and a_at() != "customer":
                time.sleep(0.05)
            check(a_at() == "customer", "server A believes the robot at the customer, where it starts")
            time.sleep(0.5)  # (A's worker looks at the robot every 100 ms while idle)
            st, j = request(port_b, "POST", "/api/v1/orders", KIOSK, {"item": "soda"})
            check(st == 202, "server B takes the kiosk's order (%d)" % st)
            oid = j["id"] if st == 202 else 0
            seen = []  # where A believed the robot, while B served the order
            status = None
            deadline = time.time() + 60
            while time.time() < deadline:
                at = a_at()
                if at and (not seen or seen[-1] != at):
                    seen.append(at)
                st, o = request(port_b, "GET", "/api/v1/orders/%d" % oid, KIOSK)
                status = o.get("status") if st == 200 else None
                if status in ("delivered", "failed"):
                    break
                time.sleep(0.02)
            check(status == "delivered", "server B delivers the soda (status %s)" % status)
            check(any(p in seen for p in ("shelf1", "shelf2", "shelf3")),
                  "server A's beliefs follow the robot B moves (A believed it at %s)" % seen)
            # The way back to the customer ends the order; A notices it at its next idle look.
            back, _ = wait_for("server A to see the robot back at the customer",
                               lambda: a_at() == "customer", 10)
            check(back, "server A's beliefs follow the robot back to the customer")
            a.send_signal(signal.SIGTERM)
            check(a.wait(timeout=20) == 0, "server A exits cleanly")
            procs.remove(("server A", a))
            events = robot_events(bin_dir, os.path.join(tmp, "a.db"))
            unbidden = [e for e in events if e["command"] == "unbidden"]
            check(len(unbidden) >= 2, "server A logs the moves it did not command (%d robot events: %s)"
                  % (len(events), [e["command"] for e in events]))
            check(all("no command of this task did" in e["detail"] for e in unbidden),
                  "each says what was noticed (%s)" % (unbidden[:1],))
            check(not any(e["command"].startswith("move(") for e in events),
                  "server A itself commanded no move")
        finally:
            stop(procs, check, clean_exit=False)
    check.finish()


if __name__ == "__main__":
    main()
