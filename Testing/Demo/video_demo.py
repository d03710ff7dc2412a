"""The video part of ./raysuite.sh demo: the dam-break Fluid Surface rendered
in pvbatch and streamed as H.264 to the native client (headless, with a drag
that turns the camera) and to the browser page in headless Chromium; the raw
.h264 that the native client wrote is checked with ffprobe.

Usage: /usr/bin/python3 video_demo.py FRAME OUTPUT_DIR CLIENT_BINARY
Writes OUTPUT_DIR/video/: native_last_frame.png, browser_canvas.png,
dam_break.h264, native_stats.json, summary.json.
"""
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "Testing", "Tools"))
import compare_images  # noqa: E402
from headless_chromium import WebDriver, kill_group  # noqa: E402


def canvas(wd):
    """The page's picture now: (frame number, RGB array)."""
    import base64
    import numpy as np
    shot = wd.execute_async("const done = arguments[arguments.length - 1];"
                            "window.raysuite.snapshot().then(done, (e) => done({error: String(e)}));")
    if "error" in shot:
        raise RuntimeError("the page could not snapshot its canvas: " + shot["error"])
    rgba = np.frombuffer(base64.b64decode(shot["rgbaBase64"]), np.uint8).reshape(shot["height"], shot["width"], 4)
    return shot["frameNumber"], np.ascontiguousarray(rgba[..., :3])


def main():
    frame, out, client = sys.argv[1:4]
    out = os.path.join(out, "video")
    os.makedirs(out, exist_ok=True)
    connection, stop = os.path.join(out, "connection.json"), os.path.join(out, "stop")
    for path in (connection, stop):
        if os.path.exists(path):
            os.remove(path)
    server = subprocess.Popen([os.path.join(SOURCE, "Testing", "Tools", "xvfb-run-retry"), "pvbatch",
                               os.path.join(HERE, "video_demo_server.py"), frame, connection, stop],
                              stdout=open(os.path.join(out, "server.log"), "w"), stderr=subprocess.STDOUT,
                              start_new_session=True)
    summary = {}
    try:
        end = time.time() + 120
        while not os.path.exists(connection) and time.time() < end and server.poll() is None:
            time.sleep(0.2)
        info = json.load(open(connection))  # the server, its token and the page's URL
        print("streaming the dam break at", info["url"])
        native = subprocess.run([client, "--connection-file", connection, "--headless", "--frames", "90", "--seconds", "60",
                                 "--drag", "0.08,0", "--drag-after", "10", "--output", out,
                                 "--bitstream", os.path.join(out, "dam_break.h264"),
                                 "--stats", os.path.join(out, "native_stats.json")],
                                capture_output=True, text=True, timeout=120)
        print(native.stdout.strip())
        if native.returncode != 0:
            raise RuntimeError("native client failed: " + native.stderr[-2000:])
        os.replace(os.path.join(out, "last_frame.png"), os.path.join(out, "native_last_frame.png"))
        summary["native"] = json.load(open(os.path.join(out, "native_stats.json")))
        wd = WebDriver(out)
        try:
            wd.start(os.path.join(out, "chromium-profile"), (1100, 760))
            wd.navigate(info["url"])
            page = "const r = window.raysuite; return r ? {frames: r.framesShown, mode: r.mode, frame: r.lastFrameNumber} : null;"

            def wait(condition, seconds=30):
                end = time.time() + seconds
                state = {}
                while time.time() < end:
                    state = wd.execute(page) or {}
                    if condition(state):
                        break
                    time.sleep(0.2)
                return state

            wait(lambda s: s.get("frames", 0) >= 1)
            time.sleep(2)  # the first frames (the decoder may ask for a key frame) settle
            before_frame, before = canvas(wd)
            first = wd.execute(page)
            # A drag in the page turns the server's camera; the new frame follows
            # (a Fluid Surface frame takes a fraction of a second: the drag's
            # moves fold into one or two new frames).
            wd.drag(wd.element("#view"), 100)
            end = time.time() + 60
            while True:
                frame_number, after = canvas(wd)
                score = compare_images.ssim(before, after)
                if score < 0.98 or time.time() > end:
                    break
                time.sleep(0.5)
            state = wd.execute(page)
            summary["browser_frames_before_drag"] = first.get("frames", 0)
            summary["browser_drag_ssim"] = score
            compare_images.write_png(os.path.join(out, "browser_canvas.png"), after)
            summary["browser"] = dict(state, frame_number=frame_number)
            print("browser page (%s): %d frames shown; picture before and after a drag: SSIM %.3f" %
                  (state.get("mode"), state.get("frames", 0), summary["browser_drag_ssim"]))
        finally:
            wd.quit()
    finally:
        open(stop, "w").close()
        try:
            server.wait(timeout=60)
        except subprocess.TimeoutExpired:
            kill_group(server)
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                            "stream=codec_name,width,height,nb_read_frames", "-of", "json",
                            os.path.join(out, "dam_break.h264")], capture_output=True, text=True)
    summary["ffprobe"] = json.loads(probe.stdout)["streams"][0] if probe.returncode == 0 else probe.stderr
    print("ffprobe dam_break.h264:", summary["ffprobe"])
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    browser = summary.get("browser", {})
    moved = browser.get("frames", 0) > summary.get("browser_frames_before_drag", 0) and \
        summary.get("browser_drag_ssim", 1) < 0.98
    return 0 if probe.returncode == 0 and moved else 1


if __name__ == "__main__":
    sys.exit(main())
