#!/usr/bin/python3
"""situate-server --robot sim (the default): situate-sim as the server's child over DDS, and what
happens when it dies mid-task (issue 4).

usage: sim_child_test.py BIN_DIR SOURCE_DIR

1. The server starts situate-sim itself and the paper's soda order is delivered through it.
2. Mid-task (a step delay keeps the run slow enough to be in the middle), the simulator is
   killed with SIGKILL: the server notices (robot link lost), shows fear, raises a help request
   check(robot), and keeps serving (health, orders: a new order is acknowledged). The server
   restarts its simulator by itself; answering the help with `resume` takes the plan up again
   and the order ends (delivered, or failed with a reason: the restarted simulator's world is
   the world file's again).
3. Killed again (serving biscuits): answering give_up fails that order with a reason; told by the
   operator where the soup is in the restarted simulator's world, the robot then delivers it.
4. SIGTERM stops the server and its simulator; SIGKILL of the server leaves no simulator behind.
Every wait is bounded; the measured times are printed.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from harness import Checks, request, wait_for

OPERATOR = "sim-child-operator-token"
KIOSK = "sim-child-kiosk-token"
check = Checks()


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is gone for our purpose
        with open("/proc/%d/stat" % pid) as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


class Server:
    """The default situate-server (its child simulator over DDS) on a free port; `tokens` beyond
    the operator's (default: one kiosk) and further configuration keys may be given."""

    def __init__(self, bin_dir, src, tmp, step_delay_ms, tokens=None, args=(), **config_keys):
        config = os.path.join(tmp, "config.json")
        self.db = os.path.join(tmp, "situate.db")
        with open(config, "w") as f:
            json.dump(dict({"tokens": [{"token": OPERATOR, "role": "operator", "name": "op"}] +
                            (tokens or [{"token": KIOSK, "role": "kiosk", "name": "kiosk-1"}]),
                            "step_delay_ms": step_delay_ms}, **config_keys), f)
        env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", "cyclonedds-loopback.xml"))
        env.pop("SITUATE_OPERATOR_TOKEN", None)
        env.pop("SITUATE_KIOSK_TOKEN", None)
        self.proc = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--config", config, "--port", "0",
                                      "--db", self.db] + list(args),
                                     cwd=src, env=env, stdout=subprocess.PIPE, stderr=open(os.path.join(tmp, "server.err"), "w"),
                                     text=True)
        line = self.proc.stdout.readline().strip()
        check(line.startswith("listening on http://127.0.0.1:"), "the server listens (%r)" % line)
        self.port = int(line.rsplit(":", 1)[1]) if line else 0

    def get(self, path, token=OPERATOR):
        try:
            return request(self.port, "GET", path, token)
        except OSError:
            return 0, None

    def post(self, path, body, token=OPERATOR):
        return request(self.port, "POST", path, token, body)

    def robot(self):
        st, h = self.get("/api/v1/health", token="")
        return h["robot_detail"] if st == 200 else {}

    def state(self):
        st, j = self.get("/api/v1/state")
        return j if st == 200 else {}

    def order_status(self, oid):
        st, o = self.get("/api/v1/orders/%d" % oid)
        return o if st == 200 else {}

    def order_ended(self, oid, timeout):
        o, _ = wait_for("order %d to end" % oid,
                        lambda: (lambda o: o if o.get("status") in ("delivered", "failed") else None)(self.order_status(oid)),
                        timeout)
        return o or {}

    def pending_help(self):
        st, j = self.get("/api/v1/help?status=pending")
        return j["help"][0] if st == 200 and j.get("help") else None


def kill_mid_task(s, oid, after_cycle):
    """Waits until the order is being worked on (with after_cycle: until a cycle has run), then
    SIGKILLs the simulator."""
    if after_cycle:
        wait_for("the first cycle", lambda: s.state().get("cycles", 0) >= 1, 30)
    else:
        wait_for("order %d in progress" % oid, lambda: s.order_status(oid).get("status") == "in_progress", 30)
    pid = s.robot().get("sim_pid", 0)
    check(pid > 0 and alive(pid), "the simulator runs as the server's child (pid %d)" % pid)
    os.kill(pid, signal.SIGKILL)
    t0 = time.time()
    lost, _ = wait_for("the link lost", lambda: s.robot().get("link") == "lost", 10)
    noticed = time.time() - t0
    check(lost, "the server sees the robot lost after SIGKILL of situate-sim")
    help_, _ = wait_for("a help request", s.pending_help, 15)
    helped = time.time() - t0
    print("killed sim %d: link lost after %.2f s, help request after %.2f s" % (pid, noticed, helped), flush=True)
    check(help_ is not None and help_["question"] == "check(robot)", "a help request check(robot) (%r)" % help_)
    # The help request is written the moment it is raised, the state's snapshot when the step
    # that raised it ends: the face may show fear a moment after the request appears.
    fear, _ = wait_for("fear", lambda: s.state().get("emotion", {}).get("emotion") == "fear", 5)
    check(bool(fear), "the face shows fear")
    return pid, help_


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        s = Server(bin_dir, src, tmp, step_delay_ms=150)
        try:
            r = s.robot()
            check(r.get("kind") == "sim" and r.get("link") == "alive", "the child simulator is up over DDS (%r)" % r)
            # The true world comes on its own topic, matched a little after the heartbeat's.
            def true_shelf3():
                st, j = s.get("/api/v1/world")
                return st == 200 and (j.get("true") or {}).get("shelf3") == ["soda", "biscuits"]
            told, _ = wait_for("the simulator's true world", true_shelf3, 10)
            check(told, "the simulator tells its true world over DDS")

            # 1-2. Killed mid-task; the server keeps serving; resume after its restart.
            st, o1 = s.post("/api/v1/orders", {"item": "soda"}, token=KIOSK)
            check(st == 202, "order 1 accepted")
            pid1, help1 = kill_mid_task(s, o1["id"], after_cycle=True)
            st, h = s.get("/api/v1/health", token="")
            check(st == 200, "health answers while the robot is lost")
            st, o2 = s.post("/api/v1/orders", {"item": "beer"}, token=KIOSK)
            check(st == 202, "an order is acknowledged while the robot is lost")
            back, t = wait_for("the restarted simulator", lambda: (lambda r: r.get("link") == "alive" and r.get("sim_pid") not in (0, pid1) and r)(s.robot()), 20)
            check(bool(back) and back.get("sim_restarts") == 1, "the server restarted its simulator (%r, %.2f s)" % (back, t))
            st, a = s.post("/api/v1/help/%d/answer" % help1["id"], {"answer": "resume"})
            check(st == 200, "the help request is answered with resume (%d %r)" % (st, a))
            end1 = s.order_ended(o1["id"], 90)
            check(end1.get("status") == "delivered" or (end1.get("status") == "failed" and end1.get("reason")),
                  "order 1 ends after resuming (%s: %s)" % (end1.get("status"), end1.get("reason")))
            print("order 1 after resume:", end1.get("status"), end1.get("reason"), flush=True)
            end2 = s.order_ended(o2["id"], 90)
            check(end2.get("status") == "delivered", "the order placed while lost is delivered (%s)" % end2.get("status"))

            # 3. Killed again; give up.
            st, o3 = s.post("/api/v1/orders", {"item": "biscuits"}, token=KIOSK)
            check(st == 202, "order 3 accepted")
            pid3, help3 = kill_mid_task(s, o3["id"], after_cycle=False)
            st, a = s.post("/api/v1/help/%d/answer" % help3["id"], {"answer": "give_up"})
            check(st == 200, "the help request is answered with give_up")
            end3 = s.order_ended(o3["id"], 60)
            check(end3.get("status") == "failed" and end3.get("reason"), "give_up fails order 3 with a reason (%r)" % end3.get("reason"))
            wait_for("the simulator back", lambda: s.robot().get("link") == "alive", 20)
            # The restarted simulator's world is the world file's again, so what the robot
            # believed may no longer hold (it moved the soup to shelf2 in the first one; the
            # file has it on shelf1). The operator reports where the soup is, and the robot must
            # serve it: delivered, the order after the one given up.
            st, _ = s.post("/api/v1/reports", {"placed": [{"item": "soup", "location": "shelf1"}]})
            check(st == 202, "the operator reports the soup on shelf1 (%d)" % st)
            believed, _ = wait_for("the soup believed on shelf1", lambda: any(
                b.get("item", "").split(".")[0] == "soup" and b.get("at") == "shelf1" for b in s.state().get("beliefs", [])), 20)
            check(believed, "the robot believes the report (%r)" % s.state().get("beliefs"))
            st, o4 = s.post("/api/v1/orders", {"item": "soup"}, token=KIOSK)
            check(st == 202, "order 4 accepted (%d %r)" % (st, o4))
            ended, _ = wait_for("order 4 to end or a help request",
                                lambda: s.order_status(o4["id"]).get("status") in ("delivered", "failed") or s.pending_help(), 90)
            asked = s.pending_help()
            if asked:
                s.post("/api/v1/help/%d/answer" % asked["id"], {"answer": "give_up"})
            end4 = s.order_ended(o4["id"], 60)
            check(end4.get("status") == "delivered" and not asked,
                  "the robot serves on after giving up: order 4 delivered (%s %s; %s)" % (
                      end4.get("status"), "after a help request" if asked else "",
                      json.dumps({k: s.state().get(k) for k in ("status", "situation", "help")})))
            print("order 4:", end4.get("status"), end4.get("reason"), flush=True)

            # 4. SIGTERM: the simulator goes with the server.
            pid = s.robot().get("sim_pid", 0)
            s.proc.send_signal(signal.SIGTERM)
            code = s.proc.wait(timeout=30)
            check(code == 0, "SIGTERM stops the server cleanly (%d)" % code)
            gone, _ = wait_for("the simulator to stop", lambda: not alive(pid), 10)
            check(gone, "its simulator stopped with it")
        finally:
            if s.proc.poll() is None:
                s.proc.kill()
                s.proc.wait()

        s = Server(bin_dir, src, tmp, step_delay_ms=0)
        pid = s.robot().get("sim_pid", 0)
        check(pid > 0 and alive(pid), "a new server starts its simulator")
        s.proc.kill()
        s.proc.wait()
        gone, t = wait_for("the orphan simulator to stop", lambda: not alive(pid), 10)
        check(gone, "SIGKILL of the server leaves no simulator behind (%.2f s)" % t)
        with open(os.path.join(tmp, "server.err")) as f:
            err = f.read()
        check(OPERATOR not in err and KIOSK not in err, "no token in the server's log")
    check.finish()


if __name__ == "__main__":
    main()
