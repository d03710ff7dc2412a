# Benchmarks are not ctest tests: run them with ./raysuite.sh bench.
add_executable(RaySuiteFluidSurfaceBenchmarks BenchmarkHashGrid.cpp BenchmarkSurfaceRenderer.cpp)
target_link_libraries(RaySuiteFluidSurfaceBenchmarks PRIVATE RaySuite::FluidSurfaceCore RaySuite::FluidSurfaceRenderingCore benchmark::benchmark)
# FluidBlock.h: the fluid block of the ray caster's tests.
target_include_directories(RaySuiteFluidSurfaceBenchmarks PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Core")
raysuite_target_warnings(RaySuiteFluidSurfaceBenchmarks)

# ContourTreeDepthImages, one run per invocation (specs ctdi_*.json).
add_executable(raysuite_ctdi_benchmark ContourTreeDepthImageBenchmark.cpp)
target_link_libraries(raysuite_ctdi_benchmark PRIVATE RaySuite::ContourTreeCore RaySuite::LdiFormatCore)
raysuite_target_warnings(raysuite_ctdi_benchmark)

# TaskVolume, one frame per invocation (specs task_volume_*.json).
add_executable(raysuite_task_volume_benchmark TaskVolumeBenchmark.cpp)
target_link_libraries(raysuite_task_volume_benchmark PRIVATE RaySuite::TaskVolumeCore)
raysuite_target_warnings(raysuite_task_volume_benchmark)

# VideoDelivery on ParaView-rendered frames (video_frames_and_peers.py).
add_executable(raysuite_video_benchmark VideoBenchmark.cpp)
target_link_libraries(raysuite_video_benchmark PRIVATE RaySuite::VideoCore RaySuiteVideoClientSession)
raysuite_target_warnings(raysuite_video_benchmark)
