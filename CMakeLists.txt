cmake_minimum_required(VERSION 3.16)
# C as well: ParaView's CMake configuration try-compiles C code.
project(RaySuite VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ParaView loads plugins as shared libraries.
set(BUILD_SHARED_LIBS ON)
option(RAYSUITE_BUILD_TESTING "Build RaySuite's tests" ON)
option(RAYSUITE_BUILD_BENCHMARKS "Build RaySuite's benchmarks" ON)

# Warnings for our own targets only (ParaView's headers are system headers).
function(raysuite_target_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow=local>)
endfunction()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

# ---- dependencies (Debian bookworm packages, see README) ------------------
# ParaView links the OpenMPI HDF5; without this FindHDF5 takes the serial
# h5cc first wherever libhdf5-dev is installed too (netcdf and gdal pull it).
set(HDF5_PREFER_PARALLEL ON)
find_package(ParaView 5.11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
# The MPI ParaView runs on (OpenMPI): TaskVolume's core talks it directly.
find_package(MPI REQUIRED COMPONENTS C)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The HDF5 that ParaView itself links (Debian: the OpenMPI build); a second
# HDF5 in one process would clash.
if(NOT TARGET VTK::hdf5)
  find_package(VTK REQUIRED COMPONENTS hdf5)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET
  libavcodec libavformat libavutil libswscale)
# libyuv (Debian's libyuv-dev, no pkg-config file): the RGBA <-> YUV
# conversions of VideoDelivery.
find_path(LIBYUV_INCLUDE_DIR libyuv.h REQUIRED)
find_library(LIBYUV_LIBRARY yuv REQUIRED)
add_library(RaySuite::libyuv UNKNOWN IMPORTED)
set_target_properties(RaySuite::libyuv PROPERTIES IMPORTED_LOCATION "${LIBYUV_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${LIBYUV_INCLUDE_DIR}")
if(RAYSUITE_BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
if(RAYSUITE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
message(STATUS "RaySuite: ParaView ${ParaView_VERSION}, Embree ${embree_VERSION}, "
  "TBB ${TBB_VERSION}, libavcodec ${FFMPEG_libavcodec_VERSION}")

# ---- VTK-free cores ---------------------------------------------------------
add_subdirectory(Representations/Common/Core)
add_subdirectory(Readers/Common/Core)
add_subdirectory(Readers/ContourTreeDepthImages/Core)
add_subdirectory(Filters/FluidSurface/Core)
add_subdirectory(Filters/ContourTreeDepthImages/Core)
add_subdirectory(Representations/FluidSurface/Core)
add_subdirectory(Representations/TaskVolume/Core)
add_subdirectory(Representations/VideoDelivery/Core)
add_subdirectory(Representations/VideoDelivery/Client)
add_subdirectory(Representations/Common)

# ---- ParaView plugins: all land in one folder, for PV_PLUGIN_PATH -----------
set(RAYSUITE_PLUGIN_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins")
paraview_plugin_scan(
  PLUGIN_FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/Plugins/FluidSurface/paraview.plugin"
    "${CMAKE_CURRENT_SOURCE_DIR}/Plugins/ContourTreeDepthImages/paraview.plugin"
    "${CMAKE_CURRENT_SOURCE_DIR}/Plugins/TaskVolume/paraview.plugin"
    "${CMAKE_CURRENT_SOURCE_DIR}/Plugins/VideoDelivery/paraview.plugin"
  ENABLE_BY_DEFAULT ON
  PROVIDES_PLUGINS raysuite_plugins)
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${RAYSUITE_PLUGIN_SUBDIRECTORY}"
  PLUGINS_FILE_NAME "RaySuite.plugins.xml"
  PLUGINS ${raysuite_plugins})
set(RAYSUITE_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${RAYSUITE_PLUGIN_SUBDIRECTORY}")

add_subdirectory(Data)
add_subdirectory(Examples/Catalyst)
if(RAYSUITE_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()
