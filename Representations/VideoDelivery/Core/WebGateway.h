#pragma once
// The browser's way in, on the stream server's own port: plain HTTP GET for
// the page's files, and the WebSocket upgrade (RFC 6455) that then carries
// the same protocol messages as binary frames.
#include "StreamTransport.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::video {

/// Handles a connection that started with "GET ". Returns the WebSocket
/// transport after a successful upgrade; null after serving a file or
/// refusing the request (the socket is then closed).
std::unique_ptr<StreamTransport> AcceptWebClient(TcpSocket socket, const std::vector<std::uint8_t>& alreadyRead,
  const std::string& webRoot, std::size_t frameLimit,
  const std::function<void(const std::string&)>& log);

/// Sec-WebSocket-Accept for a Sec-WebSocket-Key (SHA-1 + base64, libavutil).
std::string WebSocketAccept(const std::string& key);

}  // namespace raysuite::video
