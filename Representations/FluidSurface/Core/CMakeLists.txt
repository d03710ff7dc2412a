# VTK-free ray casting of FluidSurface kernels with Embree (unit tested in
# Testing/Core); the Fluid Surface representation is its VTK adapter.
add_library(RaySuiteFluidSurfaceRenderingCore STATIC
  CandidateColumns.cpp
  DomainKernels.cpp
  FluidSurfaceRayCaster.cpp
  OccluderGrid.cpp
  ScreenTileBins.cpp
  SurfaceImageRenderer.cpp
  TransparentBands.cpp)
add_library(RaySuite::FluidSurfaceRenderingCore ALIAS RaySuiteFluidSurfaceRenderingCore)
target_include_directories(RaySuiteFluidSurfaceRenderingCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(RaySuiteFluidSurfaceRenderingCore PUBLIC RaySuite::FluidSurfaceCore embree TBB::tbb PRIVATE Eigen3::Eigen RaySuite::CameraCore)
set_target_properties(RaySuiteFluidSurfaceRenderingCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteFluidSurfaceRenderingCore)
