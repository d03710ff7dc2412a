# The GUI's "LDI Branches" dock panel (Qt/), only where ParaView has its Qt
# GUI; pvbatch and pvserver never instantiate it.
set(ui_interfaces)
set(ui_sources)
set(ui_xml)
if(PARAVIEW_USE_QT)
  find_package(Qt5 REQUIRED COMPONENTS Widgets)
  set(CMAKE_AUTOMOC ON)
  paraview_plugin_add_dock_window(
    CLASS_NAME pqLdiBranchesPanel
    DOCK_AREA Right
    INTERFACES dock_interfaces
    SOURCES dock_sources)
  paraview_plugin_add_property_widget(
    KIND WIDGET
    TYPE "raysuite_camera_from_active_view"
    CLASS_NAME pqCameraFromActiveViewWidget
    INTERFACES camera_interfaces
    SOURCES camera_sources)
  list(APPEND ui_interfaces ${dock_interfaces} ${camera_interfaces})
  list(APPEND ui_sources ${camera_sources} Qt/pqCameraFromActiveViewWidget.cxx Qt/pqCameraFromActiveViewWidget.h)
  list(APPEND ui_sources ${dock_sources}
    Qt/pqLdiBranchesPanel.cxx
    Qt/pqLdiBranchesPanel.h
    Qt/pqLdiFetchToClient.cxx
    Qt/pqLdiFetchToClient.h
    Qt/pqLdiPickedFragments.cxx
    Qt/pqLdiPickedFragments.h)
  # The panel's state proxy (a NullProxy: no VTK object anywhere).
  list(APPEND ui_xml Qt/LdiBranchesPanel.xml)
endif()

paraview_add_plugin(RaySuiteContourTreeDepthImages
  VERSION "${PROJECT_VERSION}"
  UI_INTERFACES ${ui_interfaces}
  SOURCES ${ui_sources}
  MODULES RaySuite::ContourTreeDepthImages RaySuite::ContourTreeDepthImagesReaders
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/ContourTreeDepthImages/vtk.module"
    "${PROJECT_SOURCE_DIR}/Readers/ContourTreeDepthImages/vtk.module"
  SERVER_MANAGER_XML ContourTreeDepthImages.xml ${ui_xml})

if(PARAVIEW_USE_QT)
  target_include_directories(RaySuiteContourTreeDepthImages PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Qt")
  target_link_libraries(RaySuiteContourTreeDepthImages PRIVATE
    ParaView::pqApplicationComponents ParaView::pqComponents ParaView::pqCore
    ParaView::RemotingServerManager ParaView::RemotingViews
    RaySuite::ContourTreeDepthImagesReaders Qt5::Widgets)
  # Warnings for the panel's own code, not for the generated plugin sources.
  set_source_files_properties(Qt/pqLdiBranchesPanel.cxx Qt/pqLdiFetchToClient.cxx Qt/pqLdiPickedFragments.cxx
    Qt/pqCameraFromActiveViewWidget.cxx PROPERTIES
    COMPILE_OPTIONS "-Wall;-Wextra;-Wshadow=local")
endif()
