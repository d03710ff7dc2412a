paraview_add_plugin(RaySuiteFluidSurface
  VERSION "${PROJECT_VERSION}"
  MODULES RaySuite::FluidSurface RaySuite::FluidSurfaceRendering
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/FluidSurface/vtk.module"
    "${PROJECT_SOURCE_DIR}/Representations/FluidSurface/vtk.module"
  SERVER_MANAGER_XML FluidSurface.xml FluidSurfaceRepresentation.xml)
