# The Fluid Surface cores (neighbourhoods, kernels, ray caster): GoogleTest.
add_executable(RaySuiteFluidSurfaceTests
  TestAnisotropicKernels.cpp
  TestCandidateColumns.cpp
  TestFluidSurfaceRayCaster.cpp
  TestHashGrid.cpp
  TestOccluderGrid.cpp
  TestOrderStatistics.cpp
  TestParticleNeighborhoods.cpp
  TestScreenTileBins.cpp
  TestSortLastDomains.cpp)
target_link_libraries(RaySuiteFluidSurfaceTests PRIVATE RaySuite::FluidSurfaceCore RaySuite::FluidSurfaceRenderingCore Eigen3::Eigen GTest::gtest_main)
raysuite_target_warnings(RaySuiteFluidSurfaceTests)
include(GoogleTest)
gtest_discover_tests(RaySuiteFluidSurfaceTests PROPERTIES LABELS "core")

add_executable(RaySuiteContourTreeTests TestContourTree.cpp TestLayeredDepthRenderer.cpp
  TestDistributedDepthImages.cpp)
target_link_libraries(RaySuiteContourTreeTests PRIVATE RaySuite::ContourTreeCore GTest::gtest_main)
# The distributed contour tree, its blocks run as threads.
target_sources(RaySuiteContourTreeTests PRIVATE TestBlockContourTree.cpp)
raysuite_target_warnings(RaySuiteContourTreeTests)
gtest_discover_tests(RaySuiteContourTreeTests PROPERTIES LABELS "core")

add_executable(RaySuiteTaskVolumeTests TestTaskVolume.cpp)
target_link_libraries(RaySuiteTaskVolumeTests PRIVATE RaySuite::TaskVolumeCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteTaskVolumeTests)
gtest_discover_tests(RaySuiteTaskVolumeTests PROPERTIES LABELS "core")
add_subdirectory(Hdf5)
add_subdirectory(LdiFormat)

# The same renderer over MPI ranks, each holding a piece of the volume.
add_executable(RaySuiteTaskVolumeRankTests TestTaskVolumeRanks.cpp)
target_link_libraries(RaySuiteTaskVolumeRankTests PRIVATE RaySuite::TaskVolumeCore GTest::gtest)
raysuite_target_warnings(RaySuiteTaskVolumeRankTests)
foreach(ranks 2 3)
  add_test(NAME mpi.TaskVolumeCore.${ranks}Ranks
    COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks}
      $<TARGET_FILE:RaySuiteTaskVolumeRankTests>)
  set_tests_properties(mpi.TaskVolumeCore.${ranks}Ranks PROPERTIES LABELS "mpi" TIMEOUT 300 RESOURCE_LOCK display)
endforeach()

add_executable(RaySuiteVideoTests TestVideoCodec.cpp TestVideoHardening.cpp TestVideoProtocol.cpp TestVideoProtocolWire.cpp
  TestVideoStreaming.cpp TestVideoTileDelivery.cpp)
target_link_libraries(RaySuiteVideoTests PRIVATE RaySuite::VideoCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteVideoTests)
gtest_discover_tests(RaySuiteVideoTests PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 30)

# Task Volume against a plain reference ray caster written in the test from
# the equations (no code shared with BlockRayCaster), with negative controls.
add_executable(RaySuiteTaskVolumeOracleTests TestTaskVolumeOracle.cpp)
target_link_libraries(RaySuiteTaskVolumeOracleTests PRIVATE RaySuite::TaskVolumeCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteTaskVolumeOracleTests)
gtest_discover_tests(RaySuiteTaskVolumeOracleTests PROPERTIES LABELS "core")

# Fluid Surface against closed forms: P, sphere and ellipsoid hits and
# normals, G of a line and a plane (issue 22).
add_executable(RaySuiteFluidSurfaceClosedFormTests TestFluidKernelClosedForms.cpp)
target_link_libraries(RaySuiteFluidSurfaceClosedFormTests PRIVATE RaySuite::FluidSurfaceCore RaySuite::FluidSurfaceRenderingCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteFluidSurfaceClosedFormTests)
gtest_discover_tests(RaySuiteFluidSurfaceClosedFormTests PROPERTIES LABELS "core")

# SSIM and PSNR against their definitions computed plainly in the test, and
# the tool test_ssim_reference.py runs to hold the Python SSIM against them.
add_executable(RaySuiteImageQualityTests TestImageQualityReference.cpp)
target_link_libraries(RaySuiteImageQualityTests PRIVATE RaySuite::VideoCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteImageQualityTests)
gtest_discover_tests(RaySuiteImageQualityTests PROPERTIES LABELS "core")
add_executable(raysuite_image_quality ImageQualityTool.cpp)
target_link_libraries(raysuite_image_quality PRIVATE RaySuite::VideoCore)
raysuite_target_warnings(raysuite_image_quality)

# LayeredDepthCompositor against hand-computed fragments and a brute-force
# per-pixel sort and blend, with negative controls.
add_executable(RaySuiteLayeredDepthCompositorTests TestLayeredDepthCompositor.cpp)
target_link_libraries(RaySuiteLayeredDepthCompositorTests PRIVATE RaySuite::LdiViewCore GTest::gtest_main)
raysuite_target_warnings(RaySuiteLayeredDepthCompositorTests)
gtest_discover_tests(RaySuiteLayeredDepthCompositorTests PROPERTIES LABELS "core")

# The ray casters' camera conventions (Representations/Common/Core/PixelCamera.h)
# against vtkCamera's own matrices, and the mappers' conversion.
add_executable(RaySuitePixelCameraTests TestPixelCamera.cxx)
target_link_libraries(RaySuitePixelCameraTests PRIVATE RaySuite::CameraCore RaySuite::RepresentationsCommon
  VTK::RenderingCore GTest::gtest_main)
raysuite_target_warnings(RaySuitePixelCameraTests)
gtest_discover_tests(RaySuitePixelCameraTests PROPERTIES LABELS "core")
