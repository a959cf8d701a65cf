"""A lockstep Wood-Berry loop with the monitor serving its page, for the browser tests.

Every process is started here and ended here, by PID. The DDS domain is claimed the way
tests/support/test_domain.h claims one (an flock on a file per domain), so that this test
never shares a domain with another test running beside it.
"""
import fcntl
import json
import os
import signal
import sqlite3
import subprocess
import time
import urllib.error
import urllib.request

TEST_DOMAIN_COUNT = 99


def claim_test_domain():
    """The first free domain from the PID (1..99), held until this process ends."""
    folder = os.environ.get("TMPDIR") or "/tmp"
    for step in range(TEST_DOMAIN_COUNT):
        domain = 1 + (os.getpid() + step) % TEST_DOMAIN_COUNT
        handle = open(os.path.join(folder, f"neurodmc-test-domain-{domain}.lock"), "a+")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        claim_test_domain.held.append(handle)  # the claim lives as long as the process
        return domain
    raise RuntimeError("every test DDS domain is taken")


claim_test_domain.held = []


def wait_for(what, condition, timeout, interval=0.1):
    """Polls @p condition until it returns something true; fails naming @p what."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


class HmiLoop:
    """neurodmc-monitor --http, neurodmc-controller and a lockstep neurodmc-plant."""

    def __init__(self, binary_dir, source_dir, folder, samples=400000):
        self.folder = folder
        self.domain = claim_test_domain()
        self.loop_id = f"hmi-{os.getpid()}"
        self.db = os.path.join(folder, "monitor.sqlite")
        info = os.path.join(folder, "http.json")
        scenario = os.path.join(source_dir, "tools/scenarios/wood_berry.yaml")
        common = ["--config", scenario, "--domain", str(self.domain), "--loop-id", self.loop_id]
        binaries = os.path.join(binary_dir, "bin")
        self.processes = {}
        self._start("monitor", [f"{binaries}/neurodmc-monitor", *common, "--http", "127.0.0.1:0",
                                "--http-info", info, "--db", self.db, "--view", "plain",
                                "--no-plots"])
        self._start("controller", [f"{binaries}/neurodmc-controller", *common])
        self._start("plant", [f"{binaries}/neurodmc-plant", *common, "--lockstep",
                              "--samples", str(samples), "--wait-readers", "2"])
        def read_info():
            self._check_alive()
            if not os.path.exists(info):
                return None
            with open(info) as f:
                return json.load(f)
        http = wait_for("the monitor's --http-info file", read_info, 30)
        self.url, self.token = http["url"], http["token"]
        assert os.stat(info).st_mode & 0o077 == 0, "the token file is readable by others"

    def _start(self, name, argv):
        log = open(os.path.join(self.folder, f"{name}.log"), "w")
        self.processes[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)

    def _check_alive(self):
        for name, p in self.processes.items():
            if p.poll() is not None:
                with open(os.path.join(self.folder, f"{name}.log")) as f:
                    raise AssertionError(f"{name} exited with {p.returncode}:\n{f.read()[-3000:]}")

    def stop(self):
        for p in self.processes.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.processes.values():
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    # ---- the server's API, directly ------------------------------------------------------
    def get(self, path):
        with urllib.request.urlopen(self.url.rstrip("/") + path, timeout=10) as r:
            return json.load(r)

    def post(self, path, body, token=None):
        """(HTTP status, JSON reply)."""
        request = urllib.request.Request(
            f"{self.url.rstrip('/')}{path}?loop={self.loop_id}", data=json.dumps(body).encode(),
            headers={"Content-Type": "application/json",
                     **({"Authorization": f"Bearer {token}"} if token else {})})
        try:
            with urllib.request.urlopen(request, timeout=10) as r:
                return r.status, json.load(r)
        except urllib.error.HTTPError as e:
            return e.code, json.load(e)

    def status(self):
        loops = self.get("/api/loops")["loops"]
        return next(s for s in loops if s["loop_id"] == self.loop_id)

    def wait_samples(self, n, timeout=60):
        return wait_for(f"{n} samples", lambda: self._check_alive() or self.status()["joined"] >= n,
                        timeout)

    # ---- the log, read independently of the monitor ---------------------------------------
    def log(self):
        connection = sqlite3.connect(f"file:{self.db}?mode=ro", uri=True, timeout=10)
        connection.row_factory = sqlite3.Row
        return connection
