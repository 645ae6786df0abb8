"""What the fault tests of tests/faults share: a situate-server process with a temporary
config, its captured logs, its memory, and HTTP/1.1 calls on 127.0.0.1 (or, for the DDS link
test, run inside a network namespace). Standard library only; every wait is bounded."""
import http.client
import json
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "api"))
import harness  # noqa: E402  (tests/api/harness.py: Checks, request)

Checks = harness.Checks
SKIP = 77  # ctest SKIP_RETURN_CODE of every fault test


def skip(why):
    """Exits 77 (ctest SKIP) saying why; under SITUATE_REQUIRE_ROOT_TESTS=1 (CI, which runs as
    root and can stage every fault: .ci/run) a fault the machine cannot stage fails instead."""
    if os.environ.get("SITUATE_REQUIRE_ROOT_TESTS") == "1":
        print("FAIL: cannot stage the fault, and SITUATE_REQUIRE_ROOT_TESTS=1 forbids a skip:", why, flush=True)
        sys.exit(1)
    print("SKIP:", why, flush=True)
    sys.exit(SKIP)


def write_config(tmp, src, **overrides):
    """deploy/situate.example.json with `overrides` applied, written into `tmp`."""
    with open(os.path.join(src, "deploy", "situate.example.json")) as f:
        config = json.load(f)
    config.update(overrides)
    path = os.path.join(tmp, "config.json")
    with open(path, "w") as f:
        json.dump(config, f)
    return path


def counter_domain(tmp, src):
    """The paper's supermarket with a counter where deliveries stay (no hand-over place), written
    into `tmp`: the paper's store holds one unit of each item and a customer takes what is handed
    over, so most orders of a test about the server (load, a full disk) would be out of stock."""
    with open(os.path.join(src, "inference", "domains", "supermarket", "domain.json")) as f:
        domain = json.load(f)
    domain["robot"].pop("handover", None)
    path = os.path.join(tmp, "counter-domain.json")
    with open(path, "w") as f:
        json.dump(domain, f)
    return path


def vm_rss_kib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


class Server:
    """situate-server --port 0 with tokens from the environment; stderr goes to a file so the
    tests can read the logs afterwards. `prefix` runs it under another command (ip netns exec)."""

    def __init__(self, binary, args, cwd, env, log_path, prefix=(), preexec_fn=None, host="127.0.0.1"):
        self.log_path = log_path
        self.log = open(log_path, "a")
        self.proc = subprocess.Popen(list(prefix) + [binary, "--port", "0"] + list(args), cwd=cwd, env=env,
                                     stdout=subprocess.PIPE, stderr=self.log, text=True, preexec_fn=preexec_fn)
        self.host = host
        self.stdout_lines = []
        line = self.proc.stdout.readline().strip()
        self.stdout_lines.append(line)
        if not line.startswith("listening on http://"):
            self.proc.kill()
            self.proc.wait()
            raise RuntimeError("situate-server did not start: %r (log: %s)" % (line, open(log_path).read()[-400:]))
        self.port = int(line.rsplit(":", 1)[1])

    def request(self, method, path, token, body=None, timeout=10):
        conn = http.client.HTTPConnection(self.host, self.port, timeout=timeout)
        headers = {"Authorization": "Bearer " + token} if token else {}
        data = None
        if body is not None:
            data = json.dumps(body)
            headers["Content-Type"] = "application/json"
        try:
            conn.request(method, path, body=data, headers=headers)
            r = conn.getresponse()
            text = r.read().decode()
        finally:
            conn.close()
        try:
            parsed = json.loads(text) if text else None
        except ValueError:
            parsed = None
        return r.status, parsed

    def alive(self):
        return self.proc.poll() is None

    def stop(self, sig=signal.SIGTERM, timeout=20):
        """Stops the server; returns its exit code (None if it had to be killed)."""
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            rc = None
        rest = self.proc.stdout.read()
        if rest:
            self.stdout_lines.extend(rest.splitlines())
        self.proc.stdout.close()
        self.log.close()
        return rc

    def logs(self):
        with open(self.log_path) as f:
            return "\n".join(self.stdout_lines) + "\n" + f.read()


def wait_for(what, predicate, seconds, step=0.2):
    """Polls predicate() until it returns a true value or `seconds` pass; returns its last value."""
    deadline = time.time() + seconds
    value = predicate()
    while not value and time.time() < deadline:
        time.sleep(step)
        value = predicate()
    return value
