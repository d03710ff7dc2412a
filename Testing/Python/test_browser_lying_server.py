#!/usr/bin/python3
"""The browser page of VideoDelivery against a lying server (issue 27): a fake
stream server in this script speaks the real protocol (it serves the real page
files and the WebSocket at /stream, checks the page's Hello and token, answers
"accepted") and then announces sizes beyond the page's bounds. For each lie
the page, in the headless Chromium the other browser tests use, must refuse
the server with its error status ("refused the server: ..."), size nothing by
the lie (no view, no canvas, no video box), not reconnect, and keep its JS heap
small. The control: the same fake server announcing honest sizes is accepted
(the page sizes its view by them), so the checks can fail.

    /usr/bin/python3 test_browser_lying_server.py [WEB_ROOT]
"""
import base64
import hashlib
import os
import secrets
import shutil
import signal
import socket
import struct
import sys
import tempfile
import threading
import time
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Tools"))
from headless_chromium import CHROMEDRIVER, CHROMIUM, Failure, WebDriver, wait_for  # noqa: E402

MAGIC, VERSION = 0x53565352, 1
HELLO, CONFIG, TILE_FRAME, STATS, BYE = 1, 2, 3, 6, 7
WS_GUID = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11"
TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8"}
# A page that sized a canvas, a video or a buffer by one of the lies would
# hold hundreds of MB to GB; an idle page holds 1-3 MB (measured), plus the
# message it was sent: the WebSocket hands a whole message to the page before
# the page can read its header (a 64 MiB + 1 TileFrame: 65 MiB heap).
HEAP_LIMIT = 32 << 20


def log(text):
    print(text, flush=True)


def message(kind, payload):
    return struct.pack("<IHHI", MAGIC, VERSION, kind, len(payload)) + payload


def protocol_string(text):
    data = text.encode()
    return struct.pack("<H", len(data)) + data


def config(view, tile, index=0, count=1, name="fake"):
    """A Config payload: codec, view w h, tile x y w h, tile index and count, encoder name."""
    return struct.pack("<B6I2H", 0, *view, *tile, index, count) + protocol_string(name)


def stats(values):
    return struct.pack("<H", len(values)) + b"".join(protocol_string(k) + struct.pack("<d", v) for k, v in values)


# name: (the messages after "accepted", what the page's refusal must name; None: honest)
CASES = {
    "honest": ([message(CONFIG, config((320, 180), (0, 0, 320, 180)))], None),
    "view of 16384x16384": ([message(CONFIG, config((16384, 16384), (0, 0, 320, 180)))], "exceeds this page's bound"),
    "view 100000 wide": ([message(CONFIG, config((100000, 64), (0, 0, 320, 64)))], "exceeds this page's bound"),
    "tile beyond the view": ([message(CONFIG, config((320, 180), (200, 0, 320, 180)))], "the tile does not fit"),
    "tile of 2^32-1": ([message(CONFIG, config((320, 180), (0, 0, 0xFFFFFFFF, 180)))], "the tile does not fit"),
    "tile index beyond the count": ([message(CONFIG, config((320, 180), (0, 0, 320, 180), 3, 2))],
                                    "the tile does not fit"),
    "Config of 4096 bytes": ([message(CONFIG, config((320, 180), (0, 0, 320, 180), name="x" * 4000))],
                             "message type 2 of"),
    "Stats of 20000 bytes": ([message(STATS, stats([("x" * 60, 1.0)] * 320))], "message type 6 of"),
    "TileFrame beyond 64 MiB": ([message(TILE_FRAME, bytes((64 << 20) + 1))], "message type 3 of"),
}


class FakeServer:
    """Serves the page's files and one scenario on /stream (the real protocol over WebSocket)."""

    def __init__(self, web_root, token, messages):
        self.web_root, self.token, self.messages = web_root, token, messages
        self.listener = socket.socket()
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(8)
        self.port = self.listener.getsockname()[1]
        self.streams = 0  # WebSocket connections to /stream
        self.hellos = []  # (token, client name) of each Hello
        self.closed_by_page = 0
        self.stopping = False
        threading.Thread(target=self._accept, daemon=True).start()

    def stop(self):
        self.stopping = True
        self.listener.close()

    def _accept(self):
        while not self.stopping:
            try:
                conn, _ = self.listener.accept()
            except OSError:
                return
            threading.Thread(target=self._serve, args=(conn,), daemon=True).start()

    def _serve(self, conn):
        try:
            with conn:
                conn.settimeout(20)
                request = b""
                while b"\r\n\r\n" not in request:
                    chunk = conn.recv(4096)
                    if not chunk:
                        return
                    request += chunk
                head = request.split(b"\r\n\r\n", 1)[0].decode("latin-1").split("\r\n")
                path = head[0].split(" ")[1].split("?")[0]
                headers = {k.strip().lower(): v.strip() for k, v in (h.split(":", 1) for h in head[1:] if ":" in h)}
                if path == "/stream" and headers.get("upgrade", "").lower() == "websocket":
                    self._stream(conn, headers)
                else:
                    self._file(conn, path)
        except OSError:
            pass
        except Exception:  # a bug of this fake server: show it
            traceback.print_exc()

    def _file(self, conn, path):
        name = "index.html" if path == "/" else path.lstrip("/")
        full = os.path.join(self.web_root, name)
        if "/" in name or not os.path.isfile(full):
            conn.sendall(b"HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n")
            return
        body = open(full, "rb").read()
        kind = TYPES.get(os.path.splitext(name)[1], "application/octet-stream")
        conn.sendall(f"HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {len(body)}\r\n"
                     "Cache-Control: no-store\r\nConnection: close\r\n\r\n".encode() + body)

    def _stream(self, conn, headers):
        accept = base64.b64encode(hashlib.sha1((headers["sec-websocket-key"] + WS_GUID).encode()).digest())
        conn.sendall(b"HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                     b"Sec-WebSocket-Accept: " + accept + b"\r\n\r\n")
        self.streams += 1
        opcode, hello = read_ws(conn)
        if opcode != 2 or len(hello) < 12 or struct.unpack_from("<IHHI", hello)[:3] != (MAGIC, VERSION, HELLO):
            return
        n = struct.unpack_from("<H", hello, 12)[0]
        token = hello[14:14 + n].decode()
        m = struct.unpack_from("<H", hello, 14 + n)[0]
        self.hellos.append((token, hello[16 + n:16 + n + m].decode()))
        if token != self.token:
            send_ws(conn, message(BYE, protocol_string("wrong token")))
            return
        send_ws(conn, message(STATS, stats([("accepted", 1.0)])))
        for m in self.messages:
            send_ws(conn, m)
        # Hold the connection until the page closes it (it must, when it refuses).
        while True:
            opcode, _ = read_ws(conn)
            if opcode in (None, 8):
                self.closed_by_page += opcode == 8
                return


def read_exactly(conn, n):
    data = b""
    while len(data) < n:
        chunk = conn.recv(n - len(data))
        if not chunk:
            raise OSError("closed")
        data += chunk
    return data


def read_ws(conn):
    """One client frame: (opcode, unmasked payload), (None, b'') when the socket ends."""
    try:
        b0, b1 = read_exactly(conn, 2)
        length = b1 & 0x7F
        if length == 126:
            length = struct.unpack(">H", read_exactly(conn, 2))[0]
        elif length == 127:
            length = struct.unpack(">Q", read_exactly(conn, 8))[0]
        mask = read_exactly(conn, 4) if b1 & 0x80 else bytes(4)
        data = read_exactly(conn, length)
        return b0 & 0x0F, bytes(c ^ mask[i % 4] for i, c in enumerate(data))
    except (OSError, socket.timeout):
        return None, b""


def send_ws(conn, payload):
    n = len(payload)
    header = bytes([0x82, n]) if n < 126 else bytes([0x82, 126]) + struct.pack(">H", n) if n < 65536 \
        else bytes([0x82, 127]) + struct.pack(">Q", n)
    conn.sendall(header + payload)


PAGE = """const r = window.raysuite, v = document.getElementById('view'), box = document.querySelector('video');
return r ? {closedReason: r.closedReason, lastError: r.lastError, connected: r.connected,
            viewWidth: r.viewWidth, viewHeight: r.viewHeight, styleWidth: v.style.width, styleHeight: v.style.height,
            videoBox: box ? [box.style.width, box.style.height] : null,
            heap: performance.memory ? performance.memory.usedJSHeapSize : null,
            status: document.getElementById('status').textContent}
         : null;"""


def run_case(wd, web_root, name, messages, refusal):
    token = secrets.token_hex(16)
    server = FakeServer(web_root, token, messages)
    try:
        wd.navigate(f"http://127.0.0.1:{server.port}/?token={token}")
        if refusal is None:
            state = wait_for(f"{name}: the page sized by the Config",
                             lambda: (lambda s: s if s and s["viewWidth"] == 320 else None)(wd.execute(PAGE)), 15)
        else:
            state = wait_for(f"{name}: the page's refusal",
                             lambda: (lambda s: s if s and "refused the server" in s["closedReason"] else None)(
                                 wd.execute(PAGE)), 20)
        time.sleep(1.5)  # a page that retried would have reconnected by now (its first retry: 0.5 s)
        state = wd.execute(PAGE)
        log(f"  {name}: {server.streams} connection(s), Hello {server.hellos}, page: {state}")
        if server.hellos[:1] != [(token, "browser webcodecs")]:
            raise Failure(f"{name}: the page's Hello did not carry the URL's token: {server.hellos}")
        if refusal is None:
            if "refused" in state["closedReason"] or state["lastError"]:
                raise Failure(f"{name}: the page refused an honest server: {state}")
            if (state["styleWidth"], state["styleHeight"]) != ("320px", "180px"):
                raise Failure(f"{name}: the view was not sized by the honest Config: {state}")
            return state
        if refusal not in state["closedReason"] or "refused the server" not in state["status"]:
            raise Failure(f"{name}: the refusal should name {refusal!r}: {state}")
        if state["viewWidth"] or state["viewHeight"] or state["styleWidth"] or state["styleHeight"]:
            raise Failure(f"{name}: the page sized its view by the lie: {state}")
        if state["videoBox"] not in (None, ["", ""]):
            raise Failure(f"{name}: the page sized its video box by the lie: {state}")
        if server.streams != 1:
            raise Failure(f"{name}: the page came back {server.streams - 1} times to a server it refused")
        allowed = HEAP_LIMIT + max(len(m) for m in messages)
        if state["heap"] is not None and state["heap"] > allowed:
            raise Failure(f"{name}: the page's JS heap holds {state['heap'] / 2**20:.0f} MiB after refusing "
                          f"(allowed: {allowed / 2**20:.0f} MiB)")
        return state
    finally:
        server.stop()


def main(argv):
    source = os.environ.get("RAYSUITE_SOURCE_DIR") or os.path.dirname(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    web_root = argv[1] if len(argv) > 1 else os.path.join(source, "Representations", "VideoDelivery", "Web")
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.access(path, os.X_OK):
            print(f"FAIL: {path} is not an executable", file=sys.stderr)
            return 1
    signal.signal(signal.SIGTERM, lambda number, frame: sys.exit(f"FAIL: stopped by signal {number}"))
    work = os.environ.get("RAYSUITE_WORK_DIR")
    if work:
        os.makedirs(work, exist_ok=True)
    work = tempfile.mkdtemp(prefix="browser-lying-", dir=work)
    wd = None
    failed = True
    try:
        wd = WebDriver(work)
        log("Chromium " + wd.start(os.path.join(work, "chromium-profile"), (800, 600)))
        for name, (messages, refusal) in CASES.items():
            run_case(wd, web_root, name, messages, refusal)
        failed = False
    except Failure as e:
        log(f"FAIL: {e}")
    except Exception:
        traceback.print_exc()
    finally:
        if failed and wd and wd.session:
            try:
                log("page log:\n  " + "\n  ".join(wd.execute("return window.raysuite ? window.raysuite.log : []")))
                log("browser console:\n  " + "\n  ".join(wd.browser_log()))
            except Failure:
                pass
        if wd:
            wd.quit()
        if not failed:
            shutil.rmtree(work, ignore_errors=True)
    if failed:
        return 1
    log(f"PASS: the page refused {len(CASES) - 1} lying servers and accepted the honest one")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
