#!/usr/bin/python3
"""The paper's whole run over two processes (issue 4): situate-server --robot dds commanding
situate-sim over Cyclone DDS on loopback.

usage: dds_run_test.py BIN_DIR SOURCE_DIR [--secure | --secure-child | --ros2]

Both processes run with CYCLONEDDS_URI on deploy/cyclonedds-loopback.xml and on a DDS domain
of their own (from this process's pid), so parallel tests do not meet. A kiosk orders a soda;
the order must end delivered after the paper's two cycles. Every wait is bounded.

--secure: the same run over DDS Security (issue 17, item 1): both on
deploy/cyclonedds-loopback-secure.xml, each with its own identity from a test PKI that
deploy/security/make-test-pki.sh makes in the temporary directory (the server's and the
robot's, SITUATE_DDS_SECURITY).

--ros2: the same run over the ROS 2 profile (issue 16): both with --dds-profile ros2, so that
every message goes on ROS 2's names and types (docs/ros2.md) in the namespace /golem.

--secure-child: the same over DDS Security with situate-server --robot sim, the simulator the
server's child, which takes the robot's identity from SITUATE_SIM_DDS_SECURITY. First the
control: without that variable the child has the server's identity, whose permissions do not
let it write the robot's topics, so the link never comes alive.
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

from harness import Checks, order_end, request, stop, wait_for

OPERATOR = "dds-test-operator-token"
KIOSK = "dds-test-kiosk-token"
check = Checks()


def sim_child_of(pid):
    """The pid of the server's situate-sim child, or None."""
    try:
        with open("/proc/%d/task/%d/children" % (pid, pid)) as f:
            for c in f.read().split():
                with open("/proc/%s/cmdline" % c, "rb") as cmd:
                    if b"situate-sim" in cmd.read():
                        return int(c)
    except OSError:
        pass
    return None


def control_without_the_childs_identity(bin_dir, src, env, world, domain, tmp):
    """The server's identity given to its child too: the robot's topics refuse it."""
    server = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--robot", "sim", "--dds-domain", domain,
                               "--world", world, "--port", "0", "--db", os.path.join(tmp, "control.db")],
                              cwd=src, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline().strip()
        check(line.startswith("listening on http://127.0.0.1:"), "control: the server listens (%r)" % line)
        port = int(line.rsplit(":", 1)[1]) if line.startswith("listening") else 0
        link = None
        for _ in range(15):
            st, j = request(port, "GET", "/api/v1/state", OPERATOR)
            link = j.get("robot", {}).get("link") if st == 200 else None
            if link == "alive":
                break
            time.sleep(0.2)
        check(link != "alive", "control: a child with the server's identity never joins (link %r)" % link)
    finally:
        server.send_signal(signal.SIGTERM)
        _, err = server.communicate(timeout=30)
    check("Not Allowed By Security" in err,
          "control: the child's writers are refused by DDS Security (%r)" % err[-400:])


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    if sys.argv[3:] not in ([], ["--secure"], ["--secure-child"], ["--ros2"]):
        sys.exit("usage: dds_run_test.py BIN_DIR SOURCE_DIR [--secure | --secure-child | --ros2]")
    profile = ["--dds-profile", "ros2"] if sys.argv[3:] == ["--ros2"] else []
    child = sys.argv[3:] == ["--secure-child"]
    secure = sys.argv[3:] == ["--secure"] or child
    domain = str(100 + os.getpid() % 100)
    config = "cyclonedds-loopback-secure.xml" if secure else "cyclonedds-loopback.xml"
    env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(src, "deploy", config),
               SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
    sim_env = dict(env)
    world = os.path.join(src, "robot", "sim", "worlds", "paper.json")
    with tempfile.TemporaryDirectory() as tmp:
        if secure:
            pki = os.path.join(tmp, "pki")
            made = subprocess.run(["bash", os.path.join(src, "deploy", "security", "make-test-pki.sh"), pki],
                                  capture_output=True, text=True)
            check(made.returncode == 0, "the test PKI is made (%s)" % made.stderr.strip())
            env["SITUATE_DDS_SECURITY"] = os.path.join(pki, "server")
            sim_env["SITUATE_DDS_SECURITY"] = os.path.join(pki, "robot")
        if child:
            control_without_the_childs_identity(bin_dir, src, env, world, domain, tmp)
            env["SITUATE_SIM_DDS_SECURITY"] = sim_env["SITUATE_DDS_SECURITY"]
            sim = None
            server = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--robot", "sim", "--dds-domain",
                                       domain, "--sim-time-scale", "0.05", "--world", world, "--port", "0",
                                       "--db", os.path.join(tmp, "child.db")],
                                      cwd=src, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        else:
            # Moves take their travel time at a small scale (the paper's run moves about 10 m: 0.5 s).
            sim = subprocess.Popen([os.path.join(bin_dir, "situate-sim"), "--world", world, "--dds-domain", domain,
                                    "--time-scale", "0.05"] + profile,
                                   env=sim_env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            server = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--robot", "dds", "--dds-domain",
                                       domain, "--world", world, "--port", "0", "--db", os.path.join(tmp, "dds.db")]
                                      + profile,
                                      cwd=src, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = server.stdout.readline().strip()
            check(line.startswith("listening on http://127.0.0.1:"), "the server listens (%r)" % line)
            port = int(line.rsplit(":", 1)[1])
            st, j = request(port, "GET", "/api/v1/state", OPERATOR)
            check(st == 200 and j["robot"]["kind"] == ("sim" if child else "dds"),
                  "the server commands a robot over DDS (%r)" % (j.get("robot", {}).get("kind") if st == 200 else st))
            sim_pid = sim.pid if sim else wait_for("the simulator child", lambda: sim_child_of(server.pid), 15)[0]
            check(sim_pid is not None, "the simulator runs (as the server's child with --secure-child)")
            if secure and sim_pid is not None:
                # Both ends really run Cyclone's security plugins (tests/dds/secure_link_test.cpp
                # shows what they refuse).
                for name, pid in (("situate-server", server.pid), ("situate-sim", sim_pid)):
                    with open("/proc/%d/maps" % pid) as maps:
                        loaded = maps.read()
                    check(all("libdds_security_%s.so" % lib in loaded for lib in ("auth", "ac", "crypto")),
                          "%s runs the DDS Security plugins" % name)
            st, j = request(port, "POST", "/api/v1/orders", KIOSK, {"item": "soda"})
            check(st == 202, "the kiosk's order is accepted (%d)" % st)
            oid = j["id"] if st == 202 else 0

            status = order_end(port, KIOSK, oid, 60)
            check(status == "delivered", "the soda is delivered over DDS (status %s)" % status)
            st, j = request(port, "GET", "/api/v1/cycles", OPERATOR)
            cycles = sorted(j["cycles"], key=lambda c: c["number"]) if st == 200 else []
            check(len(cycles) == 2, "two inference cycles, as in the paper (%d)" % len(cycles))
            if len(cycles) == 2:
                check(cycles[0]["chosen"]["plan"] == ["move(shelf1)", "search(soup)", "grasp(soup)", "move(shelf2)",
                                                      "release(soup)", "search(soda)", "grasp(soda)",
                                                      "move(customer)", "release(soda)"], "the paper's first plan")
                check(cycles[1]["chosen"]["decision"] == ["bring(soda,shelf3)"], "the second cycle finds the soda on shelf3")
            st, j = request(port, "GET", "/api/v1/world", OPERATOR)
            truth = (j["true"] or {}) if st == 200 else {}
            check(truth.get("shelf2") == ["cereal", "soup"] and not any("soda" in items for items in truth.values()),
                  "a simulator tells its true world over DDS (situate/sim/truth): the soup on shelf2, the soda "
                  "gone with the customer (%r)" % truth)
        finally:
            stop([("situate-server", server)] + ([("situate-sim", sim)] if sim else []), check)
    check.finish()


if __name__ == "__main__":
    main()
