# Tests of the VTK adapters against the ParaView XML that drives them.

# raysuite_add_adapter_test(<binary> <source> <VTK module> <define> <XML file>):
# a GoogleTest binary linked to the module, told where the XML is by <define>.
function(raysuite_add_adapter_test name source module define xml)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${module} VTK::IOXMLParser VTK::CommonCore GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${define}="${PROJECT_SOURCE_DIR}/${xml}")
  raysuite_target_warnings(${name})
  # VTK's macros end in an extra ";" that -Wpedantic reports in every includer.
  target_compile_options(${name} PRIVATE -Wno-pedantic)
  gtest_discover_tests(${name} PROPERTIES LABELS "core")
endfunction()

raysuite_add_adapter_test(RaySuiteFluidSurfaceAdapterTests TestFluidSurfaceKnobs.cxx
  RaySuite::FluidSurfaceRendering RAYSUITE_FLUID_SURFACE_XML Plugins/FluidSurface/FluidSurfaceRepresentation.xml)
raysuite_add_adapter_test(RaySuiteTaskVolumeAdapterTests TestTaskVolumeKnobs.cxx
  RaySuite::TaskVolumeRendering RAYSUITE_TASK_VOLUME_XML Plugins/TaskVolume/TaskVolumeRepresentation.xml)
