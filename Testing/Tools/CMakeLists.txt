# Test fixtures built from the project's libraries (the Python tools in this
# folder need no build).

# Streams a synthetic, draggable picture to the browser page; used by
# Testing/Python/test_browser_client.py and handy for trying the page by hand.
add_executable(raysuite_video_test_server VideoTestServer.cpp)
target_link_libraries(raysuite_video_test_server PRIVATE RaySuite::VideoCore)
raysuite_target_warnings(raysuite_video_test_server)
