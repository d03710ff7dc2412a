# VTK-free, header-only camera and pixel-ray conventions shared by every ray
# caster's core (Task Volume, Fluid Surface, layered depth images); unit
# tested against vtkCamera in Testing/Core/TestPixelCamera.cxx.
add_library(RaySuiteCameraCore INTERFACE)
add_library(RaySuite::CameraCore ALIAS RaySuiteCameraCore)
target_include_directories(RaySuiteCameraCore INTERFACE "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
