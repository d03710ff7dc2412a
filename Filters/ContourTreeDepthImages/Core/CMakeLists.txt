# VTK-free algorithms of ContourTreeDepthImages (unit tested in Testing/Core),
# callable from simulation code in situ.
add_library(RaySuiteContourTreeCore STATIC
  BlockOwnership.cpp
  BranchDecomposition.cpp
  BlockContourTree.cpp
  BoundaryTrees.cpp
  ContourTree.cpp
  ContourTreeSegmentation.cpp
  DepthImageScene.cpp
  FragmentMerge.cpp
  FragmentPacking.cpp
  LayeredDepthRenderer.cpp
  MergeTree.cpp
  MonotonePathLocator.cpp)
add_library(RaySuite::ContourTreeCore ALIAS RaySuiteContourTreeCore)
target_include_directories(RaySuiteContourTreeCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
# The renderer fills the bundle format's View (RaySuite::LdiFormatCore); the
# segmentation selects branches with the viewer side's BranchSimplification
# (RaySuite::LdiViewCore). Filters use the readers' cores, never the reverse.
target_link_libraries(RaySuiteContourTreeCore PUBLIC TBB::tbb RaySuite::LdiFormatCore RaySuite::LdiViewCore)
set_target_properties(RaySuiteContourTreeCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteContourTreeCore)

# Command-line front end: contour tree of a raw volume as JSON (tests, benchmarks).
add_executable(raysuite_contour_tree ContourTreeTool.cpp)
target_link_libraries(raysuite_contour_tree PRIVATE RaySuiteContourTreeCore)
raysuite_target_warnings(raysuite_contour_tree)
