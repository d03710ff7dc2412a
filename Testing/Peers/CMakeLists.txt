# Peers: other people's implementations, built here to validate and time ours.

# VTK-m's contour tree (vtkm::worklet::ContourTreeAugmented) is header-only.
# Debian builds ParaView's VTK-m libraries -O0; this executable compiles the
# worklet itself, always at -O3, and only links vtkm_cont (array handles,
# device tracker, logging) from ParaView's VTK-m. The targets come from
# find_package(ParaView): VTK's config imports VTK-m's (vtkm_cont, ...).
if(NOT TARGET vtkm_cont)
  message(FATAL_ERROR "RaySuite peers: ParaView's VTK-m target vtkm_cont was not found")
endif()
add_executable(raysuite_vtkm_contour_tree VtkmContourTree.cpp)
target_link_libraries(raysuite_vtkm_contour_tree PRIVATE vtkm_cont)
# Last on the command line, so it wins over a build type's -O0/-O2.
target_compile_options(raysuite_vtkm_contour_tree PRIVATE -O3)
target_compile_definitions(raysuite_vtkm_contour_tree PRIVATE NDEBUG)
raysuite_target_warnings(raysuite_vtkm_contour_tree)

add_test(NAME peer.VtkmContourTree.Sanity
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_vtkm_contour_tree_sanity.py"
    "$<TARGET_FILE:raysuite_vtkm_contour_tree>"
    "${CMAKE_CURRENT_BINARY_DIR}/work/peer.VtkmContourTree.Sanity")
set_tests_properties(peer.VtkmContourTree.Sanity PROPERTIES
  LABELS core
  TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/../Python")

# Our contour tree and branch decomposition against VTK-m's on the same fields.
add_test(NAME peer.ContourTreeMatchesVtkm
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/Testing/Python/test_contour_tree_vs_vtkm.py"
    "$<TARGET_FILE:raysuite_contour_tree>" "$<TARGET_FILE:raysuite_vtkm_contour_tree>"
    "${CMAKE_CURRENT_BINARY_DIR}/work/peer.ContourTreeMatchesVtkm")
set_tests_properties(peer.ContourTreeMatchesVtkm PROPERTIES
  LABELS core
  TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/Testing/Python")
