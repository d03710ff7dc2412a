# VTK adapters of the ContourTreeDepthImages cores (Core/ is built by the top
# level so that its unit tests do not depend on VTK).
vtk_module_add_module(RaySuite::ContourTreeDepthImages
  CLASSES
    vtkContourTreeDepthImageWriter
    vtkContourTreeSegmentation
  PRIVATE_CLASSES
    vtkContourTreeFieldData
    vtkControllerBlockExchange
  PRIVATE_HEADERS
    vtkArrayColumn.h)
vtk_module_link(RaySuite::ContourTreeDepthImages PRIVATE RaySuite::ContourTreeCore)
vtk_module_compile_options(RaySuite::ContourTreeDepthImages PRIVATE -Wall -Wextra -Wshadow=local)
