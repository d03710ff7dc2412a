"""Starts `mpiexec -n 2 pvserver` on a free localhost port and runs the pvpython client.

Run: /usr/bin/python3 test_client_server.py INPUT OUTPUT_DIR BASELINE.png
"""
import os
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def main():
    source, out_dir, baseline = sys.argv[1:4]
    port = free_port()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    server = subprocess.Popen(
        ["xvfb-run", "-a", "mpiexec", "--oversubscribe", "-n", "2", "pvserver",
         "--server-port=%d" % port],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, start_new_session=True)
    log = []
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            line = server.stdout.readline()
            if not line:
                raise RuntimeError("pvserver exited before accepting connections:\n" + "".join(log))
            log.append(line)
            if "Accepting connection" in line:
                break
        else:
            raise RuntimeError("pvserver did not start in 120 s:\n" + "".join(log))
        print("pvserver (2 ranks) listening on port %d" % port)
        client = subprocess.run(
            ["xvfb-run", "-a", "pvpython", os.path.join(HERE, "client_server_neighborhoods.py"),
             str(port), source, out_dir, baseline],
            capture_output=True, text=True, timeout=300, env=env)
        print(client.stdout[-4000:])
        if client.returncode != 0 or "PASSED" not in client.stdout:
            print(client.stderr[-4000:])
            return 1
        return 0
    finally:
        try:
            server.wait(timeout=20)  # pvserver ends when its client disconnects
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGTERM)
            server.wait(timeout=20)


if __name__ == "__main__":
    sys.exit(main())
