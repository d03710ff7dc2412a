"""Starts `mpiexec -n 2 pvserver` on a free localhost port and runs the pvpython client.
RAYSUITE_SERVER_RANKS=N starts N ranks instead.

Run: /usr/bin/python3 test_client_server.py INPUT OUTPUT_DIR BASELINE.png [CLIENT.py]
CLIENT.py (default client_server_neighborhoods.py) gets PORT INPUT OUTPUT_DIR BASELINE.png.
A CLIENT.py named gui_*.py runs in the ParaView GUI instead (--server-url).
"""
import json
import os
import signal
import socket
import subprocess
import sys
import time

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


# Xvfb start-up races on these machines (Documentation/Development.md):
# a session whose server or client could not reach its X server runs again.
X_FLAKE = "bad X server connection"
# -noreset: see Testing/Tools/xvfb-run-retry (an X server that resets when
# its last client leaves refuses the connections that come meanwhile).
XVFB = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24 -noreset"]
RANKS = os.environ.get("RAYSUITE_SERVER_RANKS", "2")


def session(source, out_dir, baseline, log, client_script):
    """One server + client session; returns (exit code, what the client
    printed); the server's output goes to log."""
    port = free_port()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    server = subprocess.Popen(
        XVFB + ["mpiexec", "--oversubscribe", "-n", RANKS, "pvserver",
         "--server-port=%d" % port],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, start_new_session=True)
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            line = server.stdout.readline()
            if not line:
                return 1, "pvserver exited before accepting connections:\n" + "".join(log)
            log.append(line)
            if "Accepting connection" in line:
                break
        else:
            return 1, "pvserver did not start in 120 s:\n" + "".join(log)
        print("pvserver (%s ranks) listening on port %d" % (RANKS, port))
        if client_script.startswith("gui_"):
            return gui_session(port, out_dir, client_script)
        client = subprocess.run(
            XVFB + ["pvpython", os.path.join(HERE, client_script),
             str(port), source, out_dir, baseline],
            capture_output=True, text=True, timeout=300, env=env)
        text = client.stdout[-4000:] + client.stderr[-4000:]
        return (0 if client.returncode == 0 and "PASSED" in client.stdout else 1), text
    finally:
        try:
            server.wait(timeout=20)  # pvserver ends when its client disconnects
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGTERM)
            server.wait(timeout=20)
        log.extend(server.stdout.readlines() if server.stdout else [])


def gui_session(port, out_dir, client_script):
    """The ParaView GUI as the client (--server-url): the script writes
    OUT_DIR/<script>.json with "ok" (and "error")."""
    os.makedirs(out_dir, exist_ok=True)
    report = os.path.join(out_dir, client_script.replace(".py", ".json"))
    if os.path.exists(report):
        os.remove(report)
    env = dict(rt.gui_environment(out_dir), OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    client = subprocess.run(
        XVFB + ["paraview", "--server-url=cs://localhost:%d" % port, "--script=" + os.path.join(HERE, client_script),
                "--exit"], capture_output=True, text=True, timeout=300, env=env)
    text = client.stdout[-3000:] + client.stderr[-3000:]
    if not os.path.exists(report):
        return 1, "the GUI did not write %s (exit %d):\n%s" % (report, client.returncode, text)
    result = json.load(open(report))
    print("GUI report:", json.dumps(result))
    return (0 if result.get("ok") else 1), text + "\n" + str(result.get("error", ""))


def main():
    source, out_dir, baseline = sys.argv[1:4]
    client_script = sys.argv[4] if len(sys.argv) > 4 else "client_server_neighborhoods.py"
    for attempt in range(3):
        server_log = []
        code, text = session(source, out_dir, baseline, server_log, client_script)
        print(text)
        text += "".join(server_log)
        if code != 0:
            print("server output:\n" + "".join(server_log)[-3000:])
        if code == 0 or X_FLAKE not in text or attempt == 2:
            return code
        print("[test_client_server] an X server could not be reached; starting the session again")
    return 1


if __name__ == "__main__":
    sys.exit(main())
