# VTK adapters of the FluidSurface cores (Core/ is built by the top level so
# that its unit tests do not depend on VTK).
vtk_module_add_module(RaySuite::FluidSurface
  CLASSES
    vtkAnisotropicKernels
    vtkControllerAllToAll
    vtkControllerRankReduction
    vtkParticleNeighborhoods
  PRIVATE_CLASSES
    vtkGhostComponentMerge
    vtkGhostedParticleKernels
    vtkParticleGhostExchange)
vtk_module_link(RaySuite::FluidSurface PRIVATE RaySuite::FluidSurfaceCore)
vtk_module_compile_options(RaySuite::FluidSurface PRIVATE -Wall -Wextra -Wshadow=local)
