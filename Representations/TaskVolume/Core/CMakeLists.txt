# VTK-free core of TaskVolume: task-based volume rendering, blocks x tiles
# (unit tested in Testing/Core).
add_library(RaySuiteTaskVolumeCore STATIC
  AutomaticBlockSize.cpp
  BlockRayCaster.cpp
  BoxVisibilityOrder.cpp
  IdleCoreWorker.cpp
  MacroCells.cpp
  BrickFile.cpp
  RankExchange.cpp
  RankGroup.cpp
  TaskVolumeFrame.cpp
  TaskVolumeRenderer.cpp
  TileCompositingTree.cpp
  TileImage.cpp
  TileImagePool.cpp
  TransferFunction.cpp
  VolumeBlocks.cpp)
add_library(RaySuite::TaskVolumeCore ALIAS RaySuiteTaskVolumeCore)
target_include_directories(RaySuiteTaskVolumeCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(RaySuiteTaskVolumeCore PUBLIC TBB::tbb MPI::MPI_C RaySuite::CameraCore)
# Brick files: HDF5 through RaySuite::Hdf5 (the HDF5 ParaView links, the
# process's one HDF5 lock).
target_link_libraries(RaySuiteTaskVolumeCore PRIVATE RaySuite::Hdf5)
# The C API only: no deprecated C++ bindings pulled in by mpi.h.
target_compile_definitions(RaySuiteTaskVolumeCore PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
set_target_properties(RaySuiteTaskVolumeCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteTaskVolumeCore)
