# Benchmarks are not ctest tests: run them with ./raysuite.sh bench.
add_executable(RaySuiteCoreBenchmarks BenchmarkHashGrid.cpp BenchmarkSurfaceRenderer.cpp)
target_link_libraries(RaySuiteCoreBenchmarks PRIVATE RaySuite::FluidSurfaceCore RaySuite::FluidSurfaceRenderingCore benchmark::benchmark)
# FluidBlock.h: the fluid block of the ray caster's tests.
target_include_directories(RaySuiteCoreBenchmarks PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Core")
raysuite_target_warnings(RaySuiteCoreBenchmarks)
