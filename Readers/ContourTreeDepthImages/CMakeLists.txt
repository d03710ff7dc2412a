# VTK adapters of the layered depth image bundle: reader and explorer (the
# format lives in Core/, built by the top level with its unit tests).
vtk_module_add_module(RaySuite::ContourTreeDepthImagesReaders
  CLASSES
    vtkContourTreeDepthImageReader
    vtkLayeredDepthImageExplorer
    vtkLdiBranchTable
  PRIVATE_CLASSES
    vtkLayeredDepthImageData)
vtk_module_link(RaySuite::ContourTreeDepthImagesReaders PRIVATE RaySuite::LdiViewCore RaySuite::LdiFormatCore)
vtk_module_compile_options(RaySuite::ContourTreeDepthImagesReaders PRIVATE -Wall -Wextra -Wshadow=local)
