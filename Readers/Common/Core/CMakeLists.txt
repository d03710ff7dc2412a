# What RaySuite's file formats share: the HDF5 library ParaView links, the
# one lock around every HDF5 call (Hdf5Lock.h), RAII handles, the quiet
# error scope and checked read/write helpers (namespace raysuite::hdf5).
# Used by the LDI bundle format (Readers/ContourTreeDepthImages/Core) and
# Task Volume's brick files (Representations/TaskVolume/Core). Tested in
# Testing/Core/Hdf5.

# The HDF5 ParaView itself links: Debian's ParaView 5.11 uses the OpenMPI
# build (libhdf5_openmpi.so.103); a second HDF5 in one process would clash.
# VTK::hdf5 comes from FindHDF5, which takes h5cc (the serial build) first
# wherever libhdf5-dev is installed too (libnetcdf-dev and libgdal-dev pull
# it in) unless HDF5_PREFER_PARALLEL is set before find_package(ParaView).
# So VTK::hdf5 only when it is parallel, else the OpenMPI build through
# pkg-config. The tests LdiFormat.SameHdf5AsParaView and
# Hdf5.SameHdf5AsParaView check the outcome.
add_library(RaySuiteHdf5Library INTERFACE)
add_library(RaySuite::Hdf5Library ALIAS RaySuiteHdf5Library)
if(HDF5_IS_PARALLEL)
  target_link_libraries(RaySuiteHdf5Library INTERFACE VTK::hdf5)
  message(STATUS "RaySuite HDF5: VTK::hdf5 (parallel, as ParaView)")
else()
  pkg_check_modules(RAYSUITE_HDF5_OPENMPI QUIET IMPORTED_TARGET hdf5-openmpi)
  if(RAYSUITE_HDF5_OPENMPI_FOUND)
    target_link_libraries(RaySuiteHdf5Library INTERFACE PkgConfig::RAYSUITE_HDF5_OPENMPI MPI::MPI_C)
    message(STATUS "RaySuite HDF5: VTK::hdf5 is the serial HDF5, using the OpenMPI "
      "build ParaView links (pkg-config hdf5-openmpi ${RAYSUITE_HDF5_OPENMPI_VERSION})")
  else()
    target_link_libraries(RaySuiteHdf5Library INTERFACE VTK::hdf5)
    message(WARNING "RaySuite HDF5: VTK::hdf5 is a serial HDF5 and no hdf5-openmpi "
      "was found; if ParaView links a parallel HDF5, two will be loaded")
  endif()
endif()
# hdf5.h of a parallel build includes mpi.h: C only.
target_compile_definitions(RaySuiteHdf5Library INTERFACE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

# Shared, unlike the VTK-free cores: the lock must be one per process, and
# every plugin linking a static copy would hold a lock of its own.
add_library(RaySuiteHdf5 SHARED
  Hdf5Io.cpp
  Hdf5Lock.cpp)
add_library(RaySuite::Hdf5 ALIAS RaySuiteHdf5)
target_include_directories(RaySuiteHdf5 PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
# Public: the headers take hid_t and include hdf5.h.
target_link_libraries(RaySuiteHdf5 PUBLIC RaySuite::Hdf5Library)
raysuite_target_warnings(RaySuiteHdf5)
