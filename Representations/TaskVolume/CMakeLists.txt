# VTK adapters of the TaskVolume core (Core/ is built by the top level).
vtk_module_add_module(RaySuite::TaskVolumeRendering
  CLASSES
    vtkTaskVolumeBrickReader
    vtkTaskVolumeBrickWriter
    vtkTaskVolumeFrameCounters
    vtkTaskVolumeMapper
    vtkTaskVolumeRepresentation)
vtk_module_link(RaySuite::TaskVolumeRendering PRIVATE RaySuite::TaskVolumeCore RaySuite::RepresentationsCommon)
vtk_module_compile_options(RaySuite::TaskVolumeRendering PRIVATE -Wall -Wextra -Wshadow=local)
