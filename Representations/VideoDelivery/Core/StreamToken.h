#pragma once
// The secret a stream server asks of its clients, and the connection file
// that hands it to them with the servers' addresses.
//
// Every entry point (stream_view, the VideoStreamServer proxy, the test
// server) generates a token unless the user opts out explicitly, and that is
// allowed on loopback only: any local user of a shared node can reach a
// loopback port, and any page in a local browser can try to.
#include <string>
#include <vector>

namespace raysuite::video
{

/// 128 bits from the kernel's CSPRNG (getrandom), as 32 lower-case hex
/// digits; throws std::runtime_error if no random bytes can be had.
std::string GenerateToken();

/// Whether a token has the form GenerateToken gives or a user may choose:
/// 1-256 printable ASCII characters without spaces, quotes, '&', '#' or '%'
/// (it travels in a URL query and in JSON unescaped).
bool IsUsableToken(const std::string& token);

/// The browser page's address: http://host:port/ with ?token=... when there is one.
std::string StreamUrl(const std::string& address, int port, const std::string& token);

struct ConnectionInfo
{
  int Tiles = 1;
  std::vector<std::string> Servers; ///< "host:port", one per tile
  std::string Token;                ///< empty: the servers ask for none
  std::string Url;                  ///< the browser page of servers[0]
};

/// Writes `info` as JSON, readable by its owner only (it holds the token);
/// throws std::runtime_error when the file cannot be written.
void WriteConnectionFile(const std::string& path, const ConnectionInfo& info);

/// Reads a file WriteConnectionFile wrote; throws std::runtime_error saying
/// what is wrong with it.
ConnectionInfo ReadConnectionFile(const std::string& path);

} // namespace raysuite::video
