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

# Every filter, reader, writer and server proxy of every plugin: the XML's
# defaults against a fresh VTK object's getters, through the plugins'
# client-server wrapping (as ParaView itself reads a property).
find_package(Python3 REQUIRED COMPONENTS Development)
add_executable(RaySuitePluginXmlTests TestPluginXmlDefaults.cxx)
target_link_libraries(RaySuitePluginXmlTests PRIVATE
  RaySuiteFluidSurfaceCS RaySuiteFluidSurfaceRenderingCS RaySuiteContourTreeDepthImagesCS
  RaySuiteContourTreeDepthImagesReadersCS RaySuiteTaskVolumeRenderingCS RaySuiteVideoDeliveryCS
  ParaView::RemotingClientServerStream VTK::IOXMLParser VTK::CommonCore GTest::gtest_main Python3::Python)
# ParaView's remoting libraries call Python without linking it (pvpython
# and pvbatch bring it): the test brings it too, past --as-needed.
target_link_options(RaySuitePluginXmlTests PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(RaySuitePluginXmlTests PRIVATE RAYSUITE_PLUGINS_DIR="${PROJECT_SOURCE_DIR}/Plugins")
raysuite_target_warnings(RaySuitePluginXmlTests)
target_compile_options(RaySuitePluginXmlTests PRIVATE -Wno-pedantic)
gtest_discover_tests(RaySuitePluginXmlTests PROPERTIES LABELS "core")
