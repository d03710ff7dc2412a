# Header-only helpers shared by the RaySuite representations' mappers.
add_library(RaySuiteRepresentationsCommon INTERFACE)
add_library(RaySuite::RepresentationsCommon ALIAS RaySuiteRepresentationsCommon)
target_include_directories(RaySuiteRepresentationsCommon INTERFACE "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
# The VTK camera conversion (RaySuiteVtkCamera.h) fills the cores' PixelCamera.
target_link_libraries(RaySuiteRepresentationsCommon INTERFACE RaySuite::CameraCore)
