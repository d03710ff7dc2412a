"""Runs inside the ParaView GUI (paraview --script=... --exit), see test_gui_ldi_panel.py.

Drives the "LDI Branches" dock panel through its state proxy
(raysuite_panels/LDIBranches: the panel mirrors its tree rows there and takes
selections and button presses from it) and checks, with paraview.simple, what
the panel did to the pipeline. Writes $RAYSUITE_WORK_DIR/gui_ldi_panel.json.
"""
import json
import os
import subprocess
import traceback

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt

SHOW, HIGHLIGHT, SIMPLIFY, UNDO, MOST_PERSISTENT, SET_COLOR = 1, 2, 3, 4, 5, 6
log = []


def field(data, name):
    return vtk_to_numpy(data.GetFieldData().GetArray(name))


def panel_rows(panel):
    return {
        "ids": [int(v) for v in panel.GetProperty("RowIds")],
        "parents": [int(v) for v in panel.GetProperty("RowParents")],
        "colors": np.array(list(panel.GetProperty("RowColors"))).reshape(-1, 3),
        "persistence": np.array(list(panel.GetProperty("RowPersistence"))),
        "ranges": np.array(list(panel.GetProperty("RowRanges"))).reshape(-1, 2),
        "volumes": [int(v) for v in panel.GetProperty("RowVolumes")],
    }


def press(panel, request):
    """A button press through the panel; returns the active source after it."""
    panel.Request = request
    rt.check(panel.GetProperty("Request").GetElement(0) == 0, "the panel did not take request %d" % request)
    status = panel.GetProperty("Status").GetElement(0)
    log.append(status)
    return pvs.GetActiveSource(), status


def check_rows_match(panel, source, what):
    rt.check(panel.GetProperty("SourceName").GetElement(0) == source_key(source)[0],
             "%s: the panel shows %r" % (what, panel.GetProperty("SourceName").GetElement(0)))
    data = sm.Fetch(source)
    rows = panel_rows(panel)
    rt.check(rows["ids"] == [int(v) for v in field(data, "LdiBranchId")], "%s: row ids %s" % (what, rows["ids"]))
    rt.check(rows["parents"] == [int(v) for v in field(data, "LdiBranchParent")], "%s: parents" % what)
    rt.check(np.allclose(rows["persistence"], field(data, "LdiBranchPersistence")), "%s: persistence" % what)
    saddle, extremum = field(data, "LdiBranchSaddleValue"), field(data, "LdiBranchExtremumValue")
    rt.check(np.allclose(rows["ranges"][:, 0], np.minimum(saddle, extremum))
             and np.allclose(rows["ranges"][:, 1], np.maximum(saddle, extremum)), "%s: value ranges" % what)
    rt.check(rows["volumes"] == [int(v) for v in field(data, "LdiBranchVolume")], "%s: volumes" % what)
    return rows, data


def pixel_fragments(data, pixel):
    """(branch ids, depths) of the fragments stored for a pixel, in storage order."""
    counts = field_or_point(data, "FragmentCount").astype(np.int64)
    start = int(np.cumsum(counts)[pixel] - counts[pixel])
    rows = field(data, "FragmentBranch")[start:start + counts[pixel]].astype(np.int64)
    return [int(v) for v in field(data, "LdiBranchId")[rows]], [float(v) for v in field(data, "FragmentDepth")[start:start + counts[pixel]]]


def field_or_point(data, name):
    array = data.GetPointData().GetArray(name)
    return vtk_to_numpy(array) if array is not None else field(data, name)


def picked_by_selection(panel, explorer, point):
    from paraview.selection import SelectIDs
    SelectIDs(IDs=[0, point], FieldType="POINT", Source=explorer)
    return ([int(v) for v in panel.GetProperty("PickedPixel")], [int(v) for v in panel.GetProperty("PickedBranchIds")],
            [float(v) for v in panel.GetProperty("PickedDepths")])


def check_picking(panel, explorer):
    data = sm.Fetch(explorer)
    width = data.GetDimensions()[0]
    counts = field_or_point(data, "FragmentCount").astype(np.int64)
    deepest = int(np.argmax(counts))
    rt.check(counts[deepest] >= 2, "a pixel with several fragments: %d" % counts[deepest])
    # Negative control first (the window grab shows the last pick): another
    # pixel with fragments lists other fragments.
    other = int(np.flatnonzero((counts > 0) & (np.arange(len(counts)) != deepest))[0])
    _, other_ids, other_depths = picked_by_selection(panel, explorer, other)
    pixel, ids, depths = picked_by_selection(panel, explorer, deepest)
    expected_ids, expected_depths = pixel_fragments(data, deepest)
    rt.check(pixel == [deepest % width, deepest // width], "picked pixel %s for point %d" % (pixel, deepest))
    rt.check(ids == expected_ids and np.allclose(depths, expected_depths, rtol=0, atol=1e-6),
             "fragments under the pixel: %s %s (%s), the data has %s %s" % (
                 ids, depths, panel.GetProperty("PickedStatus").GetElement(0), expected_ids, expected_depths))
    rt.check((other_ids, other_depths) != (ids, depths), "another pixel listed the same fragments")
    return {"pixel": pixel, "branch_ids": ids, "depths": depths}


def check_color_edit(panel, flat, ldi, before, counts, front):
    """Request 6 (a double-click on a swatch and the colour dialog): the
    branch most often in front gets a new colour in the explorer's picture
    and its swatch; every other pixel keeps its colour. On a reader, an
    explorer of all branches is made to carry it."""
    pvs.SetActiveSource(flat)
    rows = panel_rows(panel)
    target_row = int(np.bincount(front).argmax())
    target = rows["ids"][target_row]
    new = [0.0, 1.0, 0.0] if rows["colors"][target_row][1] < 0.5 else [1.0, 0.0, 1.0]
    panel.ColorBranchId, panel.ColorRgb = target, new
    panel.Request = SET_COLOR
    rt.check(panel.GetProperty("Request").GetElement(0) == 0, "the panel did not take the colour request")
    rt.check(list(flat.BranchColors) == [target] + new, "the explorer's BranchColors: %s" % list(flat.BranchColors))
    rt.check(np.allclose(panel_rows(panel)["colors"][target_row], new), "the swatch did not take the colour")
    after = vtk_to_numpy(sm.Fetch(flat).GetPointData().GetArray("RGBA")).astype(float)[counts > 0, :3]
    mine = front == target_row
    rt.check(np.abs(after[mine] - 255 * np.array(new)).max() <= 1.0, "the branch's pixels are not the new colour")
    rt.check(np.array_equal(after[~mine], before[counts > 0, :3][~mine]), "other branches' pixels changed")
    rt.check(np.abs(before[counts > 0, :3][mine] - after[mine]).max() > 100, "negative control: the old colour")
    # On the reader: an explorer of all branches takes the colour.
    pvs.SetActiveSource(ldi)
    panel.Request = SET_COLOR
    made = pvs.GetActiveSource()
    rt.check(made.GetXMLName() == "LDIExplorer" and made.Input == ldi and made.SelectionMode == "All"
             and list(made.BranchColors) == [target] + new, "a colour on the reader: %s" % panel.GetProperty("Status"))
    pvs.Delete(made)
    return {"branch": target, "color": new, "pixels": int(mine.sum())}


def grab_window(path):
    """The main window as a picture for the docs (the Video Streaming
    toolbar's grab request: any plugin's would do)."""
    pvs.LoadPlugin(rt.plugin_path("RaySuiteVideoDelivery"), remote=False, ns=globals())
    toolbar = sm.ProxyManager().GetProxy("raysuite_panels", "VideoStream")
    toolbar.GrabFile = path
    toolbar.Request = 4
    return path if os.path.exists(path) else None


def source_key(proxy):
    for key, value in pvs.GetSources().items():
        if value == proxy:
            return key
    raise AssertionError("source not registered")


result = {"ok": False}
try:
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    panel = sm.ProxyManager().GetProxy("raysuite_panels", "LDIBranches")
    rt.check(panel is not None, "loading the plugin in the GUI made no LDI Branches panel")
    # 0. Closed by default; opened when an LDI source becomes active.
    result["visible_at_start"] = panel.GetProperty("PanelVisible").GetElement(0)
    rt.check(result["visible_at_start"] == 0, "the panel is open although no LDI source is active")
    volume = os.path.join(rt.WORK_DIR, "jet32.vti")
    subprocess.run([rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"), "--size", "32",
                    "--seed", "3", "--output", volume], check=True, stdout=subprocess.DEVNULL)
    seg = ContourTreeSegmentation(Input=pvs.OpenDataFile(volume), MaximumBranches=24)  # noqa: F821
    bundle = os.path.join(rt.WORK_DIR, "jet32.ctdi")
    pvs.SaveData(bundle, proxy=seg, Resolution=[160, 120])
    view = pvs.GetActiveViewOrCreate("RenderView")
    rt.check(panel.GetProperty("PanelVisible").GetElement(0) == 0, "a segmentation opened the panel")
    ldi = pvs.OpenDataFile(bundle)
    ldi.UpdatePipeline()
    pvs.Show(ldi, view)
    pvs.SetActiveSource(ldi)
    result["visible_with_reader"] = panel.GetProperty("PanelVisible").GetElement(0)
    rt.check(result["visible_with_reader"] == 1, "an active LDI Reader did not open the panel")

    # 1. The tree follows the active source and shows the bundle's branches.
    pvs.SetActiveSource(seg)
    rt.check(panel.GetProperty("SourceName").GetElement(0) == "", "a segmentation is not an LDI source")
    pvs.SetActiveSource(ldi)
    rows, data = check_rows_match(panel, ldi, "reader")
    n = len(rows["ids"])
    rt.check(n > 4 and rows["parents"][0] == -1, "%d branches, root first" % n)

    # 2. The swatches are the explorer's colours: with flat, opaque shading a
    # pixel is its front fragment's branch colour.
    flat = LDIExplorer(Input=ldi, Opacity=1.0, ViewDependentTransparency=0, ShowRootBranch=1,  # noqa: F821
                       Ambient=1.0, Diffuse=0.0, Specular=0.0)
    flat.UpdatePipeline()
    picture = sm.Fetch(flat)
    counts = vtk_to_numpy(picture.GetPointData().GetArray("FragmentCount")).astype(np.int64)
    rgba = vtk_to_numpy(picture.GetPointData().GetArray("RGBA")).astype(float)
    front = field(picture, "FragmentBranch")[(np.cumsum(counts) - counts)[counts > 0]]
    expected = np.round(255 * rows["colors"][front])
    swatch_error = float(np.abs(rgba[counts > 0, :3] - expected).max())
    rt.check(swatch_error <= 1.0, "swatch colours differ from the picture by %g" % swatch_error)
    rt.check(len(np.unique(front)) > 2, "the picture shows several branches")
    result["color_edit"] = check_color_edit(panel, flat, ldi, rgba, counts, front)
    pvs.Delete(flat)
    pvs.SetActiveSource(ldi)

    # 3. Selecting in the tree: two branches below the root, in any order.
    picked = [rows["ids"][3], rows["ids"][1]]
    panel.SelectedIds = picked
    selected = [int(v) for v in panel.GetProperty("TreeSelection")]
    rt.check(selected == sorted(picked, key=rows["ids"].index), "tree selection %s" % selected)

    # 4. Show selected: a new explorer on the reader, active, shown in the view.
    shown, status = press(panel, SHOW)
    rt.check(shown != ldi and shown.GetXMLName() == "LDIExplorer", "Show made no explorer: %s" % status)
    rt.check(shown.Input == ldi, "the explorer's input is the reader")
    rt.check(shown.SelectionMode == "Branch Ids" and shown.Action == "Show Selected", "mode/action")
    rt.check([int(v) for v in shown.BranchIds] == selected, "explorer ids %s" % list(shown.BranchIds))
    rt.check(pvs.GetDisplayProperties(shown, view).Visibility == 1, "the explorer is shown")
    rt.check(pvs.GetDisplayProperties(ldi, view).Visibility == 0, "its input is hidden")
    check_rows_match(panel, shown, "shown")

    # 5. Highlight, then Simplify to one branch: steps stack.
    panel.SelectedIds = [picked[0]]
    lit, status = press(panel, HIGHLIGHT)
    rt.check(lit.GetXMLName() == "LDIExplorer" and lit.Input == shown and lit.Action == "Highlight Selected",
             "Highlight: %s" % status)
    # A branch two levels down and its parent (the explorer keeps a selected
    # branch only when its ancestors are selected too).
    child = next(r for r in range(n) if rows["parents"][r] > 0)
    chosen = [rows["ids"][rows["parents"][child]], rows["ids"][child]]
    panel.SelectedIds = chosen
    simple, status = press(panel, SIMPLIFY)
    rt.check(simple.Input == lit and simple.Action == "Simplify to Selected"
             and [int(v) for v in simple.BranchIds] == chosen, "Simplify: %s" % status)
    simple_rows, _ = check_rows_match(panel, simple, "simplified")
    keep = chosen + [rows["ids"][0]]
    rt.check(sorted(simple_rows["ids"]) == sorted(keep), "simplified to %s, not %s" % (simple_rows["ids"], keep))

    # 6. Undo deletes the active explorer and activates its input.
    simple_name = source_key(simple)[0]
    back, status = press(panel, UNDO)
    rt.check(back == lit and pvs.FindSource(simple_name) is None, "Undo: %s" % status)
    rt.check(pvs.GetDisplayProperties(lit, view).Visibility == 1, "Undo shows the input again")
    back, status = press(panel, UNDO)
    back, status = press(panel, UNDO)
    rt.check(back == ldi and len([s for s in pvs.GetSources().values() if s.GetXMLName() == "LDIExplorer"]) == 0,
             "three undos leave only the reader")
    back, status = press(panel, UNDO)
    rt.check(back == ldi and "disabled" in status, "Undo on the reader does nothing: %s" % status)

    # 7. Most persistent N.
    panel.MostPersistentCount = 4
    top, status = press(panel, MOST_PERSISTENT)
    rt.check(top.SelectionMode == "Most Persistent" and top.SelectionCount == 4
             and top.Action == "Simplify to Selected", "Most persistent: %s" % status)
    top_rows, _ = check_rows_match(panel, top, "most persistent")
    rt.check(0 < len(top_rows["ids"]) <= 4, "at most 4 branches: %s" % top_rows["ids"])

    # 8. Picking with ParaView's selection: a point of the explorer's picture
    # lists every fragment under that pixel, front to back.
    result["picked"] = check_picking(panel, top)
    result["window"] = grab_window(os.path.join(rt.WORK_DIR, "gui_ldi_picking.png"))

    pvs.ResetCamera(view)
    png = os.path.join(rt.WORK_DIR, "gui_ldi_panel.png")
    pvs.SaveScreenshot(png, view, ImageResolution=[320, 240])
    result.update({"ok": True, "branches": n, "swatch_error": swatch_error, "statuses": log, "screenshot": png})
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
    result["statuses"] = log
os.makedirs(rt.WORK_DIR, exist_ok=True)
with open(os.path.join(rt.WORK_DIR, "gui_ldi_panel.json"), "w") as f:
    json.dump(result, f)
