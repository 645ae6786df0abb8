#!/usr/bin/python3
"""A frozen robot is lost the same way as a killed one (issue 17, item 3).

usage: frozen_robot_test.py BIN_DIR SOURCE_DIR

The paper's soda order is under way through the server's child simulator, with moves that take
time (--sim-time-scale 3: 3 s a metre), when the simulator is frozen with SIGSTOP in the middle
of the plan's move to shelf2 (not killed: it neither exits nor answers). The server must see the
robot lost, show fear and raise the help request check(robot) as it does for a killed one,
without waiting on commands (say, face) to a robot it knows is lost. From the event log: the
link's lost event says how long before its last heartbeat came; every command logged between
it and the help request came back at once as robot_lost; the times from the last heartbeat to the lost link, the
fear and the help request are printed (figures, not the test; the bound of 3 s only tells
waiting on a command from not waiting: before the fix the help came at +4.45 s). Then the
simulator is thawed, the help request answered with resume, and the order is delivered.
"""
import json
import os
import re
import signal
import sqlite3
import sys
import tempfile
import time

import sim_child_test as sc
from harness import wait_for

check = sc.check


def check_event_log(db_path, stopped_ms):
    """The lost robot as the event log has it: the lost link with its last heartbeat, fear and
    the help request, and every command given to the robot meanwhile refused at once as lost
    (the dialogue manager may hear of the loss from the move in flight before the link's own
    event is written: the order of the three is not fixed)."""
    db = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    rows = [(t, ty, json.loads(p)) for t, ty, p in
            db.execute("SELECT time, type, payload FROM events WHERE time >= ? ORDER BY id", (int(stopped_ms) - 50,))]
    db.close()
    lost = next((r for r in rows if r[1] == "robot" and r[2].get("command") == "link" and "-> lost" in r[2].get("detail", "")), None)
    fear = next((r for r in rows if r[1] == "emotion" and r[2].get("to") == "fear"), None)
    help_ = next((r for r in rows if r[1] == "help" and r[2].get("question") == "check(robot)"), None)
    check(lost is not None and fear is not None and help_ is not None,
          "the event log has the lost link, fear and the help request (%r)" % [(t, ty, p.get("command", p.get("to", ""))) for t, ty, p in rows[:12]])
    if lost is None or fear is None or help_ is None:
        return
    m = re.search(r"the last heartbeat (\d+) ms before", lost[2]["detail"])
    check(m is not None, "the lost link says when the last heartbeat came (%r)" % lost[2]["detail"])
    heartbeat = lost[0] - (int(m.group(1)) if m else 0)
    # Every command the dialogue manager gave the robot until it asked for help came back as lost.
    given = [r for r in rows[:rows.index(help_)] if r[0] >= stopped_ms and r[1] == "robot"
             and r[2].get("command") not in ("link", "reactive")]
    waited = [r for r in given if r[2].get("failure") != "robot_lost"]
    check(given and not waited, "the commands to the frozen robot came back as lost (%r)" % given)
    print("from the last heartbeat: link lost %d ms, fear %d ms, help request %d ms (SIGSTOP %d ms after it)" % (
        lost[0] - heartbeat, fear[0] - heartbeat, help_[0] - heartbeat, stopped_ms - heartbeat), flush=True)
    check(help_[0] - heartbeat < 3000, "nothing waited on the frozen robot: help %d ms after its last heartbeat" %
          (help_[0] - heartbeat))


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        s = sc.Server(bin_dir, src, tmp, step_delay_ms=150, args=("--sim-time-scale", "3"))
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
            # The plan's steps: move(shelf1) search(soup) grasp(soup) move(shelf2) ...; once the
            # grasp is done the 3 s move to shelf2 is under way.
            moving, _ = wait_for("the plan's move to shelf2", lambda: "done (grasp(soup))" in
                                 s.state().get("situation", {}).get("reason", ""), 60, step=0.01)
            check(moving, "the robot moves to shelf2 in the first cycle's plan (%r)" %
                  s.state().get("situation", {}).get("reason"))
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
            check_event_log(s.db, stopped_ms)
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
