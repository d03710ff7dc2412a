add_executable(RaySuiteCoreTests
  TestAnisotropicKernels.cpp
  TestFluidSurfaceRayCaster.cpp
  TestHashGrid.cpp
  TestOrderStatistics.cpp
  TestParticleNeighborhoods.cpp)
target_link_libraries(RaySuiteCoreTests PRIVATE RaySuite::FluidSurfaceCore RaySuite::FluidSurfaceRenderingCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteCoreTests)
include(GoogleTest)
gtest_discover_tests(RaySuiteCoreTests PROPERTIES LABELS "core")

add_executable(RaySuiteContourTreeTests TestContourTree.cpp TestLayeredDepthRenderer.cpp)
target_link_libraries(RaySuiteContourTreeTests PRIVATE RaySuite::ContourTreeCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteContourTreeTests)
gtest_discover_tests(RaySuiteContourTreeTests PROPERTIES LABELS "core")

add_executable(RaySuiteTaskVolumeTests TestTaskVolume.cpp)
target_link_libraries(RaySuiteTaskVolumeTests PRIVATE RaySuite::TaskVolumeCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteTaskVolumeTests)
gtest_discover_tests(RaySuiteTaskVolumeTests PROPERTIES LABELS "core")
add_subdirectory(LdiFormat)
