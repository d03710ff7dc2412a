paraview_add_plugin(RaySuiteTaskVolume
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_CLIENT
  # Only a representation: no filter or source pages for ParaView's help.
  XML_DOCUMENTATION OFF
  MODULES RaySuite::TaskVolumeRendering
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Representations/TaskVolume/vtk.module"
  SERVER_MANAGER_XML TaskVolumeRepresentation.xml)
