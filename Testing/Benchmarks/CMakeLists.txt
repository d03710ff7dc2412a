# Benchmarks are not ctest tests: run them with ./raysuite.sh bench.
add_executable(RaySuiteCoreBenchmarks BenchmarkHashGrid.cpp)
target_link_libraries(RaySuiteCoreBenchmarks PRIVATE RaySuite::FluidSurfaceCore benchmark::benchmark)
raysuite_target_warnings(RaySuiteCoreBenchmarks)
