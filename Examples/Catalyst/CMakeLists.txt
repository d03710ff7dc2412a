# The in-situ example (Documentation/InSitu.md): a small MPI simulation with
# a Catalyst adaptor (ParaView 5.11's legacy vtkCPProcessor API). Built only
# when ParaView was built with Catalyst's Python pipelines.
if(NOT TARGET ParaView::PythonCatalyst)
  message(STATUS "RaySuite: ParaView::PythonCatalyst not found, the Catalyst example is not built")
  return()
endif()
find_package(MPI REQUIRED COMPONENTS CXX)
add_executable(raysuite-jet-simulation JetSimulation.cxx)
target_link_libraries(raysuite-jet-simulation PRIVATE
  ParaView::Catalyst ParaView::PythonCatalyst VTK::CommonDataModel MPI::MPI_CXX)
raysuite_target_warnings(raysuite-jet-simulation)
