#!/usr/bin/python3
"""Security of situate-server against the real process on 127.0.0.1 (issue 8).

usage: security_test.py PATH/TO/situate-server SOURCE_DIR

- The role matrix, driven by GET /api/v1/openapi.json: every operation it lists is called as
  nobody, with an unknown token, as a kiosk and as an operator. docs/contract.md: health,
  openapi.json and /metrics are public; kiosks may place and read orders; operators may do
  everything. Missing or unknown token: 401; known token, wrong role: 403. A call that is
  allowed must not answer 401 or 403. Every refusal is the JSON error shape.
- Static files cannot escape the web root (a temporary web root whose parent holds a secret
  file): /../, %2e%2e, an encoded slash, a backslash, double encoding, /etc/passwd.
- The WebSocket refuses foreign Origins and messages over its size limit.
- Limits: a body over limits.body_bytes is 413, headers over limits.header_bytes 431.
- Repeated bad tokens from one address (a second server, limits.bad_tokens_per_minute 5):
  the first 5 are 401, the next 429 with Retry-After.
- Host names (DNS rebinding): a Host the server does not answer to is 403 forbidden_host, for
  the API and the stream; IP addresses and localhost are answered.
- Connections (a third server, limits.connections 8): with 8 open, the next is answered 503
  (JSON, Retry-After) and closed; once one closes, the next is served again.
- Tokens never appear in what the server writes to stdout and stderr (captured).
Standard library and python3-websockets only; every wait is bounded.
"""
import asyncio
import http.client
import json
import os
import socket
import subprocess
import sys
import tempfile
import time

import harness

OPERATOR = "sec-operator-Z8q3xK2vP0"
KIOSK = "sec-kiosk-M4t7wR1yN6"
BAD = "sec-wrong-J5h2cV9bL3"
SECRET = "SITUATE-SECRET-BESIDE-THE-WEB-ROOT"
PUBLIC = {("GET", "/api/v1/health"), ("GET", "/api/v1/openapi.json"), ("GET", "/metrics")}
# A kiosk's speech is an order in words (reports by speech are refused for it with 403); the
# domain gives the kiosk its catalogue.
KIOSK_MAY = {("POST", "/api/v1/orders"), ("GET", "/api/v1/orders"), ("GET", "/api/v1/orders/{id}"),
             ("POST", "/api/v1/speech"), ("GET", "/api/v1/domain")}
BODIES = {
    "/api/v1/orders": {"item": "soda"},
    "/api/v1/speech": {"text": "bring me a beer please"},
    "/api/v1/reports": {"placed": [{"item": "soda", "location": "shelf1"}]},
    "/api/v1/help/{id}/answer": {"answer": "give_up"},
    "/api/v1/reset": {"world": "paper"},
    "/api/v1/emergency-stop": {"engage": False},
}
check = harness.Checks()


def raw(port, method, target, headers=None, body=b""):
    """One request with the target sent exactly as given; returns (status, headers, body text)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    conn.putrequest(method, target, skip_accept_encoding=True, skip_host="Host" in (headers or {}))
    for k, v in (headers or {}).items():
        conn.putheader(k, v)
    if body:
        conn.putheader("Content-Length", str(len(body)))
    conn.endheaders(body or None)
    r = conn.getresponse()
    text = r.read().decode(errors="replace")
    conn.close()
    return r.status, dict(r.getheaders()), text


def is_error(text, code=None):
    try:
        j = json.loads(text)
    except ValueError:
        return False
    e = j.get("error") if isinstance(j, dict) else None
    return (isinstance(e, dict) and isinstance(e.get("code"), str) and isinstance(e.get("message"), str)
            and (code is None or e["code"] == code))


def call(port, method, path, token, body=None):
    headers = {"Host": "127.0.0.1:%d" % port}
    if token:
        headers["Authorization"] = "Bearer " + token
    data = b""
    if body is not None:
        data = json.dumps(body).encode()
        headers["Content-Type"] = "application/json"
    return raw(port, method, path, headers, data)


def test_matrix(port, kiosk_order):
    st, _, text = call(port, "GET", "/api/v1/openapi.json", None)
    check(st == 200, "openapi.json is public (%d)" % st)
    doc = json.loads(text)
    operations = [(m.upper(), p) for p, ops in doc["paths"].items() for m in ops
                  if m in ("get", "post", "put", "patch", "delete")]
    listed = set(operations)
    for needed in [("GET", "/api/v1/health"), ("GET", "/api/v1/state"), ("POST", "/api/v1/orders"),
                   ("GET", "/api/v1/orders/{id}"), ("POST", "/api/v1/reports"), ("GET", "/api/v1/cycles"),
                   ("GET", "/api/v1/cycles/{id}"), ("GET", "/api/v1/help"), ("POST", "/api/v1/help/{id}/answer"),
                   ("GET", "/api/v1/openapi.json"), ("GET", "/metrics"), ("GET", "/api/v1/stream")]:
        check(needed in listed, "openapi.json lists %s %s (docs/contract.md)" % needed)
    cells = 0
    # Calls with side effects that later calls depend on (reset) come last.
    operations.sort(key=lambda o: o[1] in ("/api/v1/reset", "/api/v1/emergency-stop"))
    for method, template in operations:
        path = template.replace("{id}", str(kiosk_order))
        body = BODIES.get(template) if method == "POST" else None
        public = (method, template) in PUBLIC
        for role, token in (("none", None), ("bad token", BAD), ("kiosk", KIOSK), ("operator", OPERATOR)):
            st, hdrs, text = call(port, method, path, token, body)
            cells += 1
            what = "%s %s as %s" % (method, template, role)
            if public:
                check(st == 200, "%s: public, 200 (%d)" % (what, st))
            elif role in ("none", "bad token"):
                check(st == 401 and is_error(text, "unauthorized"), "%s: 401 unauthorized (%d %s)" % (what, st, text[:80]))
                check("Bearer" in hdrs.get("WWW-Authenticate", ""), "%s: WWW-Authenticate: Bearer" % what)
            elif role == "kiosk" and (method, template) not in KIOSK_MAY:
                check(st == 403 and is_error(text, "forbidden"), "%s: 403 forbidden (%d %s)" % (what, st, text[:80]))
            else:
                check(st not in (401, 403), "%s: allowed, not 401/403 (%d %s)" % (what, st, text[:80]))
                if template == "/api/v1/stream":
                    check(st == 426, "%s without Upgrade: 426 (%d)" % (what, st))
                elif st >= 400:
                    check(is_error(text), "%s: a refusal is the JSON error shape (%d)" % (what, st))
    print("security: role matrix of %d operations x 4 roles = %d calls" % (len(operations), cells))
    # Malformed Authorization headers are 401 too, never 403 or 500.
    for authz in ("Bearer", "Bearer ", "Basic " + OPERATOR, "bearer" + OPERATOR, "Bearer " + OPERATOR + "x",
                  "Bearer " + OPERATOR[:-1], OPERATOR):
        st, _, text = raw(port, "GET", "/api/v1/state", {"Host": "127.0.0.1", "Authorization": authz})
        check(st == 401 and is_error(text), "Authorization %r: 401 (%d)" % (authz[:24], st))
    st, _, _ = raw(port, "GET", "/api/v1/state?token=" + OPERATOR, {"Host": "127.0.0.1"})
    check(st == 401, "a token in the query opens only the stream, not the API (%d)" % st)


def test_web_root(port):
    st, _, text = raw(port, "GET", "/", {"Host": "127.0.0.1"})
    check(st == 200 and "situate-test-index" in text, "the web root's index is served (%d)" % st)
    for target in ["/../secret.txt", "/..%2fsecret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt",
                   "/kiosk/..%2f..%2fsecret.txt", "/kiosk/%2e%2e/%2e%2e/secret.txt", "/..\\secret.txt",
                   "/kiosk\\..\\..\\secret.txt", "/%5c..%5csecret.txt", "/%252e%252e/secret.txt",
                   "/%252e%252e%252fsecret.txt", "/.%2e/secret.txt", "//secret.txt", "/./../secret.txt",
                   "/%00/../secret.txt", "/kiosk/../../secret.txt", "/../../../../etc/passwd",
                   "/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/..%c0%afsecret.txt", "/%2e%2e%5csecret.txt"]:
        try:
            st, _, text = raw(port, "GET", target, {"Host": "127.0.0.1"})
        except (OSError, http.client.HTTPException) as e:
            check(False, "GET %s: the server answers (%r)" % (target, e))
            continue
        check(SECRET not in text and "root:x:0:0" not in text and st in (400, 403, 404),
              "GET %s does not escape the web root (%d)" % (target, st))


async def ws_status(uri, **kw):
    import websockets
    try:
        async with websockets.connect(uri, open_timeout=5, **kw):
            return 101
    except websockets.exceptions.InvalidStatusCode as e:
        return e.status_code


async def test_stream(port):
    import websockets
    base = "ws://127.0.0.1:%d/api/v1/stream?token=%s" % (port, OPERATOR)
    for origin in ("http://evil.example", "null", "http://127.0.0.1.evil.example", "http://127.0.0.1:1",
                   "http://localhost:1"):
        st = await ws_status(base, origin=origin)
        check(st == 403, "stream from Origin %s: 403 (%s)" % (origin, st))
    st = await ws_status(base, origin="http://allowed.example")
    check(st == 101, "stream from a configured Origin: 101 (%s)" % st)
    st = await ws_status("ws://127.0.0.1:%d/api/v1/stream?token=%s" % (port, KIOSK))
    check(st == 403, "stream as a kiosk: 403 (%s)" % st)
    st = await ws_status("ws://127.0.0.1:%d/api/v1/stream?token=%s" % (port, BAD))
    check(st == 401, "stream with a bad token: 401 (%s)" % st)
    # The server reads nothing from clients; a small message is ignored, one past the
    # message limit (64 KiB) closes the session with 1009, and the server lives on.
    async with websockets.connect(base, open_timeout=5, max_size=None) as ws:
        await ws.send("hello")
        await ws.send("x" * 1024)
        await asyncio.sleep(0.3)
        check(ws.open, "small client messages are ignored, the stream stays open")
        try:
            await ws.send("x" * (64 * 1024 + 1))
            await asyncio.wait_for(ws.wait_closed(), 10)
        except (websockets.exceptions.ConnectionClosed, asyncio.TimeoutError):
            pass
        check(ws.close_code == 1009, "a message over 64 KiB closes the stream with 1009 (%s)" % ws.close_code)


def test_limits(port, body_limit, header_limit):
    big = json.dumps({"item": "soda", "pad": "x" * body_limit}).encode()
    st, _, text = raw(port, "POST", "/api/v1/orders",
                      {"Host": "127.0.0.1", "Authorization": "Bearer " + KIOSK, "Content-Type": "application/json"}, big)
    check(st == 413 and is_error(text, "payload_too_large"), "a body over %d bytes: 413 (%d)" % (body_limit, st))
    st, _, text = raw(port, "GET", "/api/v1/health", {"Host": "127.0.0.1", "X-Pad": "y" * (header_limit + 1)})
    check(st == 431 and is_error(text, "headers_too_large"), "headers over %d bytes: 431 (%d)" % (header_limit, st))
    st, _, _ = raw(port, "GET", "/api/v1/health", {"Host": "127.0.0.1"})
    check(st == 200, "the server answers after the oversized requests (%d)" % st)
    # A body that claims more than it sends times out or is refused, without a crash.
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(b"POST /api/v1/orders HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999\r\n\r\n{")
        data = s.recv(4096)
    check(b" 413 " in data.split(b"\r\n")[0], "Content-Length over the limit is refused at once with 413 (%r)"
          % data[:40])


def test_hosts(port):
    auth = {"Authorization": "Bearer " + OPERATOR}
    st, _, text = raw(port, "GET", "/api/v1/state", dict(auth, Host="rebound.example:%d" % port,
                                                          Origin="http://rebound.example:%d" % port))
    check(st == 403 and is_error(text, "forbidden_host"), "a rebound host name, same-origin: 403 forbidden_host (%d)" % st)
    st, _, text = raw(port, "GET", "/", {"Host": "rebound.example"})
    check(st == 403 and is_error(text, "forbidden_host"), "the dashboard under a rebound name: 403 (%d)" % st)
    upgrade = {"Host": "rebound.example", "Upgrade": "websocket", "Connection": "Upgrade",
               "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Version": "13"}
    st, _, text = raw(port, "GET", "/api/v1/stream?token=" + OPERATOR, upgrade)
    check(st == 403 and is_error(text, "forbidden_host"), "the stream under a rebound name: 403 (%d)" % st)
    for host in ("127.0.0.1:%d" % port, "localhost:%d" % port, "[::1]:%d" % port):
        st, _, _ = raw(port, "GET", "/api/v1/state", dict(auth, Host=host))
        check(st == 200, "Host %s is answered (%d)" % (host, st))


def test_connection_limit(port, limit):
    """With limits.connections = `limit` open, the next connection is refused with 503."""
    idle = [socket.create_connection(("127.0.0.1", port), timeout=10) for _ in range(limit)]
    try:
        st, hdrs, text = raw(port, "GET", "/api/v1/health", {"Host": "127.0.0.1"})
        check(st == 503 and is_error(text, "unavailable") and "limits.connections" in text,
              "with %d connections open the next is answered 503 naming limits.connections (%d %s)" % (limit, st, text[:90]))
        check((hdrs.get("Retry-After") or "").isdigit(), "the 503 carries Retry-After (%s)" % hdrs.get("Retry-After"))
        idle.pop().close()
        served = None
        for _ in range(100):  # the server sees the close on its next read: bounded wait
            st, _, _ = raw(port, "GET", "/api/v1/health", {"Host": "127.0.0.1"})
            if st == 200:
                served = st
                break
            time.sleep(0.05)
        check(served == 200, "once one closes, a new connection is served (%s)" % served)
    finally:
        for c in idle:
            c.close()
    st, _, text = call(port, "GET", "/metrics", None)
    refused = [line for line in text.splitlines() if line.startswith("situate_connections_refused_total")]
    check(st == 200 and refused and float(refused[0].split()[-1]) >= 1,
          "/metrics counts the refused connection (%s)" % refused)


def test_bad_token_flood(port, limit):
    """With limits.bad_tokens_per_minute = `limit`: `limit` bad tokens are 401, then 429."""
    statuses, retry_after = [], []
    for _ in range(limit + 5):
        st, hdrs, text = call(port, "GET", "/api/v1/state", "flood-" + BAD)
        statuses.append(st)
        if st == 429:
            retry_after.append(hdrs.get("Retry-After"))
            check(is_error(text), "429 is the JSON error shape")
    check(statuses[:limit] == [401] * limit, "the first %d bad tokens are 401 (%s)" % (limit, statuses[:limit]))
    check(statuses[limit:] == [429] * 5, "bad tokens past %d a minute from one address: 429 (%s)"
          % (limit, statuses[limit:]))
    check(retry_after and all(x and x.isdigit() and 0 < int(x) <= 60 for x in retry_after),
          "429 carries Retry-After in seconds, at most a minute (%s)" % retry_after[:3])
    st, _, _ = call(port, "GET", "/api/v1/health", None)
    check(st == 200, "the public health check still answers the slowed-down address (%d)" % st)
    st, _, _ = call(port, "GET", "/api/v1/state", OPERATOR)
    print("security: after the flood a good operator token from the same address gets %d" % st)


class Server:
    """situate-server with a temporary config; stdout and stderr captured into files."""

    def __init__(self, binary, src, tmp, name, config):
        path = os.path.join(tmp, name + ".json")
        with open(path, "w") as f:
            json.dump(config, f)
        self.out_path, self.err_path = os.path.join(tmp, name + ".stdout"), os.path.join(tmp, name + ".stderr")
        env = dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
        self.out = open(self.out_path, "w")
        self.err = open(self.err_path, "w")
        self.proc = subprocess.Popen([binary, "--config", path, "--port", "0", "--db", os.path.join(tmp, name + ".db")],
                                     cwd=src, env=env, stdout=subprocess.PIPE, stderr=self.err, text=True)
        line = self.proc.stdout.readline()
        self.out.write(line)
        if not line.startswith("listening on http://"):
            self.stop()
            raise SystemExit("situate-server did not start: %r %s" % (line, open(self.err_path).read()[-300:]))
        self.port = int(line.strip().rsplit(":", 1)[1])

    def stop(self):
        self.proc.terminate()
        try:
            rest, _ = self.proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rest, _ = self.proc.communicate()
        self.out.write(rest or "")
        self.out.close()
        self.err.close()
        return self.proc.returncode

    def logs(self):
        return open(self.out_path).read() + open(self.err_path).read()


def main():
    binary, src = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        web = os.path.join(tmp, "web")
        os.makedirs(os.path.join(web, "kiosk"))
        with open(os.path.join(web, "index.html"), "w") as f:
            f.write("<!doctype html><title>situate-test-index</title>")
        with open(os.path.join(web, "kiosk", "index.html"), "w") as f:
            f.write("<!doctype html><title>kiosk</title>")
        with open(os.path.join(tmp, "secret.txt"), "w") as f:
            f.write(SECRET)
        with open(os.path.join(src, "deploy", "situate.example.json")) as f:
            config = json.load(f)
        body_limit, header_limit, flood_limit = 4096, 2048, 5
        limits = dict(config.get("limits", {}), body_bytes=body_limit, header_bytes=header_limit)
        # The matrix sends bad tokens on purpose: the limiter is off for it, on for the flood.
        limits["bad_tokens_per_minute"] = 0
        config.update(web_root=web, step_delay_ms=0, allowed_origins=["http://allowed.example"], limits=limits)
        logs = ""
        s = Server(binary, src, tmp, "main", config)
        try:
            st, _, text = call(s.port, "POST", "/api/v1/orders", KIOSK, {"item": "soda"})
            check(st == 202, "the kiosk places an order (%d)" % st)
            kiosk_order = json.loads(text)["id"] if st == 202 else 1
            test_matrix(s.port, kiosk_order)
            test_web_root(s.port)
            asyncio.run(test_stream(s.port))
            test_limits(s.port, body_limit, header_limit)
            test_hosts(s.port)
        finally:
            check(s.stop() == 0, "situate-server exits cleanly")
            logs += s.logs()
        config["limits"] = dict(limits, bad_tokens_per_minute=flood_limit)
        f = Server(binary, src, tmp, "flood", config)
        try:
            test_bad_token_flood(f.port, flood_limit)
        finally:
            check(f.stop() == 0, "situate-server (limiter on) exits cleanly")
            logs += f.logs()
        config["limits"] = dict(limits, connections=8)
        c = Server(binary, src, tmp, "connections", config)
        try:
            test_connection_limit(c.port, 8)
        finally:
            check(c.stop() == 0, "situate-server (8 connections) exits cleanly")
            logs += c.logs()
        for name, token in (("operator", OPERATOR), ("kiosk", KIOSK), ("bad", BAD)):
            check(token not in logs, "the %s token never appears in the server's stdout/stderr" % name)
        print("security: %d bytes of server logs searched for tokens" % len(logs))
    check.finish()


if __name__ == "__main__":
    main()
