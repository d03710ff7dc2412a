# VTK-free layered depth image (LDI) bundle format (thesis 4.6): data model,
# HDF5 writer and reader, normal encoding, Cinema index. Unit tested in
# Testing/Core/LdiFormat; the ContourTreeDepthImages reader is its VTK adapter.

# The HDF5 ParaView itself links: Debian's ParaView 5.11 uses the OpenMPI
# build (libhdf5_openmpi.so.103); a second HDF5 in one process would clash.
# VTK::hdf5 comes from FindHDF5, which takes h5cc (the serial build) first
# wherever libhdf5-dev is installed too (libnetcdf-dev and libgdal-dev pull
# it in) unless HDF5_PREFER_PARALLEL is set before find_package(ParaView).
# So VTK::hdf5 only when it is parallel, else the OpenMPI build through
# pkg-config. The test LdiFormat.SameHdf5AsParaView checks the outcome.
add_library(RaySuiteLdiHdf5 INTERFACE)
add_library(RaySuite::LdiHdf5 ALIAS RaySuiteLdiHdf5)
if(HDF5_IS_PARALLEL)
  target_link_libraries(RaySuiteLdiHdf5 INTERFACE VTK::hdf5)
  message(STATUS "RaySuite LDI format: HDF5 from VTK::hdf5 (parallel, as ParaView)")
else()
  pkg_check_modules(RAYSUITE_HDF5_OPENMPI QUIET IMPORTED_TARGET hdf5-openmpi)
  if(RAYSUITE_HDF5_OPENMPI_FOUND)
    target_link_libraries(RaySuiteLdiHdf5 INTERFACE PkgConfig::RAYSUITE_HDF5_OPENMPI MPI::MPI_C)
    message(STATUS "RaySuite LDI format: VTK::hdf5 is the serial HDF5, using the OpenMPI "
      "build ParaView links (pkg-config hdf5-openmpi ${RAYSUITE_HDF5_OPENMPI_VERSION})")
  else()
    target_link_libraries(RaySuiteLdiHdf5 INTERFACE VTK::hdf5)
    message(WARNING "RaySuite LDI format: VTK::hdf5 is a serial HDF5 and no hdf5-openmpi "
      "was found; if ParaView links a parallel HDF5, two will be loaded")
  endif()
endif()
# hdf5.h of a parallel build includes mpi.h: C only.
target_compile_definitions(RaySuiteLdiHdf5 INTERFACE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

add_library(RaySuiteLdiFormatCore STATIC
  Hdf5Io.cpp
  LdiBundle.cpp
  LdiBundleReader.cpp
  LdiBundleWriter.cpp
  LdiCinemaIndex.cpp
  LdiFragmentCoding.cpp)
add_library(RaySuite::LdiFormatCore ALIAS RaySuiteLdiFormatCore)
target_include_directories(RaySuiteLdiFormatCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
# Public headers do not include hdf5.h (except Hdf5*.h, for tests and tools).
# Threads: version 2's fragment coding works on bands of rows in parallel.
find_package(Threads REQUIRED)
target_link_libraries(RaySuiteLdiFormatCore PRIVATE RaySuite::LdiHdf5 Threads::Threads)
# A view's camera is the ray casters' PixelCamera (LdiBundle.h).
target_link_libraries(RaySuiteLdiFormatCore PUBLIC RaySuite::CameraCore)
target_compile_definitions(RaySuiteLdiFormatCore PRIVATE RAYSUITE_VERSION="${PROJECT_VERSION}")
set_target_properties(RaySuiteLdiFormatCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteLdiFormatCore)
