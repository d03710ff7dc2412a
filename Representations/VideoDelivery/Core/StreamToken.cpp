#include "StreamToken.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace raysuite::video
{

std::string GenerateToken()
{
  unsigned char bytes[16];
  std::size_t got = 0;
  while (got < sizeof(bytes))
  {
    const ssize_t n = getrandom(bytes + got, sizeof(bytes) - got, 0);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      throw std::runtime_error(
        std::string("video stream token: no random bytes from getrandom: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static const char hex[] = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes)
  {
    token += hex[b >> 4];
    token += hex[b & 15];
  }
  return token;
}

bool IsUsableToken(const std::string& token)
{
  if (token.empty() || token.size() > 256)
  {
    return false;
  }
  for (char c : token)
  {
    if (c <= ' ' || c > '~' || c == '"' || c == '\'' || c == '\\' || c == '&' || c == '#' ||
      c == '%')
    {
      return false;
    }
  }
  return true;
}

std::string StreamUrl(const std::string& address, int port, const std::string& token)
{
  const std::string host = address.empty() || address == "0.0.0.0" ? "127.0.0.1"
    : address.find(':') != std::string::npos                       ? "[" + address + "]"
                                                                   : address;
  return "http://" + host + ":" + std::to_string(port) + "/" +
    (token.empty() ? "" : "?token=" + token);
}

void WriteConnectionFile(const std::string& path, const ConnectionInfo& info)
{
  std::ostringstream json;
  json << "{\"tiles\": " << info.Tiles << ", \"servers\": [";
  for (std::size_t i = 0; i < info.Servers.size(); ++i)
  {
    json << (i ? ", " : "") << "\"" << info.Servers[i] << "\"";
  }
  json << "], \"token\": \"" << info.Token << "\", \"url\": \"" << info.Url << "\"}\n";
  const std::string text = json.str();
  // Owner only from its creation on, also when the file was there before.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0 || ::fchmod(fd, 0600) != 0)
  {
    const std::string why = std::strerror(errno);
    if (fd >= 0)
    {
      ::close(fd);
    }
    throw std::runtime_error("cannot write the connection file " + path + ": " + why);
  }
  std::size_t done = 0;
  while (done < text.size())
  {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw std::runtime_error("cannot write the connection file " + path + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

ConnectionInfo ReadConnectionFile(const std::string& path)
{
  std::ifstream file(path);
  if (!file)
  {
    throw std::runtime_error("cannot read the connection file " + path);
  }
  std::stringstream text;
  text << file.rdbuf();
  const std::string json = text.str();
  ConnectionInfo info;
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"servers\"\\s*:\\s*\\[([^\\]]*)\\]")))
  {
    throw std::runtime_error("the connection file " + path + " lists no \"servers\"");
  }
  const std::string list = m[1].str();
  const std::regex quoted("\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), quoted);
       it != std::sregex_iterator(); ++it)
  {
    info.Servers.push_back((*it)[1].str());
  }
  if (info.Servers.empty())
  {
    throw std::runtime_error("the connection file " + path + " lists no servers");
  }
  info.Tiles = static_cast<int>(info.Servers.size());
  if (std::regex_search(json, m, std::regex("\"token\"\\s*:\\s*\"([^\"]*)\"")))
  {
    info.Token = m[1].str();
  }
  if (std::regex_search(json, m, std::regex("\"url\"\\s*:\\s*\"([^\"]*)\"")))
  {
    info.Url = m[1].str();
  }
  return info;
}

} // namespace raysuite::video
