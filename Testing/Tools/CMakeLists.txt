# Test fixtures built from the project's libraries (the Python tools in this
# folder need no build).

# Streams a synthetic, draggable picture to the browser page; used by
# Testing/Python/test_browser_client.py and handy for trying the page by hand.
add_executable(raysuite_video_test_server VideoTestServer.cpp)
target_link_libraries(raysuite_video_test_server PRIVATE RaySuite::VideoCore)
raysuite_target_warnings(raysuite_video_test_server)

# The plain Task Volume reference (Testing/Core/TaskVolumePlainReference.h)
# as a command: Testing/Benchmarks/task_volume_vs_paraview_pipeline.py scores
# both renderers' pictures against it.
find_package(Threads REQUIRED)
add_executable(raysuite_task_volume_plain_render TaskVolumePlainRender.cpp)
target_include_directories(raysuite_task_volume_plain_render PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Core")
target_link_libraries(raysuite_task_volume_plain_render PRIVATE RaySuite::TaskVolumeCore Threads::Threads)
raysuite_target_warnings(raysuite_task_volume_plain_render)
