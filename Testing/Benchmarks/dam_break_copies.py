"""Copies of the real dam-break frame tiled side by side (issue 23's real data
at scale), shared by anisotropic_kernels_real_pipeline.py and
fluid_surface_first_image_pipeline.py so that both measure the same set.

Positions only: the frame's 24,389 SPH particles (no velocity, no smoothing
length: a user who opens positions has nothing else), COPIES copies on a
grid in x and z, 5% apart. Runs inside pvbatch (VTK's Python modules).
"""
import math
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DAM_BREAK = os.path.join(os.path.dirname(os.path.dirname(HERE)), "Data", "Particles",
                         "dam_break_frame_23_24389_particles.vtk")


def tiled_polydata(copies):
    """vtkPolyData of COPIES copies of the dam break's points (no cells, no arrays)."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkIOLegacy import vtkGenericDataObjectReader
    from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
    reader = vtkGenericDataObjectReader()
    reader.SetFileName(DAM_BREAK)
    reader.Update()
    xyz = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
    step = (xyz.max(axis=0) - xyz.min(axis=0)) * 1.05
    columns = int(math.ceil(math.sqrt(copies)))
    parts = [xyz + np.array([(c % columns) * step[0], 0.0, (c // columns) * step[2]], dtype=xyz.dtype)
             for c in range(copies)]
    tiled = vtkPolyData()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(np.concatenate(parts)), deep=True))
    tiled.SetPoints(points)
    return tiled


def write_polydata(polydata, path):
    """Writes path atomically (a reader never sees half a file)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(path + ".part")
    writer.SetInputData(polydata)
    writer.SetDataModeToAppended()
    writer.EncodeAppendedDataOff()
    writer.Write()
    os.replace(path + ".part", path)
