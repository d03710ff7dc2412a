"""Headless Chromium driven through chromedriver's W3C WebDriver HTTP API,
with the standard library only (no selenium): what RaySuite's browser test
and the demo need (navigate, run scripts, drag, read the console).

    wd = WebDriver(work_dir); wd.start(user_data_dir); wd.navigate(url); ...; wd.quit()

Chromium runs with the flags this closed network needs (no background
networking, no component updates, no QUIC) and a fresh user data folder.
"""
import ctypes
import json
import os
import signal
import socket
import subprocess
import time
import urllib.error
import urllib.request

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
# The W3C element reference key.
ELEMENT = "element-6066-11e4-a52e-4f735466cecf"


class Failure(Exception):
    """A check or a browser command that failed."""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, probe, timeout, interval=0.1):
    """probe() until it returns something true; Failure naming `what` after `timeout` s."""
    end = time.monotonic() + timeout
    while True:
        value = probe()
        if value:
            return value
        if time.monotonic() > end:
            raise Failure(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(interval)


# ---- images ------------------------------------------------------------------

def die_with_parent():
    """preexec_fn: SIGKILL when this test dies (a CTest timeout, say), no orphan left."""
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def kill_group(proc):
    """The process and whatever it started in its session (Chromium's helpers)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        pass


# ---- WebDriver ---------------------------------------------------------------

class WebDriver:
    """The few W3C WebDriver commands this test needs, over chromedriver's HTTP API."""

    def __init__(self, work):
        self.port = free_port()
        self.log_path = os.path.join(work, "chromedriver.log")
        self.proc = subprocess.Popen(
            [CHROMEDRIVER, f"--port={self.port}", f"--log-path={self.log_path}"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
            preexec_fn=die_with_parent)
        self.base = f"http://127.0.0.1:{self.port}"
        self.session = None
        wait_for("chromedriver", self._ready, 15)

    def _ready(self):
        try:
            return self.call("GET", "/status", timeout=2).get("ready")
        except (OSError, Failure):
            return False

    def call(self, method, path, body=None, timeout=30):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(self.base + path, data=data, method=method,
                                         headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=timeout) as reply:
                return json.loads(reply.read())["value"]
        except urllib.error.HTTPError as e:
            try:
                value = json.loads(e.read())["value"]
                message = f"{value.get('error')}: {value.get('message', '').splitlines()[0]}"
            except (ValueError, KeyError, IndexError, AttributeError):
                message = str(e)
            raise Failure(f"WebDriver {method} {path}: {message}")

    def start(self, user_data_dir, window=(740, 560)):
        args = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                f"--user-data-dir={user_data_dir}", f"--window-size={window[0]},{window[1]}"]
        capabilities = {"browserName": "chrome",
                        "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
                        "goog:loggingPrefs": {"browser": "ALL"}}
        value = self.call("POST", "/session", {"capabilities": {"alwaysMatch": capabilities}}, timeout=60)
        self.session = value["sessionId"]
        self.call("POST", self._s("/timeouts"), {"script": 20000, "pageLoad": 20000})
        return value["capabilities"].get("browserVersion", "?")

    def _s(self, path):
        return f"/session/{self.session}{path}"

    def navigate(self, url):
        self.call("POST", self._s("/url"), {"url": url})

    def execute(self, script, *args):
        return self.call("POST", self._s("/execute/sync"), {"script": script, "args": list(args)})

    def execute_async(self, script, *args):
        return self.call("POST", self._s("/execute/async"), {"script": script, "args": list(args)})

    def element(self, css):
        value = self.call("POST", self._s("/element"), {"using": "css selector", "value": css})
        return {ELEMENT: value[ELEMENT]}

    def drag(self, element, dx):
        """Left-button drag across `element` (from left of its centre), dx pixels in 300 ms."""
        actions = [{"type": "pointerMove", "duration": 0, "origin": element, "x": -dx // 2, "y": 0},
                   {"type": "pointerDown", "button": 0},
                   {"type": "pointerMove", "duration": 300, "origin": "pointer", "x": dx, "y": 0},
                   {"type": "pointerUp", "button": 0}]
        self.call("POST", self._s("/actions"),
                  {"actions": [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
                                "actions": actions}]})
        self.call("DELETE", self._s("/actions"))

    def browser_log(self):
        # chromedriver's extension (goog:loggingPrefs) for the page's console.
        entries = self.call("POST", self._s("/se/log"), {"type": "browser"}, timeout=10)
        return [f"{e.get('level')} {e.get('message')}" for e in entries]

    def quit(self):
        if self.session:
            try:
                self.call("DELETE", self._s(""), timeout=10)
            except (OSError, Failure):
                pass
            self.session = None
        kill_group(self.proc)


