add_subdirectory(Core)
add_subdirectory(Adapters)
add_subdirectory(Fuzz)
add_subdirectory(Peers)
add_subdirectory(Tools)
if(PARAVIEW_USE_QT)
  add_subdirectory(Gui)
endif()
if(RAYSUITE_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()

# pvbatch / pvpython / pvserver tests. They are Python scripts started the
# way a user starts ParaView (xvfb-run -a ...), with the plugin folder of
# this build; each gets its own scratch folder.
set(RAYSUITE_PYTHON /usr/bin/python3)
# xvfb-run -a, again when the X server could not be reached at start-up.
set(RAYSUITE_XVFB "${CMAKE_CURRENT_SOURCE_DIR}/Tools/xvfb-run-retry")
set(RAYSUITE_PARTICLES "${PROJECT_SOURCE_DIR}/Data/Particles")
function(raysuite_add_python_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;COMMAND" ${ARGN})
  set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  add_test(NAME ${name} COMMAND ${ARG_COMMAND} WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES
    LABELS "${ARG_LABELS}"
    TIMEOUT ${ARG_TIMEOUT}
    # One X server / MPI job at a time: 2 cores, and xvfb-run -a races.
    RESOURCE_LOCK display
    ENVIRONMENT "RAYSUITE_PLUGIN_DIR=${RAYSUITE_PLUGIN_DIR};RAYSUITE_SOURCE_DIR=${PROJECT_SOURCE_DIR};RAYSUITE_WORK_DIR=${work};PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/Python;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endfunction()

set(py "${CMAKE_CURRENT_SOURCE_DIR}/Python")
raysuite_add_python_test(pvbatch.ParticleNeighborhoods LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_particle_neighborhoods.py")
raysuite_add_python_test(pvbatch.PluginPath LABELS pvbatch
  COMMAND ${CMAKE_COMMAND} -E env "PV_PLUGIN_PATH=${RAYSUITE_PLUGIN_DIR}"
    ${RAYSUITE_XVFB} pvbatch "${py}/test_plugin_path.py")
raysuite_add_python_test(pvbatch.AnisotropicKernels LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_anisotropic_kernels.py")
# G, rho, det G / rho, semi-axes and smoothed positions against an
# independent numpy reference (issue 22), with negative controls.
raysuite_add_python_test(pvbatch.AnisotropicKernels.NumpyOracle LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_kernels_numpy_oracle.py")
raysuite_add_python_test(pvbatch.FluidSurface LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_fluid_surface.py" "${CMAKE_CURRENT_SOURCE_DIR}/Baselines")
# The query and shading knobs change the picture per frame without a rebuild.
raysuite_add_python_test(pvbatch.FluidSurface.KnobsWithoutRebuild LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_fluid_surface_knobs.py")
raysuite_add_python_test(pvbatch.ContourTreeDepthImages LABELS pvbatch TIMEOUT 900
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_contour_tree_depth_images.py")
raysuite_add_python_test(pvbatch.TaskVolume LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_task_volume.py")
raysuite_add_python_test(pvbatch.TaskVolume.Components LABELS pvbatch
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_task_volume_components.py")
raysuite_add_python_test(pvbatch.ParticleNeighborhoods.BadInput LABELS pvbatch
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_bad_input.py")
raysuite_add_python_test(mpi.ParticleNeighborhoods.DamBreak LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_matches_serial.py"
    "${RAYSUITE_PARTICLES}/dam_break_frame_23_24389_particles.vtk")
raysuite_add_python_test(mpi.ParticleNeighborhoods.GeneratedVariableH LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_matches_serial.py" generated:20000:5
    SmoothingLengthSource=Array SmoothingLengthArray=h)
foreach(mode opaque transparent far inside shadows droplet droplet-corner inside-fluid time-series)
  raysuite_add_python_test(mpi.FluidSurface.DamBreak.${mode} LABELS mpi
    COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_fluid_surface.py"
      "${RAYSUITE_PARTICLES}/dam_break_frame_23_24389_particles.vtk" ${mode})
endforeach()
# Bit for bit against one rank: slabs as a simulation splits them, pieces
# spread over the whole fluid (redistributed), an empty rank, and one rank
# holding everything.
foreach(case "2;slab" "3;slab" "4;random" "3;empty-first" "2;one")
  list(GET case 0 ranks)
  list(GET case 1 split)
  raysuite_add_python_test(mpi.AnisotropicKernels.DamBreak.${ranks}Ranks.${split} LABELS mpi
    COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_matches_serial.py"
      "${RAYSUITE_PARTICLES}/dam_break_frame_23_24389_particles.vtk"
      Filter=AnisotropicKernels VelocityArray=velocity Ranks=${ranks} Split=${split})
endforeach()
# Each rank renders its own block's fragments; the merged bundle at 1-4 ranks.
raysuite_add_python_test(mpi.ContourTreeDepthImages.Ranks LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_ldi_ranks.py")
raysuite_add_python_test(mpi.ContourTreeDepthImages LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_contour_tree.py")
# The distributed contour tree at 2, 3 and 4 ranks on hard cases and on
# ParaView's reader's pieces: one rank's labels at every vertex, VTK-m's tree.
raysuite_add_python_test(mpi.ContourTreeSegmentation.Pieces LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_contour_tree_pieces.py" "$<TARGET_FILE:raysuite_vtkm_contour_tree>")
raysuite_add_python_test(mpi.TaskVolume LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_mpi_task_volume.py")
raysuite_add_python_test(mpi.TaskVolume.Offline LABELS mpi
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_task_volume_offline.py")
raysuite_add_python_test(clientserver.ParticleNeighborhoods LABELS clientserver
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_client_server.py"
    "${RAYSUITE_PARTICLES}/dam_break_frame_23_24389_particles.vtk"
    "${CMAKE_CURRENT_BINARY_DIR}/work/clientserver.ParticleNeighborhoods"
    "${CMAKE_CURRENT_SOURCE_DIR}/Baselines/client_server_boundary_kind.png")
raysuite_add_python_test(clientserver.ContourTreeDepthImages LABELS clientserver
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_client_server_contour_tree.py")
raysuite_add_python_test(clientserver.TaskVolume LABELS clientserver
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_client_server_task_volume.py")
raysuite_add_python_test(gui.ParticleNeighborhoods LABELS gui
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_gui.py")
raysuite_add_python_test(gui.EveryPartOnValidData LABELS gui
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_gui_everything.py")
raysuite_add_python_test(gui.VideoStreamToolbar LABELS gui video
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_gui_video_stream.py" $<TARGET_FILE:raysuite-video-client>)
if(TARGET raysuite_test_camera_from_active_view)
  # The writer's Camera from Active View button in ParaView's Qt machinery.
  add_test(NAME gui.CameraFromActiveView
    COMMAND ${RAYSUITE_XVFB} $<TARGET_FILE:raysuite_test_camera_from_active_view>
      "${RAYSUITE_PLUGIN_DIR}/RaySuiteContourTreeDepthImages/RaySuiteContourTreeDepthImages.so"
      "${CMAKE_CURRENT_BINARY_DIR}/work/gui.CameraFromActiveView.png")
  set_tests_properties(gui.CameraFromActiveView PROPERTIES LABELS gui TIMEOUT 120
    FAIL_REGULAR_EXPRESSION "FAIL:|ERROR: In |ERR\\|")
endif()
raysuite_add_python_test(gui.LdiBranchesPanel LABELS gui
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_gui_ldi_panel.py")
raysuite_add_python_test(gui.TaskVolume LABELS gui
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_gui_task_volume.py")
raysuite_add_python_test(gui.VideoRenderView LABELS gui video
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_gui_video_view.py")
raysuite_add_python_test(demo.DamBreak LABELS demo
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_demo.py")

# The tools every part's tests and benchmarks use, and the data generators.
set(tools "${CMAKE_CURRENT_SOURCE_DIR}/Tools")
raysuite_add_python_test(tools.CompareImages LABELS tools
  COMMAND ${RAYSUITE_PYTHON} "${tools}/test_compare_images.py")
raysuite_add_python_test(tools.RunBenchmarks LABELS tools
  COMMAND ${RAYSUITE_PYTHON} "${tools}/test_run_benchmarks.py")
raysuite_add_python_test(tools.TaskVolumeScalingRatios LABELS tools
  COMMAND ${RAYSUITE_PYTHON} "${tools}/test_task_volume_scaling_ratios.py")
# No function in a Core/ folder over 150 lines (issue 26): the cores read as
# named phases with explicit inputs and outputs.
raysuite_add_python_test(tools.FunctionLength LABELS tools
  COMMAND ${RAYSUITE_PYTHON} "${tools}/check_function_length.py" --max 150 "${PROJECT_SOURCE_DIR}")
# Every C and C++ file as clang-format 14 makes it with the project's
# .clang-format (VTK's style); the checker first checks itself on a sample
# with K&R braces. Fix with: python3 Testing/Tools/check_format.py --fix .
raysuite_add_python_test(tools.ClangFormat LABELS tools
  COMMAND ${RAYSUITE_PYTHON} "${tools}/check_format.py" "${PROJECT_SOURCE_DIR}")
raysuite_add_python_test(data.Generators LABELS data
  COMMAND ${RAYSUITE_PYTHON} "${PROJECT_SOURCE_DIR}/Data/test_generators.py"
    --workdir "${CMAKE_CURRENT_BINARY_DIR}/work/data.Generators")

# VideoDelivery: a pvbatch view streamed to the native client (1 and 2 ranks,
# a server restart, a tiled display of 2 clients, tiles balanced by the tuner).
foreach(case single mpi restart tiled balanced)
  raysuite_add_python_test(video.StreamView.${case} LABELS video TIMEOUT 240
    COMMAND ${RAYSUITE_PYTHON} "${py}/test_video_stream.py" $<TARGET_FILE:raysuite-video-client> ${case})
endforeach()
# Sort-first delivery (issue 25): each rank gets only its own tile from IceT.
# 1, 2, 4 ranks against today's broadcast path; the balanced tiling and a
# restart on 4; a view IceT cannot tile falls back with one warning.
foreach(ranks 1 2 4)
  raysuite_add_python_test(video.TileDelivery.${ranks}Ranks LABELS video mpi TIMEOUT 300
    COMMAND ${RAYSUITE_PYTHON} "${py}/test_video_tile_delivery.py" $<TARGET_FILE:raysuite-video-client> ranks ${ranks})
endforeach()
foreach(case balanced restart)
  raysuite_add_python_test(video.TileDelivery.${case} LABELS video mpi TIMEOUT 300
    COMMAND ${RAYSUITE_PYTHON} "${py}/test_video_tile_delivery.py" $<TARGET_FILE:raysuite-video-client> ${case} 4)
endforeach()
raysuite_add_python_test(video.TileDelivery.fallback LABELS video mpi TIMEOUT 180
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_video_tile_delivery.py" $<TARGET_FILE:raysuite-video-client> fallback 2)
# A token by default (URL, owner-only connection file), clients without it or
# with a wrong one refused; no token only as an explicit opt-out on loopback.
raysuite_add_python_test(video.StreamView.Token LABELS video TIMEOUT 180
  COMMAND ${RAYSUITE_XVFB} pvbatch "${py}/test_video_stream_token.py" $<TARGET_FILE:raysuite-video-client>)
# ParaView's own client: the Render View (Video Delivery) with `mpiexec -n 2 pvserver`.
raysuite_add_python_test(clientserver.VideoRenderView LABELS clientserver video
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_client_server.py" - "${CMAKE_CURRENT_BINARY_DIR}/work/clientserver.VideoRenderView"
    - client_server_video_view.py)
# ... and the same view in the ParaView GUI connected to that server.
raysuite_add_python_test(clientserver.VideoRenderViewGui LABELS clientserver gui video
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_client_server.py" - "${CMAKE_CURRENT_BINARY_DIR}/work/clientserver.VideoRenderViewGui"
    - gui_client_server_video_view.py)
# ... and a 2-rank pvserver's view streamed by its ranks to the native client.
raysuite_add_python_test(clientserver.VideoStreamView LABELS clientserver video
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_client_server.py" $<TARGET_FILE:raysuite-video-client>
    "${CMAKE_CURRENT_BINARY_DIR}/work/clientserver.VideoStreamView" - client_server_video_stream.py)
# ... and a 4-rank pvserver's view, each rank's tile straight from IceT
# (issue 25), against the broadcast path, then restarted with balanced tiles.
raysuite_add_python_test(clientserver.VideoTileDelivery LABELS clientserver video mpi TIMEOUT 400
  COMMAND ${CMAKE_COMMAND} -E env RAYSUITE_SERVER_RANKS=4
    ${RAYSUITE_PYTHON} "${py}/test_client_server.py" $<TARGET_FILE:raysuite-video-client>
    "${CMAKE_CURRENT_BINARY_DIR}/work/clientserver.VideoTileDelivery" - client_server_video_tiles.py)
# The browser page in Debian's headless Chromium (WebDriver): WebCodecs and
# the MSE fallback, picture against the server's frame, drags, resizes.
raysuite_add_python_test(browser.VideoClient LABELS browser video TIMEOUT 180
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_browser_client.py"
    $<TARGET_FILE:raysuite_video_test_server> "${PROJECT_SOURCE_DIR}/Representations/VideoDelivery/Web")
# ... and against a lying fake server (the real protocol, oversized view,
# tile and message announcements): refused with its status, nothing sized,
# no reconnect; the same fake server with honest sizes is accepted.
raysuite_add_python_test(browser.VideoClient.LyingServer LABELS browser video TIMEOUT 120
  COMMAND ${RAYSUITE_PYTHON} "${py}/test_browser_lying_server.py" "${PROJECT_SOURCE_DIR}/Representations/VideoDelivery/Web")
# The README demo's video part: the dam break streamed to the native client and headless Chromium.
raysuite_add_python_test(demo.VideoStreaming LABELS demo video TIMEOUT 300
  COMMAND ${RAYSUITE_PYTHON} "${PROJECT_SOURCE_DIR}/Testing/Demo/video_demo.py"
    "${RAYSUITE_PARTICLES}/dam_break_frame_23_24389_particles.vtk" "${CMAKE_CURRENT_BINARY_DIR}/work/demo.VideoStreaming"
    $<TARGET_FILE:raysuite-video-client>)

# Benchmark specs on tiny data (label benchmark-smoke): each spec in
# Testing/Benchmarks/ runs its "smoke" block once (run_benchmarks.py --smoke),
# so a spec that no longer runs fails here and not in the next ./raysuite.sh
# bench. A spec without a smoke block fails too. No figures are written.
if(RAYSUITE_BUILD_BENCHMARKS)
  set(smoke_data "${CMAKE_CURRENT_BINARY_DIR}/work/benchmark-smoke-data")
  file(MAKE_DIRECTORY "${smoke_data}")
  add_test(NAME benchmark-smoke.data
    COMMAND ${RAYSUITE_PYTHON} "${PROJECT_SOURCE_DIR}/Data/generate_particles.py"
      --count 2000 --seed 1 --output "${smoke_data}/particles_2000.vtp")
  set_tests_properties(benchmark-smoke.data PROPERTIES LABELS benchmark-smoke
    FIXTURES_SETUP benchmark-smoke-data TIMEOUT 60)
  file(GLOB smoke_specs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/*.json")
  foreach(spec IN LISTS smoke_specs)
    get_filename_component(spec_name "${spec}" NAME_WE)
    add_test(NAME benchmark-smoke.${spec_name}
      COMMAND ${RAYSUITE_PYTHON} "${tools}/run_benchmarks.py" "${spec}" --smoke
      WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(benchmark-smoke.${spec_name} PROPERTIES
      LABELS benchmark-smoke TIMEOUT 120 RESOURCE_LOCK display FIXTURES_REQUIRED benchmark-smoke-data
      ENVIRONMENT "RAYSUITE_PLUGIN_DIR=${RAYSUITE_PLUGIN_DIR};RAYSUITE_BENCH_DATA=${smoke_data};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  # The two benchmarks that are scripts, not specs, on tiny data too.
  set(smoke_env "RAYSUITE_PLUGIN_DIR=${RAYSUITE_PLUGIN_DIR};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  add_test(NAME benchmark-smoke.video_benchmark
    COMMAND ${RAYSUITE_PYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/video_benchmark.py"
      "${CMAKE_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/work/benchmark-smoke.video_benchmark" --smoke)
  set_tests_properties(benchmark-smoke.video_benchmark PROPERTIES
    LABELS benchmark-smoke TIMEOUT 180 RESOURCE_LOCK display ENVIRONMENT "${smoke_env}")
  if(TARGET raysuite-jet-simulation)
    add_test(NAME benchmark-smoke.insitu_cost
      COMMAND ${RAYSUITE_PYTHON} "${PROJECT_SOURCE_DIR}/Examples/Catalyst/measure_insitu_cost.py"
        $<TARGET_FILE:raysuite-jet-simulation> $<TARGET_FILE:raysuite-video-client>
        --size 16 --steps 3 --repeat 1 --output "${CMAKE_CURRENT_BINARY_DIR}/work/benchmark-smoke.insitu_cost.json")
    set_tests_properties(benchmark-smoke.insitu_cost PROPERTIES
      LABELS benchmark-smoke TIMEOUT 180 RESOURCE_LOCK display ENVIRONMENT "${smoke_env}")
  endif()
endif()

# SSIM of compare_images.py against hand-computed values, the definition
# summed plainly, and the C++ raysuite::video::Ssim on the same pictures.
raysuite_add_python_test(tools.SsimReference LABELS tools
  COMMAND ${RAYSUITE_PYTHON} "${tools}/test_ssim_reference.py" $<TARGET_FILE:raysuite_image_quality>)

# In situ (Documentation/InSitu.md): the Catalyst example simulation on 1 and
# 2 ranks, writing layered depth image bundles, streaming Task Volume, and
# showing its data in a Catalyst Live client.
if(TARGET raysuite-jet-simulation)
  foreach(ranks 1 2)
    raysuite_add_python_test(insitu.ContourTreeDepthImages.${ranks}Ranks LABELS insitu mpi TIMEOUT 180
      COMMAND ${RAYSUITE_PYTHON} "${py}/test_insitu_ldi.py" $<TARGET_FILE:raysuite-jet-simulation> ${ranks})
    raysuite_add_python_test(insitu.VideoStream.${ranks}Ranks LABELS insitu mpi video TIMEOUT 180
      COMMAND ${RAYSUITE_PYTHON} "${py}/test_insitu_video.py" $<TARGET_FILE:raysuite-jet-simulation>
        $<TARGET_FILE:raysuite-video-client> ${ranks})
    raysuite_add_python_test(insitu.CatalystLive.${ranks}Ranks LABELS insitu mpi TIMEOUT 180
      COMMAND ${RAYSUITE_PYTHON} "${py}/test_insitu_live.py" $<TARGET_FILE:raysuite-jet-simulation> ${ranks})
  endforeach()
  # The ParaView GUI itself as the Live client, the simulation on 2 ranks.
  raysuite_add_python_test(insitu.CatalystLive.Gui LABELS insitu mpi gui TIMEOUT 180
    COMMAND ${RAYSUITE_PYTHON} "${py}/test_insitu_live.py" $<TARGET_FILE:raysuite-jet-simulation> 2 gui)
endif()
