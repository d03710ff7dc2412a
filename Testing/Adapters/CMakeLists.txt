# Tests of the VTK adapters against the ParaView XML that drives them.
add_executable(RaySuiteFluidSurfaceAdapterTests TestFluidSurfaceKnobs.cxx)
target_link_libraries(RaySuiteFluidSurfaceAdapterTests PRIVATE
  RaySuite::FluidSurfaceRendering VTK::IOXMLParser VTK::CommonCore GTest::gtest_main)
target_compile_definitions(RaySuiteFluidSurfaceAdapterTests PRIVATE
  RAYSUITE_FLUID_SURFACE_XML="${PROJECT_SOURCE_DIR}/Plugins/FluidSurface/FluidSurfaceRepresentation.xml")
raysuite_target_warnings(RaySuiteFluidSurfaceAdapterTests)
# VTK's macros end in an extra ";" that -Wpedantic reports in every includer.
target_compile_options(RaySuiteFluidSurfaceAdapterTests PRIVATE -Wno-pedantic)
gtest_discover_tests(RaySuiteFluidSurfaceAdapterTests PROPERTIES LABELS "core")
