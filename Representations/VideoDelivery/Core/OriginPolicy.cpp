#include "OriginPolicy.h"

#include <algorithm>
#include <arpa/inet.h>
#include <cctype>
#include <unistd.h>

namespace raysuite::video
{
namespace
{

std::string Lower(std::string text)
{
  std::transform(
    text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool IsIpLiteral(const std::string& host)
{
  unsigned char address[16];
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
  {
    return inet_pton(AF_INET6, host.substr(1, host.size() - 2).c_str(), address) == 1;
  }
  return inet_pton(AF_INET, host.c_str(), address) == 1;
}

// "host[:port]" into its parts; port 80 when absent (plain http).
bool SplitAuthority(const std::string& authority, std::string& host, int& port)
{
  const auto close = authority.rfind(']');
  const auto colon = authority.rfind(':');
  port = 80;
  host = authority;
  if (colon != std::string::npos && (close == std::string::npos || colon > close))
  {
    const std::string digits = authority.substr(colon + 1);
    if (digits.empty() || digits.size() > 5 ||
      !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
    {
      return false;
    }
    port = std::stoi(digits);
    host = authority.substr(0, colon);
  }
  host = Lower(host);
  return !host.empty();
}

std::string MachineName()
{
  char name[256] = {};
  return gethostname(name, sizeof(name) - 1) == 0 ? Lower(name) : std::string();
}

} // namespace

OriginPolicy::OriginPolicy(
  const std::string& boundAddress, int port, std::vector<std::string> extraHosts)
  : Port(port)
  , AnyInterface(boundAddress.empty() || boundAddress == "0.0.0.0" || boundAddress == "::")
{
  const std::string bound = Lower(boundAddress);
  const bool loopback = bound == "localhost" || bound == "::1" || bound.rfind("127.", 0) == 0;
  Names.push_back(bound.find(':') != std::string::npos ? "[" + bound + "]" : bound);
  if (loopback || AnyInterface)
  {
    Names.insert(Names.end(), { "localhost", "127.0.0.1", "[::1]" });
  }
  if (!loopback)
  {
    Names.push_back(MachineName()); // the page opened by this machine's name
  }
  for (auto& name : extraHosts)
  {
    Names.push_back(Lower(name));
  }
}

bool OriginPolicy::OwnName(const std::string& host) const
{
  // Any address literal is fine on a wildcard bind: rebinding needs a name.
  return std::find(Names.begin(), Names.end(), host) != Names.end() ||
    (AnyInterface && IsIpLiteral(host));
}

bool OriginPolicy::AcceptsHost(const std::string& authority, std::string& why) const
{
  std::string host;
  int port = 0;
  if (!SplitAuthority(authority, host, port))
  {
    why = "bad Host header '" + authority + "'";
    return false;
  }
  if (port != Port || !OwnName(host))
  {
    why = "Host '" + authority + "' is not this server (DNS rebinding?)";
    return false;
  }
  return true;
}

bool OriginPolicy::AcceptsOrigin(const std::string& origin, std::string& why) const
{
  if (origin.empty())
  {
    return true; // not a browser: browsers always send Origin on WebSocket
  }
  const std::string scheme = "http://";
  std::string host;
  int port = 0;
  if (Lower(origin.substr(0, scheme.size())) != scheme ||
    !SplitAuthority(origin.substr(scheme.size()), host, port) || port != Port || !OwnName(host))
  {
    why = "Origin '" + origin + "' is not this server's page (cross-site WebSocket)";
    return false;
  }
  return true;
}

} // namespace raysuite::video
