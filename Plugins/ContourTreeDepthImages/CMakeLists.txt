paraview_add_plugin(RaySuiteContourTreeDepthImages
  VERSION "${PROJECT_VERSION}"
  MODULES RaySuite::ContourTreeDepthImages RaySuite::ContourTreeDepthImagesReaders
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/ContourTreeDepthImages/vtk.module"
    "${PROJECT_SOURCE_DIR}/Readers/ContourTreeDepthImages/vtk.module"
  SERVER_MANAGER_XML ContourTreeDepthImages.xml)
