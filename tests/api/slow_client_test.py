#!/usr/bin/python3
"""A WebSocket subscriber too slow to keep up is dropped with a close reason, and the others are
not held back (issue 5).

usage: slow_client_test.py SERVER_BINARY

The server runs with a small per-session queue (limits.ws_queue = 8) and a small kernel send
buffer per WebSocket (limits.ws_send_buffer_bytes = 8192). One subscriber opens the
stream over a raw socket with a tiny receive buffer and never reads; a second one reads
everything. Orders make the paper's run produce events (cycles carry their three trees, tens of
kilobytes each), so the slow one's socket fills, its queue passes 8 and the server drops it:
the slow socket ends with a close frame 1008 "too slow: event queue full" (or is cut off),
/metrics counts the drop, and the reading subscriber got every event in order and stays
connected. Every wait is bounded.
"""
import asyncio
import base64
import json
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time

import websockets

from harness import Checks, request

OPERATOR = "slow-client-operator-token"
KIOSK = "slow-client-kiosk-token"
check = Checks()
RUNS = 6


def raw_subscriber(port):
    """A WebSocket handshake over a plain socket whose receive buffer is tiny; never reads after."""
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(("GET /api/v1/stream?token=%s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\n"
               "Connection: Upgrade\r\nSec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n\r\n"
               % (OPERATOR, port, key)).encode())
    head = b""
    while b"\r\n\r\n" not in head:
        chunk = s.recv(1)
        if not chunk:
            break
        head += chunk
    return s, head.split(b"\r\n", 1)[0].decode()


def close_reason(s, timeout):
    """Reads what is left on the slow socket: (close code, reason) of a close frame, or None."""
    s.settimeout(timeout)
    data = b""
    try:
        while True:
            chunk = s.recv(1 << 16)
            if not chunk:
                break
            data += chunk
    except (socket.timeout, ConnectionResetError):
        pass
    # Walk the frames; the server's frames are unmasked.
    i = 0
    while i + 2 <= len(data):
        op = data[i] & 0x0F
        n = data[i + 1] & 0x7F
        j = i + 2
        if n == 126:
            n = struct.unpack(">H", data[j:j + 2])[0]
            j += 2
        elif n == 127:
            n = struct.unpack(">Q", data[j:j + 8])[0]
            j += 8
        if j + n > len(data):
            break
        if op == 0x8:
            payload = data[j:j + n]
            code = struct.unpack(">H", payload[:2])[0] if len(payload) >= 2 else None
            return code, payload[2:].decode(errors="replace")
        i = j + n
    return None


def drops(port):
    import http.client
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request("GET", "/metrics")
    text = c.getresponse().read().decode()
    total = 0.0
    for line in text.splitlines():
        if line.startswith("situate_websocket_drops_total") and 'reason="queue_full"' in line:
            total += float(line.rsplit(" ", 1)[1])
    return total


async def run(port, slow):
    received = []
    async with websockets.connect("ws://127.0.0.1:%d/api/v1/stream?token=%s" % (port, OPERATOR),
                                  max_size=1 << 24) as fast:
        async def reader():
            async for m in fast:
                received.append(json.loads(m))
        task = asyncio.create_task(reader())
        loop = asyncio.get_running_loop()
        ids = []
        # RUNS paper runs' worth of events, each on the paper's world again: enough bytes to pass
        # what the slow subscriber can hold (its kernel buffers, the server's batching layer of
        # about ws_send_buffer_bytes, and ws_queue events).
        for run_no in range(RUNS):
            if run_no:
                await loop.run_in_executor(None, request, port, "POST", "/api/v1/reset", OPERATOR, {"world": "paper"})
                await asyncio.sleep(1.0)
            # The reset is accepted (202) before the worker applies it: until then the robot
            # still believes the paper world's one soda gone, and an order is refused with 409
            # out_of_stock. Ordered again until the reset has taken effect; any other answer,
            # or a refusal that lasts, fails the run (it would test nothing).
            deadline = time.time() + 60
            while True:
                st, j = await loop.run_in_executor(None, request, port, "POST", "/api/v1/orders", KIOSK, {"item": "soda"})
                if st == 409 and (j or {}).get("error", {}).get("code") == "out_of_stock" and run_no and time.time() < deadline:
                    await asyncio.sleep(0.2)
                    continue
                break
            check(st == 202, "run %d: the order is taken (%d %s)" % (run_no, st, j))
            if st != 202:
                continue
            ids.append(j["id"])
            deadline = time.time() + 60
            while time.time() < deadline:
                st, o = await loop.run_in_executor(None, request, port, "GET", "/api/v1/orders/%d" % j["id"], OPERATOR)
                if st == 200 and o["status"] in ("delivered", "failed"):
                    break
                await asyncio.sleep(0.2)
        deadline = time.time() + 90
        while time.time() < deadline:
            st, j = await loop.run_in_executor(None, request, port, "GET", "/api/v1/orders?limit=100", OPERATOR)
            done = [o for o in j["orders"] if o["status"] in ("delivered", "failed")] if st == 200 else []
            if len(done) >= len(ids):
                break
            await asyncio.sleep(0.2)
        await asyncio.sleep(0.5)
        check(fast.open, "the reading subscriber stays connected")
        task.cancel()
    types = [e["type"] for e in received]
    cycles = sum(1 for t in types if t == "cycle")
    print("reading subscriber got %d events (%d cycles)" % (len(received), cycles), flush=True)
    check(cycles >= 2 * RUNS, "the reading subscriber got every run's cycles, two each (%d)" % cycles)
    check(all(a["time_ms"] <= b["time_ms"] for a, b in zip(received, received[1:])), "in order")


def main():
    binary = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory(prefix="situate-slow-") as tmp:
        config = os.path.join(tmp, "config.json")
        with open(config, "w") as f:
            json.dump({"tokens": [{"token": OPERATOR, "role": "operator", "name": "op"},
                                  {"token": KIOSK, "role": "kiosk", "name": "kiosk-1"}],
                       "limits": {"ws_queue": 8, "ws_send_buffer_bytes": 8192}}, f)
        env = {k: v for k, v in os.environ.items() if not k.startswith("SITUATE_")}
        proc = subprocess.Popen([binary, "--config", config, "--port", "0", "--db", os.path.join(tmp, "s.db")],
                                cwd=tmp, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = proc.stdout.readline().strip()
            check(line.startswith("listening on http://127.0.0.1:"), "the server listens (%r)" % line)
            port = int(line.rsplit(":", 1)[1])
            slow, status = raw_subscriber(port)
            check(status.startswith("HTTP/1.1 101"), "the slow subscriber is upgraded (%s)" % status)
            asyncio.run(run(port, slow))
            got = close_reason(slow, 5)
            print("slow subscriber's end:", got, flush=True)
            check(got is None or (got[0] == 1008 and "too slow" in got[1]),
                  "the slow subscriber is closed as too slow (%r)" % (got,))
            check(drops(port) >= 1, "/metrics counts the drop")
            st, _ = request(port, "GET", "/api/v1/health", "")
            check(st == 200, "the server serves on")
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    check.finish()


if __name__ == "__main__":
    main()
