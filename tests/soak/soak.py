#!/usr/bin/env python3
"""The soak (issue 17, item 7): situate-server with its simulator under a long, mixed load, and
what it holds sampled every minute. Not part of `make test` (30 minutes by default).

    tests/soak/soak.py [--minutes 30] [--kiosks 12] [--bin build/bin] [--out .cache/soak]

While it runs:
- kiosks (one token each) order random products of the stocked store
  (robot/sim/worlds/busy-store.json) as the kiosk page does: an order, its status every second
  until it ends, a pause of about --order-interval s, the next; out of stock (409) is an
  answer, not a failure;
- an operator answers every pending help request (check(robot) with resume, anything else with
  give_up), engages the emergency stop for 2 s every 90 s, and resets the world (a restock,
  which restarts the simulator with the world) every 5 minutes;
- the simulator is killed with SIGKILL every 4 minutes (the server starts it again and asks
  for help, which the operator answers);
- WebSocket subscribers connect to /api/v1/stream, read for 1-10 s and vanish (half of them
  close cleanly, half drop the TCP connection);
- every minute: the server's resident memory, open file descriptors and threads, the database
  with its WAL, the simulator's resident memory, and the latency of the kiosks' requests of
  that minute (p50, p99, max) and of GET /api/v1/state.

Writes OUT/soak.csv and OUT/soak.svg (the plot RELIABILITY.md shows) and prints a summary:
what grew between the fifth minute and the last. Exit 1 when the server died or stopped
answering; growth is reported, not judged (it needs a person's reading: a database grows by
design until retention trims it).
"""
import argparse
import base64
import csv
import json
import os
import random
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SRC, "tests", "api"))
from harness import request  # noqa: E402

OPERATOR = "soak-operator-token-0123"
PRODUCTS = ["soda", "beer", "soup", "biscuits", "cereal"]
WORLD = "busy-store"


def proc_status(pid):
    """VmRSS in KiB and the thread count of a process (0, 0 when it is gone)."""
    rss = threads = 0
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
                elif line.startswith("Threads:"):
                    threads = int(line.split()[1])
    except OSError:
        pass
    return rss, threads


def open_fds(pid):
    try:
        return len(os.listdir("/proc/%d/fd" % pid))
    except OSError:
        return 0


def file_size(path):
    try:
        return os.path.getsize(path)
    except OSError:
        return 0


def percentile(values, p):
    if not values:
        return 0.0
    v = sorted(values)
    return v[min(len(v) - 1, int(round(p / 100.0 * (len(v) - 1))))]


class Soak:
    def __init__(self, args):
        self.args = args
        self.stop = threading.Event()
        self.lock = threading.Lock()
        self.latencies = []  # seconds, the kiosks' requests since the last sample
        self.counts = {}  # status -> count, over the whole run
        self.ended = {}  # delivered / failed -> orders the kiosks saw end
        self.events = {"sim_kills": 0, "resets": 0, "estops": 0, "help_answered": 0,
                       "subscribers": 0, "errors": 0}
        self.tmp = tempfile.mkdtemp(prefix="situate-soak-")
        self.db = os.path.join(self.tmp, "situate.db")
        self.kiosks = ["soak-kiosk-%02d-token" % i for i in range(args.kiosks)]
        config = os.path.join(self.tmp, "config.json")
        with open(config, "w") as f:
            json.dump({"tokens": [{"token": OPERATOR, "role": "operator", "name": "operator"}] +
                       [{"token": t, "role": "kiosk", "name": "kiosk-%d" % i} for i, t in enumerate(self.kiosks)],
                       "world": "robot/sim/worlds/%s.json" % WORLD, "help_timeout_s": 120,
                       "limits": {"bad_tokens_per_minute": 0}}, f)
        env = dict(os.environ, CYCLONEDDS_URI="file://" + os.path.join(SRC, "deploy", "cyclonedds-loopback.xml"))
        self.err = open(os.path.join(args.out, "server.err"), "w")
        self.proc = subprocess.Popen([os.path.join(args.bin, "situate-server"), "--config", config, "--port", "0",
                                      "--db", self.db, "--sim-time-scale", str(args.time_scale)],
                                     cwd=SRC, env=env, stdout=subprocess.PIPE, stderr=self.err, text=True)
        line = self.proc.stdout.readline().strip()
        if not line.startswith("listening on http://127.0.0.1:"):
            raise SystemExit("soak: the server did not start (%r); see %s/server.err" % (line, args.out))
        self.port = int(line.rsplit(":", 1)[1])

    # ---- the load -------------------------------------------------------------------------
    def call(self, method, path, token, body=None):
        t0 = time.monotonic()
        try:
            st, j = request(self.port, method, path, token, body)
        except OSError:
            st, j = 0, None
        return st, j, time.monotonic() - t0

    def count(self, st):
        with self.lock:
            self.counts[st] = self.counts.get(st, 0) + 1

    def timed(self, method, path, token, body=None):
        st, j, dt = self.call(method, path, token, body)
        self.count(st)
        with self.lock:
            self.latencies.append(dt)
        return st, j

    def kiosk(self, token, seed):
        """As the kiosk page does: an order, then its status every second until it ends (at most
        two minutes), then a pause of about --order-interval seconds."""
        rnd = random.Random(seed)
        self.stop.wait(rnd.uniform(0, self.args.order_interval))
        while not self.stop.is_set():
            st, j = self.timed("POST", "/api/v1/orders", token, {"item": rnd.choice(PRODUCTS)})
            if st == 202 and j and "id" in j:
                until = time.monotonic() + 120
                while not self.stop.is_set() and time.monotonic() < until:
                    self.stop.wait(1.0)
                    st2, o = self.timed("GET", "/api/v1/orders/%d" % j["id"], token)
                    if st2 == 200 and o and o.get("status") in ("delivered", "failed"):
                        with self.lock:
                            self.ended[o["status"]] = self.ended.get(o["status"], 0) + 1
                        break
            self.stop.wait(rnd.uniform(0.5, 1.5) * self.args.order_interval)

    def operator(self):
        rnd = random.Random(7)
        start = time.monotonic()
        next_estop, next_reset, next_kill = start + 90, start + 300, start + 240
        while not self.stop.is_set():
            st, j, _ = self.call("GET", "/api/v1/help?status=pending", OPERATOR)
            for h in (j or {}).get("help") or [] if st == 200 else []:
                answer = "resume" if h.get("question") == "check(robot)" else "give_up"
                st2, _, _ = self.call("POST", "/api/v1/help/%d/answer" % h["id"], OPERATOR, {"answer": answer})
                if st2 == 200:
                    self.events["help_answered"] += 1
            now = time.monotonic()
            if now >= next_estop:
                self.call("POST", "/api/v1/emergency-stop", OPERATOR, {"engaged": True})
                self.stop.wait(2)
                self.call("POST", "/api/v1/emergency-stop", OPERATOR, {"engaged": False})
                self.events["estops"] += 1
                next_estop = now + 90
            if now >= next_reset:
                st2, _, _ = self.call("POST", "/api/v1/reset", OPERATOR, {"world": WORLD})
                if st2 == 202:  # accepted: the worker resets, the simulator restarts with it
                    self.events["resets"] += 1
                next_reset = now + 300
            if now >= next_kill:
                st2, h, _ = self.call("GET", "/api/v1/health", "")
                pid = (h or {}).get("robot_detail", {}).get("sim_pid", 0) if st2 == 200 else 0
                if pid:
                    try:
                        os.kill(pid, signal.SIGKILL)
                        self.events["sim_kills"] += 1
                    except OSError:
                        pass
                next_kill = now + 240
            self.stop.wait(rnd.uniform(0.5, 1.5))

    def subscriber(self, seed):
        rnd = random.Random(seed)
        while not self.stop.is_set():
            try:
                s = socket.create_connection(("127.0.0.1", self.port), timeout=5)
                key = base64.b64encode(os.urandom(16)).decode()
                s.sendall(("GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\n"
                           "Connection: Upgrade\r\nSec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n"
                           "Authorization: Bearer %s\r\n\r\n" % (self.port, key, OPERATOR)).encode())
                self.events["subscribers"] += 1
                until = time.monotonic() + rnd.uniform(1, 10)
                s.settimeout(0.5)
                while time.monotonic() < until and not self.stop.is_set():
                    try:
                        if not s.recv(65536):
                            break
                    except socket.timeout:
                        pass
                if rnd.random() < 0.5:  # a clean close frame (masked, as a client must send it)
                    mask = os.urandom(4)
                    payload = bytes(b ^ mask[i % 4] for i, b in enumerate(b"\x03\xe8"))
                    s.sendall(b"\x88\x82" + mask + payload)
                s.close()
            except OSError:
                self.events["errors"] += 1
            self.stop.wait(rnd.uniform(0.2, 2.0))

    # ---- the samples ----------------------------------------------------------------------
    def sample(self, minute):
        with self.lock:
            lat, self.latencies = self.latencies, []
        st, _, probe = self.call("GET", "/api/v1/state", OPERATOR)
        rss, threads = proc_status(self.proc.pid)
        _, h, _ = self.call("GET", "/api/v1/health", "")
        sim_pid = (h or {}).get("robot_detail", {}).get("sim_pid", 0)
        sim_rss, _ = proc_status(sim_pid) if sim_pid else (0, 0)
        return {
            "minute": minute, "rss_mib": round(rss / 1024.0, 1), "fds": open_fds(self.proc.pid),
            "threads": threads,
            "db_mib": round((file_size(self.db) + file_size(self.db + "-wal")) / 1048576.0, 2),
            "sim_rss_mib": round(sim_rss / 1024.0, 1), "requests": len(lat),
            "p50_ms": round(percentile(lat, 50) * 1e3, 1), "p99_ms": round(percentile(lat, 99) * 1e3, 1),
            "max_ms": round(max(lat) * 1e3 if lat else 0.0, 1),
            "state_ms": round(probe * 1e3, 1) if st == 200 else -1,
        }

    def run(self):
        threads = [threading.Thread(target=self.kiosk, args=(t, i), daemon=True) for i, t in enumerate(self.kiosks)]
        threads.append(threading.Thread(target=self.operator, daemon=True))
        threads += [threading.Thread(target=self.subscriber, args=(100 + i,), daemon=True) for i in range(self.args.subscribers)]
        for t in threads:
            t.start()
        rows = []
        start = time.monotonic()
        ok = True
        for minute in range(1, self.args.minutes + 1):
            while time.monotonic() < start + 60 * minute:
                time.sleep(1)
                if self.proc.poll() is not None:
                    print("soak: the server exited with %s at minute %d" % (self.proc.returncode, minute), flush=True)
                    ok = False
                    break
            if not ok:
                break
            row = self.sample(minute)
            rows.append(row)
            print("soak: " + "  ".join("%s=%s" % kv for kv in row.items()), flush=True)
            if row["state_ms"] < 0:
                print("soak: the server did not answer GET /api/v1/state", flush=True)
        self.stop.set()
        for t in threads:
            t.join(timeout=15)
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                ok = False
        return ok, rows


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def write_svg(path, rows, title):
    """Five small panels, one per figure, against the minute: a plain SVG, no plotting library."""
    panels = [("rss_mib", "server resident memory (MiB)"), ("fds", "open file descriptors"),
              ("threads", "threads"), ("db_mib", "database + WAL (MiB)"),
              ("p99_ms", "kiosk request latency p99 (ms)")]
    w, ph, pad = 640, 120, 40
    height = 30 + len(panels) * (ph + pad)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">' % (w, height),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="10" y="18" font-size="13">%s</text>' % title]
    xs = [r["minute"] for r in rows]
    x0, x1 = min(xs), max(xs)
    for i, (key, label) in enumerate(panels):
        top = 30 + i * (ph + pad) + 15
        ys = [float(r[key]) for r in rows]
        lo, hi = 0.0, max(ys) * 1.1 or 1.0
        def px(x):
            return 60 + (x - x0) / float(max(1, x1 - x0)) * (w - 80)
        def py(y):
            return top + ph - (y - lo) / (hi - lo) * ph
        out.append('<text x="60" y="%d">%s</text>' % (top - 4, label))
        out.append('<rect x="60" y="%d" width="%d" height="%d" fill="none" stroke="#999"/>' % (top, w - 80, ph))
        out.append('<text x="55" y="%d" text-anchor="end">%g</text>' % (top + 10, round(hi, 1)))
        out.append('<text x="55" y="%d" text-anchor="end">0</text>' % (top + ph))
        out.append('<polyline fill="none" stroke="#1f6feb" stroke-width="1.5" points="%s"/>' %
                   " ".join("%.1f,%.1f" % (px(x), py(y)) for x, y in zip(xs, ys)))
        out.append('<text x="%d" y="%d" text-anchor="end">minute %d</text>' % (w - 20, top + ph + 14, x1))
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=int, default=30)
    ap.add_argument("--kiosks", type=int, default=12)
    ap.add_argument("--order-interval", type=float, default=15.0,
                    help="seconds a kiosk waits, give or take half, after its order ended before the next")
    ap.add_argument("--subscribers", type=int, default=4, help="WebSocket subscribers connecting and vanishing at once")
    ap.add_argument("--time-scale", type=float, default=0.1, help="the simulator's --time-scale (moves take 10%% of the domain's times)")
    ap.add_argument("--bin", default=os.path.join(SRC, "build", "bin"))
    ap.add_argument("--out", default=os.path.join(SRC, ".cache", "soak"))
    args = ap.parse_args()
    if args.minutes < 1:
        ap.error("--minutes must be at least 1")
    os.makedirs(args.out, exist_ok=True)
    soak = Soak(args)
    print("soak: situate-server pid %d on port %d for %d minutes, %d kiosks, %d subscribers; output in %s" %
          (soak.proc.pid, soak.port, args.minutes, args.kiosks, args.subscribers, args.out), flush=True)
    ok, rows = soak.run()
    if not rows:
        print("soak: no samples")
        return 1
    write_csv(os.path.join(args.out, "soak.csv"), rows)
    write_svg(os.path.join(args.out, "soak.svg"), rows,
              "situate-server soak: %d minutes, %d kiosks (%s)" % (len(rows), args.kiosks, time.strftime("%Y-%m-%d")))
    base = rows[min(4, len(rows) - 1)]
    last = rows[-1]
    print("soak: requests by status: %s" % json.dumps(dict(sorted((str(k), v) for k, v in soak.counts.items()))))
    print("soak: orders the kiosks saw end: %s" % json.dumps(soak.ended))
    print("soak: events: %s" % json.dumps(soak.events))
    for key in ("rss_mib", "fds", "threads", "db_mib", "sim_rss_mib", "p99_ms"):
        print("soak: %-12s minute %d: %-8s last (minute %d): %-8s max: %s" %
              (key, base["minute"], base[key], last["minute"], last[key], max(r[key] for r in rows)))
    lat = [r["p50_ms"] for r in rows]
    print("soak: kiosk p50 over the minutes: median %.1f ms" % statistics.median(lat))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
