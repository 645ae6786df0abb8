#!/usr/bin/python3
"""API tests against the real situate-server on 127.0.0.1 with a free port.

usage: api_test.py PATH/TO/situate-server [PATH/TO/promtool]

Starts the server with a temporary database and the tokens from the environment, exercises
every endpoint and role over HTTP (bad tokens, bad bodies, 404/405/413/400, keep-alive and
pipelining), subscribes to the WebSocket stream with ?token= and checks that the paper's run
arrives (order, situation, cycle and emotion events), then sends SIGTERM and expects a clean
exit. /metrics is checked by promtool (default: .cache/promtool/usr/bin/promtool of the checkout).
Needs only the standard library and python3-websockets (Debian). Loopback only.
"""
import asyncio
import http.client
import json
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import time

import websockets

import harness

PROMTOOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".cache", "promtool", "usr", "bin", "promtool")
OPERATOR = "api-test-operator-token"
KIOSK = "api-test-kiosk-token"

check = harness.Checks()


class Server:
    def __init__(self, binary, tmp, extra_args=()):
        env = dict(os.environ)
        env["SITUATE_OPERATOR_TOKEN"] = OPERATOR
        env["SITUATE_KIOSK_TOKEN"] = KIOSK
        self.db = os.path.join(tmp, "api.db")
        # Run from the temporary directory: the shipped files must be found without help.
        self.proc = subprocess.Popen([binary, "--port", "0", "--db", self.db, *extra_args], cwd=tmp, env=env,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline().strip()
        if not line.startswith("listening on http://127.0.0.1:"):
            self.proc.kill()
            raise SystemExit("unexpected first line %r; stderr: %s" % (line, self.proc.stderr.read()))
        self.port = int(line.rsplit(":", 1)[1])

    def request(self, method, path, token=None, body=None, headers=None, raw=None):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=10)
        h = dict(headers or {})
        if token:
            h["Authorization"] = "Bearer " + token
        data = raw if raw is not None else (json.dumps(body) if body is not None else None)
        if data is not None:
            h["Content-Type"] = "application/json"
        conn.request(method, path, body=data, headers=h)
        r = conn.getresponse()
        text = r.read().decode()
        conn.close()
        try:
            parsed = json.loads(text) if text else None
        except ValueError:
            parsed = None
        return r.status, parsed, text, r


def is_error(j, code=None):
    ok = isinstance(j, dict) and isinstance(j.get("error"), dict) and isinstance(j["error"].get("code"), str) \
        and isinstance(j["error"].get("message"), str)
    return ok and (code is None or j["error"]["code"] == code)


def test_public(s):
    st, j, _, _ = s.request("GET", "/api/v1/health")
    check(st == 200 and j["status"] == "ok", "health 200 without a token")
    st, j, _, _ = s.request("GET", "/api/v1/openapi.json")
    check(st == 200 and j.get("openapi", "").startswith("3.") and "/api/v1/orders" in j["paths"], "openapi.json")
    st, _, text, r = s.request("GET", "/metrics")
    check(st == 200 and "situate_http_requests_total" in text and "text/plain" in r.getheader("Content-Type"),
          "metrics in the Prometheus text format")
    # The exposition as Prometheus's own checker reads it (promtool, from Debian's prometheus
    # package, unpacked by deploy/install-deps.sh).
    check(os.access(PROMTOOL, os.X_OK), "promtool is at %s (make deps unpacks it)" % PROMTOOL)
    if os.access(PROMTOOL, os.X_OK):
        p = subprocess.run([PROMTOOL, "check", "metrics"], input=text, capture_output=True, text=True, timeout=30)
        check(p.returncode == 0, "promtool check metrics finds no problem (%s%s)" % (p.stdout, p.stderr))


def test_roles(s):
    operator_only = [("GET", "/api/v1/state"), ("GET", "/api/v1/task"), ("GET", "/api/v1/world"),
                     ("GET", "/api/v1/cycles"), ("GET", "/api/v1/cycles/1"), ("GET", "/api/v1/help"),
                     ("POST", "/api/v1/reports"), ("POST", "/api/v1/help/1/answer"),
                     ("POST", "/api/v1/reset"), ("POST", "/api/v1/emergency-stop")]
    routes = operator_only + [("GET", "/api/v1/orders"), ("POST", "/api/v1/orders"), ("GET", "/api/v1/orders/1"),
                              ("GET", "/api/v1/domain")]
    for i, (m, p) in enumerate(routes):
        st, j, _, r = s.request(m, p, body={} if m == "POST" else None)
        check(st == 401 and is_error(j, "unauthorized"), "%s %s without a token: 401 (got %d)" % (m, p, st))
        if i % 3 == 0:  # a few: more than 10 a minute from one address are slowed down (test_bad_token_limit)
            st, j, _, _ = s.request(m, p, token="wrong-token-123", body={} if m == "POST" else None)
            check(st == 401 and is_error(j), "%s %s with a wrong token: 401 (got %d)" % (m, p, st))
    for m, p in operator_only:
        st, j, _, _ = s.request(m, p, token=KIOSK, body={} if m == "POST" else None)
        check(st == 403 and is_error(j, "forbidden"), "%s %s as a kiosk: 403 (got %d)" % (m, p, st))
    st, j, _, _ = s.request("GET", "/api/v1/state", token=OPERATOR)
    check(st == 200 and all(k in j for k in ("robot", "beliefs", "observations", "situation", "emotion")),
          "state as the operator")
    st, j, _, _ = s.request("GET", "/api/v1/task", token=OPERATOR)
    check(st == 200 and j["task"]["main"] == "serve" and "current" in j, "task structure with the current situation")
    # The simulator's truth comes over DDS a moment after it starts (later on a loaded machine).
    deadline = time.time() + 20
    while True:
        st, j, _, _ = s.request("GET", "/api/v1/world", token=OPERATOR)
        if st != 200 or isinstance(j.get("true"), dict) or time.time() > deadline:
            break
        time.sleep(0.1)
    check(st == 200 and "believed" in j and "observed" in j and isinstance(j.get("true"), dict)
          and j["true"].get("shelf3") == ["soda", "biscuits"], "world as believed, observed and true")
    for token in (KIOSK, OPERATOR):
        st, j, _, _ = s.request("GET", "/api/v1/domain", token=token)
        check(st == 200 and j["name"] == "supermarket" and j["home"] == "customer"
              and [p["id"] for p in j["places"]] == ["customer", "shelf1", "shelf2", "shelf3", "warehouse"]
              and {"id": "soda", "category": "drinks", "label": "Soda"} in j["catalogue"]
              and [i["id"] for i in j["catalogue"]] == [i["id"] for i in j["items"]],
              "the domain as the pages read it (%s)" % ("kiosk" if token == KIOSK else "operator"))
    st, j, _, r = s.request("POST", "/api/v1/domain", token=OPERATOR, body={})
    check(st == 405 and is_error(j, "method_not_allowed") and r.getheader("Allow") == "GET", "POST /api/v1/domain: 405")


def test_errors(s):
    st, j, _, _ = s.request("GET", "/api/v1/nothing", token=OPERATOR)
    check(st == 404 and is_error(j, "not_found"), "unknown route: JSON 404")
    st, j, _, r = s.request("DELETE", "/api/v1/orders", token=OPERATOR)
    check(st == 405 and is_error(j, "method_not_allowed") and "POST" in (r.getheader("Allow") or ""),
          "wrong method: JSON 405 with Allow")
    st, j, _, _ = s.request("POST", "/api/v1/orders", token=KIOSK, raw='{"item": "soda",\n  oops}')
    check(st == 400 and is_error(j, "invalid_json") and "line 2" in j["error"]["message"],
          "malformed JSON: 400 naming where (got %s)" % (j,))
    st, j, _, _ = s.request("POST", "/api/v1/orders", token=KIOSK, body={"item": 5})
    check(st == 400 and is_error(j) and j["error"].get("pointer") == "/item", "wrong type: 400 with the pointer")
    st, j, _, _ = s.request("POST", "/api/v1/orders", token=KIOSK, body={"item": "caviar"})
    check(st == 400 and is_error(j, "unknown_item"), "unknown item: 400")
    st, j, _, _ = s.request("POST", "/api/v1/orders", token=KIOSK, raw='{"item":"' + "a" * 100000 + '"}')
    check(st == 413 and is_error(j, "payload_too_large"), "oversized body: JSON 413 (got %d)" % st)
    st, j, _, _ = s.request("GET", "/api/v1/cycles/999999", token=OPERATOR)
    check(st == 404 and is_error(j), "unknown cycle: 404")
    st, j, _, _ = s.request("GET", "/api/v1/orders/999999", token=OPERATOR)
    check(st == 404 and is_error(j), "unknown order: 404")
    st, j, _, _ = s.request("POST", "/api/v1/help/999999/answer", token=OPERATOR, body={"answer": "give_up"})
    check(st == 404 and is_error(j), "unknown help request: 404")
    st, j, _, _ = s.request("POST", "/api/v1/help/1/answer", token=OPERATOR, body={"answer": "at(X,shelf3)"})
    check(st == 400 and is_error(j) and j["error"].get("pointer") == "/answer", "non-ground answer: 400")
    st, j, _, _ = s.request("POST", "/api/v1/reports", token=OPERATOR, body={"item": "soda", "location": "moon"})
    check(st == 400 and is_error(j, "unknown_location"), "unknown location: 400")
    st, j, _, _ = s.request("POST", "/api/v1/reset", token=OPERATOR, body={"world": "atlantis"})
    check(st == 404 and is_error(j), "unknown world: 404")
    st, j, _, _ = s.request("GET", "/api/v1/state", token=OPERATOR, headers={"Origin": "http://evil.example"})
    check(st == 403 and is_error(j, "forbidden_origin"), "foreign Origin: 403")
    st, j, _, _ = s.request("GET", "/api/v1/stream", token=OPERATOR)
    check(st == 426 and is_error(j), "the stream without an upgrade: 426")


def test_speech(s):
    """What a person says: a question is answered and orders nothing, a kiosk's statement of where
    something is is refused, too many is asked back (the orders are the run's, below)."""
    st, j, _, _ = s.request("GET", "/api/v1/orders", token=OPERATOR)
    before = len(j["orders"])
    for text in ("where is the soup?", "do you have beer?", "is there any soda?"):
        st, j, _, _ = s.request("POST", "/api/v1/speech", token=KIOSK, body={"text": text})
        check(st == 200 and j["kind"] == "question" and j["orders"] == [] and j["answer"].startswith("I ")
              and not any(m.startswith("request(") for m in j["meaning"]),
              "speech %r: answered, nothing ordered (got %d %s)" % (text, st, j))
    st, j, _, _ = s.request("POST", "/api/v1/speech", token=KIOSK, body={"text": "where is the soup?"})
    check(j.get("answer") == "I believe the soup is at shelf2.", "the answer is the robot's belief (got %s)" % (j,))
    st, j, _, _ = s.request("POST", "/api/v1/speech", token=KIOSK, body={"text": "the cereal is on shelf two"})
    check(st == 403 and is_error(j, "forbidden"), "a kiosk's statement of where something is: 403 (got %d)" % st)
    st, j, _, _ = s.request("POST", "/api/v1/speech", token=KIOSK, body={"text": "eleven sodas please"})
    check(st == 422 and is_error(j, "not_understood") and "at most 10" in j["error"]["message"],
          "more than 10 at once: 422 (got %d %s)" % (st, j))
    st, j, _, _ = s.request("GET", "/api/v1/orders", token=OPERATOR)
    check(len(j["orders"]) == before, "no speech above ordered anything")


def test_keep_alive_and_pipelining(s):
    conn = http.client.HTTPConnection("127.0.0.1", s.port, timeout=10)
    statuses = []
    for _ in range(3):
        conn.request("GET", "/api/v1/health")
        r = conn.getresponse()
        r.read()
        statuses.append(r.status)
    conn.close()
    check(statuses == [200, 200, 200], "three requests on one keep-alive connection")
    with socket.create_connection(("127.0.0.1", s.port), timeout=10) as sock:
        req = b"GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
        last = b"GET /api/v1/nothing HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
        sock.sendall(req + req + last)
        data = b""
        while True:
            chunk = sock.recv(65536)
            if not chunk:
                break
            data += chunk
    codes = re.findall(rb"HTTP/1\.1 (\d{3}) ", data)
    check(codes == [b"200", b"200", b"404"], "pipelined requests answered in order (got %s)" % codes)


async def ws_rejected(uri, expect, **kw):
    try:
        async with websockets.connect(uri, open_timeout=5, **kw):
            return False
    except websockets.exceptions.InvalidStatusCode as e:
        return e.status_code == expect


async def test_stream_and_run(s):
    base = "ws://127.0.0.1:%d/api/v1/stream" % s.port
    check(await ws_rejected(base, 401), "stream without a token: 401")
    check(await ws_rejected(base + "?token=nope-nope-nope", 401), "stream with a wrong token: 401")
    check(await ws_rejected(base + "?token=" + KIOSK, 403), "stream as a kiosk: 403")
    check(await ws_rejected(base + "?token=" + OPERATOR, 403, origin="http://evil.example"),
          "stream from a foreign Origin: 403")

    events = []
    async with websockets.connect(base + "?token=" + OPERATOR, open_timeout=5) as ws:
        loop = asyncio.get_running_loop()

        def req(*a, **kw):
            return loop.run_in_executor(None, lambda: s.request(*a, **kw))

        st, j, _, _ = await req("POST", "/api/v1/reports", token=OPERATOR,
                                body={"placed": [{"item": "soda", "location": "shelf1"},
                                                 {"item": "beer", "location": "shelf1"},
                                                 {"item": "soup", "location": "shelf2"},
                                                 {"item": "biscuits", "location": "shelf3"}]})
        check(st == 202 and j["accepted"] is True, "the assistant's report: 202")
        st, j, _, _ = await req("POST", "/api/v1/orders", token=KIOSK, body={"item": "soda"})
        check(st == 202 and isinstance(j.get("id"), int) and j.get("status") == "accepted", "kiosk order: 202")
        order = j["id"]
        st, j, _, _ = await req("GET", "/api/v1/orders/%d" % order, token=KIOSK)
        check(st == 200 and j["id"] == order, "the kiosk reads its order")

        deadline = time.monotonic() + 60
        delivered = False
        while time.monotonic() < deadline and not delivered:
            try:
                msg = await asyncio.wait_for(ws.recv(), timeout=max(0.1, deadline - time.monotonic()))
            except asyncio.TimeoutError:
                break
            e = json.loads(msg)
            events.append(e)
            p = e.get("payload", {})
            delivered = e.get("type") == "order" and p.get("order_id") == str(order) and p.get("status") == "delivered"
        check(delivered, "the order's delivered event arrives on the stream")
        types = [e["type"] for e in events]
        for t in ("order", "situation", "cycle", "emotion", "robot"):
            check(t in types, "a %s event on the stream" % t)
        cycles = [e["payload"] for e in events if e["type"] == "cycle"]
        check(len(cycles) == 2, "two cycles in the paper's run (got %d)" % len(cycles))
        if cycles:
            check(cycles[0]["diagnosis"] == ["move(shelf3)", "place(biscuits)", "move(shelf2)", "misplace(soda)",
                                             "move(shelf1)", "place(beer)", "misplace(soup)"],
                  "the paper's first diagnosis on the stream")
            check(cycles[0]["plan"][:3] == ["move(shelf1)", "search(soup)", "grasp(soup)"], "the paper's first plan")
        statuses = [e["payload"]["status"] for e in events
                    if e["type"] == "order" and e["payload"].get("order_id") == str(order)]
        check(statuses == ["accepted", "in_progress", "delivered"], "order events in order (got %s)" % statuses)
        emotions = [e["payload"]["to"] for e in events if e["type"] == "emotion"]
        check(emotions[:2] == ["surprise", "sad"], "surprise then sadness as the first cycle starts (got %s)" % emotions)

        # The order as the API sees it, once the writer has caught up.
        status = None
        for _ in range(50):
            st, j, _, _ = await req("GET", "/api/v1/orders/%d" % order, token=KIOSK)
            status = j.get("status")
            if status == "delivered":
                break
            await asyncio.sleep(0.1)
        check(status == "delivered", "GET the order: delivered")
        st, j, _, _ = await req("GET", "/api/v1/orders", token=KIOSK)
        check(st == 200 and any(o["id"] == order for o in j["orders"]), "the kiosk lists its orders")

        st, j, _, _ = await req("POST", "/api/v1/orders", token=OPERATOR, body={"item": "beer"})
        check(st == 202, "operator order: 202")
        st, j, _, _ = await req("GET", "/api/v1/orders/%d" % j["id"], token=KIOSK)
        check(st == 404 and is_error(j), "an operator's order is absent for a kiosk")
        st, j, _, _ = await req("GET", "/api/v1/orders", token=KIOSK)
        check(all(o["client_role"] == "kiosk" and o["client"] == "kiosk (from SITUATE_KIOSK_TOKEN)" for o in j["orders"]),
              "a kiosk lists its own orders only")

        st, j, _, _ = await req("GET", "/api/v1/cycles", token=OPERATOR)
        check(st == 200 and len(j["cycles"]) >= 2, "cycles listed")
        if st == 200 and j["cycles"]:
            cid = j["cycles"][-1]["id"]
            st, c, _, _ = await req("GET", "/api/v1/cycles/%d" % cid, token=OPERATOR)
            check(st == 200 and "trees" in c and c["chosen"]["plan"][0] == "move(shelf1)",
                  "one cycle with its trees and chosen plan")
        st, j, _, _ = await req("GET", "/api/v1/help", token=OPERATOR)
        check(st == 200 and isinstance(j["help"], list), "help requests listed")
        st, j, _, _ = await req("GET", "/api/v1/help?status=pending", token=OPERATOR)
        check(st == 200, "pending help requests listed")

        st, j, _, _ = await req("POST", "/api/v1/emergency-stop", token=OPERATOR)
        check(st == 200 and j["emergency_stop"] is True, "emergency stop engaged")
        st, j, _, _ = await req("GET", "/api/v1/state", token=OPERATOR)
        check(j.get("emergency_stop") is True, "the state shows the emergency stop")
        st, j, _, _ = await req("POST", "/api/v1/emergency-stop", token=OPERATOR, body={"engaged": False})
        check(st == 200 and j["emergency_stop"] is False, "emergency stop released")
        st, j, _, _ = await req("POST", "/api/v1/reset", token=OPERATOR, body={"world": "paper"})
        check(st == 202 and j["world"] == "paper", "reset to the paper's world: 202")

        st, _, text, _ = await req("GET", "/metrics")
        check('situate_cycles_total{outcome="ok"}' in text and "situate_websocket_clients 1" in text,
              "metrics count cycles and WebSocket clients")

        # SIGTERM with a subscriber connected: it is told the server goes away.
        s.proc.send_signal(signal.SIGTERM)
        code = None
        try:
            while True:
                await asyncio.wait_for(ws.recv(), timeout=10)
        except websockets.exceptions.ConnectionClosed as e:
            code = e.code
        except asyncio.TimeoutError:
            pass
        check(code == 1001, "the stream closes with going-away on SIGTERM (got %s)" % code)


def test_bad_token_limit(binary, tmp):
    """Repeated unknown tokens from one address: 429 with Retry-After, for that address only."""
    config = os.path.join(tmp, "limit.json")
    with open(config, "w") as f:
        json.dump({"limits": {"bad_tokens_per_minute": 3}}, f)
    d = os.path.join(tmp, "limit")
    os.mkdir(d)
    s = Server(binary, d, ("--config", config))
    try:
        got = [s.request("GET", "/api/v1/state", token="guess-%d-xxxxxxxx" % i)[0] for i in range(5)]
        check(got == [401, 401, 401, 429, 429], "unknown tokens: 401 three times, then 429 (%s)" % got)
        st, j, _, resp = s.request("GET", "/api/v1/state", token=OPERATOR)
        retry = int(resp.getheader("Retry-After") or "0") if st == 429 else 0
        check(st == 429 and is_error(j, "too_many_requests") and 0 < retry <= 60,
              "while slowed down even a good token from that address waits (Retry-After %s)" % retry)
        st, j, _, _ = s.request("GET", "/api/v1/health")
        check(st == 200, "public endpoints stay open")
    finally:
        s.proc.terminate()
        s.proc.wait(timeout=30)


def main():
    global PROMTOOL
    if len(sys.argv) not in (2, 3):
        raise SystemExit(__doc__)
    binary = os.path.abspath(sys.argv[1])
    if len(sys.argv) == 3:
        PROMTOOL = sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="situate-api-") as tmp:
        r = subprocess.run([binary, "--help"], capture_output=True, text=True, timeout=10)
        check(r.returncode == 0 and "--robot" in r.stdout and "starts situate-sim --world" in r.stdout, "--help")
        r = subprocess.run([binary, "--version"], capture_output=True, text=True, timeout=10)
        check(r.returncode == 0 and r.stdout.startswith("situate-server ") and r.stdout.count(".") == 2, "--version (%r)" % r.stdout)
        r = subprocess.run([binary, "--robot", "dds", "--dds-domain", "999", "--port", "0", "--db",
                            os.path.join(tmp, "x.db")], capture_output=True, text=True, timeout=10,
                           env=dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR))
        check(r.returncode == 2 and "--dds-domain" in r.stderr, "--robot dds with a bad domain fails clearly")
        # One range for the DDS domain in every program: 231 is refused by both, the same way.
        sim = os.path.join(os.path.dirname(binary), "situate-sim")
        for program in (binary, sim):
            r = subprocess.run([program, "--dds-domain", "231", "--port", "0", "--db", os.path.join(tmp, "x.db")]
                               if program == binary else [program, "--dds-domain", "231"],
                               capture_output=True, text=True, timeout=10,
                               env=dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR))
            check(r.returncode == 2 and "0..230" in r.stderr,
                  "%s --dds-domain 231 is refused with the range 0..230 (%r)" % (os.path.basename(program), r.stderr))
        # The time scale: one range for the server's --sim-time-scale and the simulator's --time-scale.
        r = subprocess.run([binary, "--sim-time-scale", "1000001", "--port", "0", "--db", os.path.join(tmp, "x.db")],
                           capture_output=True, text=True, timeout=10, env=dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR))
        check(r.returncode == 2 and "0..1000000" in r.stderr, "situate-server --sim-time-scale 1000001 is refused (%r)" % r.stderr)
        r = subprocess.run([sim, "--time-scale", "1000001"], capture_output=True, text=True, timeout=10)
        check(r.returncode == 2 and "--time-scale" in r.stderr, "situate-sim --time-scale 1000001 is refused (%r)" % r.stderr)
        r = subprocess.run([sim, "--time-scale", "1000000", "--world", os.path.join(tmp, "none.json")],
                           capture_output=True, text=True, timeout=10)
        check(r.returncode != 0 and "--time-scale" not in r.stderr and "none.json" in r.stderr,
              "situate-sim takes --time-scale 1000000 (%r)" % r.stderr)
        # ... and 230 passes the range check (the missing world file is what stops the simulator).
        r = subprocess.run([sim, "--dds-domain", "230", "--world", os.path.join(tmp, "none.json")],
                           capture_output=True, text=True, timeout=10)
        check(r.returncode != 0 and "--dds-domain" not in r.stderr and "none.json" in r.stderr,
              "situate-sim takes --dds-domain 230 (%r)" % r.stderr)
        r = subprocess.run([binary, "--robot", "golem", "--port", "0", "--db", os.path.join(tmp, "x.db")],
                           capture_output=True, text=True, timeout=10,
                           env=dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR))
        check(r.returncode == 2 and "--robot" in r.stderr, "an unknown --robot fails clearly")
        r = subprocess.run([binary, "--port", "0", "--db", os.path.join(tmp, "y.db")], capture_output=True,
                           text=True, timeout=10, env={k: v for k, v in os.environ.items() if not k.startswith("SITUATE_")})
        check(r.returncode == 2 and "token" in r.stderr, "no tokens: refuses to start")

        s = Server(binary, tmp)
        try:
            test_public(s)
            test_roles(s)
            test_errors(s)
            test_speech(s)
            test_keep_alive_and_pipelining(s)
            asyncio.run(test_stream_and_run(s))
            try:
                rc = s.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                rc = None
            check(rc == 0, "clean exit on SIGTERM (rc %s)" % rc)
        finally:
            if s.proc.poll() is None:
                s.proc.kill()
                s.proc.wait()
            err = s.proc.stderr.read()
        test_bad_token_limit(binary, tmp)
        r = subprocess.run([binary, "--db", s.db, "--export-run", "1"], capture_output=True, text=True, timeout=30)
        exported = json.loads(r.stdout) if r.returncode == 0 else {}
        check(r.returncode == 0 and exported.get("run", {}).get("id") == 1 and len(exported.get("cycles", [])) == 2,
              "--export-run 1 writes the run with its cycles")
    if check.failures:
        print("server stderr:\n" + err)
    check.finish()


if __name__ == "__main__":
    main()
