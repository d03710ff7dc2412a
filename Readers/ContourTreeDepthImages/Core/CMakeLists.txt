# VTK-free layered depth image (LDI) bundle format (thesis 4.6): data model,
# HDF5 writer and reader, normal encoding, Cinema index. Unit tested in
# Testing/Core/LdiFormat; the ContourTreeDepthImages reader is its VTK adapter.
# HDF5 through RaySuite::Hdf5 (Readers/Common/Core: the library, the lock).
add_library(RaySuiteLdiFormatCore STATIC
  LdiBundle.cpp
  LdiBundleReader.cpp
  LdiBundleWriter.cpp
  LdiCinemaIndex.cpp
  LdiFragmentCoding.cpp)
add_library(RaySuite::LdiFormatCore ALIAS RaySuiteLdiFormatCore)
target_include_directories(RaySuiteLdiFormatCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
# Public headers do not include hdf5.h.
# Threads: version 2's fragment coding works on bands of rows in parallel.
find_package(Threads REQUIRED)
target_link_libraries(RaySuiteLdiFormatCore PRIVATE RaySuite::Hdf5 Threads::Threads)
# A view's camera is the ray casters' PixelCamera (LdiBundle.h).
target_link_libraries(RaySuiteLdiFormatCore PUBLIC RaySuite::CameraCore)
target_compile_definitions(RaySuiteLdiFormatCore PRIVATE RAYSUITE_VERSION="${PROJECT_VERSION}")
set_target_properties(RaySuiteLdiFormatCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteLdiFormatCore)

# What a viewer does with a stored bundle (thesis 4.4-4.5, viewer side):
# branch selection, fragments remapped to the kept branches, compositing.
# The reader and explorer use it; so does the segmentation filter's core
# (branch selection), which depends on this side and never the reverse.
add_library(RaySuiteLdiViewCore STATIC
  BranchSimplification.cpp
  FragmentRemapping.cpp
  LayeredDepthCompositor.cpp)
add_library(RaySuite::LdiViewCore ALIAS RaySuiteLdiViewCore)
target_include_directories(RaySuiteLdiViewCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(RaySuiteLdiViewCore PUBLIC TBB::tbb RaySuite::LdiFormatCore)
set_target_properties(RaySuiteLdiViewCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteLdiViewCore)
