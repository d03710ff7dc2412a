# VTK adapters of the VideoDelivery core (Core/ and Client/ are built by the
# top level).
vtk_module_add_module(RaySuite::VideoDelivery
  CLASSES
    vtkVideoImageCompressor
    vtkVideoRenderView
    vtkVideoStreamServer
  # Not wrapped: used by vtkVideoStreamServer only.
  PRIVATE_CLASSES
    vtkVideoTileCompositePass)
# IceT's own API (icetAddTile, ICET_BYTES_SENT) for the tiles composited
# straight onto the ranks that stream them.
vtk_module_link(RaySuite::VideoDelivery PRIVATE RaySuite::VideoCore ParaView::icet)
# The browser page served by default (RAYSUITE_VIDEO_WEB_ROOT or the
# WebRoot property override it).
vtk_module_definitions(RaySuite::VideoDelivery PRIVATE
  "RAYSUITE_VIDEO_WEB_ROOT=\"${CMAKE_CURRENT_SOURCE_DIR}/Web\"")
vtk_module_compile_options(RaySuite::VideoDelivery PRIVATE -Wall -Wextra -Wshadow=local)
