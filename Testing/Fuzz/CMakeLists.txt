# The protocol parser under libFuzzer. libFuzzer needs clang, the project
# builds with the default compiler: so the target is compiled by clang++
# directly, from the same sources, and runs for a bounded time in the tests.
find_program(RAYSUITE_CLANGXX NAMES clang++ clang++-14)
if(NOT RAYSUITE_CLANGXX)
  message(STATUS "RaySuite: clang++ not found, no protocol fuzzer")
  return()
endif()
set(core "${PROJECT_SOURCE_DIR}/Representations/VideoDelivery/Core")
set(fuzzer "${CMAKE_CURRENT_BINARY_DIR}/raysuite_fuzz_stream_protocol")
add_custom_command(OUTPUT "${fuzzer}"
  COMMAND "${RAYSUITE_CLANGXX}" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
    -I "${core}" "${CMAKE_CURRENT_SOURCE_DIR}/FuzzStreamProtocol.cpp" "${core}/MessageReader.cpp"
    "${core}/StreamProtocol.cpp" -o "${fuzzer}"
  DEPENDS FuzzStreamProtocol.cpp "${core}/MessageReader.cpp" "${core}/StreamProtocol.cpp"
    "${core}/MessageReader.h" "${core}/StreamProtocol.h"
  COMMENT "libFuzzer target of the stream protocol (clang++)")
add_custom_target(raysuite_fuzz_stream_protocol ALL DEPENDS "${fuzzer}")
set(corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus")
add_test(NAME fuzz.StreamProtocol
  COMMAND sh -c "rm -rf '${corpus}' && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.py' '${corpus}' && '${fuzzer}' -max_total_time=30 -seed=1 -rss_limit_mb=1024 -timeout=5 '${corpus}'")
set_tests_properties(fuzz.StreamProtocol PROPERTIES LABELS "fuzz" TIMEOUT 120)
