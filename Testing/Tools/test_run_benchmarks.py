#!/usr/bin/env python3
"""Self-test of run_benchmarks.py: python3 test_run_benchmarks.py (exit 0 = ok)."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run_benchmarks as rb  # noqa: E402

PYTHON = sys.executable if os.path.isfile(sys.executable) else "/usr/bin/python3"
RUNNER = os.path.join(HERE, "run_benchmarks.py")

# Deterministic "benchmark": seconds = n/10 + rep/100, so over reps 0..4 the
# median is n/10 + 0.02, min n/10 and max n/10 + 0.04; rmse = 1/n.
METRICS_SCRIPT = (
    "import json, sys; n, rep = int(sys.argv[1]), int(sys.argv[2]); "
    "print('some chatter'); "
    "print('RAYSUITE_METRICS', json.dumps({'seconds': n / 10 + rep / 100, "
    "'rmse': 1 / n, 'label': 'not a number'}))"
)


class RunBenchmarksTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def write_spec(self, spec, name="spec.json"):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            json.dump(spec, f)
        return path

    def run_cli(self, *args):
        return subprocess.run([PYTHON, RUNNER] + list(args),
                              capture_output=True, text=True, timeout=60)

    def test_sweep_report_plot(self):
        spec = self.write_spec({
            "name": "selftest", "title": "Self-test sweep",
            "command": [PYTHON, "-c", METRICS_SCRIPT, "{n}", "{rep}"],
            "params": {"n": [1, 2, 4]}, "repetitions": 5, "warmup": 1,
            "plot": {"x": "rmse", "y": "seconds", "logx": True, "label": "n={n}"},
        })
        md, js, png = (os.path.join(self.dir, f) for f in ("o.md", "o.json", "o.png"))
        proc = self.run_cli(spec, "--markdown", md, "--json", js, "--plot", png)
        self.assertEqual(proc.returncode, 0, proc.stderr)

        with open(md) as f:
            report = f.read()
        self.assertEqual(report, proc.stdout)
        self.assertIn("# Benchmark: selftest", report)
        self.assertIn("CPUs", report)
        header = next(l for l in report.splitlines() if l.startswith("| n "))
        self.assertEqual([c.strip() for c in header.strip("|").split("|")],
                         ["n", "seconds", "rmse", "wall_seconds"])
        rows = {}
        for line in report.splitlines():
            cells = [c.strip() for c in line.strip("|").split("|")]
            if line.startswith("| ") and cells[0].isdigit():
                rows[int(cells[0])] = cells
        self.assertEqual(sorted(rows), [1, 2, 4])
        for n, cells in rows.items():
            self.assertEqual(cells[1], "%s (%s–%s)" % (rb._fmt(n / 10 + 0.02),
                                                       rb._fmt(n / 10), rb._fmt(n / 10 + 0.04)))
            self.assertEqual(cells[2].split()[0], rb._fmt(1 / n))

        with open(js) as f:
            raw = json.load(f)
        self.assertEqual(len(raw["results"]), 3)
        first = raw["results"][0]
        self.assertEqual(len(first["runs"]), 5)  # warmup not counted
        self.assertAlmostEqual(first["summary"]["seconds"]["median"], 0.12)
        self.assertEqual(first["runs"][0]["label"], "not a number")
        self.assertIn("nproc", raw["machine"])

        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(png), 1000)

    def test_quick_and_wall_time(self):
        # No metrics line: the runner's own wall time becomes "seconds".
        spec = self.write_spec({"name": "wall", "command": [PYTHON, "-c", "pass"],
                                "params": [{"k": "a"}, {"k": "b"}], "repetitions": 9})
        js = os.path.join(self.dir, "o.json")
        proc = self.run_cli(spec, "--quick", "--json", js)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(js) as f:
            raw = json.load(f)
        for r in raw["results"]:
            self.assertEqual(len(r["runs"]), 1)
            self.assertEqual(r["runs"][0]["seconds"], r["runs"][0]["wall_seconds"])
            self.assertGreater(r["runs"][0]["seconds"], 0)

    def test_failing_command(self):
        script = "import sys; sys.stderr.write('boom: renderer exploded\\n'); sys.exit(3)"
        spec = self.write_spec({"name": "bad", "command": [PYTHON, "-c", script]})
        proc = self.run_cli(spec, "--runs", "2")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("exit status 3", proc.stderr)
        self.assertIn("boom: renderer exploded", proc.stderr)
        self.assertIn("sys.exit(3)", proc.stderr)  # the command is shown

    def test_retries(self):
        # Fails on its first call only, like a launcher losing a race.
        marker = os.path.join(self.dir, "marker")
        script = ("import os, sys; p = sys.argv[1]; seen = os.path.exists(p); "
                  "open(p, 'w').close(); sys.exit(0 if seen else 1)")
        spec = {"name": "flaky", "command": [PYTHON, "-c", script, marker]}
        proc = self.run_cli(self.write_spec(spec), "--quick")
        self.assertEqual(proc.returncode, 1)  # no retries by default
        os.remove(marker)
        js = os.path.join(self.dir, "o.json")
        proc = self.run_cli(self.write_spec(dict(spec, retries=1)), "--quick", "--json", js)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("retrying", proc.stderr)
        self.assertIn("1 failed run(s) were retried", proc.stdout)
        with open(js) as f:
            self.assertEqual(len(json.load(f)["results"][0]["retried_failures"]), 1)

    def test_timeout(self):
        spec = self.write_spec({"name": "slow", "timeout": 0.3,
                                "command": [PYTHON, "-c", "import time; time.sleep(30)"]})
        proc = self.run_cli(spec, "--quick")
        self.assertEqual(proc.returncode, 1)
        self.assertIn("timed out", proc.stderr)

    def test_spec_errors_and_python_spec(self):
        bad = self.write_spec({"name": "typo", "command": ["echo", "{nn}"],
                               "params": {"n": [1]}})
        proc = self.run_cli(bad, "--quick")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("{nn}", proc.stderr)

        path = os.path.join(self.dir, "spec.py")
        with open(path, "w") as f:
            f.write(r'''SPEC = {"name": "py", "command": "echo {a} {b} '{\"x\": 1}'",
        "params": {"a": [1, 2], "b": ["x", "y"]}}
''')
        spec = rb.load_spec(path)
        self.assertEqual(len(spec["combinations"]), 4)
        self.assertEqual(spec["combinations"][1], {"a": 1, "b": "y"})
        argv, _ = rb.build_run(spec, spec["combinations"][3], 0)
        self.assertEqual(argv, ["echo", "2", "y", '{"x": 1}'])

    def test_plot_against_a_parameter(self):
        # x may be a spec parameter (ranks in a sweep over ranks), not only a
        # metric; a name that is neither is an error.
        spec = self.write_spec({
            "name": "byparam", "command": [PYTHON, "-c", METRICS_SCRIPT, "{n}", "{rep}"],
            "params": {"n": [1, 2]}, "repetitions": 1,
            "plot": {"x": "n", "y": "seconds", "line": True},
        })
        png = os.path.join(self.dir, "p.png")
        proc = self.run_cli(spec, "--plot", png)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertTrue(os.path.getsize(png) > 0)
        wrong = self.write_spec({
            "name": "byparam", "command": [PYTHON, "-c", METRICS_SCRIPT, "{n}", "{rep}"],
            "params": {"n": [1, 2]}, "repetitions": 1, "plot": {"x": "nothing", "y": "seconds"},
        }, "wrong.json")
        proc = self.run_cli(wrong, "--plot", png)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("missing", proc.stderr)

    def test_smoke_vars_and_plot_without_x(self):
        spec = self.write_spec({
            "name": "smokey", "command": [PYTHON, "-c", METRICS_SCRIPT, "{n}", "{rep}", "{extra}"],
            "params": {"n": [100, 200]}, "vars": {"extra": []}, "repetitions": 5, "warmup": 2,
            "smoke": {"params": {"n": [1]}, "vars": {"extra": ["a", "b"]}},
        })
        loaded = rb.apply_smoke(rb.load_spec(spec))
        self.assertEqual(loaded["combinations"], [{"n": 1}])
        self.assertEqual((loaded["repetitions"], loaded["warmup"]), (1, 0))
        argv, _ = rb.build_run(loaded, {"n": 1}, 0)
        self.assertEqual(argv[-3:], ["0", "a", "b"])  # a list var: 0 or more arguments
        argv, _ = rb.build_run(rb.load_spec(spec), {"n": 100}, 3)
        self.assertEqual(argv[-2:], ["100", "3"])
        md, png = os.path.join(self.dir, "s.md"), os.path.join(self.dir, "s.png")
        proc = self.run_cli(spec, "--smoke", "--markdown", md, "--plot", png)
        self.assertEqual(proc.returncode, 0, proc.stderr)  # no plot.x: no plot, no error
        self.assertFalse(os.path.exists(png))
        self.assertIn("no plot.x", proc.stderr)
        with open(md) as f:
            report = f.read()
        self.assertIn("SMOKE RUN", report)
        self.assertIn("| 1 |", report)
        self.assertIn("settings: extra=", report)

        nosmoke = self.write_spec({"name": "plain", "command": ["true"]}, "plain.json")
        proc = self.run_cli(nosmoke, "--smoke")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("smoke", proc.stderr)

    def test_dirty_revision_refused_or_marked(self):
        def git(*args):
            subprocess.run(["git", "-C", self.dir, "-c", "user.name=t", "-c", "user.email=t@t"] + list(args),
                           check=True, capture_output=True)
        git("init", "-q")
        spec = self.write_spec({"name": "rev", "command": [PYTHON, "-c", METRICS_SCRIPT, "1", "{rep}"],
                                "repetitions": 1})
        os.makedirs(os.path.join(self.dir, "results"))
        git("add", "spec.json")
        git("commit", "-q", "-m", "spec")
        js = os.path.join(self.dir, "results", "r.json")
        proc = self.run_cli(spec, "--json", js)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(js) as f:
            machine = json.load(f)["machine"]
        self.assertFalse(machine["dirty"])
        self.assertEqual(len(machine["commit"]), 40)
        # A committed result file rewritten is not a dirty revision ...
        git("add", "results/r.json")
        git("commit", "-q", "-m", "result")
        # As in a `bench` run, where an earlier spec rewrote its committed
        # results before this one starts: the label must stay clean.
        with open(js, "a") as f:
            f.write("\n")
        proc = self.run_cli(spec, "--json", js)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(js) as f:
            machine = json.load(f)["machine"]
        self.assertFalse(machine["dirty"])
        self.assertEqual(machine["revision"], machine["commit"][:7])
        # ... a changed spec is: refused, or written marked DIRTY.
        with open(spec, "a") as f:
            f.write("\n")
        md = os.path.join(self.dir, "results", "r.md")
        proc = self.run_cli(spec, "--json", js, "--markdown", md)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("dirty", proc.stderr)
        proc = self.run_cli(spec, "--json", js, "--markdown", md, "--allow-dirty")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        with open(md) as f:
            self.assertIn("DIRTY", f.read())
        with open(js) as f:
            machine = json.load(f)["machine"]
        self.assertTrue(machine["dirty"])
        self.assertEqual(machine["dirty_files"], ["spec.json"])
        self.assertEqual(machine["revision"], machine["commit"][:7] + "-dirty")

    def test_every_spec_has_a_smoke_block(self):
        specs = os.path.join(os.path.dirname(HERE), "Benchmarks")
        names = sorted(n for n in os.listdir(specs) if n.endswith(".json"))
        self.assertGreater(len(names), 10)
        for name in names:
            with self.subTest(spec=name):
                spec = rb.load_spec(os.path.join(specs, name))
                smoke = rb.apply_smoke(spec)
                for params in smoke["combinations"] + spec["combinations"]:
                    rb.build_run(smoke, params, 0)  # every placeholder known
                    rb.build_run(spec, params, 0)


if __name__ == "__main__":
    unittest.main()
