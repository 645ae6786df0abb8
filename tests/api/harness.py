"""What the end-to-end scripts of tests/api share: counted checks, plain HTTP calls and stopping
the processes they started."""
import http.client
import json
import signal
import subprocess
import sys
import time


class Checks:
    """Counts checks; prints each failure at once and the closing 'N passed, N failed' line."""

    def __init__(self):
        self.passed = 0
        self.failures = []

    def __call__(self, cond, what):
        if cond:
            self.passed += 1
        else:
            self.failures.append(what)
            print("FAIL:", what, flush=True)

    def finish(self):
        print("%d passed, %d failed" % (self.passed, len(self.failures)))
        sys.exit(1 if self.failures else 0)


def request(port, method, path, token, body=None):
    """One request to 127.0.0.1:port with a bearer token; returns (status, parsed JSON or None)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    headers = {"Authorization": "Bearer " + token}
    data = None
    if body is not None:
        data = json.dumps(body)
        headers["Content-Type"] = "application/json"
    conn.request(method, path, body=data, headers=headers)
    r = conn.getresponse()
    text = r.read().decode()
    conn.close()
    return r.status, (json.loads(text) if text else None)


def wait_for(what, fn, timeout, step=0.02):
    """Polls fn() until it returns a true value; returns (value, seconds) or (None, timeout)."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        v = fn()
        if v:
            return v, time.time() - t0
        time.sleep(step)
    print("timed out waiting for", what, flush=True)
    return None, timeout


def order_end(port, token, oid, timeout):
    """Waits for order oid to end; its last status ("delivered" or "failed"), or None."""
    def ended():
        st, o = request(port, "GET", "/api/v1/orders/%d" % oid, token)
        return o.get("status") if st == 200 and o.get("status") in ("delivered", "failed") else None

    status, _ = wait_for("order %d to end" % oid, ended, timeout, step=0.2)
    return status


def stop(procs, check, clean_exit=True):
    """SIGTERM to every (name, process) at once, then each waited for up to 20 s (killed, and a
    failed check, after that); with clean_exit each must also exit 0."""
    for _, p in procs:
        p.send_signal(signal.SIGTERM)
    for name, p in procs:
        try:
            rc = p.wait(timeout=20)
            if clean_exit:
                check(rc == 0, "%s exits cleanly on SIGTERM (%d)" % (name, rc))
        except subprocess.TimeoutExpired:
            p.kill()
            check(False, "%s exits on SIGTERM" % name)
