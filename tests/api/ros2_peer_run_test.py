#!/usr/bin/python3
"""A whole order over the ROS 2 profile (issue 16) against a robot that is a ROS 2 node as far as
DDS can tell: situate-server --robot dds --dds-profile ros2 commanding situate-test-ros2-peer
(tests/dds/ros2_peer.cpp), whose endpoints are spelt out after ROS 2's name mapping with ROS 2's
default QoS and no partition, independently of Situate's profile code.

usage: ros2_peer_run_test.py BIN_DIR SOURCE_DIR [--humble | --nested]

--humble: the peer's fake Nav2 is Humble's (its result std_msgs/Empty: the goal's status alone
says how a move ended), and the server is told so by "ros2_distro": "humble" in its configuration.
--nested: the peer runs in the namespace /site/floor2/<robot>, and the server is told so by
"ros2_namespace" in its configuration.

The peer's fake Nav2 rejects the first navigation goal and cancels the second: the server takes
the first for a navigation failure (retried by its protocol) and the second for a stopped move
(performed again), and the kiosk's soda is still delivered after the paper's two cycles. Every
wait is bounded; both processes run on CYCLONEDDS_URI's loopback file and a domain of their own.
"""
import json
import os
import subprocess
import sys
import tempfile
import threading

from harness import Checks, order_end, request, stop, wait_for

OPERATOR = "ros2-test-operator-token"
KIOSK = "ros2-test-kiosk-token"
check = Checks()


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    if sys.argv[3:] not in ([], ["--humble"], ["--nested"]):
        sys.exit("usage: ros2_peer_run_test.py BIN_DIR SOURCE_DIR [--humble | --nested]")
    distro = "humble" if sys.argv[3:] == ["--humble"] else "jazzy"
    domain = str(100 + (os.getpid() + 37) % 100)
    robot = "golem_%d" % os.getpid()
    namespace = "/site/floor2/" + robot if sys.argv[3:] == ["--nested"] else "/" + robot
    env = dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
    world = os.path.join(src, "robot", "sim", "worlds", "paper.json")
    domain_file = os.path.join(src, "inference", "domains", "supermarket", "domain.json")
    with tempfile.TemporaryDirectory() as tmp:
        peer = subprocess.Popen([os.path.join(bin_dir, "situate-test-ros2-peer"), "--world", world, "--domain",
                                 domain_file, "--dds-domain", domain, "--namespace", namespace,
                                 "--ros2-distro", distro],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        lines = []
        reader = threading.Thread(target=lambda: lines.extend(iter(peer.stdout.readline, "")), daemon=True)
        reader.start()
        config = os.path.join(tmp, "situate.json")
        with open(config, "w") as f:
            json.dump({"ros2_distro": distro, "ros2_namespace": namespace}, f)
        server = subprocess.Popen([os.path.join(bin_dir, "situate-server"), "--config", config,
                                   "--robot", "dds", "--dds-profile", "ros2",
                                   "--dds-partition", robot, "--dds-domain", domain, "--world", world, "--port", "0",
                                   "--db", os.path.join(tmp, "ros2.db")],
                                  cwd=src, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = server.stdout.readline().strip()
            check(line.startswith("listening on http://127.0.0.1:"), "the server listens (%r)" % line)
            port = int(line.rsplit(":", 1)[1])

            def alive():
                st, j = request(port, "GET", "/api/v1/state", OPERATOR)
                return True if st == 200 and j["robot"]["link"] == "alive" else None

            link, _ = wait_for("the peer's heartbeat (diagnostics)", alive, 20, step=0.2)
            check(link is True, "the server sees the ROS 2 peer alive over its diagnostics")
            st, j = request(port, "POST", "/api/v1/orders", KIOSK, {"item": "soda"})
            check(st == 202, "the kiosk's order is accepted (%d)" % st)
            oid = j["id"] if st == 202 else 0

            status = order_end(port, KIOSK, oid, 90)
            check(status == "delivered", "the soda is delivered over the ROS 2 profile (status %s)" % status)
            st, j = request(port, "GET", "/api/v1/cycles", OPERATOR)
            cycles = j["cycles"] if st == 200 else []
            check(len(cycles) == 2, "two inference cycles, as in the paper (%d)" % len(cycles))
        finally:
            stop([("situate-server", server), ("situate-test-ros2-peer", peer)], check)
        reader.join(timeout=5)
        goals = [l.strip() for l in lines if l.startswith("goal ")]
        print("the peer's goals:\n  " + "\n  ".join(goals))
        check(len(goals) >= 3 and goals[0].endswith(": rejected"), "the fake Nav2 rejected the first goal")
        check(len(goals) >= 3 and goals[1].endswith(": cancelled"), "it cancelled the second")
        check(goals[:3] and goals[0].split()[2] == goals[1].split()[2] == goals[2].split()[2],
              "the server asked again for the same place each time (%r)" % goals[:3])
        check(any(l.startswith("grasp soda: done") for l in lines), "the peer grasped the soda")
        check(any(l.startswith("say: ") for l in lines), "the peer was told what to say (std_msgs/String)")
        # hri_msgs/Expression's constants; the paper's run is surprised at shelf1.
        faces = [l.strip()[len("face: "):] for l in lines if l.startswith("face: ")]
        hri = {"neutral", "happy", "surprised", "sad", "angry", "scared"}
        check(faces and set(faces) <= hri, "every face is an hri_msgs expression (%r)" % sorted(set(faces)))
        check("surprised" in faces, "the robot was surprised at shelf1 (%r)" % sorted(set(faces)))
    check.finish()


if __name__ == "__main__":
    main()
