#!/usr/bin/python3
"""A busy day in the store (issue 18, item 7), against situate-server on the paper's supermarket
with stock (robot/sim/worlds/busy-store.json: seven sodas, one of them misplaced, four beers,
five soups, three biscuits, no cereal), served by the server's child simulator over DDS.

usage: busy_day_test.py BIN_DIR SOURCE_DIR [KIOSKS] [REQUESTS_PER_KIOSK]

1. Many kiosks (each with a token of its own) place hundreds of requests at once: orders for the
   store's items, unknown items, empty and over-long names, sentences (one of them a question,
   one a statement). A customer takes what is handed over, so each product runs out: none is
   accepted more often than the robot believes it has units, and every refusal is a clear error
   (400, 403, 409 out_of_stock, 422), never a 5xx.
2. Mid-task the robot is lost once (its simulator frozen with SIGSTOP): the help request is
   answered after the thaw and the order goes on. Then it is frozen again and nobody answers:
   the help request expires after help_timeout_s, that order fails with the reason, and the
   robot, thawed, serves the next one.
3. Every accepted order is delivered or failed with a reason, and the robot delivered orders
   after the one whose help expired.
4. What is left of the stock is ordered until each product is refused as out of stock, and each
   of those orders is delivered; then an order for any product is refused at once. The
   simulator's true world agrees with the deliveries (each product's units in the store are its
   stock less the units delivered); and the database agrees with the API, order by order. How
   many of the 19 units were sold, and what is left where the robot no longer believes it, is
   printed (after the expired help the robot gives up on the products of the shelf it was lost
   at: every later order for them fails with gave_up, and they read as out of stock).
The figures (requests answered per second, orders ended per minute, time to serve, queue
places) are printed for BENCHMARKS.md.
"""
import os
import re
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

import sim_child_test as sc
from harness import request, wait_for

OPERATOR = sc.OPERATOR
ITEMS = ["soda", "beer", "soup", "cereal", "biscuits"]
WORLD = "robot/sim/worlds/busy-store.json"
STOCK = {"soda": 7, "beer": 4, "soup": 5, "cereal": 0, "biscuits": 3}  # what the world holds
HELP_TIMEOUT_S = 2
check = sc.check


def kiosk_token(k):
    return "busy-day-kiosk-%02d-token" % k


class Server(sc.Server):
    """The default server with a token per kiosk and help that expires after HELP_TIMEOUT_S."""

    def __init__(self, bin_dir, src, tmp, kiosks):
        tokens = [{"token": kiosk_token(k), "role": "kiosk", "name": "kiosk-%d" % k} for k in range(kiosks)]
        super().__init__(bin_dir, src, tmp, 120, tokens=tokens, help_timeout_s=HELP_TIMEOUT_S,
                         world=os.path.join(src, WORLD))

    def json(self, path):
        st, j = self.get(path)
        return j if st == 200 else {}

    def sim_pid(self):
        return self.robot().get("sim_pid", 0)


def requests_of(k, n):
    """What kiosk k sends: mostly the store's items, and bad ones among them."""
    out = []
    for i in range(n):
        r = (k * 7 + i) % 12
        if r < 6:
            out.append(("order", {"item": ITEMS[(k + i) % len(ITEMS)]}))
        elif r == 6:
            out.append(("order", {"item": "caviar"}))
        elif r == 7:
            out.append(("order", {"item": ""}))
        elif r == 8:
            out.append(("order", {"item": "x" * 300}))
        elif r == 9:
            out.append(("speech", {"text": "could I have two sodas and a beer please"}))
        elif r == 10:
            out.append(("speech", {"text": "where is the soup?"}))
        else:
            out.append(("speech", {"text": "the cereal is on shelf two"}))
    return out


def kiosk(port, k, n, answers, barrier):
    barrier.wait()
    for kind, body in requests_of(k, n):
        path = "/api/v1/orders" if kind == "order" else "/api/v1/speech"
        try:
            st, j = request(port, "POST", path, kiosk_token(k), body)
        except OSError as e:
            st, j = 0, {"error": {"code": "connection", "message": repr(e)}}
        answers.append((k, kind, body, st, j))


def freeze_mid_task(s, what):
    """Waits until the robot executes a plan or a task step of an order, then SIGSTOPs its
    simulator; returns (pid, help request)."""
    busy, _ = wait_for("an order in progress for " + what,
                       lambda: any(o["status"] == "in_progress" for o in s.json("/api/v1/orders?limit=1000").get("orders", [])),
                       60, step=0.01)
    check(busy, "%s: an order is in progress" % what)
    pid = s.sim_pid()
    check(pid > 0, "%s: the simulator's pid (%d)" % (what, pid))
    os.kill(pid, signal.SIGSTOP)
    help_, t = wait_for("the help request for " + what, s.pending_help, 20)
    check(help_ is not None and help_["question"] == "check(robot)", "%s: help check(robot) (%r)" % (what, help_))
    print("%s: help %.2f s after SIGSTOP" % (what, t), flush=True)
    return pid, help_


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    kiosks = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    per_kiosk = int(sys.argv[4]) if len(sys.argv) > 4 else 15
    with tempfile.TemporaryDirectory() as tmp:
        s = Server(bin_dir, src, tmp, kiosks)
        frozen = 0
        try:
            day_start = time.time()
            # 1. The rush.
            answers = []
            barrier = threading.Barrier(kiosks)
            threads = [threading.Thread(target=kiosk, args=(s.port, k, per_kiosk, answers, barrier)) for k in range(kiosks)]
            for t in threads:
                t.start()
            # 2. Lost once, answered after the thaw.
            frozen, help1 = freeze_mid_task(s, "lost once")
            for t in threads:
                t.join()
            rush_s = time.time() - day_start
            os.kill(frozen, signal.SIGCONT)
            wait_for("the thawed robot", lambda: s.json("/api/v1/state").get("robot", {}).get("link") == "alive", 10)
            if help1:
                st, _ = request(s.port, "POST", "/api/v1/help/%d/answer" % help1["id"], OPERATOR, {"answer": "resume"})
                check(st == 200, "lost once: the help request is answered with resume (%d)" % st)

            statuses = {}
            for _, kind, _, st, _ in answers:
                statuses[st] = statuses.get(st, 0) + 1
            print("rush: %d requests from %d kiosks answered in %.2f s (%.0f/s): %s" % (
                len(answers), kiosks, rush_s, len(answers) / rush_s, statuses), flush=True)
            check(len(answers) == kiosks * per_kiosk, "every request was answered (%d)" % len(answers))
            check(all(st in (200, 202, 400, 403, 409, 422) for _, _, _, st, _ in answers),
                  "every answer is a success or a clear refusal, never a 5xx or a dropped connection (%s)" % statuses)
            check(all(j.get("error", {}).get("message") for _, _, _, st, j in answers if st >= 400),
                  "every refusal says why")
            accepted = []
            for k, kind, body, st, j in answers:
                if st == 202:
                    accepted += [o["id"] for o in j["orders"]] if kind == "speech" else [j["id"]]
            refused_stock = [j for _, _, _, st, j in answers if st == 409 and j["error"]["code"] == "out_of_stock"]
            check(refused_stock, "orders for what ran out are refused at once (out_of_stock)")
            per_item = {}
            orders = {o["id"]: o for o in s.json("/api/v1/orders?limit=1000").get("orders", [])}
            for oid in accepted:
                per_item[orders[oid]["item"]] = per_item.get(orders[oid]["item"], 0) + 1
            check(all(n <= STOCK[i] for i, n in per_item.items()),
                  "no product was promised more often than it is in stock (%r)" % per_item)
            check(sum(per_item.values()) >= 10, "most of the stock was ordered (%r)" % per_item)
            check("cereal" not in per_item, "the cereal nobody reported is believed out of stock (%r)" % per_item)
            check(set(orders) == set(accepted), "the orders listed are exactly those accepted")

            # 3. Lost again, and nobody answers: the help expires, that order fails, the next is served.
            remaining = [oid for oid in accepted if orders[oid]["status"] not in ("delivered", "failed")]
            check(len(remaining) >= 2, "orders are left for the second loss and after it (%r)" % remaining)
            expired_order = None
            expired_at_ms = None
            if len(s.json("/api/v1/help?status=pending").get("help") or []) == 0 and remaining:
                frozen, help2 = freeze_mid_task(s, "lost again")
                gone, t = wait_for("the help request to expire",
                                   lambda: s.json("/api/v1/help?status=expired").get("help"), HELP_TIMEOUT_S + 10)
                check(gone, "nobody answers: the help request expires (%.2f s)" % t)
                os.kill(frozen, signal.SIGCONT)
                # The request expires in the store first, then the order fails (written a moment later).
                failed, _ = wait_for("the order that needed the help to fail", lambda: [
                    o for o in s.json("/api/v1/orders?limit=1000").get("orders", [])
                    if "not answered within %d s" % HELP_TIMEOUT_S in o.get("reason", "")], 10)
                failed = failed or []
                check(len(failed) == 1, "the order that needed it failed with the reason (%r)" % failed)
                expired_order = failed[0]["id"] if failed else None
                expired_at_ms = failed[0]["updated_ms"] if failed else None
                if help2:
                    st, j = request(s.port, "POST", "/api/v1/help/%d/answer" % help2["id"], OPERATOR, {"answer": "resume"})
                    check(st == 409 and j["error"]["code"] == "expired", "a late answer is refused (%d %r)" % (st, j))
            else:
                check(False, "an order was left for the second loss (%r)" % remaining)

            ended, t = wait_for("every accepted order to end", lambda: all(
                o["status"] in ("delivered", "failed") for o in s.json("/api/v1/orders?limit=1000").get("orders", [])), 120)
            check(ended, "every accepted order is delivered or failed (%.1f s)" % t)
            day_s = time.time() - day_start
            final = s.json("/api/v1/orders?limit=1000").get("orders", [])
            delivered = [o for o in final if o["status"] == "delivered"]
            check(all(o.get("reason") for o in final if o["status"] == "failed"), "every failed order has a reason")
            served_after = [o["id"] for o in delivered if expired_at_ms is not None and o["updated_ms"] > expired_at_ms]
            check(served_after, "the robot served on after the expired help: orders delivered after it failed (%r)"
                  % served_after)

            # 4. The rest of the stock, ordered until each product is refused, and delivered.
            rest = []
            for item in ITEMS:
                for _ in range(STOCK[item] + 1):
                    st, j = request(s.port, "POST", "/api/v1/orders", kiosk_token(0), {"item": item})
                    if st != 202:
                        check(st == 409 and (j or {}).get("error", {}).get("code") == "out_of_stock",
                              "the rest of the %s: ordered until out of stock (%d %r)" % (item, st, j))
                        break
                    rest.append(j["id"])
            ended, t = wait_for("the rest of the stock delivered", lambda: all(
                o["status"] in ("delivered", "failed") for o in s.json("/api/v1/orders?limit=1000").get("orders", [])), 120)
            check(ended, "the rest of the stock ordered (%d orders) is served (%.1f s)" % (len(rest), t))
            final = s.json("/api/v1/orders?limit=1000").get("orders", [])
            delivered = [o for o in final if o["status"] == "delivered"]
            check(all(o["status"] == "delivered" for o in final if o["id"] in rest),
                  "every order for the rest of the stock is delivered (%r)" % [
                      (o["id"], o["item"], o["status"], o.get("reason")) for o in final if o["id"] in rest])
            for o in final:
                if o["status"] == "failed":
                    print("day: order %d (%s) failed: %s" % (o["id"], o["item"], o.get("reason")), flush=True)
            print("day: %d of the %d units sold (%r)" % (len(delivered), sum(STOCK.values()),
                                                         {i: sum(1 for o in delivered if o["item"] == i) for i in ITEMS}),
                  flush=True)

            # The simulator's true world agrees with the deliveries.
            world = s.json("/api/v1/world")
            truth = world.get("true") or {}
            # What the robot holds it reports as units of the beliefs (soda.2): their products.
            held = [re.sub(r"\.[1-9][0-9]*$", "", i) for i in (world.get("holding") or {}).values()]
            in_store = [i for items in truth.values() for i in items] + held
            for item in ITEMS:
                sold = sum(1 for o in delivered if o["item"] == item)
                check(in_store.count(item) == STOCK[item] - sold,
                      "%s: %d in stock, %d delivered, %d in the store (%r)" % (item, STOCK[item], sold, in_store.count(item), truth))
                check(world.get("handed_over", {}).get(item, 0) == sold,
                      "%s: the simulator handed over as many as were delivered (%r)" % (item, world.get("handed_over")))
            # Sold out: the robot's beliefs are empty and mean none is left (not the report again),
            # so an order for any product is refused at once (found by tests/soak/soak.py).
            print("day: left in the store and the robot's hands: %r" % sorted(in_store), flush=True)
            for item in ITEMS:
                st, j = request(s.port, "POST", "/api/v1/orders", kiosk_token(0), {"item": item})
                check(st == 409 and (j or {}).get("error", {}).get("code") == "out_of_stock",
                      "sold out: an order for %s is refused as out of stock (%d %r)" % (item, st, j))
            # The database agrees with the API.
            db = sqlite3.connect("file:%s?mode=ro" % s.db, uri=True)
            rows = {r[0]: (r[1], r[2], r[3]) for r in db.execute("SELECT id, item, status, reason FROM orders")}
            db.close()
            check(rows == {o["id"]: (o["item"], o["status"], o["reason"]) for o in final},
                  "the database's orders are the API's, status and reason")

            served = [(o["updated_ms"] - o["created_ms"]) / 1000.0 for o in delivered]
            places = [j.get("queue", {}).get("position", 0) for _, kind, _, st, j in answers if st == 202 and kind == "order"]
            print("day: %d accepted, %d delivered, %d failed in %.1f s (%.1f orders ended per minute); "
                  "time to serve %s s; queue places at acceptance %s" % (
                      len(final), len(delivered), len(final) - len(delivered), day_s, 60.0 * len(final) / day_s,
                      ", ".join("%.1f" % x for x in sorted(served)), places), flush=True)
        finally:
            if frozen and sc.alive(frozen):
                os.kill(frozen, signal.SIGCONT)
            s.proc.send_signal(signal.SIGTERM)
            try:
                s.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                s.proc.kill()
    check.finish()


if __name__ == "__main__":
    main()
