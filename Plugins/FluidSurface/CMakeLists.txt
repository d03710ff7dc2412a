paraview_add_plugin(RaySuiteFluidSurface
  VERSION "${PROJECT_VERSION}"
  MODULES RaySuite::FluidSurface
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/FluidSurface/vtk.module"
  SERVER_MANAGER_XML FluidSurface.xml)
