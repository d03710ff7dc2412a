# VTK adapters of the FluidSurface rendering core (Core/ is built by the top level).
vtk_module_add_module(RaySuite::FluidSurfaceRendering
  CLASSES
    vtkFluidSurfaceDomainExchange
    vtkFluidSurfaceKernelCache
    vtkFluidSurfaceMapper
    vtkFluidSurfaceRankCounters
    vtkFluidSurfaceRepresentation)
vtk_module_link(RaySuite::FluidSurfaceRendering PRIVATE RaySuite::FluidSurfaceRenderingCore RaySuite::RepresentationsCommon)
vtk_module_compile_options(RaySuite::FluidSurfaceRendering PRIVATE -Wall -Wextra -Wshadow=local)
