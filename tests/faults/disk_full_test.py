#!/usr/bin/python3
"""The SQLite disk fills up under situate-server.

usage: disk_full_test.py PATH/TO/situate-server SOURCE_DIR

As root the database lives on a tmpfs of 8 MiB (mounted by the test on a temporary folder);
a filler file then takes all of it but FREE_KIB. Without root the server runs under an
RLIMIT_FSIZE just above the database's size, with SIGXFSZ ignored, so a write past it fails
with EFBIG as it would on a full disk. Then kiosks place orders until writes fail, and:
  - the server does not crash and keeps answering (health, state);
  - an order it cannot store is refused with 503 and the JSON error shape, never a 202;
  - when space is freed (filler removed / limit raised) orders are acknowledged again;
  - after a restart on a big disk (the database copied off the tmpfs), every order ever
    acknowledged with 202 is there.
"""
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile

import faults

OPERATOR = "disk-test-operator-token"
KIOSK = "disk-test-kiosk-token"
TMPFS_KIB = 8 * 1024
FREE_KIB = 96
MAX_ORDERS = 5000  # a bound on the loop: the disk fills long before
check = faults.Checks()


def is_error_shape(j, code=None):
    return (isinstance(j, dict) and isinstance(j.get("error"), dict) and isinstance(j["error"].get("code"), str)
            and isinstance(j["error"].get("message"), str) and (code is None or j["error"]["code"] == code))


def fill(path, leave_kib):
    """Writes `path` until the filesystem has `leave_kib` KiB left (or is full)."""
    st = os.statvfs(os.path.dirname(path))
    free = st.f_bavail * st.f_frsize
    want = max(0, free - leave_kib * 1024)
    with open(path, "wb") as f:
        try:
            f.write(b"\0" * want)
            f.flush()
            os.fsync(f.fileno())
        except OSError:
            pass


def order_until_refused(s, acked, label):
    """Places orders until one is refused; returns (status, body) of the refusal, or None."""
    # The items of the assistant's report: the robot believes nothing about the cereal, so an
    # order for it is refused at once as out of stock, whatever the disk.
    items = ["soda", "beer", "soup", "biscuits"]
    for i in range(MAX_ORDERS):
        st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": items[i % len(items)]})
        if st == 202:
            acked.append(j["id"])
            continue
        return st, j
    print("%s: %d orders and the disk is not full" % (label, MAX_ORDERS))
    return None


def main():
    binary, src = sys.argv[1], sys.argv[2]
    # SITUATE_FAULTS_NO_ROOT=1 takes the RLIMIT_FSIZE path even as root.
    root = os.geteuid() == 0 and not os.environ.get("SITUATE_FAULTS_NO_ROOT")
    env = dict(os.environ, SITUATE_OPERATOR_TOKEN=OPERATOR, SITUATE_KIOSK_TOKEN=KIOSK)
    with tempfile.TemporaryDirectory() as tmp:
        small = os.path.join(tmp, "small")
        os.mkdir(small)
        mounted = False
        if root:
            mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%dk" % TMPFS_KIB, "situate-disk-full", small],
                                     stderr=subprocess.DEVNULL).returncode == 0
        config = faults.write_config(tmp, src, step_delay_ms=0, domain=faults.counter_domain(tmp, src))
        db = os.path.join(small, "full.db")
        preexec = None
        if not mounted:
            # The limit is set once the database exists (a first run creates its schema).
            s0 = faults.Server(binary, ["--config", config, "--db", db], src, env, os.path.join(tmp, "server.log"))
            s0.stop()
            limit = os.path.getsize(db) + 512 * 1024  # room for the start-up writes

            def preexec():
                signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
                resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
        print("disk full by", "a %d KiB tmpfs" % TMPFS_KIB if mounted else "RLIMIT_FSIZE", flush=True)
        filler = os.path.join(small, "filler")
        acked = []
        try:
            s = faults.Server(binary, ["--config", config, "--db", db], src, env, os.path.join(tmp, "server.log"),
                              preexec_fn=preexec)
            try:
                st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": "soda"})
                check(st == 202, "an order is acknowledged while there is room (%d)" % st)
                if st == 202:
                    acked.append(j["id"])
                if mounted:
                    fill(filler, FREE_KIB)
                refusal = order_until_refused(s, acked, "full")
                check(refusal is not None, "writes fail once the disk is full (after %d orders)" % len(acked))
                if refusal:
                    st, j = refusal
                    check(st == 503, "an order the disk cannot hold is refused with 503 (%d %s)" % (st, j))
                    check(is_error_shape(j, "unavailable"), "the refusal is a JSON error, code unavailable (%s)" % j)
                    # SQLite says "full" for ENOSPC, "disk I/O error" for EFBIG (the rlimit).
                    check(is_error_shape(j) and ("full" in j["error"]["message"] or
                                                 (not mounted and "I/O" in j["error"]["message"])),
                          "the refusal says why: the disk (%s)" % j)
                # More orders on the full disk: every one refused, the server alive and answering.
                statuses = [s.request("POST", "/api/v1/orders", KIOSK, {"item": "soup"})[0] for _ in range(20)]
                check(all(x != 202 for x in statuses), "no order is acknowledged on the full disk (%s)" % statuses)
                check(s.alive(), "the server is alive on the full disk")
                st, j = s.request("GET", "/api/v1/health", None)
                check(st == 200, "health answers on the full disk (%d)" % st)
                st, j = s.request("GET", "/api/v1/state", OPERATOR)
                check(st == 200, "state answers on the full disk (%d)" % st)
                st, j = s.request("GET", "/api/v1/orders/%d" % acked[-1], KIOSK) if acked else (0, None)
                check(st == 200, "an acknowledged order is still readable on the full disk (%d)" % st)
                full_count = len(acked)

                # Space comes back: service resumes.
                if mounted:
                    os.remove(filler)
                else:
                    resource.prlimit(s.proc.pid, resource.RLIMIT_FSIZE, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))
                # Probes until one is acknowledged (refusals meanwhile are the full disk's 503s);
                # every acknowledged probe joins the orders the restart must hold.
                probes = []

                def acknowledged():
                    st, j = s.request("POST", "/api/v1/orders", KIOSK, {"item": "beer"})
                    probes.append(st)
                    if st == 202:
                        acked.append(j["id"])
                        return j
                    check(st == 503, "a probe before the space is back is refused with 503 (%d %s)" % (st, j))
                    return None
                resumed = faults.wait_for("orders accepted again", acknowledged, 20, step=0.5)
                check(resumed is not None, "an order is acknowledged within 20 s of the space freed (probes %s)" % probes)
                ok = [s.request("POST", "/api/v1/orders", KIOSK, {"item": "beer"}) for _ in range(5)]
                for st, j in ok:
                    if st == 202:
                        acked.append(j["id"])
                check(all(st == 202 for st, _ in ok), "orders are acknowledged again once space is freed (%s)"
                      % [st for st, _ in ok])
                print("disk full: %d orders acknowledged before the disk was full, %d in all" % (full_count, len(acked)))
            finally:
                rc = s.stop()
                check(rc == 0, "the server exits cleanly after the full disk (%s)" % rc)

            # Restart on a big disk: every acknowledged order is there.
            big = os.path.join(tmp, "big")
            os.mkdir(big)
            for name in os.listdir(small):
                if name.startswith("full.db"):
                    shutil.copy(os.path.join(small, name), big)
            s2 = faults.Server(binary, ["--config", config, "--db", os.path.join(big, "full.db")], src, env,
                               os.path.join(tmp, "server2.log"))
            try:
                missing = [oid for oid in acked if s2.request("GET", "/api/v1/orders/%d" % oid, KIOSK)[0] != 200]
                check(not missing, "every acknowledged order (%d) is in the database after restart (missing %s)"
                      % (len(acked), missing[:10]))
            finally:
                check(s2.stop() == 0, "the restarted server exits cleanly")
        finally:
            if mounted:
                subprocess.run(["umount", "-l", small])
    check.finish()


if __name__ == "__main__":
    main()
