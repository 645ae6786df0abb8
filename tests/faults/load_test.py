#!/usr/bin/python3
"""Load: 200 concurrent kiosk clients place orders while the simulated robot serves them
(in the supermarket without a hand-over place, so that no order runs out of stock).

usage: load_test.py PATH/TO/situate-server SOURCE_DIR [CLIENTS] [ORDERS_PER_CLIENT]

Each client is a thread with one HTTP/1.1 keep-alive connection to 127.0.0.1. After the load:
every order acknowledged with 202 is listed by GET /api/v1/orders exactly once, and is
delivered, failed with a reason, or still queued; nothing is listed that was not acknowledged;
the server still answers; and its VmRSS, once the queue has drained, is back within
RSS_TOLERANCE_KIB of where it stood after a warm-up (the same kind of request before the load,
so allocator pools and caches are already grown). The figures are printed for RELIABILITY.md.
"""
import http.client
import json
import os
import sys
import tempfile
import threading
import time

import faults

OPERATOR = "load-test-operator-token"
KIOSK = "load-test-kiosk-token"
ITEMS = ["soda", "beer", "soup", "cereal", "biscuits"]
RSS_TOLERANCE_KIB = 16 * 1024
FINAL_STATUSES = {"delivered", "failed"}
check = faults.Checks()


def client(port, n, index, acked, refused, errors, barrier):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    headers = {"Authorization": "Bearer " + KIOSK, "Content-Type": "application/json"}
    barrier.wait()
    for k in range(n):
        body = json.dumps({"item": ITEMS[(index + k) % len(ITEMS)]})
        try:
            conn.request("POST", "/api/v1/orders", body=body, headers=headers)
            r = conn.getresponse()
            text = r.read().decode()
            if r.getheader("Connection", "").lower() == "close":
                conn.close()
            if r.status == 202:
                acked.append(json.loads(text)["id"])
            else:
                refused.append((r.status, text[:200]))
        except (OSError, http.client.HTTPException) as e:
            errors.append(repr(e))
            conn.close()
    conn.close()


def list_orders(s):
    st, j = s.request("GET", "/api/v1/orders?limit=1000", OPERATOR, timeout=30)
    return j["orders"] if st == 200 else None


def main():
    binary, src = sys.argv[1], sys.argv[2]
    clients = int(sys.argv[3]) if len(sys.argv) > 3 else 200
    per_client = int(sys.argv[4]) if len(sys.argv) > 4 else 4
    total = clients * per_client
    if total + 20 > 1000:
        raise SystemExit("at most 980 orders: GET /api/v1/orders lists 1000 at a time")
    env = dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
    with tempfile.TemporaryDirectory() as tmp:
        config = faults.write_config(tmp, src, step_delay_ms=0, io_threads=2, domain=faults.counter_domain(tmp, src))
        s = faults.Server(binary, ["--config", config, "--db", os.path.join(tmp, "load.db")], src, env,
                          os.path.join(tmp, "server.log"))
        try:
            # The assistant never said where the cereal is: an operator does, or the robot would
            # believe there is none and refuse it at once.
            st, _ = s.request("POST", "/api/v1/reports", OPERATOR, {"item": "cereal", "location": "shelf2"})
            check(st == 202, "the operator reports the cereal (%d)" % st)
            faults.wait_for("the cereal believed", lambda: any(
                b.get("item") == "cereal" for b in (s.request("GET", "/api/v1/state", OPERATOR)[1] or {}).get("beliefs", [])), 10)
            # Warm-up: the same requests the load makes, then wait for the robot to be idle.
            warm = []
            for i in range(20):
                st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": ITEMS[i % len(ITEMS)]})
                check(st == 202, "warm-up order %d is acknowledged (%d)" % (i, st))
                if st == 202:
                    warm.append(j["id"])
            faults.wait_for("warm-up drained", lambda: all(o["status"] in FINAL_STATUSES for o in list_orders(s) or []),
                            60)
            rss_start = faults.vm_rss_kib(s.proc.pid)

            acked, refused, errors = [], [], []
            barrier = threading.Barrier(clients)
            threads = [threading.Thread(target=client, args=(s.port, per_client, i, acked, refused, errors, barrier))
                       for i in range(clients)]
            rss_peak = rss_start
            started = time.time()
            for t in threads:
                t.start()
            while any(t.is_alive() for t in threads):
                rss_peak = max(rss_peak, faults.vm_rss_kib(s.proc.pid))
                time.sleep(0.05)
            load_seconds = time.time() - started
            check(not errors, "no client saw a connection error (%d: %s)" % (len(errors), errors[:3]))
            check(not refused, "no order was refused (%d: %s)" % (len(refused), refused[:3]))
            check(len(acked) == total, "every order was acknowledged (%d of %d)" % (len(acked), total))
            check(len(set(acked)) == len(acked), "every acknowledged id is distinct")

            # Let the robot work off the queue (bounded); orders still queued after it count too.
            def drained():
                orders = list_orders(s)
                rss_peak_box[0] = max(rss_peak_box[0], faults.vm_rss_kib(s.proc.pid))
                return orders is not None and all(o["status"] in FINAL_STATUSES for o in orders)
            rss_peak_box = [rss_peak]
            faults.wait_for("queue drained", drained, 120, step=0.5)
            rss_peak = rss_peak_box[0]
            drain_seconds = time.time() - started

            orders = list_orders(s)
            check(orders is not None, "GET /api/v1/orders answers after the load")
            orders = orders or []
            ids = [o["id"] for o in orders]
            expected = set(acked) | set(warm)
            check(len(ids) == len(set(ids)), "no order is listed twice")
            check(set(ids) == expected, "the listed orders are exactly the acknowledged ones (%d listed, %d acked; "
                  "missing %s, extra %s)" % (len(ids), len(expected), sorted(expected - set(ids))[:5],
                                             sorted(set(ids) - expected)[:5]))
            counts = {}
            for o in orders:
                counts[o["status"]] = counts.get(o["status"], 0) + 1
                if o["status"] == "failed":
                    check(bool(o.get("reason")), "failed order %d has a reason" % o["id"])
            # "accepted": still queued; "in_progress": the one being served when the wait ended.
            check(set(counts) <= {"delivered", "failed", "accepted", "in_progress"},
                  "every order is delivered, failed or still queued (%s)" % counts)
            for oid in acked[:: max(1, len(acked) // 20)]:
                st, o = s.request("GET", "/api/v1/orders/%d" % oid, KIOSK)
                check(st == 200 and o["id"] == oid, "order %d is readable one by one" % oid)
            st, _ = s.request("GET", "/api/v1/health", None)
            check(st == 200, "the server still answers")

            # Memory once idle again. Freed memory may take a moment to be trimmed back.
            time.sleep(1)
            rss_end = faults.vm_rss_kib(s.proc.pid)
            print("load: %d clients x %d orders in %.1f s (%.0f orders/s), all settled after %.1f s; statuses %s"
                  % (clients, per_client, load_seconds, total / load_seconds, drain_seconds, counts))
            print("load: VmRSS start %d KiB, peak %d KiB, end %d KiB (end - start %+d KiB, tolerance %d KiB)"
                  % (rss_start, rss_peak, rss_end, rss_end - rss_start, RSS_TOLERANCE_KIB))
            check(rss_end - rss_start <= RSS_TOLERANCE_KIB,
                  "VmRSS back near its start (%d -> %d KiB)" % (rss_start, rss_end))
        finally:
            rc = s.stop()
            check(rc == 0, "situate-server exits cleanly on SIGTERM (%s)" % rc)
    check.finish()


if __name__ == "__main__":
    main()
