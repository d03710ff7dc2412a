paraview_add_plugin(RaySuiteVideoDelivery
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  XML_DOCUMENTATION OFF
  MODULES RaySuite::VideoDelivery
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Representations/VideoDelivery/vtk.module"
  SERVER_MANAGER_XML VideoDelivery.xml
  PYTHON_MODULES raysuite_video.py)
