#!/usr/bin/env python3
"""Whole-pipeline benchmark runner: what accuracy costs in time.

    python3 run_benchmarks.py SPEC.json|SPEC.py [--runs N | --quick | --smoke]
        [--markdown out.md] [--json out.json] [--plot out.png] [--dry-run]
        [--allow-dirty]

The spec (JSON object, or a Python file defining a dict SPEC) holds:

    name        short name of the sweep (required)
    title       plot/report title (default: name)
    command     argument list (or one shell-like string) with {param}
                placeholders; also {rep} (0-based repetition, warmups are
                negative) and {spec_dir}
    params      list of dicts, or dict of lists for a cartesian sweep
    vars        {name: value} constants of the command, substituted like params
                but not swept (the report lists them once, not as columns);
                a list standing alone as one argument gives 0 or more arguments;
                a smoke block replaces them with tiny ones
    repetitions measured runs per combination (default 5)
    warmup      unmeasured runs per combination first (default 0)
    timeout     seconds per run (default 600)
    retries     times a failed run is retried (default 0; failures are logged)
    env         extra environment variables (placeholders allowed)
    cwd         working directory, relative to the spec file (default: ours)
    plot        {"x": metric, "y": metric (default "seconds"), "logx": bool,
                 "logy": bool, "line": bool (join the points in spec order),
                 "label": "template with {param}s", "xlabel": .., "ylabel": ..}
    smoke       keys that replace the spec's own under --smoke (typically
                "params": the tiniest case that still runs every step of the
                pipeline; "vars" and "env" are merged into the spec's own); --smoke is 1 run, no warmup, and fails
                (exit 2) on a spec without this block

--plot on a spec without plot.x writes no plot and says so (exit 0), so one
loop can pass --plot to every spec.  Results (--markdown, --json) are only
written from a clean revision: `git status` of the spec's repository shows
no change to tracked files outside the folders the results go to.  Else the
runner refuses (exit 2) unless --allow-dirty, which marks the report and the
JSON as DIRTY.  A --smoke result is marked as such.

Every run may print, anywhere in its stdout, a line
    RAYSUITE_METRICS {"seconds": 1.23, "rmse": 0.01}
Numeric metrics are aggregated (median, min, max, quartiles).  The runner
always records its own wall_seconds, and uses it as "seconds" when the run
does not report that.  Exit status: 0 ok, 1 a run failed, 2 bad spec/usage.
"""

import argparse
import datetime
import itertools
import json
import os
import platform
import re
import runpy
import shlex
import signal
import socket
import statistics
import subprocess
import sys
import time

METRICS_TAG = "RAYSUITE_METRICS"
PLACEHOLDER = re.compile(r"\{(\w+)\}")


class SpecError(Exception):
    pass


class RunError(Exception):
    pass


# --------------------------------------------------------------------------
# Spec
# --------------------------------------------------------------------------

def load_spec(path):
    if path.endswith(".py"):
        spec = runpy.run_path(path).get("SPEC")
    else:
        with open(path) as f:
            spec = json.load(f)
    if not isinstance(spec, dict):
        raise SpecError("%s: expected a JSON object or a Python dict SPEC" % path)
    for key in ("name", "command"):
        if key not in spec:
            raise SpecError("%s: missing %r" % (path, key))
    spec = dict(spec)
    if isinstance(spec["command"], str):
        spec["command"] = shlex.split(spec["command"])
    spec.setdefault("title", spec["name"])
    spec.setdefault("repetitions", 5)
    spec.setdefault("warmup", 0)
    spec.setdefault("timeout", 600)
    spec.setdefault("retries", 0)
    spec["spec_dir"] = os.path.dirname(os.path.abspath(path))
    if not isinstance(spec.get("vars", {}), dict):
        raise SpecError("vars must be an object")
    spec["combinations"] = expand_params(spec.get("params"))
    return spec


def expand_params(params):
    """List of dicts as given, dict of lists -> cartesian product (key order)."""
    if params is None:
        return [{}]
    if isinstance(params, dict):
        keys = list(params)
        values = [v if isinstance(v, list) else [v] for v in params.values()]
        return [dict(zip(keys, combo)) for combo in itertools.product(*values)]
    if isinstance(params, list) and all(isinstance(p, dict) for p in params):
        return [dict(p) for p in params]
    raise SpecError("params must be a list of objects or an object of lists")


def substitute(text, context):
    """Replace {name} by context[name].

    Only {identifier} is special, so JSON or Python literals in a command
    (python3 -c '...{"a": 1}...') need no escaping; an unknown identifier is an
    error because it is almost always a typo in the spec.
    """
    def repl(m):
        if m.group(1) not in context:
            raise SpecError("unknown placeholder %s in %r (known: %s)"
                            % (m.group(0), text, ", ".join(sorted(context))))
        return str(context[m.group(1)])
    return PLACEHOLDER.sub(repl, text)


def build_run(spec, params, rep):
    context = dict(spec.get("vars", {}))
    context.update(params, rep=rep, spec_dir=spec["spec_dir"])
    argv = []
    for a in spec["command"]:
        whole = PLACEHOLDER.fullmatch(a)
        if whole and isinstance(context.get(whole.group(1)), list):
            argv += [str(v) for v in context[whole.group(1)]]  # a list: 0 or more arguments
        else:
            argv.append(substitute(a, context))
    env = {k: substitute(str(v), context) for k, v in spec.get("env", {}).items()}
    return argv, env


# --------------------------------------------------------------------------
# Running
# --------------------------------------------------------------------------

def parse_metrics(stdout):
    metrics = {}
    for line in stdout.splitlines():
        pos = line.find(METRICS_TAG + " ")
        if pos < 0:
            continue
        payload = line[pos + len(METRICS_TAG):].strip()
        try:
            value = json.loads(payload)
        except ValueError as e:
            raise RunError("bad %s line %r: %s" % (METRICS_TAG, line, e))
        if not isinstance(value, dict):
            raise RunError("%s payload is not an object: %r" % (METRICS_TAG, line))
        metrics.update(value)  # several lines are merged, later ones win
    return metrics


def _tail(text, head=10, tail=30):
    """Last lines of stderr, plus the first ones when it is long: a crash
    often states its cause first and then prints a long backtrace."""
    lines = text.rstrip().splitlines()
    if len(lines) > head + tail:
        lines = lines[:head] + ["[... %d lines ...]" % (len(lines) - head - tail)] + lines[-tail:]
    return "\n".join(lines)


def run_once(argv, env, timeout, cwd=None):
    """Run one command; return its metrics dict (with wall_seconds)."""
    full_env = dict(os.environ, **env)
    start = time.perf_counter()
    # A new session lets a timeout kill the whole tree (xvfb-run starts Xvfb
    # and pvbatch as children that would otherwise outlive it).
    try:
        proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, env=full_env, cwd=cwd, start_new_session=True)
    except OSError as e:
        raise RunError("cannot start %s: %s" % (shlex.join(argv), e))
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        raise RunError("timed out after %s s: %s\n--- stderr tail ---\n%s"
                       % (timeout, shlex.join(argv), _tail(err)))
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise RunError("exit status %d: %s\n--- stderr tail ---\n%s"
                       % (proc.returncode, shlex.join(argv), _tail(err)))
    try:
        metrics = parse_metrics(out)
    except RunError as e:
        raise RunError("%s: %s" % (shlex.join(argv), e))
    metrics["wall_seconds"] = wall
    metrics.setdefault("seconds", wall)
    return metrics


def run_with_retries(spec, argv, env, cwd, log):
    """run_once, retried up to spec["retries"] times.

    Only for launchers that fail spuriously (concurrent `xvfb-run -a` can pick
    the same display); every failure is logged and counted, never hidden.
    """
    failures = []
    while True:
        try:
            return run_once(argv, env, spec["timeout"], cwd), failures
        except RunError as e:
            if len(failures) >= spec["retries"]:
                raise
            failures.append(str(e).splitlines()[0])
            print("retrying after failure: %s" % failures[-1], file=log)


def run_sweep(spec, log=sys.stderr):
    combos = spec["combinations"]
    reps, warmup = spec["repetitions"], spec["warmup"]
    cwd = os.path.join(spec["spec_dir"], spec["cwd"]) if spec.get("cwd") else None
    results = [{"params": p, "runs": [], "retried_failures": []} for p in combos]
    for w in range(warmup):
        for p in combos:
            argv, env = build_run(spec, p, -1 - w)
            print("[warmup %d] %s" % (w + 1, _label(p)), file=log)
            run_with_retries(spec, argv, env, cwd, log)
    # Repetitions go round-robin over the combinations, so slow drift of the
    # machine (turbo, thermal, other load) spreads over all of them instead
    # of biasing whichever combination happened to run last.
    total, done = reps * len(combos), 0
    for rep in range(reps):
        for p, r in zip(combos, results):
            argv, env = build_run(spec, p, rep)
            metrics, failures = run_with_retries(spec, argv, env, cwd, log)
            r["runs"].append(metrics)
            r["retried_failures"] += failures
            done += 1
            print("[%d/%d] %s rep %d: %.3f s" % (done, total, _label(p), rep,
                                                 metrics["seconds"]), file=log)
    for r in results:
        r["summary"] = summarize(r["runs"])
    return results


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def summarize(runs):
    names = []
    for m in runs:
        names += [k for k, v in m.items() if _is_number(v) and k not in names]
    summary = {}
    for name in names:
        values = sorted(m[name] for m in runs if _is_number(m.get(name)))
        q1, q3 = (statistics.quantiles(values, n=4, method="inclusive")[::2]
                  if len(values) > 1 else (values[0], values[0]))
        summary[name] = {"median": statistics.median(values), "min": values[0],
                         "max": values[-1], "q1": q1, "q3": q3, "n": len(values)}
    return summary


# --------------------------------------------------------------------------
# Reporting
# --------------------------------------------------------------------------

def machine_context(argv=None):
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.lower().startswith(("model name", "hardware")):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    nproc = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "host": socket.gethostname(),
        "cpu": cpu,
        "nproc": nproc,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "invocation": shlex.join(argv if argv is not None else sys.argv),
    }


def revision_label(commit, dirty_files):
    """Short commit, with -dirty only when git_state found changed files.

    Not `git describe --dirty`: that counts the result files an earlier spec
    of the same `bench` run wrote, and marked clean runs dirty.
    """
    if not commit:
        return None
    return commit[:7] + ("-dirty" if dirty_files else "")


def run_record(path, output_dirs=(), argv=None):
    """The `machine` block of a result file written outside this runner
    (video_benchmark.py, measure_insitu_cost.py): machine, date, command and
    the revision of path's repository, by the same rules as a spec's."""
    context = machine_context(argv)
    commit, dirty = git_state(path, output_dirs)
    context.update(revision=revision_label(commit, dirty), commit=commit,
                   dirty_files=dirty or [], dirty=bool(dirty))
    return context


def git_state(path, output_dirs=()):
    """(commit, changed tracked files outside output_dirs) of path's repository.

    (None, None) outside a git work tree.  The result folders themselves are
    left out: `./raysuite.sh bench` rewrites Documentation/Benchmarks/ spec
    after spec, and a changed result file does not change what is measured.
    """
    def git(*args):
        return subprocess.run(["git", "-C", path] + list(args), capture_output=True,
                              text=True, timeout=20)
    try:
        top = git("rev-parse", "--show-toplevel")
        head = git("rev-parse", "HEAD")
        if top.returncode != 0 or head.returncode != 0:
            return None, None
        status = git("status", "--porcelain", "--untracked-files=no")
        if status.returncode != 0:
            return None, None
    except (OSError, subprocess.SubprocessError):
        return None, None
    root = top.stdout.strip()
    outs = [os.path.realpath(d) for d in output_dirs]
    changed = []
    for line in status.stdout.splitlines():
        name = line[3:].split(" -> ")[-1].strip('"')
        full = os.path.realpath(os.path.join(root, name))
        if not any(full == d or full.startswith(d + os.sep) for d in outs):
            changed.append(name)
    return head.stdout.strip(), changed


def apply_smoke(spec):
    """The spec as --smoke runs it: its "smoke" block over it, 1 run, no warmup."""
    smoke = spec.get("smoke")
    if not isinstance(smoke, dict) or not smoke:
        raise SpecError("--smoke needs a \"smoke\" block in the spec (the tiniest case, e.g. "
                        "{\"params\": {...}}); %s has none" % spec["name"])
    spec = dict(spec)
    for key, value in smoke.items():
        if key in ("name", "smoke"):
            raise SpecError("smoke may not replace %r" % key)
        if key in ("vars", "env") and isinstance(value, dict):
            spec[key] = dict(spec.get(key, {}), **value)  # merged: override only what is big
        else:
            spec[key] = value
    if "command" in smoke and isinstance(spec["command"], str):
        spec["command"] = shlex.split(spec["command"])
    spec["combinations"] = expand_params(spec.get("params"))
    spec["repetitions"], spec["warmup"] = 1, 0
    return spec


def _label(params):
    return ", ".join("%s=%s" % kv for kv in params.items()) or "(default)"


def _fmt(v):
    return "%.4g" % v if isinstance(v, float) else str(v)


def revision_line(context):
    rev = context.get("revision") or "unknown"
    if context.get("smoke"):
        rev += " **SMOKE RUN (tiny data, 1 run): not a figure**"
    if context.get("dirty_files"):
        rev += (" **DIRTY: uncommitted changes to %s; these figures do not come from a commit**"
                % ", ".join(context["dirty_files"]))
    elif not context.get("commit"):
        rev += " **(no git commit recorded)**"
    return rev


def markdown(spec, results, context):
    param_names = []
    for r in results:
        param_names += [k for k in r["params"] if k not in param_names]
    metric_names = []
    for r in results:
        metric_names += [k for k in r["summary"] if k not in metric_names]
    lines = [
        "# Benchmark: %s" % spec["name"], "",
        spec["title"], "",
        "- date: %s" % context["date"],
        "- machine: %s, %s CPUs (%s), host %s" % (context["cpu"], context["nproc"],
                                                 context["platform"], context["host"]),
        "- revision: %s" % revision_line(context),
        "- command: `%s`" % shlex.join(spec["command"]),
    ] + (["- settings: %s" % _label(spec["vars"])] if spec.get("vars") else []) + [
        "- invocation: `%s`" % context["invocation"],
        "- runs: %d per combination, %d warmup, timeout %s s, %d retries"
        % (spec["repetitions"], spec["warmup"], spec["timeout"], spec["retries"]),
        "",
        "| " + " | ".join(param_names + metric_names) + " |",
        "|" + "---|" * (len(param_names) + len(metric_names)),
    ]
    for r in results:
        cells = [_fmt(r["params"].get(k, "")) for k in param_names]
        for k in metric_names:
            s = r["summary"].get(k)
            if s is None:
                cells.append("")
            elif s["min"] == s["max"]:  # constant (e.g. a cell count): no range
                cells.append(_fmt(s["median"]))
            else:
                cells.append("%s (%s–%s)" % (_fmt(s["median"]), _fmt(s["min"]), _fmt(s["max"])))
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Cells: median (min–max) over the measured runs of each combination."]
    retried = sum(len(r["retried_failures"]) for r in results)
    if retried:
        lines.append("%d failed run(s) were retried; see the JSON output." % retried)
    return "\n".join(lines) + "\n"


def plot(spec, results, path):
    cfg = spec.get("plot", {})
    x, y = cfg.get("x"), cfg.get("y", "seconds")
    if x is None:
        print("run_benchmarks: %s has no plot.x: no plot written" % spec["name"], file=sys.stderr)
        return False
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5), dpi=100)

    def axis(r, name):
        """A metric's summary, or a numeric parameter of the combination
        (the ranks of a sweep over ranks) as one that does not vary."""
        if name in r["summary"]:
            return r["summary"][name]
        value = r["params"].get(name)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return {"median": value, "min": value, "max": value}
        return None

    for r in results:
        sx, sy = axis(r, x), axis(r, y)
        if sx is None or sy is None:
            raise SpecError("metric %r or %r missing for %s" % (x, y, _label(r["params"])))
        # Error bars span min..max so the spread of the runs is visible.
        ax.errorbar(sx["median"], sy["median"],
                    xerr=[[sx["median"] - sx["min"]], [sx["max"] - sx["median"]]],
                    yerr=[[sy["median"] - sy["min"]], [sy["max"] - sy["median"]]],
                    fmt="o", color="tab:blue", capsize=3)
        label = substitute(cfg["label"], r["params"]) if "label" in cfg else _label(r["params"])
        ax.annotate(label, (sx["median"], sy["median"]), textcoords="offset points",
                    xytext=(5, 5), fontsize=8)
    if cfg.get("line"):  # a one-parameter sweep reads best as a curve
        ax.plot([axis(r, x)["median"] for r in results],
                [axis(r, y)["median"] for r in results],
                "-", color="tab:blue", alpha=0.4)
    if cfg.get("logx"):
        ax.set_xscale("log")
    if cfg.get("logy"):
        ax.set_yscale("log")
    ax.set_xlabel(cfg.get("xlabel", x))
    ax.set_ylabel(cfg.get("ylabel", y))
    ax.set_title(spec["title"])
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("spec")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--runs", type=int, help="override repetitions")
    group.add_argument("--quick", action="store_true", help="1 run, no warmup")
    group.add_argument("--smoke", action="store_true",
                       help="the spec's smoke block (tiny data), 1 run, no warmup")
    p.add_argument("--markdown", help="write the Markdown report here")
    p.add_argument("--json", help="write raw results here")
    p.add_argument("--plot", help="write the x/y plot (PNG) here")
    p.add_argument("--dry-run", action="store_true", help="print the commands only")
    p.add_argument("--allow-dirty", action="store_true",
                   help="write results from uncommitted changes (marked DIRTY)")
    a = p.parse_args(argv)
    try:
        spec = load_spec(a.spec)
        if a.smoke:
            spec = apply_smoke(spec)
        elif a.quick:
            spec["repetitions"], spec["warmup"] = 1, 0
        elif a.runs is not None:
            spec["repetitions"] = a.runs
        if spec["repetitions"] < 1:
            raise SpecError("repetitions must be >= 1")
        if a.dry_run:
            for params in spec["combinations"]:
                print(shlex.join(build_run(spec, params, 0)[0]))
            return 0
        context = machine_context([os.path.basename(sys.argv[0])] + argv)
        outputs = [os.path.dirname(os.path.abspath(f)) for f in (a.markdown, a.json, a.plot) if f]
        commit, dirty = git_state(spec["spec_dir"], outputs)
        context["revision"] = revision_label(commit, dirty)
        context["commit"], context["dirty_files"] = commit, dirty or []
        context["dirty"] = bool(dirty)
        context["smoke"] = bool(a.smoke)
        if dirty and (a.markdown or a.json or a.plot) and not a.allow_dirty:
            raise SpecError("refusing to write results from a dirty revision (%s changed: %s); "
                            "commit first, or pass --allow-dirty to write them marked DIRTY"
                            % (context["revision"], ", ".join(dirty)))
        if dirty:
            print("run_benchmarks: WARNING: DIRTY revision %s (%s): results are marked so"
                  % (context["revision"], ", ".join(dirty)), file=sys.stderr)
        results = run_sweep(spec)
        report = markdown(spec, results, context)
        sys.stdout.write(report)
        if a.markdown:
            with open(a.markdown, "w") as f:
                f.write(report)
        if a.json:
            raw = {k: v for k, v in spec.items() if k != "combinations"}
            with open(a.json, "w") as f:
                json.dump({"spec": raw, "machine": context, "results": results}, f, indent=1)
        if a.plot:
            plot(spec, results, a.plot)
    except SpecError as e:
        print("run_benchmarks: spec error: %s" % e, file=sys.stderr)
        return 2
    except RunError as e:
        print("run_benchmarks: run failed: %s" % e, file=sys.stderr)
        return 1
    except (OSError, ValueError) as e:
        print("run_benchmarks: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
