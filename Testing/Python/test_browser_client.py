#!/usr/bin/python3
"""The browser page of VideoDelivery (Representations/VideoDelivery/Web) in
headless Chromium, against the synthetic stream of raysuite_video_test_server.

For WebCodecs and then for the MSE fallback (?mode=mse) it checks that the page
connects and shows frames, that its picture matches the server's source frame
(SSIM on luma >= 0.98), and that a mouse drag on the view turns the server's
globe by the expected angle (and the picture follows).

Chromium is driven through chromedriver's W3C WebDriver HTTP API with urllib
(no selenium), so only the standard library and numpy are needed.

    /usr/bin/python3 test_browser_client.py SERVER_BINARY [WEB_ROOT]

WEB_ROOT defaults to $RAYSUITE_SOURCE_DIR (or this checkout)
/Representations/VideoDelivery/Web. Exit status 0 on success.
"""
import base64
import json
import os
import queue
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Tools"))
import compare_images  # noqa: E402  (SSIM as every RaySuite test measures it)
from video_ssim_controls import check_with_controls  # noqa: E402
from headless_chromium import CHROMEDRIVER, CHROMIUM, Failure, WebDriver, die_with_parent, kill_group, wait_for  # noqa: E402

VIEW_WIDTH, VIEW_HEIGHT = 640, 360
# Measured SSIM 0.994 (1 - SSIM three times below the bound); the background
# and the mirrored picture score 0.81.
SSIM_MIN = 0.98
EARLIER_FRAMES = 10  # a negative control: the server's frame this many before the best match
DRAG_PIXELS = 200
RESIZED = (481, 271)  # odd: the stream pads to even, the page crops
FRAMES_WANTED = 30  # one second of stream at the server's 30 Hz


def log(text):
    print(text, flush=True)


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    # "P6\n<w> <h>\n255\n" as the server writes it.
    magic, width, height, maximum, pixels = data.split(maxsplit=4)
    if magic != b"P6" or maximum != b"255":
        raise Failure(f"{path}: not a binary 8-bit PPM")
    return np.frombuffer(pixels, np.uint8).reshape(int(height), int(width), 3)


def luma(rgb):
    return rgb.astype(np.float64) @ np.array([0.299, 0.587, 0.114])


def frame_code(rgb):
    """The 16-bit frame number the server paints bottom left (12 px cells)."""
    top = rgb.shape[0] - 12 - 8
    code = 0
    for bit in range(16):
        cell = luma(rgb[top + 3:top + 9, 8 + 12 * bit + 3:8 + 12 * bit + 9])
        code |= (cell.mean() > 128) << bit
    return code


# ---- the stream server -------------------------------------------------------

class StreamServer:
    def __init__(self, binary, web_root, work, extra_args=()):
        self.stderr_path = os.path.join(work, "server.stderr")
        self.stderr = open(self.stderr_path, "w")
        self.work = work
        self.proc = subprocess.Popen(
            [binary, "--web-root", web_root, "--seconds", "150",
             "--width", str(VIEW_WIDTH), "--height", str(VIEW_HEIGHT), "--fps", "30", *extra_args],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.stderr, text=True, bufsize=1,
            start_new_session=True, preexec_fn=die_with_parent)
        self.messages = queue.Queue()
        self.last_status = None
        threading.Thread(target=self._read, daemon=True).start()
        first = self.expect("the server's port", lambda m: sorted(m) == ["port", "token", "url"], 10)
        # A token by default, drawn by the server: the page gets it in the URL.
        self.port, self.token, self.url = first["port"], first["token"], first["url"]
        if len(self.token) != 32 or "?token=" + self.token not in self.url:
            raise Failure(f"the server drew no token by default: {first}")

    def _read(self):
        for line in self.proc.stdout:
            try:
                message = json.loads(line)
            except ValueError:
                message = {"unparsed": line.rstrip()}
            if "frame" in message and "angle" in message:
                self.last_status = message
            self.messages.put(message)
        self.messages.put(None)

    def expect(self, what, predicate, timeout):
        end = time.monotonic() + timeout
        while True:
            try:
                message = self.messages.get(timeout=max(0.0, end - time.monotonic()))
            except queue.Empty:
                raise Failure(f"timed out waiting for {what} from the server")
            if message is None:
                raise Failure(f"the server exited (status {self.proc.wait()}) before {what}")
            if predicate(message):
                return message

    def command(self, text):
        while not self.messages.empty():  # answers come after what is queued
            self.messages.get_nowait()
        self.proc.stdin.write(text + "\n")
        self.proc.stdin.flush()

    def status(self):
        self.command("status")
        return self.expect("a status line", lambda m: "angle" in m, 5)

    def frame(self, number):
        """Frame `number`'s source picture (RGB), or None if no longer kept."""
        path = os.path.join(self.work, f"server-{number}.ppm")
        self.command(f"dump {number} {path}")
        m = self.expect(f"frame {number}", lambda m: m.get("dumped") == number or m.get("frame") == number
                        and "dump_error" in m, 5)
        if "dump_error" in m:
            return None
        rgb = read_ppm(path)
        os.unlink(path)
        return rgb

    def stop(self):
        if self.proc.poll() is None:
            try:
                self.proc.stdin.write("quit\n")
                self.proc.stdin.flush()
                self.proc.wait(5)
            except (OSError, subprocess.TimeoutExpired):
                pass
        kill_group(self.proc)
        self.stderr.close()

    def stderr_tail(self, lines=40):
        with open(self.stderr_path, errors="replace") as f:
            return "".join(f.readlines()[-lines:])


# ---- the checks --------------------------------------------------------------

PAGE_STATE = """const r = window.raysuite;
return r ? {framesShown: r.framesShown, lastFrameNumber: r.lastFrameNumber, mode: r.mode, decoder: r.decoder,
            encoder: r.encoder, viewWidth: r.viewWidth, viewHeight: r.viewHeight, latencyMs: r.latencyMs, connected: r.connected, closedReason: r.closedReason,
            details: r.details()}
         : null;"""

SNAPSHOT = """const done = arguments[arguments.length - 1];
window.raysuite.snapshot().then(done, (e) => done({error: String(e)}));"""


def page_state(wd):
    return wd.execute(PAGE_STATE)


def snapshot(wd):
    s = wd.execute_async(SNAPSHOT)
    if "error" in s:
        raise Failure("snapshot failed in the page: " + s["error"])
    rgba = np.frombuffer(base64.b64decode(s["rgbaBase64"]), np.uint8)
    return s["frameNumber"], rgba.reshape(s["height"], s["width"], 4)[..., :3]


def check_picture(wd, server, mode, label, work, size=(VIEW_WIDTH, VIEW_HEIGHT), since=0):
    """SSIM of the page's picture against the server's frame of the same number
    (MSE: the best of the frames around it, the video element may lag), which
    must be frame `since` or later."""
    number, picture = snapshot(wd)
    if picture.shape != (size[1], size[0], 3):
        raise Failure(f"{label}: the page's picture is {picture.shape[1]}x{picture.shape[0]}, "
                      f"expected {size[0]}x{size[1]}")
    code = frame_code(picture)
    if mode == "webcodecs":
        candidates = [number]
    elif number > 0:
        candidates = range(number - 3, number + 4)
    else:
        latest = server.status()["frame"]
        candidates = range(latest - 20, latest + 1)
    best = (-1.0, None, None)
    for n in candidates:
        reference = server.frame(n) if n > 0 else None
        if reference is not None and reference.shape == picture.shape:
            score = compare_images.ssim(picture, reference)
            if score > best[0]:
                best = (score, n, reference)
    score, matched, reference = best
    if matched is None:
        raise Failure(f"{label}: the server no longer keeps frames {list(candidates)} (page says {number})")
    log(f"  {label}: page frame {number} (its painted code {code}), best server match {matched}: "
        f"SSIM {score:.4f}")
    earlier = server.frame(matched - EARLIER_FRAMES) if matched > EARLIER_FRAMES else None
    if earlier is not None and earlier.shape != picture.shape:
        earlier = None  # from before a resize
    try:
        # The globe turns little in 10 frames (SSIM 0.992 between them): the
        # picture must be nearer to its own frame than to that one.
        check_with_controls(picture, reference, SSIM_MIN, previous_step=earlier, label=f"{mode}-{label}",
                            out_dir=work, previous_below_threshold=False)
    except AssertionError as e:
        raise Failure(f"{label} against server frame {matched}: {e}")
    if mode == "webcodecs" and code != number & 0xFFFF:
        raise Failure(f"{label}: the canvas shows frame code {code}, but the page reports frame {number}")
    if matched < since:
        raise Failure(f"{label}: the page still shows frame {matched}, from before frame {since}")


def frames_shown(wd, count):
    """The page's state once it has shown `count` frames, else None."""
    state = page_state(wd)
    return state if state and state["framesShown"] >= count else None


def check_drag(wd, server):
    """Drags across the view; returns the server's frame number once it has turned."""
    before = server.status()["angle"]
    wd.drag(wd.element("#view"), DRAG_PIXELS)
    expected = DRAG_PIXELS / VIEW_WIDTH * 360.0
    end = time.monotonic() + 5
    while True:  # the events reach the server's next frames
        status = server.status()
        turned = status["angle"] - before
        if abs(turned - expected) <= 2.0 or time.monotonic() > end:
            break
        time.sleep(0.1)
    log(f"  drag of {DRAG_PIXELS} px: angle {before:.2f} -> {status['angle']:.2f} (turned {turned:.2f}, "
        f"expected {expected:.2f}; {status['inputs']} input events so far)")
    if abs(turned - expected) > 2.0:
        raise Failure(f"the drag turned the globe by {turned:.2f} degrees, expected {expected:.2f}")
    return status["frame"]


def check_mode(wd, server, mode, work):
    started = time.monotonic()
    url = server.url + ("&mode=mse" if mode == "mse" else "")
    log(f"{mode}: {url}")
    wd.navigate(url)

    # a. connected and showing frames, in the mode asked for
    state = wait_for(f"{FRAMES_WANTED} frames shown ({mode})", lambda: frames_shown(wd, FRAMES_WANTED), 20)
    if state["mode"] != mode:
        raise Failure(f"the page runs in mode {state['mode']!r}, expected {mode!r} (decoder {state['decoder']!r})")
    first = state["framesShown"]
    time.sleep(1.0)
    state = page_state(wd)
    if state["framesShown"] < first + 5:  # 30 at full speed; a loaded machine may be slower
        raise Failure(f"frames stopped: {first} then {state['framesShown']} one second later ({state})")
    clients = server.status()["clients"]
    if clients < 1:
        raise Failure(f"the server counts {clients} clients while the page streams")
    log(f"  connected: {state['framesShown']} frames shown (frame #{state['lastFrameNumber']}), "
        f"decoder {state['decoder']!r}, encoder {state['encoder']!r}, latency {state['latencyMs']:.1f} ms, "
        f"{state['framesShown'] - first} frames in the last second")

    # b. the picture is the server's
    check_picture(wd, server, mode, "picture", work)

    # c. a drag turns the globe (dx / view width * 360 degrees), and the page shows it
    turned_at = check_drag(wd, server)
    target = page_state(wd)["framesShown"] + 5
    wait_for("the turned picture", lambda: frames_shown(wd, target), 5)
    check_picture(wd, server, mode, "picture after the drag", work, since=turned_at)

    # d. a resized view (a new Config and encoder): the page follows, odd sizes cropped
    size = RESIZED
    server.command("size %d %d" % size)

    def resized():
        state = page_state(wd)
        return (state["viewWidth"], state["viewHeight"]) == size

    wait_for(f"a Config for {size[0]}x{size[1]} at the page", resized, 10)
    target = page_state(wd)["framesShown"] + 5
    wait_for(f"frames at {size[0]}x{size[1]}", lambda: frames_shown(wd, target), 5)
    check_picture(wd, server, mode, f"picture at {size[0]}x{size[1]}", work, size)
    server.command("size %d %d" % (VIEW_WIDTH, VIEW_HEIGHT))
    log(f"  {mode} passed in {time.monotonic() - started:.1f} s")


def diagnostics(wd, server):
    if wd and wd.session:
        try:
            log("page state: " + json.dumps(page_state(wd)))
            log("page log (window.raysuite.log):\n  " +
                "\n  ".join(wd.execute("return window.raysuite ? window.raysuite.log : []")))
        except Failure as e:
            log(f"(page state unavailable: {e})")
        try:
            log("browser console:\n  " + "\n  ".join(wd.browser_log()))
        except Failure as e:
            log(f"(browser console unavailable: {e})")
    if server:
        log(f"server's last status: {server.last_status}")
        log("server stderr (tail):\n" + server.stderr_tail())
    if wd:
        try:
            with open(wd.log_path, errors="replace") as f:
                tail = f.readlines()[-15:]
            log("chromedriver log (tail):\n" + "".join(tail))
        except OSError:
            pass


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    binary = argv[1]
    source = os.environ.get("RAYSUITE_SOURCE_DIR") or os.path.dirname(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    web_root = argv[2] if len(argv) > 2 else os.path.join(source, "Representations", "VideoDelivery", "Web")
    for path in (binary, CHROMIUM, CHROMEDRIVER):
        if not os.access(path, os.X_OK):
            print(f"FAIL: {path} is not an executable", file=sys.stderr)
            return 1
    if not os.path.isfile(os.path.join(web_root, "index.html")):
        print(f"FAIL: no index.html in the web root {web_root}", file=sys.stderr)
        return 1

    # SIGTERM (ctest, a user) unwinds through the clean-up below.
    signal.signal(signal.SIGTERM, lambda number, frame: sys.exit(f"FAIL: stopped by signal {number}"))
    started = time.monotonic()
    work = os.environ.get("RAYSUITE_WORK_DIR")
    if work:
        os.makedirs(work, exist_ok=True)
    work = tempfile.mkdtemp(prefix="browser-client-", dir=work)
    server = wd = None
    failed = True
    try:
        server = StreamServer(binary, web_root, work)
        log(f"server on port {server.port}")
        wd = WebDriver(work)
        version = wd.start(os.path.join(work, "chromium-profile"), (VIEW_WIDTH + 100, VIEW_HEIGHT + 200))
        log(f"Chromium {version} via chromedriver on port {wd.port}")
        for mode in ("webcodecs", "mse"):
            check_mode(wd, server, mode, work)
        failed = False
    except Failure as e:
        log(f"FAIL: {e}")
        diagnostics(wd, server)
    except Exception:
        traceback.print_exc()
        diagnostics(wd, server)
    finally:
        if wd:
            wd.quit()
        if server:
            server.stop()
        if failed:
            log(f"(files kept in {work})")
        else:
            shutil.rmtree(work, ignore_errors=True)
    if failed:
        return 1
    log(f"PASS: browser client, WebCodecs and MSE, in {time.monotonic() - started:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
