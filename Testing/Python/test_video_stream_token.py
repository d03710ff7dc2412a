"""The stream's token (issue 27): stream_view draws one by default (128 bits
as hex, a new one each time), puts it in the URL and in the connection file
(owner-only), and its servers refuse a client without it or with a wrong one
while one that read the connection file streams. The only way out is the
explicit require_token=False, and only on loopback; a server off loopback
without a token never listens.

Run: xvfb-run -a pvbatch test_video_stream_token.py CLIENT_BINARY
"""
import json
import os
import re
import stat
import subprocess
import sys

import paraview.simple as pvs

import raysuite_testing as rt


def run_client(stream, client_binary, arguments):
    """Runs the headless native client while `stream` serves; its exit status and output."""
    command = [client_binary, "--headless", "--frames", "3", "--seconds", "20", *arguments]
    client = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stream.serve(until=lambda: client.poll() is not None, seconds=60)
    if client.poll() is None:
        client.kill()
    output = client.communicate()[0]
    print("client %s: status %s\n  %s" % (" ".join(arguments), client.returncode, output.strip()[-600:]))
    return client.returncode, output


def main():
    client_binary = sys.argv[1]
    pvs.LoadPlugin(rt.plugin_path("RaySuiteVideoDelivery"), remote=False, ns=globals())
    import raysuite_video
    view = pvs.CreateView("RenderView")
    view.ViewSize = [64, 48]
    pvs.Show(pvs.Sphere(), view)
    pvs.Render(view)
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    connection = os.path.join(rt.WORK_DIR, "connection.json")
    if os.path.exists(connection):
        os.remove(connection)

    # 1. By default a token is drawn, in the URL and the owner-only connection file.
    stream = raysuite_video.stream_view(view, connection_file=connection)
    token = stream.token
    print("drawn token:", token, "url:", stream.url)
    rt.check(re.fullmatch("[0-9a-f]{32}", token) is not None, "no 128-bit hex token by default: %r" % token)
    rt.check(stream.url == "http://127.0.0.1:%d/?token=%s" % (stream.port, token), "url: %s" % stream.url)
    info = raysuite_video.read_connection_file(connection)
    rt.check(info["token"] == token and info["url"] == stream.url and
             info["servers"] == ["127.0.0.1:%d" % stream.port], "connection file: %s" % info)
    mode = stat.S_IMODE(os.stat(connection).st_mode)
    rt.check(mode == 0o600, "the connection file holds the token but is mode %o" % mode)

    # 2. ... and the server refuses clients without it or with a wrong one;
    # the one that read the connection file streams.
    address = "127.0.0.1:%d" % stream.port
    for arguments in (["--connect", address], ["--connect", address, "--token", "0" * 32]):
        status, output = run_client(stream, client_binary, arguments)
        rt.check(status != 0 and "wrong token" in output, "a client with %s was not refused" % arguments)
    status, output = run_client(stream, client_binary, ["--connection-file", connection])
    rt.check(status == 0, "the client with the connection file was refused")
    rt.check(stream.counters()["frames_encoded"] > 0, "nothing was encoded for the accepted client")
    stream.close()

    # 3. A new stream draws a new token.
    again = raysuite_video.stream_view(view)
    rt.check(re.fullmatch("[0-9a-f]{32}", again.token) and again.token != token, "the token was not redrawn")
    again.close()

    # 4. The explicit opt-out, on loopback: no token, and a client without one streams.
    open_stream = raysuite_video.stream_view(view, require_token=False)
    rt.check(open_stream.token == "" and "token" not in open_stream.url, "opted out: %r" % open_stream.url)
    status, output = run_client(open_stream, client_binary, ["--connect", "127.0.0.1:%d" % open_stream.port])
    rt.check(status == 0, "without a token required, a client without one was refused")
    open_stream.close()

    # 5. Off loopback there is no opting out: stream_view refuses it ...
    try:
        raysuite_video.stream_view(view, address="0.0.0.0", require_token=False)
    except ValueError as error:
        print("refused:", error)
        rt.check("loopback only" in str(error) and "0.0.0.0" in str(error), "the error says why: %s" % error)
    else:
        raise AssertionError("require_token=False on 0.0.0.0 was accepted")
    # ... and so does the proxy, set directly: the server never listens.
    try:
        raysuite_video.ViewStream(view, Address="0.0.0.0", RequireToken=0)
    except RuntimeError as error:
        print("refused:", error)
        rt.check("needs a token" in str(error) and "0.0.0.0" in str(error), "the error says why: %s" % error)
    else:
        raise AssertionError("RequireToken=0 on 0.0.0.0 returned a stream")
    # 6. 0.0.0.0 by default: a drawn token, and it listens.
    wide = raysuite_video.stream_view(view, address="0.0.0.0")
    rt.check(wide.port > 0 and len(wide.token) == 32, "0.0.0.0 with the default token: port %d" % wide.port)
    wide.close()
    given = raysuite_video.stream_view(view, token="s3cret")
    rt.check(given.token == "s3cret" and given.url.endswith("?token=s3cret"), "a given token: %s" % given.url)
    given.close()
    rt.finish_views()


rt.run_test(main)
