#!/usr/bin/python3
"""kill -9 durability of situate-server (issue 5), against the real process on 127.0.0.1.

usage: crash_test.py PATH/TO/situate-server SOURCE_DIR [ROUNDS]

Each round starts the server on a fresh database with a slowed-down robot (step_delay_ms),
places orders from the kiosk, SIGKILLs the server at a seeded random moment, restarts it on
the same database and checks: every order acknowledged with 202 is there; every cycle listed
before the kill is still listed; the orders left pending resume and end delivered, or failed
with a reason. Some order is pending at every kill (read back just before it; if the seeded
moment finds them all ended, one more is placed and the kill follows its 202), so the resume is
checked each round. Loopback only; every wait is bounded.
"""
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

import harness

OPERATOR = "crash-test-operator-token"
KIOSK = "crash-test-kiosk-token"
check = harness.Checks()
cycles_checked = 0  # cycles seen before a kill and looked for after it, over all rounds
pending_checked = 0  # orders pending at a kill, whose resume after it was checked


class Server:
    def __init__(self, binary, config, db, cwd):
        env = dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
        self.proc = subprocess.Popen([binary, "--config", config, "--port", "0", "--db", db], cwd=cwd, env=env,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.proc.stdout.readline().strip()
        if not line.startswith("listening on http://127.0.0.1:"):
            self.proc.kill()
            raise SystemExit("unexpected first line %r" % line)
        self.port = int(line.rsplit(":", 1)[1])

    def request(self, method, path, token, body=None):
        return harness.request(self.port, method, path, token, body)

    def kill9(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=10)

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def one_round(binary, src, seed):
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(src, "deploy", "situate.example.json")) as f:
            config = json.load(f)
        config["step_delay_ms"] = 20  # slow enough that orders are in flight when the kill comes
        config_path = os.path.join(tmp, "config.json")
        with open(config_path, "w") as f:
            json.dump(config, f)
        db = os.path.join(tmp, "crash.db")

        s = Server(binary, config_path, db, src)
        acked = []
        for _ in range(rng.randint(3, 8)):
            st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": rng.choice(["soda", "soup", "beer"])})
            if st == 202:
                acked.append(j["id"])
        time.sleep(rng.uniform(0.0, 1.5))

        st, j = s.request("GET", "/api/v1/cycles?limit=500", OPERATOR)
        check(st == 200, "round %d: cycles listed before the kill (%d)" % (seed, st))
        cycles_before = {c["id"] for c in j["cycles"]} if st == 200 else set()
        global cycles_checked, pending_checked
        cycles_checked += len(cycles_before)

        def pending():
            out = []
            for oid in acked:
                st, o = s.request("GET", "/api/v1/orders/%d" % oid, KIOSK)
                if st == 200 and o["status"] not in ("delivered", "failed"):
                    out.append(oid)
            return out
        left = pending()
        if not left:
            # Every order ended before the seeded moment: one more, killed right after its 202
            # (it waits for the robot, or is just taken up).
            for item in ["soup", "beer", "soda", "biscuits", "cereal"]:
                st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": item})
                if st == 202:
                    acked.append(j["id"])
                    left = [j["id"]]
                    break
        s.kill9()
        check(len(acked) > 0, "round %d: orders were acknowledged before the kill" % seed)
        check(len(left) > 0, "round %d: an order was pending at the kill (%d of %d)" % (seed, len(left), len(acked)))
        pending_checked += len(left)

        s = Server(binary, config_path, db, src)
        try:
            st, j = s.request("GET", "/api/v1/orders?limit=500", OPERATOR)
            check(st == 200, "round %d: orders listed after the restart (%d)" % (seed, st))
            ids = {o["id"] for o in j["orders"]} if st == 200 else set()
            check(set(acked) <= ids, "round %d: every acknowledged order survived kill -9 (%d acked)" % (seed, len(acked)))
            st, j = s.request("GET", "/api/v1/cycles?limit=500", OPERATOR)
            check(st == 200, "round %d: cycles listed after the restart (%d)" % (seed, st))
            after = {c["id"] for c in j["cycles"]} if st == 200 else set()
            check(cycles_before <= after, "round %d: every cycle listed before the kill is still there (%d)"
                  % (seed, len(cycles_before)))
            # Pending orders resume: each ends delivered, or failed with a reason, within a bound.
            deadline = time.time() + 60
            final = {}
            while time.time() < deadline:
                final = {}
                for oid in acked:
                    st, o = s.request("GET", "/api/v1/orders/%d" % oid, KIOSK)
                    if st == 200 and o["status"] in ("delivered", "failed"):
                        final[oid] = o
                if len(final) == len(acked):
                    break
                time.sleep(0.2)
            check(len(final) == len(acked), "round %d: every order ended after the restart (%d of %d)"
                  % (seed, len(final), len(acked)))
            check(all(oid in final for oid in left), "round %d: the orders pending at the kill (%s) resumed and ended"
                  % (seed, [oid for oid in left if oid not in final]))
            for oid, o in final.items():
                if o["status"] == "failed":
                    check(o.get("reason"), "round %d: failed order %d says why" % (seed, oid))
        finally:
            s.stop()


def main():
    binary, src = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    for seed in range(1, rounds + 1):
        one_round(binary, src, seed)
    check(cycles_checked > 0, "some cycles were completed before a kill (%d in all)" % cycles_checked)
    print("crash: %d cycles and %d pending orders checked across the kills" % (cycles_checked, pending_checked), flush=True)
    check.finish()


if __name__ == "__main__":
    main()
