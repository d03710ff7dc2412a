# Unit tests of the LDI bundle format core (Readers/ContourTreeDepthImages/Core).
add_executable(RaySuiteLdiFormatTests
  TestLdiCinemaIndex.cpp
  TestLdiCorruption.cpp
  TestLdiFragmentCoding.cpp
  TestLdiNormalEncoding.cpp
  TestLdiOnDiskTypes.cpp
  TestLdiRoundTrip.cpp
  TestLdiVersions.cpp)
# Data/: bundles of the version 1 writer, which the reader must keep reading.
target_compile_definitions(RaySuiteLdiFormatTests PRIVATE
  RAYSUITE_LDI_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/Data")
# The tests inspect and break files with the HDF5 C API: the same HDF5.
target_link_libraries(RaySuiteLdiFormatTests PRIVATE
  RaySuite::LdiFormatCore RaySuite::Hdf5 GTest::gmock GTest::gtest_main)
raysuite_target_warnings(RaySuiteLdiFormatTests)
include(GoogleTest)
gtest_discover_tests(RaySuiteLdiFormatTests PROPERTIES LABELS "core")

# A small example bundle, for h5dump and as the writer's usage example.
add_executable(RaySuiteLdiWriteExample LdiWriteExample.cpp)
target_link_libraries(RaySuiteLdiWriteExample PRIVATE RaySuite::LdiFormatCore)
raysuite_target_warnings(RaySuiteLdiWriteExample)
add_dependencies(RaySuiteLdiFormatTests RaySuiteLdiWriteExample)

add_test(NAME LdiFormat.h5dump
  COMMAND "${CMAKE_COMMAND}" "-DWRITER=$<TARGET_FILE:RaySuiteLdiWriteExample>"
    "-DDIRECTORY=${CMAKE_CURRENT_BINARY_DIR}/h5dump-example"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckH5dump.cmake")
set_tests_properties(LdiFormat.h5dump PROPERTIES LABELS "core")

raysuite_add_same_hdf5_test(LdiFormat.SameHdf5AsParaView RaySuiteLdiFormatTests)
