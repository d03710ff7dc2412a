# VTK-free algorithms of FluidSurface (unit tested in Testing/Core).
add_library(RaySuiteFluidSurfaceCore STATIC
  AnisotropicKernels.cpp
  HashGrid.cpp
  KernelScalingFit.cpp
  OrderStatistics.cpp
  ParticleNeighborhoods.cpp
  SpatialPartition.cpp
  UnionFind.cpp)
add_library(RaySuite::FluidSurfaceCore ALIAS RaySuiteFluidSurfaceCore)
target_include_directories(RaySuiteFluidSurfaceCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(RaySuiteFluidSurfaceCore PUBLIC TBB::tbb PRIVATE Eigen3::Eigen)
# Linked into the plugin's shared module.
set_target_properties(RaySuiteFluidSurfaceCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteFluidSurfaceCore)
