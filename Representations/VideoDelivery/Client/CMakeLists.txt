# raysuite-video-client: the native client (window with Qt, or headless).
add_library(RaySuiteVideoClientSession STATIC ClientSession.cpp PngFile.cpp)
target_include_directories(RaySuiteVideoClientSession PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(RaySuiteVideoClientSession PUBLIC RaySuite::VideoCore)
raysuite_target_warnings(RaySuiteVideoClientSession)

add_executable(raysuite-video-client VideoClientMain.cpp FrameAgreement.cpp)
# MPI: several client processes driving one tiled display (--mpi).
target_link_libraries(raysuite-video-client PRIVATE RaySuiteVideoClientSession MPI::MPI_C)
target_compile_definitions(raysuite-video-client PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
find_package(Qt5 COMPONENTS Widgets QUIET)
if(Qt5Widgets_FOUND)
  target_sources(raysuite-video-client PRIVATE VideoWindow.cpp)
  target_link_libraries(raysuite-video-client PRIVATE Qt5::Widgets)
  target_compile_definitions(raysuite-video-client PRIVATE RAYSUITE_VIDEO_CLIENT_WINDOW)
else()
  message(STATUS "RaySuite: Qt5 Widgets not found, raysuite-video-client is headless only")
endif()
raysuite_target_warnings(raysuite-video-client)
