#pragma once
// The browser's way in, on the stream server's own port: plain HTTP GET for
// the page's files, and the WebSocket upgrade (RFC 6455) that then carries
// the same protocol messages as binary frames.
#include "OriginPolicy.h"
#include "StreamTransport.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::video
{

struct WebGatewaySettings
{
  std::string WebRoot; // empty: no page, no WebSocket
  std::size_t FrameLimit = 64u << 20;
  const OriginPolicy* Policy = nullptr; // Host (always) and Origin (WebSocket) checks
  video::Deadline Deadline;             // for the whole request header
  /// Problems of the server's own (a page file missing).
  std::function<void(const std::string&)> Log;
  /// A request refused, with the reason (403 for a foreign Host or Origin).
  std::function<void(const std::string&)> Refuse;
};

/// Handles a connection that started with "GET ". Returns the WebSocket
/// transport after a successful upgrade; null after serving a file or
/// refusing the request (the socket is then closed).
std::unique_ptr<StreamTransport> AcceptWebClient(TcpSocket socket,
  const std::vector<std::uint8_t>& alreadyRead, const WebGatewaySettings& settings);

/// Sec-WebSocket-Accept for a Sec-WebSocket-Key (SHA-1 + base64, libavutil).
std::string WebSocketAccept(const std::string& key);

} // namespace raysuite::video
