#!/usr/bin/python3
"""A frozen robot is lost the same way as a killed one (issue 17, item 3).

usage: frozen_robot_test.py BIN_DIR SOURCE_DIR

The paper's soda order is under way through the server's child simulator when the simulator is
frozen with SIGSTOP (not killed: it neither exits nor answers). The server must see the robot
lost, show fear and raise the help request check(robot) as it does for a killed one, without
waiting on commands (say, face) to a robot it knows is lost: the help request comes well before
the 3 s a command would wait (before the fix it came at +4.45 s). Then the simulator is thawed,
the help request answered with resume, and the order is delivered. The measured times are
printed (they are figures, not the test: the bound only tells waiting from not waiting).
"""
import os
import signal
import sys
import tempfile
import time

import sim_child_test as sc
from harness import wait_for

check = sc.check


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        s = sc.Server(bin_dir, src, tmp, step_delay_ms=150)
        pid = 0
        try:
            r = s.robot()
            check(r.get("link") == "alive", "the child simulator is up (%r)" % r)
            sc.request(s.port, "POST", "/api/v1/reports", sc.OPERATOR,
                       {"placed": [{"item": "soda", "location": "shelf1"}, {"item": "beer", "location": "shelf1"},
                                   {"item": "soup", "location": "shelf2"}, {"item": "biscuits", "location": "shelf3"}]})
            st, order = s.post("/api/v1/orders", {"item": "soda"}, token=sc.KIOSK)
            check(st == 202, "the order is accepted (%d)" % st)
            oid = order.get("id", 0)
            under_way, _ = wait_for("the plan under way",
                                    lambda: s.state().get("situation", {}).get("mode") == "plan", 30)
            check(under_way, "the robot executes the first cycle's plan")
            pid = s.robot().get("sim_pid", 0)
            check(pid > 0 and sc.alive(pid), "the simulator runs as the server's child (pid %d)" % pid)
            os.kill(pid, signal.SIGSTOP)
            stopped_ms = time.time() * 1000.0
            help_, _ = wait_for("a help request", s.pending_help, 15)
            check(help_ is not None and help_["question"] == "check(robot)", "a help request check(robot) (%r)" % help_)
            after_ms = (help_["created_ms"] - stopped_ms) if help_ else float("inf")
            print("frozen sim %d: help request %.0f ms after SIGSTOP" % (pid, after_ms), flush=True)
            check(after_ms < 3000, "nothing waited on the frozen robot: help %.0f ms after SIGSTOP" % after_ms)
            check(s.state().get("emotion", {}).get("emotion") == "fear", "the face shows fear")
            check(sc.alive(pid), "a frozen simulator is not restarted: it is still there")

            os.kill(pid, signal.SIGCONT)
            back, t = wait_for("the thawed simulator", lambda: s.robot().get("link") == "alive", 10)
            check(back, "the thawed simulator is alive again (%.2f s)" % t)
            st, _ = s.post("/api/v1/help/%d/answer" % help_["id"], {"answer": "resume"}) if help_ else (0, None)
            check(st == 200, "the help request is answered with resume (%d)" % st)
            end = s.order_ended(oid, 90)
            check(end.get("status") == "delivered", "the order is delivered after the thaw (%s: %s)" %
                  (end.get("status"), end.get("reason")))
        finally:
            if pid and sc.alive(pid):
                os.kill(pid, signal.SIGCONT)
            s.proc.send_signal(signal.SIGTERM)
            try:
                s.proc.wait(timeout=30)
            except Exception:  # noqa: BLE001 - a server that does not stop is killed
                s.proc.kill()
    check.finish()


if __name__ == "__main__":
    main()
