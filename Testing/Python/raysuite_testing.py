"""Shared helpers of RaySuite's pvbatch / pvpython tests.

The tests are started by ctest with the environment set by
Testing/CMakeLists.txt: RAYSUITE_PLUGIN_DIR (the build's plugin folder),
RAYSUITE_SOURCE_DIR and RAYSUITE_WORK_DIR (a scratch folder per test).
"""
import functools
import json
import os
import re
import shutil
import signal
import subprocess
import sys

import numpy as np

SOURCE_DIR = os.environ.get("RAYSUITE_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PLUGIN_DIR = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
WORK_DIR = os.environ.get("RAYSUITE_WORK_DIR", os.getcwd())
SYSTEM_PYTHON = "/usr/bin/python3"


def plugin_path(name):
    """Path of a built RaySuite plugin (.so), checked to exist."""
    path = os.path.join(PLUGIN_DIR, name, name + ".so")
    if not os.path.isfile(path):
        raise FileNotFoundError("plugin %s not built: %s (set RAYSUITE_PLUGIN_DIR)" % (name, path))
    return path


def generated_particles(count, seed=1, scene="mixed"):
    """A generated particle file (Data/generate_particles.py), made once per work dir."""
    os.makedirs(WORK_DIR, exist_ok=True)
    path = os.path.join(WORK_DIR, "particles_%s_%d_%d.vtp" % (scene, count, seed))
    if not os.path.isfile(path):
        subprocess.run([SYSTEM_PYTHON, os.path.join(SOURCE_DIR, "Data", "generate_particles.py"),
                        "--count", str(count), "--seed", str(seed), "--scene", scene,
                        "--output", path], check=True, stdout=subprocess.DEVNULL)
    return path


# A Programmable Source script: each rank reads the file and keeps its piece,
# a slab along x, so that the partition border cuts through the fluid (the
# hard case for neighbourhoods). Debian's ParaView 5.11 fails to move
# unstructured grids between ranks (XML parse errors in Redistribute DataSet),
# so the pieces are polydata made here.
_PIECE_SCRIPT = """
import numpy as np
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
from vtkmodules.vtkIOLegacy import vtkGenericDataObjectReader
from vtkmodules.vtkIOXML import vtkXMLGenericDataObjectReader
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
path = {path!r}
reader = vtkGenericDataObjectReader() if path.endswith(".vtk") else vtkXMLGenericDataObjectReader()
reader.SetFileName(path)
reader.Update()
data = reader.GetOutput()
info = self.GetOutputInformation(0)
piece, pieces = info.Get(sddp.UPDATE_PIECE_NUMBER()), info.Get(sddp.UPDATE_NUMBER_OF_PIECES())
xyz = vtk_to_numpy(data.GetPoints().GetData())
split = {split!r}
if split == "random":  # every piece spread over the whole fluid
    keep = np.flatnonzero(np.random.default_rng(7).integers(0, pieces, len(xyz)) == piece)
elif split == "one":  # the last piece holds every particle, the others none
    keep = np.arange(len(xyz)) if piece == pieces - 1 else np.arange(0)
elif split == "empty-first":  # slabs over all but the first piece, which is empty
    order = np.argsort(xyz[:, 0], kind="stable")
    parts = pieces - 1 if pieces > 1 else 1  # (max is VTK's array max in a Programmable Source)
    keep = np.sort(np.array_split(order, parts)[piece - 1]) if piece > 0 or pieces == 1 else np.arange(0)
elif split == "block":  # columns along x, each cut along z: a 2-D block decomposition
    # (plain int arithmetic: sum and max are VTK's array functions here)
    columns = int(np.ceil(np.sqrt(pieces)))
    starts = [0]
    for c in range(columns):  # the first piece of each column
        starts.append(starts[-1] + pieces // columns + (1 if c < pieces % columns else 0))
    column = [c for c in range(columns) if starts[c] <= piece < starts[c + 1]][0]
    order = np.argsort(xyz[:, 0], kind="stable")
    mine = np.array_split(order, columns)[column]
    mine = mine[np.argsort(xyz[mine, 2], kind="stable")]
    keep = np.sort(np.array_split(mine, starts[column + 1] - starts[column])[piece - starts[column]])
else:  # slabs along x, as a simulation splits its domain
    order = np.argsort(xyz[:, 0], kind="stable")
    keep = np.sort(np.array_split(order, pieces)[piece])
out = self.GetPolyDataOutput()
points = vtkPoints()
offset = {offset!r}
mine = xyz[keep] if offset == 0.0 else xyz[keep].astype(np.float64) + offset  # far away: double
drift = {drift!r}  # a time series: x moves by drift per unit of time
if drift:
    t = info.Get(sddp.UPDATE_TIME_STEP()) if info.Has(sddp.UPDATE_TIME_STEP()) else 0.0
    mine = mine.astype(np.float64)
    mine[:, 0] += drift * t
    mine[:, 1] *= 1.0 + 0.1 * t  # and the fluid stretches: each step is new data
points.SetData(numpy_to_vtk(np.ascontiguousarray(mine), deep=True))
out.SetPoints(points)
pd = data.GetPointData()
for i in range(pd.GetNumberOfArrays()):
    a = numpy_to_vtk(np.ascontiguousarray(vtk_to_numpy(pd.GetArray(i))[keep]), deep=True)
    a.SetName(pd.GetArray(i).GetName())
    out.GetPointData().AddArray(a)
rank = numpy_to_vtk(np.full(len(keep), piece, dtype=np.int32), deep=True)
rank.SetName("Rank")
out.GetPointData().AddArray(rank)
"""


def piece_source_script(path, split="slab", offset=0.0, drift=0.0):
    """Programmable Source script that loads this rank's piece of a particle
    file: split "slab" (along x), "block" (columns along x cut along z),
    "random", "one" (the last rank holds all) or "empty-first" (rank 0 holds
    none); offset is added to the positions (in double); with drift the
    particles move along x by drift per unit of time and stretch in y (use
    with TIME_STEPS_SCRIPT)."""
    return _PIECE_SCRIPT.format(path=path, split=split, offset=float(offset), drift=float(drift))


# ScriptRequestInformation of a Programmable Source: time steps 0, 1 and 2.
TIME_STEPS_SCRIPT = """
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
info = self.GetOutputInformation(0)
info.Set(sddp.TIME_STEPS(), [0.0, 1.0, 2.0], 3)
info.Set(sddp.TIME_RANGE(), [0.0, 2.0], 2)
"""


def point_arrays(dataset):
    """Points and point arrays of a VTK data set as numpy arrays."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = {"Points": vtk_to_numpy(dataset.GetPoints().GetData()).astype(np.float64)}
    pd = dataset.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        if a is not None:
            out[a.GetName()] = vtk_to_numpy(a)
    return out


def field_value(dataset, name):
    a = dataset.GetFieldData().GetArray(name)
    if a is None:
        raise AssertionError("field data %s missing" % name)
    return a.GetValue(0)


def brute_force_counts(xyz, radius):
    """Other points within radius[i] of each point i, by brute force (O(n^2), chunked)."""
    n = len(xyz)
    radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), (n,))
    counts = np.empty(n, dtype=np.int64)
    step = max(1, 4_000_000 // max(n, 1))
    for s in range(0, n, step):
        d2 = ((xyz[s:s + step, None, :] - xyz[None, :, :]) ** 2).sum(axis=2)
        counts[s:s + step] = (d2 <= (radius[s:s + step, None] ** 2)).sum(axis=1) - 1
    return counts


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def finish(code=0):
    """Leaves pvpython/pvbatch: views are deleted first, since sys.exit() with a
    render view alive segfaults, and sys.exit (not os._exit) lets MPI finalise."""
    try:
        import paraview.simple as pvs
        for view in list(pvs.GetViews()):
            pvs.Delete(view)
    except Exception as e:  # noqa: BLE001 - report, but the exit code must stand
        print("could not delete views:", e, file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


def white_view(size):
    """A render view of size pixels on a plain white background, no axes."""
    import paraview.simple as pvs
    view = pvs.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    return view


def finish_views():
    """Deletes every view (pvpython segfaults at exit while views exist)."""
    import paraview.simple as pvs
    for view in list(pvs.GetViews()):
        pvs.Delete(view)


def run_test(main):
    """Runs main(); prints the failure and exits non-zero on any exception.
    On success the script just ends: under mpirun, pvbatch must finish by
    itself to finalise MPI on every rank."""
    import traceback
    try:
        main()
    except BaseException:  # noqa: B902 - any failure must fail the process
        traceback.print_exc()
        finish(1)
    print("PASSED")
    sys.stdout.flush()


# xvfb-run -a, again when the X server could not be reached at start-up.
XVFB = [os.path.join(SOURCE_DIR, "Testing", "Tools", "xvfb-run-retry")]

# Start-up failures of the shared X server, not of the code under test:
# with two ranks opening GL windows on one Xvfb, now and then one gets no
# connection (it aborts) or the pair never starts rendering together.
_X_FLAKES = ("bad X server connection",)


def run_checked(command, timeout=600):
    """Runs command; returns its standard output, or fails with the end of
    both outputs."""
    done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    if done.returncode != 0:
        raise AssertionError("%s failed:\n%s\n%s" % (" ".join(command), done.stdout[-3000:], done.stderr[-3000:]))
    return done.stdout


# VTK's error lines (vtkOutputWindow's "ERROR: In ...", vtkLogger's "ERR|")
# and Python exceptions in pipeline scripts (a Programmable Source's script
# fails with a traceback and an empty output, not a VTK error).
_VTK_ERROR = re.compile(r"ERROR: In |\bERR\||^Traceback ")


def check_no_vtk_errors(text, what):
    """No VTK error message in a run's output (valid input must give none)."""
    lines = [line for line in text.splitlines() if _VTK_ERROR.search(line)]
    check(not lines, "%s: error messages on valid input:\n%s" % (what, "\n".join(lines[:10])))


def run_logged(cmd, log, timeout=60, retries=2, env=None):
    """Runs cmd with its output in log; returns the output. A run that fails
    on an X server start-up problem (or hangs) is retried, said in the log."""
    for attempt in range(retries + 1):
        with open(log, "w") as out:
            # Its own session, so that a timeout ends xvfb-run, mpirun and
            # every rank, not only the first process.
            child = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, start_new_session=True, env=env)
            try:
                code = child.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(child.pid, signal.SIGKILL)
                child.wait()
                code = "timeout after %d s" % timeout
        with open(log) as f:
            text = f.read()
        if code == 0:
            return text
        flaky = not isinstance(code, int) or any(m in text for m in _X_FLAKES)
        if not flaky or attempt == retries:
            raise AssertionError("%s: exit %s\n%s" % (" ".join(cmd), code, text[-4000:]))
        print("retrying after an X server / start-up failure (%s): %s" % (code, " ".join(cmd)))
        shutil.copy(log, log + ".attempt%d" % (attempt + 1))
    return text


@functools.lru_cache(maxsize=None)
def paraview_version():
    """"5.11.0", as the GUI names its settings file."""
    out = subprocess.run(["pvpython", "--version"], capture_output=True, text=True).stdout
    return out.split()[-1]


def write_report(result, name):
    """Writes a GUI script's result as WORK_DIR/name (JSON); one that does
    not serialise becomes a failure that says so, never a truncated file."""
    try:
        text = json.dumps(result)
    except (TypeError, ValueError):
        text = json.dumps({"ok": False, "error": "unreadable result: %r" % (result,)})
    with open(os.path.join(WORK_DIR, name), "w") as f:
        f.write(text)


def gui_environment(work_dir):
    """The environment of a test's ParaView GUI: settings of its own, none
    of the user's, and no welcome dialog (modal: a script that lets events
    run would wait on it forever)."""
    config = os.path.join(work_dir, "gui-config")
    os.makedirs(os.path.join(config, "ParaView"), exist_ok=True)
    with open(os.path.join(config, "ParaView", "ParaView%s.ini" % paraview_version()), "w") as f:
        f.write("[General]\nGeneralSettings.ShowWelcomeDialog=false\n")
    return dict(os.environ, XDG_CONFIG_HOME=config, RAYSUITE_WORK_DIR=work_dir)


def run_gui_script(script, report, env=None):
    """Runs script (in this folder) inside the ParaView GUI (paraview
    --script=... --exit; env: more environment variables), retried on X
    start-up failures; the script writes WORK_DIR/report, a JSON object with
    "ok" (and "error"). Returns it."""
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(WORK_DIR, report)
    if os.path.exists(path):
        os.remove(path)
    text = run_logged(XVFB + ["paraview", "--script=" + os.path.join(here, script), "--exit"],
                      os.path.join(WORK_DIR, "paraview.log"), timeout=240,
                      env=dict(gui_environment(WORK_DIR), **(env or {})))
    check(os.path.exists(path), "the GUI did not run %s:\n%s" % (script, text[-3000:]))
    result = json.load(open(path))
    check(result["ok"], "%s failed inside the GUI:\n%s\n%s" % (script, result.get("error"), text[-2000:]))
    return result


def run_driver(main):
    """For drivers run by /usr/bin/python3 (they start ParaView themselves):
    an AssertionError is a test failure, printed as FAIL, exit code 1."""
    try:
        code = main()
    except AssertionError as e:
        print("FAIL:", e)
        sys.exit(1)
    sys.exit(code or 0)
