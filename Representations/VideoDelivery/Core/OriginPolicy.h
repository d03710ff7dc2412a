#pragma once
// Which Host and Origin headers name this server. A page of another site
// must not watch or drive the stream (cross-site WebSocket hijacking), and a
// DNS name an attacker rebinds to this address must not reach it (DNS
// rebinding): both show in the headers a browser sends.
#include <string>
#include <vector>

namespace raysuite::video
{

class OriginPolicy
{
public:
  /// `boundAddress`: what the server listens on ("0.0.0.0" or "::": any
  /// interface); `extraHosts`: more names clients use (a proxy, an FQDN).
  OriginPolicy(const std::string& boundAddress, int port, std::vector<std::string> extraHosts = {});

  /// A Host header, "host[:port]"; false with the reason in `why`.
  bool AcceptsHost(const std::string& authority, std::string& why) const;
  /// An Origin header: absent (empty) for native clients, else
  /// "http://host[:port]" naming this server.
  bool AcceptsOrigin(const std::string& origin, std::string& why) const;

private:
  bool OwnName(const std::string& host) const;

  int Port;
  bool AnyInterface;
  std::vector<std::string> Names; // lower case; IPv6 in brackets
};

} // namespace raysuite::video
