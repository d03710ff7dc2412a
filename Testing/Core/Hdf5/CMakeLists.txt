# The shared HDF5 helpers (Readers/Common/Core): the process's one lock
# under threads, handles, the quiet error scope.
add_executable(RaySuiteHdf5Tests TestHdf5Concurrency.cpp)
target_link_libraries(RaySuiteHdf5Tests PRIVATE RaySuite::Hdf5 GTest::gtest_main)
raysuite_target_warnings(RaySuiteHdf5Tests)
include(GoogleTest)
gtest_discover_tests(RaySuiteHdf5Tests PROPERTIES LABELS "core")

# ctest <name>: the target loads the HDF5 ParaView loads, no second one
# (LdiFormat/ uses it too).
function(raysuite_add_same_hdf5_test name target)
  if(TARGET VTK::IOHDF)
    add_test(NAME ${name}
      COMMAND "${CMAKE_COMMAND}" "-DEXECUTABLE=$<TARGET_FILE:${target}>"
        "-DPARAVIEW_LIBRARY=$<TARGET_FILE:VTK::IOHDF>"
        -P "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/CheckSameHdf5.cmake")
    set_tests_properties(${name} PROPERTIES LABELS "core")
  endif()
endfunction()
raysuite_add_same_hdf5_test(Hdf5.SameHdf5AsParaView RaySuiteHdf5Tests)
