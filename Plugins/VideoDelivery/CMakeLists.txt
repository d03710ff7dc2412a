# The GUI's "Video Streaming" toolbar (Qt/), only where ParaView has its Qt
# GUI; pvbatch and pvserver never instantiate it.
set(ui_interfaces)
set(ui_sources)
set(ui_xml)
if(PARAVIEW_USE_QT)
  find_package(Qt5 REQUIRED COMPONENTS Widgets)
  set(CMAKE_AUTOMOC ON)
  paraview_plugin_add_toolbar(
    CLASS_NAME pqVideoStreamToolbar
    INTERFACES toolbar_interfaces
    SOURCES toolbar_sources)
  list(APPEND ui_interfaces ${toolbar_interfaces})
  list(APPEND ui_sources ${toolbar_sources} Qt/pqVideoStreamToolbar.cxx Qt/pqVideoStreamToolbar.h)
  # The toolbar's state proxy (a NullProxy: no VTK object anywhere).
  list(APPEND ui_xml Qt/VideoStreamToolbar.xml)
endif()

paraview_add_plugin(RaySuiteVideoDelivery
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  XML_DOCUMENTATION OFF
  UI_INTERFACES ${ui_interfaces}
  SOURCES ${ui_sources}
  MODULES RaySuite::VideoDelivery
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Representations/VideoDelivery/vtk.module"
  SERVER_MANAGER_XML VideoDelivery.xml ${ui_xml}
  PYTHON_MODULES raysuite_video.py)

if(PARAVIEW_USE_QT)
  target_include_directories(RaySuiteVideoDelivery PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Qt")
  target_link_libraries(RaySuiteVideoDelivery PRIVATE
    ParaView::pqApplicationComponents ParaView::pqComponents ParaView::pqCore
    ParaView::RemotingServerManager VTK::PythonInterpreter Qt5::Widgets)
  set_source_files_properties(Qt/pqVideoStreamToolbar.cxx PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow=local")
endif()
