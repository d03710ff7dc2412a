#include "WebGateway.h"

#include "WebSocketTransport.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

extern "C" {
#include <libavutil/base64.h>
#include <libavutil/mem.h>
#include <libavutil/sha.h>
}

namespace raysuite::video {
namespace {

constexpr std::size_t kMaximumRequest = 8192;

// The page's own files, nothing else: no paths from the request reach the disk.
const std::map<std::string, const char*>& PageFiles() {
  static const std::map<std::string, const char*> files{{"/", "index.html"}, {"/index.html", "index.html"},
    {"/client.js", "client.js"}, {"/worker.js", "worker.js"}};
  return files;
}

const char* ContentType(const std::string& file) {
  return file.size() > 3 && file.compare(file.size() - 3, 3, ".js") == 0 ? "text/javascript" : "text/html";
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  const auto end = text.find_last_not_of(" \t\r");
  return begin == std::string::npos ? std::string() : text.substr(begin, end - begin + 1);
}

void Respond(TcpSocket& socket, const std::string& status, const std::string& type, const std::string& body) {
  std::ostringstream out;
  out << "HTTP/1.1 " << status << "\r\nContent-Type: " << type << "\r\nContent-Length: " << body.size()
      << "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n"
      << body;
  const std::string text = out.str();
  socket.SendAll(text.data(), text.size(), std::chrono::milliseconds(2000));
}

}  // namespace

std::string WebSocketAccept(const std::string& key) {
  const std::string text = key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11";
  std::uint8_t digest[20];
  AVSHA* sha = av_sha_alloc();
  av_sha_init(sha, 160);
  av_sha_update(sha, reinterpret_cast<const std::uint8_t*>(text.data()), static_cast<unsigned>(text.size()));
  av_sha_final(sha, digest);
  av_free(sha);
  char encoded[AV_BASE64_SIZE(20)];
  av_base64_encode(encoded, sizeof(encoded), digest, sizeof(digest));
  return encoded;
}

std::unique_ptr<StreamTransport> AcceptWebClient(TcpSocket socket, const std::vector<std::uint8_t>& alreadyRead,
  const std::string& webRoot, std::size_t frameLimit,
  const std::function<void(const std::string&)>& log) {
  auto note = [&](const std::string& text) {
    if (log) {
      log("video web gateway: " + socket.PeerAddress() + ": " + text);
    }
  };
  std::string request(alreadyRead.begin(), alreadyRead.end());
  char buffer[2048];
  while (request.find("\r\n\r\n") == std::string::npos) {
    if (request.size() > kMaximumRequest) {
      note("request header too large");
      return nullptr;
    }
    std::size_t got = socket.Receive(buffer, sizeof(buffer), std::chrono::milliseconds(5000));
    if (got == 0) {
      note("request timed out");
      return nullptr;
    }
    request.append(buffer, got);
  }
  if (request.size() > request.find("\r\n\r\n") + 4) {
    note("data after the request header");
    return nullptr;
  }
  std::istringstream lines(request);
  std::string method, target, version;
  lines >> method >> target >> version;
  std::map<std::string, std::string> headers;
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line != "\r" && !line.empty()) {
    const auto colon = line.find(':');
    if (colon != std::string::npos) {
      headers[Lower(Trim(line.substr(0, colon)))] = Trim(line.substr(colon + 1));
    }
  }
  const std::string path = target.substr(0, target.find('?'));
  if (Lower(headers["upgrade"]) == "websocket") {
    if (path != "/stream" || headers["sec-websocket-key"].empty() || headers["sec-websocket-version"] != "13") {
      Respond(socket, "400 Bad Request", "text/plain", "bad WebSocket upgrade\n");
      note("bad WebSocket upgrade");
      return nullptr;
    }
    const std::string reply = "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                              "Sec-WebSocket-Accept: " + WebSocketAccept(headers["sec-websocket-key"]) + "\r\n\r\n";
    socket.SendAll(reply.data(), reply.size(), std::chrono::milliseconds(2000));
    // The token comes in the Hello message, as for native clients.
    return std::make_unique<WebSocketTransport>(std::move(socket), frameLimit);
  }
  auto found = PageFiles().find(path);
  if (method != "GET" || webRoot.empty() || found == PageFiles().end()) {
    Respond(socket, "404 Not Found", "text/plain", "not found\n");
    return nullptr;
  }
  std::ifstream file(webRoot + "/" + found->second, std::ios::binary);
  if (!file) {
    Respond(socket, "404 Not Found", "text/plain", "page file missing on the server\n");
    note(std::string("missing ") + webRoot + "/" + found->second);
    return nullptr;
  }
  std::ostringstream body;
  body << file.rdbuf();
  Respond(socket, "200 OK", ContentType(found->second), body.str());
  return nullptr;
}

}  // namespace raysuite::video
