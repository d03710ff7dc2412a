#include "ClientSession.h"

#include "GrabbedTile.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace raysuite::video
{

Endpoint ParseEndpoint(const std::string& text)
{
  Endpoint e;
  const auto colon = text.rfind(':');
  try
  {
    if (colon == std::string::npos)
    {
      e.Port = std::stoi(text);
    }
    else
    {
      e.Host = text.substr(0, colon);
      e.Port = std::stoi(text.substr(colon + 1));
    }
  }
  catch (const std::exception&)
  {
    throw std::invalid_argument("not a server address (host:port): " + text);
  }
  if (e.Port <= 0 || e.Port > 65535)
  {
    throw std::invalid_argument("port out of range: " + text);
  }
  return e;
}

ClientSession::ClientSession(
  std::vector<Endpoint> endpoints, StreamClientOptions options, bool reconnect)
  : Endpoints(std::move(endpoints))
  , Options(std::move(options))
  , Reconnect(reconnect)
  , Clients(Endpoints.size())
  , RetryAt(Endpoints.size())
  , EverConnected(Endpoints.size(), false)
  , Bitstreams(Endpoints.size(), nullptr)
{
  if (Endpoints.empty())
  {
    throw std::invalid_argument("no server to connect to");
  }
  for (std::size_t i = 0; i < Endpoints.size(); ++i)
  {
    if (!TryReconnect(i) && !Reconnect)
    {
      throw std::runtime_error(
        "cannot connect to " + Endpoints[i].Host + ":" + std::to_string(Endpoints[i].Port));
    }
  }
}

ClientSession::~ClientSession()
{
  Clients.clear();
  for (std::FILE* f : Bitstreams)
  {
    if (f)
    {
      std::fclose(f);
    }
  }
}

bool ClientSession::TryReconnect(std::size_t index)
{
  StreamClientOptions options = Options;
  options.Host = Endpoints[index].Host;
  options.Port = Endpoints[index].Port;
  try
  {
    auto client = std::make_unique<TileStreamClient>(options);
    if (Bitstreams[index])
    {
      std::FILE* file = Bitstreams[index];
      client->SetBitstreamSink(
        [file](const TileFrameMessage& tile)
        {
          if (!tile.Data.empty())
          {
            std::fwrite(tile.Data.data(), 1, tile.Data.size(), file);
          }
        });
    }
    if (EverConnected[index])
    {
      ++Reconnections;
    }
    EverConnected[index] = true;
    Clients[index] = std::move(client);
    return true;
  }
  catch (const std::exception& e)
  {
    if (Options.Log)
    {
      Options.Log(e.what());
    }
    RetryAt[index] = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    return false;
  }
}

void ClientSession::WriteBitstreams(const std::string& path)
{
  for (std::size_t i = 0; i < Endpoints.size(); ++i)
  {
    std::string name = path;
    if (i > 0)
    {
      const auto dot = path.rfind('.');
      name = dot == std::string::npos
        ? path + ".tile" + std::to_string(i)
        : path.substr(0, dot) + ".tile" + std::to_string(i) + path.substr(dot);
    }
    Bitstreams[i] = std::fopen(name.c_str(), "wb");
    if (!Bitstreams[i])
    {
      throw std::runtime_error("cannot write " + name);
    }
    std::FILE* file = Bitstreams[i];
    if (Clients[i])
    {
      Clients[i]->SetBitstreamSink(
        [file](const TileFrameMessage& tile)
        {
          if (!tile.Data.empty())
          {
            std::fwrite(tile.Data.data(), 1, tile.Data.size(), file);
          }
        });
    }
  }
}

int ClientSession::Connected() const
{
  int n = 0;
  for (const auto& c : Clients)
  {
    n += c && c->Connected();
  }
  return n;
}

void ClientSession::Poll(std::chrono::milliseconds timeout)
{
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool received = false;
  do
  {
    for (std::size_t i = 0; i < Clients.size(); ++i)
    {
      auto& client = Clients[i];
      if (!client || !client->Connected())
      {
        if (client)
        {
          Gone += client->Counters();
          if (!Reconnect)
          {
            throw std::runtime_error("stream ended: " + client->GetCloseReason());
          }
          client.reset();
          RetryAt[i] = std::chrono::steady_clock::now();
        }
        if (std::chrono::steady_clock::now() >= RetryAt[i])
        {
          TryReconnect(i);
        }
        continue;
      }
      // One server: wait on it; several: poll each briefly.
      const auto wait =
        Clients.size() == 1 ? std::chrono::milliseconds(20) : std::chrono::milliseconds(1);
      if (auto tile = client->Next(wait))
      {
        if (!Assembler)
        {
          const std::size_t expected =
            LocalTiles.empty() ? Clients.size() : static_cast<std::size_t>(tile->Config.TileCount);
          if (tile->Config.TileCount != expected)
          {
            throw std::runtime_error("the servers stream " +
              std::to_string(tile->Config.TileCount) + " tiles, but " +
              std::to_string(Clients.size()) + " were given");
          }
          Assembler = std::make_unique<FrameAssembler>(tile->Config.TileCount, LocalTiles);
        }
        Assembler->Add(std::move(*tile));
        received = true;
      }
    }
    if (Connected() == 0)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } while (!received && std::chrono::steady_clock::now() < deadline);
}

std::optional<std::uint64_t> ClientSession::NewestComplete() const
{
  return Assembler ? Assembler->NewestComplete() : std::nullopt;
}

bool ClientSession::IsComplete(std::uint64_t frame) const
{
  return Assembler && Assembler->IsComplete(frame);
}

bool ClientSession::Take(
  std::uint64_t frameNumber, std::vector<std::uint8_t>& rgba, int& width, int& height)
{
  if (!Assembler || !Assembler->Take(frameNumber, rgba, width, height))
  {
    return false;
  }
  const std::int64_t now = NowNs();
  std::int64_t grabbed = now;
  bool decoded = false; // frames of only unchanged tiles cost no latency
  for (const DecodedTile& t : Assembler->LastTiles())
  {
    grabbed = std::min(grabbed, t.Server.Grabbed);
    decoded = decoded || !t.Unchanged;
  }
  if (decoded)
  {
    FrameLatency.Add("frame.grab_to_displayable", static_cast<double>(now - grabbed) * 1e-6);
  }
  return true;
}

bool ClientSession::NextFrame(std::vector<std::uint8_t>& rgba, int& width, int& height,
  std::uint64_t& frameNumber, std::chrono::milliseconds timeout)
{
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  do
  {
    Poll(std::chrono::milliseconds(0));
    if (auto ready = NewestComplete())
    {
      frameNumber = *ready;
      return Take(*ready, rgba, width, height);
    }
  } while (std::chrono::steady_clock::now() < deadline);
  return false;
}

void ClientSession::SendInput(const InputEventMessage& event)
{
  for (auto& c : Clients)
  {
    if (c && c->Connected())
    {
      try
      {
        c->SendInput(event);
      }
      catch (const std::exception&)
      {
        // the connection is going; the receive side notices and reconnects
      }
    }
  }
}

double ClientSession::StageMedian(const std::string& stage) const
{
  std::vector<double> medians;
  for (const auto& c : Clients)
  {
    if (c)
    {
      const double m = c->GetStatistics().Median(stage);
      if (!std::isnan(m))
      {
        medians.push_back(m);
      }
    }
  }
  if (medians.empty())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::sort(medians.begin(), medians.end());
  return medians[medians.size() / 2];
}

std::vector<std::string> ClientSession::Stages() const
{
  for (const auto& c : Clients)
  {
    if (c)
    {
      return c->GetStatistics().GetStages();
    }
  }
  return {};
}

ClientCounters ClientSession::Totals() const
{
  ClientCounters t = Gone;
  for (const auto& c : Clients)
  {
    if (c)
    {
      t += c->Counters();
    }
  }
  return t;
}

} // namespace raysuite::video
