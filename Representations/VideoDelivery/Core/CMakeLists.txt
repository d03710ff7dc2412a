# VTK-free core of VideoDelivery: libavcodec encode/decode, the stream
# protocol, server and client pipelines (unit tested in Testing/Core).
add_library(RaySuiteVideoCore STATIC
  CompositorTiles.cpp
  DeliveryCounters.cpp
  DropOldestQueue.h
  EncoderSelection.cpp
  FrameAssembler.cpp
  GrabbedTile.cpp
  ImageQuality.cpp
  LibavError.cpp
  MessageReader.cpp
  Mp4Fragmenter.cpp
  NetworkDelay.cpp
  OriginPolicy.cpp
  PixelConverter.cpp
  Premultiplied.cpp
  RefusalLog.cpp
  ServerConnection.cpp
  StageStatistics.cpp
  StreamProtocol.cpp
  StreamToken.cpp
  TcpSocket.cpp
  TcpTransport.cpp
  TileStreamClient.cpp
  TileStreamServer.cpp
  TilingAutoTuner.cpp
  VideoCodec.cpp
  VideoDecoder.cpp
  VideoEncoder.cpp
  VideoFrame.cpp
  WebGateway.cpp
  WebSocketTransport.cpp)
add_library(RaySuite::VideoCore ALIAS RaySuiteVideoCore)
target_include_directories(RaySuiteVideoCore PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
find_package(Threads REQUIRED)
target_link_libraries(RaySuiteVideoCore PUBLIC PkgConfig::FFMPEG Threads::Threads PRIVATE RaySuite::libyuv)
set_target_properties(RaySuiteVideoCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
raysuite_target_warnings(RaySuiteVideoCore)
