#include "WebGateway.h"

#include "WebSocketTransport.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

extern "C"
{
#include <libavutil/base64.h>
#include <libavutil/mem.h>
#include <libavutil/sha.h>
}

namespace raysuite::video
{
namespace
{

constexpr std::size_t MaximumRequest = 8192;

// The page's own files, nothing else: no paths from the request reach the disk.
const std::map<std::string, const char*>& PageFiles()
{
  static const std::map<std::string, const char*> files{ { "/", "index.html" },
    { "/index.html", "index.html" }, { "/client.js", "client.js" }, { "/worker.js", "worker.js" } };
  return files;
}

const char* ContentType(const std::string& file)
{
  return file.size() > 3 && file.compare(file.size() - 3, 3, ".js") == 0 ? "text/javascript"
                                                                         : "text/html";
}

std::string Lower(std::string text)
{
  std::transform(
    text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

std::string Trim(const std::string& text)
{
  const auto begin = text.find_first_not_of(" \t\r");
  const auto end = text.find_last_not_of(" \t\r");
  return begin == std::string::npos ? std::string() : text.substr(begin, end - begin + 1);
}

void Respond(
  TcpSocket& socket, const std::string& status, const std::string& type, const std::string& body)
{
  std::ostringstream out;
  out << "HTTP/1.1 " << status << "\r\nContent-Type: " << type
      << "\r\nContent-Length: " << body.size()
      << "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n"
      << body;
  const std::string text = out.str();
  socket.SendAll(text.data(), text.size(), std::chrono::milliseconds(2000));
}

struct HttpRequest
{
  std::string Method, Path;
  std::map<std::string, std::string> Headers; // names in lower case
};

std::string Header(const HttpRequest& request, const std::string& name)
{
  const auto found = request.Headers.find(name);
  return found == request.Headers.end() ? std::string() : found->second;
}

// The request header, within the handshake's one deadline (however slowly it
// trickles) and its size bound; false with the reason.
bool ReadRequest(TcpSocket& socket, const std::vector<std::uint8_t>& alreadyRead, Deadline deadline,
  std::string& request, std::string& why)
{
  request.assign(alreadyRead.begin(), alreadyRead.end());
  char buffer[2048];
  while (request.find("\r\n\r\n") == std::string::npos)
  {
    if (request.size() > MaximumRequest)
    {
      why = "HTTP request header too large";
      return false;
    }
    const std::size_t got = socket.Receive(buffer, sizeof(buffer), TimeLeft(deadline));
    if (got == 0)
    {
      why = "HTTP request header not complete within the handshake deadline";
      return false;
    }
    request.append(buffer, got);
  }
  if (request.size() > request.find("\r\n\r\n") + 4)
  {
    why = "data after the HTTP request header";
    return false;
  }
  return true;
}

HttpRequest ParseRequest(const std::string& text)
{
  HttpRequest request;
  std::istringstream lines(text);
  std::string target, version, line;
  lines >> request.Method >> target >> version;
  request.Path = target.substr(0, target.find('?'));
  std::getline(lines, line);
  while (std::getline(lines, line) && line != "\r" && !line.empty())
  {
    const auto colon = line.find(':');
    if (colon != std::string::npos)
    {
      request.Headers[Lower(Trim(line.substr(0, colon)))] = Trim(line.substr(colon + 1));
    }
  }
  return request;
}

void ServeFile(TcpSocket& socket, const HttpRequest& request, const WebGatewaySettings& settings)
{
  auto found = PageFiles().find(request.Path);
  if (request.Method != "GET" || settings.WebRoot.empty() || found == PageFiles().end())
  {
    Respond(socket, "404 Not Found", "text/plain", "not found\n");
    return;
  }
  std::ifstream file(settings.WebRoot + "/" + found->second, std::ios::binary);
  if (!file)
  {
    Respond(socket, "404 Not Found", "text/plain", "page file missing on the server\n");
    if (settings.Log)
    {
      settings.Log("video web gateway: missing " + settings.WebRoot + "/" + found->second);
    }
    return;
  }
  std::ostringstream body;
  body << file.rdbuf();
  Respond(socket, "200 OK", ContentType(found->second), body.str());
}

} // namespace

std::string WebSocketAccept(const std::string& key)
{
  const std::string text = key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11";
  std::uint8_t digest[20];
  AVSHA* sha = av_sha_alloc();
  av_sha_init(sha, 160);
  av_sha_update(
    sha, reinterpret_cast<const std::uint8_t*>(text.data()), static_cast<unsigned>(text.size()));
  av_sha_final(sha, digest);
  av_free(sha);
  char encoded[AV_BASE64_SIZE(20)];
  av_base64_encode(encoded, sizeof(encoded), digest, sizeof(digest));
  return encoded;
}

std::unique_ptr<StreamTransport> AcceptWebClient(TcpSocket socket,
  const std::vector<std::uint8_t>& alreadyRead, const WebGatewaySettings& settings)
{
  auto refuse = [&](const std::string& status, const std::string& reason)
  {
    Respond(socket, status, "text/plain", reason + "\n");
    if (settings.Refuse)
    {
      settings.Refuse(reason);
    }
    return nullptr;
  };
  std::string request, why;
  if (!ReadRequest(socket, alreadyRead, settings.Deadline, request, why))
  {
    if (settings.Refuse)
    {
      settings.Refuse(why);
    }
    return nullptr;
  }
  const HttpRequest http = ParseRequest(request);
  if (settings.Policy && !settings.Policy->AcceptsHost(Header(http, "host"), why))
  {
    return refuse("403 Forbidden", why);
  }
  if (Lower(Header(http, "upgrade")) == "websocket")
  {
    if (settings.Policy && !settings.Policy->AcceptsOrigin(Header(http, "origin"), why))
    {
      return refuse("403 Forbidden", why);
    }
    if (http.Path != "/stream" || Header(http, "sec-websocket-key").empty() ||
      Header(http, "sec-websocket-version") != "13")
    {
      return refuse("400 Bad Request", "bad WebSocket upgrade");
    }
    const std::string reply =
      "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Accept: " +
      WebSocketAccept(Header(http, "sec-websocket-key")) + "\r\n\r\n";
    socket.SendAll(reply.data(), reply.size(), std::chrono::milliseconds(2000));
    // The token comes in the Hello message, as for native clients.
    return std::make_unique<WebSocketTransport>(std::move(socket), settings.FrameLimit);
  }
  ServeFile(socket, http, settings);
  return nullptr;
}

} // namespace raysuite::video
