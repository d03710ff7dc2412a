# ctest Hdf5.SameHdf5AsParaView, LdiFormat.SameHdf5AsParaView: RaySuite's
# HDF5 users (RaySuite::Hdf5 and the LDI format core through it) must load
# the HDF5 library that ParaView's own HDF5 users load (Debian: the OpenMPI
# build), never a second one (e.g. the serial build) next to it.
# Arguments: -DEXECUTABLE=<our test binary> -DPARAVIEW_LIBRARY=<a ParaView library using HDF5>
cmake_minimum_required(VERSION 3.16)
function(hdf5_libraries binary out)
  execute_process(COMMAND ldd "${binary}" RESULT_VARIABLE result OUTPUT_VARIABLE text)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "ldd ${binary} failed")
  endif()
  # Sonames only: the same library may show as /lib/... and /usr/lib/...
  string(REGEX MATCHALL "libhdf5[^ \t\n]*\\.so[^ \t\n]*" found "${text}")
  list(REMOVE_DUPLICATES found)
  set(${out} "${found}" PARENT_SCOPE)
endfunction()
hdf5_libraries("${EXECUTABLE}" ours)
hdf5_libraries("${PARAVIEW_LIBRARY}" theirs)
message("RaySuite tests (${EXECUTABLE}) load: ${ours}\nParaView (${PARAVIEW_LIBRARY}) loads: ${theirs}")
if(NOT ours)
  message(FATAL_ERROR "${EXECUTABLE} loads no HDF5 library")
endif()
foreach(library IN LISTS ours)
  if(NOT library IN_LIST theirs)
    message(FATAL_ERROR "${EXECUTABLE} loads ${library}, which ParaView does not")
  endif()
endforeach()
