# ctest LdiFormat.h5dump: a bundle written by RaySuiteLdiWriteExample is
# plain HDF5 that h5dump reads, with the documented names, attributes
# (version 2's prediction and order included) and filters.
# Arguments: -DWRITER=<example writer> -DDIRECTORY=<scratch directory>
cmake_minimum_required(VERSION 3.16)
find_program(H5DUMP h5dump)
if(NOT H5DUMP)
  # raysuite.sh installs hdf5-tools: a missing h5dump is a broken setup.
  message(FATAL_ERROR "h5dump not found: install the Debian package hdf5-tools (./raysuite.sh deps)")
endif()
file(REMOVE_RECURSE "${DIRECTORY}")
execute_process(COMMAND "${WRITER}" "${DIRECTORY}" RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "${WRITER} failed: ${result}")
endif()
execute_process(COMMAND "${H5DUMP}" -H -p "${DIRECTORY}/example.h5"
  RESULT_VARIABLE result OUTPUT_VARIABLE dump ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "h5dump failed (${result}): ${errors}")
endif()
foreach(expected
    "ATTRIBUTE \"raysuite_ldi_format_version\"" "ATTRIBUTE \"creator\""
    "GROUP \"timesteps\"" "GROUP \"000000\"" "GROUP \"000001\"" "ATTRIBUTE \"time\""
    "GROUP \"branches\"" "DATASET \"id\"" "DATASET \"parent\"" "ATTRIBUTE \"value_offset\""
    "DATASET \"saddle_vertex\"" "DATASET \"extremum_vertex\"" "DATASET \"saddle_value\""
    "DATASET \"extremum_value\"" "DATASET \"persistence\"" "DATASET \"volume\"" "DATASET \"depth\""
    "GROUP \"views\"" "ATTRIBUTE \"position\"" "ATTRIBUTE \"focal_point\"" "ATTRIBUTE \"view_up\""
    "ATTRIBUTE \"view_angle\"" "ATTRIBUTE \"parallel\"" "ATTRIBUTE \"parallel_scale\""
    "ATTRIBUTE \"near\"" "ATTRIBUTE \"far\"" "ATTRIBUTE \"width\"" "ATTRIBUTE \"height\""
    "DATASET \"counts\"" "ATTRIBUTE \"encoding\"" "DATASET \"branch_ids\"" "DATASET \"normals\""
    "ATTRIBUTE \"prediction\"" "ATTRIBUTE \"order\""
    "DATASET \"scalars\"" "H5T_STD_U8LE" "H5T_STD_U16LE" "H5T_IEEE_F32LE" "CHUNKED"
    "SHUFFLE" "DEFLATE" "LEVEL 6" "CHECKSUM FLETCHER32")
  string(FIND "${dump}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "h5dump -H -p of the example bundle lacks '${expected}':\n${dump}")
  endif()
endforeach()
file(READ "${DIRECTORY}/data.csv" csv)
if(NOT csv MATCHES "^time,timestep,view,phi,theta,FILE\n0,0,0,[^\n]*,example.h5\n")
  message(FATAL_ERROR "unexpected data.csv:\n${csv}")
endif()
file(REMOVE_RECURSE "${DIRECTORY}")
message("h5dump shows every documented name")
