#!/usr/bin/python3
"""The DDS link between situate-server and the robot is cut mid-task and restored.

usage: dds_link_test.py BIN_DIR SOURCE_DIR

Two network namespaces stand for two hosts, joined by a veth pair: the server's side
10.77.0.1/24, the robot's 10.77.0.2/24. Each side's Cyclone DDS configuration (written by the
test) uses only its veth, multicast off, participant index auto, and the two addresses as its
only unicast peers. The test re-runs itself inside the server's namespace, so its HTTP and
WebSocket calls reach the server on that namespace's 127.0.0.1; situate-sim runs in the
robot's namespace through `ip netns exec`.

Mid-task (the kiosk's soda order on the paper's world, steps slowed) the server's end of the
link goes down. Within LOST_BOUND_S the server must report the robot lost: a pending help
request, the emotion fear, a robot event of kind robot_lost on the stream, state.robot.link
"lost"; the API keeps answering. The link comes back up: state.robot.link is "alive" again,
and once the help request is answered the order ends delivered, or failed with a reason.
Needs root and network namespaces; otherwise it exits 77 (ctest SKIP) saying why.
"""
import asyncio
import json
import os
import subprocess
import sys
import tempfile
import threading
import time

import faults

OPERATOR = "link-test-operator-token"
KIOSK = "link-test-kiosk-token"
SERVER_ADDR, ROBOT_ADDR = "10.77.0.1", "10.77.0.2"
# DdsRobot sees silence after lost_after + poll (1.05 s); a command in flight then fails and
# the dialogue manager asks for help on its next step. Generous for a loaded CI machine.
LOST_BOUND_S = 15
BACK_BOUND_S = 30
FINISH_BOUND_S = 90
check = faults.Checks()


def dds_config(interface):
    # SPDPInterval 1s: after the cut each side re-announces itself to its peer within a second
    # (the default is 30 s), so rediscovery does not wait on it.
    return """<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="%s" /></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>10</MaxAutoParticipantIndex>
      <SPDPInterval>1s</SPDPInterval>
      <Peers><Peer address="%s" /><Peer address="%s" /></Peers>
    </Discovery>
    <SharedMemory><Enable>false</Enable></SharedMemory>
  </Domain>
</CycloneDDS>
""" % (interface, SERVER_ADDR, ROBOT_ADDR)


def run(*cmd):
    return subprocess.run(list(cmd), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def outer(bin_dir, src):
    if os.geteuid() != 0:
        faults.skip("needs root for network namespaces (ip netns)")
    tag = str(os.getpid() % 100000)
    ns_server, ns_robot = "sit-srv-" + tag, "sit-rob-" + tag
    veth_server, veth_robot = "sits" + tag, "sitr" + tag
    r = run("ip", "netns", "add", ns_server)
    if r.returncode != 0:
        faults.skip("no network namespace support: ip netns add: " + r.stdout.strip())
    try:
        run("ip", "netns", "add", ns_robot)
        steps = [
            ("ip", "link", "add", veth_server, "type", "veth", "peer", "name", veth_robot),
            ("ip", "link", "set", veth_server, "netns", ns_server),
            ("ip", "link", "set", veth_robot, "netns", ns_robot),
            ("ip", "-n", ns_server, "addr", "add", SERVER_ADDR + "/24", "dev", veth_server),
            ("ip", "-n", ns_robot, "addr", "add", ROBOT_ADDR + "/24", "dev", veth_robot),
            ("ip", "-n", ns_server, "link", "set", "lo", "up"),
            ("ip", "-n", ns_robot, "link", "set", "lo", "up"),
            ("ip", "-n", ns_server, "link", "set", veth_server, "up"),
            ("ip", "-n", ns_robot, "link", "set", veth_robot, "up"),
        ]
        for s in steps:
            r = run(*s)
            if r.returncode != 0:
                faults.skip("cannot join the namespaces by a veth pair: %s: %s" % (" ".join(s), r.stdout.strip()))
        with tempfile.TemporaryDirectory() as tmp:
            for name, iface in (("server", veth_server), ("robot", veth_robot)):
                with open(os.path.join(tmp, "cyclonedds-%s.xml" % name), "w") as f:
                    f.write(dds_config(iface))
            inner = subprocess.run(["ip", "netns", "exec", ns_server, "/usr/bin/python3", os.path.abspath(__file__),
                                    bin_dir, src, "--inside", tmp, ns_robot, veth_server])
            sys.exit(inner.returncode)
    finally:
        run("ip", "netns", "del", ns_server)
        run("ip", "netns", "del", ns_robot)


class Stream:
    """The operator's event stream, read on a thread of its own into `events`."""

    def __init__(self, port):
        import websockets  # python3-websockets; only the inner run needs it
        self.events = []
        self.error = None
        self.stop = False
        uri = "ws://127.0.0.1:%d/api/v1/stream?token=%s" % (port, OPERATOR)

        async def read():
            try:
                async with websockets.connect(uri, open_timeout=10) as ws:
                    while not self.stop:
                        try:
                            msg = await asyncio.wait_for(ws.recv(), 0.5)
                        except asyncio.TimeoutError:
                            continue
                        self.events.append(json.loads(msg))
            except Exception as e:  # noqa: BLE001  (reported as a check below)
                self.error = repr(e)
        self.thread = threading.Thread(target=lambda: asyncio.run(read()), daemon=True)
        self.thread.start()

    def close(self):
        self.stop = True
        self.thread.join(timeout=5)


def inner(bin_dir, src, tmp, ns_robot, veth_server):
    world = os.path.join(src, "robot", "sim", "worlds", "paper.json")
    domain = "7"
    env = dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
    sim_log = open(os.path.join(tmp, "sim.log"), "w")
    sim = subprocess.Popen(["ip", "netns", "exec", ns_robot, os.path.join(bin_dir, "situate-sim"), "--world", world,
                            "--dds-domain", domain, "--time-scale", "0"],
                           env=dict(env, CYCLONEDDS_URI="file://" + os.path.join(tmp, "cyclonedds-robot.xml")),
                           stdout=sim_log, stderr=subprocess.STDOUT)
    config = faults.write_config(tmp, src, step_delay_ms=300)
    s = faults.Server(os.path.join(bin_dir, "situate-server"),
                      ["--config", config, "--robot", "dds", "--dds-domain", domain, "--world", world,
                       "--db", os.path.join(tmp, "link.db")], src,
                      dict(env, CYCLONEDDS_URI="file://" + os.path.join(tmp, "cyclonedds-server.xml")),
                      os.path.join(tmp, "server.log"))
    stream = None
    try:
        def state():
            st, j = s.request("GET", "/api/v1/state", OPERATOR)
            return j if st == 200 else None

        def link():
            j = state()
            return (j or {}).get("robot", {}).get("link", "absent")

        j = state()
        check(j is not None and j["robot"]["kind"] == "dds", "the server commands a robot over DDS")
        check(faults.wait_for("robot alive", lambda: link() in ("alive", "absent"), BACK_BOUND_S) and link() == "alive",
              "state.robot.link is 'alive' across the veth (%r)" % link())
        stream = Stream(s.port)
        time.sleep(0.5)
        st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": "soda"})
        check(st == 202, "the kiosk's order is accepted (%d)" % st)
        oid = j["id"] if st == 202 else 0
        # Mid-task: the robot has started on the order (a few steps of the dialogue manager).
        faults.wait_for("task under way", lambda: (state() or {}).get("steps", 0) >= 4, 30)

        check(run("ip", "link", "set", "dev", veth_server, "down").returncode == 0, "the link goes down")
        cut = time.time()

        def lost_reported():
            j = state()
            if not j:
                return None
            help_ok = bool(j.get("help")) and "lost" in (j["help"].get("reason") or "")
            fear = j.get("emotion", {}).get("emotion") == "fear"
            return j if help_ok and fear else None
        j = faults.wait_for("robot lost", lost_reported, LOST_BOUND_S)
        print("dds link: lost reported %.1f s after the cut" % (time.time() - cut), flush=True)
        check(j is not None, "within %d s: a help request saying the robot is lost, and fear (state %s)"
              % (LOST_BOUND_S, {k: (state() or {}).get(k) for k in ("help", "emotion", "robot", "status")}))
        check(link() == "lost", "state.robot.link is 'lost' while the link is down (%r)" % link())
        st, h = s.request("GET", "/api/v1/help?status=pending", OPERATOR)
        pending = (h or {}).get("help", []) if st == 200 else []
        check(len(pending) == 1, "GET /api/v1/help lists one pending request (%d)" % len(pending))
        for _ in range(5):
            st, _ = s.request("GET", "/api/v1/health", None)
            check(st == 200, "the API keeps answering with the robot lost (%d)" % st)
        robot_events = [e for e in stream.events if e.get("type") == "robot"]
        check(any("robot_lost" in json.dumps(e) for e in robot_events),
              "the stream carried a robot event of kind robot_lost (robot events: %s)" % robot_events[-4:])

        check(run("ip", "link", "set", "dev", veth_server, "up").returncode == 0, "the link comes back up")
        up = time.time()
        back = faults.wait_for("robot back", lambda: link() in ("alive", "absent"), BACK_BOUND_S) and link() == "alive"
        print("dds link: robot alive again %.1f s after the link came up" % (time.time() - up), flush=True)
        check(back is True, "state.robot.link is 'alive' again within %d s (%r)" % (BACK_BOUND_S, link()))

        if pending:
            st, a = s.request("POST", "/api/v1/help/%d/answer" % pending[0]["id"], OPERATOR,
                              {"answer": "at(robot,%s)" % ((state() or {}).get("robot_at") or "customer")})
            if st != 200:  # an answer the task cannot use: give up instead, the order then fails
                st, a = s.request("POST", "/api/v1/help/%d/answer" % pending[0]["id"], OPERATOR, {"answer": "give_up"})
            check(st == 200, "the help request is answered (%d %s)" % (st, a))

        def finished():
            st, o = s.request("GET", "/api/v1/orders/%d" % oid, KIOSK)
            return o if st == 200 and o.get("status") in ("delivered", "failed") else None
        o = faults.wait_for("order finished", finished, FINISH_BOUND_S, step=0.5)
        check(o is not None, "the order ends delivered or failed after the help (%s)"
              % (s.request("GET", "/api/v1/orders/%d" % oid, KIOSK)[1]))
        if o and o["status"] == "failed":
            check(bool(o.get("reason")), "a failed order says why")
        print("dds link: order %d ended %s" % (oid, o and o["status"]), flush=True)
        check(stream.error is None, "the stream stayed open through the fault (%s)" % stream.error)
    finally:
        if stream:
            stream.close()
        check(s.stop() == 0, "situate-server exits cleanly on SIGTERM")
        sim.terminate()
        try:
            sim.wait(timeout=20)
        except subprocess.TimeoutExpired:
            sim.kill()
        sim_log.close()
        if check.failures:
            print("server log:\n" + s.logs()[-2000:])
    check.finish()


if __name__ == "__main__":
    if len(sys.argv) > 3 and sys.argv[3] == "--inside":
        inner(sys.argv[1], sys.argv[2], *sys.argv[4:7])
    else:
        outer(sys.argv[1], sys.argv[2])
