"""pvbatch: renders a ParaView 1080p (or 4K) sequence (an orbit around
contours, a slice and an outline of the wavelet) to a raw RGBA file for the
video benchmark, and measures ParaView's own image compressors (LZ4, Squirt,
zlib) and JPEG on the same frames, in the same run.

    pvbatch video_frames_and_peers.py --output frames.rgba --width 1920 --height 1080 --frames 60 --json peers.json
"""
import argparse
import json
import statistics
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview.modules.vtkPVVTKExtensionsFiltersRendering import (vtkLZ4Compressor, vtkSquirtCompressor,
                                                                 vtkZlibImageCompressor)
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkJPEGWriter
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
from vtkmodules.util.numpy_support import vtk_to_numpy

parser = argparse.ArgumentParser()
parser.add_argument("--output", required=True)
parser.add_argument("--width", type=int, default=1920)
parser.add_argument("--height", type=int, default=1080)
parser.add_argument("--frames", type=int, default=60)
parser.add_argument("--json", required=True)
args = parser.parse_args()

view = CreateRenderView(ViewSize=[args.width, args.height])
view.UseFXAA = 0
view.OrientationAxesVisibility = 0
wavelet = Wavelet(WholeExtent=[-40, 40, -40, 40, -40, 40])
contours = Elevation(Input=Contour(Input=wavelet, ContourBy=["POINTS", "RTData"], Isosurfaces=[110, 170, 230]),
                     LowPoint=[-40, -40, -40], HighPoint=[40, 40, 40])
shown = Show(contours, view)
ColorBy(shown, ("POINTS", "Elevation"))
shown.Opacity = 0.85
plane = Slice(Input=wavelet)
plane.SliceType.Normal = [0, 0, 1]
sliced = Show(plane, view)
ColorBy(sliced, ("POINTS", "RTData"))
Show(Outline(Input=wavelet), view)
ResetCamera(view)
camera = GetActiveCamera()

grab = vtkWindowToImageFilter()
grab.SetInput(view.GetRenderWindow())
grab.SetInputBufferTypeToRGBA()
grab.ReadFrontBufferOff()
grab.ShouldRerenderOff()

peers = {"LZ4 (ParaView default, vtkLZ4Compressor 0 3)": (vtkLZ4Compressor, "vtkLZ4Compressor 0 3"),
         "LZ4 lossless (vtkLZ4Compressor 1 0)": (vtkLZ4Compressor, "vtkLZ4Compressor 1 0"),
         "Squirt (vtkSquirtCompressor 0 3)": (vtkSquirtCompressor, "vtkSquirtCompressor 0 3"),
         "zlib (vtkZlibImageCompressor 0 1 5)": (vtkZlibImageCompressor, "vtkZlibImageCompressor 0 1 5")}
results = {name: {"bytes": [], "ms": []} for name in peers}
results["JPEG quality 75 (vtkJPEGWriter)"] = {"bytes": [], "ms": []}
compressors = {}
for name, (kind, config) in peers.items():
    c = kind()
    c.RestoreConfiguration(config)
    compressors[name] = c

with open(args.output, "wb") as out:
    for f in range(args.frames):
        camera.Azimuth(360.0 / max(args.frames, 1) / 4)  # a quarter orbit over the sequence
        Render(view)
        grab.Modified()
        grab.Update()
        image = grab.GetOutput()
        pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(args.height, args.width, 4)[::-1]
        pixels = np.ascontiguousarray(pixels)
        pixels[:, :, 3] = 255
        out.write(pixels.tobytes())
        # ParaView's compressors see the same RGBA, bottom row first as in ParaView.
        array = numpy_to_vtk(pixels[::-1].reshape(-1, 4), deep=1)
        for name, c in compressors.items():
            c.SetImageResolution(args.width, args.height)
            c.SetInput(array)
            start = time.perf_counter()
            c.Compress()
            results[name]["ms"].append((time.perf_counter() - start) * 1e3)
            results[name]["bytes"].append(c.GetOutput().GetNumberOfTuples() * c.GetOutput().GetNumberOfComponents())
        data = vtkImageData()
        data.SetDimensions(args.width, args.height, 1)
        data.GetPointData().SetScalars(numpy_to_vtk(pixels[::-1, :, :3].reshape(-1, 3), deep=1))
        jpeg = vtkJPEGWriter()
        jpeg.WriteToMemoryOn()
        jpeg.SetQuality(75)
        jpeg.SetInputData(data)
        start = time.perf_counter()
        jpeg.Write()
        results["JPEG quality 75 (vtkJPEGWriter)"]["ms"].append((time.perf_counter() - start) * 1e3)
        results["JPEG quality 75 (vtkJPEGWriter)"]["bytes"].append(jpeg.GetResult().GetNumberOfTuples())

summary = {name: {"bytes_per_frame_median": statistics.median(r["bytes"]), "compress_ms_median": statistics.median(r["ms"])}
           for name, r in results.items()}
with open(args.json, "w") as f:
    json.dump({"width": args.width, "height": args.height, "frames": args.frames, "peers": summary}, f, indent=1)
print(json.dumps(summary, indent=1))
