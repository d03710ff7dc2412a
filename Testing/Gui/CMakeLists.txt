# Tests of the plugins' Qt widgets in ParaView's own application core (no
# window shown; run under Xvfb like the GUI tests).
find_package(Qt5 REQUIRED COMPONENTS Widgets)
add_executable(raysuite_test_camera_from_active_view TestCameraFromActiveView.cxx)
target_link_libraries(raysuite_test_camera_from_active_view PRIVATE
  ParaView::pqApplicationComponents ParaView::pqComponents ParaView::pqCore ParaView::RemotingServerManager
  Qt5::Widgets)
raysuite_target_warnings(raysuite_test_camera_from_active_view)
